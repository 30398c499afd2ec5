#pragma once

#include <cmath>

namespace lidarmap {

// Wraps an angle to (-pi, pi].
inline double normalizeAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

inline constexpr double degToRad(double d) { return d * M_PI / 180.0; }
inline constexpr double radToDeg(double r) { return r * 180.0 / M_PI; }

// A pose in the plane: position in metres, heading in radians (counter-clockwise from x).
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  // this ⊕ other: other expressed in this pose's frame, returned in the parent frame.
  Pose2D compose(const Pose2D& o) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * o.x - s * o.y, y + s * o.x + c * o.y, normalizeAngle(theta + o.theta)};
  }
  Pose2D inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-c * x - s * y, s * x - c * y, normalizeAngle(-theta)};
  }
  // Transforms a point from this pose's frame to the parent frame.
  void transformPoint(double px, double py, double& ox, double& oy) const {
    const double c = std::cos(theta), s = std::sin(theta);
    ox = x + c * px - s * py;
    oy = y + s * px + c * py;
  }
};

}  // namespace lidarmap
