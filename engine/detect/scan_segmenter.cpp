#include "detect/scan_segmenter.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace lidarmap::detect {

ScanSegmenter::ScanSegmenter(const ScanSegmenterOptions& options) : options_(options) {
  const Status s = validate(options_);
  if (!s) throw std::invalid_argument(s.error());
}

Status ScanSegmenter::validate(const ScanSegmenterOptions& o) {
  if (!std::isfinite(o.lambda) || o.lambda <= 0.0 || o.lambda >= 0.5 * M_PI) {
    return Status::failure("lambda must lie in (0, pi/2) rad");
  }
  if (!std::isfinite(o.sigma_r) || o.sigma_r < 0.0) {
    return Status::failure("sigma_r must be finite and >= 0");
  }
  if (o.min_points < 1) return Status::failure("min_points must be >= 1");
  return Status::success();
}

double ScanSegmenter::breakDistance(double previous_range, double angle_increment) const {
  const double step = std::abs(angle_increment);
  if (step >= options_.lambda) return std::numeric_limits<double>::infinity();
  return previous_range * std::sin(step) / std::sin(options_.lambda - step) +
         3.0 * options_.sigma_r;
}

std::vector<ScanSegment> ScanSegmenter::segment(const LaserScan& scan) const {
  std::vector<ScanSegment> out;
  ScanSegment current;
  bool open = false;
  double previous_range = 0.0;
  const double step = scan.angle_increment;  // rad, as double for the beam angles

  auto close = [&]() {
    if (open && static_cast<int>(current.points.size()) >= options_.min_points) {
      out.push_back(std::move(current));
    }
    current = ScanSegment();
    open = false;
  };

  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float r = scan.ranges[i];
    if (r <= 0.0f || !scan.valid(i)) {
      close();
      continue;
    }
    const double a = static_cast<double>(scan.angle_min) + static_cast<double>(i) * step;
    const Eigen::Vector2d p(r * std::cos(a), r * std::sin(a));
    if (open && (p - current.points.back()).norm() > breakDistance(previous_range, step)) close();
    if (!open) {
      current.first_beam = i;
      current.angle_increment = step;
      open = true;
    }
    current.last_beam = i;
    current.points.push_back(p);
    previous_range = r;
  }
  close();
  return out;
}

}  // namespace lidarmap::detect
