#include "sim/clearance_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/world.h"

namespace lidarmap::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();

double pointSegment(double x, double y, const Segment& s) {
  const double ex = s.x1 - s.x0, ey = s.y1 - s.y0, l2 = ex * ex + ey * ey;
  const double u = l2 > 0.0 ? std::clamp(((x - s.x0) * ex + (y - s.y0) * ey) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(s.x0 + u * ex - x, s.y0 + u * ey - y);
}

// The exact distance from (x, y) to the obstacles of a world without a raster, the fence of the
// grid's box included (the grid frame is the world frame then).
double exactDistance(const World& w, const ClearanceGrid& g, double x, double y) {
  const GridFrame& f = g.frame();
  double d = std::min({x - f.x0, f.x0 + f.nx * f.cell - x, y - f.y0, f.y0 + f.ny * f.cell - y});
  for (const Segment& s : w.segments()) d = std::min(d, pointSegment(x, y, s));
  for (const Circle& c : w.circles())
    d = std::min(d, std::max(0.0, std::hypot(x - c.cx, y - c.cy) - c.r));
  return std::max(d, 0.0);
}

// A scratch folder for one test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / (std::string("lidarmap_clearance_") + info->name() + "_" +
                                         std::to_string(std::random_device{}()));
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

// The bound never exceeds the true distance, and is at most (cell + pixel) * sqrt(2) below it.
TEST(ClearanceGridTest, BoundsTheDistanceToSegmentsAndCircles) {
  const World lab = World::builtin("lab");
  const ClearanceGrid g(lab, 0.1);
  EXPECT_DOUBLE_EQ(g.cellSize(), 0.1);
  const double loose = (0.1 + 0.05) * std::sqrt(2.0) + 1e-9;
  const GridFrame& f = g.frame();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(f.x0, f.x0 + f.nx * f.cell);
  std::uniform_real_distribution<double> uy(f.y0, f.y0 + f.ny * f.cell);
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double x = ux(rng), y = uy(rng);
    const double exact = exactDistance(lab, g, x, y);
    const double bound = g.clearanceAt(x, y);
    ASSERT_LE(bound, exact + 1e-9) << "at (" << x << ", " << y << ")";
    ASSERT_GE(bound, exact - loose) << "at (" << x << ", " << y << ")";
    worst = std::max(worst, exact - bound);
  }
  RecordProperty("worst_underestimate_mm", static_cast<int>(worst * 1000.0));
  // Inside a table leg, and outside the grid.
  const Circle& leg = lab.circles().front();
  EXPECT_EQ(g.clearanceAt(leg.cx, leg.cy), 0.0);
  EXPECT_EQ(g.clearanceAt(-100.0, 0.0), 0.0);
  int i = 0, j = 0;
  EXPECT_FALSE(g.cellOf(-100.0, 0.0, i, j));
  ASSERT_TRUE(g.cellOf(0.0, 0.0, i, j));
  double cx, cy;
  g.cellCentre(i, j, cx, cy);
  EXPECT_LE(std::abs(cx), 0.05 + 1e-12);
  EXPECT_LE(std::abs(cy), 0.05 + 1e-12);
}

// What segmentClear accepts keeps the clearance at every point (checked exactly, densely).
TEST(ClearanceGridTest, ClearSegmentsKeepTheClearance) {
  const World lab = World::builtin("lab");
  const ClearanceGrid g(lab, 0.1);
  EXPECT_TRUE(g.segmentClear(-0.5, 0.0, 0.0, 0.0, 0.3));
  EXPECT_FALSE(g.segmentClear(0.0, 0.0, 0.0, 4.7, 0.1));      // through the lab's north wall
  EXPECT_FALSE(g.segmentClear(0.0, 0.0, -100.0, 0.0, 0.01));  // leaves the grid
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-9.0, 16.0), uy(-3.5, 5.7), step(-3.0, 3.0);
  int accepted = 0;
  for (int k = 0; k < 3000; ++k) {
    const double x0 = ux(rng), y0 = uy(rng), x1 = x0 + step(rng), y1 = y0 + step(rng);
    if (!g.segmentClear(x0, y0, x1, y1, 0.3)) continue;
    ++accepted;
    for (int s = 0; s <= 200; ++s) {
      const double u = s / 200.0;
      const double x = x0 + u * (x1 - x0), y = y0 + u * (y1 - y0);
      ASSERT_GE(exactDistance(lab, g, x, y), 0.3) << "segment " << k << " at " << u;
    }
  }
  EXPECT_GT(accepted, 300);
}

// A map world: occupied and unknown pixels and everything outside the image are obstacles for
// the planner (the beams pass unknown pixels). Checked against the exact distance to the
// blocked pixel squares, with the map's origin rotated too.
TEST(ClearanceGridTest, MapWorldsBlockUnknownSpaceAndTheEdge) {
  constexpr int kW = 40, kH = 30;  // pixels of 0.05 m: 2 m x 1.5 m
  constexpr double kRes = 0.05;
  std::vector<std::vector<uint8_t>> rows(kH, std::vector<uint8_t>(kW, 254));  // row 0 = top
  for (int r = 5; r < 9; ++r)
    for (int c = 10; c < 14; ++c)
      rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = 0;
  for (int r = 18; r < 24; ++r)
    for (int c = 25; c < 31; ++c)
      rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = 205;
  std::string pgm = "P5\n" + std::to_string(kW) + " " + std::to_string(kH) + "\n255\n";
  for (const auto& r : rows) pgm.append(r.begin(), r.end());
  ScratchDir dir;
  dir.write("m.pgm", pgm);

  for (const double yaw : {0.0, 0.3}) {
    SCOPED_TRACE("yaw " + std::to_string(yaw));
    const double ox = -1.0, oy = -0.5;
    const World w = World::fromMapFile(dir.write(
        "m.yaml", "image: m.pgm\nresolution: 0.05\norigin: [-1.0, -0.5, " + std::to_string(yaw) +
                      "]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"));
    const ClearanceGrid g(w, 0.1);
    EXPECT_DOUBLE_EQ(g.cellSize(), 0.1);
    EXPECT_EQ(g.nx(), kW / 2);
    EXPECT_EQ(g.ny(), kH / 2);
    const double loose = (0.1 + kRes) * std::sqrt(2.0) + 1e-9;
    // The exact distance, in the raster frame, to the blocked squares and the image's edge.
    auto exact = [&](double lx, double ly) {
      if (lx < 0.0 || ly < 0.0 || lx > kW * kRes || ly > kH * kRes) return 0.0;
      double d = std::min({lx, kW * kRes - lx, ly, kH * kRes - ly});
      for (int r = 0; r < kH; ++r) {
        for (int c = 0; c < kW; ++c) {
          if (rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] == 254) continue;
          const double x0 = c * kRes, y0 = (kH - 1 - r) * kRes;
          const double ex = std::max({x0 - lx, 0.0, lx - x0 - kRes});
          const double ey = std::max({y0 - ly, 0.0, ly - y0 - kRes});
          d = std::min(d, std::hypot(ex, ey));
        }
      }
      return d;
    };
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> ulx(-0.1, kW * kRes + 0.1), uly(-0.1, kH * kRes + 0.1);
    for (int k = 0; k < 3000; ++k) {
      const double lx = ulx(rng), ly = uly(rng);
      const double x = ox + std::cos(yaw) * lx - std::sin(yaw) * ly;
      const double y = oy + std::sin(yaw) * lx + std::cos(yaw) * ly;
      const double d = exact(lx, ly);
      const double bound = g.clearanceAt(x, y);
      ASSERT_LE(bound, d + 1e-9) << "raster (" << lx << ", " << ly << ")";
      ASSERT_GE(bound, d - loose) << "raster (" << lx << ", " << ly << ")";
    }
    // The middle of the unknown block: blocked for the planner, but beams pass it.
    const double lx = 28 * kRes, ly = (kH - 21) * kRes;
    const double x = ox + std::cos(yaw) * lx - std::sin(yaw) * ly;
    const double y = oy + std::sin(yaw) * lx + std::cos(yaw) * ly;
    EXPECT_EQ(g.clearanceAt(x, y), 0.0);
    EXPECT_GT(w.raycast(x, y, std::cos(yaw), std::sin(yaw), 0.5), 0.1);
  }
}

TEST(ClearanceGridTest, RejectsABadCellSize) {
  EXPECT_THROW(ClearanceGrid(World::builtin("room"), 0.0), std::invalid_argument);
  EXPECT_THROW(ClearanceGrid(World::builtin("room"), kInf), std::invalid_argument);
}

}  // namespace
}  // namespace lidarmap::sim
