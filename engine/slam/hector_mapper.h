#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "geometry/pose2d.h"
#include "scan/laser_scan.h"
#include "slam/hector_options.h"
#include "slam/occupancy_grid.h"

namespace lidarmap::slam {

// Figures of a mapping run, for the RESULT line and the GUI.
struct HectorStats {
  uint64_t scans = 0;
  uint64_t map_updates = 0;
  uint64_t poor_matches = 0;  // matches judged poor (low score or implausible jump)
  uint64_t recoveries = 0;    // poor matches the correlative search improved
  uint64_t unobservable = 0;  // scans with a direction they say nothing about (see normal_projection)
  double last_score = 0;      // mean occupancy at the scan endpoints after the match (0..1)
};

// A Hector-style mapper (Kohlbrecher et al., "A flexible and scalable SLAM system with full 3D
// motion estimation", SSRR 2011): multi-resolution log-odds grids, each scan matched to the map by
// Gauss-Newton on the bilinearly interpolated occupancy, from the coarsest level to the finest,
// the map updated only after the robot moved or turned enough. No odometry needed.
// Unlike hector_mapping, a poor match (large turns between scans of a log recorded at a few hertz)
// is detected and recovered by a correlative search before refining. Deterministic.
class HectorMapper {
 public:
  explicit HectorMapper(HectorOptions options = {});

  // Processes one scan; `odometry` is the robot's odometry pose at the scan (used as the prior
  // when options.use_odometry). Returns the laser's estimated pose in the map frame.
  Pose2D process(const LaserScan& scan, const std::optional<Pose2D>& odometry = std::nullopt);

  Pose2D pose() const { return pose_; }
  const OccupancyGrid& map(int level = 0) const { return *levels_[level]; }
  int levels() const { return static_cast<int>(levels_.size()); }
  const HectorStats& stats() const { return stats_; }
  const HectorOptions& options() const { return options_; }

  // Matches `points` (laser frame, m) to the map starting from `start`; exposed for tests.
  // `prior` anchors the directions the scan leaves unconstrained (defaults to `start`).
  Pose2D match(const std::vector<double>& px, const std::vector<double>& py, const Pose2D& start,
               const std::optional<Pose2D>& prior = std::nullopt) const;
  // lambda_min / lambda_max of the translational information the scan's surfaces give (map
  // gradients projected on the scan normals, finest level): near 0 in a featureless corridor.
  // `weak` receives the unit direction of lambda_min. Uses the normals of the last processed scan.
  double translationalConditioning(const std::vector<double>& px, const std::vector<double>& py,
                                   const Pose2D& pose, double* weak_x = nullptr, double* weak_y = nullptr) const;
  void setNormalsFor(const std::vector<double>& px, const std::vector<double>& py) { computeNormals(px, py); }
  // Mean occupancy probability at the points' cells on level `level` (0..1).
  double score(const std::vector<double>& px, const std::vector<double>& py, const Pose2D& pose, int level = 0) const;

 private:
  Pose2D gaussNewton(const OccupancyGrid& g, const std::vector<double>& px, const std::vector<double>& py,
                     Pose2D pose, int iterations, const Pose2D& prior) const;
  // Unit surface normals of the scan points (laser frame) from their neighbours; (0, 0) where the
  // neighbourhood gives no surface.
  void computeNormals(const std::vector<double>& px, const std::vector<double>& py);
  bool project_ = false;  // match() projects gradients on the normals (options.normal_projection)
  bool odometry_prior_ = false;  // the current scan's prior comes from odometry
  std::vector<double> nx_, ny_;  // normals of the scan being processed (match() uses them)
  std::vector<char> sparse_;     // 1: no normal and no neighbour within kDenseGap
  // Velocity (robot frame; m/s, m/s, rad/s) of the poses in the last velocity_window seconds.
  Pose2D estimatedVelocity() const;
  Pose2D correlativeSearch(const std::vector<double>& px, const std::vector<double>& py, const Pose2D& prior) const;

  const HectorOptions options_;
  std::vector<std::unique_ptr<OccupancyGrid>> levels_;
  Pose2D pose_;
  double stamp_ = 0;
  struct StampedPose {
    double stamp;
    Pose2D pose;
    bool constrained = true;  // well constrained (cruise_min_conditioning): it measures the cruise
  };
  // Refits the cruise velocity from history_ (see HectorOptions::cruise_velocity_window).
  void updateCruiseVelocity();
  // Where the pose goes along a direction the scan leaves open (see HectorOptions::
  // unobservable_odometry and cruise_velocity_window).
  Pose2D unobservableAnchor(const Pose2D& prior, const Pose2D& estimate,
                            const std::optional<Pose2D>& odometry_step, const LaserScan& scan) const;
  std::deque<StampedPose> history_;  // the estimates of the velocity windows
  bool cruise_valid_ = false;
  double cruise_vx_ = 0, cruise_vy_ = 0;  // robot frame, m/s
  Pose2D last_update_pose_;
  std::optional<Pose2D> last_odometry_;
  bool have_map_ = false;
  double typical_score_ = 0;  // running mean of good matches' scores
  HectorStats stats_;
};

}  // namespace lidarmap::slam
