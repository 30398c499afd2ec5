#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "geometry/pose2d.h"
#include "scan/laser_scan.h"
#include "slam/icp_target.h"

namespace lidarmap::slam {

// Options of the laser odometry, named like laser_scan_matcher's parameters where they mean the
// same (its defaults), plus the range limits, robust weights and normal estimation of our ICP.
// Defaults live here and only here.
struct ScanMatcherOdometryOptions {
  double kf_dist_linear = 0.10;         // m moved from the keyframe before it is replaced
  double kf_dist_angular = 0.1745;      // rad turned (10 deg) before it is replaced
  int max_iterations = 10;              // ICP iterations per scan (1..100)
  double max_correspondence_dist = 0.3; // m, nearest keyframe point for a pairing
  double epsilon_xy = 1e-6;             // m; ICP converged when a step is below both epsilons
  double epsilon_theta = 1e-6;          // rad
  // A match that moves further than these from its initial guess is rejected (the guess is kept).
  double max_linear_correction = 0.50;      // m
  double max_angular_correction_deg = 45.0;  // deg
  // Only beams with a range in [min_range, max_range] (and inside the scan's own limits) are used.
  double min_range = 0.0;   // m
  double max_range = 30.0;  // m
  // Trimming: the best outliers_maxPerc of the pairings (by point-to-line residual) are kept.
  double outliers_maxPerc = 0.90;
  // Huber weight on the kept pairings: residuals beyond huber_delta count linearly (m; 0: off).
  double huber_delta = 0.03;
  // Normals: from up to normal_neighbours keyframe points on each side in scan order, no farther
  // than clustering_threshold (m) from the point.
  int normal_neighbours = 5;
  double clustering_threshold = 0.25;
  // Fewer kept pairings than this make the match fail.
  int min_correspondences = 30;
  // Weak pull towards the initial guess in the ICP normal equations (per m^2 and per rad^2).
  // Small against a scan with structure (~1e2..1e3 per pairing sum), it only decides directions
  // the scan leaves free, as along a featureless corridor.
  double prior_weight_linear = 1.0;
  double prior_weight_angular = 1.0;
  // Without a prior_delta, continue the last inter-scan motion (true) or assume standing (false).
  bool constant_velocity_prior = true;
};

// Checks ranges; the message names the option.
Status validate(const ScanMatcherOdometryOptions& o);
// Loads options from a YAML mapping; unknown keys and out-of-range values are rejected with the
// key named. Keys not given keep their defaults.
Result<ScanMatcherOdometryOptions> loadScanMatcherOdometryOptions(const std::string& yaml_path);
Result<ScanMatcherOdometryOptions> parseScanMatcherOdometryOptions(const std::string& yaml_text);

struct ScanMatcherOdometryStats {
  uint64_t scans = 0;
  uint64_t keyframes = 0;      // keyframes taken, the first scan's included
  uint64_t not_converged = 0;  // matches that used all max_iterations (the result is still used)
  uint64_t failed = 0;         // matches rejected (too few pairings, too large a correction)
  uint64_t iterations = 0;     // ICP iterations, summed
};

// Laser odometry as laser_scan_matcher computes it in front of gmapping: each scan is matched
// to the current keyframe by point-to-line ICP (slam/icp_point_to_line.h), starting from the last
// pose moved by the prior increment (wheel odometry when given, else constant velocity); the
// keyframe is replaced by the current scan only once the robot has moved kf_dist_linear or turned
// kf_dist_angular from it, so that a standing robot does not drift with the scan noise.
// Poses are of the laser in the odometry frame, whose origin is the first scan's pose.
// Not thread-safe; deterministic.
class ScanMatcherOdometry {
 public:
  explicit ScanMatcherOdometry(ScanMatcherOdometryOptions options = {});

  // Matches one scan and returns its odometry pose. prior_delta: the motion since the previous
  // scan in the previous scan's frame (e.g. odom_prev.inverse().compose(odom_now)).
  Pose2D process(const LaserScan& scan, const std::optional<Pose2D>& prior_delta = std::nullopt);

  // The last returned pose.
  const Pose2D& pose() const { return pose_; }
  // The pose of the current keyframe in the odometry frame.
  const Pose2D& keyframePose() const { return keyframe_pose_; }
  // Covariance of (x, y, theta) (m^2, rad^2) that the last match adds, in the odometry frame:
  // sigma^2 H^-1 of its ICP, H the Gauss-Newton Hessian and sigma^2 the residual variance.
  // For a failed match, the covariance of a guess (max_linear/angular_correction squared).
  const Eigen::Matrix3d& covariance() const { return covariance_; }
  // Whether the last scan's match was accepted.
  bool lastMatchValid() const { return last_valid_; }
  const ScanMatcherOdometryStats& stats() const { return stats_; }
  const ScanMatcherOdometryOptions& options() const { return options_; }
  // Forgets everything: the next scan is the origin again.
  void reset();

 private:
  // The usable beams of a scan as points in its robot frame, m.
  void scanToPoints(const LaserScan& scan, std::vector<Eigen::Vector2d>& out);
  void takeKeyframe(std::vector<Eigen::Vector2d> points, const Pose2D& pose);

  const ScanMatcherOdometryOptions options_;
  bool started_ = false;
  Pose2D pose_;
  Pose2D keyframe_pose_;
  Pose2D last_delta_;    // motion of the last scan, in the previous scan's frame
  double last_dt_ = 0.0; // s between the last two scans (0 when unknown)
  double last_stamp_ = 0.0;
  IcpTarget keyframe_;
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();
  bool last_valid_ = false;
  ScanMatcherOdometryStats stats_;
  std::vector<Eigen::Vector2d> points_;
  // Beam directions cached for the last scan geometry seen.
  std::vector<float> cos_, sin_;
  float cached_min_ = 0.0f, cached_inc_ = 0.0f;
};

}  // namespace lidarmap::slam
