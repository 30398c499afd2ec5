#include "sim/simulated_scanner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sim/clearance_grid.h"
#include "testing/test_data.h"

namespace lidarmap::sim {
namespace {

constexpr int kAhead = 270;  // beam 270 of 541 points straight ahead (-135 deg + 270 * 0.5 deg)

SimOptions noiseless(uint64_t seed = 1) {
  SimOptions o;
  o.noise = NoiseModel::none();
  o.seed = seed;
  return o;
}

SimulatedScanner wallScanner(SimOptions o, const Pose2D& at = {}) {
  return SimulatedScanner(World::builtin("wall"), RobotPath::stationary(at), o);
}

struct Stats {
  double mean, stddev;
};

// Mean and standard deviation of the beam straight ahead over `scans` scans, with the LMS100's
// 541 beams or (faster) a single beam straight ahead.
Stats aheadStats(SimulatedScanner& sim, int scans, bool all_beams = true) {
  BeamGeometry g;
  if (!all_beams) {
    g.count = 1;
    g.angle_min = 0.0;
  }
  const std::size_t beam = all_beams ? kAhead : 0;
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < scans; ++k) {
    const double r = sim.scan(static_cast<uint64_t>(k), g).scan.ranges[beam];
    sum += r;
    sum2 += r * r;
  }
  const double mean = sum / scans;
  return {mean, std::sqrt((sum2 - scans * mean * mean) / (scans - 1))};
}

TEST(SimScannerTest, WallReadsOneMetreWithoutNoise) {
  SimulatedScanner sim = wallScanner(noiseless());
  EXPECT_EQ(sim.systematicError(), 0.0);
  const BeamGeometry g;
  const SimulatedScan s = sim.scan(0, g);
  ASSERT_EQ(s.scan.ranges.size(), 541u);
  EXPECT_NEAR(s.scan.angle(kAhead), 0.0, 1e-6);
  EXPECT_NEAR(s.scan.ranges[kAhead], 1.0, 1e-6);
  // Every beam that returns reads the perpendicular distance over the cosine.
  int returns = 0;
  for (std::size_t i = 0; i < s.scan.size(); ++i) {
    if (s.scan.ranges[i] == 0.0f) continue;
    ++returns;
    const double a = g.angle_min + static_cast<double>(i) * g.angle_increment;
    EXPECT_NEAR(s.scan.ranges[i], 1.0 / std::cos(a), 1e-5) << "beam " << i;
  }
  // The 20 m wall is within range for |angle| < acos(1/20) (87.1 deg) and < atan(10) (84.3 deg).
  EXPECT_EQ(returns, 2 * 168 + 1);
  EXPECT_EQ(s.scan.validCount(), static_cast<std::size_t>(returns));
}

TEST(SimScannerTest, StatisticalErrorIsTwelveMillimetres) {
  SimOptions o;
  o.noise.fixed_systematic = true;
  o.noise.systematic = 0.0;
  SimulatedScanner sim = wallScanner(o);
  EXPECT_EQ(sim.systematicError(), 0.0);
  const Stats st = aheadStats(sim, 2000);
  EXPECT_NEAR(st.mean, 1.0, 0.001);
  EXPECT_NEAR(st.stddev, 0.012, 0.0012);
}

TEST(SimScannerTest, SystematicErrorIsDrawnPerDeviceAndReported) {
  double previous = std::numeric_limits<double>::quiet_NaN();
  bool differs = false;
  for (uint64_t seed : {1u, 2u, 3u}) {
    SimOptions o;
    o.seed = seed;
    SimulatedScanner sim = wallScanner(o);
    EXPECT_LE(std::abs(sim.systematicError()), 0.030);
    // The full 541-beam scan for the first device, one beam straight ahead for the others.
    const Stats st = aheadStats(sim, 2000, seed == 1u);
    EXPECT_LE(std::abs(st.mean - 1.0), 0.030 + 0.001);
    EXPECT_NEAR(st.mean - 1.0, sim.systematicError(), 0.001) << "seed " << seed;
    differs = differs || (sim.systematicError() != previous);
    previous = sim.systematicError();
  }
  EXPECT_TRUE(differs);
  // A fixed systematic error is used as given.
  SimOptions fixed;
  fixed.noise.fixed_systematic = true;
  fixed.noise.systematic = 0.02;
  fixed.noise.sigma = 0.0;
  SimulatedScanner sim = wallScanner(fixed);
  EXPECT_EQ(sim.systematicError(), 0.02);
  EXPECT_NEAR(sim.scan(0, {}).scan.ranges[kAhead], 1.02, 1e-6);
}

TEST(SimScannerTest, SameSeedGivesIdenticalScansInAnyOrder) {
  SimOptions o;
  o.seed = 42;
  o.people = 2;
  const World lab = World::builtin("lab");
  const RobotPath path = RobotPath::builtinFor("lab");
  SimulatedScanner a(lab, path, o), b(lab, path, o);
  const BeamGeometry g;
  const SimulatedScan a5 = a.scan(5, g);
  const SimulatedScan a900 = a.scan(900, g);
  const SimulatedScan b900 = b.scan(900, g);  // the other order
  const SimulatedScan b5 = b.scan(5, g);
  EXPECT_EQ(a5.scan.ranges, b5.scan.ranges);
  EXPECT_EQ(a5.scan.intensities, b5.scan.intensities);
  EXPECT_EQ(a900.scan.ranges, b900.scan.ranges);
  EXPECT_EQ(a900.truth.x, b900.truth.x);
  ASSERT_EQ(a900.people.size(), b900.people.size());
  for (std::size_t k = 0; k < a900.people.size(); ++k) {
    EXPECT_EQ(a900.people[k].cx, b900.people[k].cx);
    EXPECT_EQ(a900.people[k].cy, b900.people[k].cy);
  }
  // Asking again gives the same scan.
  EXPECT_EQ(a.scan(5, g).scan.ranges, a5.scan.ranges);
  EXPECT_NE(a5.scan.ranges, a.scan(6, g).scan.ranges);

  SimOptions other = o;
  other.seed = 43;
  SimulatedScanner c(lab, path, other);
  EXPECT_NE(c.scan(5, g).scan.ranges, a5.scan.ranges);
  EXPECT_NE(c.systematicError(), a.systematicError());
}

TEST(SimScannerTest, OutOfRangeAndMissesReadZero) {
  const BeamGeometry g;
  // 21.5 m from the wall: beyond range_max.
  SimulatedScanner far = wallScanner(noiseless(), {-20.5, 0.0, 0.0});
  EXPECT_EQ(far.scan(0, g).scan.ranges[kAhead], 0.0f);
  EXPECT_EQ(far.scan(0, g).scan.validCount(), 0u);
  // 0.3 m from the wall: closer than range_min.
  SimulatedScanner near = wallScanner(noiseless(), {0.7, 0.0, 0.0});
  EXPECT_EQ(near.scan(0, g).scan.ranges[kAhead], 0.0f);
  EXPECT_EQ(near.scan(0, g).scan.intensities[kAhead], 0.0f);
  // 19.9 m: still in range.
  SimulatedScanner edge = wallScanner(noiseless(), {-18.9, 0.0, 0.0});
  EXPECT_NEAR(edge.scan(0, g).scan.ranges[kAhead], 19.9, 1e-5);
  // Facing away from the wall nothing returns.
  SimulatedScanner away = wallScanner(noiseless(), {0.0, 0.0, M_PI});
  EXPECT_EQ(away.scan(0, g).scan.ranges[kAhead], 0.0f);
  // Dropouts.
  SimOptions drop = noiseless();
  drop.noise.dropout_probability = 1.0;
  EXPECT_EQ(wallScanner(drop).scan(0, g).scan.validCount(), 0u);
  drop.noise.dropout_probability = 0.5;
  SimulatedScanner half = wallScanner(drop);
  std::size_t valid = 0;
  for (uint64_t k = 0; k < 20; ++k) valid += half.scan(k, g).scan.validCount();
  EXPECT_NEAR(static_cast<double>(valid) / (20.0 * 337.0), 0.5, 0.05);
}

TEST(SimScannerTest, FillsScanFields) {
  // Standing in a corner of the room: walls from 1.2 m to 7 m away.
  SimulatedScanner sim(World::builtin("room"), RobotPath::stationary({2.8, 1.8, 0.3}),
                       SimOptions{});
  BeamGeometry g;
  g.scan_period = 0.04;  // 25 Hz
  const SimulatedScan s = sim.scan(70000, g);
  EXPECT_DOUBLE_EQ(s.scan.stamp, 70000 * 0.04);
  EXPECT_EQ(s.scan.scan_counter, 70000u & 0xFFFFu);
  EXPECT_FLOAT_EQ(s.scan.angle_min, static_cast<float>(-3.0 * M_PI / 4.0));
  EXPECT_FLOAT_EQ(s.scan.angle_increment, static_cast<float>(M_PI / 360.0));
  EXPECT_FLOAT_EQ(s.scan.scan_time, 0.04f);
  EXPECT_NEAR(s.scan.time_increment, 0.04 / 720.0, 1e-9);  // one mirror turn per scan
  EXPECT_FLOAT_EQ(s.scan.range_min, 0.5f);
  EXPECT_FLOAT_EQ(s.scan.range_max, 20.0f);
  ASSERT_EQ(s.scan.intensities.size(), s.scan.ranges.size());
  // In the closed room every beam returns; intensities are positive for returns and fall
  // with range.
  EXPECT_EQ(s.scan.validCount(), 541u);
  double near_sum = 0, far_sum = 0;
  int near_n = 0, far_n = 0;
  for (std::size_t i = 0; i < s.scan.size(); ++i) {
    EXPECT_GT(s.scan.intensities[i], 0.0f);
    EXPECT_LE(s.scan.intensities[i], 255.0f);
    if (s.scan.ranges[i] < 1.5) near_sum += s.scan.intensities[i], ++near_n;
    if (s.scan.ranges[i] > 3.5) far_sum += s.scan.intensities[i], ++far_n;
  }
  ASSERT_GT(near_n, 0);
  ASSERT_GT(far_n, 0);
  EXPECT_GT(near_sum / near_n, far_sum / far_n + 20.0);
  // Custom geometry: 181 beams of 1 deg.
  BeamGeometry coarse;
  coarse.count = 181;
  coarse.angle_min = -M_PI / 2.0;
  coarse.angle_increment = M_PI / 180.0;
  EXPECT_EQ(sim.scan(1, coarse).scan.ranges.size(), 181u);
}

TEST(SimScannerTest, TruthFollowsThePathWithTheSensorOffset) {
  SimOptions o = noiseless();
  o.sensor_offset_x = 0.2;
  const RobotPath path = RobotPath::builtinFor("lab");
  SimulatedScanner sim(World::builtin("lab"), path, o);
  const BeamGeometry g;
  for (uint64_t k : {0u, 100u, 5000u, 12345u}) {
    const Pose2D robot = path.poseAt(static_cast<double>(k) * g.scan_period);
    const SimulatedScan s = sim.scan(k, g);
    EXPECT_NEAR(s.truth.x, robot.x + 0.2 * std::cos(robot.theta), 1e-12);
    EXPECT_NEAR(s.truth.y, robot.y + 0.2 * std::sin(robot.theta), 1e-12);
    EXPECT_NEAR(s.truth.theta, robot.theta, 1e-12);
  }
}

TEST(SimScannerTest, OdometryStartsAtTruthAndDriftsDeterministically) {
  const World lab = World::builtin("lab");
  const RobotPath path = RobotPath::builtinFor("lab");
  BeamGeometry g;
  g.count = 1;  // only the odometry matters here
  // Without odometry noise the integrated increments reproduce the truth.
  SimOptions exact = noiseless();
  exact.odometry = {0.0, 0.0, 0.0};
  SimulatedScanner e(lab, path, exact);
  for (uint64_t k = 0; k < 15000; k += 7) {
    const SimulatedScan s = e.scan(k, g);
    ASSERT_NEAR(s.odometry.x, s.truth.x, 1e-6) << k;
    ASSERT_NEAR(s.odometry.y, s.truth.y, 1e-6) << k;
    ASSERT_NEAR(normalizeAngle(s.odometry.theta - s.truth.theta), 0.0, 1e-6) << k;
  }
  // With noise: first scan exact, then drift, the same for the same seed.
  SimOptions noisy;
  noisy.seed = 9;
  SimulatedScanner a(lab, path, noisy), b(lab, path, noisy);
  const SimulatedScan first = a.scan(0, g);
  EXPECT_EQ(first.odometry.x, first.truth.x);
  EXPECT_EQ(first.odometry.y, first.truth.y);
  b.scan(0, g);
  double err = 0.0;
  for (uint64_t k = 1; k < 15000; ++k) {
    const SimulatedScan sa = a.scan(k, g);
    const SimulatedScan sb = b.scan(k, g);
    ASSERT_EQ(sa.odometry.x, sb.odometry.x);
    ASSERT_EQ(sa.odometry.theta, sb.odometry.theta);
    err = std::hypot(sa.odometry.x - sa.truth.x, sa.odometry.y - sa.truth.y);
  }
  // After 5 minutes and ~100 m the odometry has drifted, but not absurdly.
  EXPECT_GT(err, 0.01);
  EXPECT_LT(err, 10.0);
  // A standing robot's odometry does not move.
  SimulatedScanner still = wallScanner(noisy);
  for (uint64_t k = 0; k < 100; ++k) {
    const SimulatedScan s = still.scan(k, g);
    ASSERT_EQ(s.odometry.x, 0.0);
    ASSERT_EQ(s.odometry.theta, 0.0);
  }
}

TEST(SimScannerTest, OdometryErrorPerMetreDoesNotDependOnTheScanRate) {
  // 4 m straight ahead at 0.4 m/s, odometry read at every 20 ms scan or at every fourth one:
  // over many seeds the spread of the end error is the same, and the distance error's is
  // translation_slip * sqrt(4 m). (Noise drawn per increment with a sigma proportional to the
  // increment would shrink with the rate: by sqrt(4) here.)
  const World lab = World::builtin("lab");
  const RobotPath path({{-3.0, 0.4}, {1.0, 0.4}}, 0.4);
  BeamGeometry g;
  g.count = 1;
  const uint64_t end = 500;  // 10 s
  auto spread = [&](uint64_t stride) {
    double sx = 0.0, sy = 0.0;
    const int seeds = 80;
    for (int seed = 0; seed < seeds; ++seed) {
      SimOptions o = noiseless(1000 * stride + static_cast<uint64_t>(seed));
      SimulatedScanner sc(lab, path, o);
      SimulatedScan s;
      for (uint64_t k = 0; k <= end; k += stride) s = sc.scan(k, g);
      const Pose2D e = s.truth.inverse().compose(s.odometry);  // robot frame: x along, y across
      sx += e.x * e.x;
      sy += e.y * e.y;
    }
    return std::pair<double, double>{std::sqrt(sx / seeds), std::sqrt(sy / seeds)};
  };
  const auto [x1, y1] = spread(1);
  const auto [x4, y4] = spread(4);
  const double expect_x = OdometryNoise{}.translation_slip * std::sqrt(4.0);
  EXPECT_NEAR(x1, expect_x, 0.25 * expect_x);
  EXPECT_NEAR(x4, expect_x, 0.25 * expect_x);
  EXPECT_NEAR(y4 / y1, 1.0, 0.3);
  EXPECT_GT(y1, 0.01);  // the heading error shows across the track
}

TEST(SimScannerTest, PeopleWalkInFreeSpaceAndAreSeen) {
  SimOptions o = noiseless(5);
  o.people = 3;
  const World lab = World::builtin("lab");
  const RobotPath path = RobotPath::builtinFor("lab");
  SimulatedScanner sim(lab, path, o);
  const BeamGeometry g;
  ASSERT_EQ(sim.peopleAt(0.0).size(), 6u);
  bool moved = false, seen = false;
  for (uint64_t k = 0; k < 15000; k += 250) {
    const double t = static_cast<double>(k) * g.scan_period;
    const SimulatedScan s = sim.scan(k, g);
    ASSERT_EQ(s.people.size(), 6u);
    const std::vector<Circle> again = sim.peopleAt(t);
    for (std::size_t p = 0; p < s.people.size(); ++p) {
      EXPECT_EQ(s.people[p].cx, again[p].cx);
      EXPECT_NEAR(s.people[p].r, 0.06, 1e-12);
      // Nothing of the world within a leg.
      for (int a = 0; a < 8; ++a) {
        const double ang = a * M_PI / 4.0;
        ASSERT_GT(lab.raycast(s.people[p].cx, s.people[p].cy, std::cos(ang), std::sin(ang), 20.0),
                  0.2);
      }
    }
    for (std::size_t p = 0; p + 1 < s.people.size(); p += 2) {
      const double spread =
          std::hypot(s.people[p].cx - s.people[p + 1].cx, s.people[p].cy - s.people[p + 1].cy);
      EXPECT_GE(spread, 0.2 - 1e-9);
      EXPECT_LE(spread, std::hypot(0.2, 0.3) + 1e-9);
    }
    const std::vector<Circle> later = sim.peopleAt(t + 0.5);
    moved = moved || later[0].cx != s.people[0].cx || later[0].cy != s.people[0].cy;
    // A beam stopped by a leg is shorter than the world alone.
    for (std::size_t i = 0; i < s.scan.size(); ++i) {
      if (s.scan.ranges[i] == 0.0f) continue;
      const double a = s.truth.theta + g.angle_min + static_cast<double>(i) * g.angle_increment;
      const double wall = lab.raycast(s.truth.x, s.truth.y, std::cos(a), std::sin(a), 20.0);
      if (s.scan.ranges[i] < wall - 0.05) seen = true;
    }
  }
  EXPECT_TRUE(moved);
  EXPECT_TRUE(seen);
  // No people asked, none placed.
  SimulatedScanner empty(lab, path, noiseless());
  EXPECT_TRUE(empty.scan(0, g).people.empty());
}

// In the large worlds people walk where the robot passes and keep out of the furniture and
// walls (the office's table legs, 40 mm, slip between the placement's beams) and, in a map, out
// of unknown space and off the map's edge (where the beams pass). Each person is seen: in line
// of sight of the laser, within 20 m, for some seconds of the run.
struct PeopleFigures {
  double nearest_gap = std::numeric_limits<double>::infinity();  // leg to obstacle, m
  double least_seen = std::numeric_limits<double>::infinity();   // s, of any person
};

double pointSegment(double px, double py, const Segment& s) {
  const double ex = s.x1 - s.x0, ey = s.y1 - s.y0, l2 = ex * ex + ey * ey;
  const double u = std::clamp(((px - s.x0) * ex + (py - s.y0) * ey) / l2, 0.0, 1.0);
  return std::hypot(s.x0 + u * ex - px, s.y0 + u * ey - py);
}

PeopleFigures peopleFigures(const World& world, const RobotPath& path, int people, uint64_t seed) {
  SimOptions o = noiseless(seed);
  o.people = people;
  const SimulatedScanner sim(world, path, o);
  const std::size_t legs = sim.peopleAt(0.0).size();
  EXPECT_EQ(legs, 2u * static_cast<std::size_t>(people));
  // The obstacles near each leg's ground (its bounding box over the run, grown by 0.5 m).
  std::vector<std::vector<Segment>> segments(legs);
  std::vector<std::vector<Circle>> circles(legs);
  for (std::size_t k = 0; k < legs; ++k) {
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (double t = 0.0; t <= path.duration(); t += 0.25) {
      const Circle c = sim.peopleAt(t)[k];
      x0 = std::min(x0, c.cx - 0.5);
      y0 = std::min(y0, c.cy - 0.5);
      x1 = std::max(x1, c.cx + 0.5);
      y1 = std::max(y1, c.cy + 0.5);
    }
    for (const Segment& s : world.segments()) {
      if (std::max(s.x0, s.x1) > x0 && std::min(s.x0, s.x1) < x1 && std::max(s.y0, s.y1) > y0 &&
          std::min(s.y0, s.y1) < y1) {
        segments[k].push_back(s);
      }
    }
    for (const Circle& c : world.circles()) {
      if (c.cx > x0 && c.cx < x1 && c.cy > y0 && c.cy < y1) circles[k].push_back(c);
    }
  }
  PeopleFigures f;
  std::vector<double> seen(legs / 2, 0.0);
  for (double t = 0.0; t <= path.duration(); t += 0.25) {
    const std::vector<Circle> now = sim.peopleAt(t);
    const Pose2D robot = path.poseAt(t);
    for (std::size_t k = 0; k < legs; ++k) {
      const Circle& leg = now[k];
      for (const Segment& s : segments[k]) {
        f.nearest_gap = std::min(f.nearest_gap, pointSegment(leg.cx, leg.cy, s) - leg.r);
      }
      for (const Circle& c : circles[k]) {
        f.nearest_gap =
            std::min(f.nearest_gap, std::hypot(leg.cx - c.cx, leg.cy - c.cy) - leg.r - c.r);
      }
    }
    for (std::size_t p = 0; p < legs / 2; ++p) {
      for (std::size_t l = 2 * p; l < 2 * p + 2; ++l) {
        const double dx = now[l].cx - robot.x, dy = now[l].cy - robot.y, d = std::hypot(dx, dy);
        if (d > 20.0 || d < 0.5) continue;
        if (!std::isfinite(world.raycast(robot.x, robot.y, dx / d, dy / d, d - now[l].r))) {
          seen[p] += 0.25;
          break;
        }
      }
    }
  }
  for (const double s : seen) f.least_seen = std::min(f.least_seen, s);
  return f;
}

// The office: ten people in each of four buildings for three seeds along a 300 s run of two
// excursions. Measured: the nearest a leg comes to a table leg or a wall is 18 mm; every person
// is seen, the least for 2.25 s (a glimpse through a door). (Placed by beams alone, a leg of
// building 4, seed 2, overlapped a table leg by 10 mm.)
TEST(SimScannerTest, PeopleInTheOfficeKeepOutOfFurnitureAndAreSeen) {
  double gap = std::numeric_limits<double>::infinity(), least_seen = gap;
  for (uint64_t building = 1; building <= 4; ++building) {
    const World office = World::office(building);
    const RobotPath path = RobotPath::forWorld(office, 1, 300.0, 2);
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const PeopleFigures f = peopleFigures(office, path, 10, seed);
      EXPECT_GT(f.nearest_gap, 0.0) << "building " << building << ", seed " << seed;
      EXPECT_GE(f.least_seen, 1.0) << "building " << building << ", seed " << seed;
      gap = std::min(gap, f.nearest_gap);
      least_seen = std::min(least_seen, f.least_seen);
    }
  }
  RecordProperty("nearest_leg_gap_mm", static_cast<int>(gap * 1000.0));
  RecordProperty("least_seen_s", std::to_string(least_seen));
}

// The Nav2 warehouse's map ends in free pixels at its south edge: placed by beams alone, one of
// five people on the 720 s run with three returns walked off it. Every leg's centre keeps a
// clearance bound of more than 0.1 m (0.23 m measured) from unknown space, the edge and
// occupied cells.
TEST(SimScannerTest, PeopleInAMapKeepToItsKnownFreeSpace) {
  const World warehouse =
      World::fromMapFile(testing::sharedPath("data/maps/nav2_warehouse/warehouse.yaml"));
  const RobotPath path = RobotPath::forWorld(warehouse, 1, 720.0, 3);
  SimOptions o = noiseless(1);
  o.people = 5;
  const SimulatedScanner sim(warehouse, path, o);
  const ClearanceGrid grid(warehouse, 0.05);
  double least = std::numeric_limits<double>::infinity();
  for (double t = 0.0; t <= path.duration(); t += 0.25) {
    for (const Circle& leg : sim.peopleAt(t))
      least = std::min(least, grid.clearanceAt(leg.cx, leg.cy));
  }
  RecordProperty("least_leg_clearance_mm", static_cast<int>(least * 1000.0));
  EXPECT_GT(least, 0.1);
  EXPECT_GE(peopleFigures(warehouse, path, 5, 1).least_seen, 1.0);
}

}  // namespace
}  // namespace lidarmap::sim
