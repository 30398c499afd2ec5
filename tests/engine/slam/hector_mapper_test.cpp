#include "slam/hector_mapper.h"

#include <gtest/gtest.h>

#include "sim/simulated_scanner.h"
#include "testing/temp_dir.h"

#include <cstdio>
#include <fstream>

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
// robot is. Plain Gauss-Newton on the grid lets the cells' texture along the walls pin the estimate,
// so it stalls; with normal projection the pose along the corridor follows the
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
  std::printf("corridor drive: along-track error %.3f m projected, %.3f m plain\n", projected, plain);
  EXPECT_LT(projected, 0.6) << "plain: " << plain;  // 5% of the 12 m
  EXPECT_GT(plain, 2.0) << "projected: " << projected;  // the stall the projection prevents
}

TEST(HectorMapper, RecoversFromALargeTurnBetweenScans) {
  // Two scans 20 degrees and 0.3 m apart (a log recorded at a few hertz while turning): plain
  // Gauss-Newton from the previous pose falls into a wrong minimum; the recovery search does not.
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::stationary({0, 0, 0}));
  sim::SimulatedScanner turned(sim::World::builtin("lab"), sim::RobotPath::stationary({0.3, 0.1, degToRad(20)}));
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
  auto o = parseHectorOptions("map_resolution: 0.025\nmap_multi_res_levels: 2\nmap_update_angle_thresh: 0.06\n");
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
