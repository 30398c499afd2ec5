#include "slam/rbpf_odometry.h"

#include <cmath>
#include <cstdlib>

namespace lidarmap::slam {

std::optional<RbpfOdometrySource> parseRbpfOdometrySource(const std::string& name) {
  if (name == "auto") return RbpfOdometrySource::kAuto;
  if (name == "wheel") return RbpfOdometrySource::kWheel;
  if (name == "laser") return RbpfOdometrySource::kLaser;
  if (name == "laser+wheel") return RbpfOdometrySource::kLaserOnWheel;
  if (name == "wheel+laser") return RbpfOdometrySource::kWheelLaser;
  return std::nullopt;
}

RbpfOdometry::RbpfOdometry(RbpfOdometrySource source, ScanMatcherOdometryOptions laser)
    : source_(source) {
  if (source_ != RbpfOdometrySource::kWheel)
    laser_ = std::make_unique<ScanMatcherOdometry>(std::move(laser));
}

Pose2D RbpfOdometry::process(const LaserScan& scan, const std::optional<Pose2D>& wheel) {
  std::optional<Pose2D> prior;
  if (wheel && last_wheel_) prior = last_wheel_->inverse().compose(*wheel);
  if (wheel) {
    last_wheel_ = wheel;
    saw_wheel_ = true;
  }
  static const bool kOld = std::getenv("PF_OLDAUTO") != nullptr;
  local_.reset();
  switch (source_) {
    case RbpfOdometrySource::kWheel:
      return last_wheel_.value_or(Pose2D{});
    case RbpfOdometrySource::kLaser:
      return laser_->process(scan, std::nullopt);
    case RbpfOdometrySource::kAuto:
      if (!saw_wheel_ || kOld) break;
      [[fallthrough]];
    case RbpfOdometrySource::kWheelLaser:
      local_ = laser_->process(scan, prior);
      return last_wheel_.value_or(Pose2D{});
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
    case RbpfOdometrySource::kAuto:
      break;
  }
  return saw_wheel_ ? "wheel+laser" : "laser";
}

}  // namespace lidarmap::slam
