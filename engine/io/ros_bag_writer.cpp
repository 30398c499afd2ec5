// The only translation unit that includes the ROS bag headers: the ROS 1 sink of RecordingWriter.
#include "io/ros_bag_writer.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>

#include <cmath>

namespace lidarmap::io {
namespace {

ros::Time toRos(double t) {
  if (!(t > 0)) t = 1e-9;  // ROS time 0 means "unset"; keep stamps positive
  ros::Time r;
  r.fromSec(t);
  return r;
}

nav_msgs::Odometry toOdometry(const PoseSample& p, const std::string& frame) {
  nav_msgs::Odometry o;
  o.header.stamp = toRos(p.stamp);
  o.header.frame_id = "odom";
  o.child_frame_id = frame;
  o.pose.pose.position.x = p.pose.x;
  o.pose.pose.position.y = p.pose.y;
  o.pose.pose.orientation.z = std::sin(p.pose.theta / 2);
  o.pose.pose.orientation.w = std::cos(p.pose.theta / 2);
  return o;
}

// librosbag-storage throws on errors; the sink turns them into a Status.
template <typename F>
Status guarded(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return Status::failure(std::string("writing the bag failed: ") + e.what());
  }
  return Status::success();
}

class Ros1Sink : public RecordingSink {
 public:
  explicit Ros1Sink(std::string frame) : frame_(std::move(frame)) {}
  rosbag::Bag bag;

  Status scan(const RecordedScan& rs, double record_time) override {
    sensor_msgs::LaserScan msg;
    const LaserScan& s = rs.scan;
    msg.header.seq = s.scan_counter;
    msg.header.stamp = toRos(s.stamp);
    msg.header.frame_id = frame_;
    msg.angle_min = s.angle_min;
    msg.angle_max = s.angleMax();
    msg.angle_increment = s.angle_increment;
    msg.time_increment = s.time_increment;
    msg.scan_time = s.scan_time;
    msg.range_min = s.range_min;
    msg.range_max = s.range_max;
    msg.ranges = s.ranges;
    msg.intensities = s.intensities;
    const ros::Time t = record_time > 0 ? toRos(record_time) : msg.header.stamp;
    return guarded([&] {
      bag.write(kScanTopic, t, msg);
      if (!rs.raw_telegram.empty()) {
        std_msgs::String str;
        str.data = rs.raw_telegram;
        bag.write(kTelegramTopic, t, str);
      }
      if (rs.odometry) bag.write(kOdometryTopic, t, toOdometry({s.stamp, *rs.odometry}, frame_));
      if (rs.truth) bag.write(kGroundTruthTopic, t, toOdometry({s.stamp, *rs.truth}, frame_));
    });
  }
  Status odometry(const PoseSample& p) override {
    return guarded([&] { bag.write(kOdometryTopic, toRos(p.stamp), toOdometry(p, frame_)); });
  }
  Status groundTruth(const PoseSample& p) override {
    return guarded([&] { bag.write(kGroundTruthTopic, toRos(p.stamp), toOdometry(p, frame_)); });
  }
  Status deviceConfig(double stamp, const std::string& text) override {
    std_msgs::String s;
    s.data = text;
    return guarded([&] { bag.write(kDeviceConfigTopic, toRos(stamp), s); });
  }
  Status close() override {
    return guarded([&] { bag.close(); });
  }

 private:
  std::string frame_;
};

}  // namespace

Result<std::unique_ptr<RecordingSink>> openRos1Sink(const std::string& path, const RecordingWriterOptions& o) {
  auto sink = std::make_unique<Ros1Sink>(o.frame_id);
  try {
    sink->bag.open(path, rosbag::bagmode::Write);
    sink->bag.setChunkThreshold(o.chunk_bytes);
  } catch (const std::exception& e) {
    return Result<std::unique_ptr<RecordingSink>>::failure("cannot write " + path + ": " + e.what());
  }
  return Result<std::unique_ptr<RecordingSink>>(std::move(sink));
}

}  // namespace lidarmap::io
