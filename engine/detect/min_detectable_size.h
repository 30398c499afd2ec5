#pragma once

namespace lidarmap::detect {

// The smallest object two neighbouring beams can resolve (thesis-lidar-mapping-2016, section
// 4.3.2, eq. 4.38): the distance between the two beams' hit points,
//   D_min = sqrt(r1² + r2² − 2·r1·r2·cos α),
// with r1, r2 the two ranges (m) and α the angle between the beams (rad). An object wider than
// D_min cannot fall between the two beams unseen. Evaluated in the equivalent form
// sqrt((r1 − r2)² + 4·r1·r2·sin²(α/2)), which does not lose digits to the cancellation of
// 1 − cos α at small angles. Units: m in, m out; the sign of α does not matter.
double minDetectableSize(double r1, double r2, double alpha);

// D_min for an object at `range` (m) seen with the scanner's angular step `angle_increment`
// (rad; LaserScan::angle_increment): r1 = r2 = range, so D_min = 2·range·sin(α/2).
// The LMS100 at 0.5° gives 37.5 mm at 4.3 m; at 0.25° half that.
double minDetectableSizeAtRange(double range, double angle_increment);

// The inverse: the range (m) up to which an object of `size` (m) is at least
// minDetectableSizeAtRange, size / (2·sin(α/2)). A 40 mm table leg: 4.58 m at 0.5°, 9.17 m at
// 0.25°. Beyond it the object is hit on some scans only (about this range over the object's
// range, when the beams fall at random across it), not on every scan.
double maxResolvableRange(double size, double angle_increment);

}  // namespace lidarmap::detect
