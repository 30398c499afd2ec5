#include "detect/object_detector.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lidarmap::detect {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

const ObjectDetectorOptions& checked(const ObjectDetectorOptions& options) {
  const Status s = ObjectDetector::validate(options);
  if (!s) throw std::invalid_argument(s.error());
  return options;
}

}  // namespace

ObjectDetector::ObjectDetector(const ObjectDetectorOptions& options)
    : options_(checked(options)), segmenter_(options.segmenter) {}

Status ObjectDetector::validate(const ObjectDetectorOptions& o) {
  const Status s = ScanSegmenter::validate(o.segmenter);
  if (!s) return Status::failure("segmenter: " + s.error());
  if (!positive(o.assumed_radius)) return Status::failure("assumed_radius must be > 0");
  if (!positive(o.max_round_diameter)) return Status::failure("max_round_diameter must be > 0");
  if (o.line_min_points < 2) return Status::failure("line_min_points must be >= 2");
  if (!std::isfinite(o.line_min_length) || o.line_min_length < 0.0) {
    return Status::failure("line_min_length must be >= 0");
  }
  if (!positive(o.line_max_rms)) return Status::failure("line_max_rms must be > 0");
  if (o.circle_min_points < 3) return Status::failure("circle_min_points must be >= 3");
  if (!positive(o.circle_min_radius)) return Status::failure("circle_min_radius must be > 0");
  if (!positive(o.circle_max_radius) || o.circle_max_radius < o.circle_min_radius) {
    return Status::failure("circle_max_radius must be >= circle_min_radius");
  }
  if (!positive(o.circle_max_rms)) return Status::failure("circle_max_rms must be > 0");
  return Status::success();
}

std::vector<DetectedObject> ObjectDetector::detect(const LaserScan& scan) const {
  const std::vector<ScanSegment> segments = segmenter_.segment(scan);
  std::vector<DetectedObject> objects;
  objects.reserve(segments.size());
  for (const ScanSegment& s : segments) objects.push_back(describe(s));
  return objects;
}

bool ObjectDetector::circleIsSane(const CircleFit& fit, const Eigen::Vector2d& mean, double extent,
                                  double spacing) const {
  if (!fit.ok) return false;
  if (fit.radius < options_.circle_min_radius || fit.radius > options_.circle_max_radius) {
    return false;
  }
  if (fit.rms > options_.circle_max_rms) return false;
  if (fit.centre.norm() <= mean.norm()) return false;  // concave side towards the scanner
  const double diameter = 2.0 * fit.radius;
  // Two end points, each off by up to 3 σ in range: the chord may read that much too long.
  const double noise = 3.0 * std::sqrt(2.0) * options_.segmenter.sigma_r;
  return diameter >= extent - noise && diameter <= extent + 2.0 * spacing;
}

DetectedObject ObjectDetector::describe(const ScanSegment& segment) const {
  DetectedObject o;
  o.first_beam = segment.first_beam;
  o.last_beam = segment.last_beam;
  o.points = segment.size();
  o.single_point = segment.singlePoint();
  if (segment.points.empty()) return o;

  const std::vector<Eigen::Vector2d>& pts = segment.points;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  o.extent = (pts.back() - pts.front()).norm();
  // Distance between neighbouring beams at the segment's range.
  const double spacing = mean.norm() * std::abs(segment.angle_increment);
  const double estimated_diameter = o.extent + spacing;

  o.line = fitLine(pts);
  if (static_cast<int>(pts.size()) >= options_.circle_min_points) o.circle = fitCircleTaubin(pts);

  // 1. A line.
  if (o.line.ok && static_cast<int>(pts.size()) >= options_.line_min_points &&
      o.line.length >= options_.line_min_length && o.line.rms <= options_.line_max_rms) {
    o.shape = ObjectShape::kLine;
    const double t0 = o.line.direction.dot(pts.front() - o.line.point);
    const double t1 = o.line.direction.dot(pts.back() - o.line.point);
    o.centre = o.line.point + 0.5 * (t0 + t1) * o.line.direction;
    o.diameter = o.line.length;
    return o;
  }
  // 2. A sane circle.
  if (circleIsSane(o.circle, mean, o.extent, spacing)) {
    o.shape = ObjectShape::kRound;
    o.centre = o.circle.centre;
    o.diameter = 2.0 * o.circle.radius;
    o.centre_from_circle = true;
    return o;
  }
  o.diameter = estimated_diameter;
  // 3. Something small and compact.
  if (estimated_diameter <= options_.max_round_diameter) {
    o.shape = ObjectShape::kRound;
    const double radius = pts.size() <= 2 ? options_.assumed_radius : 0.5 * estimated_diameter;
    const double r = mean.norm();
    o.centre = r > 0.0 ? Eigen::Vector2d(mean * ((r + 0.25 * M_PI * radius) / r)) : mean;
    return o;
  }
  // 4. Anything else.
  o.shape = ObjectShape::kUnknown;
  o.centre = mean;
  return o;
}

}  // namespace lidarmap::detect
