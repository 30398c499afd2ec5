#include "slam/icp_point_to_line.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace lidarmap::slam {

namespace {

struct Pairing {
  Eigen::Vector3d j;  // d r / d (x, y, theta)
  double r;           // m
};

}  // namespace

IcpResult alignPointToLine(const IcpTarget& target, const std::vector<Eigen::Vector2d>& source,
                           const Pose2D& guess, const IcpParams& params) {
  IcpResult res;
  res.pose = guess;
  res.covariance = Eigen::Matrix3d::Identity();
  if (target.empty() || source.empty()) return res;

  const double max_d2 = params.max_correspondence_dist * params.max_correspondence_dist;
  std::vector<Pairing> pairs;
  pairs.reserve(source.size());
  std::vector<double> abs_r;
  abs_r.reserve(source.size());

  Eigen::Vector3d x(guess.x, guess.y, guess.theta);
  const Eigen::Vector3d x0 = x;
  const Eigen::Vector3d prior(params.prior_weight_linear, params.prior_weight_linear,
                              params.prior_weight_angular);
  Eigen::Matrix3d h_last = Eigen::Matrix3d::Identity();
  double sigma2 = 0.0;
  res.valid = true;

  for (int it = 0; it < params.max_iterations; ++it) {
    res.iterations = it + 1;
    const double c = std::cos(x.z()), s = std::sin(x.z());
    pairs.clear();
    abs_r.clear();
    for (const Eigen::Vector2d& p : source) {
      const Eigen::Vector2d rp(c * p.x() - s * p.y(), s * p.x() + c * p.y());
      const Eigen::Vector2d q(rp.x() + x.x(), rp.y() + x.y());
      const int k = target.nearest(q, max_d2);
      if (k < 0) continue;
      const Eigen::Vector2d& n = target.normal(k);
      const double r = n.dot(q - target.anchor(k));
      // d(R p)/d theta = (-s px - c py, c px - s py) = (-rp.y, rp.x).
      pairs.push_back({Eigen::Vector3d(n.x(), n.y(), n.y() * rp.x() - n.x() * rp.y()), r});
      abs_r.push_back(std::abs(r));
    }
    if (static_cast<int>(pairs.size()) < params.min_correspondences) {
      res.valid = false;
      break;
    }

    // Trimming: the largest (1 - outliers_max_perc) of the residuals are dropped.
    double cut = std::numeric_limits<double>::infinity();
    if (params.outliers_max_perc < 1.0) {
      const std::size_t keep = std::max<std::size_t>(
          1, static_cast<std::size_t>(params.outliers_max_perc * static_cast<double>(pairs.size())));
      if (keep < abs_r.size()) {
        std::nth_element(abs_r.begin(), abs_r.begin() + static_cast<std::ptrdiff_t>(keep - 1),
                         abs_r.end());
        cut = abs_r[keep - 1];
      }
    }

    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    double wsum = 0.0, wr2 = 0.0;
    int kept = 0;
    for (const Pairing& pr : pairs) {
      const double a = std::abs(pr.r);
      if (a > cut) continue;
      const double w = (params.huber_delta > 0.0 && a > params.huber_delta) ? params.huber_delta / a
                                                                            : 1.0;
      h.noalias() += w * pr.j * pr.j.transpose();
      b.noalias() += (w * pr.r) * pr.j;
      wsum += w;
      wr2 += w * pr.r * pr.r;
      ++kept;
    }
    if (kept < params.min_correspondences) {
      res.valid = false;
      break;
    }
    res.correspondences = kept;
    sigma2 = wr2 / std::max(1.0, wsum - 3.0);
    res.rms = std::sqrt(wr2 / std::max(1e-12, wsum));
    h_last = h;

    Eigen::Vector3d dev = x - x0;
    dev.z() = normalizeAngle(dev.z());
    h += prior.asDiagonal();
    b += prior.cwiseProduct(dev);
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(h);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) {
      res.valid = false;
      break;
    }
    const Eigen::Vector3d dx = ldlt.solve(-b);
    if (!dx.allFinite()) {
      res.valid = false;
      break;
    }
    x += dx;
    x.z() = normalizeAngle(x.z());
    if (std::hypot(dx.x(), dx.y()) < params.epsilon_xy && std::abs(dx.z()) < params.epsilon_theta) {
      res.converged = true;
      break;
    }
  }

  res.pose = Pose2D{x.x(), x.y(), x.z()};
  if (res.valid) {
    // sigma^2 (J^T W J)^-1 of the last pairing; the weak prior keeps it finite along directions
    // the scan does not constrain (there it reports the prior's 1/weight, scaled).
    Eigen::Matrix3d hp = h_last;
    hp += prior.asDiagonal();
    res.covariance = sigma2 * hp.inverse();
  }
  return res;
}

}  // namespace lidarmap::slam
