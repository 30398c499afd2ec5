#include "costmap/footprint.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace lidarmap::costmap {

namespace {

constexpr int kCirclePoints = 16;

double distanceToSegment(double px, double py, const Point2D& a, const Point2D& b) {
  const double ex = b.x - a.x, ey = b.y - a.y;
  const double l2 = ex * ex + ey * ey;
  const double u = l2 > 0.0 ? std::clamp(((px - a.x) * ex + (py - a.y) * ey) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(a.x + u * ex - px, a.y + u * ey - py);
}

double sign0(double v) { return v < 0.0 ? -1.0 : (v > 0.0 ? 1.0 : 0.0); }

std::string formatNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

Footprint::Footprint() : Footprint(fromRadius(0.46)) {}

Footprint Footprint::fromRadius(double radius, double padding) {
  const double r = std::max(0.0, radius + padding);
  // A 16-gon whose edges touch the circle from outside covers every cell the circle covers.
  const double vr = r / std::cos(M_PI / kCirclePoints);
  std::vector<Point2D> polygon;
  for (int k = 0; k < kCirclePoints; ++k) {
    const double a = 2.0 * M_PI * k / kCirclePoints;
    polygon.push_back({vr * std::cos(a), vr * std::sin(a)});
  }
  return Footprint(true, std::move(polygon), r, r);
}

Result<Footprint> Footprint::fromPolygon(const std::vector<Point2D>& polygon, double padding) {
  if (polygon.size() < 3) {
    return Result<Footprint>::failure("a footprint polygon needs at least 3 points, got " +
                                      std::to_string(polygon.size()));
  }
  std::vector<Point2D> padded;
  for (const Point2D& p : polygon) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      return Result<Footprint>::failure("a footprint point is not a finite number");
    }
    padded.push_back({p.x + sign0(p.x) * padding, p.y + sign0(p.y) * padding});
  }
  double min_d = std::numeric_limits<double>::infinity(), max_d = 0.0;
  const std::size_t n = padded.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Point2D& a = padded[k];
    const Point2D& b = padded[(k + 1) % n];
    min_d = std::min(min_d, distanceToSegment(0.0, 0.0, a, b));
    max_d = std::max(max_d, std::hypot(a.x, a.y));
  }
  return Footprint(false, std::move(padded), min_d, max_d);
}

std::vector<Point2D> labRobotPolygon() {
  return {{0.31, 0.19}, {0.31, -0.19}, {-0.31, -0.19}, {-0.31, 0.19}};
}

Footprint Footprint::labRobot(double padding) { return *fromPolygon(labRobotPolygon(), padding); }

std::vector<Point2D> Footprint::transformed(const Pose2D& pose) const {
  std::vector<Point2D> out;
  out.reserve(polygon_.size());
  for (const Point2D& p : polygon_) {
    Point2D q;
    pose.transformPoint(p.x, p.y, q.x, q.y);
    out.push_back(q);
  }
  return out;
}

std::string Footprint::toString() const {
  if (circle_) return formatNumber(inscribed_);
  std::string s = "[";
  for (std::size_t k = 0; k < polygon_.size(); ++k) {
    if (k) s += ", ";
    s += "[" + formatNumber(polygon_[k].x) + ", " + formatNumber(polygon_[k].y) + "]";
  }
  return s + "]";
}

Result<std::vector<Point2D>> parseFootprintString(const std::string& text) {
  using R = Result<std::vector<Point2D>>;
  std::size_t pos = 0;
  auto skip = [&] {
    while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
  };
  auto expect = [&](char c) {
    skip();
    if (pos < text.size() && text[pos] == c) {
      ++pos;
      return true;
    }
    return false;
  };
  auto where = [&] { return " at character " + std::to_string(pos + 1) + " of '" + text + "'"; };
  auto number = [&](double& v) {
    skip();
    // from_chars, not strtod: a Qt application may have set LC_NUMERIC to a decimal comma.
    const char* begin = text.data() + pos;
    if (begin < text.data() + text.size() && *begin == '+') ++begin;
    const auto r = std::from_chars(begin, text.data() + text.size(), v);
    if (r.ec != std::errc() || !std::isfinite(v)) return false;
    pos = static_cast<std::size_t>(r.ptr - text.data());
    return true;
  };

  std::vector<Point2D> points;
  if (!expect('[')) return R::failure("footprint must start with '['" + where());
  skip();
  if (pos < text.size() && text[pos] == ']') {
    return R::failure("footprint '" + text + "' is empty; give at least 3 points [[x, y], ...]");
  }
  for (;;) {
    Point2D p;
    if (!expect('[')) return R::failure("expected '[' of a point" + where());
    if (!number(p.x)) return R::failure("expected the x coordinate (a number)" + where());
    if (!expect(',')) return R::failure("expected ',' between x and y" + where());
    if (!number(p.y)) return R::failure("expected the y coordinate (a number)" + where());
    if (!expect(']')) return R::failure("expected ']' after a point's y" + where());
    points.push_back(p);
    if (expect(',')) continue;
    if (expect(']')) break;
    return R::failure("expected ',' or ']'" + where());
  }
  skip();
  if (pos != text.size()) return R::failure("unexpected text after the footprint" + where());
  if (points.size() < 3) {
    return R::failure("footprint '" + text + "' has " + std::to_string(points.size()) +
                      " points; a polygon needs at least 3");
  }
  return points;
}

}  // namespace lidarmap::costmap
