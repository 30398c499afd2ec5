#include "slam/rbpf_scan_matcher.h"

#include <algorithm>
#include <cmath>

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
