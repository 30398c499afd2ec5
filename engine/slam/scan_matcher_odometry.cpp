#include "slam/scan_matcher_odometry.h"

#include <yaml-cpp/yaml.h>

#include <cassert>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "common/yaml_options.h"
#include "slam/icp_point_to_line.h"

namespace lidarmap::slam {

Status validate(const ScanMatcherOdometryOptions& o) {
  auto bad = [](const char* key, const std::string& why) {
    return Status::failure(std::string(key) + ": " + why);
  };
  if (!(o.kf_dist_linear >= 0 && o.kf_dist_linear <= 10))
    return bad("kf_dist_linear", "must be 0..10 m");
  if (!(o.kf_dist_angular >= 0 && o.kf_dist_angular <= M_PI))
    return bad("kf_dist_angular", "must be 0..pi rad");
  if (o.max_iterations < 1 || o.max_iterations > 100)
    return bad("max_iterations", "must be 1..100");
  if (!(o.max_correspondence_dist > 0.005 && o.max_correspondence_dist <= 5))
    return bad("max_correspondence_dist", "must be in (0.005, 5] m");
  if (!(o.epsilon_xy > 0)) return bad("epsilon_xy", "must be > 0");
  if (!(o.epsilon_theta > 0)) return bad("epsilon_theta", "must be > 0");
  if (!(o.max_linear_correction > 0)) return bad("max_linear_correction", "must be > 0");
  if (!(o.max_angular_correction_deg > 0 && o.max_angular_correction_deg <= 180))
    return bad("max_angular_correction_deg", "must be in (0, 180] deg");
  if (!(o.min_range >= 0)) return bad("min_range", "must be >= 0");
  if (!(o.max_range > o.min_range)) return bad("max_range", "must be > min_range");
  if (!(o.outliers_maxPerc > 0 && o.outliers_maxPerc <= 1))
    return bad("outliers_maxPerc", "must be in (0, 1]");
  if (!(o.huber_delta >= 0)) return bad("huber_delta", "must be >= 0");
  if (o.normal_neighbours < 1 || o.normal_neighbours > 50)
    return bad("normal_neighbours", "must be 1..50");
  if (!(o.clustering_threshold > 0 && o.clustering_threshold <= 5))
    return bad("clustering_threshold", "must be in (0, 5] m");
  if (o.min_correspondences < 3) return bad("min_correspondences", "must be >= 3");
  if (!(o.prior_weight_linear >= 0)) return bad("prior_weight_linear", "must be >= 0");
  if (!(o.prior_weight_angular >= 0)) return bad("prior_weight_angular", "must be >= 0");
  return Status::success();
}

Result<ScanMatcherOdometryOptions> parseScanMatcherOdometryOptions(const std::string& text) {
  using R = Result<ScanMatcherOdometryOptions>;
  ScanMatcherOdometryOptions o;
  auto dbl = [](double& field) {
    return [&field](const YAML::Node& n) { field = n.as<double>(); };
  };
  auto integer = [](int& field) { return [&field](const YAML::Node& n) { field = n.as<int>(); }; };
  std::map<std::string, std::function<void(const YAML::Node&)>> setters = {
      {"kf_dist_linear", dbl(o.kf_dist_linear)},
      {"kf_dist_angular", dbl(o.kf_dist_angular)},
      {"max_iterations", integer(o.max_iterations)},
      {"max_correspondence_dist", dbl(o.max_correspondence_dist)},
      {"epsilon_xy", dbl(o.epsilon_xy)},
      {"epsilon_theta", dbl(o.epsilon_theta)},
      {"max_linear_correction", dbl(o.max_linear_correction)},
      {"max_angular_correction_deg", dbl(o.max_angular_correction_deg)},
      {"min_range", dbl(o.min_range)},
      {"max_range", dbl(o.max_range)},
      {"outliers_maxPerc", dbl(o.outliers_maxPerc)},
      {"huber_delta", dbl(o.huber_delta)},
      {"normal_neighbours", integer(o.normal_neighbours)},
      {"clustering_threshold", dbl(o.clustering_threshold)},
      {"min_correspondences", integer(o.min_correspondences)},
      {"prior_weight_linear", dbl(o.prior_weight_linear)},
      {"prior_weight_angular", dbl(o.prior_weight_angular)},
      {"constant_velocity_prior",
       [&](const YAML::Node& n) { o.constant_velocity_prior = n.as<bool>(); }},
  };
  if (auto s = applyYamlOptions(text, setters,
                                "laser odometry options: kf_dist_linear, kf_dist_angular, "
                                "max_iterations, max_correspondence_dist, ...");
      !s) {
    return Result<ScanMatcherOdometryOptions>::failure(s.error());
  }
  if (auto s = validate(o); !s) return R::failure(s.error());
  return o;
}

Result<ScanMatcherOdometryOptions> loadScanMatcherOdometryOptions(const std::string& path) {
  return loadOptionsFile(path, &parseScanMatcherOdometryOptions);
}

ScanMatcherOdometry::ScanMatcherOdometry(ScanMatcherOdometryOptions options)
    : options_(std::move(options)) {
  assert(validate(options_).ok());
}

void ScanMatcherOdometry::reset() {
  started_ = false;
  pose_ = keyframe_pose_ = last_delta_ = Pose2D{};
  last_dt_ = last_stamp_ = 0.0;
  keyframe_ = IcpTarget();
  covariance_.setZero();
  last_valid_ = false;
  stats_ = ScanMatcherOdometryStats{};
}

void ScanMatcherOdometry::scanToPoints(const LaserScan& scan, std::vector<Eigen::Vector2d>& out) {
  const std::size_t n = scan.size();
  if (cos_.size() != n || cached_min_ != scan.angle_min || cached_inc_ != scan.angle_increment) {
    cos_.resize(n);
    sin_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      cos_[i] = std::cos(scan.angle(i));
      sin_[i] = std::sin(scan.angle(i));
    }
    cached_min_ = scan.angle_min;
    cached_inc_ = scan.angle_increment;
  }
  out.clear();
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!scan.valid(i)) continue;
    const double r = scan.ranges[i];
    if (r < options_.min_range || r > options_.max_range) continue;
    out.emplace_back(r * cos_[i], r * sin_[i]);
  }
}

void ScanMatcherOdometry::takeKeyframe(std::vector<Eigen::Vector2d> points, const Pose2D& pose) {
  keyframe_ = IcpTarget(std::move(points), options_.max_correspondence_dist,
                        options_.normal_neighbours, options_.clustering_threshold);
  keyframe_pose_ = pose;
  ++stats_.keyframes;
}

Pose2D ScanMatcherOdometry::process(const LaserScan& scan,
                                    const std::optional<Pose2D>& prior_delta) {
  ++stats_.scans;
  scanToPoints(scan, points_);
  if (!started_) {
    started_ = true;
    pose_ = Pose2D{};
    last_delta_ = Pose2D{};
    last_stamp_ = scan.stamp;
    last_dt_ = 0.0;
    covariance_.setZero();
    last_valid_ = true;
    takeKeyframe(points_, pose_);
    return pose_;
  }

  // The initial guess: the previous pose moved by the prior increment.
  const double dt = scan.stamp - last_stamp_;
  Pose2D delta;
  if (prior_delta) {
    delta = *prior_delta;
  } else if (options_.constant_velocity_prior) {
    delta = last_delta_;
    // Scans are not always evenly spaced (a dropped scan doubles the gap): scale the motion by
    // the ratio of the gaps when both are known and the ratio is plausible.
    if (dt > 0.0 && last_dt_ > 0.0) {
      const double k = dt / last_dt_;
      if (k > 0.2 && k < 5.0)
        delta = Pose2D{delta.x * k, delta.y * k, normalizeAngle(delta.theta * k)};
    }
  }
  const Pose2D guess_odom = pose_.compose(delta);
  const Pose2D guess_rel = keyframe_pose_.inverse().compose(guess_odom);

  IcpParams p;
  p.max_iterations = options_.max_iterations;
  p.max_correspondence_dist = options_.max_correspondence_dist;
  p.epsilon_xy = options_.epsilon_xy;
  p.epsilon_theta = options_.epsilon_theta;
  p.outliers_max_perc = options_.outliers_maxPerc;
  p.huber_delta = options_.huber_delta;
  p.prior_weight_linear = options_.prior_weight_linear;
  p.prior_weight_angular = options_.prior_weight_angular;
  p.min_correspondences = options_.min_correspondences;
  const IcpResult m = alignPointToLine(keyframe_, points_, guess_rel, p);
  stats_.iterations += static_cast<uint64_t>(m.iterations);

  const double corr_lin = std::hypot(m.pose.x - guess_rel.x, m.pose.y - guess_rel.y);
  const double corr_ang = std::abs(normalizeAngle(m.pose.theta - guess_rel.theta));
  last_valid_ = m.valid && corr_lin <= options_.max_linear_correction &&
                corr_ang <= degToRad(options_.max_angular_correction_deg);

  Pose2D now;
  if (last_valid_) {
    if (!m.converged) ++stats_.not_converged;
    now = keyframe_pose_.compose(m.pose);
    // The match covariance is in the keyframe frame; rotate it into the odometry frame.
    Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
    const double c = std::cos(keyframe_pose_.theta), s = std::sin(keyframe_pose_.theta);
    rot.topLeftCorner<2, 2>() << c, -s, s, c;
    covariance_ = rot * m.covariance * rot.transpose();
  } else {
    // Keep the guess, and start again from this scan as the keyframe.
    ++stats_.failed;
    now = guess_odom;
    const double l = options_.max_linear_correction;
    const double a = degToRad(options_.max_angular_correction_deg);
    covariance_ = Eigen::Vector3d(l * l, l * l, a * a).asDiagonal();
  }

  last_delta_ = pose_.inverse().compose(now);
  pose_ = now;
  last_dt_ = dt;
  last_stamp_ = scan.stamp;

  const Pose2D from_kf = keyframe_pose_.inverse().compose(pose_);
  if (!last_valid_ || std::hypot(from_kf.x, from_kf.y) >= options_.kf_dist_linear ||
      std::abs(from_kf.theta) >= options_.kf_dist_angular) {
    takeKeyframe(std::move(points_), pose_);
    points_ = {};
  }
  return pose_;
}

}  // namespace lidarmap::slam
