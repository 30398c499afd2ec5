#include "io/ros_bag_reader.h"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>

namespace lidarmap::io {
namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicLen = 13;
constexpr uint8_t kOpMessage = 0x02, kOpBagHeader = 0x03, kOpIndex = 0x04, kOpChunk = 0x05,
                  kOpChunkInfo = 0x06, kOpConnection = 0x07;
// A record header or body larger than this is treated as corruption, not allocated.
constexpr uint32_t kMaxRecordPart = 512u * 1024u * 1024u;

// Little-endian reads from a byte range, bounds-checked.
class Cursor {
 public:
  Cursor(const char* p, std::size_t n) : p_(p), end_(p + n) {}
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  bool u32(uint32_t& v) { return raw(&v, 4); }
  bool u64(uint64_t& v) { return raw(&v, 8); }
  bool f32(float& v) { return raw(&v, 4); }
  bool f64(double& v) { return raw(&v, 8); }
  bool raw(void* dst, std::size_t n) {
    if (left() < n) return false;
    std::memcpy(dst, p_, n);
    p_ += n;
    return true;
  }
  bool str(std::string& s) {
    uint32_t n;
    if (!u32(n) || left() < n) return false;
    s.assign(p_, n);
    p_ += n;
    return true;
  }
  bool skip(std::size_t n) {
    if (left() < n) return false;
    p_ += n;
    return true;
  }
  const char* ptr() const { return p_; }

 private:
  const char* p_;
  const char* end_;
};

using Fields = std::map<std::string, std::string>;

// Record header: a sequence of (uint32 len, "name=value").
bool parseFields(const char* p, std::size_t n, Fields& out) {
  Cursor c(p, n);
  while (c.left() > 0) {
    uint32_t len;
    if (!c.u32(len) || c.left() < len) return false;
    const std::string_view f(c.ptr(), len);
    const auto eq = f.find('=');
    if (eq == std::string_view::npos) return false;
    out.emplace(std::string(f.substr(0, eq)), std::string(f.substr(eq + 1)));
    c.skip(len);
  }
  return true;
}

template <typename T>
bool fieldAs(const Fields& f, const char* name, T& v) {
  auto it = f.find(name);
  if (it == f.end() || it->second.size() != sizeof(T)) return false;
  std::memcpy(&v, it->second.data(), sizeof(T));
  return true;
}

double rosTime(const std::string& t) {
  uint32_t sec = 0, nsec = 0;
  if (t.size() == 8) {
    std::memcpy(&sec, t.data(), 4);
    std::memcpy(&nsec, t.data() + 4, 4);
  }
  return sec + nsec * 1e-9;
}

bool header(Cursor& c, double& stamp, uint32_t* seq_out = nullptr, std::string* frame = nullptr) {
  uint32_t seq, sec, nsec;
  std::string f;
  if (!c.u32(seq) || !c.u32(sec) || !c.u32(nsec) || !c.str(f)) return false;
  stamp = sec + nsec * 1e-9;
  if (seq_out) *seq_out = seq;
  if (frame) *frame = std::move(f);
  return true;
}

bool floatArray(Cursor& c, std::vector<float>& v) {
  uint32_t n;
  if (!c.u32(n) || c.left() / 4 < n) return false;
  v.resize(n);
  return c.raw(v.data(), n * 4u);
}

// sensor_msgs/LaserScan. ROS marks no return as inf/NaN or out of [range_min, range_max]; we keep
// 0 for "no return" inside the engine.
bool decodeLaserScan(const std::string& data, LaserScan& s) {
  Cursor c(data.data(), data.size());
  float angle_max;
  if (!header(c, s.stamp, &s.scan_counter)) return false;
  if (!c.f32(s.angle_min) || !c.f32(angle_max) || !c.f32(s.angle_increment) ||
      !c.f32(s.time_increment) || !c.f32(s.scan_time) || !c.f32(s.range_min) || !c.f32(s.range_max)) {
    return false;
  }
  if (!floatArray(c, s.ranges) || !floatArray(c, s.intensities)) return false;
  for (float& r : s.ranges) {
    if (!std::isfinite(r) || r < 0.0f) r = 0.0f;
  }
  if (!s.intensities.empty() && s.intensities.size() != s.ranges.size()) s.intensities.clear();
  return true;
}

// nav_msgs/Odometry: header, child_frame_id, pose (position xyz, orientation xyzw, cov[36]),
// twist (...). Only the planar pose is kept.
bool decodeOdometry(const std::string& data, PoseSample& p) {
  Cursor c(data.data(), data.size());
  std::string child;
  double x, y, z, qx, qy, qz, qw;
  if (!header(c, p.stamp) || !c.str(child) || !c.f64(x) || !c.f64(y) || !c.f64(z) || !c.f64(qx) ||
      !c.f64(qy) || !c.f64(qz) || !c.f64(qw)) {
    return false;
  }
  p.pose.x = x;
  p.pose.y = y;
  p.pose.theta = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
  return true;
}

bool decodeString(const std::string& data, std::string& s) {
  Cursor c(data.data(), data.size());
  return c.str(s);
}

struct Connection {
  std::string topic;
  std::string type;
  uint64_t messages = 0;
};

struct Message {
  uint32_t conn;
  double time;  // record time
  std::string data;
};

// Walks the records of a bag. Collects connections and (optionally) message bodies.
class Walker {
 public:
  explicit Walker(bool keep_messages) : keep_(keep_messages) {}
  std::map<uint32_t, Connection> connections;
  std::vector<Message> messages;
  std::vector<ReadIssue> issues;
  uint64_t issue_count = 0;
  bool truncated = false;

  void issue(uint64_t where, std::string m) {
    ++issue_count;
    if (issues.size() < kMaxReportedIssues) issues.push_back({where, std::move(m)});
  }

  // Parses records in [p, p+n); `top` = file level (chunks allowed).
  void records(const char* p, std::size_t n, bool top, const std::function<bool(double)>* progress) {
    Cursor c(p, n);
    uint64_t index = 0;
    while (c.left() > 0) {
      ++index;
      uint32_t hlen, dlen;
      if (!c.u32(hlen) || hlen > kMaxRecordPart || c.left() < hlen) {
        truncated = true;
        issue(index, top ? "the file ends inside a record header (cut short or still being written)"
                         : "a chunk ends inside a record header");
        return;
      }
      Fields f;
      const bool ok = parseFields(c.ptr(), hlen, f);
      c.skip(hlen);
      if (!c.u32(dlen) || dlen > kMaxRecordPart || c.left() < dlen) {
        truncated = true;
        issue(index, top ? "the file ends inside a record (cut short or still being written): "
                           "the rest is lost"
                         : "a chunk ends inside a record");
        return;
      }
      const char* data = c.ptr();
      c.skip(dlen);
      if (!ok) {
        issue(index, "malformed record header skipped");
        continue;
      }
      uint8_t op = 0;
      if (!fieldAs(f, "op", op)) {
        issue(index, "record without op code skipped");
        continue;
      }
      switch (op) {
        case kOpConnection: connection(f, data, dlen, index); break;
        case kOpMessage: message(f, data, dlen, index); break;
        case kOpChunk:
          if (top) chunk(f, data, dlen, index);
          break;
        case kOpBagHeader:
        case kOpIndex:
        case kOpChunkInfo: break;
        default: issue(index, "unknown record op " + std::to_string(op) + " skipped");
      }
      if (top && progress && *progress && (index % 64) == 0) {
        if (!(*progress)(1.0 - static_cast<double>(c.left()) / n)) {
          cancelled = true;
          return;
        }
      }
    }
  }
  bool cancelled = false;

 private:
  void connection(const Fields& f, const char* data, uint32_t n, uint64_t where) {
    uint32_t id;
    if (!fieldAs(f, "conn", id)) return issue(where, "connection record without id skipped");
    Fields inner;
    if (!parseFields(data, n, inner)) return issue(where, "malformed connection header skipped");
    Connection& c = connections[id];
    auto t = f.find("topic");
    c.topic = t != f.end() ? t->second : inner["topic"];
    c.type = inner["type"];
  }

  void message(const Fields& f, const char* data, uint32_t n, uint64_t where) {
    uint32_t id;
    if (!fieldAs(f, "conn", id)) return issue(where, "message without connection id skipped");
    auto it = f.find("time");
    const double t = it != f.end() ? rosTime(it->second) : 0.0;
    ++connections[id].messages;
    if (keep_) messages.push_back({id, t, std::string(data, n)});
  }

  void chunk(const Fields& f, const char* data, uint32_t n, uint64_t where) {
    auto comp = f.find("compression");
    uint32_t size = 0;
    fieldAs(f, "size", size);
    const std::string c = comp == f.end() ? "none" : comp->second;
    if (c == "none") return records(data, n, false, nullptr);
    if (size > kMaxRecordPart) return issue(where, "chunk too large, skipped");
    std::string out(size, '\0');
    unsigned int out_size = size;
    if (c == "bz2") {
      const int rc = BZ2_bzBuffToBuffDecompress(out.data(), &out_size, const_cast<char*>(data), n, 0, 0);
      if (rc != BZ_OK) return issue(where, "bz2 chunk does not decompress (code " + std::to_string(rc) + "), skipped");
    } else if (c == "lz4") {
      const int rc = roslz4_buffToBuffDecompress(const_cast<char*>(data), n, out.data(), &out_size);
      if (rc != ROSLZ4_OK) return issue(where, "lz4 chunk does not decompress (code " + std::to_string(rc) + "), skipped");
    } else {
      return issue(where, "chunk with unknown compression '" + c + "' skipped");
    }
    out.resize(out_size);
    records(out.data(), out.size(), false, nullptr);
  }

  bool keep_;
};

Result<std::string> readWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<std::string>::failure("cannot open " + path + ": " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  in.seekg(0);
  std::string buf(static_cast<std::size_t>(std::max<std::streamoff>(0, size)), '\0');
  in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
  buf.resize(static_cast<std::size_t>(in.gcount()));
  return buf;
}

Result<Walker> walkBytes(const std::string& bytes, const std::string& path, bool keep,
                         const std::function<bool(double)>* progress) {
  const std::string* buf = &bytes;
  if (buf->size() < kMagicLen || std::memcmp(buf->data(), kMagic, kMagicLen) != 0) {
    if (buf->rfind("#ROSBAG V", 0) == 0) {
      return Result<Walker>::failure(path + " is a ROS bag of another version (only V2.0 is read): '" +
                                     buf->substr(0, buf->find('\n')) + "'");
    }
    return Result<Walker>::failure(buf->empty() ? path + " is empty" : path + " is not a ROS 1 bag (no '#ROSBAG V2.0' header)");
  }
  Walker w(keep);
  w.records(buf->data() + kMagicLen, buf->size() - kMagicLen, true, progress);
  if (w.cancelled) return Result<Walker>::failure("cancelled");
  return w;
}

Result<Walker> walk(const std::string& path, bool keep, const std::function<bool(double)>* progress) {
  auto buf = readWhole(path);
  if (!buf) return Result<Walker>::failure(buf.error());
  return walkBytes(*buf, path, keep, progress);
}

Result<Recording> fromWalker(Walker& w, const std::string& path, const BagReadOptions& options);

}  // namespace

bool looksLikeRosBag(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char b[kMagicLen] = {};
  in.read(b, kMagicLen);
  return in.gcount() == static_cast<std::streamsize>(kMagicLen) && std::memcmp(b, kMagic, kMagicLen) == 0;
}

Result<std::vector<BagTopic>> listBagTopics(const std::string& path) {
  auto w = walk(path, false, nullptr);
  if (!w) return Result<std::vector<BagTopic>>::failure(w.error());
  std::map<std::string, BagTopic> by_topic;
  for (const auto& [id, c] : w->connections) {
    BagTopic& t = by_topic[c.topic];
    t.topic = c.topic;
    t.type = c.type;
    t.messages += c.messages;
  }
  std::vector<BagTopic> out;
  for (auto& [name, t] : by_topic) out.push_back(t);
  return out;
}

Result<Recording> readRosBag(const std::string& path, const BagReadOptions& options) {
  auto w = walk(path, true, &options.progress);
  if (!w) return Result<Recording>::failure(w.error());
  return fromWalker(w.value(), path, options);
}

Result<Recording> parseRosBag(const std::string& bytes, const std::string& name, const BagReadOptions& options) {
  auto w = walkBytes(bytes, name, true, &options.progress);
  if (!w) return Result<Recording>::failure(w.error());
  return fromWalker(w.value(), name, options);
}

namespace {
Result<Recording> fromWalker(Walker& walker, const std::string& path, const BagReadOptions& options) {
  Walker* w = &walker;
  Recording rec;
  rec.format = "rosbag";
  rec.path = path;
  rec.truncated = w->truncated;
  for (auto& i : w->issues) rec.issues.push_back(i);
  rec.skipped = w->issue_count;

  // Choose the scan topic.
  std::vector<std::string> scan_topics;
  for (const auto& [id, c] : w->connections) {
    if (c.type == "sensor_msgs/LaserScan" &&
        std::find(scan_topics.begin(), scan_topics.end(), c.topic) == scan_topics.end()) {
      scan_topics.push_back(c.topic);
    }
  }
  std::string topic = options.scan_topic;
  if (topic.empty()) {
    if (scan_topics.size() == 1) {
      topic = scan_topics[0];
    } else if (std::find(scan_topics.begin(), scan_topics.end(), kScanTopic) != scan_topics.end()) {
      topic = kScanTopic;
    } else if (scan_topics.empty()) {
      return Result<Recording>::failure(path + " has no sensor_msgs/LaserScan messages" +
                                        std::string(w->truncated ? " (the file is cut short)" : ""));
    } else {
      std::string list;
      for (const auto& t : scan_topics) list += (list.empty() ? "" : ", ") + t;
      return Result<Recording>::failure(path + " has several LaserScan topics; choose one of: " + list);
    }
  } else if (std::find(scan_topics.begin(), scan_topics.end(), topic) == scan_topics.end()) {
    std::string list;
    for (const auto& t : scan_topics) list += (list.empty() ? "" : ", ") + t;
    return Result<Recording>::failure(path + " has no LaserScan topic '" + topic + "' (LaserScan topics: " +
                                      (list.empty() ? "none" : list) + ")");
  }
  rec.scan_topic = topic;

  // Messages in time order (chunks hold them in write order; stable for equal times).
  std::stable_sort(w->messages.begin(), w->messages.end(),
                   [](const Message& a, const Message& b) { return a.time < b.time; });
  std::map<std::string, uint64_t> skipped_types;
  std::vector<std::string> telegrams;  // paired with scans by record time (we write both at one time)
  std::vector<double> telegram_times;
  std::vector<double> scan_times;
  uint64_t k = 0;
  for (const auto& m : w->messages) {
    ++k;
    const Connection& c = w->connections[m.conn];
    if (c.topic == topic && c.type == "sensor_msgs/LaserScan") {
      RecordedScan s;
      if (!decodeLaserScan(m.data, s.scan)) {
        addIssue(rec, k, "malformed LaserScan message on " + topic + " skipped");
        continue;
      }
      s.host_stamp = m.time;
      rec.scans.push_back(std::move(s));
      scan_times.push_back(m.time);
    } else if (c.type == "nav_msgs/Odometry" && (c.topic == kOdometryTopic || c.topic == kGroundTruthTopic ||
                                                 c.topic.find("odom") != std::string::npos)) {
      PoseSample p;
      if (!decodeOdometry(m.data, p)) {
        addIssue(rec, k, "malformed Odometry message on " + c.topic + " skipped");
        continue;
      }
      (c.topic == kGroundTruthTopic ? rec.ground_truth : rec.odometry).push_back(p);
    } else if (c.type == "std_msgs/String" && c.topic == kTelegramTopic) {
      std::string s;
      if (decodeString(m.data, s)) {
        telegrams.push_back(std::move(s));
        telegram_times.push_back(m.time);
      }
    } else if (c.type == "std_msgs/String" && c.topic == kDeviceConfigTopic) {
      decodeString(m.data, rec.device_config);
    } else if (c.type != "sensor_msgs/LaserScan") {
      ++skipped_types[c.topic + " (" + c.type + ")"];
    }
  }
  for (const auto& [what, n] : skipped_types) {
    rec.issues.push_back({0, "topic " + what + ": " + std::to_string(n) + " messages not used"});
  }
  // Our recordings write each scan's telegram with the scan's record time. A bag cut short may
  // hold one without the other: pair by time, not by count.
  if (!telegrams.empty()) {
    std::size_t j = 0, paired = 0;
    for (std::size_t i = 0; i < rec.scans.size(); ++i) {
      while (j < telegrams.size() && telegram_times[j] < scan_times[i] - 1e-9) ++j;
      if (j < telegrams.size() && std::abs(telegram_times[j] - scan_times[i]) <= 1e-9) {
        rec.scans[i].raw_telegram = std::move(telegrams[j++]);
        ++paired;
      }
    }
    if (paired != telegrams.size() || paired != rec.scans.size()) {
      rec.issues.push_back({0, std::to_string(paired) + " of " + std::to_string(rec.scans.size()) +
                                   " scans have their raw telegram (" + std::to_string(telegrams.size()) +
                                   " telegrams in the file)"});
    }
  }
  // Per-scan odometry and ground truth: the nearest earlier-or-equal sample, interpolated.
  auto interpolate = [](const std::vector<PoseSample>& v, double t) -> std::optional<Pose2D> {
    if (v.empty() || t < v.front().stamp - 0.05 || t > v.back().stamp + 0.05) return std::nullopt;
    auto it = std::lower_bound(v.begin(), v.end(), t, [](const PoseSample& p, double x) { return p.stamp < x; });
    if (it == v.begin()) return v.front().pose;
    if (it == v.end()) return v.back().pose;
    const PoseSample& b = *it;
    const PoseSample& a = *(it - 1);
    const double u = b.stamp > a.stamp ? (t - a.stamp) / (b.stamp - a.stamp) : 0.0;
    return Pose2D{a.pose.x + u * (b.pose.x - a.pose.x), a.pose.y + u * (b.pose.y - a.pose.y),
                  normalizeAngle(a.pose.theta + u * normalizeAngle(b.pose.theta - a.pose.theta))};
  };
  std::sort(rec.odometry.begin(), rec.odometry.end(), [](auto& a, auto& b) { return a.stamp < b.stamp; });
  std::sort(rec.ground_truth.begin(), rec.ground_truth.end(), [](auto& a, auto& b) { return a.stamp < b.stamp; });
  for (auto& s : rec.scans) {
    s.odometry = interpolate(rec.odometry, s.scan.stamp);
    s.truth = interpolate(rec.ground_truth, s.scan.stamp);
  }
  if (rec.scans.empty()) {
    return Result<Recording>::failure(path + ": no readable LaserScan on " + topic +
                                      (rec.truncated ? " (the file is cut short)" : ""));
  }
  return rec;
}

}  // namespace

}  // namespace lidarmap::io
