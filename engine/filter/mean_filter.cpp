#include "filter/mean_filter.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace lidarmap::filter {
namespace {

constexpr int kMinScans = 2;
constexpr int kMaxScans = 100;

// Whether reading i of `scan` takes part in a mean.
bool counts(const LaserScan& scan, std::size_t i) { return scan.ranges[i] > 0.0f && scan.valid(i); }

}  // namespace

Status MeanFilter::validate(const MeanFilterOptions& options) {
  if (options.scans < kMinScans || options.scans > kMaxScans) {
    return Status::failure("mean filter: scans must be in " + std::to_string(kMinScans) + ".." +
                           std::to_string(kMaxScans) + ", got " + std::to_string(options.scans));
  }
  if (options.mode != MeanFilterOptions::kDevice && options.mode != MeanFilterOptions::kSliding) {
    return Status::failure("mean filter: unknown mode " +
                           std::to_string(static_cast<int>(options.mode)));
  }
  return Status::success();
}

MeanFilter::MeanFilter(const MeanFilterOptions& options) : options_(options) {
  const Status s = validate(options_);
  if (!s) throw std::invalid_argument(s.error());
  if (options_.mode == MeanFilterOptions::kSliding) {
    ring_.reserve(static_cast<std::size_t>(options_.scans));
  }
}

void MeanFilter::reset() {
  filled_ = 0;
  without_intensity_ = 0;
  std::fill(range_sum_.begin(), range_sum_.end(), 0.0);
  std::fill(intensity_sum_.begin(), intensity_sum_.end(), 0.0);
  std::fill(count_.begin(), count_.end(), 0);
  ring_.clear();
  head_ = 0;
}

bool MeanFilter::sameGeometry(const LaserScan& scan) const {
  return scan.size() == beams_ && scan.angle_min == angle_min_ &&
         scan.angle_increment == angle_increment_;
}

// Adds (sign = +1) or removes (sign = -1) a scan's readings to or from the sums.
void MeanFilter::accumulate(const LaserScan& scan, int sign) {
  const bool with_intensity = scan.intensities.size() == beams_;
  if (!with_intensity) without_intensity_ += sign;
  const double s = static_cast<double>(sign);
  for (std::size_t i = 0; i < beams_; ++i) {
    if (!counts(scan, i)) continue;
    range_sum_[i] += s * static_cast<double>(scan.ranges[i]);
    if (with_intensity) intensity_sum_[i] += s * static_cast<double>(scan.intensities[i]);
    count_[i] += sign;
  }
}

LaserScan MeanFilter::mean(const LaserScan& newest) const {
  LaserScan out;
  out.stamp = newest.stamp;
  out.device_stamp = newest.device_stamp;
  out.scan_counter = newest.scan_counter;
  out.telegram_counter = newest.telegram_counter;
  out.angle_min = angle_min_;
  out.angle_increment = angle_increment_;
  out.time_increment = newest.time_increment;
  out.scan_time = options_.mode == MeanFilterOptions::kDevice
                      ? newest.scan_time * static_cast<float>(options_.scans)
                      : newest.scan_time;
  out.range_min = newest.range_min;
  out.range_max = newest.range_max;
  out.ranges.assign(beams_, 0.0f);
  const bool with_intensity = without_intensity_ == 0;
  if (with_intensity) out.intensities.assign(beams_, 0.0f);
  for (std::size_t i = 0; i < beams_; ++i) {
    if (count_[i] <= 0) continue;
    const double n = static_cast<double>(count_[i]);
    out.ranges[i] = static_cast<float>(range_sum_[i] / n);
    if (with_intensity) out.intensities[i] = static_cast<float>(intensity_sum_[i] / n);
  }
  return out;
}

std::optional<LaserScan> MeanFilter::add(const LaserScan& scan) {
  if (filled_ > 0 && !sameGeometry(scan)) reset();
  if (filled_ == 0) {
    beams_ = scan.size();
    angle_min_ = scan.angle_min;
    angle_increment_ = scan.angle_increment;
    range_sum_.assign(beams_, 0.0);
    intensity_sum_.assign(beams_, 0.0);
    count_.assign(beams_, 0);
    without_intensity_ = 0;
  }

  if (options_.mode == MeanFilterOptions::kDevice) {
    accumulate(scan, +1);
    if (++filled_ < options_.scans) return std::nullopt;
    LaserScan out = mean(scan);
    reset();
    return out;
  }

  if (filled_ == options_.scans) {
    accumulate(ring_[head_], -1);
    ring_[head_] = scan;
    head_ = (head_ + 1) % ring_.size();
  } else {
    ring_.push_back(scan);
    ++filled_;
  }
  accumulate(scan, +1);
  return mean(scan);
}

}  // namespace lidarmap::filter
