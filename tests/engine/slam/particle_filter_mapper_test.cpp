#include "slam/particle_filter_mapper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/simulated_scanner.h"

namespace lidarmap::slam {
namespace {

double translationError(const Pose2D& a, const Pose2D& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

TEST(ParticleFilterMapper, ProposalConcentratesOnTheTruePose) {
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
  const sim::BeamGeometry g;
  const auto s0 = sc.scan(0, g);
  const RbpfOptions o;
  ParticleFilterMapper pf(o);
  TiledGrid map(o.delta);
  map.update(s0.scan, s0.truth, s0.scan.range_min, s0.scan.range_max - 0.01);
  const auto s1 = sc.scan(1, g);  // another noisy scan at (nearly) the same pose
  const RbpfBeams beams = pf.matcher().prepare(s1.scan, s1.scan.range_max - 0.01);
  ASSERT_GT(beams.size(), 300u);
  // Start 8 cm and 3 degrees off the truth; the motion prior is centred on the start.
  const Pose2D start{s1.truth.x + 0.06, s1.truth.y - 0.05, s1.truth.theta + degToRad(3.0)};
  // (The prior is the prediction from `from` by `delta`: from lies 0.5 m behind the start.)
  const Pose2D delta{0.5, 0.0, 0.0};
  const RbpfProposal p = pf.propose(map, beams, start, start.compose(delta.inverse()), delta);
  EXPECT_LT(translationError(p.mean, s1.truth), 0.03);
  EXPECT_LT(std::abs(normalizeAngle(p.mean.theta - s1.truth.theta)), degToRad(0.5));
  EXPECT_LT(translationError(p.matched, s1.truth), 0.03);
  EXPECT_LT(std::sqrt(p.covariance(0, 0)), 0.02);
  EXPECT_LT(std::sqrt(p.covariance(1, 1)), 0.02);
  EXPECT_LT(std::sqrt(p.covariance(2, 2)), 0.01);
  // The normaliser is larger at the truth than from a start the matcher cannot recover from.
  const Pose2D far{s1.truth.x + 1.5, s1.truth.y + 1.0, s1.truth.theta + 0.8};
  const RbpfProposal q = pf.propose(map, beams, far, far.compose(delta.inverse()), delta);
  EXPECT_GT(p.log_normaliser, q.log_normaliser);
}

struct RunResult {
  double filter_mean = 0, filter_max = 0, odom_mean = 0, odom_max = 0;
  std::vector<Pose2D> trajectory;
  std::vector<int8_t> map;
  RbpfStats stats;
  std::size_t memory = 0;
};

// A run through the lab with wheel odometry that drifts (slip raised over the defaults);
// translational errors of the best particle's trajectory and of the raw odometry against truth.
RunResult runLab(const RbpfOptions& o, uint64_t scans, int stride) {
  sim::SimOptions so;
  so.odometry.translation_slip = 0.05;
  so.odometry.rotation_slip = 0.05;
  so.odometry.rotation_per_meter = 0.05;
  so.seed = 3;
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"), so);
  const sim::BeamGeometry g;
  ParticleFilterMapper pf(o);
  std::vector<sim::SimulatedScan> run;
  for (uint64_t k = 0; k < scans; k += stride) {
    auto s = sc.scan(k, g);
    pf.process(s.scan, s.odometry);
    run.push_back(std::move(s));
  }
  RunResult r;
  r.trajectory = pf.trajectory();
  for (std::size_t k = 0; k < run.size(); ++k) {
    const double ef = translationError(r.trajectory[k], run[k].truth);
    const double eo = translationError(run[k].odometry, run[k].truth);
    r.filter_mean += ef / run.size(), r.odom_mean += eo / run.size();
    r.filter_max = std::max(r.filter_max, ef), r.odom_max = std::max(r.odom_max, eo);
  }
  r.map = pf.map().toOccupancyGrid().toPercent();
  r.stats = pf.stats();
  r.memory = pf.memoryBytes();
  return r;
}

TEST(ParticleFilterMapper, BeatsDriftingOdometryOnASimulatedLabRun) {
  RbpfOptions o;
  o.particles = 30;
  o.linearUpdate = 0.5;
  o.angularUpdate = 0.25;
  const RunResult r = runLab(o, 6000, 5);  // 120 s, every 5th scan (10 Hz)
  std::printf(
      "rbpf lab: filter mean %.3f max %.3f m, odometry mean %.3f max %.3f m; updates %llu "
      "resamplings %llu failed %llu, memory %.1f MB\n",
      r.filter_mean, r.filter_max, r.odom_mean, r.odom_max,
      static_cast<unsigned long long>(r.stats.updates),
      static_cast<unsigned long long>(r.stats.resamplings),
      static_cast<unsigned long long>(r.stats.failed_matches), r.memory / 1e6);
  EXPECT_GT(r.odom_max, 0.3);  // the odometry really drifts
  EXPECT_LT(r.filter_mean, 0.5 * r.odom_mean);
  EXPECT_LT(r.filter_max, r.odom_max);
  EXPECT_GT(r.stats.resamplings, 0u);
}

TEST(ParticleFilterMapper, SameSeedGivesTheSameMapAndTrajectoryOnAnyThreadCount) {
  RbpfOptions o;
  o.particles = 10;
  o.linearUpdate = 0.3;
  o.angularUpdate = 0.2;
  o.seed = 7;
  o.threads = 2;
  const RunResult a = runLab(o, 1500, 5);
  o.threads = 1;
  const RunResult b = runLab(o, 1500, 5);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    ASSERT_EQ(a.trajectory[k].x, b.trajectory[k].x) << k;
    ASSERT_EQ(a.trajectory[k].y, b.trajectory[k].y) << k;
    ASSERT_EQ(a.trajectory[k].theta, b.trajectory[k].theta) << k;
  }
  EXPECT_EQ(a.map, b.map);
  EXPECT_EQ(a.stats.resamplings, b.stats.resamplings);
  EXPECT_GT(a.stats.updates, 10u);
  // Another seed draws other samples.
  o.seed = 8;
  const RunResult c = runLab(o, 1500, 5);
  EXPECT_NE(c.trajectory.back().x, a.trajectory.back().x);
}

TEST(ParticleFilterMapper, FollowsOdometryBetweenUpdatesAndSharesMapsAfterResampling) {
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
  const sim::BeamGeometry g;
  RbpfOptions o;
  o.particles = 8;
  ParticleFilterMapper pf(o);
  const auto s0 = sc.scan(0, g);
  pf.process(s0.scan, s0.odometry);
  EXPECT_TRUE(pf.lastWasUpdate());
  // All particles start with one shared map: the tiles of one.
  EXPECT_EQ(pf.memoryBytes() - pf.map().memoryBytes(),
            (pf.particles().size() - 1) *
                (pf.map().memoryBytes() - pf.map().tileCount() * sizeof(TiledGrid::Tile)));
  const auto s1 = sc.scan(10, g);  // 0.08 m later: below linearUpdate, just motion
  const Pose2D p1 = pf.process(s1.scan, s1.odometry);
  EXPECT_FALSE(pf.lastWasUpdate());
  const Pose2D expect = s0.odometry.compose(s0.odometry.inverse().compose(s1.odometry));
  EXPECT_NEAR(p1.x, expect.x, 1e-12);
  EXPECT_NEAR(p1.y, expect.y, 1e-12);
  EXPECT_EQ(pf.stats().updates, 1u);
  EXPECT_EQ(pf.trajectory().size(), 2u);
}

TEST(ParticleFilterMapper, TrajectorySpreadsEachCorrectionWithoutJumps) {
  // The live pose (process()'s, the best particle now) jumps at updates when the odometry drifts;
  // the trajectory from the final best particle's ancestry spreads each correction over the
  // scans before it, so its scan-to-scan motion stays close to the odometry's (whose own error
  // is all that remains between updates).
  sim::SimOptions so;
  so.odometry.translation_slip = 0.05;
  so.odometry.rotation_slip = 0.05;
  so.odometry.rotation_per_meter = 0.05;
  so.seed = 5;
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"), so);
  const sim::BeamGeometry g;
  RbpfOptions o;
  o.particles = 10;
  ParticleFilterMapper pf(o);
  std::vector<Pose2D> live, truth, odom;
  for (uint64_t k = 0; k < 3000; k += 5) {
    const auto s = sc.scan(k, g);
    live.push_back(pf.process(s.scan, s.odometry));
    truth.push_back(s.truth);
    odom.push_back(s.odometry);
  }
  const std::vector<Pose2D> traj = pf.trajectory();
  ASSERT_EQ(traj.size(), truth.size());
  auto step_error = [&](const std::vector<Pose2D>& t, std::size_t k) {
    const Pose2D a = t[k - 1].inverse().compose(t[k]);
    const Pose2D b = truth[k - 1].inverse().compose(truth[k]);
    return std::hypot(a.x - b.x, a.y - b.y);
  };
  double live_max = 0, traj_max = 0, odom_max = 0;
  for (std::size_t k = 1; k < truth.size(); ++k) {
    live_max = std::max(live_max, step_error(live, k));
    traj_max = std::max(traj_max, step_error(traj, k));
    odom_max = std::max(odom_max, step_error(odom, k));
  }
  std::printf(
      "largest scan-to-scan error: live %.4f m, trajectory %.4f m, odometry %.4f m (%llu "
      "updates)\n",
      live_max, traj_max, odom_max, static_cast<unsigned long long>(pf.stats().updates));
  EXPECT_GT(pf.stats().updates, 5u);
  EXPECT_LT(traj_max, 0.5 * live_max);
  EXPECT_LT(traj_max, odom_max + 0.01);
}

TEST(ParticleFilterMapper, FollowsTheLocalPoseBetweenUpdatesInItsFrame) {
  // A local pose (a scan tracker's) beside the odometry: the particles follow its increments
  // between updates, and the map frame is anchored on it, not on the odometry's far-away origin.
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
  const sim::BeamGeometry g;
  RbpfOptions o;
  o.particles = 4;
  ParticleFilterMapper pf(o);
  const Pose2D far{576.5, 0.1, -2.25};  // as the MIT CSAIL log's wheel odometry starts
  const auto s0 = sc.scan(0, g);
  const Pose2D first = pf.process(s0.scan, far.compose(s0.odometry), s0.truth);
  EXPECT_EQ(first.x, s0.truth.x);
  EXPECT_EQ(first.theta, s0.truth.theta);
  const auto s1 = sc.scan(10, g);  // below linearUpdate: just motion
  const Pose2D local{s1.truth.x + 0.01, s1.truth.y, s1.truth.theta};  // 1 cm off the truth
  const Pose2D p1 = pf.process(s1.scan, far.compose(s1.odometry), local);
  EXPECT_FALSE(pf.lastWasUpdate());
  EXPECT_NEAR(p1.x, local.x, 1e-9);
  EXPECT_NEAR(p1.y, local.y, 1e-9);
  EXPECT_NEAR(p1.theta, local.theta, 1e-12);
}

// Through a loop a particle filter must keep hypotheses that differ in how far the accumulated
// error went, so that one of them matches the start when the robot comes back. The corridor
// ring (30 m legs, bare walls) with wheels slipping 5 cm per metre, the first lap (92 m): at the
// last update before the start comes back into view the particles are several distinct poses
// (clusters more than 5 mm apart) spread over centimetres. Without motion noise and with the
// proposal's sampling grid collapsed to its centre they are one.
struct LoopDiversity {
  int distinct = 0;
  double spread = 0.0;  // m, largest distance between two particles
};
LoopDiversity diversityBeforeClosingTheLoop(const RbpfOptions& o) {
  sim::SimOptions so;
  so.odometry.translation_slip = 0.05;
  so.odometry.rotation_slip = 0.05;
  so.odometry.rotation_per_meter = 0.05;
  sim::SimulatedScanner sc(sim::World::builtin("corridor"), sim::RobotPath::builtinFor("corridor"),
                           so);
  const sim::BeamGeometry g;
  ParticleFilterMapper pf(o);
  const double lap = 2.0 * (32.0 + 14.0) / 0.4 + 4.0 * (M_PI / 2.0) / 0.8;  // s
  const auto end = static_cast<uint64_t>(lap * 50.0) - 400;  // 3.2 m before the start
  LoopDiversity d;
  for (uint64_t k = 0; k <= end; k += 5) {
    const auto s = sc.scan(k, g);
    pf.process(s.scan, s.odometry);
    if (!pf.lastWasUpdate()) continue;
    std::vector<Pose2D> centres;
    d.spread = 0.0;
    for (const RbpfParticle& p : pf.particles()) {
      for (const RbpfParticle& q : pf.particles())
        d.spread = std::max(d.spread, std::hypot(p.pose.x - q.pose.x, p.pose.y - q.pose.y));
      bool known = false;
      for (const Pose2D& c : centres)
        known = known || std::hypot(c.x - p.pose.x, c.y - p.pose.y) < 0.005;
      if (!known) centres.push_back(p.pose);
    }
    d.distinct = static_cast<int>(centres.size());
  }
  return d;
}

TEST(ParticleFilterMapper, KeepsSeveralHypothesesThroughALoop) {
  RbpfOptions o;
  o.particles = 20;
  const LoopDiversity d = diversityBeforeClosingTheLoop(o);
  RbpfOptions collapsed = o;
  collapsed.srr = collapsed.srt = collapsed.str = collapsed.stt = 0.0;
  collapsed.llsamplerange = collapsed.lasamplerange = 0.0;
  const LoopDiversity c = diversityBeforeClosingTheLoop(collapsed);
  std::printf(
      "before closing the loop: %d distinct of %d particles, spread %.3f m (no noise: %d, "
      "%.3f m)\n",
      d.distinct, o.particles, d.spread, c.distinct, c.spread);
  RecordProperty("hypotheses_before_loop", d.distinct);
  EXPECT_GE(d.distinct, 3);
  EXPECT_GT(d.spread, 0.01);
  EXPECT_EQ(c.distinct, 1);
}

}  // namespace
}  // namespace lidarmap::slam
