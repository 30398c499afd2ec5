#pragma once

#include <Eigen/Core>
#include <vector>

namespace lidarmap::slam {

// The reference side of a point-to-line ICP: a keyframe's points (in the keyframe's robot frame,
// m) with a surface normal each, and a uniform bucket grid over them for nearest-point queries.
//
// Normals come from the point's neighbours in scan order (up to `normal_neighbours` on each side,
// no farther than `neighbour_dist` from it): the eigenvector of the smallest eigenvalue of their
// scatter matrix. Points whose neighbourhood is not line-like (too few neighbours, or a smallest
// to largest eigenvalue ratio above `max_flatness`, as at corners and on clutter) get no normal
// and are left out of the index, so they are never matched.
class IcpTarget {
 public:
  IcpTarget() = default;
  // points: in scan order. cell: bucket size, m (the correspondence search radius is best).
  IcpTarget(std::vector<Eigen::Vector2d> points, double cell, int normal_neighbours,
            double neighbour_dist, double max_flatness = 0.25);

  // The indexed point nearest to q (keyframe frame, m) within sqrt(max_dist2); -1 if none.
  // Searches the 3x3 buckets around q, so max_dist2 must not exceed cell^2.
  int nearest(const Eigen::Vector2d& q, double max_dist2) const;

  const Eigen::Vector2d& point(int i) const { return points_[static_cast<std::size_t>(i)]; }
  const Eigen::Vector2d& normal(int i) const { return normals_[static_cast<std::size_t>(i)]; }
  // A point of the line fitted at point i: the centroid of its neighbourhood.
  const Eigen::Vector2d& anchor(int i) const { return anchors_[static_cast<std::size_t>(i)]; }
  // Points with a normal (the ones that can be matched).
  int indexedCount() const { return static_cast<int>(order_.size()); }
  bool empty() const { return order_.empty(); }

 private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<Eigen::Vector2d> normals_;  // unit; zero for points without a normal
  std::vector<Eigen::Vector2d> anchors_;
  // Bucket grid in compressed rows: the indices of bucket b's points are
  // order_[start_[b] .. start_[b + 1]).
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0, inv_cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> start_;
  std::vector<int> order_;
};

}  // namespace lidarmap::slam
