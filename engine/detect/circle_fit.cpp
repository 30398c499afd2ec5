#include "detect/circle_fit.h"

#include <Eigen/Dense>
#include <cmath>

namespace lidarmap::detect {
namespace {

// The points moved to their mean and scaled to unit RMS spread, so that the moments below are of
// order 1 whatever the size of the object (a 40 mm leg or a 1 m pillar).
struct Normalized {
  std::vector<Eigen::Vector2d> u;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double scale = 0.0;
};

bool normalize(const std::vector<Eigen::Vector2d>& points, Normalized& n) {
  if (points.size() < 3) return false;
  for (const Eigen::Vector2d& p : points) n.mean += p;
  n.mean /= static_cast<double>(points.size());
  double spread = 0.0;
  for (const Eigen::Vector2d& p : points) spread += (p - n.mean).squaredNorm();
  n.scale = std::sqrt(spread / static_cast<double>(points.size()));
  if (!(n.scale > 0.0) || !std::isfinite(n.scale)) return false;
  n.u.reserve(points.size());
  for (const Eigen::Vector2d& p : points) n.u.push_back((p - n.mean) / n.scale);
  return true;
}

// Undoes the normalisation of a fit in normalised coordinates and adds its residual. Circles more
// than 1e6 spreads large are a line in disguise: not ok.
CircleFit finish(const std::vector<Eigen::Vector2d>& points, const Normalized& n,
                 const Eigen::Vector2d& centre_u, double radius_u) {
  CircleFit fit;
  if (!centre_u.allFinite() || !std::isfinite(radius_u) || !(radius_u > 0.0) || radius_u > 1e6) {
    return fit;
  }
  fit.centre = n.mean + n.scale * centre_u;
  fit.radius = n.scale * radius_u;
  double sum = 0.0;
  for (const Eigen::Vector2d& p : points) {
    const double d = (p - fit.centre).norm() - fit.radius;
    sum += d * d;
  }
  fit.rms = std::sqrt(sum / static_cast<double>(points.size()));
  fit.ok = true;
  return fit;
}

}  // namespace

CircleFit fitCircleKasa(const std::vector<Eigen::Vector2d>& points) {
  Normalized n;
  if (!normalize(points, n)) return {};
  // Rows (u, v, 1) · (D, E, F) = −(u² + v²).
  Eigen::MatrixXd a(n.u.size(), 3);
  Eigen::VectorXd b(n.u.size());
  for (std::size_t i = 0; i < n.u.size(); ++i) {
    const Eigen::Index row = static_cast<Eigen::Index>(i);
    a(row, 0) = n.u[i].x();
    a(row, 1) = n.u[i].y();
    a(row, 2) = 1.0;
    b(row) = -n.u[i].squaredNorm();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  qr.setThreshold(1e-10);
  if (qr.rank() < 3) return {};  // collinear points
  const Eigen::Vector3d def = qr.solve(b);
  const Eigen::Vector2d centre(-0.5 * def(0), -0.5 * def(1));
  const double r2 = centre.squaredNorm() - def(2);
  if (!(r2 > 0.0)) return {};
  return finish(points, n, centre, std::sqrt(r2));
}

CircleFit fitCircleTaubin(const std::vector<Eigen::Vector2d>& points) {
  Normalized n;
  if (!normalize(points, n)) return {};
  // Moments of the centred data, z = x² + y².
  double mxx = 0, myy = 0, mxy = 0, mxz = 0, myz = 0, mzz = 0;
  for (const Eigen::Vector2d& p : n.u) {
    const double x = p.x(), y = p.y(), z = x * x + y * y;
    mxx += x * x;
    myy += y * y;
    mxy += x * y;
    mxz += x * z;
    myz += y * z;
    mzz += z * z;
  }
  const double m = static_cast<double>(n.u.size());
  mxx /= m;
  myy /= m;
  mxy /= m;
  mxz /= m;
  myz /= m;
  mzz /= m;

  // Minimising Σ (A·z + B·x + C·y + D)² subject to Taubin's constraint 4·Mz·A² + B² + C² = 1 is a
  // generalised eigenproblem; eliminating D = −Mz·A leaves det(K(η)) = 0 with
  //   K(η) = [[Var_z − 4·Mz·η, Mxz, Myz], [Mxz, Mxx − η, Mxy], [Myz, Mxy, Myy − η]],
  // a cubic c3·η³ + c2·η² + c1·η + c0 whose smallest non-negative root is the fit.
  const double mz = mxx + myy;
  const double cov_xy = mxx * myy - mxy * mxy;
  const double var_z = mzz - mz * mz;
  const double c3 = 4.0 * mz;
  const double c2 = -3.0 * mz * mz - mzz;
  const double c1 = var_z * mz + 4.0 * cov_xy * mz - mxz * mxz - myz * myz;
  const double c0 = mxz * (mxz * myy - myz * mxy) + myz * (myz * mxx - mxz * mxy) - var_z * cov_xy;

  // The cubic is −det K(η). K(0) is the covariance of (z, x, y), so the cubic is <= 0 at η = 0
  // (0 for points exactly on a circle), and Newton's method from there climbs to the smallest
  // root, as in Chernov's implementation. A step that does not decrease |value| ends it.
  double eta = 0.0, value = c0;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double slope = c1 + eta * (2.0 * c2 + 3.0 * c3 * eta);
    if (slope == 0.0) break;
    const double next = eta - value / slope;
    if (!std::isfinite(next) || next == eta) break;
    const double next_value = c0 + next * (c1 + next * (c2 + next * c3));
    if (std::abs(next_value) >= std::abs(value)) break;
    eta = next;
    value = next_value;
  }
  if (eta < 0.0) eta = 0.0;  // rounding on exact data

  // The centre from the last two rows of K(η)·(A, B, C) = 0, with (a, b) = −(B, C) / (2A).
  const double det = eta * eta - eta * mz + cov_xy;
  if (det == 0.0) return {};
  const Eigen::Vector2d centre((mxz * (myy - eta) - myz * mxy) / (2.0 * det),
                               (myz * (mxx - eta) - mxz * mxy) / (2.0 * det));
  return finish(points, n, centre, std::sqrt(centre.squaredNorm() + mz));
}

}  // namespace lidarmap::detect
