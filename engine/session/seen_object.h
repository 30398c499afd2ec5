#pragma once

#include <array>
#include <cstdint>

#include "detect/detected_object.h"

namespace lidarmap::session {

// A tracked object as viewers see it (from detect::Track), map frame, metres.
struct SeenObject {
  uint64_t id = 0;          // the track's id, unique within a session
  double x = 0.0, y = 0.0;  // m, the smoothed centre
  double diameter = 0.0;    // m
  detect::ObjectShape shape = detect::ObjectShape::kUnknown;
  bool moving = false;  // the tracker calls it moving now
  bool confirmed = false;
};

// The smallest object two neighbouring beams resolve at `range` (detect/min_detectable_size.h),
// at the angular step of the latest scan.
struct MinDetectable {
  double range = 0.0;  // m
  double size = 0.0;   // m
};

// The ranges the snapshot gives D_min for: 1 m, 4.3 m (the thesis' example: a 40 mm leg is just
// resolved at 0.5 deg) and 10 m.
inline constexpr std::array<double, 3> kMinDetectableRanges = {1.0, 4.3, 10.0};

}  // namespace lidarmap::session
