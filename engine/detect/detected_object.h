#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "detect/circle_fit.h"
#include "detect/line_fit.h"

namespace lidarmap::detect {

enum class ObjectShape {
  kRound,    // small and compact (a leg, a pillar): the centre is the thing's centre
  kLine,     // straight (a wall, a cupboard's side): the centre is the visible piece's middle
  kUnknown,  // neither: the centre is the points' mean
};

const char* shapeName(ObjectShape shape);

// One object found in one scan, in the scan's frame (x forward, y left), metres.
struct DetectedObject {
  ObjectShape shape = ObjectShape::kUnknown;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // m, see ObjectShape
  double extent = 0.0;                               // m, between the first and the last point
  double diameter = 0.0;                             // m, estimated width (ObjectDetector says how)
  std::size_t first_beam = 0, last_beam = 0;         // beams of the segment, inclusive
  std::size_t points = 0;                            // hit points in the segment
  bool single_point = false;                         // seen by one beam only
  bool centre_from_circle = false;                   // centre and diameter come from `circle`
  CircleFit circle;  // ok when a circle fit was made (>= circle_min_points), sane or not
  LineFit line;      // ok when a line fit was made (>= 2 points)
};

}  // namespace lidarmap::detect
