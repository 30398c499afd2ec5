#include "slam/relation_error.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace lidarmap::slam {
namespace {

// The pose nearest in time to `t` (the earlier one on a tie, as bisect_left then min() picks).
std::optional<Pose2D> nearest(const std::vector<TimedPose>& traj, double t, double tol) {
  const auto it = std::lower_bound(traj.begin(), traj.end(), t,
                                   [](const TimedPose& p, double s) { return p.stamp < s; });
  const TimedPose* best = nullptr;
  if (it != traj.begin()) best = &*(it - 1);
  if (it != traj.end() && (!best || std::abs(it->stamp - t) < std::abs(best->stamp - t))) {
    best = &*it;
  }
  if (!best || std::abs(best->stamp - t) > tol) return std::nullopt;
  return best->pose;
}

void meanStd(const std::vector<double>& v, double& mean, double& stddev) {
  double sum = 0.0;
  for (double x : v) sum += x;
  mean = sum / static_cast<double>(v.size());
  double sq = 0.0;
  for (double x : v) sq += (x - mean) * (x - mean);
  stddev = std::sqrt(sq / static_cast<double>(v.size()));
}

}  // namespace

std::vector<PoseRelation> makeRelations(const std::vector<TimedPose>& truth, double step) {
  std::vector<PoseRelation> out;
  std::size_t j = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    j = std::max(j, i + 1);
    while (j < truth.size() && truth[j].stamp - truth[i].stamp < step - 1e-9) ++j;
    if (j >= truth.size()) break;
    out.push_back({truth[i].stamp, truth[j].stamp, truth[i].pose.inverse().compose(truth[j].pose)});
    i = j - 1;
  }
  return out;
}

RelationError scoreRelations(const std::vector<TimedPose>& trajectory,
                             const std::vector<PoseRelation>& relations, double tol) {
  RelationError r;
  r.total = relations.size();
  std::vector<double> et, er;
  for (const PoseRelation& rel : relations) {
    const auto a = nearest(trajectory, rel.t1, tol);
    const auto b = nearest(trajectory, rel.t2, tol);
    if (!a || !b) continue;
    const Pose2D est = a->inverse().compose(*b);
    const Pose2D e = rel.delta.inverse().compose(est);
    et.push_back(std::hypot(e.x, e.y));
    er.push_back(std::abs(radToDeg(normalizeAngle(e.theta))));
    r.samples.push_back({rel.t1, rel.t2, et.back(), er.back()});
  }
  r.matched = et.size();
  if (et.empty()) return r;
  meanStd(et, r.trans_mean, r.trans_std);
  meanStd(er, r.rot_mean, r.rot_std);
  r.trans_max = *std::max_element(et.begin(), et.end());
  r.rot_max = *std::max_element(er.begin(), er.end());
  return r;
}

}  // namespace lidarmap::slam
