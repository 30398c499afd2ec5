#include "sim/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>

namespace lidarmap::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Brute-force references, written independently of world.cpp: the ray point o + t*d solved
// against each item.
double bruteSegment(double ox, double oy, double dx, double dy, const Segment& s) {
  // Solve [d, -e] [t u]^T = p0 - o by Cramer's rule.
  const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
  const double det = dx * (-ey) - (-ex) * dy;
  if (det == 0.0) return kInf;
  const double rx = s.x0 - ox, ry = s.y0 - oy;
  const double t = (rx * (-ey) - (-ex) * ry) / det;
  const double u = (dx * ry - dy * rx) / det;
  return (t >= 0.0 && u >= 0.0 && u <= 1.0) ? t : kInf;
}

double bruteCircle(double ox, double oy, double dx, double dy, const Circle& c) {
  const double px = c.cx - ox, py = c.cy - oy;
  if (px * px + py * py <= c.r * c.r) return 0.0;
  const double along = px * dx + py * dy;  // closest approach
  if (along <= 0.0) return kInf;
  const double off2 = px * px + py * py - along * along;
  if (off2 > c.r * c.r) return kInf;
  return along - std::sqrt(c.r * c.r - off2);
}

double bruteRaycast(const World& w, double ox, double oy, double dx, double dy, double max_range) {
  double best = kInf;
  for (const Segment& s : w.segments()) best = std::min(best, bruteSegment(ox, oy, dx, dy, s));
  for (const Circle& c : w.circles()) best = std::min(best, bruteCircle(ox, oy, dx, dy, c));
  return best <= max_range ? best : kInf;
}

TEST(WorldTest, RaycastHitsSegmentAtExactDistance) {
  World w;
  w.addSegment({2.0, -1.0, 2.0, 1.0});
  EXPECT_DOUBLE_EQ(w.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 2.0);
  const double a = 20.0 * M_PI / 180.0;
  EXPECT_NEAR(w.raycast(0.0, 0.0, std::cos(a), std::sin(a), 20.0), 2.0 / std::cos(a), 1e-12);
  // From another origin, towards -x.
  EXPECT_DOUBLE_EQ(w.raycast(5.5, 0.5, -1.0, 0.0, 20.0), 3.5);
  // The segment's end point is hit; just past it is a miss.
  EXPECT_NEAR(w.raycast(0.0, 0.0, 2.0, 1.0, 20.0), std::hypot(2.0, 1.0), 1e-12);
  EXPECT_EQ(w.raycast(0.0, 0.0, 2.0, 1.001, 20.0), kInf);
}

TEST(WorldTest, RaycastHitsCircleAtExactDistance) {
  World w;
  w.addCircle({3.0, 0.0, 0.5});
  EXPECT_DOUBLE_EQ(w.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 2.5);
  // Off-centre: the chord half-length is sqrt(0.5^2 - 0.3^2) = 0.4.
  EXPECT_NEAR(w.raycast(0.0, 0.3, 1.0, 0.0, 20.0), 2.6, 1e-12);
  EXPECT_EQ(w.raycast(0.0, 0.51, 1.0, 0.0, 20.0), kInf);
  // A 40 mm table leg seen from 5 m.
  World leg;
  leg.addCircle({5.0, 0.0, 0.02});
  EXPECT_NEAR(leg.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 4.98, 1e-12);
}

TEST(WorldTest, RaycastMissesReturnInfinity) {
  World w;
  w.addSegment({2.0, -1.0, 2.0, 1.0});
  w.addCircle({-3.0, 0.0, 0.5});
  EXPECT_EQ(w.raycast(0.0, 0.0, 0.0, 1.0, 20.0), kInf);   // sideways
  EXPECT_EQ(w.raycast(0.0, 0.0, 1.0, 0.0, 1.99), kInf);   // beyond max_range
  EXPECT_EQ(w.raycast(0.0, 0.0, 0.0, -1.0, kInf), kInf);  // unbounded, nothing there
  EXPECT_EQ(w.raycast(0.0, 5.0, 1.0, 0.0, 20.0), kInf);   // passes above the segment
  World line;
  line.addSegment({0.0, 1.0, 10.0, 1.0});
  EXPECT_EQ(line.raycast(0.0, 1.0, 1.0, 0.0, 20.0), kInf);  // along it: grazing, no echo
  World empty;
  EXPECT_EQ(empty.raycast(0.0, 0.0, 1.0, 0.0, 20.0), kInf);
}

TEST(WorldTest, RaycastReturnsNearestOfSeveralAndNormalisesDirection) {
  World w;
  w.addSegment({4.0, -1.0, 4.0, 1.0});
  w.addCircle({3.0, 0.0, 0.25});
  w.addSegment({6.0, -1.0, 6.0, 1.0});
  EXPECT_DOUBLE_EQ(w.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 2.75);
  EXPECT_DOUBLE_EQ(w.raycast(0.0, 0.0, 7.0, 0.0, 20.0), 2.75);  // direction scaled
  EXPECT_EQ(w.raycast(0.0, 0.0, 0.0, 0.0, 20.0), kInf);         // no direction
}

TEST(WorldTest, ExtraCirclesAreHitAndStartingInsideIsZero) {
  World w;
  w.addSegment({4.0, -1.0, 4.0, 1.0});
  const std::vector<Circle> people{{2.0, 0.0, 0.06}};
  EXPECT_DOUBLE_EQ(w.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 4.0);
  EXPECT_NEAR(w.raycast(0.0, 0.0, 1.0, 0.0, 20.0, people), 1.94, 1e-12);
  EXPECT_EQ(w.raycast(2.0, 0.0, 1.0, 0.0, 20.0, people), 0.0);
}

TEST(WorldTest, GridIndexMatchesBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-30.0, 30.0), len(0.05, 4.0), ang(-M_PI, M_PI);
  World w;
  for (int k = 0; k < 3000; ++k) {
    const double x = pos(rng), y = pos(rng), a = ang(rng), l = len(rng);
    w.addSegment({x, y, x + l * std::cos(a), y + l * std::sin(a)});
  }
  // Axis-aligned walls on cell-ish boundaries are the awkward case for a grid.
  for (int k = -30; k <= 30; k += 3) {
    w.addSegment({static_cast<double>(k), -30.0, static_cast<double>(k), -20.0});
    w.addSegment({-30.0, static_cast<double>(k), -20.0, static_cast<double>(k)});
  }
  std::uniform_real_distribution<double> rad(0.01, 0.3);
  for (int k = 0; k < 300; ++k) w.addCircle({pos(rng), pos(rng), rad(rng)});

  int hits = 0;
  for (int k = 0; k < 3000; ++k) {
    // Some rays start outside the world's box.
    const double ox = 1.3 * pos(rng), oy = 1.3 * pos(rng), a = ang(rng);
    const double max_range = (k % 3 == 0) ? kInf : 20.0;
    const double dx = std::cos(a), dy = std::sin(a);
    const double expected = bruteRaycast(w, ox, oy, dx, dy, max_range);
    const double got = w.raycast(ox, oy, dx, dy, max_range);
    if (std::isinf(expected)) {
      ASSERT_EQ(got, kInf) << "ray " << k;
    } else {
      ASSERT_NEAR(got, expected, 1e-9) << "ray " << k;
      ++hits;
    }
  }
  EXPECT_GT(hits, 1000);
}

TEST(WorldTest, CopiesAndEditsKeepTheIndexConsistent) {
  World a;
  a.addSegment({2.0, -1.0, 2.0, 1.0});
  EXPECT_DOUBLE_EQ(a.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 2.0);  // builds the index
  World b = a;
  b.addSegment({1.0, -1.0, 1.0, 1.0});
  EXPECT_DOUBLE_EQ(b.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 1.0);
  EXPECT_DOUBLE_EQ(a.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 2.0);
  // A segment far outside the old index's box.
  a.addSegment({-50.0, -1.0, -50.0, 1.0});
  EXPECT_DOUBLE_EQ(a.raycast(0.0, 0.0, -1.0, 0.0, kInf), 50.0);
  World c(std::move(b));
  EXPECT_DOUBLE_EQ(c.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 1.0);
  c = a;
  EXPECT_DOUBLE_EQ(c.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 2.0);
  EXPECT_EQ(c.segments().size(), 2u);
}

// The index is built by whichever raycast comes first; several threads may race to it.
TEST(WorldTest, ConcurrentRaycastsOnAFreshWorldAgree) {
  const World lab = World::builtin("lab");  // no raycast yet: no index
  std::vector<double> results[4];
  std::vector<std::thread> threads;
  for (auto& out : results) {
    threads.emplace_back([&lab, &out] {
      for (int i = 0; i < 541; ++i) {
        const double a = i * M_PI / 270.0;
        out.push_back(lab.raycast(0.0, 0.0, std::cos(a), std::sin(a), 20.0));
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (const auto& out : results) EXPECT_EQ(out, results[0]);
}

TEST(WorldTest, PolylineAndRectangleAddSegments) {
  World w;
  w.addRectangle(-1.0, -2.0, 4.0, 3.0);
  EXPECT_EQ(w.segments().size(), 4u);
  const Bounds b = w.bounds();
  EXPECT_DOUBLE_EQ(b.min_x, -1.0);
  EXPECT_DOUBLE_EQ(b.min_y, -2.0);
  EXPECT_DOUBLE_EQ(b.max_x, 3.0);
  EXPECT_DOUBLE_EQ(b.max_y, 1.0);
  EXPECT_DOUBLE_EQ(w.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 3.0);
  EXPECT_DOUBLE_EQ(w.raycast(0.0, 0.0, 0.0, -1.0, 20.0), 2.0);
  w.addPolyline({0, 0, 1, 0, 1, 1}, false);
  EXPECT_EQ(w.segments().size(), 6u);
  w.addPolyline({0, 0, 1, 0, 1, 1}, true);
  EXPECT_EQ(w.segments().size(), 9u);
  EXPECT_THROW(w.addPolyline({0, 0, 1}, false), std::invalid_argument);
}

TEST(WorldTest, BuiltinNamesAndUnknownNameListsThem) {
  const std::vector<std::string> names = World::builtinNames();
  EXPECT_EQ(names, (std::vector<std::string>{"lab", "corridor", "wall", "room", "office", "loop"}));
  for (const std::string& n : names) EXPECT_EQ(World::builtin(n).name(), n);
  try {
    World::builtin("moon");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("moon"), std::string::npos) << msg;
    for (const std::string& n : names) EXPECT_NE(msg.find(n), std::string::npos) << msg;
  }
  EXPECT_EQ(World::fromSpec("room").segments().size(), 4u);
}

// From the origin (the default pose) every direction meets a wall within the LMS100's 20 m, and
// nothing is closer than 0.5 m (its minimum range).
TEST(WorldTest, BuiltinWorldsEncloseTheOrigin) {
  for (const std::string name : {"lab", "corridor", "room"}) {
    const World w = World::builtin(name);
    for (int k = 0; k < 720; ++k) {
      const double a = k * M_PI / 360.0;
      const double r = w.raycast(0.0, 0.0, std::cos(a), std::sin(a), 20.0);
      ASSERT_TRUE(std::isfinite(r)) << name << " beam " << k;
      ASSERT_GE(r, 0.5) << name << " beam " << k;
    }
  }
}

TEST(WorldTest, WallWorldIsOneMetreAhead) {
  const World w = World::builtin("wall");
  ASSERT_EQ(w.segments().size(), 1u);
  EXPECT_TRUE(w.circles().empty());
  EXPECT_DOUBLE_EQ(w.raycast(0.0, 0.0, 1.0, 0.0, 20.0), 1.0);
  EXPECT_NEAR(w.raycast(0.0, 0.0, 1.0, 1.0, 20.0), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(w.raycast(0.0, 0.0, -1.0, 0.0, 20.0), kInf);
}

TEST(WorldTest, LabHasDoorwayCorridorAndTableLegs) {
  const World w = World::builtin("lab");
  int legs = 0;
  for (const Circle& c : w.circles()) legs += std::abs(c.r - 0.020) < 1e-12 ? 1 : 0;
  EXPECT_GE(legs, 24);
  const Bounds b = w.bounds();
  EXPECT_NEAR(b.max_x - b.min_x, 25.0, 1e-9);  // the corridor's length
  // The lab is 10 m x 7 m: along the south lane from wall to wall, and across at x = -0.9.
  EXPECT_NEAR(w.raycast(-1.0, -1.9, -1.0, 0.0, 20.0) + w.raycast(-1.0, -1.9, 1.0, 0.0, 20.0), 10.0,
              1e-9);
  EXPECT_NEAR(w.raycast(-0.9, 0.0, 0.0, 1.0, 20.0) + w.raycast(-0.9, 0.0, 0.0, -1.0, 20.0), 7.0,
              1e-9);
  // Through the doorway's middle the beam crosses the corridor to its far wall at y = 5.7;
  // beside the doorway it stops at the lab wall (y = 3.5).
  EXPECT_NEAR(w.raycast(5.45, 2.3, 0.0, 1.0, 20.0), 3.4, 1e-9);
  EXPECT_NEAR(w.raycast(4.5, 2.3, 0.0, 1.0, 20.0), 1.2, 1e-9);
  // The corridor is 2 m wide and closed at both ends.
  EXPECT_NEAR(w.raycast(-8.0, 4.7, 0.0, 1.0, 20.0) + w.raycast(-8.0, 4.7, 0.0, -1.0, 20.0), 2.0,
              1e-9);
  EXPECT_NEAR(w.raycast(-8.0, 4.7, -1.0, 0.0, 20.0), 1.0, 1e-9);
  EXPECT_NEAR(w.raycast(15.0, 4.7, 1.0, 0.0, 20.0), 1.0, 1e-9);
}

// The loop: a ring corridor 2 m wide whose long legs are 66 m outside, plain but for one alcove
// 1 m wide and 0.5 m deep in the outer wall of each long leg; from between an alcove and the far
// corner nothing ahead is within the LMS100's 20 m, and only the side walls are seen.
TEST(WorldTest, LoopIsARingCorridorWithLongPlainLegs) {
  const World w = World::builtin("loop");
  EXPECT_EQ(w.segments().size(), 16u);  // 12 of the outer wall with its alcoves, 4 of the block
  EXPECT_TRUE(w.circles().empty());
  const Bounds b = w.bounds();
  EXPECT_DOUBLE_EQ(b.max_x - b.min_x, 66.0);
  EXPECT_DOUBLE_EQ(b.max_y - b.min_y, 19.0);  // 18 m and the two alcoves
  EXPECT_DOUBLE_EQ(w.raycast(0.0, 0.0, 0.0, 1.0, 20.0) + w.raycast(0.0, 0.0, 0.0, -1.0, 20.0), 2.0);
  // The alcoves: 0.5 m deeper across the corridor there.
  EXPECT_DOUBLE_EQ(w.raycast(-7.0, 0.0, 0.0, -1.0, 20.0), 1.5);
  EXPECT_DOUBLE_EQ(w.raycast(4.0, 16.0, 0.0, 1.0, 20.0), 1.5);
  // Along the centre lines between an alcove and the far corner: no wall within 20 m ahead.
  for (const double x : {-5.0, 0.0, 12.9}) {
    EXPECT_EQ(w.raycast(x, 0.0, 1.0, 0.0, 20.0), kInf) << x;
  }
  for (const double x : {2.0, -5.0, -12.9}) {
    EXPECT_EQ(w.raycast(x, 16.0, -1.0, 0.0, 20.0), kInf) << x;
  }
  EXPECT_DOUBLE_EQ(w.raycast(13.5, 0.0, 1.0, 0.0, 20.0), 19.5);
  // The short legs are 18 m outside: across the block from the south leg to the north one.
  EXPECT_DOUBLE_EQ(w.raycast(32.0, 0.0, 0.0, 1.0, 20.0), 17.0);
}

// 541 beams along a line through the lab (its speed: tests/bench/bench_scan, BM_LabRaycastScan):
// the lab is closed, so every beam hits a wall within its bounds' diagonal.
TEST(WorldTest, LabScanHitsAWallWithEveryBeam) {
  const World w = World::builtin("lab");
  const Bounds b = w.bounds();
  const double diagonal = std::hypot(b.max_x - b.min_x, b.max_y - b.min_y);
  for (int s = 0; s < 50; ++s) {
    const double x = -1.0 + 0.16 * s, y = -1.9;
    for (int i = 0; i < 541; ++i) {
      const double a = -3.0 * M_PI / 4.0 + i * M_PI / 360.0;
      const double r = w.raycast(x, y, std::cos(a), std::sin(a), 20.0);
      ASSERT_TRUE(std::isfinite(r)) << s << " " << i;
      EXPECT_GT(r, 0.0);
      EXPECT_LT(r, diagonal);
    }
  }
}

}  // namespace
}  // namespace lidarmap::sim
