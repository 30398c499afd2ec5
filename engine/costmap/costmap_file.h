#pragma once

// Costmap files: the raw cost of every cell (0 free, 1..252 inflated, 253 inscribed, 254 lethal,
// 255 unknown) as an 8-bit binary PGM with a map_server YAML next to it (`mode: raw`, so
// map_server and Nav2 read the pixel values as they are), and a colour PNG for people.
//
// The image's row 0 is the top of the map (the costmap's last row), as map_server expects. Files
// are written under temporary names in the same directory, synced and renamed into place (image
// first, then the YAML that names it): a crash never leaves a half-written file.

#include <cstdint>
#include <string>
#include <vector>

#include "common/result.h"
#include "costmap/costmap_2d.h"

namespace lidarmap::costmap {

class LayeredCostmap;

// A colour for a cost, close to RViz's "costmap" scheme: free transparent (or white), inflated
// 1..252 from blue to red, inscribed 253 cyan, lethal 254 magenta, unknown 255 grey-green.
struct Rgba {
  uint8_t r = 0, g = 0, b = 0, a = 0;
};
Rgba costColour(uint8_t cost, bool transparent_free = true);

// Writes `yaml_path` (ending in .yaml or .yml) and the PGM named like it (master.yaml ->
// master.pgm).
Status saveCostmap(const Costmap2D& costmap, const std::string& yaml_path);
// Reads a file saveCostmap wrote (or any `mode: raw` 8-bit grey map): the pixel values are the
// costs. Fails with a message naming the file and the key for anything else.
Result<Costmap2D> loadCostmap(const std::string& yaml_path);
// Writes a colour PNG (costColour) of the costmap, top row first.
Status saveCostmapColour(const Costmap2D& costmap, const std::string& png_path,
                         bool transparent_free = true);

// A file's path and contents, made but not written: for writers that stage several files and
// rename them into place together (session/costmap_export).
struct EncodedFile {
  std::string path;
  std::string bytes;
};
// What saveCostmap writes (the PGM, then the YAML) and what saveCostmapColour writes, as bytes.
Result<std::vector<EncodedFile>> encodeCostmap(const Costmap2D& costmap,
                                               const std::string& yaml_path);
Result<EncodedFile> encodeCostmapColour(const Costmap2D& costmap, const std::string& png_path,
                                        bool transparent_free = true);

// Writes the master as master.pgm/.yaml/.png and every layer that has a grid as
// <layer name>.pgm/.yaml/.png (static, obstacle, inflation) into `directory`, which is created
// when missing.
Status exportCostmapLayers(const LayeredCostmap& costmap, const std::string& directory);

}  // namespace lidarmap::costmap
