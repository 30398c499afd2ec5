#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "geometry/pose2d.h"
#include "scan/laser_scan.h"
#include "sim/noise_model.h"
#include "sim/robot_path.h"
#include "sim/world.h"

namespace lidarmap::sim {

// Beam geometry of one scan in the robot frame (x forward, y left).
struct BeamGeometry {
  double angle_min = -3.0 * M_PI / 4.0;   // rad (device -45 deg = robot -135 deg)
  double angle_increment = M_PI / 360.0;  // rad (0.5 deg)
  int count = 541;
  double scan_period = 0.02;  // s (50 Hz)
};

// Wheel odometry error model: random-walk errors whose variance grows with the distance driven
// and the angle turned, so that the error over a stretch of path does not depend on how often
// odometry is sampled (20 ms at 50 Hz, 40 ms at 25 Hz, ...). After driving 1 m the distance error
// has the sigma translation_slip * 1 m and the heading error rotation_per_meter rad; after turning
// 1 rad the heading error has the sigma rotation_slip rad; over longer stretches both grow with the
// square root of the length.
struct OdometryNoise {
  double translation_slip = 0.02;    // sigma of the distance error per sqrt(m driven), m
  double rotation_slip = 0.02;       // sigma of the heading error per sqrt(rad turned), rad
  double rotation_per_meter = 0.02;  // sigma of the heading error per sqrt(m driven), rad
};

struct SimOptions {
  NoiseModel noise;
  OdometryNoise odometry;
  uint64_t seed = 1;
  int people = 0;              // walking people (two-leg circles) in the world
  double sensor_offset_x = 0;  // m, laser mounted ahead of the robot centre
};

// One simulated scan with its ground truth.
struct SimulatedScan {
  LaserScan scan;              // ranges in m, 0 = no return; intensities set
  Pose2D truth;                // ground-truth pose of the laser at the scan's time
  Pose2D odometry;             // wheel odometry pose (drifts), same frame convention
  std::vector<Circle> people;  // where the people stood for this scan
};

// Casts LMS100 beams into a World along a RobotPath with the datasheet noise. Deterministic: the
// scan with a given index is the same for a given seed, whatever order scans are requested in
// (odometry, which integrates, is deterministic when scans are requested in increasing order).
class SimulatedScanner {
 public:
  SimulatedScanner(World world, RobotPath path, SimOptions options = {});

  // The scan number `index`, taken at time index * geometry.scan_period.
  SimulatedScan scan(uint64_t index, const BeamGeometry& geometry);

  const World& world() const { return world_; }
  const RobotPath& path() const { return path_; }
  const SimOptions& options() const { return options_; }
  // The per-device systematic range error in use, m.
  double systematicError() const { return systematic_; }
  // The people's leg circles at time t (s): two legs each, a function of t only.
  std::vector<Circle> peopleAt(double t) const;

 private:
  // A person walking back and forth between A and B (m) at `speed` (m/s); `phase` (s) shifts
  // the walk in time.
  struct Walker {
    double ax, ay, bx, by;
    double speed, phase;
  };
  void placeWalkers();

  World world_;
  RobotPath path_;
  SimOptions options_;
  double systematic_ = 0.0;
  std::vector<Walker> walkers_;
  // odometry integration state
  bool have_last_ = false;
  uint64_t last_index_ = 0;
  Pose2D last_truth_, odom_;
};

}  // namespace lidarmap::sim
