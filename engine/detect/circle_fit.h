#pragma once

#include <Eigen/Core>
#include <vector>

namespace lidarmap::detect {

// A circle fitted to points, with its geometric residual.
struct CircleFit {
  bool ok = false;  // false: fewer than 3 points, (nearly) collinear points, or no finite fit
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // m, in the points' frame
  double radius = 0.0;                               // m
  // m; root mean square of the points' distances to the circle, |p − centre| − radius
  double rms = 0.0;
};

// Kåsa's algebraic fit (I. Kåsa, "A circle fitting procedure and its error analysis", IEEE
// Trans. Instrum. Meas. 25, 1976): linear least squares on x² + y² + D·x + E·y + F = 0. Cheap
// and exact on exact data, but biased towards small circles when the points cover a short arc.
CircleFit fitCircleKasa(const std::vector<Eigen::Vector2d>& points);

// Taubin's algebraic fit (G. Taubin, "Estimation of planar curves, surfaces and nonplanar space
// curves defined by implicit equations", IEEE PAMI 13, 1991), which normalises the algebraic
// distance by its gradient and so has almost none of Kåsa's bias on short arcs, as seen on a
// table leg. Solved as in Chernov ("Circular and linear regression", 2010, ch. 5): with the data
// centred on their mean and z = x² + y², the fit's parameter is the smallest root η of a cubic in
// the data's moments (found by Newton's method from η = 0), and the centre follows from a 2×2
// linear system in η.
CircleFit fitCircleTaubin(const std::vector<Eigen::Vector2d>& points);

}  // namespace lidarmap::detect
