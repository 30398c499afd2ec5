#include "common/pending_file.h"
#include "costmap/costmap_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <system_error>
#include <vector>

#include "costmap/layered_costmap.h"

namespace lidarmap::costmap {
namespace fs = std::filesystem;

namespace {


// Shortest text that reads back as the same double, whatever the locale.
std::string formatNumber(double v) {
  if (v == 0.0) return "0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string encodePgm(const Costmap2D& c) {
  char res[32];
  const auto r = std::to_chars(res, res + sizeof res, c.resolution(), std::chars_format::fixed, 3);
  std::string out = "P5\n# CREATOR: lidarmap costmap " + std::string(res, r.ptr) +
                    " m/pix, raw costs 0..255\n" + std::to_string(c.sizeX()) + " " +
                    std::to_string(c.sizeY()) + "\n255\n";
  const std::size_t header = out.size();
  const auto w = static_cast<std::size_t>(c.sizeX());
  out.resize(header + w * static_cast<std::size_t>(c.sizeY()));
  for (int row = 0; row < c.sizeY(); ++row) {
    const int j = c.sizeY() - 1 - row;
    std::memcpy(&out[header + static_cast<std::size_t>(row) * w], c.data() + c.index(0, j), w);
  }
  return out;
}

std::string yamlText(const Costmap2D& c, const std::string& image) {
  // occupied_thresh / free_thresh: required by map_server, ignored in raw mode.
  return "image: " + image + "\nmode: raw\nresolution: " + formatNumber(c.resolution()) +
         "\norigin: [" + formatNumber(c.originX()) + ", " + formatNumber(c.originY()) +
         ", 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

Status writeTogether(const std::string& image_path, const std::string& image_bytes,
                     const std::string& yaml_path, const std::string& yaml_bytes) {
  PendingFile image, yaml;
  if (Status s = image.write(image_path, image_bytes); !s) return s;
  if (Status s = yaml.write(yaml_path, yaml_bytes); !s) return s;
  if (Status s = image.commit(); !s) return s;
  if (Status s = yaml.commit(); !s) return s;
  syncDirectory(fs::path(yaml_path).parent_path());
  return Status::success();
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  return n.IsSequence() ? "a list" : "a mapping";
}

bool asDouble(const YAML::Node& n, double& v) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  const char* b = s.data();
  if (!s.empty() && *b == '+') ++b;
  const auto r = std::from_chars(b, s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
}

}  // namespace

Rgba costColour(uint8_t cost, bool transparent_free) {
  switch (cost) {
    case kFreeSpace:
      return transparent_free ? Rgba{0, 0, 0, 0} : Rgba{255, 255, 255, 255};
    case kInscribedInflatedObstacle:
      return {0, 255, 255, 255};
    case kLethalObstacle:
      return {255, 0, 255, 255};
    case kNoInformation:
      return {0x70, 0x89, 0x86, 255};
    default: {
      const int red = (255 * cost) / (kInscribedInflatedObstacle - 1);
      return {static_cast<uint8_t>(red), 0, static_cast<uint8_t>(255 - red), 255};
    }
  }
}

Status saveCostmap(const Costmap2D& costmap, const std::string& yaml_path) {
  if (!endsWith(yaml_path, ".yaml") && !endsWith(yaml_path, ".yml")) {
    return Status::failure("cannot save costmap " + yaml_path + ": the name must end in .yaml");
  }
  if (costmap.sizeX() <= 0 || costmap.sizeY() <= 0) {
    return Status::failure("cannot save costmap " + yaml_path + ": the costmap is empty");
  }
  const fs::path image = fs::path(yaml_path).replace_extension("pgm");
  return writeTogether(image.string(), encodePgm(costmap), yaml_path,
                       yamlText(costmap, image.filename().string()));
}

Result<std::vector<EncodedFile>> encodeCostmap(const Costmap2D& costmap,
                                               const std::string& yaml_path) {
  using R = Result<std::vector<EncodedFile>>;
  if (!endsWith(yaml_path, ".yaml") && !endsWith(yaml_path, ".yml")) {
    return R::failure("cannot save costmap " + yaml_path + ": the name must end in .yaml");
  }
  if (costmap.sizeX() <= 0 || costmap.sizeY() <= 0) {
    return R::failure("cannot save costmap " + yaml_path + ": the costmap is empty");
  }
  const fs::path image = fs::path(yaml_path).replace_extension("pgm");
  std::vector<EncodedFile> files;
  files.push_back({image.string(), encodePgm(costmap)});
  files.push_back({yaml_path, yamlText(costmap, image.filename().string())});
  return R(std::move(files));
}

Result<Costmap2D> loadCostmap(const std::string& yaml_path) {
  using R = Result<Costmap2D>;
  auto fail = [&](const std::string& what) {
    return R::failure("costmap " + yaml_path + ": " + what);
  };
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    return fail("cannot open the file");
  } catch (const YAML::Exception& e) {
    return fail(std::string("malformed YAML: ") + e.what());
  }
  if (!root.IsMap()) return fail("expected a mapping of key: value");
  static const std::set<std::string> kKeys = {
      "image", "mode", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (!kKeys.count(key)) return fail("unknown key '" + key + "'");
  }
  const YAML::Node image = root["image"];
  if (!image.IsScalar() || image.Scalar().empty()) return fail("key 'image' is missing");
  const YAML::Node mode = root["mode"];
  if (!mode.IsScalar() || mode.Scalar() != "raw") {
    return fail("key 'mode' must be raw (the pixels are costs), got " + describe(mode));
  }
  double res = 0.0;
  if (!asDouble(root["resolution"], res) || res <= 0.0) {
    return fail("key 'resolution' must be a positive number, got " + describe(root["resolution"]));
  }
  const YAML::Node origin = root["origin"];
  double o[3] = {0, 0, 0};
  if (!origin.IsSequence() || origin.size() != 3 || !asDouble(origin[0], o[0]) ||
      !asDouble(origin[1], o[1]) || !asDouble(origin[2], o[2])) {
    return fail("key 'origin' must be [x, y, yaw], got " + describe(origin));
  }
  if (o[2] != 0.0) return fail("key 'origin': a rotated costmap (yaw != 0) is not supported");
  if (root["negate"].IsDefined() && describe(root["negate"]) != "'0'") {
    return fail("key 'negate' must be 0 for a costmap, got " + describe(root["negate"]));
  }
  fs::path image_path(image.Scalar());
  if (image_path.is_relative()) image_path = fs::path(yaml_path).parent_path() / image_path;
  const cv::Mat img = cv::imread(image_path.string(), cv::IMREAD_UNCHANGED);
  if (img.empty()) return fail("cannot read image " + image_path.string());
  if (img.type() != CV_8UC1) {
    return fail("image " + image_path.string() + " is not an 8-bit grey image");
  }
  Costmap2D c(img.cols, img.rows, res, o[0], o[1]);
  for (int row = 0; row < img.rows; ++row) {
    std::memcpy(c.data() + c.index(0, img.rows - 1 - row), img.ptr<uint8_t>(row),
                static_cast<std::size_t>(img.cols));
  }
  return c;
}

Status saveCostmapColour(const Costmap2D& costmap, const std::string& png_path,
                         bool transparent_free) {
  Result<EncodedFile> png = encodeCostmapColour(costmap, png_path, transparent_free);
  if (!png) return Status::failure(png.error());
  PendingFile file;
  if (Status s = file.write(png_path, png->bytes); !s) return s;
  return file.commit();
}

Result<EncodedFile> encodeCostmapColour(const Costmap2D& costmap, const std::string& png_path,
                                        bool transparent_free) {
  using R = Result<EncodedFile>;
  if (costmap.sizeX() <= 0 || costmap.sizeY() <= 0) {
    return R::failure("cannot save " + png_path + ": the costmap is empty");
  }
  cv::Mat bgra(costmap.sizeY(), costmap.sizeX(), CV_8UC4);
  Rgba lut[256];
  for (int v = 0; v < 256; ++v) lut[v] = costColour(static_cast<uint8_t>(v), transparent_free);
  for (int row = 0; row < bgra.rows; ++row) {
    const uint8_t* src = costmap.data() + costmap.index(0, bgra.rows - 1 - row);
    cv::Vec4b* dst = bgra.ptr<cv::Vec4b>(row);
    for (int x = 0; x < bgra.cols; ++x) {
      const Rgba& c = lut[src[x]];
      dst[x] = cv::Vec4b(c.b, c.g, c.r, c.a);
    }
  }
  std::vector<uint8_t> bytes;
  try {
    if (!cv::imencode(".png", bgra, bytes)) {
      return R::failure("cannot encode " + png_path + " as PNG");
    }
  } catch (const cv::Exception& e) {
    return R::failure("cannot encode " + png_path + " as PNG: " + e.what());
  }
  return R(EncodedFile{png_path, std::string(bytes.begin(), bytes.end())});
}

Status exportCostmapLayers(const LayeredCostmap& costmap, const std::string& directory) {
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) return Status::failure("cannot create directory " + directory + ": " + ec.message());
  auto write = [&](const Costmap2D& grid, const std::string& name) -> Status {
    const fs::path base = fs::path(directory) / name;
    if (Status s = saveCostmap(grid, base.string() + ".yaml"); !s) return s;
    return saveCostmapColour(grid, base.string() + ".png");
  };
  if (Status s = write(costmap.costmap(), "master"); !s) return s;
  for (const auto& layer : costmap.layers()) {
    const Costmap2D* grid = layer->grid();
    if (!grid || grid->sizeX() == 0 || grid->sizeY() == 0) continue;
    if (layer->name().empty() || layer->name().find('/') != std::string::npos) {
      return Status::failure("cannot export layer '" + layer->name() +
                             "': its name is not a file name");
    }
    if (Status s = write(*grid, layer->name()); !s) return s;
  }
  return Status::success();
}

}  // namespace lidarmap::costmap
