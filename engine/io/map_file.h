#pragma once

// map_server / Nav2 map files: a YAML file naming an image (PGM, PNG or BMP) next to it.
//
// Two plain structs (OccupancyMap for the grid, MapMetadata for the YAML) and two free functions,
// saveMap and loadMap, the way nav2_map_server's map_io splits it. The pixel rules, in one place:
//
//   save (v = cell value; anything outside 0..100 counts as unknown)
//     trinary  v <= round(100 * free_thresh) -> 254, v >= round(100 * occupied_thresh) -> 0,
//              else and unknown -> 205.  YAML: occupied_thresh 0.65, free_thresh 0.196 whatever
//              the save thresholds were, so 205 (occupancy 0.196) reloads as unknown.
//     scale    known -> round(255 * (100 - v) / 100); unknown -> 205, and in PNG also alpha 0
//              (PNG scale images are BGRA, opaque for known cells). YAML: the save thresholds.
//     raw      known -> v; unknown -> 255. YAML: the save thresholds (raw loading ignores them).
//   load (g = mean of the colour channels, alpha excluded; g = 255 - g when negate is 1;
//         occ = (255 - g) / 255)
//     any mode alpha < 255 -> unknown (-1)
//     trinary  kNav2: occ >= occupied_thresh -> 100, occ <= free_thresh -> 0, else -1
//              kRos1: the same with > and <
//     scale    as trinary for 100 and 0, else round(1 + 98 * (occ - free) / (occ_th - free))
//              (1..99)
//     raw      round(g) when <= 100, else -1
//
// A scale map saved as PGM cannot mark unknown cells: their 205 grey reloads as a known value
// (free with free_thresh 0.25); save scale maps as PNG. With the default thresholds 0.25 / 0.65 a
// scale round trip gives 0 below 25 and 100 above 65 (Nav2's stretch); saved with free 0.01 and
// occupied 0.99 it gives every value back within 1.
//
// Note on the rule sets: kRos1 is ROS 1 map_server's image_loader.cpp; kNav2 is the inclusive
// variant described in shared/reference/parameter-defaults.md. They differ only for pixels whose
// occupancy equals a threshold exactly.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/progress.h"
#include "common/result.h"

namespace lidarmap::io {

// How pixels map to occupancy (the YAML `mode` key).
enum class MapMode { kTrinary, kScale, kRaw };

// "trinary", "scale" or "raw"; nullopt for anything else (case-sensitive, as map_server).
std::optional<MapMode> parseMapMode(const std::string& text);
const char* formatMapMode(MapMode mode);

// A cell of an OccupancyMap: x is the column (from the left), y the row (from the bottom).
struct CellIndex {
  int x = 0;
  int y = 0;
};

// An occupancy grid in the nav_msgs/OccupancyGrid convention: row-major, data[0] is the cell at
// the map origin (the bottom-left corner of the image; image row 0 is the top of the map).
// Values: -1 unknown, 0..100 occupancy in percent.
struct OccupancyMap {
  static constexpr int8_t kUnknown = -1;
  static constexpr int8_t kFree = 0;
  static constexpr int8_t kOccupied = 100;

  int width = 0;             // cells
  int height = 0;            // cells
  double resolution = 0.05;  // metres per cell
  double origin_x = 0.0;     // metres, world frame: the outer corner of cell (0, 0)
  double origin_y = 0.0;
  double origin_yaw = 0.0;   // radians; the grid is rotated by it about the origin
  std::vector<int8_t> data;  // width * height

  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x);
  }
  int8_t at(int x, int y) const { return data[index(x, y)]; }
  int8_t& at(int x, int y) { return data[index(x, y)]; }

  // The cell holding world point (wx, wy) in metres; nullopt outside the map.
  std::optional<CellIndex> worldToCell(double wx, double wy) const;
  // The centre of cell (x, y) in world metres.
  void cellToWorld(int x, int y, double& wx, double& wy) const;
};

struct MapSaveOptions {
  MapMode mode = MapMode::kTrinary;
  // Occupancy fractions in [0, 1], free < occupied. Trinary uses them to choose 254 / 205 / 0 (as
  // percent, rounded); scale and raw write them into the YAML.
  double occupied_thresh = 0.65;
  double free_thresh = 0.25;
  std::string image_format = "pgm";  // "pgm" (binary P5) or "png"
};

// Writes `yaml_path` (must end in .yaml or .yml) and its image next to it, named after the YAML
// with the format's extension (map.yaml -> map.pgm). Both files are written under temporary names
// in the same directory, synced and renamed into place, image first: a crash leaves the old map,
// or the new image with the old YAML, never a partial file. Failures name the file and cause.
// `progress` hears the fraction done between the steps and for each MiB of the image written;
// when it returns false nothing is renamed into place, the temporary files are removed and the
// status is cancelled().
Status saveMap(const OccupancyMap& map, const std::string& yaml_path,
               const MapSaveOptions& options = {}, const ProgressCallback& progress = {});

// The YAML contents, with the image path resolved.
struct MapMetadata {
  std::string image;       // as written in the YAML
  std::string image_path;  // resolved: relative names are relative to the YAML's directory
  double resolution = 0.0;
  double origin_x = 0.0, origin_y = 0.0, origin_yaw = 0.0;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;  // trinary when the YAML has no `mode`
};

struct MapLoadOptions {
  // kRos1: occ > occupied_thresh is occupied, occ < free_thresh is free.
  // kNav2: occ >= occupied_thresh is occupied, occ <= free_thresh is free.
  enum class Rules { kRos1, kNav2 };
  Rules rules = Rules::kNav2;
};

struct LoadedMap {
  OccupancyMap map;
  MapMetadata meta;
  // Things that load but probably not as the author meant, e.g. thresholds that turn the
  // 205 "unknown" grey into free.
  std::vector<std::string> warnings;
};

// Reads a map_server YAML and its image. The YAML is strict: image, resolution, origin,
// occupied_thresh and free_thresh are required, negate (0/1) and mode are optional, any other key
// is an error naming it. Images: PGM P5/P2 with maxval <= 255 (read here, values scaled to 255),
// anything else through OpenCV (PNG, BMP, ...); colour is averaged to grey.
Result<LoadedMap> loadMap(const std::string& yaml_path, const MapLoadOptions& options = {});

}  // namespace lidarmap::io
