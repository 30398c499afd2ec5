#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/result.h"
#include "io/recording.h"
#include "io/recording_writer.h"  // the topic names

namespace lidarmap::io {


struct BagTopic {
  std::string topic;
  std::string type;  // "sensor_msgs/LaserScan"
  uint64_t messages = 0;
};

struct BagReadOptions {
  // The LaserScan topic to read; empty: the only LaserScan topic, "/scan" when there are several
  // and it is one of them, else an error listing the choices.
  std::string scan_topic;
  // Called now and then with the fraction of the file read; return false to cancel.
  std::function<bool(double)> progress;
};

// Reads a ROS 1 bag (format 2.0) by walking its records once, so that an unindexed bag (a
// recorder that was killed) or one cut short opens with everything before the damage. Chunks may
// be uncompressed, bz2 or lz4. The walk keeps where each LaserScan and telegram is (offsets only)
// and decodes the odometry; the scans are decoded when the recording's ScanList is read, so the
// memory stays bounded whatever the bag's length. Other message types are counted per topic and
// reported as issues. Fails only when the file is not a bag or holds no LaserScan at all.
Result<Recording> readRosBag(const std::string& path, const BagReadOptions& options = {});
// The same on a bag already in memory (`name` appears in messages; tests and fuzzing).
Result<Recording> parseRosBag(const std::string& bytes, const std::string& name, const BagReadOptions& options = {});

// The topics of a bag with their types and message counts (walks the records as above).
Result<std::vector<BagTopic>> listBagTopics(const std::string& path);

// True when the file starts like a ROS 1 bag.
bool looksLikeRosBag(const std::string& path);

}  // namespace lidarmap::io
