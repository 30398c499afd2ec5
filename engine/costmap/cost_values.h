#pragma once

#include <cstdint>

namespace lidarmap::costmap {

// The cost of a cell, in one place (costmap_2d's cost_values.h). 1..252 are inflated costs that
// fall off with the distance to the nearest lethal cell.
constexpr uint8_t kFreeSpace = 0;
constexpr uint8_t kInscribedInflatedObstacle = 253;  // the robot's centre here means a collision
constexpr uint8_t kLethalObstacle = 254;             // an obstacle is in this cell
constexpr uint8_t kNoInformation = 255;              // unknown

}  // namespace lidarmap::costmap
