#pragma once

#include <Eigen/Core>
#include <vector>

namespace lidarmap::detect {

// A straight line fitted to points: the line through `point` along the unit `direction`.
struct LineFit {
  bool ok = false;  // false: fewer than 2 points, or all points in one place
  Eigen::Vector2d point = Eigen::Vector2d::Zero();       // m, the points' mean (on the line)
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  // unit, from the first point to the last
  Eigen::Vector2d normal = Eigen::Vector2d::UnitY();     // unit, direction turned +90°
  double rms = 0.0;           // m, root mean square of the perpendicular distances
  double max_residual = 0.0;  // m, the largest perpendicular distance
  double length = 0.0;        // m, between the first and last points' projections onto the line
};

// Total least squares (orthogonal regression): the line through the points' mean along the
// principal axis of their scatter matrix, which minimises the sum of squared perpendicular
// distances; the mean squared distance is the scatter's smaller eigenvalue. Unlike y-on-x
// regression it treats a wall the same whichever way it faces the scanner.
LineFit fitLine(const std::vector<Eigen::Vector2d>& points);

}  // namespace lidarmap::detect
