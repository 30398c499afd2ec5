#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "io/byte_source.h"
#include "io/recording.h"
#include "io/ros_messages.h"

namespace lidarmap::io {

// What a bag reader (ROS 1, MCAP, SQLite) collects while it indexes a file, and how that becomes
// a streamed Recording. Scans and telegrams are kept as references (decoded on demand); poses
// and the device configuration are small and decoded as they are met.
class BagContents {
 public:
  // What LidarMap makes of a topic.
  enum class Use { kScan, kTelegram, kConfig, kOdometry, kGroundTruth, kTf, kOther };
  static Use useOf(const std::string& topic, const std::string& normalized_type);
  // Uses whose messages must be passed with their bytes (decoded at once).
  static bool eager(Use u) { return u == Use::kConfig || u == Use::kOdometry || u == Use::kGroundTruth || u == Use::kTf; }

  explicit BagContents(MessageDialect dialect) : dialect_(dialect) {}

  // Declares a topic (connection, channel) once; returns its id for add().
  uint32_t topic(const std::string& name, const std::string& type);
  Use use(uint32_t topic) const { return topics_[topic].use; }
  // One message; `data` is needed for eager uses and ignored otherwise. `where` locates it in
  // issues (record index).
  void add(uint32_t topic, uint64_t time_ns, const MessageRef& ref, std::string_view data, uint64_t where);
  // Only counts a message (a topic we do not use, when the reader skips its bytes).
  void count(uint32_t topic) { ++topics_[topic].messages; }

  void issue(uint64_t where, std::string message);
  bool truncated = false;

  struct Finish {
    std::string format;  // "rosbag", "mcap", "sqlite3"
    std::string path;
    std::string scan_topic;  // the user's choice, or empty
  };
  // The recording, its scans streamed from `payloads`. Fails when no LaserScan can be chosen.
  Result<Recording> finish(const Finish& f, std::shared_ptr<const PayloadSource> payloads);

 private:
  struct Topic {
    std::string name, type;
    Use use = Use::kOther;
    uint64_t messages = 0;
  };
  struct Ref {
    uint64_t time_ns;
    MessageRef ref;
    uint32_t topic;
  };
  MessageDialect dialect_;
  std::vector<Topic> topics_;
  std::map<std::pair<std::string, std::string>, uint32_t> topic_ids_;
  std::vector<Ref> scans_;      // of every LaserScan topic
  std::vector<Ref> telegrams_;
  std::vector<PoseSample> odometry_, ground_truth_, tf_;
  std::string device_config_;
  std::vector<ReadIssue> issues_;
  uint64_t skipped_ = 0;
};

// The pose of a stream at time t, interpolated between its neighbours (nullopt more than 50 ms
// outside the stream). `v` is sorted by stamp.
std::optional<Pose2D> interpolatePose(const std::vector<PoseSample>& v, double t);

}  // namespace lidarmap::io
