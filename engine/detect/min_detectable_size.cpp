#include "detect/min_detectable_size.h"

#include <cmath>

namespace lidarmap::detect {

double minDetectableSize(double r1, double r2, double alpha) {
  const double dr = r1 - r2;
  const double s = std::sin(0.5 * alpha);
  return std::sqrt(dr * dr + 4.0 * r1 * r2 * s * s);
}

double minDetectableSizeAtRange(double range, double angle_increment) {
  return minDetectableSize(range, range, angle_increment);
}

double maxResolvableRange(double size, double angle_increment) {
  return size / (2.0 * std::abs(std::sin(0.5 * angle_increment)));
}

}  // namespace lidarmap::detect
