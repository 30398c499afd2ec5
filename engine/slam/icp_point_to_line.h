#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/pose2d.h"
#include "slam/icp_target.h"

namespace lidarmap::slam {

struct IcpParams {
  int max_iterations = 10;
  double max_correspondence_dist = 0.3;  // m, point-to-point, for a pairing to count
  double epsilon_xy = 1e-6;              // m; converged when a step is below both epsilons
  double epsilon_theta = 1e-6;           // rad
  double outliers_max_perc = 0.90;       // the best this fraction of pairings is kept
  double huber_delta = 0.03;             // m; residuals beyond it are down-weighted (0: off)
  double prior_weight_linear = 1.0;      // per m^2, pull towards the guess
  double prior_weight_angular = 1.0;     // per rad^2
  int min_correspondences = 20;
};

struct IcpResult {
  Pose2D pose;                   // the source frame in the target frame
  Eigen::Matrix3d covariance;    // of (x, y, theta) in the target frame
  int iterations = 0;
  int correspondences = 0;       // pairings kept in the last iteration
  double rms = 0.0;              // m, point-to-line, over the kept pairings
  bool converged = false;        // a step fell below the epsilons within max_iterations
  bool valid = false;            // enough pairings and a well-posed system in every iteration
};

// Point-to-line ICP (Chen & Medioni 1992; in 2D as in Censi's PLICP, ICRA 2008, but solved by
// Gauss-Newton on the linearised rotation rather than in closed form). Each iteration: transform
// the source points (source frame, m) by the current pose; pair each with the nearest target
// point within max_correspondence_dist; residual r = n . (R p + t - c) along its normal n, c the
// centroid of its line fit (IcpTarget::anchor);
// keep the best outliers_max_perc of |r| (trimming), weight the rest by Huber; solve the 3x3
// normal equations (with a weak pull towards the guess that decides only the directions the scan
// leaves free, as along a featureless corridor); stop when the step is below the epsilons.
// The covariance is sigma^2 H^-1 with sigma^2 the weighted residual variance of the last pairing.
IcpResult alignPointToLine(const IcpTarget& target, const std::vector<Eigen::Vector2d>& source,
                           const Pose2D& guess, const IcpParams& params);

}  // namespace lidarmap::slam
