// map_server / Nav2 map files: the YAML, the image codecs (our own PGM reader and writer, OpenCV
// for PNG and the rest), the pixel rules and the crash-safe save.

#include "common/pending_file.h"
#include "io/map_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <system_error>

namespace lidarmap::io {
namespace fs = std::filesystem;

namespace {

// The grey map_saver writes for unknown cells; occupancy (255 - 205) / 255 = 0.196.
constexpr int kUnknownGrey = 205;
constexpr int kFreeGrey = 254;
constexpr int kOccupiedGrey = 0;
constexpr int kRawUnknown = 255;
// Trinary images hold only 0, 205 and 254, so these thresholds classify them exactly under either
// rule set (205 is occupancy 0.19608 > 0.196). map_saver has always written them.
constexpr double kTrinaryYamlOccupied = 0.65;
constexpr double kTrinaryYamlFree = 0.196;
// 2^28 cells: 819 m x 819 m at 5 cm. Bounds memory for a hostile or mistaken header.
constexpr long long kMaxCells = 1LL << 28;

const char* const kYamlKeys[] = {"image",           "resolution",  "origin", "negate",
                                 "occupied_thresh", "free_thresh", "mode"};


// Shortest text that reads back as the same double; locale-independent (a Qt application may
// have set LC_NUMERIC to a decimal comma).
std::string formatNumber(double v) {
  if (v == 0.0) return "0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string formatFixed3(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 3);
  return std::string(buf, r.ptr);
}

bool isKnown(int8_t v) { return v >= 0 && v <= 100; }

// ---- images ----

// A decoded image as grey levels; row 0 is the top.
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<float> grey;     // mean of the colour channels, 0..255
  std::vector<uint8_t> alpha;  // empty when the image has no alpha channel
  std::vector<std::string> warnings;
};

using ImageResult = Result<GreyImage>;

bool isPgm(const std::string& bytes) {
  return bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2');
}

// A cursor over a PGM header (and P2 raster): whitespace and '#' comments separate tokens.
class PgmTokens {
 public:
  PgmTokens(const std::string& bytes, std::size_t pos) : b_(bytes), pos_(pos) {}

  // A non-negative decimal integer; false at the end of the data, on a non-digit or on overflow.
  bool next(long long& value) {
    skipSpace();
    if (pos_ >= b_.size() || !std::isdigit(static_cast<unsigned char>(b_[pos_]))) return false;
    value = 0;
    while (pos_ < b_.size() && std::isdigit(static_cast<unsigned char>(b_[pos_]))) {
      value = value * 10 + (b_[pos_++] - '0');
      if (value > 1'000'000'000LL) return false;
    }
    return true;
  }
  bool atEnd() {
    skipSpace();
    return pos_ >= b_.size();
  }
  std::size_t pos() const { return pos_; }

 private:
  void skipSpace() {
    while (pos_ < b_.size()) {
      if (b_[pos_] == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n' && b_[pos_] != '\r') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(b_[pos_]))) {
        ++pos_;
      } else {
        return;
      }
    }
  }
  const std::string& b_;
  std::size_t pos_;
};

ImageResult decodePgm(const std::string& bytes, const std::string& path) {
  auto fail = [&](const std::string& what) {
    return ImageResult::failure("image " + path + ": " + what);
  };
  const bool binary = bytes[1] == '5';
  PgmTokens tok(bytes, 2);
  long long w = 0, h = 0, maxval = 0;
  if (!tok.next(w) || !tok.next(h) || !tok.next(maxval)) {
    return fail("malformed PGM header (expected width, height and maxval)");
  }
  const std::string size = std::to_string(w) + " x " + std::to_string(h);
  if (w <= 0 || h <= 0) return fail("malformed PGM header: image size " + size);
  if (w * h > kMaxCells) {
    return fail("image size " + size + " is too large (limit " + std::to_string(kMaxCells) +
                " pixels)");
  }
  if (maxval <= 0 || maxval > 255) {
    return fail("PGM maxval " + std::to_string(maxval) +
                " is not supported (8-bit images only, maxval 1..255)");
  }
  const std::size_t n = static_cast<std::size_t>(w * h);

  GreyImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.grey.resize(n);
  const float scale = 255.0f / static_cast<float>(maxval);
  if (maxval != 255) {
    img.warnings.push_back("image " + path + ": PGM maxval " + std::to_string(maxval) +
                           ", grey levels scaled to 0..255");
  }
  auto store = [&](std::size_t k, long long v) -> bool {
    if (v > maxval) return false;
    img.grey[k] = maxval == 255 ? static_cast<float>(v) : std::round(v * scale);
    return true;
  };
  if (binary) {
    // Exactly one whitespace byte separates maxval from the raster.
    std::size_t start = tok.pos();
    if (start >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[start]))) {
      return fail("PGM sizes that disagree: header says " + size + " = " + std::to_string(n) +
                  " pixels, file holds no pixel data");
    }
    ++start;
    const std::size_t have = bytes.size() - start;
    if (have < n) {
      return fail("PGM sizes that disagree: header says " + size + " = " + std::to_string(n) +
                  " pixels, file holds " + std::to_string(have) + " bytes of pixel data");
    }
    for (std::size_t k = 0; k < n; ++k) {
      const auto v = static_cast<unsigned char>(bytes[start + k]);
      if (!store(k, v)) {
        return fail("pixel value " + std::to_string(v) + " exceeds maxval " +
                    std::to_string(maxval));
      }
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      long long v = 0;
      if (!tok.next(v)) {
        if (tok.atEnd()) {
          return fail("PGM sizes that disagree: header says " + size + " = " + std::to_string(n) +
                      " pixels, file holds " + std::to_string(k) + " values");
        }
        return fail("malformed P2 pixel value at position " + std::to_string(k));
      }
      if (!store(k, v)) {
        return fail("pixel value " + std::to_string(v) + " exceeds maxval " +
                    std::to_string(maxval));
      }
    }
  }
  return img;
}

// PNG, BMP and whatever else OpenCV's imgcodecs reads; colour averaged, alpha kept apart.
ImageResult decodeWithOpenCv(const std::string& bytes, const std::string& path) {
  auto fail = [&](const std::string& what) {
    return ImageResult::failure("image " + path + ": " + what);
  };
  cv::Mat mat;
  try {
    const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
    mat = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return fail(std::string("cannot decode image: ") + e.what());
  }
  if (mat.empty()) {
    return fail("cannot decode image (not a PGM, PNG, BMP or another format OpenCV reads)");
  }
  if (static_cast<long long>(mat.cols) * mat.rows > kMaxCells) {
    return fail("image size " + std::to_string(mat.cols) + " x " + std::to_string(mat.rows) +
                " is too large");
  }
  GreyImage img;
  if (mat.depth() == CV_16U) {
    mat.convertTo(mat, CV_8U, 1.0 / 257.0);
    img.warnings.push_back("image " + path + ": 16-bit image, grey levels scaled to 0..255");
  } else if (mat.depth() != CV_8U) {
    return fail("unsupported pixel depth (8- or 16-bit images only)");
  }
  const int ch = mat.channels();
  if (ch < 1 || ch > 4) return fail("unsupported channel count " + std::to_string(ch));
  // OpenCV orders channels grey / grey+alpha / BGR / BGRA: alpha is last when there are 2 or 4.
  const bool alpha = ch == 2 || ch == 4;
  const int colour = alpha ? ch - 1 : ch;
  img.width = mat.cols;
  img.height = mat.rows;
  const std::size_t n = static_cast<std::size_t>(mat.cols) * static_cast<std::size_t>(mat.rows);
  img.grey.resize(n);
  if (alpha) img.alpha.resize(n);
  for (int r = 0; r < mat.rows; ++r) {
    const uint8_t* p = mat.ptr<uint8_t>(r);
    for (int c = 0; c < mat.cols; ++c, p += ch) {
      const std::size_t k = static_cast<std::size_t>(r) * static_cast<std::size_t>(mat.cols) +
                            static_cast<std::size_t>(c);
      int sum = 0;
      for (int i = 0; i < colour; ++i) sum += p[i];
      img.grey[k] = static_cast<float>(sum) / static_cast<float>(colour);
      if (alpha) img.alpha[k] = p[colour];
    }
  }
  return img;
}

ImageResult readGreyImage(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return ImageResult::failure("image file not found: " + path);
  if (fs::is_directory(path, ec)) {
    return ImageResult::failure("image " + path + ": is a directory, not an image file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return ImageResult::failure("cannot open image " + path + ": " + errnoText(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  if (bytes.empty()) return ImageResult::failure("image " + path + ": cannot decode an empty file");
  return isPgm(bytes) ? decodePgm(bytes, path) : decodeWithOpenCv(bytes, path);
}

// Binary P5 PGM, the format map_saver writes.
std::string encodePgm(int width, int height, const std::vector<uint8_t>& grey,
                      const std::string& comment) {
  std::string out =
      "P5\n# " + comment + "\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  out.append(grey.begin(), grey.end());
  return out;
}

// Grey PNG, or BGRA when `alpha` is given.
Result<std::string> encodePng(int width, int height, const std::vector<uint8_t>& grey,
                              const std::vector<uint8_t>& alpha) {
  cv::Mat mat;
  if (alpha.empty()) {
    mat = cv::Mat(height, width, CV_8UC1, const_cast<uint8_t*>(grey.data())).clone();
  } else {
    mat.create(height, width, CV_8UC4);
    for (int r = 0; r < height; ++r) {
      cv::Vec4b* row = mat.ptr<cv::Vec4b>(r);
      for (int c = 0; c < width; ++c) {
        const std::size_t k = static_cast<std::size_t>(r) * static_cast<std::size_t>(width) +
                              static_cast<std::size_t>(c);
        row[c] = cv::Vec4b(grey[k], grey[k], grey[k], alpha[k]);
      }
    }
  }
  std::vector<uchar> buf;
  try {
    if (!cv::imencode(".png", mat, buf)) {
      return Result<std::string>::failure("the PNG encoder failed");
    }
  } catch (const cv::Exception& e) {
    return Result<std::string>::failure(std::string("the PNG encoder failed: ") + e.what());
  }
  return std::string(buf.begin(), buf.end());
}

// ---- saving ----

Status checkSaveInputs(const OccupancyMap& map, const MapSaveOptions& o,
                       const std::string& yaml_path) {
  auto fail = [&](const std::string& what) {
    return Status::failure("cannot save map " + yaml_path + ": " + what);
  };
  const std::string ext = fs::path(yaml_path).extension().string();
  if (ext != ".yaml" && ext != ".yml") {
    return fail("the map file name must end in .yaml or .yml (the image is named after it)");
  }
  if (map.width <= 0 || map.height <= 0) {
    return fail("map size " + std::to_string(map.width) + " x " + std::to_string(map.height) +
                " is empty or negative");
  }
  const long long cells = static_cast<long long>(map.width) * map.height;
  if (cells > kMaxCells) {
    return fail("map size " + std::to_string(map.width) + " x " + std::to_string(map.height) +
                " is too large (limit " + std::to_string(kMaxCells) + " cells)");
  }
  if (static_cast<long long>(map.data.size()) != cells) {
    return fail("map size " + std::to_string(map.width) + " x " + std::to_string(map.height) +
                " needs " + std::to_string(cells) + " cells but data holds " +
                std::to_string(map.data.size()));
  }
  if (!(map.resolution > 0.0) || !std::isfinite(map.resolution)) {
    return fail("resolution must be a positive number of metres per cell, got " +
                formatNumber(map.resolution));
  }
  if (!std::isfinite(map.origin_x) || !std::isfinite(map.origin_y) ||
      !std::isfinite(map.origin_yaw)) {
    return fail("origin must be finite");
  }
  if (!(o.free_thresh >= 0.0 && o.free_thresh <= 1.0) ||
      !(o.occupied_thresh >= 0.0 && o.occupied_thresh <= 1.0)) {
    return fail("thresholds must lie in [0, 1], got free_thresh " + formatNumber(o.free_thresh) +
                ", occupied_thresh " + formatNumber(o.occupied_thresh));
  }
  if (o.free_thresh >= o.occupied_thresh) {
    return fail("free_thresh " + formatNumber(o.free_thresh) +
                " must be smaller than occupied_thresh " + formatNumber(o.occupied_thresh));
  }
  return Status::success();
}

// The image, row 0 = top of the map. `alpha` is filled only for scale-mode PNG.
void rasterize(const OccupancyMap& map, const MapSaveOptions& o, bool with_alpha,
               std::vector<uint8_t>& grey, std::vector<uint8_t>& alpha) {
  const int free_pct = static_cast<int>(std::lround(o.free_thresh * 100.0));
  const int occ_pct = static_cast<int>(std::lround(o.occupied_thresh * 100.0));
  const std::size_t n = map.data.size();
  grey.assign(n, 0);
  alpha.assign(with_alpha ? n : 0, 255);
  for (int row = 0; row < map.height; ++row) {
    const int y = map.height - 1 - row;
    for (int x = 0; x < map.width; ++x) {
      const int8_t v = map.at(x, y);
      const std::size_t k = static_cast<std::size_t>(row) * static_cast<std::size_t>(map.width) +
                            static_cast<std::size_t>(x);
      int g = kUnknownGrey;
      switch (o.mode) {
        case MapMode::kTrinary:
          if (!isKnown(v)) {
            g = kUnknownGrey;
          } else if (v <= free_pct) {
            g = kFreeGrey;
          } else if (v >= occ_pct) {
            g = kOccupiedGrey;
          } else {
            g = kUnknownGrey;
          }
          break;
        case MapMode::kScale:
          if (isKnown(v)) {
            g = static_cast<int>(std::lround(255.0 * (100 - v) / 100.0));
          } else {
            g = kUnknownGrey;
            if (with_alpha) alpha[k] = 0;
          }
          break;
        case MapMode::kRaw:
          g = isKnown(v) ? v : kRawUnknown;
          break;
      }
      grey[k] = static_cast<uint8_t>(g);
    }
  }
}

std::string yamlScalar(const std::string& s) {
  const bool plain = !s.empty() &&
                     std::all_of(s.begin(), s.end(),
                                 [](char c) {
                                   return std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
                                          c == '-' || c == '.';
                                 }) &&
                     s[0] != '-' && s[0] != '.';
  if (plain) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string yamlText(const OccupancyMap& map, const MapSaveOptions& o,
                     const std::string& image_name) {
  const bool trinary = o.mode == MapMode::kTrinary;
  std::ostringstream y;
  y << "image: " << yamlScalar(image_name) << "\n"
    << "mode: " << formatMapMode(o.mode) << "\n"
    << "resolution: " << formatNumber(map.resolution) << "\n"
    << "origin: [" << formatNumber(map.origin_x) << ", " << formatNumber(map.origin_y) << ", "
    << formatNumber(map.origin_yaw) << "]\n"
    << "negate: 0\n"
    << "occupied_thresh: " << formatNumber(trinary ? kTrinaryYamlOccupied : o.occupied_thresh)
    << "\n"
    << "free_thresh: " << formatNumber(trinary ? kTrinaryYamlFree : o.free_thresh) << "\n";
  return y.str();
}

// ---- loading: the YAML ----

using MetaResult = Result<MapMetadata>;

std::optional<double> asNumber(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) return std::nullopt;
    return v;
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

std::string describeNode(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

MetaResult parseMetadata(const std::string& yaml_path) {
  auto fail = [&](const std::string& what) {
    return MetaResult::failure("map yaml " + yaml_path + ": " + what);
  };
  std::error_code ec;
  if (!fs::exists(yaml_path, ec)) return fail("file not found");
  if (fs::is_directory(yaml_path, ec)) return fail("is a directory, not a YAML file");
  std::ifstream in(yaml_path, std::ios::binary);
  if (!in) return fail("cannot open file: " + errnoText(errno));
  std::ostringstream text;
  text << in.rdbuf();

  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::ParserException& e) {
    return fail("malformed YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                std::to_string(e.mark.column + 1) + ": " + e.msg);
  } catch (const YAML::Exception& e) {
    return fail(std::string("malformed YAML: ") + e.what());
  }
  if (!root.IsMap()) {
    return fail(
        "malformed YAML: expected a mapping with keys image, resolution, origin, "
        "occupied_thresh, free_thresh (and optionally negate, mode), got " +
        describeNode(root));
  }

  std::set<std::string> seen;
  for (const auto& kv : root) {
    if (!kv.first.IsScalar()) return fail("malformed YAML: a key is not a plain name");
    const std::string key = kv.first.Scalar();
    if (std::find(std::begin(kYamlKeys), std::end(kYamlKeys), key) == std::end(kYamlKeys)) {
      return fail("unknown key '" + key +
                  "' (allowed: image, resolution, origin, negate, occupied_thresh, free_thresh, "
                  "mode)");
    }
    if (!seen.insert(key).second) return fail("duplicate key '" + key + "'");
  }
  for (const char* key : {"image", "resolution", "origin", "occupied_thresh", "free_thresh"}) {
    if (!seen.count(key)) return fail(std::string("missing required key '") + key + "'");
  }

  MapMetadata m;
  const YAML::Node image = root["image"];
  if (!image.IsScalar() || image.Scalar().empty()) {
    return fail("key 'image' must be an image file name, got " + describeNode(image));
  }
  m.image = image.Scalar();
  const fs::path image_path(m.image);
  m.image_path = image_path.is_absolute()
                     ? m.image
                     : (fs::path(yaml_path).parent_path() / image_path).lexically_normal().string();

  const std::optional<double> res = asNumber(root["resolution"]);
  if (!res || *res <= 0.0) {
    return fail("key 'resolution' must be a positive number of metres per pixel, got " +
                describeNode(root["resolution"]));
  }
  m.resolution = *res;

  const YAML::Node origin = root["origin"];
  if (!origin.IsSequence() || origin.size() != 3) {
    return fail("key 'origin' must be a list of 3 numbers [x, y, yaw], got " +
                describeNode(origin));
  }
  double xyz[3];
  for (std::size_t i = 0; i < 3; ++i) {
    const std::optional<double> v = asNumber(origin[i]);
    if (!v) {
      return fail("key 'origin' must be a list of 3 numbers [x, y, yaw]; element " +
                  std::to_string(i + 1) + " is " + describeNode(origin[i]));
    }
    xyz[i] = *v;
  }
  m.origin_x = xyz[0];
  m.origin_y = xyz[1];
  m.origin_yaw = xyz[2];

  for (const char* key : {"occupied_thresh", "free_thresh"}) {
    const std::optional<double> v = asNumber(root[key]);
    if (!v || *v < 0.0 || *v > 1.0) {
      return fail(std::string("key '") + key + "' must be a number in [0, 1], got " +
                  describeNode(root[key]));
    }
    (std::string(key) == "free_thresh" ? m.free_thresh : m.occupied_thresh) = *v;
  }
  if (m.free_thresh >= m.occupied_thresh) {
    return fail("free_thresh " + formatNumber(m.free_thresh) +
                " must be smaller than occupied_thresh " + formatNumber(m.occupied_thresh));
  }

  if (seen.count("negate")) {
    const YAML::Node n = root["negate"];
    const std::string s = n.IsScalar() ? n.Scalar() : "";
    if (s == "0" || s == "false") {
      m.negate = false;
    } else if (s == "1" || s == "true") {
      m.negate = true;
    } else {
      return fail("key 'negate' must be 0 or 1, got " + describeNode(n));
    }
  }
  if (seen.count("mode")) {
    const YAML::Node n = root["mode"];
    const std::optional<MapMode> mode =
        n.IsScalar() ? parseMapMode(n.Scalar()) : std::optional<MapMode>();
    if (!mode) {
      return fail("key 'mode' must be trinary, scale or raw, got " + describeNode(n));
    }
    m.mode = *mode;
  }
  return m;
}

// ---- loading: pixels ----

// The occupancy of one pixel; `grey` is the mean of its colour channels (0..255, before negate).
int8_t cellValue(double grey, bool opaque, const MapMetadata& m, MapLoadOptions::Rules rules) {
  if (!opaque) return OccupancyMap::kUnknown;
  if (m.negate) grey = 255.0 - grey;
  if (m.mode == MapMode::kRaw) {
    const long v = std::lround(grey);
    return v <= 100 ? static_cast<int8_t>(v) : OccupancyMap::kUnknown;
  }
  const double occ = (255.0 - grey) / 255.0;
  const bool nav2 = rules == MapLoadOptions::Rules::kNav2;
  if (nav2 ? occ >= m.occupied_thresh : occ > m.occupied_thresh) return OccupancyMap::kOccupied;
  if (nav2 ? occ <= m.free_thresh : occ < m.free_thresh) return OccupancyMap::kFree;
  if (m.mode == MapMode::kTrinary) return OccupancyMap::kUnknown;
  const double ratio = (occ - m.free_thresh) / (m.occupied_thresh - m.free_thresh);
  return static_cast<int8_t>(std::lround(1.0 + 98.0 * ratio));
}

const char* rulesName(MapLoadOptions::Rules r) {
  return r == MapLoadOptions::Rules::kNav2 ? "Nav2" : "ROS 1";
}

// The trap of slam_toolbox #587: thresholds under which map_saver's unknown grey is not unknown.
void warnAboutUnknownGrey(const MapMetadata& m, MapLoadOptions::Rules rules, bool has_alpha,
                          std::size_t grey205_pixels, std::vector<std::string>& warnings) {
  const int8_t v = cellValue(kUnknownGrey, true, m, rules);
  const bool nav2 = rules == MapLoadOptions::Rules::kNav2;
  if (m.mode == MapMode::kTrinary && v != OccupancyMap::kUnknown) {
    if (v == OccupancyMap::kFree) {
      warnings.push_back(
          "free_thresh " + formatNumber(m.free_thresh) +
          " turns unknown (205) cells into free: map_saver's unknown grey 205 has occupancy "
          "(255 - 205) / 255 = 0.196, and " +
          rulesName(rules) + " rules call a cell free when occupancy " + (nav2 ? "<=" : "<") +
          " free_thresh; use free_thresh 0.196 to keep them unknown");
    } else {
      warnings.push_back("occupied_thresh " + formatNumber(m.occupied_thresh) +
                         " turns unknown (205) cells into occupied" +
                         (m.negate ? " (negate: 1 reads 205 as occupancy 0.804)" : ""));
    }
  }
  if (m.mode == MapMode::kScale && !has_alpha && grey205_pixels > 0) {
    warnings.push_back(
        "scale-mode image without an alpha channel: its " + std::to_string(grey205_pixels) +
        " pixels of grey 205 (map_saver's unknown) load as value " + std::to_string(v) +
        ", not unknown; scale maps mark unknown cells with transparency (PNG)");
  }
}

}  // namespace

std::optional<MapMode> parseMapMode(const std::string& text) {
  if (text == "trinary") return MapMode::kTrinary;
  if (text == "scale") return MapMode::kScale;
  if (text == "raw") return MapMode::kRaw;
  return std::nullopt;
}

const char* formatMapMode(MapMode mode) {
  switch (mode) {
    case MapMode::kTrinary:
      return "trinary";
    case MapMode::kScale:
      return "scale";
    case MapMode::kRaw:
      return "raw";
  }
  return "trinary";
}

std::optional<CellIndex> OccupancyMap::worldToCell(double wx, double wy) const {
  const double c = std::cos(origin_yaw), s = std::sin(origin_yaw);
  const double dx = wx - origin_x, dy = wy - origin_y;
  // Rotate into the grid frame, then metres to cells.
  const double gx = (c * dx + s * dy) / resolution;
  const double gy = (-s * dx + c * dy) / resolution;
  if (!(gx >= 0.0 && gy >= 0.0 && gx < width && gy < height)) return std::nullopt;
  const CellIndex cell{static_cast<int>(gx), static_cast<int>(gy)};
  if (!contains(cell.x, cell.y)) return std::nullopt;
  return cell;
}

void OccupancyMap::cellToWorld(int x, int y, double& wx, double& wy) const {
  const double gx = (x + 0.5) * resolution, gy = (y + 0.5) * resolution;
  const double c = std::cos(origin_yaw), s = std::sin(origin_yaw);
  wx = origin_x + c * gx - s * gy;
  wy = origin_y + s * gx + c * gy;
}

Status saveMap(const OccupancyMap& map, const std::string& yaml_path,
               const MapSaveOptions& options, const ProgressCallback& progress) {
  MapSaveOptions o = options;
  std::transform(o.image_format.begin(), o.image_format.end(), o.image_format.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (o.image_format != "pgm" && o.image_format != "png") {
    return Status::failure("cannot save map " + yaml_path + ": image_format '" +
                           options.image_format + "' is not supported (pgm or png)");
  }
  if (Status s = checkSaveInputs(map, o, yaml_path); !s) return s;

  const fs::path yaml(yaml_path);
  const fs::path image = fs::path(yaml).replace_extension(o.image_format);
  const bool png = o.image_format == "png";
  const bool with_alpha = png && o.mode == MapMode::kScale;

  std::vector<uint8_t> grey, alpha;
  rasterize(map, o, with_alpha, grey, alpha);
  if (!keepGoing(progress, 0.1)) return cancelledStatus();
  Result<std::string> encoded =
      png ? encodePng(map.width, map.height, grey, alpha)
          : Result<std::string>(
                encodePgm(map.width, map.height, grey,
                          "CREATOR: lidarmap " + formatFixed3(map.resolution) + " m/pix"));
  if (!encoded)
    return Status::failure("cannot save map image " + image.string() + ": " + encoded.error());

  if (!keepGoing(progress, 0.3)) return cancelledStatus();

  PendingFile image_file, yaml_file;
  if (Status s = image_file.write(image.string(), *encoded, progressPart(progress, 0.3, 0.95));
      !s)
    return s;
  if (Status s = yaml_file.write(yaml_path, yamlText(map, o, image.filename().string())); !s) {
    return s;
  }
  if (!keepGoing(progress, 1.0)) return cancelledStatus();
  // Image first: the YAML that is in place always names a complete image.
  if (Status s = image_file.commit(); !s) return s;
  if (Status s = yaml_file.commit(); !s) return s;
  syncDirectory(yaml.parent_path());
  return Status::success();
}

Result<LoadedMap> loadMap(const std::string& yaml_path, const MapLoadOptions& options) {
  MetaResult meta = parseMetadata(yaml_path);
  if (!meta) return Result<LoadedMap>::failure(meta.error());

  LoadedMap out;
  out.meta = std::move(meta).value();
  const MapMetadata& m = out.meta;

  Result<GreyImage> decoded = readGreyImage(m.image_path);
  if (!decoded) {
    const std::string named = m.image == m.image_path ? "" : " (image: '" + m.image + "')";
    return Result<LoadedMap>::failure("map " + yaml_path + ": " + decoded.error() + named);
  }
  const GreyImage& img = *decoded;

  OccupancyMap& map = out.map;
  map.width = img.width;
  map.height = img.height;
  map.resolution = m.resolution;
  map.origin_x = m.origin_x;
  map.origin_y = m.origin_y;
  map.origin_yaw = m.origin_yaw;
  map.data.assign(img.grey.size(), OccupancyMap::kUnknown);

  const bool has_alpha = !img.alpha.empty();
  std::size_t grey205 = 0;
  for (int row = 0; row < img.height; ++row) {
    const int y = img.height - 1 - row;  // image row 0 is the top; map row 0 the bottom
    for (int x = 0; x < img.width; ++x) {
      const std::size_t k = static_cast<std::size_t>(row) * static_cast<std::size_t>(img.width) +
                            static_cast<std::size_t>(x);
      const float g = img.grey[k];
      if (g == static_cast<float>(kUnknownGrey)) ++grey205;
      const bool opaque = !has_alpha || img.alpha[k] == 255;
      map.at(x, y) = cellValue(g, opaque, m, options.rules);
    }
  }
  warnAboutUnknownGrey(m, options.rules, has_alpha, grey205, out.warnings);
  for (const std::string& w : img.warnings) out.warnings.push_back(w);
  return out;
}

}  // namespace lidarmap::io
