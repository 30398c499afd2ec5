#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_set>

#include "common/result.h"
#include "geometry/point_cloud.h"
#include "geometry/pose2d.h"
#include "scan/laser_scan.h"

namespace lidarmap::session {

// How the registered scans become a 3D cloud.
//
// The z convention: the LMS100 sees one plane, so a point has no height of its own. Its z is
//   z = sensor_height + z_per_second * time,
// time being seconds since the cloud's first scan: with z_per_second > 0 the scans stack up
// as a "time tower" (walls become vertical sheets, a moving object leaves a slanted trail),
// with z_per_second = 0 the cloud is flat at the scanner's height. "Colour by height" is then
// colour by z. The PCD export writes exactly these points (fields x y z intensity time).
struct PointCloudOptions {
  double z_per_second = 0.05;  // m of z per s of time (20 s per metre); 0 = flat
  double sensor_height = 0.0;  // m, the scan plane above the floor
  // Voxel filter: only the first return in each cube of this edge (m, in x, y and z) is kept,
  // the others are counted as merged. 0 keeps every return.
  double voxel_size = 0.05;
  // The cap: beyond this many points returns are counted as dropped, never stored
  // (20 bytes per point plus the voxel index: ~100 MB at the default).
  std::size_t max_points = 2'000'000;
};

Status validate(const PointCloudOptions& o);

// Collects each mapped scan's valid returns, transformed by the mapper's laser pose into the
// map frame, with their time and RSSI, into a PointCloud with bounded memory (voxel filter and
// a cap, both counted). Not thread-safe: one thread adds; copies of cloud() may go anywhere.
class PointCloudBuilder {
 public:
  explicit PointCloudBuilder(PointCloudOptions options = {});

  // Adds the valid returns of `scan` taken at `laser_pose` (map frame).
  void add(const LaserScan& scan, const Pose2D& laser_pose);
  // Forgets every point; the next scan's stamp becomes time 0. The cloud's epoch changes.
  void clear();
  const PointCloud& cloud() const { return cloud_; }
  const PointCloudOptions& options() const { return options_; }

 private:
  const PointCloudOptions options_;
  PointCloud cloud_;
  std::unordered_set<uint64_t> voxels_;
  bool started_ = false;
  double t0_ = 0.0;  // stamp of the first scan, s
};

}  // namespace lidarmap::session
