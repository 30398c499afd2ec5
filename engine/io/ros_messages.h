#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "io/recording.h"
#include "scan/laser_scan.h"

namespace lidarmap::io {

// The message encodings of the bags we read: ROS 1 serialization and ROS 2's CDR.
enum class MessageDialect { kRos1, kCdr };

// "sensor_msgs/msg/LaserScan" (ROS 2) -> "sensor_msgs/LaserScan" (ROS 1 spelling); others as given.
std::string normalizedType(std::string_view type);

// sensor_msgs/LaserScan. No return (inf, NaN, negative) becomes 0 as inside the engine; ROS 1's
// header seq becomes scan_counter (ROS 2 headers have none).
bool decodeLaserScan(MessageDialect d, std::string_view data, LaserScan& s);
// nav_msgs/Odometry: the header stamp and the planar pose (x, y, yaw).
bool decodeOdometry(MessageDialect d, std::string_view data, PoseSample& p);
// std_msgs/String.
bool decodeString(MessageDialect d, std::string_view data, std::string& s);
// tf2_msgs/msg/TFMessage (CDR): the transforms from `parent` to a child whose frame name starts
// with "base" (base_link, base_footprint), as planar poses with their stamps. False: malformed.
bool decodeTfBasePoses(std::string_view data, const std::string& parent, std::vector<PoseSample>& out);

// CDR encoders for what LidarMap writes into ROS 2 bags.
std::string encodeLaserScanCdr(const LaserScan& s, const std::string& frame_id);
std::string encodeOdometryCdr(const PoseSample& p, const std::string& child_frame_id);
std::string encodeStringCdr(std::string_view s);
std::string encodeTfCdr(const PoseSample& p, const std::string& parent, const std::string& child);

// ros2msg schema texts (the message definition and its dependencies) for MCAP schemas.
extern const char* const kLaserScanRos2Msg;
extern const char* const kOdometryRos2Msg;
extern const char* const kStringRos2Msg;

}  // namespace lidarmap::io
