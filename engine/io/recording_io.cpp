#include "io/recording_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "geometry/pose2d.h"
#include "io/carmen_log_reader.h"
#include "io/ros_bag_reader.h"
#include "io/ros_bag_writer.h"

namespace lidarmap::io {

Result<Recording> openRecording(const std::string& path, const OpenOptions& options) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) return Result<Recording>::failure("cannot open " + path);
  }
  if (looksLikeRosBag(path)) {
    BagReadOptions b;
    b.scan_topic = options.scan_topic;
    b.progress = options.progress;
    return readRosBag(path, b);
  }
  std::ifstream in(path, std::ios::binary);
  std::string head(16, '\0');
  in.read(head.data(), 16);
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.rfind("#ROSBAG", 0) == 0) return readRosBag(path);  // another bag version: its error
  return readCarmenLog(path);
}

Status writeRosBag(const Recording& rec, const std::string& path) {
  BagWriterOptions o;
  o.queue_capacity = rec.scans.size() + 16;  // offline: never drop
  auto w = RosBagWriter::open(path, o);
  if (!w) return Status::failure(w.error());
  auto& writer = *w.value();
  if (!rec.device_config.empty() && !rec.scans.empty()) {
    writer.writeDeviceConfig(rec.scans.front().scan.stamp, rec.device_config);
  }
  // Odometry and ground truth streams as recorded; per-scan poses only where no stream exists.
  const bool odom_stream = !rec.odometry.empty(), truth_stream = !rec.ground_truth.empty();
  for (const auto& p : rec.odometry) writer.writeOdometry(p);
  for (const auto& p : rec.ground_truth) writer.writeGroundTruth(p);
  for (const auto& s : rec.scans) {
    RecordedScan copy = s;
    if (odom_stream) copy.odometry.reset();
    if (truth_stream) copy.truth.reset();
    writer.write(copy);
  }
  return writer.close();
}

std::string describeRecording(const Recording& r) {
  std::string out;
  char buf[256];
  auto line = [&](const char* fmt, auto... args) {
    std::snprintf(buf, sizeof buf, fmt, args...);
    out += buf;
    out += '\n';
  };
  line("file:          %s", r.path.c_str());
  line("format:        %s%s", r.format.c_str(), r.truncated ? " (cut short: read up to the damage)" : "");
  if (!r.scan_topic.empty()) line("scan source:   %s", r.scan_topic.c_str());
  line("scans:         %zu", r.scans.size());
  line("duration:      %.3f s", r.duration());
  if (!r.scans.empty()) {
    std::size_t bmin = SIZE_MAX, bmax = 0;
    float rmin = 1e9f, rmax = 0;
    for (const auto& s : r.scans) {
      bmin = std::min(bmin, s.scan.size());
      bmax = std::max(bmax, s.scan.size());
    }
    const LaserScan& f = r.scans.front().scan;
    rmin = f.range_min;
    rmax = f.range_max;
    if (bmin == bmax) {
      line("beams:         %zu", bmin);
    } else {
      line("beams:         %zu to %zu", bmin, bmax);
    }
    const double fov = radToDeg(static_cast<double>(f.angle_increment) * (static_cast<double>(f.size()) - 1));
    line("field of view: %.2f deg (%.2f to %.2f deg, 0 = ahead)", fov, radToDeg(f.angle_min), radToDeg(f.angleMax()));
    line("angular step:  %.4f deg", radToDeg(f.angle_increment));
    line("range limits:  %.3f to %.3f m", rmin, rmax);
    if (r.scans.size() >= 2 && r.duration() > 0) line("scan rate:     %.2f Hz", (r.scans.size() - 1) / r.duration());
    const auto with_odom = std::count_if(r.scans.begin(), r.scans.end(), [](auto& s) { return s.odometry.has_value(); });
    const auto with_truth = std::count_if(r.scans.begin(), r.scans.end(), [](auto& s) { return s.truth.has_value(); });
    const auto with_raw = std::count_if(r.scans.begin(), r.scans.end(), [](auto& s) { return !s.raw_telegram.empty(); });
    line("odometry:      %s (%zu samples, %ld scans with a pose)", with_odom || !r.odometry.empty() ? "yes" : "no",
         r.odometry.size(), static_cast<long>(with_odom));
    line("ground truth:  %s", with_truth || !r.ground_truth.empty() ? "yes" : "no");
    line("raw telegrams: %s", with_raw ? "yes (byte-exact replay)" : "no");
  }
  if (!r.device_config.empty()) line("device config: %s", r.device_config.c_str());
  line("skipped:       %llu", static_cast<unsigned long long>(r.skipped));
  for (std::size_t i = 0; i < r.issues.size() && i < 10; ++i) {
    if (r.issues[i].line_or_record) {
      line("  at %llu: %s", static_cast<unsigned long long>(r.issues[i].line_or_record), r.issues[i].message.c_str());
    } else {
      line("  %s", r.issues[i].message.c_str());
    }
  }
  if (r.issues.size() > 10) line("  ... %zu more", r.issues.size() - 10);
  return out;
}

}  // namespace lidarmap::io
