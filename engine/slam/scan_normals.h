#pragma once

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

}  // namespace lidarmap::slam
