// The only translation unit that includes the ROS bag headers.
#include "io/ros_bag_writer.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "io/ros_bag_reader.h"

namespace lidarmap::io {

struct RosBagWriter::Impl {
  rosbag::Bag bag;
  std::string frame_id;
  uint32_t seq = 0;
};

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

}  // namespace

RosBagWriter::~RosBagWriter() { (void)close(); }

Result<std::unique_ptr<RosBagWriter>> RosBagWriter::open(const std::string& path, BagWriterOptions options) {
  std::unique_ptr<RosBagWriter> w(new RosBagWriter());
  w->path_ = path;
  w->options_ = options;
  w->impl_ = std::make_unique<Impl>();
  w->impl_->frame_id = options.frame_id;
  try {
    w->impl_->bag.open(path + ".active", rosbag::bagmode::Write);
    w->impl_->bag.setChunkThreshold(options.chunk_bytes);
  } catch (const std::exception& e) {
    return Result<std::unique_ptr<RosBagWriter>>::failure("cannot write " + path + ".active: " + e.what());
  }
  w->thread_ = std::thread([raw = w.get()] { raw->run(); });
  return w;
}

bool RosBagWriter::enqueue(std::function<void(Impl&)> job, bool is_scan) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closing_) return false;
  if (is_scan && queued_scans_ >= options_.queue_capacity) {
    ++stats_.scans_dropped;
    return false;
  }
  queue_.push_back(std::move(job));
  if (is_scan) ++queued_scans_;
  stats_.queue_high_water = std::max(stats_.queue_high_water, queued_scans_);
  cv_.notify_one();
  return true;
}

bool RosBagWriter::write(const RecordedScan& rs) {
  // Convert on the caller's thread (cheap), write on ours.
  auto msg = std::make_shared<sensor_msgs::LaserScan>();
  const LaserScan& s = rs.scan;
  msg->header.seq = s.scan_counter;
  msg->header.stamp = toRos(s.stamp);
  msg->header.frame_id = impl_->frame_id;
  msg->angle_min = s.angle_min;
  msg->angle_max = s.angleMax();
  msg->angle_increment = s.angle_increment;
  msg->time_increment = s.time_increment;
  msg->scan_time = s.scan_time;
  msg->range_min = s.range_min;
  msg->range_max = s.range_max;
  msg->ranges = s.ranges;
  msg->intensities = s.intensities;
  auto telegram = rs.raw_telegram.empty() ? nullptr : std::make_shared<std::string>(rs.raw_telegram);
  std::optional<PoseSample> odom, truth;
  if (rs.odometry) odom = PoseSample{s.stamp, *rs.odometry};
  if (rs.truth) truth = PoseSample{s.stamp, *rs.truth};
  const ros::Time record_time = rs.host_stamp > 0 ? toRos(rs.host_stamp) : msg->header.stamp;
  return enqueue(
      [this, msg, telegram, odom, truth, record_time](Impl& im) {
        const ros::Time t = record_time;
        im.bag.write(kScanTopic, t, *msg);
        if (telegram) {
          std_msgs::String str;
          str.data = *telegram;
          im.bag.write(kTelegramTopic, t, str);
        }
        if (odom) im.bag.write(kOdometryTopic, t, toOdometry(*odom, im.frame_id));
        if (truth) im.bag.write(kGroundTruthTopic, t, toOdometry(*truth, im.frame_id));
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.scans_written;
        --queued_scans_;
      },
      true);
}

bool RosBagWriter::writeOdometry(const PoseSample& p) {
  return enqueue([this, p](Impl& im) {
    im.bag.write(kOdometryTopic, toRos(p.stamp), toOdometry(p, im.frame_id));
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.poses_written;
  }, false);
}

bool RosBagWriter::writeGroundTruth(const PoseSample& p) {
  return enqueue([this, p](Impl& im) {
    im.bag.write(kGroundTruthTopic, toRos(p.stamp), toOdometry(p, im.frame_id));
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.poses_written;
  }, false);
}

bool RosBagWriter::writeDeviceConfig(double stamp, const std::string& text) {
  return enqueue([stamp, text](Impl& im) {
    std_msgs::String s;
    s.data = text;
    im.bag.write(kDeviceConfigTopic, toRos(stamp), s);
  }, false);
}

void RosBagWriter::run() {
  for (;;) {
    std::function<void(Impl&)> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;  // closing and drained
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    try {
      job(*impl_);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stats_.error.empty()) stats_.error = std::string("writing the bag failed: ") + e.what();
    }
  }
}

Status RosBagWriter::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return stats_.error.empty() ? Status::success() : Status::failure(stats_.error);
    closing_ = true;
    cv_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
  std::string error;
  try {
    impl_->bag.close();
  } catch (const std::exception& e) {
    error = std::string("closing the bag failed: ") + e.what();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = true;
  if (error.empty() && stats_.error.empty()) {
    if (std::rename((path_ + ".active").c_str(), path_.c_str()) != 0) {
      error = "cannot rename " + path_ + ".active to " + path_;
    }
  }
  if (!error.empty() && stats_.error.empty()) stats_.error = error;
  return stats_.error.empty() ? Status::success() : Status::failure(stats_.error);
}

BagWriterStats RosBagWriter::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace lidarmap::io
