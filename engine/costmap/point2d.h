#pragma once

namespace lidarmap::costmap {

// A point in the plane, metres; the frame is stated where it is used.
struct Point2D {
  double x = 0.0;
  double y = 0.0;
};

}  // namespace lidarmap::costmap
