#include "slam/rbpf_odometry.h"

#include <cmath>

namespace lidarmap::slam {

std::optional<RbpfOdometrySource> parseRbpfOdometrySource(const std::string& name) {
  if (name == "auto") return RbpfOdometrySource::kAuto;
  if (name == "wheel") return RbpfOdometrySource::kWheel;
  if (name == "laser") return RbpfOdometrySource::kLaser;
  if (name == "laser+wheel") return RbpfOdometrySource::kLaserOnWheel;
  if (name == "wheel+laser") return RbpfOdometrySource::kWheelLaser;
  if (name == "wheel+hector") return RbpfOdometrySource::kWheelHector;
  return std::nullopt;
}

RbpfOdometry::RbpfOdometry(RbpfOdometrySource source, ScanMatcherOdometryOptions laser)
    : source_(source), laser_options_(std::move(laser)) {
  if (source_ == RbpfOdometrySource::kWheelHector) hector_ = std::make_unique<HectorMapper>();
  if (source_ == RbpfOdometrySource::kLaser || source_ == RbpfOdometrySource::kLaserOnWheel ||
      source_ == RbpfOdometrySource::kWheelLaser)
    laser_ = std::make_unique<ScanMatcherOdometry>(laser_options_);
}

Pose2D RbpfOdometry::trackLocal(const LaserScan& scan, const std::optional<Pose2D>& wheel,
                                const std::optional<Pose2D>& prior) {
  const Pose2D tracked = hector_ ? hector_->process(scan, wheel) : laser_->process(scan, prior);
  if (!local_) {
    last_tracker_ = tracked;
    last_stamp_ = scan.stamp;
    return tracked;
  }
  Pose2D step = last_tracker_.inverse().compose(tracked);
  last_tracker_ = tracked;
  const double dt = std::max(0.0, scan.stamp - last_stamp_);
  last_stamp_ = scan.stamp;
  if (prior) {
    const double gate_t = std::max(kLocalGateMinTranslation, kLocalGateTranslation * dt);
    const double gate_r = std::max(kLocalGateMinRotation, kLocalGateRotation * dt);
    if (std::hypot(step.x - prior->x, step.y - prior->y) > gate_t ||
        std::abs(normalizeAngle(step.theta - prior->theta)) > gate_r) {
      step = *prior;
      ++wheel_fallbacks_;
    }
  }
  return local_->compose(step);
}

Pose2D RbpfOdometry::process(const LaserScan& scan, const std::optional<Pose2D>& wheel) {
  std::optional<Pose2D> prior;
  if (wheel && last_wheel_) prior = last_wheel_->inverse().compose(*wheel);
  if (wheel) {
    last_wheel_ = wheel;
    saw_wheel_ = true;
  }
  if (source_ == RbpfOdometrySource::kAuto && !started_) {
    // Decided once, at the first scan, so that the frames do not change in the middle of a run.
    source_ = saw_wheel_ ? RbpfOdometrySource::kWheelHector : RbpfOdometrySource::kLaser;
    if (source_ == RbpfOdometrySource::kWheelHector) {
      hector_ = std::make_unique<HectorMapper>();
    } else {
      laser_ = std::make_unique<ScanMatcherOdometry>(laser_options_);
    }
  }
  switch (source_) {
    case RbpfOdometrySource::kWheel:
      return last_wheel_.value_or(Pose2D{});
    case RbpfOdometrySource::kLaser:
      started_ = true;
      return laser_->process(scan, std::nullopt);
    case RbpfOdometrySource::kWheelLaser:
    case RbpfOdometrySource::kWheelHector:
      started_ = true;
      local_ = trackLocal(scan, wheel, prior);
      return last_wheel_.value_or(Pose2D{});
    case RbpfOdometrySource::kAuto:
    case RbpfOdometrySource::kLaserOnWheel:
      break;
  }
  const Pose2D laser_pose = laser_->process(scan, prior);
  if (!started_) {
    started_ = true;
    pose_ = last_laser_ = laser_pose;
    return pose_;
  }
  Pose2D step = last_laser_.inverse().compose(laser_pose);
  last_laser_ = laser_pose;
  if (prior) {
    const bool credible = laser_->lastMatchValid() &&
                          std::hypot(step.x - prior->x, step.y - prior->y) <= kGateTranslation &&
                          std::abs(normalizeAngle(step.theta - prior->theta)) <= kGateRotation;
    if (!credible) {
      step = *prior;
      ++wheel_fallbacks_;
    }
  }
  pose_ = pose_.compose(step);
  return pose_;
}

std::string RbpfOdometry::describe() const {
  switch (source_) {
    case RbpfOdometrySource::kWheel:
      return "wheel";
    case RbpfOdometrySource::kLaser:
      return "laser";
    case RbpfOdometrySource::kLaserOnWheel:
      return "laser+wheel";
    case RbpfOdometrySource::kWheelLaser:
      return "wheel+laser";
    case RbpfOdometrySource::kWheelHector:
      return "wheel+hector";
    case RbpfOdometrySource::kAuto:
      break;
  }
  return "laser";  // kAuto before its first scan
}

}  // namespace lidarmap::slam
