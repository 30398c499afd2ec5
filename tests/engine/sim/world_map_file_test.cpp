#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/pgm_image.h"
#include "sim/world.h"

namespace lidarmap::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A scratch folder for one test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ =
        fs::temp_directory_path() / (std::string("lidarmap_sim_") + info->test_suite_name() + "_" +
                                     info->name() + "_" + std::to_string(std::random_device{}()));
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& bytes) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }

 private:
  fs::path path_;
};

// A P5 image with the given rows (row 0 = top), maxval 255.
std::string p5(const std::vector<std::vector<uint8_t>>& rows) {
  std::string s = "P5\n# made by the test\n" + std::to_string(rows[0].size()) + " " +
                  std::to_string(rows.size()) + "\n255\n";
  for (const auto& r : rows) s.append(r.begin(), r.end());
  return s;
}

std::string mapYaml(const std::string& image, const std::string& extra = "") {
  return "image: " + image +
         "\nresolution: 0.5\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
         "free_thresh: 0.196\n" +
         extra;
}

// 10 x 6 pixels of 0.5 m with the lower-left corner at (-1, -2): x in [-1, 4], y in [-2, 1].
// Column 7 (x in [2.5, 3]) is a black wall; pixel (col 3, row 0) is black, i.e. the cell
// x in [0.5, 1], y in [0.5, 1] (image row 0 is the top of the map).
std::vector<std::vector<uint8_t>> testRaster() {
  std::vector<std::vector<uint8_t>> rows(6, std::vector<uint8_t>(10, 254));
  for (auto& r : rows) r[7] = 0;
  rows[0][3] = 0;
  rows[2][1] = 205;  // unknown: not an obstacle
  return rows;
}

void expectThrowsWith(const std::string& yaml_path, const std::string& word) {
  try {
    World::fromMapFile(yaml_path);
    ADD_FAILURE() << "no exception for " << yaml_path;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos)
        << "message: " << e.what() << " (wanted '" << word << "')";
  }
}

TEST(WorldMapFileTest, RasterRaycastStopsAtTheFirstOccupiedCell) {
  ScratchDir dir;
  dir.write("m.pgm", p5(testRaster()));
  const World w = World::fromMapFile(dir.write("m.yaml", mapYaml("m.pgm")));
  const Bounds b = w.bounds();
  EXPECT_DOUBLE_EQ(b.min_x, -1.0);
  EXPECT_DOUBLE_EQ(b.min_y, -2.0);
  EXPECT_DOUBLE_EQ(b.max_x, 4.0);
  EXPECT_DOUBLE_EQ(b.max_y, 1.0);

  EXPECT_NEAR(w.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 2.5, 1e-12);  // the wall column
  const double a = 20.0 * M_PI / 180.0;
  EXPECT_NEAR(w.raycast(0.0, 0.0, std::cos(a), std::sin(a), 20.0), 2.5 / std::cos(a), 1e-12);
  // The top-row pixel, from below and from the left.
  EXPECT_NEAR(w.raycast(0.75, -1.5, 0.0, 1.0, 20.0), 2.0, 1e-12);
  EXPECT_NEAR(w.raycast(-0.9, 0.75, 1.0, 0.0, 20.0), 1.4, 1e-12);
  // From the right of the wall towards -x: the far side of the wall column.
  EXPECT_NEAR(w.raycast(3.75, -1.0, -1.0, 0.0, 20.0), 0.75, 1e-12);
  // Unknown cells are passed through; leaving the raster is a miss.
  EXPECT_EQ(w.raycast(-0.25, 0.25, 0.0, -1.0, 20.0), kInf);
  EXPECT_EQ(w.raycast(0.0, 0.0, -1.0, 0.0, 20.0), kInf);
  EXPECT_EQ(w.raycast(0.0, 0.0, 1.0, 0.0, 2.4), kInf);  // max_range
  // Inside an occupied cell, and from outside the raster.
  EXPECT_EQ(w.raycast(2.75, 0.0, 1.0, 0.0, 20.0), 0.0);
  EXPECT_NEAR(w.raycast(-5.0, -1.0, 1.0, 0.0, 20.0), 7.5, 1e-12);
}

TEST(WorldMapFileTest, PlainPgmAndNegateAndModes) {
  ScratchDir dir;
  // P2, 3 x 1, maxval 100: values 0 (black), 50, 100 (white).
  dir.write("p2.pgm", "P2\n# plain\n3 1\n100\n0 50\n100\n");
  const World w = World::fromMapFile(dir.write("a.yaml", mapYaml("p2.pgm")));
  // Row 0 is y in [-2, -1.5]; pixel 0 (x in [-1, -0.5]) is the only obstacle.
  EXPECT_NEAR(w.raycast(0.5, -1.75, -1.0, 0.0, 20.0), 1.0, 1e-12);
  std::string negated = mapYaml("p2.pgm");
  negated.replace(negated.find("negate: 0"), 9, "negate: 1");
  const World neg = World::fromMapFile(dir.write("b.yaml", negated));
  // Negated: white is occupied; from the left the first obstacle is pixel 2, x in [0, 0.5].
  EXPECT_NEAR(neg.raycast(-2.0, -1.75, 1.0, 0.0, 20.0), 2.0, 1e-12);
  // Trinary and scale modes threshold the same way; raw reads percent occupancy.
  const World scale = World::fromMapFile(dir.write("c.yaml", mapYaml("p2.pgm", "mode: scale\n")));
  EXPECT_NEAR(scale.raycast(0.5, -1.75, -1.0, 0.0, 20.0), 1.0, 1e-12);
  const World raw = World::fromMapFile(dir.write("d.yaml", mapYaml("p2.pgm", "mode: raw\n")));
  // raw: 0 is free, 50 is below 65 %, 100 is occupied.
  EXPECT_NEAR(raw.raycast(-2.0, -1.75, 1.0, 0.0, 20.0), 2.0, 1e-12);
}

// The traversal against a brute-force box intersection over every occupied cell.
TEST(WorldMapFileTest, RasterTraversalMatchesBruteForce) {
  ScratchDir dir;
  constexpr int kW = 40, kH = 30;
  std::mt19937 rng(3);
  std::vector<std::vector<uint8_t>> rows(kH, std::vector<uint8_t>(kW, 254));
  for (auto& r : rows)
    for (auto& v : r) v = (rng() % 10 == 0) ? 0 : 254;
  dir.write("r.pgm", p5(rows));
  const std::string yaml =
      "image: r.pgm\nresolution: 0.05\norigin: [-1.0, -0.75, 0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const World w = World::fromMapFile(dir.write("r.yaml", yaml));

  auto brute = [&](double ox, double oy, double dx, double dy) {
    double best = kInf;
    for (int row = 0; row < kH; ++row) {
      for (int col = 0; col < kW; ++col) {
        if (rows[row][col] != 0) continue;
        const double x0 = -1.0 + col * 0.05, y0 = -0.75 + (kH - 1 - row) * 0.05;
        double tmin = 0.0, tmax = kInf;
        bool miss = false;
        for (auto [o, d, lo] : {std::tuple{ox, dx, x0}, std::tuple{oy, dy, y0}}) {
          if (d == 0.0) {
            if (o < lo || o > lo + 0.05) miss = true;
            continue;
          }
          double ta = (lo - o) / d, tb = (lo + 0.05 - o) / d;
          if (ta > tb) std::swap(ta, tb);
          tmin = std::max(tmin, ta);
          tmax = std::min(tmax, tb);
        }
        if (!miss && tmin <= tmax) best = std::min(best, tmin);
      }
    }
    return best;
  };
  std::uniform_real_distribution<double> x(-1.5, 1.5), y(-1.0, 1.0), ang(-M_PI, M_PI);
  int hits = 0;
  for (int k = 0; k < 1000; ++k) {
    const double ox = x(rng), oy = y(rng), a = ang(rng);
    const double expected = brute(ox, oy, std::cos(a), std::sin(a));
    const double got = w.raycast(ox, oy, std::cos(a), std::sin(a), kInf);
    if (std::isinf(expected)) {
      ASSERT_EQ(got, kInf) << k;
    } else {
      ASSERT_NEAR(got, expected, 1e-9) << k;
      ++hits;
    }
  }
  EXPECT_GT(hits, 500);
}

TEST(WorldMapFileTest, RotatedOriginRotatesTheRaster) {
  ScratchDir dir;
  // One black pixel at the lower-left corner of a 4 x 4 map of 1 m pixels, yaw 90 deg: the
  // pixel covers x in [-1, 0], y in [0, 1] in the world.
  std::vector<std::vector<uint8_t>> rows(4, std::vector<uint8_t>(4, 254));
  rows[3][0] = 0;
  dir.write("q.pgm", p5(rows));
  const World w = World::fromMapFile(
      dir.write("q.yaml",
                "image: q.pgm\nresolution: 1.0\norigin: [0.0, 0.0, 1.5707963267948966]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n"));
  EXPECT_NEAR(w.raycast(-0.5, 3.0, 0.0, -1.0, 20.0), 2.0, 1e-9);
  EXPECT_NEAR(w.raycast(-3.0, 0.5, 1.0, 0.0, 20.0), 2.0, 1e-9);
  const Bounds b = w.bounds();
  EXPECT_NEAR(b.min_x, -4.0, 1e-9);
  EXPECT_NEAR(b.max_x, 0.0, 1e-9);
  EXPECT_NEAR(b.min_y, 0.0, 1e-9);
  EXPECT_NEAR(b.max_y, 4.0, 1e-9);
}

TEST(WorldMapFileTest, LoadsTurtlebot3Map) {
  const std::string path =
      std::string(LIDARMAP_SHARED_DIR) + "/data/maps/turtlebot3_navigation2_map/map.yaml";
  const World w = World::fromSpec(path);
  const Bounds b = w.bounds();
  // 384 x 384 pixels of 0.05 m from the origin [-10, -10].
  EXPECT_NEAR(b.min_x, -10.0, 1e-9);
  EXPECT_NEAR(b.min_y, -10.0, 1e-9);
  EXPECT_NEAR(b.max_x, -10.0 + 384 * 0.05, 1e-9);
  EXPECT_NEAR(b.max_y, -10.0 + 384 * 0.05, 1e-9);
  EXPECT_TRUE(w.segments().empty());
  // (-2, -0.5) is free floor inside the arena's hexagonal wall: every beam hits something, and
  // distances land on the 5 cm grid's boundaries.
  int finite = 0;
  for (int k = 0; k < 360; ++k) {
    const double a = k * M_PI / 180.0;
    const double r = w.raycast(-2.0, -0.5, std::cos(a), std::sin(a), 20.0);
    if (std::isfinite(r)) {
      ++finite;
      EXPECT_GT(r, 0.05);
      EXPECT_LT(r, 6.0);
    }
  }
  EXPECT_EQ(finite, 360);
  // Straight ahead along +x from (-2, -0.5): the first hit is at a cell boundary x = -10 + 0.05 k.
  const double r = w.raycast(-2.0, -0.5, 1.0, 0.0, 20.0);
  const double k = (-2.0 + r + 10.0) / 0.05;
  EXPECT_NEAR(k, std::round(k), 1e-6);
}

TEST(WorldMapFileTest, LoadsDepotMapWithModeKey) {
  const World w =
      World::fromMapFile(std::string(LIDARMAP_SHARED_DIR) + "/data/maps/nav2_depot/depot.yaml");
  const Bounds b = w.bounds();
  EXPECT_NEAR(b.max_x - b.min_x, 604 * 0.05, 1e-9);
  EXPECT_NEAR(b.max_y - b.min_y, 307 * 0.05, 1e-9);
  EXPECT_NEAR(b.min_x, -7.14, 1e-9);
  EXPECT_NEAR(b.min_y, -7.83, 1e-9);
}

TEST(WorldMapFileTest, BadFilesThrowReadableErrors) {
  ScratchDir dir;
  dir.write("ok.pgm", p5(testRaster()));
  expectThrowsWith("/nonexistent/dir/map.yaml", "cannot open");
  expectThrowsWith(dir.write("bad.yaml", "image: [unclosed\nresolution: 0.05\n"), "malformed YAML");
  expectThrowsWith(dir.write("list.yaml", "- 1\n- 2\n"), "malformed YAML");
  expectThrowsWith(dir.write("noimage.yaml",
                             "resolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                             "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                   "missing key 'image'");
  std::string y = mapYaml("ok.pgm");
  expectThrowsWith(dir.write("res0.yaml", std::string(y).replace(y.find("0.5\n"), 3, "0")),
                   "resolution");
  expectThrowsWith(dir.write("resneg.yaml", std::string(y).replace(y.find("0.5\n"), 3, "-1")),
                   "resolution");
  expectThrowsWith(dir.write("restxt.yaml", std::string(y).replace(y.find("0.5\n"), 3, "abc")),
                   "resolution");
  expectThrowsWith(
      dir.write("origin.yaml", std::string(y).replace(y.find("[-1.0, -2.0, 0.0]"), 17, "[1, 2]")),
      "origin");
  expectThrowsWith(dir.write("unknown.yaml", mapYaml("ok.pgm", "colour: red\n")), "colour");
  expectThrowsWith(dir.write("mode.yaml", mapYaml("ok.pgm", "mode: fancy\n")), "mode");
  expectThrowsWith(dir.write("noimg.yaml", mapYaml("missing.pgm")), "missing.pgm");
  expectThrowsWith(dir.write("noimg2.yaml", mapYaml("missing.pgm")), "cannot open");

  dir.write("png.png", std::string("\x89PNG\r\n\x1a\n", 8) + std::string(32, '\0'));
  expectThrowsWith(dir.write("png.yaml", mapYaml("png.png")), "PNG");
  dir.write("ppm.pgm", "P6\n2 2\n255\n" + std::string(12, '\0'));
  expectThrowsWith(dir.write("ppm.yaml", mapYaml("ppm.pgm")), "P6");
  dir.write("short.pgm", "P5\n10 6\n255\n" + std::string(59, '\0'));
  expectThrowsWith(dir.write("short.yaml", mapYaml("short.pgm")), "truncated");
  dir.write("zero.pgm", "P5\n0 6\n255\n");
  expectThrowsWith(dir.write("zero.yaml", mapYaml("zero.pgm")), "size");
  dir.write("wide.pgm", "P5\n20000 20000\n255\n");
  expectThrowsWith(dir.write("wide.yaml", mapYaml("wide.pgm")), "too large");
  dir.write("deep.pgm", "P5\n2 2\n65535\n" + std::string(8, '\0'));
  expectThrowsWith(dir.write("deep.yaml", mapYaml("deep.pgm")), "maxval");
  dir.write("p2short.pgm", "P2\n3 2\n255\n1 2 3 4\n");
  expectThrowsWith(dir.write("p2short.yaml", mapYaml("p2short.pgm")), "truncated");
}

TEST(WorldMapFileTest, PgmParserSkipsCommentsAndKeepsRowOrder) {
  const PgmImage img = parsePgm("P5 # c1\n# c2\n3 # c3\n2\n255\n\x01\x02\x03\x04\x05\x06", "t");
  ASSERT_EQ(img.width, 3);
  ASSERT_EQ(img.height, 2);
  EXPECT_EQ(img.at(0, 0), 1);
  EXPECT_EQ(img.at(2, 1), 6);
  const PgmImage p2 = parsePgm("P2\n2 2\n15\n0 15\n7 3", "t");
  EXPECT_EQ(p2.maxval, 15);
  EXPECT_EQ(p2.at(1, 0), 15);
  EXPECT_EQ(p2.at(0, 1), 7);
  EXPECT_THROW(parsePgm("P2\n2 1\n15\n0 16", "t"), std::runtime_error);  // above maxval
}

}  // namespace
}  // namespace lidarmap::sim
