#include "slam/scan_matcher_odometry.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <fstream>
#include <vector>

#include "sim/simulated_scanner.h"
#include "testing/temp_dir.h"

namespace lidarmap::slam {
namespace {

double translation(const Pose2D& p) { return std::hypot(p.x, p.y); }

TEST(ScanMatcherOdometry, StandingRobotDoesNotDriftAndKeepsOneKeyframe) {
  sim::SimulatedScanner sc(sim::World::builtin("lab"),
                           sim::RobotPath::stationary({0.0, 0.0, 0.0}));
  sim::BeamGeometry g;
  ScanMatcherOdometry odo;
  // Every scan is matched to the first one, so the error does not accumulate: the estimate
  // jitters with each scan's noise around an offset that the keyframe's own noise sets (a few
  // mm), and its mean does not move. Drift: the mean of the last 100 poses against the mean of
  // the first 100 (after the keyframe).
  double x_first = 0, y_first = 0, x_last = 0, y_last = 0, worst = 0;
  for (uint64_t k = 0; k < 500; ++k) {
    const Pose2D p = odo.process(sc.scan(k, g).scan);
    worst = std::max(worst, translation(p));
    ASSERT_LT(std::abs(p.theta), degToRad(0.1)) << "scan " << k;
    if (k >= 1 && k <= 100) {
      x_first += p.x / 100;
      y_first += p.y / 100;
    }
    if (k >= 400) {
      x_last += p.x / 100;
      y_last += p.y / 100;
    }
  }
  std::printf("standing: drift of the mean %.3f mm, worst single-scan offset %.2f mm\n",
              1e3 * std::hypot(x_last - x_first, y_last - y_first), 1e3 * worst);
  EXPECT_LT(std::hypot(x_last - x_first, y_last - y_first), 1e-3);
  EXPECT_LT(worst, 0.01);
  EXPECT_EQ(odo.stats().keyframes, 1u);
  EXPECT_EQ(odo.stats().failed, 0u);
  EXPECT_EQ(odo.stats().scans, 500u);
  // The covariance is a proper one: symmetric, positive, millimetre scale.
  const Eigen::Matrix3d c = odo.covariance();
  EXPECT_LT((c - c.transpose()).norm(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvalues().minCoeff(), 0.0);
  EXPECT_LT(std::sqrt(c(0, 0)), 0.005);
  EXPECT_LT(std::sqrt(c(2, 2)), degToRad(0.5));
}

TEST(ScanMatcherOdometry, RecoversAKnownOffsetBetweenTwoScans) {
  const Pose2D a{0.0, 0.0, 0.0};
  const Pose2D b{0.1, 0.0, degToRad(3.0)};
  sim::BeamGeometry g;
  // One device (one seed: the same systematic range error), two scan indices (independent
  // statistical noise).
  sim::SimulatedScanner sa(sim::World::builtin("lab"), sim::RobotPath::stationary(a));
  sim::SimulatedScanner sb(sim::World::builtin("lab"), sim::RobotPath::stationary(b));
  ScanMatcherOdometryOptions o;
  o.constant_velocity_prior = false;
  ScanMatcherOdometry odo(o);
  odo.process(sa.scan(0, g).scan);
  const Pose2D est = odo.process(sb.scan(1, g).scan);
  const Pose2D rel = a.inverse().compose(b);
  EXPECT_NEAR(est.x, rel.x, 0.005);
  EXPECT_NEAR(est.y, rel.y, 0.005);
  EXPECT_NEAR(est.theta, rel.theta, degToRad(0.2));
  EXPECT_TRUE(odo.lastMatchValid());
  // Moved more than kf_dist_linear: the second scan became the keyframe.
  EXPECT_EQ(odo.stats().keyframes, 2u);
}

TEST(ScanMatcherOdometry, UsesAGivenPriorDelta) {
  // A 0.25 m jump between scans is outside the correspondence distance from a zero guess, but
  // a prior delta near the truth (as from wheel odometry) brings the match home.
  sim::BeamGeometry g;
  sim::SimulatedScanner sa(sim::World::builtin("lab"), sim::RobotPath::stationary({0, 0, 0}));
  sim::SimulatedScanner sb(sim::World::builtin("lab"),
                           sim::RobotPath::stationary({0.25, 0.05, degToRad(8.0)}));
  ScanMatcherOdometry odo;
  odo.process(sa.scan(0, g).scan);
  const Pose2D est = odo.process(sb.scan(1, g).scan, Pose2D{0.22, 0.0, degToRad(6.0)});
  EXPECT_NEAR(est.x, 0.25, 0.005);
  EXPECT_NEAR(est.y, 0.05, 0.005);
  EXPECT_NEAR(est.theta, degToRad(8.0), degToRad(0.2));
}

struct TourRun {
  std::vector<Pose2D> truth, est;
  ScanMatcherOdometryStats stats;
};

TourRun runLabTour(int scans) {
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
  sim::BeamGeometry g;  // 541 beams, 50 Hz
  ScanMatcherOdometry odo;
  TourRun run;
  for (int k = 0; k < scans; ++k) {
    const sim::SimulatedScan s = sc.scan(static_cast<uint64_t>(k), g);
    run.truth.push_back(s.truth);
    run.est.push_back(odo.process(s.scan));
  }
  run.stats = odo.stats();
  return run;
}

TEST(ScanMatcherOdometry, TracksTheLabTourWithSmallRelativeError) {
  const int kScans = 6000;  // 2 minutes at 50 Hz
  const int kWindow = 50;   // 1 s
  const TourRun run = runLabTour(kScans);
  double sum = 0.0, worst = 0.0, sum_rot = 0.0;
  int n = 0;
  for (int k = 0; k + kWindow < kScans; ++k) {
    const Pose2D dt = run.truth[k].inverse().compose(run.truth[k + kWindow]);
    const Pose2D de = run.est[k].inverse().compose(run.est[k + kWindow]);
    const Pose2D err = dt.inverse().compose(de);
    sum += translation(err);
    sum_rot += std::abs(err.theta);
    worst = std::max(worst, translation(err));
    ++n;
  }
  const double mean = sum / n;
  // The end point, with the odometry frame put at the first true pose.
  const Pose2D end = run.truth.front().compose(run.est.back());
  const double drift = translation(run.truth.back().inverse().compose(end));
  const double drift_theta = std::abs(normalizeAngle(end.theta - run.truth.back().theta));
  std::printf("lab 120 s: 1-s relative error mean %.2f mm (worst %.2f mm), rotation mean %.3f deg;"
              " end drift %.3f m / %.2f deg; keyframes %llu, not converged %llu, failed %llu,"
              " iterations/scan %.2f\n",
              1e3 * mean, 1e3 * worst, radToDeg(sum_rot / n), drift, radToDeg(drift_theta),
              static_cast<unsigned long long>(run.stats.keyframes),
              static_cast<unsigned long long>(run.stats.not_converged),
              static_cast<unsigned long long>(run.stats.failed),
              static_cast<double>(run.stats.iterations) / kScans);
  EXPECT_LT(mean, 0.01);
  EXPECT_LT(drift, 0.5);
  EXPECT_LT(drift_theta, degToRad(5.0));
  EXPECT_EQ(run.stats.failed, 0u);
}

TEST(ScanMatcherOdometry, IsDeterministic) {
  const TourRun a = runLabTour(600);
  const TourRun b = runLabTour(600);
  ASSERT_EQ(a.est.size(), b.est.size());
  for (std::size_t k = 0; k < a.est.size(); ++k) {
    ASSERT_EQ(a.est[k].x, b.est[k].x) << k;
    ASSERT_EQ(a.est[k].y, b.est[k].y) << k;
    ASSERT_EQ(a.est[k].theta, b.est[k].theta) << k;
  }
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
}

TEST(ScanMatcherOdometry, ResetStartsAgainAtTheOrigin) {
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
  sim::BeamGeometry g;
  ScanMatcherOdometry odo;
  for (uint64_t k = 0; k < 100; ++k) odo.process(sc.scan(k, g).scan);
  odo.reset();
  const Pose2D p = odo.process(sc.scan(100, g).scan);
  EXPECT_EQ(p.x, 0.0);
  EXPECT_EQ(p.theta, 0.0);
  EXPECT_EQ(odo.stats().scans, 1u);
  EXPECT_EQ(odo.stats().keyframes, 1u);
}

TEST(ScanMatcherOdometry, OptionsYamlLoadsAndRejectsUnknownKeys) {
  auto ok = parseScanMatcherOdometryOptions(
      "kf_dist_linear: 0.2\nkf_dist_angular: 0.3\nmax_iterations: 20\noutliers_maxPerc: 0.8\n");
  ASSERT_TRUE(ok) << ok.error();
  EXPECT_DOUBLE_EQ(ok->kf_dist_linear, 0.2);
  EXPECT_DOUBLE_EQ(ok->kf_dist_angular, 0.3);
  EXPECT_EQ(ok->max_iterations, 20);
  EXPECT_DOUBLE_EQ(ok->outliers_maxPerc, 0.8);
  EXPECT_DOUBLE_EQ(ok->max_correspondence_dist, 0.3);  // default kept

  auto unknown = parseScanMatcherOdometryOptions("kf_dist_linear: 0.2\nkf_dist_lenear: 0.3\n");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().find("kf_dist_lenear"), std::string::npos) << unknown.error();

  auto range = parseScanMatcherOdometryOptions("max_iterations: 0\n");
  ASSERT_FALSE(range);
  EXPECT_NE(range.error().find("max_iterations"), std::string::npos) << range.error();

  auto type = parseScanMatcherOdometryOptions("epsilon_xy: tiny\n");
  ASSERT_FALSE(type);
  EXPECT_NE(type.error().find("epsilon_xy"), std::string::npos) << type.error();

  EXPECT_TRUE(parseScanMatcherOdometryOptions(""));
  EXPECT_TRUE(validate(ScanMatcherOdometryOptions{}));
}

TEST(ScanMatcherOdometry, OptionsLoadFromAFile) {
  lidarmap::testing::TempDir dir;
  const std::string path = dir.path() + "/odo.yaml";
  {
    std::ofstream f(path);
    f << "max_correspondence_dist: 0.5\nhuber_delta: 0\n";
  }
  auto r = loadScanMatcherOdometryOptions(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_DOUBLE_EQ(r->max_correspondence_dist, 0.5);
  EXPECT_DOUBLE_EQ(r->huber_delta, 0.0);
  auto missing = loadScanMatcherOdometryOptions(dir.path() + "/nope.yaml");
  EXPECT_FALSE(missing);
}

}  // namespace
}  // namespace lidarmap::slam
