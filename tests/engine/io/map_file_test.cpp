#include "io/map_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace lidarmap::io {
namespace {

namespace fs = std::filesystem;
using lidarmap::testing::readFile;
using lidarmap::testing::sharedPath;
using lidarmap::testing::TempDir;
using lidarmap::testing::testDataPath;
using Rules = MapLoadOptions::Rules;

constexpr char kTinyYaml[] = "maps/tiny_20x10.yaml";

void writeFile(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
}

// A map whose cells run through every value -1..100 plus two out-of-range ones (-5 and 120,
// which the saver treats as unknown), in row-major order.
OccupancyMap allValuesMap() {
  OccupancyMap m;
  m.width = 13;
  m.height = 8;
  m.resolution = 0.05;
  m.origin_x = -1.25;
  m.origin_y = 3.5;
  m.data.resize(static_cast<std::size_t>(m.width * m.height));
  for (std::size_t k = 0; k < m.data.size(); ++k) {
    const int v = static_cast<int>(k % 104) - 1;  // -1..102
    m.data[k] = static_cast<int8_t>(v == 101 ? -5 : v == 102 ? 120 : v);
  }
  return m;
}

bool known(int v) { return v >= 0 && v <= 100; }

// The class map_saver's trinary rule gives a cell with the default save thresholds 0.25 / 0.65.
int trinaryClass(int v) {
  if (!known(v)) return -1;
  if (v <= 25) return 0;
  if (v >= 65) return 100;
  return -1;
}

struct Counts {
  std::size_t unknown = 0, free = 0, occupied = 0, other = 0;
};

Counts countClasses(const OccupancyMap& m) {
  Counts c;
  for (int8_t v : m.data) {
    if (v == -1) {
      ++c.unknown;
    } else if (v == 0) {
      ++c.free;
    } else if (v == 100) {
      ++c.occupied;
    } else {
      ++c.other;
    }
  }
  return c;
}

std::vector<std::string> filesIn(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A minimal valid YAML; `extra` is appended, `drop` removes the line starting with that key.
std::string yamlWith(const std::string& image, const std::string& extra = "",
                     const std::string& drop = "") {
  const std::vector<std::string> lines = {"image: " + image,       "resolution: 0.1",
                                          "origin: [0, 0, 0]",     "negate: 0",
                                          "occupied_thresh: 0.65", "free_thresh: 0.196"};
  std::string y;
  for (const std::string& l : lines) {
    if (!drop.empty() && l.rfind(drop + ":", 0) == 0) continue;
    y += l + "\n";
  }
  return y + extra;
}

// Writes a 2 x 1 P2 image `pixels` and a YAML over it; returns the YAML path.
std::string smallMap(const TempDir& dir, const std::string& yaml_body_extra = "",
                     const std::string& pixels = "254 0") {
  writeFile(dir.file("s.pgm"), "P2\n2 1\n255\n" + pixels + "\n");
  writeFile(dir.file("s.yaml"), yamlWith("s.pgm", yaml_body_extra));
  return dir.file("s.yaml");
}

bool containsWarning(const LoadedMap& m, const std::string& text) {
  return std::any_of(m.warnings.begin(), m.warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

// ---- modes and cell helpers ----

TEST(MapFileTest, ModeNamesParseAndFormat) {
  for (MapMode m : {MapMode::kTrinary, MapMode::kScale, MapMode::kRaw}) {
    ASSERT_TRUE(parseMapMode(formatMapMode(m)).has_value());
    EXPECT_EQ(*parseMapMode(formatMapMode(m)), m);
  }
  EXPECT_STREQ(formatMapMode(MapMode::kScale), "scale");
  EXPECT_FALSE(parseMapMode("Trinary").has_value());
  EXPECT_FALSE(parseMapMode("").has_value());
}

TEST(MapFileTest, CellHelpersFollowTheOriginAndYaw) {
  OccupancyMap m;
  m.width = 4;
  m.height = 3;
  m.resolution = 0.5;
  m.origin_x = 1.0;
  m.origin_y = -2.0;
  m.data.assign(12, 0);
  double wx = 0, wy = 0;
  m.cellToWorld(2, 1, wx, wy);
  EXPECT_DOUBLE_EQ(wx, 2.25);
  EXPECT_DOUBLE_EQ(wy, -1.25);
  auto c = m.worldToCell(wx, wy);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->x, 2);
  EXPECT_EQ(c->y, 1);
  EXPECT_TRUE(m.worldToCell(1.0, -2.0).has_value());  // the origin corner belongs to cell (0, 0)
  EXPECT_FALSE(m.worldToCell(0.99, -1.0).has_value());
  EXPECT_FALSE(m.worldToCell(3.0, -1.0).has_value());  // x = origin + 4 cells: just outside
  EXPECT_FALSE(m.worldToCell(2.0, -0.5).has_value());

  // Rotated a quarter turn: the grid's x axis points along world +y.
  m.origin_yaw = M_PI / 2;
  m.cellToWorld(2, 1, wx, wy);
  EXPECT_NEAR(wx, 1.0 - 0.75, 1e-12);
  EXPECT_NEAR(wy, -2.0 + 1.25, 1e-12);
  c = m.worldToCell(wx, wy);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->x, 2);
  EXPECT_EQ(c->y, 1);
  EXPECT_FALSE(m.worldToCell(2.25, -1.25).has_value());
}

// ---- round trips ----

TEST(MapFileTest, TrinaryRoundTripPgmAndPng) {
  const OccupancyMap map = allValuesMap();
  for (const char* format : {"pgm", "png"}) {
    SCOPED_TRACE(format);
    TempDir dir;
    MapSaveOptions o;
    o.image_format = format;
    ASSERT_TRUE(saveMap(map, dir.file("m.yaml"), o).ok());
    for (Rules rules : {Rules::kNav2, Rules::kRos1}) {
      const auto loaded = loadMap(dir.file("m.yaml"), {rules});
      ASSERT_TRUE(loaded.ok()) << loaded.error();
      EXPECT_TRUE(loaded->warnings.empty());
      EXPECT_EQ(loaded->meta.mode, MapMode::kTrinary);
      EXPECT_EQ(loaded->meta.occupied_thresh, 0.65);
      EXPECT_EQ(loaded->meta.free_thresh, 0.196);
      EXPECT_EQ(loaded->meta.image, std::string("m.") + format);
      ASSERT_EQ(loaded->map.width, map.width);
      ASSERT_EQ(loaded->map.height, map.height);
      EXPECT_EQ(loaded->map.resolution, map.resolution);
      EXPECT_EQ(loaded->map.origin_x, map.origin_x);
      EXPECT_EQ(loaded->map.origin_y, map.origin_y);
      for (std::size_t k = 0; k < map.data.size(); ++k) {
        ASSERT_EQ(loaded->map.data[k], trinaryClass(map.data[k]))
            << "cell " << k << " value " << int(map.data[k]);
      }
    }
  }
}

TEST(MapFileTest, TrinaryPicksPixelsWithTheSaveThresholdsButWritesTheSafeOnes) {
  OccupancyMap map;
  map.width = 6;
  map.height = 1;
  map.data = {10, 11, 89, 90, -1, 0};
  MapSaveOptions o;
  o.free_thresh = 0.1;
  o.occupied_thresh = 0.9;
  TempDir dir;
  ASSERT_TRUE(saveMap(map, dir.file("t.yaml"), o).ok());
  const std::string yaml = readFile(dir.file("t.yaml"));
  EXPECT_NE(yaml.find("occupied_thresh: 0.65\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("free_thresh: 0.196\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("mode: trinary\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("negate: 0\n"), std::string::npos) << yaml;

  const cv::Mat img = cv::imread(dir.file("t.pgm"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(img.type(), CV_8UC1);
  const std::vector<int> expected_pixels = {254, 205, 205, 0, 205, 254};
  for (int c = 0; c < 6; ++c) EXPECT_EQ(img.at<uint8_t>(0, c), expected_pixels[c]) << c;

  const auto loaded = loadMap(dir.file("t.yaml"));
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  EXPECT_EQ(loaded->map.data, (std::vector<int8_t>{0, -1, -1, 100, -1, 0}));
}

TEST(MapFileTest, PgmHeaderCarriesTheCreatorComment) {
  TempDir dir;
  OccupancyMap map = allValuesMap();
  ASSERT_TRUE(saveMap(map, dir.file("m.yaml")).ok());
  const std::string pgm = readFile(dir.file("m.pgm"));
  const std::string header = "P5\n# CREATOR: lidarmap 0.050 m/pix\n13 8\n255\n";
  ASSERT_EQ(pgm.compare(0, header.size(), header), 0) << pgm.substr(0, 60);
  EXPECT_EQ(pgm.size(), header.size() + map.data.size());
}

TEST(MapFileTest, ScaleRoundTripIsExactWithinOnePercentForWideThresholds) {
  const OccupancyMap map = allValuesMap();
  TempDir dir;
  MapSaveOptions o;
  o.mode = MapMode::kScale;
  o.image_format = "png";
  o.free_thresh = 0.01;
  o.occupied_thresh = 0.99;
  ASSERT_TRUE(saveMap(map, dir.file("s.yaml"), o).ok());
  const cv::Mat img = cv::imread(dir.file("s.png"), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(img.channels(), 4);  // unknown cells are transparent

  for (Rules rules : {Rules::kNav2, Rules::kRos1}) {
    const auto loaded = loadMap(dir.file("s.yaml"), {rules});
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    EXPECT_EQ(loaded->meta.mode, MapMode::kScale);
    EXPECT_EQ(loaded->meta.free_thresh, 0.01);
    EXPECT_EQ(loaded->meta.occupied_thresh, 0.99);
    EXPECT_TRUE(loaded->warnings.empty());
    for (std::size_t k = 0; k < map.data.size(); ++k) {
      const int v = map.data[k];
      const int got = loaded->map.data[k];
      if (known(v)) {
        ASSERT_NEAR(got, v, 1) << "cell " << k;
      } else {
        ASSERT_EQ(got, -1) << "cell " << k;
      }
    }
  }
}

TEST(MapFileTest, ScaleRoundTripWithDefaultThresholdsStretchesLikeNav2) {
  const OccupancyMap map = allValuesMap();
  for (const char* format : {"png", "pgm"}) {
    SCOPED_TRACE(format);
    TempDir dir;
    MapSaveOptions o;
    o.mode = MapMode::kScale;
    o.image_format = format;
    ASSERT_TRUE(saveMap(map, dir.file("s.yaml"), o).ok());
    const auto loaded = loadMap(dir.file("s.yaml"));
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    EXPECT_EQ(loaded->meta.free_thresh, 0.25);
    EXPECT_EQ(loaded->meta.occupied_thresh, 0.65);
    const bool png = std::string(format) == "png";
    for (std::size_t k = 0; k < map.data.size(); ++k) {
      const int v = map.data[k];
      const int got = loaded->map.data[k];
      if (!known(v)) {
        // PNG keeps unknown cells (alpha); PGM has only the 205 grey, occupancy 0.196 < 0.25.
        ASSERT_EQ(got, png ? -1 : 0) << "cell " << k;
      } else if (v <= 24) {
        ASSERT_EQ(got, 0) << "cell " << k;
      } else if (v >= 66) {
        ASSERT_EQ(got, 100) << "cell " << k;
      } else if (v >= 26 && v <= 64) {
        const double ideal = 1.0 + 98.0 * (v / 100.0 - 0.25) / (0.65 - 0.25);
        ASSERT_NEAR(got, ideal, 1.0) << "cell " << k << " value " << v;
      } else {
        ASSERT_TRUE(got == 0 || got == 1 || got == 99 || got == 100) << got;  // 25, 65
      }
    }
    EXPECT_EQ(containsWarning(*loaded, "scale-mode image without an alpha channel"), !png);
  }
}

TEST(MapFileTest, RawRoundTripIsExact) {
  const OccupancyMap map = allValuesMap();
  for (const char* format : {"pgm", "png"}) {
    SCOPED_TRACE(format);
    TempDir dir;
    MapSaveOptions o;
    o.mode = MapMode::kRaw;
    o.image_format = format;
    ASSERT_TRUE(saveMap(map, dir.file("r.yaml"), o).ok());
    const cv::Mat img = cv::imread(dir.file(std::string("r.") + format), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(img.type(), CV_8UC1);
    // Cell 0 (value -1) sits at the bottom-left: the last image row.
    EXPECT_EQ(img.at<uint8_t>(map.height - 1, 0), 255);
    EXPECT_EQ(img.at<uint8_t>(map.height - 1, 1), 0);
    EXPECT_EQ(img.at<uint8_t>(map.height - 1, 12), 11);

    const auto loaded = loadMap(dir.file("r.yaml"));
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    EXPECT_EQ(loaded->meta.mode, MapMode::kRaw);
    for (std::size_t k = 0; k < map.data.size(); ++k) {
      const int v = map.data[k];
      ASSERT_EQ(loaded->map.data[k], known(v) ? v : -1) << "cell " << k;
    }
  }
}

TEST(MapFileTest, OriginAndRowFlipKeepAnOccupiedCellInPlace) {
  OccupancyMap map;
  map.width = 8;
  map.height = 6;
  map.resolution = 0.25;
  map.origin_x = -7.14;
  map.origin_y = -7.83;
  map.origin_yaw = 0.0;
  map.data.assign(48, 0);
  // An occupied cell at a known world point, near the bottom-left.
  const double px = -7.14 + 3 * 0.25 + 0.1, py = -7.83 + 1 * 0.25 + 0.2;
  const auto cell = map.worldToCell(px, py);
  ASSERT_TRUE(cell.has_value());
  EXPECT_EQ(cell->x, 3);
  EXPECT_EQ(cell->y, 1);
  map.at(cell->x, cell->y) = 100;

  TempDir dir;
  ASSERT_TRUE(saveMap(map, dir.file("o.yaml")).ok());
  EXPECT_NE(readFile(dir.file("o.yaml")).find("origin: [-7.14, -7.83, 0]\n"), std::string::npos);

  // In the image it is row height - 1 - 1 = 4 from the top, column 3.
  const cv::Mat img = cv::imread(dir.file("o.pgm"), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(img.rows, 6);
  ASSERT_EQ(img.cols, 8);
  EXPECT_EQ(cv::countNonZero(img == 0), 1);
  EXPECT_EQ(img.at<uint8_t>(4, 3), 0);

  const auto loaded = loadMap(dir.file("o.yaml"));
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  EXPECT_EQ(loaded->map.origin_x, -7.14);
  EXPECT_EQ(loaded->map.origin_y, -7.83);
  const auto back = loaded->map.worldToCell(px, py);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->x, 3);
  EXPECT_EQ(back->y, 1);
  EXPECT_EQ(loaded->map.at(3, 1), 100);
  EXPECT_EQ(countClasses(loaded->map).occupied, 1u);
}

TEST(MapFileTest, OriginYawAndOddNumbersSurviveTheYaml) {
  OccupancyMap map;
  map.width = 3;
  map.height = 2;
  map.resolution = 0.0333;
  map.origin_x = 0.1 + 0.2;  // 0.30000000000000004: needs all its digits
  map.origin_y = -1e-7;
  map.origin_yaw = 0.785398;
  map.data.assign(6, -1);
  TempDir dir;
  ASSERT_TRUE(saveMap(map, dir.file("y.yaml")).ok());
  const auto loaded = loadMap(dir.file("y.yaml"));
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  EXPECT_EQ(loaded->meta.resolution, map.resolution);
  EXPECT_EQ(loaded->meta.origin_x, map.origin_x);
  EXPECT_EQ(loaded->meta.origin_y, map.origin_y);
  EXPECT_EQ(loaded->meta.origin_yaw, map.origin_yaw);
  EXPECT_EQ(loaded->map.origin_yaw, map.origin_yaw);
}

// ---- the committed tiny map ----

TEST(MapFileTest, TinyCommittedMapLoadsExactly) {
  const auto loaded = loadMap(testDataPath(kTinyYaml));
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  const OccupancyMap& m = loaded->map;
  EXPECT_TRUE(loaded->warnings.empty());
  ASSERT_EQ(m.width, 20);
  ASSERT_EQ(m.height, 10);
  EXPECT_EQ(m.resolution, 0.1);
  EXPECT_EQ(m.origin_x, -1.0);
  EXPECT_EQ(m.origin_y, -0.5);
  EXPECT_EQ(loaded->meta.image_path, testDataPath("maps/tiny_20x10.pgm"));

  // Image row r is map row 9 - r. See tests/data/maps/README.md for the picture.
  EXPECT_EQ(m.at(0, 0), 100);  // bottom wall
  EXPECT_EQ(m.at(19, 0), 100);
  EXPECT_EQ(m.at(0, 9), 100);  // top wall
  EXPECT_EQ(m.at(19, 9), -1);  // unknown block, top right
  EXPECT_EQ(m.at(15, 7), -1);
  EXPECT_EQ(m.at(14, 7), 0);
  EXPECT_EQ(m.at(19, 6), 100);  // right wall starts below the block
  EXPECT_EQ(m.at(5, 3), 100);   // the pillar (image column 5, row 6)
  EXPECT_EQ(m.at(5, 4), 0);
  EXPECT_EQ(m.at(10, 5), 0);    // grey 230: occupancy 0.098
  EXPECT_EQ(m.at(11, 5), -1);   // grey 100: occupancy 0.608
  EXPECT_EQ(m.at(12, 5), 100);  // grey 60: occupancy 0.765
  EXPECT_EQ(m.at(13, 5), -1);   // grey 205
  const auto pillar = m.worldToCell(-0.45, -0.15);
  ASSERT_TRUE(pillar.has_value());
  EXPECT_EQ(pillar->x, 5);
  EXPECT_EQ(pillar->y, 3);

  const Counts c = countClasses(m);
  EXPECT_EQ(c.unknown, 15u + 2u);
  EXPECT_EQ(c.occupied, 15u + 20u + 8u + 6u + 1u + 1u);
  EXPECT_EQ(c.free, 200u - 17u - 51u);
  EXPECT_EQ(c.other, 0u);
}

TEST(MapFileTest, TinyCommittedMapLoadSaveLoadRoundTrip) {
  const auto first = loadMap(testDataPath(kTinyYaml));
  ASSERT_TRUE(first.ok()) << first.error();
  for (const char* format : {"pgm", "png"}) {
    SCOPED_TRACE(format);
    TempDir dir;
    MapSaveOptions o;
    o.image_format = format;
    ASSERT_TRUE(saveMap(first->map, dir.file("tiny.yaml"), o).ok());
    for (Rules rules : {Rules::kNav2, Rules::kRos1}) {
      const auto second = loadMap(dir.file("tiny.yaml"), {rules});
      ASSERT_TRUE(second.ok()) << second.error();
      EXPECT_EQ(second->map.data, first->map.data);
      EXPECT_EQ(second->map.width, first->map.width);
      EXPECT_EQ(second->map.height, first->map.height);
      EXPECT_EQ(second->meta.resolution, first->meta.resolution);
      EXPECT_EQ(second->meta.origin_x, first->meta.origin_x);
      EXPECT_EQ(second->meta.origin_y, first->meta.origin_y);
      EXPECT_EQ(second->meta.origin_yaw, first->meta.origin_yaw);
      EXPECT_EQ(second->meta.occupied_thresh, first->meta.occupied_thresh);
      EXPECT_EQ(second->meta.free_thresh, first->meta.free_thresh);
    }
  }
}

TEST(MapFileTest, NegateInvertsTheGreyAndWarnsAbout205) {
  TempDir dir;
  std::string yaml = readFile(testDataPath(kTinyYaml));
  yaml.replace(yaml.find("negate: 0"), 9, "negate: 1");
  yaml.replace(yaml.find("tiny_20x10.pgm"), 14, testDataPath("maps/tiny_20x10.pgm"));
  writeFile(dir.file("neg.yaml"), yaml);
  const auto loaded = loadMap(dir.file("neg.yaml"));
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  EXPECT_TRUE(loaded->meta.negate);
  EXPECT_EQ(loaded->map.at(0, 0), 0);     // black wall reads as free
  EXPECT_EQ(loaded->map.at(5, 4), 100);   // 254 reads as occupied
  EXPECT_EQ(loaded->map.at(19, 9), 100);  // 205 -> 50: occupancy 0.804
  EXPECT_TRUE(containsWarning(*loaded, "turns unknown (205) cells into occupied"));
}

// ---- real maps written by map_saver and by hand ----

struct RealMap {
  const char* yaml;
  int width, height;
  double resolution, origin_x, origin_y;
  double free_thresh;
};

const RealMap kRealMaps[] = {
    {"data/maps/turtlebot3_navigation2_map/map.yaml", 384, 384, 0.05, -10.0, -10.0, 0.196},
    {"data/maps/nav2_depot/depot.yaml", 604, 307, 0.05, -7.14, -7.83, 0.25},
    {"data/maps/nav2_warehouse/warehouse.yaml", 1006, 1674, 0.03, -15.1, -25.0, 0.1},
};

// Occupancy of a grey level as map_server computes it (negate 0).
double occupancyOf(int grey) { return (255.0 - grey) / 255.0; }

TEST(MapFileRealMapsTest, LoadWithTheSizesOfTheirYaml) {
  for (const RealMap& r : kRealMaps) {
    SCOPED_TRACE(r.yaml);
    const auto loaded = loadMap(sharedPath(r.yaml));
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    const OccupancyMap& m = loaded->map;
    EXPECT_EQ(m.width, r.width);
    EXPECT_EQ(m.height, r.height);
    EXPECT_EQ(m.resolution, r.resolution);
    EXPECT_EQ(m.origin_x, r.origin_x);
    EXPECT_EQ(m.origin_y, r.origin_y);
    EXPECT_EQ(m.origin_yaw, 0.0);
    EXPECT_EQ(loaded->meta.mode, MapMode::kTrinary);  // turtlebot3 has no mode key
    EXPECT_EQ(loaded->meta.free_thresh, r.free_thresh);
    EXPECT_EQ(loaded->meta.occupied_thresh, 0.65);
    ASSERT_EQ(m.data.size(), static_cast<std::size_t>(r.width) * r.height);

    // Against OpenCV's own decoding of the image: black is occupied, row 0 is the top.
    const cv::Mat img = cv::imread(loaded->meta.image_path, cv::IMREAD_GRAYSCALE);
    ASSERT_EQ(img.cols, r.width);
    ASSERT_EQ(img.rows, r.height);
    std::size_t mismatches = 0;
    for (int row = 0; row < img.rows; ++row) {
      for (int x = 0; x < img.cols; ++x) {
        const bool black = img.at<uint8_t>(row, x) == 0;
        if (black != (m.at(x, r.height - 1 - row) == 100)) ++mismatches;
      }
    }
    EXPECT_EQ(mismatches, 0u);

    const Counts c = countClasses(m);
    EXPECT_EQ(c.other, 0u);
    EXPECT_EQ(c.occupied, static_cast<std::size_t>(cv::countNonZero(img == 0)));
    EXPECT_GT(c.free, c.occupied);
    if (r.free_thresh < 0.196 + 1e-9) {
      EXPECT_GT(c.unknown, 0u);
      EXPECT_GT(c.occupied, 0u);
      EXPECT_TRUE(loaded->warnings.empty());
    }
  }
}

TEST(MapFileRealMapsTest, DepotFreeThreshTurnsUnknownIntoFree) {
  const auto loaded = loadMap(sharedPath("data/maps/nav2_depot/depot.yaml"));
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  ASSERT_TRUE(containsWarning(*loaded, "free_thresh 0.25 turns unknown (205) cells into free"))
      << (loaded->warnings.empty() ? "no warnings" : loaded->warnings[0]);
  EXPECT_EQ(countClasses(loaded->map).unknown, 0u);  // the trap, as map_server would load it

  // The same image with map_saver's 0.196 keeps its 205 cells unknown.
  TempDir dir;
  writeFile(dir.file("depot.yaml"),
            "image: " + loaded->meta.image_path +
                "\nmode: trinary\nresolution: 0.05\norigin: [-7.14, -7.83, 0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const auto fixed = loadMap(dir.file("depot.yaml"));
  ASSERT_TRUE(fixed.ok()) << fixed.error();
  EXPECT_TRUE(fixed->warnings.empty());
  const cv::Mat img = cv::imread(loaded->meta.image_path, cv::IMREAD_GRAYSCALE);
  const Counts c = countClasses(fixed->map);
  EXPECT_EQ(c.unknown, static_cast<std::size_t>(cv::countNonZero(img == 205)));
  EXPECT_GT(c.unknown, 0u);
  EXPECT_GT(c.free, 0u);
  EXPECT_GT(c.occupied, 0u);
}

TEST(MapFileRealMapsTest, Ros1AndNav2RulesDifferOnlyOnThresholdEqualPixels) {
  for (const RealMap& r : kRealMaps) {
    SCOPED_TRACE(r.yaml);
    const auto nav2 = loadMap(sharedPath(r.yaml), {Rules::kNav2});
    const auto ros1 = loadMap(sharedPath(r.yaml), {Rules::kRos1});
    ASSERT_TRUE(nav2.ok() && ros1.ok());
    const cv::Mat img = cv::imread(nav2->meta.image_path, cv::IMREAD_GRAYSCALE);
    for (int row = 0; row < img.rows; ++row) {
      for (int x = 0; x < img.cols; ++x) {
        const int y = r.height - 1 - row;
        if (nav2->map.at(x, y) == ros1->map.at(x, y)) continue;
        const double occ = occupancyOf(img.at<uint8_t>(row, x));
        ASSERT_TRUE(occ == nav2->meta.free_thresh || occ == nav2->meta.occupied_thresh)
            << "cell " << x << "," << y << " grey " << int(img.at<uint8_t>(row, x));
      }
    }
  }
}

TEST(MapFileTest, Ros1AndNav2RulesSplitExactlyAtTheThresholds) {
  // Grey 204 is occupancy 51/255 = 0.2 and grey 102 is 153/255 = 0.6, both exactly.
  TempDir dir;
  writeFile(dir.file("e.pgm"), "P2\n6 1\n255\n204 203 205 102 101 103\n");
  writeFile(dir.file("e.yaml"),
            "image: e.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.6\n"
            "free_thresh: 0.2\n");
  const auto nav2 = loadMap(dir.file("e.yaml"), {Rules::kNav2});
  const auto ros1 = loadMap(dir.file("e.yaml"), {Rules::kRos1});
  ASSERT_TRUE(nav2.ok()) << nav2.error();
  ASSERT_TRUE(ros1.ok()) << ros1.error();
  EXPECT_EQ(nav2->map.data, (std::vector<int8_t>{0, -1, 0, 100, 100, -1}));
  EXPECT_EQ(ros1->map.data, (std::vector<int8_t>{-1, -1, 0, -1, 100, -1}));
}

// ---- the 205 trap ----

TEST(MapFileTest, WarnsWhenFreeThreshTurnsUnknownIntoFree) {
  TempDir dir;
  writeFile(dir.file("s.pgm"), "P2\n3 1\n255\n254 205 0\n");
  auto load = [&](const std::string& free_thresh, Rules rules) {
    writeFile(dir.file("s.yaml"),
              "image: s.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
              "free_thresh: " +
                  free_thresh + "\n");
    return loadMap(dir.file("s.yaml"), {rules});
  };
  for (Rules rules : {Rules::kNav2, Rules::kRos1}) {
    const auto trap = load("0.25", rules);
    ASSERT_TRUE(trap.ok()) << trap.error();
    EXPECT_TRUE(containsWarning(*trap, "free_thresh 0.25 turns unknown (205) cells into free"));
    EXPECT_EQ(trap->map.data[1], 0);

    const auto safe = load("0.196", rules);
    ASSERT_TRUE(safe.ok()) << safe.error();
    EXPECT_TRUE(safe->warnings.empty());
    EXPECT_EQ(safe->map.data[1], -1);
  }
  // Exactly 50/255: free under Nav2's <=, still unknown under ROS 1's <.
  const auto nav2 = load("0.19607843137254902", Rules::kNav2);
  const auto ros1 = load("0.19607843137254902", Rules::kRos1);
  ASSERT_TRUE(nav2.ok() && ros1.ok());
  EXPECT_EQ(nav2->warnings.size(), 1u);
  EXPECT_EQ(nav2->map.data[1], 0);
  EXPECT_TRUE(ros1->warnings.empty());
  EXPECT_EQ(ros1->map.data[1], -1);
}

// ---- image formats ----

TEST(MapFileTest, PngAlphaMeansUnknownAndColourIsAveraged) {
  TempDir dir;
  cv::Mat bgra(1, 4, CV_8UC4);
  bgra.at<cv::Vec4b>(0, 0) = {254, 254, 254, 255};  // free
  bgra.at<cv::Vec4b>(0, 1) = {254, 254, 254, 128};  // translucent: unknown
  bgra.at<cv::Vec4b>(0, 2) = {0, 0, 255, 255};      // pure red: mean 85, occupancy 0.667
  bgra.at<cv::Vec4b>(0, 3) = {0, 255, 255, 255};    // yellow: mean 170, occupancy 0.333
  ASSERT_TRUE(cv::imwrite(dir.file("c.png"), bgra));
  writeFile(dir.file("c.yaml"), yamlWith("c.png"));
  const auto loaded = loadMap(dir.file("c.yaml"));
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  EXPECT_EQ(loaded->map.data, (std::vector<int8_t>{0, -1, 100, -1}));

  // The same colours as a BMP (no alpha), two rows to check the flip.
  cv::Mat bgr(2, 2, CV_8UC3);
  bgr.at<cv::Vec3b>(0, 0) = {0, 0, 255};
  bgr.at<cv::Vec3b>(0, 1) = {254, 254, 254};
  bgr.at<cv::Vec3b>(1, 0) = {254, 254, 254};
  bgr.at<cv::Vec3b>(1, 1) = {254, 254, 254};
  ASSERT_TRUE(cv::imwrite(dir.file("b.bmp"), bgr));
  writeFile(dir.file("b.yaml"), yamlWith("b.bmp"));
  const auto bmp = loadMap(dir.file("b.yaml"));
  ASSERT_TRUE(bmp.ok()) << bmp.error();
  EXPECT_EQ(bmp->map.data, (std::vector<int8_t>{0, 0, 100, 0}));
}

TEST(MapFileTest, PlainPgmWithCommentsAndSmallMaxval) {
  TempDir dir;
  writeFile(dir.file("p.pgm"), "P2\n# a comment\n3 # width\n1\n# between\n1\n0 1\n0\n");
  writeFile(dir.file("p.yaml"), yamlWith("p.pgm"));
  const auto loaded = loadMap(dir.file("p.yaml"));
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  EXPECT_EQ(loaded->map.data, (std::vector<int8_t>{100, 0, 100}));
  EXPECT_TRUE(containsWarning(*loaded, "maxval 1"));
}

// ---- bad input ----

// Loads `yaml` (written as s.yaml next to a valid 2 x 1 s.pgm) and returns the error.
std::string loadError(const std::string& yaml) {
  TempDir dir;
  smallMap(dir);
  writeFile(dir.file("s.yaml"), yaml);
  const auto r = loadMap(dir.file("s.yaml"));
  return r.ok() ? "(loaded)" : r.error();
}

TEST(MapFileTest, SmallMapHelperLoads) {
  TempDir dir;
  const auto r = loadMap(smallMap(dir));
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->map.data, (std::vector<int8_t>{0, 100}));
}

TEST(MapFileTest, MissingYamlIsAnError) {
  const auto r = loadMap("/nonexistent/dir/map.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("not found"), std::string::npos) << r.error();
  EXPECT_NE(r.error().find("/nonexistent/dir/map.yaml"), std::string::npos) << r.error();
}

TEST(MapFileTest, MalformedYamlNamesTheLine) {
  const std::string e = loadError("image: s.pgm\nresolution: 0.1\norigin: [0, 0, 0\n");
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
  EXPECT_NE(e.find("line"), std::string::npos) << e;
  const std::string e2 = loadError("just a string\n");
  EXPECT_NE(e2.find("expected a mapping"), std::string::npos) << e2;
  const std::string e3 = loadError("");
  EXPECT_NE(e3.find("expected a mapping"), std::string::npos) << e3;
}

TEST(MapFileTest, MissingRequiredKeysAreNamed) {
  for (const char* key : {"image", "resolution", "origin", "occupied_thresh", "free_thresh"}) {
    const std::string e = loadError(yamlWith("s.pgm", "", key));
    EXPECT_NE(e.find(std::string("missing required key '") + key + "'"), std::string::npos) << e;
  }
  // negate and mode are optional.
  EXPECT_EQ(loadError(yamlWith("s.pgm", "", "negate")), "(loaded)");
}

TEST(MapFileTest, UnknownAndDuplicateKeysAreRejected) {
  const std::string e = loadError(yamlWith("s.pgm", "occupied_threshold: 0.7\n"));
  EXPECT_NE(e.find("unknown key 'occupied_threshold'"), std::string::npos) << e;
  const std::string d = loadError(yamlWith("s.pgm", "resolution: 0.2\n"));
  EXPECT_NE(d.find("duplicate key 'resolution'"), std::string::npos) << d;
}

TEST(MapFileTest, BadValuesAreRejectedNamingTheKey) {
  struct Case {
    const char* drop;
    const char* line;
    const char* expect;
  };
  const Case cases[] = {
      {"resolution", "resolution: 0\n", "key 'resolution'"},
      {"resolution", "resolution: -0.05\n", "key 'resolution'"},
      {"resolution", "resolution: fine\n", "key 'resolution'"},
      {"resolution", "resolution: [0.05]\n", "key 'resolution'"},
      {"origin", "origin: [1, 2]\n", "key 'origin'"},
      {"origin", "origin: [1, 2, 3, 4]\n", "key 'origin'"},
      {"origin", "origin: 5\n", "key 'origin'"},
      {"origin", "origin: [1, north, 0]\n", "key 'origin'"},
      {"occupied_thresh", "occupied_thresh: 1.5\n", "key 'occupied_thresh'"},
      {"free_thresh", "free_thresh: -0.1\n", "key 'free_thresh'"},
      {"free_thresh", "free_thresh: lots\n", "key 'free_thresh'"},
      {"free_thresh", "free_thresh: 0.65\n", "smaller than occupied_thresh"},
      {"free_thresh", "free_thresh: 0.7\n", "smaller than occupied_thresh"},
      {"negate", "negate: 2\n", "key 'negate'"},
      {"image", "image: \"\"\n", "key 'image'"},
      {"image", "image: [a.pgm]\n", "key 'image'"},
      {"", "mode: fancy\n", "key 'mode'"},
  };
  for (const Case& c : cases) {
    const std::string e = loadError(yamlWith("s.pgm", c.line, c.drop));
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.line << " -> " << e;
    EXPECT_NE(e, "(loaded)") << c.line;
  }
}

TEST(MapFileTest, MissingImageNamesTheResolvedPath) {
  TempDir dir;
  writeFile(dir.file("m.yaml"), yamlWith("sub/../gone.pgm"));
  const auto r = loadMap(dir.file("m.yaml"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("not found: " + dir.file("gone.pgm")), std::string::npos) << r.error();
}

TEST(MapFileTest, UndecodableImageIsAnError) {
  TempDir dir;
  writeFile(dir.file("x.png"), "this is not an image at all");
  writeFile(dir.file("x.yaml"), yamlWith("x.png"));
  const auto r = loadMap(dir.file("x.yaml"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("cannot decode"), std::string::npos) << r.error();
  EXPECT_NE(r.error().find(dir.file("x.png")), std::string::npos) << r.error();
}

TEST(MapFileTest, ShortOrBadPgmIsAnError) {
  TempDir dir;
  writeFile(dir.file("s.yaml"), yamlWith("s.pgm"));
  const struct {
    std::string pgm;
    const char* expect;
  } cases[] = {
      {"P5\n10 10\n255\n" + std::string(50, '\xfe'), "sizes that disagree"},
      {"P5\n10 10\n255", "sizes that disagree"},
      {"P2\n3 2\n255\n1 2 3 4\n", "sizes that disagree"},
      {"P2\n2 1\n255\n1 x\n", "malformed"},
      {"P5\n2 x\n255\n", "malformed PGM header"},
      {"P5\n0 4\n255\n", "image size"},
      {"P5\n2 1\n65535\n", "maxval 65535"},
      {"P2\n2 1\n100\n1 101\n", "exceeds maxval"},
  };
  for (const auto& c : cases) {
    writeFile(dir.file("s.pgm"), c.pgm);
    const auto r = loadMap(dir.file("s.yaml"));
    ASSERT_FALSE(r.ok()) << c.pgm;
    EXPECT_NE(r.error().find(c.expect), std::string::npos) << r.error();
  }
}

TEST(MapFileTest, SaveValidatesItsInputs) {
  TempDir dir;
  const OccupancyMap good = allValuesMap();
  auto saveError = [&](const OccupancyMap& m, const MapSaveOptions& o,
                       const std::string& name = "m.yaml") {
    const Status s = saveMap(m, dir.file(name), o);
    return s.ok() ? std::string("(saved)") : s.error();
  };
  OccupancyMap short_data = good;
  short_data.data.pop_back();
  EXPECT_NE(saveError(short_data, {}).find("needs 104 cells but data holds 103"),
            std::string::npos);
  OccupancyMap empty;
  empty.width = 0;
  EXPECT_NE(saveError(empty, {}).find("empty"), std::string::npos);
  OccupancyMap bad_res = good;
  bad_res.resolution = 0.0;
  EXPECT_NE(saveError(bad_res, {}).find("resolution"), std::string::npos);
  bad_res.resolution = std::nan("");
  EXPECT_NE(saveError(bad_res, {}).find("resolution"), std::string::npos);
  OccupancyMap bad_origin = good;
  bad_origin.origin_yaw = std::numeric_limits<double>::infinity();
  EXPECT_NE(saveError(bad_origin, {}).find("origin"), std::string::npos);

  MapSaveOptions o;
  o.free_thresh = 0.7;
  EXPECT_NE(saveError(good, o).find("smaller than occupied_thresh"), std::string::npos);
  o = {};
  o.occupied_thresh = 1.2;
  EXPECT_NE(saveError(good, o).find("[0, 1]"), std::string::npos);
  o = {};
  o.image_format = "jpg";
  EXPECT_NE(saveError(good, o).find("image_format 'jpg'"), std::string::npos);
  EXPECT_NE(saveError(good, {}, "m.pgm").find(".yaml"), std::string::npos);
  EXPECT_NE(saveError(good, {}, "no/such/dir/m.yaml").find("temporary file"), std::string::npos);
  EXPECT_TRUE(filesIn(dir.path()).empty());

  o = {};
  o.image_format = "PNG";  // case-insensitive
  EXPECT_EQ(saveError(good, o), "(saved)");
  EXPECT_TRUE(fs::exists(dir.file("m.png")));
}

// ---- crash-safe saving ----

TEST(MapFileTest, SaveLeavesNoTempFilesAndReplacesAnExistingMap) {
  TempDir dir;
  OccupancyMap map = allValuesMap();
  ASSERT_TRUE(saveMap(map, dir.file("m.yaml")).ok());
  EXPECT_EQ(filesIn(dir.path()), (std::vector<std::string>{"m.pgm", "m.yaml"}));
  EXPECT_EQ(fs::status(dir.file("m.pgm")).permissions() & fs::perms::others_read,
            fs::perms::others_read);

  // Save a different map over it.
  OccupancyMap other;
  other.width = 2;
  other.height = 3;
  other.resolution = 0.1;
  other.origin_x = 5.0;
  other.data = {100, 100, 0, 0, -1, -1};
  ASSERT_TRUE(saveMap(other, dir.file("m.yaml")).ok());
  EXPECT_EQ(filesIn(dir.path()), (std::vector<std::string>{"m.pgm", "m.yaml"}));
  const auto loaded = loadMap(dir.file("m.yaml"));
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  EXPECT_EQ(loaded->map.width, 2);
  EXPECT_EQ(loaded->map.height, 3);
  EXPECT_EQ(loaded->map.origin_x, 5.0);
  EXPECT_EQ(loaded->map.data, other.data);
}

TEST(MapFileTest, FailedSaveKeepsTheOldMapAndCleansUp) {
  TempDir dir;
  const OccupancyMap map = allValuesMap();
  ASSERT_TRUE(saveMap(map, dir.file("m.yaml")).ok());
  const std::string old_yaml = readFile(dir.file("m.yaml"));

  // The PNG's final name is taken by a directory: the image rename fails.
  fs::create_directory(dir.file("m.png"));
  MapSaveOptions o;
  o.image_format = "png";
  const Status s = saveMap(map, dir.file("m.yaml"), o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("cannot rename"), std::string::npos) << s.error();
  EXPECT_EQ(filesIn(dir.path()), (std::vector<std::string>{"m.pgm", "m.png", "m.yaml"}));
  EXPECT_EQ(readFile(dir.file("m.yaml")), old_yaml);
  EXPECT_TRUE(loadMap(dir.file("m.yaml")).ok());
}

}  // namespace
}  // namespace lidarmap::io
