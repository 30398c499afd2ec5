#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace lidarmap::slam {

// Surface normals of a scan's points (x, y in the laser frame, in beam order): at each point, the
// unit normal of the line fitted to its neighbours along the scan within 0.3 m or 3 cm per metre
// of range, whichever is more (a window spanning at least 0.15 m, flat enough to be a wall); where the points are sparse (a wall seen at a
// grazing angle), the normal of the line through the two neighbours when the three are collinear.
// (0, 0) where no line fits: a corner, clutter, an isolated point. The sign is arbitrary.
// nx and ny are resized to the number of points. `sparse`, when given, marks the points with no
// normal whose nearer neighbour is more than 0.1 m away (far along a wall seen at a grazing angle:
// their map gradient is cell texture, not structure).
void estimateScanNormals(const std::vector<double>& px, const std::vector<double>& py,
                         std::vector<double>& nx, std::vector<double>& ny,
                         std::vector<char>* sparse = nullptr);

// Keeps of a map gradient (gx, gy) only its part along the point's surface normal (nx, ny) in the
// laser frame, turned into the map by the pose's (c, s) = (cos, sin) of theta: along a wall only
// the distance to it is structure. A point without a normal ((0, 0)) keeps its full gradient.
inline void projectOnNormal(double nx, double ny, double c, double s, double& gx, double& gy) {
  if (nx == 0.0 && ny == 0.0) return;
  const double wnx = c * nx - s * ny, wny = s * nx + c * ny;
  const double along = gx * wnx + gy * wny;
  gx = along * wnx;
  gy = along * wny;
}

// The conditioning of a match's translational information [[a, b], [b, d]] (sums of gx^2, gx gy,
// gy^2): smallest over largest eigenvalue (0 without information), and, when weak_x and weak_y
// are given, the unit direction of the smallest one (the direction the scan leaves open).
inline double translationalConditioningOf(double a, double b, double d, double* weak_x,
                                          double* weak_y) {
  const double tr = a + d, det = a * d - b * b;
  const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  const double lmax = tr / 2 + disc, lmin = tr / 2 - disc;
  if (weak_x && weak_y) {
    // Eigenvector of lmin: (b, lmin - a) or (lmin - d, b).
    double vx = b, vy = lmin - a;
    if (std::hypot(vx, vy) < 1e-12) vx = lmin - d, vy = b;
    if (std::hypot(vx, vy) < 1e-12) vx = a <= d ? 1.0 : 0.0, vy = a <= d ? 0.0 : 1.0;
    const double n = std::hypot(vx, vy);
    *weak_x = vx / n;
    *weak_y = vy / n;
  }
  return lmax > 0 ? std::max(0.0, lmin) / lmax : 0.0;
}

}  // namespace lidarmap::slam
