#include "slam/rbpf_motion_model.h"

#include <algorithm>
#include <cmath>

namespace lidarmap::slam {

void RbpfMotionModel::sigmas(const Pose2D& delta, double& sigma_xy, double& sigma_theta,
                             double extra_xy, double extra_theta) const {
  const double t = std::hypot(delta.x, delta.y), r = std::abs(delta.theta);
  sigma_xy = std::hypot(srr_ * t + srt_ * r, extra_xy);
  sigma_theta = std::hypot(stt_ * r + str_ * t, extra_theta);
}

Pose2D RbpfMotionModel::sampleIncrement(const Pose2D& delta, std::mt19937_64& rng, double extra_xy,
                                        double extra_theta) const {
  double sxy, sth;
  sigmas(delta, sxy, sth, extra_xy, extra_theta);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double ex = n01(rng), ey = n01(rng), et = n01(rng);  // drawn in a fixed order
  return {delta.x + sxy * ex, delta.y + sxy * ey, normalizeAngle(delta.theta + sth * et)};
}

double RbpfMotionModel::logDensity(const Pose2D& from, const Pose2D& delta, const Pose2D& to,
                                   double extra_xy, double extra_theta) const {
  double sxy, sth;
  sigmas(delta, sxy, sth, extra_xy, extra_theta);
  sxy = std::max(sxy, 1e-3);
  sth = std::max(sth, 1e-3);
  const Pose2D moved = from.inverse().compose(to);  // the increment that leads to `to`
  const double ex = moved.x - delta.x, ey = moved.y - delta.y;
  const double et = normalizeAngle(moved.theta - delta.theta);
  return -0.5 * ((ex * ex + ey * ey) / (sxy * sxy) + et * et / (sth * sth)) - 2.0 * std::log(sxy) -
         std::log(sth);
}

}  // namespace lidarmap::slam
