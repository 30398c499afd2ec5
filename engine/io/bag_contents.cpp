#include "io/bag_contents.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "io/ros_bag_reader.h"

namespace lidarmap::io {
namespace {

double seconds(uint64_t ns) { return static_cast<double>(ns / 1000000000ull) + (ns % 1000000000ull) * 1e-9; }

// The scans of a bag, decoded from their references when asked for.
class StreamedScans : public ScanStore {
 public:
  struct Entry {
    double host = 0.0;
    MessageRef scan;
    MessageRef telegram;
    bool has_telegram = false;
  };
  StreamedScans(std::vector<Entry> entries, std::shared_ptr<const PayloadSource> payloads, MessageDialect d,
                std::vector<PoseSample> odometry, std::vector<PoseSample> truth)
      : entries_(std::move(entries)), payloads_(std::move(payloads)), dialect_(d),
        odometry_(std::move(odometry)), truth_(std::move(truth)) {}

  std::size_t size() const override { return entries_.size(); }
  double hostStamp(std::size_t i) const override { return entries_[i].host; }
  bool hasTelegram(std::size_t i) const override { return entries_[i].has_telegram; }
  double duration() const override {
    std::call_once(duration_once_, [this] {
      duration_ = entries_.size() < 2 ? 0.0 : at(entries_.size() - 1).scan.stamp - at(0).scan.stamp;
    });
    return duration_;
  }

  RecordedScan at(std::size_t i) const override {
    const Entry& e = entries_[i];
    RecordedScan r;
    r.host_stamp = e.host;
    std::string bytes;
    if (!payloads_->payload(e.scan, bytes) || !decodeLaserScan(dialect_, bytes, r.scan)) {
      r.scan = LaserScan{};  // checked at open; a file changed since reads as an empty scan
      r.scan.stamp = e.host;
    }
    if (e.has_telegram && payloads_->payload(e.telegram, bytes)) decodeString(dialect_, bytes, r.raw_telegram);
    r.odometry = interpolatePose(odometry_, r.scan.stamp);
    r.truth = interpolatePose(truth_, r.scan.stamp);
    return r;
  }

 private:
  std::vector<Entry> entries_;
  std::shared_ptr<const PayloadSource> payloads_;
  MessageDialect dialect_;
  std::vector<PoseSample> odometry_, truth_;
  mutable std::once_flag duration_once_;
  mutable double duration_ = 0.0;
};

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

std::optional<Pose2D> interpolatePose(const std::vector<PoseSample>& v, double t) {
  if (v.empty() || t < v.front().stamp - 0.05 || t > v.back().stamp + 0.05) return std::nullopt;
  auto it = std::lower_bound(v.begin(), v.end(), t, [](const PoseSample& p, double x) { return p.stamp < x; });
  if (it == v.begin()) return v.front().pose;
  if (it == v.end()) return v.back().pose;
  const PoseSample& b = *it;
  const PoseSample& a = *(it - 1);
  const double u = b.stamp > a.stamp ? (t - a.stamp) / (b.stamp - a.stamp) : 0.0;
  return Pose2D{a.pose.x + u * (b.pose.x - a.pose.x), a.pose.y + u * (b.pose.y - a.pose.y),
                normalizeAngle(a.pose.theta + u * normalizeAngle(b.pose.theta - a.pose.theta))};
}

BagContents::Use BagContents::useOf(const std::string& topic, const std::string& type) {
  if (type == "sensor_msgs/LaserScan") return Use::kScan;
  if (type == "nav_msgs/Odometry") {
    if (topic == kGroundTruthTopic) return Use::kGroundTruth;
    if (topic.find("odom") != std::string::npos) return Use::kOdometry;
    return Use::kOther;
  }
  if (type == "std_msgs/String") {
    if (topic == kTelegramTopic) return Use::kTelegram;
    if (topic == kDeviceConfigTopic) return Use::kConfig;
    return Use::kOther;
  }
  if (type == "tf2_msgs/TFMessage" && (topic == "/tf" || topic == "tf")) return Use::kTf;
  return Use::kOther;
}

uint32_t BagContents::topic(const std::string& name, const std::string& type) {
  const std::string t = normalizedType(type);
  auto [it, fresh] = topic_ids_.emplace(std::make_pair(name, t), static_cast<uint32_t>(topics_.size()));
  if (fresh) {
    Topic tp;
    tp.name = name;
    tp.type = t;
    tp.use = useOf(name, t);
    // ROS 1 tf messages are another serialization: not decoded.
    if (tp.use == Use::kTf && dialect_ != MessageDialect::kCdr) tp.use = Use::kOther;
    topics_.push_back(std::move(tp));
  }
  return it->second;
}

void BagContents::issue(uint64_t where, std::string message) {
  ++skipped_;
  if (issues_.size() < kMaxReportedIssues) issues_.push_back({where, std::move(message)});
}

void BagContents::add(uint32_t topic, uint64_t time_ns, const MessageRef& ref, std::string_view data,
                      uint64_t where) {
  Topic& t = topics_[topic];
  ++t.messages;
  switch (t.use) {
    case Use::kScan: scans_.push_back({time_ns, ref, topic}); break;
    case Use::kTelegram: telegrams_.push_back({time_ns, ref, topic}); break;
    case Use::kConfig:
      if (!decodeString(dialect_, data, device_config_)) issue(where, "malformed String on " + t.name + " skipped");
      break;
    case Use::kOdometry:
    case Use::kGroundTruth: {
      PoseSample p;
      if (!decodeOdometry(dialect_, data, p)) {
        issue(where, "malformed Odometry message on " + t.name + " skipped");
        break;
      }
      (t.use == Use::kOdometry ? odometry_ : ground_truth_).push_back(p);
      break;
    }
    case Use::kTf:
      if (!decodeTfBasePoses(data, "odom", tf_)) issue(where, "malformed TFMessage on " + t.name + " skipped");
      break;
    case Use::kOther: break;
  }
}

Result<Recording> BagContents::finish(const Finish& f, std::shared_ptr<const PayloadSource> payloads) {
  Recording rec;
  rec.format = f.format;
  rec.path = f.path;
  rec.truncated = truncated;
  rec.issues = std::move(issues_);
  rec.skipped = skipped_;

  std::vector<std::string> scan_topics;
  for (const Topic& t : topics_) {
    if (t.use == Use::kScan && std::find(scan_topics.begin(), scan_topics.end(), t.name) == scan_topics.end()) {
      scan_topics.push_back(t.name);
    }
  }
  const char* cut = truncated ? " (the file is cut short)" : "";
  std::string topic = f.scan_topic;
  if (topic.empty()) {
    if (scan_topics.size() == 1) {
      topic = scan_topics[0];
    } else if (std::find(scan_topics.begin(), scan_topics.end(), kScanTopic) != scan_topics.end()) {
      topic = kScanTopic;
    } else if (scan_topics.empty()) {
      return Result<Recording>::failure(f.path + " has no sensor_msgs/LaserScan messages" + cut +
                                        (rec.issues.empty() ? "" : "; first problem: " + rec.issues.front().message));
    } else {
      return Result<Recording>::failure(f.path + " has several LaserScan topics; choose one of: " + joined(scan_topics));
    }
  } else if (std::find(scan_topics.begin(), scan_topics.end(), topic) == scan_topics.end()) {
    return Result<Recording>::failure(f.path + " has no LaserScan topic '" + topic + "' (LaserScan topics: " +
                                      (scan_topics.empty() ? "none" : joined(scan_topics)) + ")");
  }
  rec.scan_topic = topic;

  // Messages in time order (files hold them in write order; stable for equal times).
  auto by_time = [](const Ref& a, const Ref& b) { return a.time_ns < b.time_ns; };
  std::stable_sort(scans_.begin(), scans_.end(), by_time);
  std::stable_sort(telegrams_.begin(), telegrams_.end(), by_time);
  auto by_stamp = [](const PoseSample& a, const PoseSample& b) { return a.stamp < b.stamp; };
  std::stable_sort(odometry_.begin(), odometry_.end(), by_stamp);
  std::stable_sort(ground_truth_.begin(), ground_truth_.end(), by_stamp);
  std::stable_sort(tf_.begin(), tf_.end(), by_stamp);

  std::vector<StreamedScans::Entry> entries;
  for (const Ref& r : scans_) {
    if (topics_[r.topic].name != topic) continue;
    StreamedScans::Entry e;
    e.host = seconds(r.time_ns);
    e.scan = r.ref;
    entries.push_back(e);
  }
  std::vector<Ref>().swap(scans_);
  // Our recordings write each scan's telegram with the scan's record time. A file cut short may
  // hold one without the other: pair by time, not by count.
  if (!telegrams_.empty()) {
    std::size_t j = 0, paired = 0;
    for (auto& e : entries) {
      while (j < telegrams_.size() && seconds(telegrams_[j].time_ns) < e.host - 1e-9) ++j;
      if (j < telegrams_.size() && std::abs(seconds(telegrams_[j].time_ns) - e.host) <= 1e-9) {
        e.telegram = telegrams_[j++].ref;
        e.has_telegram = true;
        ++paired;
      }
    }
    if (paired != telegrams_.size() || paired != entries.size()) {
      rec.issues.push_back({0, std::to_string(paired) + " of " + std::to_string(entries.size()) +
                                   " scans have their raw telegram (" + std::to_string(telegrams_.size()) +
                                   " telegrams in the file)"});
    }
  }
  if (odometry_.empty() && !tf_.empty()) {
    odometry_ = std::move(tf_);
    rec.issues.push_back({0, "odometry from /tf (odom -> base frame): " + std::to_string(odometry_.size()) + " poses"});
  }
  for (const Topic& t : topics_) {
    const bool unused = t.use == Use::kOther || (t.use == Use::kScan && t.name != topic) ||
                        (t.use == Use::kTf && !tf_.empty());
    if (unused && t.messages > 0) {
      rec.issues.push_back({0, "topic " + t.name + " (" + t.type + "): " + std::to_string(t.messages) + " messages not used"});
    }
  }
  if (entries.empty()) {
    return Result<Recording>::failure(f.path + ": no readable LaserScan on " + topic + cut +
                                      (rec.issues.empty() ? "" : "; first problem: " + rec.issues.front().message));
  }
  // The first scan must decode: a file whose LaserScan is another layout fails here, clearly.
  {
    std::string bytes;
    LaserScan probe;
    if (!payloads->payload(entries.front().scan, bytes) || !decodeLaserScan(dialect_, bytes, probe)) {
      return Result<Recording>::failure(f.path + ": the messages on " + topic +
                                        " do not decode as sensor_msgs/LaserScan (wrong schema or damaged)");
    }
  }
  rec.device_config = device_config_;
  rec.odometry = odometry_;
  rec.ground_truth = ground_truth_;
  rec.scans = ScanList(std::make_shared<StreamedScans>(std::move(entries), std::move(payloads), dialect_,
                                                       std::move(odometry_), std::move(ground_truth_)));
  return rec;
}

}  // namespace lidarmap::io
