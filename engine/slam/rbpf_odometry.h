#pragma once

#include <memory>
#include <optional>
#include <string>

#include "geometry/pose2d.h"
#include "scan/laser_scan.h"
#include "slam/scan_matcher_odometry.h"

namespace lidarmap::slam {

// Where the particle filter's odometry comes from.
enum class RbpfOdometrySource {
  kAuto,          // laser odometry, with the wheel increment as its prior where there is one
  kWheel,         // the recording's wheel odometry as it is
  kLaser,         // laser odometry alone (the wheels ignored)
  kLaserOnWheel,  // laser odometry with the wheel increment as its prior
  kWheelLaser,    // the wheels for the filter's motion, laser odometry for the poses in between
};

// "auto", "wheel", "laser", "laser+wheel", "wheel+laser"; nullopt for anything else.
std::optional<RbpfOdometrySource> parseRbpfOdometrySource(const std::string& name);

// The odometry pose the particle filter gets for each scan, as laser_scan_matcher supplies it in
// front of gmapping: with kAuto / kLaserOnWheel the keyframe scan matcher (ScanMatcherOdometry)
// seeded with the wheel odometry's increment since the last scan that had one (so that between
// filter updates the poses follow the scans, whose increments are far better than wheels' over a
// second or two, and the wheels still carry the matcher through what the scans cannot see);
// with kWheel the wheel pose (the last one standing for a scan without); with kLaser the matcher
// alone. With wheel odometry the scan matcher's increment is taken only where it is credible: a
// rejected match, or one that disagrees with the wheels' increment by more than kGateTranslation
// or kGateRotation (a wrong basin: the MIT CSAIL log's 5 Hz scans, 0.2 m and up to 0.8 rad
// apart; its map tore with 0.1 m / 0.1 rad and came out clean with 0.05 m), gives way to the
// wheels' increment for that scan. At 50 Hz even wheels slipping 0.1 m per metre stay inside.
// Not thread-safe; deterministic.
class RbpfOdometry {
 public:
  static constexpr double kGateTranslation = 0.05;  // m per scan
  static constexpr double kGateRotation = 0.1;      // rad per scan

  explicit RbpfOdometry(RbpfOdometrySource source = RbpfOdometrySource::kAuto,
                        ScanMatcherOdometryOptions laser = {});

  Pose2D process(const LaserScan& scan, const std::optional<Pose2D>& wheel);
  // With kWheelLaser (and kAuto on wheels): the laser odometry pose of the last processed scan,
  // for the filter's poses between its updates; nullopt for the other sources.
  const std::optional<Pose2D>& localPose() const { return local_; }

  // What ran: "wheel", "laser" or "laser+wheel" (kAuto: "laser" until a scan had wheel odometry).
  std::string describe() const;
  // The scan matcher, null with kWheel.
  const ScanMatcherOdometry* laser() const { return laser_.get(); }
  // Scans whose scan-matcher increment gave way to the wheels' (see above).
  uint64_t wheelFallbacks() const { return wheel_fallbacks_; }

 private:
  RbpfOdometrySource source_;
  std::unique_ptr<ScanMatcherOdometry> laser_;
  std::optional<Pose2D> last_wheel_;
  bool saw_wheel_ = false;
  bool started_ = false;
  Pose2D pose_;        // the pose returned last
  Pose2D last_laser_;  // the scan matcher's pose at the last scan
  std::optional<Pose2D> local_;
  uint64_t wheel_fallbacks_ = 0;
};

}  // namespace lidarmap::slam
