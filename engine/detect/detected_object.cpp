#include "detect/detected_object.h"

namespace lidarmap::detect {

const char* shapeName(ObjectShape shape) {
  switch (shape) {
    case ObjectShape::kRound:
      return "round";
    case ObjectShape::kLine:
      return "line";
    case ObjectShape::kUnknown:
      break;
  }
  return "unknown";
}

}  // namespace lidarmap::detect
