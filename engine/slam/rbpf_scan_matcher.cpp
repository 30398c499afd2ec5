#include "slam/rbpf_scan_matcher.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "slam/scan_normals.h"

namespace lidarmap::slam {

RbpfScanMatcher::RbpfScanMatcher(const RbpfOptions& options) : options_(options) {
  score_factor_ = -1.0 / (2.0 * options.sigma * options.sigma);
  likelihood_factor_ = -1.0 / (2.0 * options.lsigma * options.lsigma);
  const double miss = (options.kernelSize + 1) * options.delta;
  miss_log_likelihood_ = likelihood_factor_ * miss * miss;
  // exp(score_factor * d^2) tabulated over the d^2 a kernel pairing can have: the endpoint lies in
  // its cell, the paired centre at most kernelSize cells away on each axis.
  const double reach = (options.kernelSize + 1.0) * options.delta;
  d2_max_ = 2.0 * reach * reach;
  score_table_.resize(kScoreTableSize + 2);
  for (int k = 0; k < kScoreTableSize + 2; ++k) {
    score_table_[k] = std::exp(score_factor_ * d2_max_ * k / kScoreTableSize);
  }
  table_scale_ = kScoreTableSize / d2_max_;
}

double RbpfScanMatcher::scoreTerm(double d2) const {
  const double u = std::min(d2 * table_scale_, static_cast<double>(kScoreTableSize));
  const int k = static_cast<int>(u);
  const double f = u - k;
  return score_table_[k] + f * (score_table_[k + 1] - score_table_[k]);
}

RbpfBeams RbpfScanMatcher::prepare(const LaserScan& scan, double max_urange) const {
  RbpfBeams b;
  const std::size_t stride = static_cast<std::size_t>(options_.lskip) + 1;
  for (std::size_t k = 0; k < scan.size(); k += stride) {
    if (!scan.valid(k) || scan.ranges[k] > max_urange) continue;
    const double r = scan.ranges[k], a = scan.angle(k);
    const double c = std::cos(a), s = std::sin(a);
    const double rf = std::max(0.0, r - options_.delta);
    b.x.push_back(r * c);
    b.y.push_back(r * s);
    b.fx.push_back(rf * c);
    b.fy.push_back(rf * s);
  }
  estimateScanNormals(b.x, b.y, b.nx, b.ny, &b.sparse);
  return b;
}

void RbpfScanMatcher::evaluate(const TiledGrid& map, const RbpfBeams& beams, const Pose2D& pose,
                               double* score, double* log_likelihood) const {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  double sc = 0, ll = 0;
  const int kernel = options_.kernelSize;
  for (std::size_t k = 0; k < beams.size(); ++k) {
    const double ex = pose.x + c * beams.x[k] - s * beams.y[k];
    const double ey = pose.y + s * beams.x[k] + c * beams.y[k];
    const double fx = pose.x + c * beams.fx[k] - s * beams.fy[k];
    const double fy = pose.y + s * beams.fx[k] + c * beams.fy[k];
    const double d2 = map.nearestOccupiedDistanceSq(ex, ey, fx, fy, kernel);
    if (d2 < 0) {
      ll += miss_log_likelihood_;
    } else {
      if (score) sc += scoreTerm(d2);
      ll += likelihood_factor_ * d2;
    }
  }
  if (score) *score = sc;
  if (log_likelihood) *log_likelihood = ll;
}

Pose2D RbpfScanMatcher::gaussNewtonLevel(const TiledGrid& map, const RbpfBeams& beams, Pose2D pose,
                                         const Pose2D& prior, double w_xy, double w_theta,
                                         int level, int iterations) const {
  for (int it = 0; it < iterations; ++it) {
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    // The normal equations, accumulated as scalars (Eigen's 3x3 outer products were slower).
    double h00 = 0, h01 = 0, h02 = 0, h11 = 0, h12 = 0, h22 = 0, b0 = 0, b1 = 0, b2 = 0;
    for (std::size_t k = 0; k < beams.size(); ++k) {
      const double rx = c * beams.x[k] - s * beams.y[k], ry = s * beams.x[k] + c * beams.y[k];
      double gx, gy;
      const double m = map.interpolate(pose.x + rx, pose.y + ry, &gx, &gy, level);
      if (gx == 0.0 && gy == 0.0) continue;
      projectOnNormal(k < beams.nx.size() ? beams.nx[k] : 0.0,
                      k < beams.ny.size() ? beams.ny[k] : 0.0, c, s, gx, gy);
      const double gt = -gx * ry + gy * rx;  // d/dtheta of the rotated endpoint, dotted
      const double r = 1.0 - m;
      h00 += gx * gx, h01 += gx * gy, h02 += gx * gt;
      h11 += gy * gy, h12 += gy * gt, h22 += gt * gt;
      b0 += gx * r, b1 += gy * r, b2 += gt * r;
    }
    Eigen::Matrix3d H;
    H << h00 + w_xy, h01, h02, h01, h11 + w_xy, h12, h02, h12, h22 + w_theta;
    const Eigen::Vector3d b(b0 + w_xy * (prior.x - pose.x), b1 + w_xy * (prior.y - pose.y),
                            b2 + w_theta * normalizeAngle(prior.theta - pose.theta));
    if (H.determinant() < 1e-12) break;  // no structure and no prior
    const Eigen::Vector3d d = H.ldlt().solve(b);
    if (!d.allFinite()) break;
    // A step beyond a coarse cell leaves the linearisation's validity: clamp it.
    const double cell = map.resolution() * (1 << level);
    const double len = std::hypot(d.x(), d.y());
    const double f = len > cell ? cell / len : 1.0;
    pose.x += f * d.x();
    pose.y += f * d.y();
    pose.theta = normalizeAngle(pose.theta + std::clamp(d.z(), -0.05, 0.05));
    if (std::abs(d.x()) < 1e-5 && std::abs(d.y()) < 1e-5 && std::abs(d.z()) < 1e-5) break;
  }
  return pose;
}

Pose2D RbpfScanMatcher::gaussNewton(const TiledGrid& map, const RbpfBeams& beams,
                                    const Pose2D& start, const Pose2D& prior, double w_xy,
                                    double w_theta, int coarse_levels, int iterations_coarse,
                                    int iterations_fine) const {
  Pose2D pose = start;
  for (int l = coarse_levels; l >= 1; --l) {
    pose = gaussNewtonLevel(map, beams, pose, prior, w_xy, w_theta, l, iterations_coarse);
  }
  return gaussNewtonLevel(map, beams, pose, prior, w_xy, w_theta, 0, iterations_fine);
}

double RbpfScanMatcher::translationalConditioning(const TiledGrid& map, const RbpfBeams& beams,
                                                  const Pose2D& pose, double* weak_x,
                                                  double* weak_y) const {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  double a = 0, b = 0, d = 0;  // [[a, b], [b, d]]
  for (std::size_t k = 0; k < beams.size(); ++k) {
    if (k < beams.sparse.size() && beams.sparse[k]) continue;
    double gx, gy;
    map.interpolate(pose.x + c * beams.x[k] - s * beams.y[k],
                    pose.y + s * beams.x[k] + c * beams.y[k], &gx, &gy, 0);
    projectOnNormal(k < beams.nx.size() ? beams.nx[k] : 0.0,
                    k < beams.ny.size() ? beams.ny[k] : 0.0, c, s, gx, gy);
    a += gx * gx;
    b += gx * gy;
    d += gy * gy;
  }
  return translationalConditioningOf(a, b, d, weak_x, weak_y);
}

double RbpfScanMatcher::smoothScore(const TiledGrid& map, const RbpfBeams& beams,
                                    const Pose2D& pose, int level) const {
  if (beams.size() == 0) return 0.0;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  double sum = 0;
  for (std::size_t k = 0; k < beams.size(); ++k) {
    sum += map.interpolate(pose.x + c * beams.x[k] - s * beams.y[k],
                           pose.y + s * beams.x[k] + c * beams.y[k], nullptr, nullptr, level);
  }
  return sum / static_cast<double>(beams.size());
}

Pose2D RbpfScanMatcher::optimize(const TiledGrid& map, const RbpfBeams& beams, const Pose2D& start,
                                 double* best_score) const {
  Pose2D pose = start;
  double best = score(map, beams, pose);
  double ls = options_.lstep, as = options_.astep;
  int refinements = 0;
  int skip = -1;  // the move back to where the last improving move came from (known to be worse)
  static constexpr int kOpposite[6] = {1, 0, 3, 2, 5, 4};
  // Bounds the walk: a start far from any structure must not climb for ever.
  for (int round = 0; round < 200 && refinements < options_.iterations; ++round) {
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    const Pose2D moves[6] = {
        {pose.x + c * ls, pose.y + s * ls, pose.theta},  // forward
        {pose.x - c * ls, pose.y - s * ls, pose.theta},  // back
        {pose.x - s * ls, pose.y + c * ls, pose.theta},  // left
        {pose.x + s * ls, pose.y - c * ls, pose.theta},  // right
        {pose.x, pose.y, normalizeAngle(pose.theta + as)},
        {pose.x, pose.y, normalizeAngle(pose.theta - as)},
    };
    int best_move = -1;
    double best_move_score = best;
    for (int m = 0; m < 6; ++m) {
      if (m == skip) continue;
      const double sc = score(map, beams, moves[m]);
      if (sc > best_move_score) best_move_score = sc, best_move = m;
    }
    if (best_move >= 0) {
      pose = moves[best_move];
      best = best_move_score;
      skip = kOpposite[best_move];
    } else {
      skip = -1;
      ls *= 0.5;
      as *= 0.5;
      ++refinements;
    }
  }
  if (best_score) *best_score = best;
  return pose;
}

}  // namespace lidarmap::slam
