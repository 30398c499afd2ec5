#include "detect/line_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace lidarmap::detect {

LineFit fitLine(const std::vector<Eigen::Vector2d>& points) {
  LineFit fit;
  if (points.size() < 2) return fit;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : points) scatter += (p - mean) * (p - mean).transpose();
  scatter /= static_cast<double>(points.size());
  if (!(scatter.trace() > 0.0)) return fit;

  // Eigenvalues in increasing order: the last eigenvector is the principal axis.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  Eigen::Vector2d direction = eig.eigenvectors().col(1).normalized();
  if (direction.dot(points.back() - points.front()) < 0.0) direction = -direction;

  fit.point = mean;
  fit.direction = direction;
  fit.normal = Eigen::Vector2d(-direction.y(), direction.x());
  double sum = 0.0;
  for (const Eigen::Vector2d& p : points) {
    const double d = fit.normal.dot(p - mean);
    sum += d * d;
    fit.max_residual = std::max(fit.max_residual, std::abs(d));
  }
  fit.rms = std::sqrt(sum / static_cast<double>(points.size()));
  fit.length = std::abs(direction.dot(points.back() - points.front()));
  fit.ok = true;
  return fit;
}

}  // namespace lidarmap::detect
