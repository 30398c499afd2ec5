#include "slam/hector_mapper.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "sim/simulated_scanner.h"
#include "testing/temp_dir.h"

namespace lidarmap::slam {
namespace {

void toPoints(const LaserScan& s, std::vector<double>& px, std::vector<double>& py) {
  px.clear();
  py.clear();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!s.valid(i)) continue;
    px.push_back(s.ranges[i] * std::cos(s.angle(i)));
    py.push_back(s.ranges[i] * std::sin(s.angle(i)));
  }
}

TEST(HectorMapper, MatcherRecoversAKnownOffset) {
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::stationary({0.0, 0.0, 0.0}));
  sim::BeamGeometry g;
  HectorMapper m;
  m.process(sc.scan(0, g).scan);  // the map from one scan at the origin
  std::vector<double> px, py;
  toPoints(sc.scan(1, g).scan, px, py);
  // Start 0.2 m and 5 degrees off: the multi-resolution Gauss-Newton match comes back.
  const Pose2D est = m.match(px, py, Pose2D{0.2, -0.15, degToRad(5.0)});
  EXPECT_NEAR(est.x, 0.0, 0.02);
  EXPECT_NEAR(est.y, 0.0, 0.02);
  EXPECT_NEAR(est.theta, 0.0, degToRad(0.5));
  EXPECT_GT(m.score(px, py, est), m.score(px, py, Pose2D{0.2, -0.15, degToRad(5.0)}));
}

TEST(HectorMapper, TracksASimulatedRunAndIsDeterministic) {
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
  sim::BeamGeometry g;
  HectorMapper a, b;
  double max_err = 0;
  Pose2D pa, pb;
  for (uint64_t k = 0; k < 1500; ++k) {  // 30 s at 50 Hz
    auto s = sc.scan(k, g);
    pa = a.process(s.scan);
    pb = b.process(s.scan);
    max_err = std::max(max_err, std::hypot(pa.x - s.truth.x, pa.y - s.truth.y));
  }
  EXPECT_LT(max_err, 0.1);
  EXPECT_GT(a.stats().map_updates, 10u);
  EXPECT_EQ(pa.x, pb.x);
  EXPECT_EQ(pa.y, pb.y);
  EXPECT_EQ(pa.theta, pb.theta);
  EXPECT_EQ(a.map(0).toPercent(), b.map(0).toPercent());
}

// Drives 12 m down a bare corridor 80 m long, past two cabinets 2-3 m from the start: once they
// have left the field of view (after ~3.5 m) nothing in range says where along the corridor the
// robot is. Plain Gauss-Newton on the grid lets the cells' texture along the walls pin the
// estimate, so it stalls; with normal projection the pose along the corridor follows the
// constant-velocity prior and keeps up with the robot.
double corridorDriveError(bool normal_projection) {
  sim::World w;
  w.addRectangle(-1.0, -1.0, 80.0, 2.0);
  w.addRectangle(2.0, 0.7, 0.9, 0.3);
  w.addRectangle(2.0, -1.0, 0.9, 0.3);
  sim::SimulatedScanner sc(w, sim::RobotPath({{0.0, 0.0}, {12.0, 0.0}}, 0.4, 0.8, false, 0.0));
  sim::BeamGeometry g;
  HectorOptions o;
  o.normal_projection = normal_projection;
  HectorMapper m(o);
  Pose2D p;
  sim::SimulatedScan s;
  for (uint64_t k = 0; k < 1500; ++k) {  // 30 s at 50 Hz: 12 m
    s = sc.scan(k, g);
    p = m.process(s.scan);
  }
  EXPECT_NEAR(p.y, s.truth.y, 0.05);
  EXPECT_NEAR(p.theta, s.truth.theta, degToRad(1.0));
  return std::abs(p.x - s.truth.x);
}

TEST(HectorMapper, KeepsUpAlongAFeaturelessCorridor) {
  const double projected = corridorDriveError(true);
  const double plain = corridorDriveError(false);
  std::printf("corridor drive: along-track error %.3f m projected, %.3f m plain\n", projected,
              plain);
  EXPECT_LT(projected, 0.6) << "plain: " << plain;      // 5% of the 12 m
  EXPECT_GT(plain, 2.0) << "projected: " << projected;  // the stall the projection prevents
}

// The same 12 m with wheel odometry: where the scans say nothing along the corridor the pose
// follows the odometry's increments (unobservable_odometry), and nowhere else. Odometry that
// reports 10 % too much is followed along the bare stretch only (~8.5 m of the 12 m): the
// estimate comes out about 0.85 m long, while the across-track and heading stay the scans'.
double corridorOdometryError(double odometry_scale, bool unobservable_odometry) {
  sim::World w;
  w.addRectangle(-1.0, -1.0, 80.0, 2.0);
  w.addRectangle(2.0, 0.7, 0.9, 0.3);
  w.addRectangle(2.0, -1.0, 0.9, 0.3);
  sim::SimulatedScanner sc(w, sim::RobotPath({{0.0, 0.0}, {12.0, 0.0}}, 0.4, 0.8, false, 0.0));
  sim::BeamGeometry g;
  HectorOptions o;
  o.unobservable_odometry = unobservable_odometry;
  HectorMapper m(o);
  Pose2D p;
  sim::SimulatedScan s;
  for (uint64_t k = 0; k < 1500; ++k) {
    s = sc.scan(k, g);
    const Pose2D odometry{odometry_scale * s.truth.x, odometry_scale * s.truth.y, s.truth.theta};
    p = m.process(s.scan, odometry);
  }
  EXPECT_NEAR(p.y, s.truth.y, 0.05);
  EXPECT_NEAR(p.theta, s.truth.theta, degToRad(1.0));
  EXPECT_GT(m.stats().unobservable, 800u);
  return p.x - s.truth.x;
}

TEST(HectorMapper, FollowsTheOdometryAlongACorridorOnly) {
  const double exact = corridorOdometryError(1.0, true);
  const double long_odometry = corridorOdometryError(1.1, true);
  const double ignored = corridorOdometryError(1.1, false);
  std::printf(
      "corridor with odometry: along-track error %.3f m (exact odometry), %.3f m (10 %% "
      "long), %.3f m (10 %% long, not used)\n",
      exact, long_odometry, ignored);
  // (Exact odometry leaves the 0.1 m by which the match lagged while the cabinets left the view.)
  EXPECT_LT(std::abs(exact), 0.15);
  EXPECT_GT(long_odometry, 0.6);      // followed along the bare stretch ...
  EXPECT_LT(long_odometry, 1.0);      // ... and not where the cabinets are in view
  EXPECT_LT(std::abs(ignored), 0.6);  // the cruise velocity, as without odometry
}

// An L of corridors without odometry: 4 m along a short corridor whose end wall is in view, a
// turn on the spot at the corner, then 10 m down a bare corridor 60 m long. After the turn the
// last second's velocity is that of a standing robot; the cruise velocity is the one measured
// before the turn, which the robot resumes.
double turnIntoCorridorError(double cruise_window) {
  sim::World w;
  w.addPolyline({-1.0, -1.0, 5.0, -1.0, 5.0, 60.0, 3.0, 60.0, 3.0, 1.0, -1.0, 1.0}, true);
  sim::SimulatedScanner sc(
      w, sim::RobotPath({{0.0, 0.0}, {4.0, 0.0}, {4.0, 10.0}}, 0.4, 0.8, false, 0.0));
  sim::BeamGeometry g;
  HectorOptions o;
  o.cruise_velocity_window = cruise_window;
  HectorMapper m(o);
  Pose2D p;
  sim::SimulatedScan s;
  const auto n = static_cast<uint64_t>(sc.path().duration() * 50.0);
  for (uint64_t k = 0; k <= n; ++k) {
    s = sc.scan(k, g);
    p = m.process(s.scan);
  }
  std::printf("L corridor: across-track error %.3f m\n", p.x - s.truth.x);
  EXPECT_NEAR(p.x, s.truth.x, 0.15);
  return p.y - s.truth.y;
}

TEST(HectorMapper, CruisesThroughACorridorAfterATurnOnTheSpot) {
  const double cruise = turnIntoCorridorError(10.0);
  const double last_second = turnIntoCorridorError(0.0);
  std::printf(
      "after a turn on the spot: along-track error %.3f m (cruise), %.3f m (last second's "
      "velocity)\n",
      cruise, last_second);
  EXPECT_LT(std::abs(cruise), 0.3);
  EXPECT_GT(std::abs(last_second), 2.0 * std::abs(cruise));
}

TEST(HectorMapper, RecoversFromALargeTurnBetweenScans) {
  // Two scans 20 degrees and 0.3 m apart (a log recorded at a few hertz while turning): plain
  // Gauss-Newton from the previous pose falls into a wrong minimum; the recovery search does not.
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::stationary({0, 0, 0}));
  sim::SimulatedScanner turned(sim::World::builtin("lab"),
                               sim::RobotPath::stationary({0.3, 0.1, degToRad(20)}));
  sim::BeamGeometry g;
  HectorOptions o;
  o.constant_velocity_prior = false;
  HectorMapper m(o);
  for (int k = 0; k < 3; ++k) m.process(sc.scan(k, g).scan);
  const Pose2D p = m.process(turned.scan(3, g).scan);
  EXPECT_NEAR(p.x, 0.3, 0.03);
  EXPECT_NEAR(p.y, 0.1, 0.03);
  EXPECT_NEAR(p.theta, degToRad(20), degToRad(1));
  EXPECT_GE(m.stats().poor_matches, 1u);
  EXPECT_GE(m.stats().recoveries, 1u);
}

TEST(HectorMapper, MapUpdatesOnlyAfterEnoughMotion) {
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::stationary({0, 0, 0}));
  sim::BeamGeometry g;
  HectorMapper m;
  for (int k = 0; k < 100; ++k) m.process(sc.scan(k, g).scan);
  EXPECT_EQ(m.stats().map_updates, 1u);  // a standing robot: the first scan only
}

TEST(HectorOptions, YamlLoadsKnownKeysAndRejectsUnknownOnes) {
  auto o = parseHectorOptions(
      "map_resolution: 0.025\nmap_multi_res_levels: 2\nmap_update_angle_thresh: 0.06\n");
  ASSERT_TRUE(o.ok()) << o.error();
  EXPECT_DOUBLE_EQ(o->map_resolution, 0.025);
  EXPECT_EQ(o->map_multi_res_levels, 2);
  EXPECT_DOUBLE_EQ(o->update_factor_free, 0.4);  // default kept
  auto bad = parseHectorOptions("map_resolution: 0.05\nmap_sise: 2048\n");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("map_sise"), std::string::npos);
  auto range = parseHectorOptions("map_resolution: 0.5\n");
  ASSERT_FALSE(range.ok());
  EXPECT_NE(range.error().find("map_resolution"), std::string::npos);
  auto type = parseHectorOptions("map_multi_res_levels: three\n");
  ASSERT_FALSE(type.ok());
  EXPECT_NE(type.error().find("map_multi_res_levels"), std::string::npos);
  EXPECT_FALSE(parseHectorOptions("[1, 2").ok());
  testing::TempDir dir;
  std::ofstream(dir.file("h.yaml")) << "laser_max_dist: 25.0\n";
  auto f = loadHectorOptions(dir.file("h.yaml"));
  ASSERT_TRUE(f.ok()) << f.error();
  EXPECT_DOUBLE_EQ(f->laser_max_dist, 25.0);
  EXPECT_FALSE(loadHectorOptions(dir.file("missing.yaml")).ok());
}

}  // namespace
}  // namespace lidarmap::slam
