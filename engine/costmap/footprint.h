#pragma once

#include <string>
#include <utility>
#include <vector>

#include "common/result.h"
#include "costmap/point2d.h"
#include "geometry/pose2d.h"

namespace lidarmap::costmap {

// The robot's outline in the robot frame (x forward, y left, metres): a circle or a polygon,
// already padded. Immutable once made.
//
// Padding as costmap_2d pads: a polygon's vertices move away from the axes by `padding` in x and
// in y (a rectangle grows by `padding` on every side); a circle's radius grows by `padding`.
// Unlike costmap_2d, which turns robot_radius into a 16-gon and so gets an inscribed radius of
// r * cos(pi / 16) = 0.981 r, a circle here keeps inscribed = circumscribed = r + padding; its
// 16-gon (circumscribing the circle) is used only to clear the cells under the robot.
class Footprint {
 public:
  // A circle of radius 0.46 m (costmap_2d's robot_radius default), unpadded.
  Footprint();
  static Footprint fromRadius(double radius, double padding = 0.0);
  // At least 3 vertices, in order (either direction); fails with a message otherwise.
  static Result<Footprint> fromPolygon(const std::vector<Point2D>& polygon, double padding = 0.0);
  // The lab robot: 0.62 m long and 0.38 m wide, centred on the robot origin.
  static Footprint labRobot(double padding = 0.0);

  bool isCircle() const { return circle_; }
  // The padded outline (for a circle, its circumscribing 16-gon).
  const std::vector<Point2D>& polygon() const { return polygon_; }
  // Distance from the robot origin to the nearest point of the outline, m.
  double inscribedRadius() const { return inscribed_; }
  // Distance from the robot origin to the farthest vertex, m.
  double circumscribedRadius() const { return circumscribed_; }
  // The outline placed at `pose` (x, y, yaw in the costmap's frame).
  std::vector<Point2D> transformed(const Pose2D& pose) const;
  // "[[x, y], [x, y], ...]" of the padded polygon, or the radius as a number text for a circle.
  std::string toString() const;

 private:
  Footprint(bool circle, std::vector<Point2D> polygon, double inscribed, double circumscribed)
      : circle_(circle),
        polygon_(std::move(polygon)),
        inscribed_(inscribed),
        circumscribed_(circumscribed) {}

  bool circle_ = true;
  std::vector<Point2D> polygon_;
  double inscribed_ = 0.0;
  double circumscribed_ = 0.0;
};

// The lab robot's polygon, unpadded: [[0.31, 0.19], [0.31, -0.19], [-0.31, -0.19], [-0.31, 0.19]].
std::vector<Point2D> labRobotPolygon();

// Parses costmap_2d's footprint string "[[x0, y0], [x1, y1], ...]" (at least 3 points). The
// message says what is wrong where.
Result<std::vector<Point2D>> parseFootprintString(const std::string& text);

}  // namespace lidarmap::costmap
