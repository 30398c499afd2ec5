// World::fromMapFile and the occupancy raster it fills: ROS map_server maps (a YAML file naming a
// PGM image), read with map_server's conventions.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "sim/pgm_image.h"
#include "sim/world.h"
#include "sim/world_raster.h"

namespace lidarmap::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// How map_server turns a pixel into occupancy (the YAML `mode`).
enum class MapMode { kTrinary, kScale, kRaw };

struct MapYaml {
  std::string image;
  double resolution = 0.0;
  double origin_x = 0.0, origin_y = 0.0, origin_yaw = 0.0;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
};

const char* const kKnownKeys[] = {"image",           "resolution",  "origin", "negate",
                                  "occupied_thresh", "free_thresh", "mode"};

class YamlError {
 public:
  explicit YamlError(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("map yaml " + path_ + ": " + what);
  }

 private:
  std::string path_;
};

double readNumber(const YAML::Node& root, const char* key, const YamlError& err) {
  const YAML::Node n = root[key];
  if (!n) err.fail(std::string("missing key '") + key + "'");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    err.fail(std::string("key '") + key + "' is not a number");
  }
  if (!std::isfinite(v)) err.fail(std::string("key '") + key + "' is not finite");
  return v;
}

MapYaml parseMapYaml(const std::string& path) {
  const YamlError err(path);
  {
    std::ifstream probe(path);
    if (!probe) err.fail("cannot open file");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    err.fail(std::string("malformed YAML: ") + e.what());
  }
  if (!root.IsMap()) {
    err.fail(
        "malformed YAML: expected a mapping with keys image, resolution, origin, negate, "
        "occupied_thresh, free_thresh");
  }
  for (const auto& kv : root) {
    std::string key;
    try {
      key = kv.first.as<std::string>();
    } catch (const YAML::Exception&) {
      err.fail("malformed YAML: a key is not a string");
    }
    if (std::find(std::begin(kKnownKeys), std::end(kKnownKeys), key) == std::end(kKnownKeys)) {
      err.fail("unknown key '" + key +
               "' (known: image, resolution, origin, negate, occupied_thresh, free_thresh, "
               "mode)");
    }
  }

  MapYaml m;
  const YAML::Node image = root["image"];
  if (!image) err.fail("missing key 'image'");
  if (!image.IsScalar() || image.Scalar().empty()) err.fail("key 'image' must be a file name");
  m.image = image.Scalar();

  m.resolution = readNumber(root, "resolution", err);
  if (m.resolution <= 0.0) {
    err.fail("key 'resolution' must be > 0 m/pixel (got " + root["resolution"].Scalar() + ")");
  }

  const YAML::Node origin = root["origin"];
  if (!origin) err.fail("missing key 'origin'");
  if (!origin.IsSequence() || origin.size() != 3) {
    err.fail("key 'origin' must be a list [x, y, yaw]");
  }
  try {
    m.origin_x = origin[0].as<double>();
    m.origin_y = origin[1].as<double>();
    m.origin_yaw = origin[2].as<double>();
  } catch (const YAML::Exception&) {
    err.fail("key 'origin' must hold three numbers [x, y, yaw]");
  }
  if (!std::isfinite(m.origin_x) || !std::isfinite(m.origin_y) || !std::isfinite(m.origin_yaw)) {
    err.fail("key 'origin' is not finite");
  }

  const YAML::Node negate = root["negate"];
  if (!negate) err.fail("missing key 'negate'");
  {
    // map_server writes 0/1; YAML booleans are accepted too.
    int as_int = -1;
    bool ok = false;
    try {
      as_int = negate.as<int>();
      ok = as_int == 0 || as_int == 1;
    } catch (const YAML::Exception&) {
      try {
        as_int = negate.as<bool>() ? 1 : 0;
        ok = true;
      } catch (const YAML::Exception&) {
      }
    }
    if (!ok) err.fail("key 'negate' must be 0 or 1");
    m.negate = as_int == 1;
  }

  m.occupied_thresh = readNumber(root, "occupied_thresh", err);
  m.free_thresh = readNumber(root, "free_thresh", err);
  if (m.occupied_thresh < 0.0 || m.occupied_thresh > 1.0) {
    err.fail("key 'occupied_thresh' must lie in [0, 1]");
  }
  if (m.free_thresh < 0.0 || m.free_thresh > 1.0) err.fail("key 'free_thresh' must lie in [0, 1]");
  if (m.free_thresh > m.occupied_thresh) {
    err.fail("key 'free_thresh' must not exceed occupied_thresh");
  }

  if (const YAML::Node mode = root["mode"]) {
    const std::string s = mode.IsScalar() ? mode.Scalar() : std::string();
    if (s == "trinary") {
      m.mode = MapMode::kTrinary;
    } else if (s == "scale") {
      m.mode = MapMode::kScale;
    } else if (s == "raw") {
      m.mode = MapMode::kRaw;
    } else {
      err.fail("key 'mode' must be trinary, scale or raw (got '" + s + "')");
    }
  }
  return m;
}

// What a pixel is, following map_server: occupancy p = 1 - v/maxval (v/maxval when negated) in
// trinary and scale modes, occupied when p > occupied_thresh; in raw mode the pixel is the
// occupancy in percent (0..100; other values are unknown). A pixel is free when p < free_thresh
// (in raw mode: a value below 100 * free_thresh), unknown otherwise.
enum class PixelState { kFree, kOccupied, kUnknown };

PixelState pixelState(uint8_t v, int maxval, const MapYaml& m) {
  if (m.mode == MapMode::kRaw) {
    if (v > 100) return PixelState::kUnknown;
    if (v > 100.0 * m.occupied_thresh) return PixelState::kOccupied;
    return v < 100.0 * m.free_thresh ? PixelState::kFree : PixelState::kUnknown;
  }
  const double shade = static_cast<double>(v) / static_cast<double>(maxval);
  const double p = m.negate ? shade : 1.0 - shade;
  if (p > m.occupied_thresh) return PixelState::kOccupied;
  return p < m.free_thresh ? PixelState::kFree : PixelState::kUnknown;
}

}  // namespace

double World::Raster::raycast(double ox, double oy, double dx, double dy, double max_range) const {
  // Into the raster frame: rotate by -origin_yaw about the origin pose.
  const double c = std::cos(origin_yaw), s = std::sin(origin_yaw);
  const double rx = ox - origin_x, ry = oy - origin_y;
  const double lx = c * rx + s * ry, ly = -s * rx + c * ry;
  const double ldx = c * dx + s * dy, ldy = -s * dx + c * dy;
  double hit = kInf;
  traverseGrid(grid, lx, ly, ldx, ldy, max_range, [&](int i, int j, double t_enter, double) {
    if (!isOccupied(i, j)) return false;
    hit = t_enter;
    return true;
  });
  return hit;
}

Bounds World::Raster::bounds() const {
  const double w = grid.nx * grid.cell, h = grid.ny * grid.cell;
  if (origin_yaw == 0.0) return {origin_x, origin_y, origin_x + w, origin_y + h};
  const double c = std::cos(origin_yaw), s = std::sin(origin_yaw);
  const double xs[4] = {0.0, w, w, 0.0}, ys[4] = {0.0, 0.0, h, h};
  Bounds b{kInf, kInf, -kInf, -kInf};
  for (int k = 0; k < 4; ++k) {
    const double x = origin_x + c * xs[k] - s * ys[k];
    const double y = origin_y + s * xs[k] + c * ys[k];
    b.min_x = std::min(b.min_x, x);
    b.min_y = std::min(b.min_y, y);
    b.max_x = std::max(b.max_x, x);
    b.max_y = std::max(b.max_y, y);
  }
  return b;
}

World World::fromMapFile(const std::string& yaml_path) {
  const MapYaml m = parseMapYaml(yaml_path);
  std::filesystem::path image_path(m.image);
  if (image_path.is_relative()) {
    image_path = std::filesystem::path(yaml_path).parent_path() / image_path;
  }
  PgmImage img;
  try {
    img = readPgm(image_path.string());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("map yaml " + yaml_path + ": " + e.what());
  }

  auto raster = std::make_unique<Raster>();
  raster->grid = GridFrame{0.0, 0.0, m.resolution, img.width, img.height};
  raster->origin_x = m.origin_x;
  raster->origin_y = m.origin_y;
  raster->origin_yaw = m.origin_yaw;
  raster->occupied.assign(img.pixels.size(), 0);
  raster->unknown.assign(img.pixels.size(), 0);
  for (int row = 0; row < img.height; ++row) {
    const int j = img.height - 1 - row;  // image row 0 is the top of the map
    for (int col = 0; col < img.width; ++col) {
      const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(img.width) +
                            static_cast<std::size_t>(col);
      const PixelState state = pixelState(img.at(col, row), img.maxval, m);
      raster->occupied[k] = state == PixelState::kOccupied ? 1 : 0;
      raster->unknown[k] = state == PixelState::kUnknown ? 1 : 0;
    }
  }

  World w;
  w.setName(yaml_path);
  w.raster_ = std::move(raster);
  return w;
}

}  // namespace lidarmap::sim
