#include "session/point_cloud_builder.h"

#include <cmath>

namespace lidarmap::session {

namespace {

// 21 bits per axis, offset so that +-2^20 voxels (52 km at 5 cm) fit.
uint64_t voxelKey(double x, double y, double z, double size) {
  const auto q = [size](double v) {
    const auto i = static_cast<int64_t>(std::floor(v / size)) + (int64_t{1} << 20);
    return static_cast<uint64_t>(i) & ((uint64_t{1} << 21) - 1);
  };
  return (q(x) << 42) | (q(y) << 21) | q(z);
}

}  // namespace

Status validate(const PointCloudOptions& o) {
  if (!std::isfinite(o.z_per_second) || o.z_per_second < 0.0 || o.z_per_second > 100.0)
    return Status::failure("z_per_second must be in [0, 100] m/s");
  if (!std::isfinite(o.sensor_height) || std::abs(o.sensor_height) > 100.0)
    return Status::failure("sensor_height must be in [-100, 100] m");
  if (!std::isfinite(o.voxel_size) || o.voxel_size < 0.0 || o.voxel_size > 10.0)
    return Status::failure("voxel_size must be in [0, 10] m");
  if (o.max_points == 0 || o.max_points > 200'000'000)
    return Status::failure("max_points must be in [1, 200000000]");
  return Status::success();
}

PointCloudBuilder::PointCloudBuilder(PointCloudOptions options) : options_(options) {
  cloud_.z_per_second = options_.z_per_second;
  cloud_.sensor_height = options_.sensor_height;
}

void PointCloudBuilder::clear() {
  const uint64_t epoch = cloud_.epoch + 1;
  cloud_ = PointCloud();
  cloud_.epoch = epoch;
  cloud_.z_per_second = options_.z_per_second;
  cloud_.sensor_height = options_.sensor_height;
  voxels_.clear();
  started_ = false;
}

void PointCloudBuilder::add(const LaserScan& scan, const Pose2D& laser_pose) {
  if (!started_) {
    t0_ = scan.stamp;
    started_ = true;
  }
  ++cloud_.scans;
  const bool rssi = scan.intensities.size() == scan.ranges.size();
  cloud_.has_intensity = cloud_.has_intensity || rssi;
  const double t = scan.stamp - t0_;
  const double z = options_.sensor_height + options_.z_per_second * t;
  const double c = std::cos(laser_pose.theta), s = std::sin(laser_pose.theta);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    if (!scan.valid(i)) continue;
    const double a = scan.angle(i);
    const double r = scan.ranges[i];
    const double lx = r * std::cos(a), ly = r * std::sin(a);
    const double x = laser_pose.x + c * lx - s * ly;
    const double y = laser_pose.y + s * lx + c * ly;
    if (options_.voxel_size > 0.0) {
      const uint64_t key = voxelKey(x, y, z, options_.voxel_size);
      if (voxels_.count(key)) {
        ++cloud_.merged;
        continue;
      }
      if (cloud_.size() >= options_.max_points) {
        ++cloud_.dropped;
        continue;
      }
      voxels_.insert(key);
    } else if (cloud_.size() >= options_.max_points) {
      ++cloud_.dropped;
      continue;
    }
    CloudPoint p;
    p.x = static_cast<float>(x);
    p.y = static_cast<float>(y);
    p.z = static_cast<float>(z);
    p.intensity = rssi ? scan.intensities[i] : 0.0f;
    p.time = static_cast<float>(t);
    cloud_.push_back(p);
  }
}

}  // namespace lidarmap::session
