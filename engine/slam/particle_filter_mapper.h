#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "geometry/pose2d.h"
#include "scan/laser_scan.h"
#include "slam/rbpf_motion_model.h"
#include "slam/rbpf_options.h"
#include "slam/rbpf_scan_matcher.h"
#include "slam/tiled_grid.h"

namespace lidarmap::slam {

// One filter update in a particle's history. Resampled particles share their ancestors' nodes.
struct RbpfTrajectoryNode {
  Pose2D pose;        // the particle's laser pose at the update, map frame
  Pose2D odometry;    // the odometry pose of that scan
  Pose2D local;       // the local (laser odometry) pose of that scan, = odometry without one
  uint64_t scan = 0;  // index of that scan among the processed ones (0-based)
  std::shared_ptr<const RbpfTrajectoryNode> parent;  // the previous update, null at the first scan
};

struct RbpfParticle {
  Pose2D pose;                                     // current laser pose, map frame
  double log_weight = 0.0;                         // accumulated since the last resampling
  double weight = 1.0;                             // normalised
  TiledGrid map;                                   // tiles shared with relatives until written
  std::shared_ptr<const RbpfTrajectoryNode> node;  // the last filter update
};

struct RbpfStats {
  uint64_t scans = 0;
  uint64_t updates = 0;  // filter updates (match, weight, resample?, map update)
  uint64_t resamplings = 0;
  uint64_t failed_matches = 0;  // particle matches below minimumScore (motion sample kept)
  uint64_t local_motion = 0;    // updates whose motion was the local odometry's (see process)
  double neff = 0.0;            // N_eff after the last update's weighting
  double last_update_ms = 0.0;  // wall time of the last filter update
};

// The improved proposal of one particle (Grisetti et al. 2007, eqs. 9-12).
struct RbpfProposal {
  Pose2D matched;               // the scan matcher's mode (Gauss-Newton)
  double score = 0.0;           // its kernel matching score (RbpfScanMatcher::score)
  Pose2D mean;                  // the proposal's mean: the mode itself
  Eigen::Matrix3d covariance;   // (x, y, theta) covariance, m^2 / rad^2
  double log_normaliser = 0.0;  // log sum over the samples of likelihood x motion prior
};

// A gmapping-style Rao-Blackwellized particle filter mapper (Grisetti, Stachniss, Burgard,
// "Improved techniques for grid mapping with Rao-Blackwellized particle filters", T-RO 2007):
// each particle carries a pose, a weight, its own map and its history. Per filter update and per
// particle: draw from the motion model, match the scan onto the particle's map (Hector's
// Gauss-Newton on the interpolated occupancy, coarse to fine, the odometry prediction as prior)
// from that sample or from the prediction, whichever scores better (the prediction rescues a
// sample drawn outside the matcher's basin; Grisetti's paper matches from it), sample poses
// around the mode, weight each by the observation likelihood and the motion prior, fit the
// covariance of a Gaussian centred on the mode and draw the new pose from it; the particle's
// weight grows by the normaliser (the samples' summed weight).
// The weights are normalised and the particles resampled (systematic) only when
// N_eff < resampleThreshold * N; then every particle's map integrates the scan. Updates happen
// only after linearUpdate / angularUpdate (or temporalUpdate); between them particles follow the
// odometry. Per-particle work runs on options.threads threads; the result depends only on the
// seed (each particle's random stream is seeded from (seed, particle, update)).
class ParticleFilterMapper {
 public:
  explicit ParticleFilterMapper(RbpfOptions options = {});

  // Processes one scan with the laser's odometry pose at that scan (any fixed odometry frame).
  // Returns the best particle's laser pose in the map frame, whose origin is the first scan's
  // local pose (its odometry pose without one), so that the map frame is that odometry's frame
  // where it has not drifted. (Anchored on the MIT CSAIL log's wheel odometry, 576 m from its
  // origin and turned by -129 degrees, the same filter and local odometry tore the map.)
  // `local`, where given (for every scan), is a smoother odometry of the same motion (a scan
  // tracker beside wheel odometry): between two updates the particles follow it instead of
  // `odometry`, it measures the distance and turn that trigger an update, and the matches may
  // start from its prediction. The motion model, its noise and the matching prior stay
  // `odometry`'s, widened by the local odometry's disagreement with it, unless the two disagree by
  // more than kMotionGate sigmas: then the local increment is the update's motion.
  Pose2D process(const LaserScan& scan, const Pose2D& odometry,
                 const std::optional<Pose2D>& local = std::nullopt);

  // Whether the last process() call ran a filter update.
  bool lastWasUpdate() const { return last_was_update_; }
  const std::vector<RbpfParticle>& particles() const { return particles_; }
  // The particle of largest weight (gmapping's best particle).
  int bestIndex() const { return best_; }
  const RbpfParticle& best() const { return particles_[best_]; }
  const TiledGrid& map() const { return particles_[best_].map; }
  // The best particle's laser pose at every processed scan (map frame), from its ancestry: its
  // update poses, and between two updates the odometry from the earlier one with the correction
  // that the later one found spread evenly over the scans in between (no jumps).
  std::vector<Pose2D> trajectory() const;
  // Memory the particles' maps hold, shared tiles counted once.
  std::size_t memoryBytes() const;
  const RbpfStats& stats() const { return stats_; }
  const RbpfOptions& options() const { return options_; }

  // The improved proposal on `map` for the beams of a scan, matching from `start`, with the
  // motion prior of the increment `delta` applied at `from`. Exposed for tests.
  // `extra_xy` / `extra_theta` widen the motion model (RbpfMotionModel::sigmas).
  RbpfProposal propose(const TiledGrid& map, const RbpfBeams& beams, const Pose2D& start,
                       const Pose2D& from, const Pose2D& delta, double extra_xy = 0.0,
                       double extra_theta = 0.0) const;
  const RbpfScanMatcher& matcher() const { return matcher_; }
  const RbpfMotionModel& motionModel() const { return motion_; }

  // A random stream that depends only on (seed, a, b).
  static std::mt19937_64 makeRng(uint64_t seed, uint64_t a, uint64_t b);

 private:
  void filterUpdate(const LaserScan& scan, const Pose2D& odometry, const Pose2D& local,
                    double max_urange);
  // Runs fn(i) for every particle index, spread over the worker threads.
  template <typename Fn>
  void forEachParticle(const Fn& fn);

  const RbpfOptions options_;
  RbpfMotionModel motion_;
  RbpfScanMatcher matcher_;
  std::vector<RbpfParticle> particles_;
  int best_ = 0;
  bool started_ = false;
  bool last_was_update_ = false;
  Pose2D last_update_odometry_;
  Pose2D last_local_;
  double last_update_stamp_ = 0.0;
  double travelled_ = 0.0, turned_ = 0.0;  // since the last update
  std::vector<Pose2D> odometry_log_;       // every processed scan's odometry pose
  std::vector<Pose2D> local_log_;          // ... and local pose (= odometry without one)
  Pose2D last_update_local_;
  RbpfStats stats_;
};

}  // namespace lidarmap::slam
