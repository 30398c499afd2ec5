#pragma once

#include <random>

#include "geometry/pose2d.h"
#include "slam/rbpf_options.h"

namespace lidarmap::slam {

// The particle filter's odometry motion model with gmapping's four noise terms (see RbpfOptions:
// srr, srt, str, stt). An odometry increment delta = (dx, dy, dtheta), in the frame of the pose
// it starts from, with translation t = |(dx, dy)| and rotation r = |dtheta|, is perturbed by
// independent Gaussians: dx and dy each with sigma_xy = srr*t + srt*r (m), dtheta with
// sigma_theta = stt*r + str*t (rad). The noise scales with the increment, so the model is applied
// once per filter update, to the whole increment since the previous one (not per scan, where the
// spread would shrink with the scan rate).
class RbpfMotionModel {
 public:
  explicit RbpfMotionModel(const RbpfOptions& options)
      : srr_(options.srr), srt_(options.srt), str_(options.str), stt_(options.stt) {}

  // The noise sigmas (m, rad) of an increment; `extra_xy` / `extra_theta` (m, rad) add in
  // quadrature (an odometry known to be off by that much: see ParticleFilterMapper::process's
  // local pose).
  void sigmas(const Pose2D& delta, double& sigma_xy, double& sigma_theta, double extra_xy = 0.0,
              double extra_theta = 0.0) const;
  // A noisy version of the increment `delta`.
  Pose2D sampleIncrement(const Pose2D& delta, std::mt19937_64& rng, double extra_xy = 0.0,
                         double extra_theta = 0.0) const;
  // A pose drawn for a particle at `from` moved by the odometry increment `delta`.
  Pose2D sample(const Pose2D& from, const Pose2D& delta, std::mt19937_64& rng,
                double extra_xy = 0.0, double extra_theta = 0.0) const {
    return from.compose(sampleIncrement(delta, rng, extra_xy, extra_theta));
  }
  // Log density (up to a constant common to all poses) of arriving at `to` from `from` under the
  // increment `delta`. Sigmas are floored (1 mm, 1 mrad) so that a standing robot has a prior.
  double logDensity(const Pose2D& from, const Pose2D& delta, const Pose2D& to,
                    double extra_xy = 0.0, double extra_theta = 0.0) const;

 private:
  double srr_, srt_, str_, stt_;
};

}  // namespace lidarmap::slam
