#pragma once

// Measurements in a map: the distance between two points, the length of a polyline, and the
// angle between two segments that share a vertex, each with its standard uncertainty.
//
// Uncertainty model (UncertaintyModel), per point, per axis (x and y independent, isotropic):
//   sigma_p^2 = res^2 / 12                 the map cell: a feature lies anywhere in its cell
//                                          (uniform over one cell side res)
//             + sigma_s^2                  the sensor's statistical error (LMS100 datasheet:
//                                          1 sigma 12 mm)
//             + b^2 / 3                    the sensor's systematic error, bounded by +-b (LMS100
//                                          datasheet: +-30 mm), taken as uniform in [-b, b]
// With the defaults at 5 cm cells: sqrt(14.4^2 + 12^2 + 17.3^2) mm = 25.5 mm per axis.
// The sensor's error lies along the beam, whose direction a point of the map no longer knows;
// counting it on both axes over-states it slightly (never under-states it). The systematic
// error is counted as independent between points (for two points seen along the same beam
// direction it would be correlated; a wall-to-wall width can then be off by up to 2 b).
//
// Propagation (first order, GUM): for a value f(p_1 .. p_n) of points with per-axis sigmas s_i,
//   sigma_f^2 = sum_i s_i^2 |grad_{p_i} f|^2.
//   distance  f = |p_2 - p_1|:  grad = -+u (u the unit vector from p_1 to p_2),
//             so sigma = sqrt(s_1^2 + s_2^2).
//   polyline  f = sum_k |p_{k+1} - p_k|:  grad_{p_i} = u_{i-1} - u_i (u_k the unit vector of
//             segment k; missing terms at the ends are zero), so a point where the line runs
//             straight on contributes nothing, and one at a hairpin contributes 2 s_i.
//   angle     f = angle at the vertex b between a - b and c - b, in [0, pi]:
//             grad_a = n_a / |a - b|, grad_c = n_c / |c - b| (n perpendicular unit vectors),
//             grad_b = -(grad_a + grad_c), so
//             sigma^2 = s_a^2 / |a-b|^2 + s_c^2 / |c-b|^2 + s_b^2 |grad_a + grad_c|^2.
// The expanded uncertainty U = k sigma with k = 2 (about 95 % for a normal error) is what the
// GUI shows as "value +- U" and what the tests check measurements against.
//
// Units: metres and radians; the CSV writes angles in degrees.

#include <string>
#include <vector>

#include "common/result.h"

namespace lidarmap::measure {

struct MapPoint {
  double x = 0.0;  // m, map frame
  double y = 0.0;
};

enum class MeasurementKind { kDistance, kPolyline, kAngle };

// "distance", "polyline", "angle"; parseMeasurementKind returns false for anything else.
const char* kindName(MeasurementKind kind);
bool parseMeasurementKind(const std::string& text, MeasurementKind* kind);

// How many points a kind takes: distance exactly 2, angle exactly 3 (the vertex second),
// polyline 2 or more.
int minimumPoints(MeasurementKind kind);
int maximumPoints(MeasurementKind kind);  // 0: no limit

struct UncertaintyModel {
  double resolution = 0.05;         // m, map cell side
  double sensor_sigma = 0.012;      // m, LMS100 statistical error (1 sigma)
  double systematic_limit = 0.030;  // m, LMS100 systematic error bound (+-)
  double coverage_factor = 2.0;     // k of the expanded uncertainty U = k sigma

  // Per-axis standard uncertainty of one point (formula above), m.
  double pointSigma() const;
};

// Checks ranges (resolution > 0, the rest >= 0, coverage_factor > 0); the message names the field.
Status validate(const UncertaintyModel& model);

struct Measurement {
  MeasurementKind kind = MeasurementKind::kDistance;
  std::vector<MapPoint> points;  // map frame, m
};

struct MeasuredValue {
  double value = 0.0;     // m (distance, polyline) or rad (angle)
  double sigma = 0.0;     // standard uncertainty, same unit
  double expanded = 0.0;  // U = coverage_factor * sigma
};

// Checks the point count for the kind, finite coordinates and, for an angle, that neither arm
// has zero length. The message says what is wrong.
Status validate(const Measurement& m);

// The value and its uncertainty, every point with the model's pointSigma.
Result<MeasuredValue> evaluate(const Measurement& m, const UncertaintyModel& model);

// The plain geometry (no checks beyond what the formula needs).
double distance(const MapPoint& a, const MapPoint& b);
double polylineLength(const std::vector<MapPoint>& points);
// The angle at `vertex` between the arms to `a` and `c`, in [0, pi]; 0 for a zero-length arm.
double angleAt(const MapPoint& a, const MapPoint& vertex, const MapPoint& c);

// First-order propagated standard uncertainties for per-axis point sigmas `s` (one per point).
double polylineSigma(const std::vector<MapPoint>& points, const std::vector<double>& s);
double angleSigma(const MapPoint& a, const MapPoint& vertex, const MapPoint& c, double s_a,
                  double s_vertex, double s_c);

}  // namespace lidarmap::measure
