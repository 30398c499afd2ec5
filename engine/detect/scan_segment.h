#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace lidarmap::detect {

// A run of neighbouring beams that the segmenter put together: one object, or one piece of one.
struct ScanSegment {
  std::size_t first_beam = 0;  // index of the first beam in the scan
  std::size_t last_beam = 0;   // index of the last beam, inclusive; beams in between all returned
  // The beams' hit points in the scan's frame (x forward, y left), m, in beam order.
  std::vector<Eigen::Vector2d> points;
  double angle_increment = 0.0;  // rad, the scan's angular step (for beam spacing at a range)

  std::size_t size() const { return points.size(); }
  // A segment of one beam: a thin object (a table leg far away) or a stray reading; the
  // segmenter keeps these, and the detector marks them.
  bool singlePoint() const { return points.size() == 1; }
};

}  // namespace lidarmap::detect
