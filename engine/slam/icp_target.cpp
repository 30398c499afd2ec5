#include "slam/icp_target.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace lidarmap::slam {

IcpTarget::IcpTarget(std::vector<Eigen::Vector2d> points, double cell, int normal_neighbours,
                     double neighbour_dist, double max_flatness)
    : points_(std::move(points)),
      normals_(points_.size(), Eigen::Vector2d::Zero()),
      anchors_(points_) {
  assert(cell > 0.0);
  const int n = static_cast<int>(points_.size());
  const double nd2 = neighbour_dist * neighbour_dist;

  // Normals from the scatter of the scan-order neighbourhood.
  std::vector<int> with_normal;
  with_normal.reserve(points_.size());
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& pi = points_[static_cast<std::size_t>(i)];
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double sxx = 0.0, sxy = 0.0, syy = 0.0;
    int count = 0;
    const int lo = std::max(0, i - normal_neighbours), hi = std::min(n - 1, i + normal_neighbours);
    for (int j = lo; j <= hi; ++j) {
      const Eigen::Vector2d d = points_[static_cast<std::size_t>(j)] - pi;
      if (d.squaredNorm() > nd2) continue;
      sum += d;
      sxx += d.x() * d.x();
      sxy += d.x() * d.y();
      syy += d.y() * d.y();
      ++count;
    }
    if (count < 3) continue;
    const Eigen::Vector2d mean = sum / count;
    const double cxx = sxx / count - mean.x() * mean.x();
    const double cxy = sxy / count - mean.x() * mean.y();
    const double cyy = syy / count - mean.y() * mean.y();
    // Eigenvalues of the symmetric 2x2 [cxx cxy; cxy cyy].
    const double tr = cxx + cyy;
    const double disc = std::sqrt(std::max(0.0, 0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy));
    const double l_max = 0.5 * tr + disc, l_min = 0.5 * tr - disc;
    if (!(l_max > 0.0) || l_min > max_flatness * l_max) continue;
    // Eigenvector of l_min: (cxy, l_min - cxx) or (l_min - cyy, cxy), whichever is better scaled.
    Eigen::Vector2d nv(cxy, l_min - cxx);
    const Eigen::Vector2d alt(l_min - cyy, cxy);
    if (alt.squaredNorm() > nv.squaredNorm()) nv = alt;
    const double len = nv.norm();
    if (!(len > 0.0)) continue;
    normals_[static_cast<std::size_t>(i)] = nv / len;
    // The line passes through the neighbourhood's centroid: matching against it rather than
    // against the noisy point itself averages the keyframe's range noise over the neighbours.
    anchors_[static_cast<std::size_t>(i)] = pi + mean;
    with_normal.push_back(i);
  }
  if (with_normal.empty()) return;

  // Bucket grid over the bounding box of the indexed points.
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (int i : with_normal) {
    const Eigen::Vector2d& p = points_[static_cast<std::size_t>(i)];
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  cell_ = cell;
  inv_cell_ = 1.0 / cell;
  x0_ = xmin;
  y0_ = ymin;
  nx_ = static_cast<int>((xmax - xmin) * inv_cell_) + 1;
  ny_ = static_cast<int>((ymax - ymin) * inv_cell_) + 1;
  const std::size_t buckets = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  start_.assign(buckets + 1, 0);
  std::vector<int> bucket_of(with_normal.size());
  for (std::size_t k = 0; k < with_normal.size(); ++k) {
    const Eigen::Vector2d& p = points_[static_cast<std::size_t>(with_normal[k])];
    const int bx = std::min(nx_ - 1, static_cast<int>((p.x() - x0_) * inv_cell_));
    const int by = std::min(ny_ - 1, static_cast<int>((p.y() - y0_) * inv_cell_));
    bucket_of[k] = by * nx_ + bx;
    ++start_[static_cast<std::size_t>(bucket_of[k]) + 1];
  }
  for (std::size_t b = 0; b < buckets; ++b) start_[b + 1] += start_[b];
  order_.resize(with_normal.size());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < with_normal.size(); ++k) {
    order_[static_cast<std::size_t>(fill[static_cast<std::size_t>(bucket_of[k])]++)] =
        with_normal[k];
  }
}

int IcpTarget::nearest(const Eigen::Vector2d& q, double max_dist2) const {
  if (order_.empty()) return -1;
  const double fx = (q.x() - x0_) * inv_cell_, fy = (q.y() - y0_) * inv_cell_;
  // Outside the grid by more than a bucket: nothing can be in range.
  if (fx < -1.0 || fy < -1.0 || fx >= nx_ + 1.0 || fy >= ny_ + 1.0) return -1;
  const int cx = static_cast<int>(std::floor(fx)), cy = static_cast<int>(std::floor(fy));
  int best = -1;
  double best_d2 = max_dist2;
  for (int by = std::max(0, cy - 1); by <= std::min(ny_ - 1, cy + 1); ++by) {
    for (int bx = std::max(0, cx - 1); bx <= std::min(nx_ - 1, cx + 1); ++bx) {
      const std::size_t b = static_cast<std::size_t>(by * nx_ + bx);
      for (int k = start_[b]; k < start_[b + 1]; ++k) {
        const int i = order_[static_cast<std::size_t>(k)];
        const double d2 = (points_[static_cast<std::size_t>(i)] - q).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best = i;
        }
      }
    }
  }
  return best;
}

}  // namespace lidarmap::slam
