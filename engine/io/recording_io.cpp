#include "io/recording_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "geometry/pose2d.h"
#include "io/carmen_log_reader.h"
#include "io/ros_bag_reader.h"
#include "io/ros_bag_writer.h"
#include "io/bag_contents.h"
#include "io/mcap_reader.h"
#include "io/ros2_sqlite.h"

#include <yaml-cpp/yaml.h>

namespace lidarmap::io {

namespace {

// A rosbag2 folder (or its metadata.yaml): the storage file it names.
Result<std::string> bagFolderFile(const std::string& path, std::vector<ReadIssue>& notes) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::is_directory(path) ? fs::path(path) : fs::path(path).parent_path();
  const fs::path meta = dir / "metadata.yaml";
  std::error_code ec;
  if (!fs::exists(meta, ec)) {
    // A folder without metadata.yaml: its only .mcap or .db3 file.
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const auto ext = e.path().extension();
      if (ext == ".mcap" || ext == ".db3") found.push_back(e.path());
    }
    if (found.size() == 1) return found.front().string();
    return Result<std::string>::failure(path + " is a folder without metadata.yaml and " +
                                        (found.empty() ? "no .mcap or .db3 file" : "several bag files"));
  }
  try {
    const YAML::Node info = YAML::LoadFile(meta.string())["rosbag2_bagfile_information"];
    if (!info) return Result<std::string>::failure(meta.string() + " has no rosbag2_bagfile_information");
    const YAML::Node files = info["relative_file_paths"];
    if (!files || !files.IsSequence() || files.size() == 0) {
      return Result<std::string>::failure(meta.string() + " lists no relative_file_paths");
    }
    if (files.size() > 1) {
      notes.push_back({0, "the bag is split into " + std::to_string(files.size()) +
                              " files; only the first (" + files[0].as<std::string>() + ") is read"});
    }
    return (dir / files[0].as<std::string>()).string();
  } catch (const std::exception& e) {
    return Result<std::string>::failure(meta.string() + " does not parse: " + e.what());
  }
}

}  // namespace

Result<Recording> openRecording(const std::string& path, const OpenOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<ReadIssue> notes;
  std::string file = path;
  if (fs::is_directory(path, ec) || fs::path(path).filename() == "metadata.yaml") {
    auto f = bagFolderFile(path, notes);
    if (!f) return Result<Recording>::failure(f.error());
    file = f.value();
  }
  {
    std::ifstream probe(file, std::ios::binary);
    if (!probe) return Result<Recording>::failure("cannot open " + file);
  }
  Result<Recording> rec = Result<Recording>::failure("");
  if (looksLikeRosBag(file)) {
    BagReadOptions b;
    b.scan_topic = options.scan_topic;
    b.progress = options.progress;
    rec = readRosBag(file, b);
  } else if (looksLikeMcap(file)) {
    McapReadOptions m;
    m.scan_topic = options.scan_topic;
    m.progress = options.progress;
    rec = readMcap(file, m);
  } else if (looksLikeSqlite(file)) {
    SqliteReadOptions s;
    s.scan_topic = options.scan_topic;
    s.progress = options.progress;
    rec = readRos2Sqlite(file, s);
  } else {
    std::ifstream in(file, std::ios::binary);
    std::string head(16, '\0');
    in.read(head.data(), 16);
    head.resize(static_cast<std::size_t>(in.gcount()));
    if (head.rfind("#ROSBAG", 0) == 0) return readRosBag(file);  // another bag version: its error
    return readCarmenLog(file);
  }
  if (rec) rec->issues.insert(rec->issues.begin(), notes.begin(), notes.end());
  return rec;
}

Status writeRecording(const Recording& rec, const std::string& path, RecordingWriterOptions o) {
  // Offline: never drop; a bounded queue so that a streamed recording is not read ahead of the disk.
  o.queue_capacity = 256;
  o.block_when_full = true;
  auto w = RecordingWriter::open(path, o);
  if (!w) return Status::failure(w.error());
  auto& writer = *w.value();
  if (!rec.device_config.empty() && !rec.scans.empty()) {
    writer.writeDeviceConfig(rec.scans.front().scan.stamp, rec.device_config);
  }
  // Odometry and ground truth streams as recorded; per-scan poses only where no stream exists.
  const bool odom_stream = !rec.odometry.empty(), truth_stream = !rec.ground_truth.empty();
  for (const auto& p : rec.odometry) writer.writeOdometry(p);
  for (const auto& p : rec.ground_truth) writer.writeGroundTruth(p);
  for (std::size_t i = 0; i < rec.scans.size(); ++i) {
    RecordedScan copy = rec.scans[i];
    if (odom_stream) copy.odometry.reset();
    if (truth_stream) copy.truth.reset();
    writer.write(copy);
  }
  return writer.close();
}

Status writeRosBag(const Recording& rec, const std::string& path) {
  RecordingWriterOptions o;
  o.format = RecordingFormat::kRos1;
  return writeRecording(rec, path, o);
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
    // Streamed recordings are summarised from their index (and their first and last scans), not
    // decoded whole: `info` on a recording of hours takes as long as opening it.
    const bool streamed = r.scans.streamed();
    const RecordedScan first = r.scans.front();
    const LaserScan& f = first.scan;
    std::size_t bmin = SIZE_MAX, bmax = 0;
    long with_odom = 0, with_truth = 0, with_raw = 0;
    if (streamed) {
      const RecordedScan last = r.scans.back();
      bmin = std::min(f.size(), last.scan.size());
      bmax = std::max(f.size(), last.scan.size());
      for (std::size_t i = 0; i < r.scans.size(); ++i) {
        const double t = r.scans.hostStamp(i);
        with_raw += r.scans.hasTelegram(i) ? 1 : 0;
        with_odom += interpolatePose(r.odometry, t) ? 1 : 0;
        with_truth += interpolatePose(r.ground_truth, t) ? 1 : 0;
      }
    } else {
      for (const auto& s : r.scans) {
        bmin = std::min(bmin, s.scan.size());
        bmax = std::max(bmax, s.scan.size());
        with_odom += s.odometry ? 1 : 0;
        with_truth += s.truth ? 1 : 0;
        with_raw += s.raw_telegram.empty() ? 0 : 1;
      }
    }
    const float rmin = f.range_min, rmax = f.range_max;
    if (bmin == bmax) {
      line("beams:         %zu", bmin);
    } else {
      line("beams:         %zu to %zu%s", bmin, bmax, streamed ? " (first and last scan)" : "");
    }
    const double fov = radToDeg(static_cast<double>(f.angle_increment) * (static_cast<double>(f.size()) - 1));
    line("field of view: %.2f deg (%.2f to %.2f deg, 0 = ahead)", fov, radToDeg(f.angle_min), radToDeg(f.angleMax()));
    line("angular step:  %.4f deg", radToDeg(f.angle_increment));
    line("range limits:  %.3f to %.3f m", rmin, rmax);
    if (r.scans.size() >= 2 && r.duration() > 0) line("scan rate:     %.2f Hz", (r.scans.size() - 1) / r.duration());
    line("odometry:      %s (%zu samples, %ld scans with a pose)", with_odom || !r.odometry.empty() ? "yes" : "no",
         r.odometry.size(), with_odom);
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
