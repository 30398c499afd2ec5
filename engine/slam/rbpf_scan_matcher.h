#pragma once

#include <vector>

#include "geometry/pose2d.h"
#include "scan/laser_scan.h"
#include "slam/rbpf_options.h"
#include "slam/tiled_grid.h"

namespace lidarmap::slam {

// The beams of one scan that the particle filter matches with, in the laser frame (m): each
// endpoint and its "free point", the endpoint moved back along the beam by one cell, and the
// endpoint's surface normal (estimateScanNormals; (0, 0) where none fits).
struct RbpfBeams {
  std::vector<double> x, y, fx, fy, nx, ny;
  std::vector<char> sparse;  // 1: no normal and no neighbour within 0.1 m (estimateScanNormals)
  std::size_t size() const { return x.size(); }
};

// gmapping's scan matcher over a particle's TiledGrid: each endpoint is paired with the nearest
// occupied cell within kernelSize cells whose counterpart near the free point is free (so a beam
// never pairs with the far side of a wall). The score, for hill climbing, sums
// exp(-d^2 / (2 sigma^2)); the log-likelihood, for the proposal and the weights, sums
// -d^2 / (2 lsigma^2), a beam without a pairing counting as (kernelSize + 1) cells away.
// Stateless apart from the options; safe to use from several threads.
class RbpfScanMatcher {
 public:
  explicit RbpfScanMatcher(const RbpfOptions& options);

  // Beams with a valid range in [scan.range_min, max_urange], every (lskip + 1)-th.
  RbpfBeams prepare(const LaserScan& scan, double max_urange) const;
  // Score and log-likelihood of the beams at `pose` in one pass (either pointer may be null).
  void evaluate(const TiledGrid& map, const RbpfBeams& beams, const Pose2D& pose, double* score,
                double* log_likelihood) const;
  double score(const TiledGrid& map, const RbpfBeams& beams, const Pose2D& pose) const {
    double s;
    evaluate(map, beams, pose, &s, nullptr);
    return s;
  }
  double logLikelihood(const TiledGrid& map, const RbpfBeams& beams, const Pose2D& pose) const {
    double l;
    evaluate(map, beams, pose, nullptr, &l);
    return l;
  }
  // Hector's match on the particle's map: Gauss-Newton on sum (1 - M(endpoint))^2, M the grid's
  // bilinearly interpolated occupancy (TiledGrid::interpolate), each beam's gradient projected on
  // its surface normal where it has one (so that a wall only pulls across itself, not along the
  // grid's staircase), plus the prior (pose - prior)^T diag(w_xy, w_xy, w_theta) (pose - prior).
  // Coarse to fine: `iterations_coarse` steps on each of the levels coarse_levels..1 (max-pooled,
  // 2^level times coarser), then up to `iterations_fine` on the cells themselves. Returns the pose.
  Pose2D gaussNewton(const TiledGrid& map, const RbpfBeams& beams, const Pose2D& start,
                     const Pose2D& prior, double w_xy, double w_theta, int coarse_levels = 1,
                     int iterations_coarse = 3, int iterations_fine = 6) const;
  // lambda_min / lambda_max of the translational information the beams' map gradients (projected
  // on their normals, sparse beams left out) give at `pose`, finest level; `weak` receives the
  // unit direction of lambda_min. As HectorMapper::translationalConditioning.
  double translationalConditioning(const TiledGrid& map, const RbpfBeams& beams, const Pose2D& pose,
                                   double* weak_x, double* weak_y) const;
  // Mean of M over the beams at `pose` (0.5 where the map is unknown; the higher, the better).
  double smoothScore(const TiledGrid& map, const RbpfBeams& beams, const Pose2D& pose,
                     int level = 0) const;
  // Hill climbing from `start` (gmapping's optimize): moves of lstep / astep forward, back, left,
  // right and both turns while one improves the score, then the steps halve, `iterations` times.
  // Returns the best pose; `best_score` receives its score.
  Pose2D optimize(const TiledGrid& map, const RbpfBeams& beams, const Pose2D& start,
                  double* best_score = nullptr) const;

 private:
  Pose2D gaussNewtonLevel(const TiledGrid& map, const RbpfBeams& beams, Pose2D pose,
                          const Pose2D& prior, double w_xy, double w_theta, int level,
                          int iterations) const;
  // exp(score_factor_ * d2), linearly interpolated in a table (exp was a tenth of the time).
  double scoreTerm(double d2) const;
  static constexpr int kScoreTableSize = 1024;

  const RbpfOptions options_;
  double score_factor_, likelihood_factor_, miss_log_likelihood_;
  double d2_max_, table_scale_;
  std::vector<double> score_table_;
};

}  // namespace lidarmap::slam
