#pragma once

#include <memory>
#include <optional>
#include <string>

#include "geometry/pose2d.h"
#include "scan/laser_scan.h"
#include "slam/hector_mapper.h"
#include "slam/scan_matcher_odometry.h"

namespace lidarmap::slam {

// Where the particle filter's odometry comes from.
enum class RbpfOdometrySource {
  kAuto,   // kWheelHector where the recording has wheel odometry (at its first scan), else kLaser
  kWheel,  // the recording's wheel odometry as it is
  kLaser,  // laser odometry alone (the wheels ignored)
  kLaserOnWheel,  // laser odometry with the wheel increment as its prior
  kWheelLaser,    // the wheels for the filter's motion, laser odometry for the poses in between
  kWheelHector,   // the wheels for the filter's motion, a Hector tracker for the poses in between
};

// "auto", "wheel", "laser", "laser+wheel", "wheel+laser", "wheel+hector"; nullopt for anything
// else.
std::optional<RbpfOdometrySource> parseRbpfOdometrySource(const std::string& name);

// The odometry the particle filter gets for each scan: the pose that drives its motion model
// (process()) and, for some sources, a local pose for the poses between its updates
// (localPose()).
// - kWheel: the wheel pose (the last one standing for a scan without).
// - kLaser: the keyframe scan matcher (ScanMatcherOdometry) alone, as laser_scan_matcher in
//   front of gmapping.
// - kLaserOnWheel: the scan matcher seeded with the wheel odometry's increment since the last
//   scan that had one; its increment is taken only where it is credible: a rejected match, or one
//   that disagrees with the wheels' increment by more than kGateTranslation or kGateRotation (the
//   MIT CSAIL log's 5 Hz scans, 0.2 m and up to 0.8 rad apart), gives way to the wheels'.
// - kWheelHector (kAuto on a recording with wheel odometry) and kWheelLaser: the wheels drive
//   the motion model and a local tracker on the scans (a HectorMapper with the wheels in the
//   directions the scans leave open, or the scan matcher) gives the local poses. With the laser
//   odometry as the motion, as kLaserOnWheel does, the filter followed the scan matcher where it
//   slides, along bare corridors, with every particle (the mean error over whole runs of the
//   simulated office building was 0.27 m, against 0.07 m on the bare wheels; see
//   tests/bench/slam_accuracy_all.py). The local increments too give way to the wheels' where
//   they disagree by more than the kLocalGate... (the tracker's own jumps when it closes a loop
//   on its map must not show between two filter updates).
// Not thread-safe; deterministic.
class RbpfOdometry {
 public:
  static constexpr double kGateTranslation = 0.05;  // m per scan
  static constexpr double kGateRotation = 0.1;      // rad per scan
  // The local tracker's increment between two scans dt apart gives way to the wheels' where they
  // differ by more than max(kLocalGateMin..., kLocalGate... * dt): 5 cm and 0.03 rad at 50 Hz
  // (the Hector tracker turned by 0.05 rad in one scan when it closed the loop of the simulated
  // `loop`), 0.2 m and 0.2 rad at the MIT CSAIL log's 5 Hz. Tighter (2 cm, 0.01 rad) took ten
  // times as many scans from the wheels where people walked and was worse there (24 vs 19 mm).
  static constexpr double kLocalGateTranslation = 1.0;      // m/s
  static constexpr double kLocalGateRotation = 1.0;         // rad/s
  static constexpr double kLocalGateMinTranslation = 0.05;  // m
  static constexpr double kLocalGateMinRotation = 0.03;     // rad

  explicit RbpfOdometry(RbpfOdometrySource source = RbpfOdometrySource::kAuto,
                        ScanMatcherOdometryOptions laser = {});

  Pose2D process(const LaserScan& scan, const std::optional<Pose2D>& wheel);
  // With kWheelHector and kWheelLaser (and kAuto on wheels): the local pose of the last
  // processed scan, for the filter's poses between its updates; nullopt for the other sources.
  const std::optional<Pose2D>& localPose() const { return local_; }
  // What ran: the source's name ("wheel+hector", "laser", ...; kAuto: "laser" until its first
  // scan, then what it chose).
  std::string describe() const;
  // The scan matcher, null where none runs (kWheel, kWheelHector, kAuto before its first scan or
  // on wheels).
  const ScanMatcherOdometry* laser() const { return laser_.get(); }
  // Scans whose scan-matcher (or local tracker's) increment gave way to the wheels' (see above).
  uint64_t wheelFallbacks() const { return wheel_fallbacks_; }

 private:
  // The local tracker's pose for this scan (kWheelHector / kWheelLaser).
  Pose2D trackLocal(const LaserScan& scan, const std::optional<Pose2D>& wheel,
                    const std::optional<Pose2D>& prior);

  RbpfOdometrySource source_;
  ScanMatcherOdometryOptions laser_options_;
  std::unique_ptr<ScanMatcherOdometry> laser_;
  std::unique_ptr<HectorMapper> hector_;
  std::optional<Pose2D> last_wheel_;
  bool saw_wheel_ = false;
  bool started_ = false;
  Pose2D pose_;                  // the pose returned last
  Pose2D last_laser_;            // the scan matcher's pose at the last scan
  std::optional<Pose2D> local_;  // the local pose returned last
  Pose2D last_tracker_;          // the local tracker's pose at the last scan
  double last_stamp_ = 0.0;
  uint64_t wheel_fallbacks_ = 0;
};

}  // namespace lidarmap::slam
