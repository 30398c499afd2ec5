#include "measure/measurement.h"

#include <cmath>

namespace lidarmap::measure {

const char* kindName(MeasurementKind kind) {
  switch (kind) {
    case MeasurementKind::kDistance:
      return "distance";
    case MeasurementKind::kPolyline:
      return "polyline";
    case MeasurementKind::kAngle:
      return "angle";
  }
  return "distance";
}

bool parseMeasurementKind(const std::string& text, MeasurementKind* kind) {
  for (MeasurementKind k :
       {MeasurementKind::kDistance, MeasurementKind::kPolyline, MeasurementKind::kAngle}) {
    if (text == kindName(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

int minimumPoints(MeasurementKind kind) { return kind == MeasurementKind::kAngle ? 3 : 2; }

int maximumPoints(MeasurementKind kind) {
  switch (kind) {
    case MeasurementKind::kDistance:
      return 2;
    case MeasurementKind::kAngle:
      return 3;
    case MeasurementKind::kPolyline:
      return 0;
  }
  return 0;
}

double UncertaintyModel::pointSigma() const {
  return std::sqrt(resolution * resolution / 12.0 + sensor_sigma * sensor_sigma +
                   systematic_limit * systematic_limit / 3.0);
}

Status validate(const UncertaintyModel& model) {
  if (!(model.resolution > 0.0) || !std::isfinite(model.resolution))
    return Status::failure("resolution must be > 0 m");
  if (!(model.sensor_sigma >= 0.0) || !std::isfinite(model.sensor_sigma))
    return Status::failure("sensor_sigma must be >= 0 m");
  if (!(model.systematic_limit >= 0.0) || !std::isfinite(model.systematic_limit))
    return Status::failure("systematic_limit must be >= 0 m");
  if (!(model.coverage_factor > 0.0) || !std::isfinite(model.coverage_factor))
    return Status::failure("coverage_factor must be > 0");
  return Status::success();
}

double distance(const MapPoint& a, const MapPoint& b) { return std::hypot(b.x - a.x, b.y - a.y); }

double polylineLength(const std::vector<MapPoint>& points) {
  double sum = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) sum += distance(points[i - 1], points[i]);
  return sum;
}

double angleAt(const MapPoint& a, const MapPoint& v, const MapPoint& c) {
  const double ux = a.x - v.x, uy = a.y - v.y;
  const double wx = c.x - v.x, wy = c.y - v.y;
  if ((ux == 0.0 && uy == 0.0) || (wx == 0.0 && wy == 0.0)) return 0.0;
  // atan2 of |cross| and dot: accurate near 0 and pi, unlike acos.
  return std::atan2(std::abs(ux * wy - uy * wx), ux * wx + uy * wy);
}

double polylineSigma(const std::vector<MapPoint>& p, const std::vector<double>& s) {
  const std::size_t n = p.size();
  if (n < 2 || s.size() != n) return 0.0;
  // Unit vectors of the segments (zero for a zero-length one: its direction is undefined and
  // the first-order term vanishes on average).
  std::vector<MapPoint> u(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double d = distance(p[k], p[k + 1]);
    if (d > 0.0) u[k] = {(p[k + 1].x - p[k].x) / d, (p[k + 1].y - p[k].y) / d};
  }
  double var = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double gx = 0.0, gy = 0.0;
    if (i > 0) {  // segment i-1 ends at p_i: d|.|/dp_i = +u_{i-1}
      gx += u[i - 1].x;
      gy += u[i - 1].y;
    }
    if (i + 1 < n) {  // segment i starts at p_i: -u_i
      gx -= u[i].x;
      gy -= u[i].y;
    }
    var += s[i] * s[i] * (gx * gx + gy * gy);
  }
  return std::sqrt(var);
}

double angleSigma(const MapPoint& a, const MapPoint& v, const MapPoint& c, double s_a, double s_v,
                  double s_c) {
  const double ux = a.x - v.x, uy = a.y - v.y;
  const double wx = c.x - v.x, wy = c.y - v.y;
  const double u2 = ux * ux + uy * uy, w2 = wx * wx + wy * wy;
  if (u2 == 0.0 || w2 == 0.0) return 0.0;
  // Signed angle theta = phi_w - phi_u, with d phi_u / d u = (-u_y, u_x) / |u|^2. The unsigned
  // angle has the same gradient up to sign, which squares away.
  const double gax = uy / u2, gay = -ux / u2;  // d theta / d a
  const double gcx = -wy / w2, gcy = wx / w2;  // d theta / d c
  const double gvx = -(gax + gcx), gvy = -(gay + gcy);
  const double var = s_a * s_a * (gax * gax + gay * gay) + s_c * s_c * (gcx * gcx + gcy * gcy) +
                     s_v * s_v * (gvx * gvx + gvy * gvy);
  return std::sqrt(var);
}

Status validate(const Measurement& m) {
  const int n = static_cast<int>(m.points.size());
  const int lo = minimumPoints(m.kind), hi = maximumPoints(m.kind);
  if (n < lo || (hi > 0 && n > hi)) {
    std::string want = hi == 0 ? "at least " + std::to_string(lo) : std::to_string(lo);
    return Status::failure(std::string("a ") + kindName(m.kind) + " takes " + want +
                           " points, not " + std::to_string(n));
  }
  for (const MapPoint& p : m.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return Status::failure("a point's coordinates are not finite");
  }
  if (m.kind == MeasurementKind::kAngle) {
    if (distance(m.points[0], m.points[1]) == 0.0 || distance(m.points[2], m.points[1]) == 0.0)
      return Status::failure("an arm of the angle has zero length");
  }
  return Status::success();
}

Result<MeasuredValue> evaluate(const Measurement& m, const UncertaintyModel& model) {
  if (const Status s = validate(model); !s) return Result<MeasuredValue>::failure(s.error());
  if (const Status s = validate(m); !s) return Result<MeasuredValue>::failure(s.error());
  const double sp = model.pointSigma();
  MeasuredValue v;
  switch (m.kind) {
    case MeasurementKind::kDistance:
    case MeasurementKind::kPolyline:
      v.value = polylineLength(m.points);
      v.sigma = polylineSigma(m.points, std::vector<double>(m.points.size(), sp));
      break;
    case MeasurementKind::kAngle:
      v.value = angleAt(m.points[0], m.points[1], m.points[2]);
      v.sigma = angleSigma(m.points[0], m.points[1], m.points[2], sp, sp, sp);
      break;
  }
  v.expanded = model.coverage_factor * v.sigma;
  return v;
}

}  // namespace lidarmap::measure
