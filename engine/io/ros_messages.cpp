#include "io/ros_messages.h"

#include <cmath>

#include "io/byte_cursor.h"
#include "io/cdr.h"

namespace lidarmap::io {
namespace {

double yawOf(double qx, double qy, double qz, double qw) {
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

void cleanRanges(LaserScan& s) {
  for (float& r : s.ranges) {
    if (!std::isfinite(r) || r < 0.0f) r = 0.0f;
  }
  if (!s.intensities.empty() && s.intensities.size() != s.ranges.size()) s.intensities.clear();
}

// ROS 1: std_msgs/Header = uint32 seq, time (uint32 sec, uint32 nsec), string frame_id.
bool ros1Header(ByteCursor& c, double& stamp, uint32_t* seq_out = nullptr) {
  uint32_t seq, sec, nsec;
  std::string frame;
  if (!c.u32(seq) || !c.u32(sec) || !c.u32(nsec) || !c.str32(frame)) return false;
  stamp = sec + nsec * 1e-9;
  if (seq_out) *seq_out = seq;
  return true;
}

bool ros1Floats(ByteCursor& c, std::vector<float>& v) {
  uint32_t n;
  if (!c.u32(n) || c.left() / 4 < n) return false;
  v.resize(n);
  return c.raw(v.data(), std::size_t{n} * 4);
}

// ROS 2: std_msgs/msg/Header = builtin_interfaces/Time (int32 sec, uint32 nanosec), string frame_id.
bool cdrHeader(CdrReader& c, double& stamp, std::string* frame = nullptr) {
  int32_t sec;
  uint32_t nsec;
  std::string f;
  if (!c.i32(sec) || !c.u32(nsec) || !c.string(f)) return false;
  stamp = sec + nsec * 1e-9;
  if (frame) *frame = std::move(f);
  return true;
}

void cdrWriteHeader(CdrWriter& w, double stamp, const std::string& frame) {
  if (!(stamp > 0)) stamp = 0;
  const double sec = std::floor(stamp);
  auto nsec = static_cast<int64_t>(std::llround((stamp - sec) * 1e9));
  auto isec = static_cast<int64_t>(sec);
  if (nsec >= 1000000000) {
    nsec -= 1000000000;
    ++isec;
  }
  w.i32(static_cast<int32_t>(isec));
  w.u32(static_cast<uint32_t>(nsec));
  w.string(frame);
}

}  // namespace

std::string normalizedType(std::string_view type) {
  std::string t(type);
  const auto p = t.find("/msg/");
  if (p != std::string::npos) t.erase(p, 4);
  return t;
}

bool decodeLaserScan(MessageDialect d, std::string_view data, LaserScan& s) {
  float angle_max;
  if (d == MessageDialect::kRos1) {
    ByteCursor c(data);
    if (!ros1Header(c, s.stamp, &s.scan_counter)) return false;
    if (!c.f32(s.angle_min) || !c.f32(angle_max) || !c.f32(s.angle_increment) ||
        !c.f32(s.time_increment) || !c.f32(s.scan_time) || !c.f32(s.range_min) ||
        !c.f32(s.range_max) || !ros1Floats(c, s.ranges) || !ros1Floats(c, s.intensities)) {
      return false;
    }
  } else {
    CdrReader c(data);
    if (!cdrHeader(c, s.stamp)) return false;
    if (!c.f32(s.angle_min) || !c.f32(angle_max) || !c.f32(s.angle_increment) ||
        !c.f32(s.time_increment) || !c.f32(s.scan_time) || !c.f32(s.range_min) ||
        !c.f32(s.range_max) || !c.f32Sequence(s.ranges) || !c.f32Sequence(s.intensities)) {
      return false;
    }
  }
  cleanRanges(s);
  return true;
}

bool decodeOdometry(MessageDialect d, std::string_view data, PoseSample& p) {
  double x, y, z, qx, qy, qz, qw;
  std::string child;
  if (d == MessageDialect::kRos1) {
    ByteCursor c(data);
    if (!ros1Header(c, p.stamp) || !c.str32(child) || !c.f64(x) || !c.f64(y) || !c.f64(z) ||
        !c.f64(qx) || !c.f64(qy) || !c.f64(qz) || !c.f64(qw)) {
      return false;
    }
  } else {
    CdrReader c(data);
    if (!cdrHeader(c, p.stamp) || !c.string(child) || !c.f64(x) || !c.f64(y) || !c.f64(z) ||
        !c.f64(qx) || !c.f64(qy) || !c.f64(qz) || !c.f64(qw)) {
      return false;
    }
  }
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  p.pose = Pose2D{x, y, yawOf(qx, qy, qz, qw)};
  return true;
}

bool decodeString(MessageDialect d, std::string_view data, std::string& s) {
  if (d == MessageDialect::kRos1) {
    ByteCursor c(data);
    return c.str32(s);
  }
  CdrReader c(data);
  return c.string(s);
}

bool decodeTfBasePoses(std::string_view data, const std::string& parent, std::vector<PoseSample>& out) {
  CdrReader c(data);
  uint32_t n;
  // A TransformStamped is at least 8 (stamp) + 4 + 4 (two strings) + 7 * 8 bytes.
  if (!c.sequenceCount(n, 72)) return false;
  for (uint32_t i = 0; i < n; ++i) {
    PoseSample p;
    std::string frame, child;
    double t[7];
    if (!cdrHeader(c, p.stamp, &frame) || !c.string(child) || !c.f64Array(t, 7)) return false;
    auto strip = [](std::string s) { return s.rfind('/', 0) == 0 ? s.substr(1) : s; };
    if (strip(frame) != parent || strip(child).rfind("base", 0) != 0) continue;
    p.pose = Pose2D{t[0], t[1], yawOf(t[3], t[4], t[5], t[6])};
    out.push_back(p);
  }
  return true;
}

std::string encodeLaserScanCdr(const LaserScan& s, const std::string& frame_id) {
  CdrWriter w;
  cdrWriteHeader(w, s.stamp, frame_id);
  w.f32(s.angle_min);
  w.f32(s.angleMax());
  w.f32(s.angle_increment);
  w.f32(s.time_increment);
  w.f32(s.scan_time);
  w.f32(s.range_min);
  w.f32(s.range_max);
  w.f32Sequence(s.ranges);
  w.f32Sequence(s.intensities);
  return w.take();
}

std::string encodeOdometryCdr(const PoseSample& p, const std::string& child_frame_id) {
  CdrWriter w;
  cdrWriteHeader(w, p.stamp, "odom");
  w.string(child_frame_id);
  const double pose[7] = {p.pose.x, p.pose.y, 0.0, 0.0, 0.0, std::sin(p.pose.theta / 2),
                          std::cos(p.pose.theta / 2)};
  w.f64Array(pose, 7);
  const double zeros[36] = {};
  w.f64Array(zeros, 36);  // pose covariance
  w.f64Array(zeros, 6);   // twist
  w.f64Array(zeros, 36);  // twist covariance
  return w.take();
}

std::string encodeStringCdr(std::string_view s) {
  CdrWriter w;
  w.string(s);
  return w.take();
}

std::string encodeTfCdr(const PoseSample& p, const std::string& parent, const std::string& child) {
  CdrWriter w;
  w.sequenceCount(1);
  cdrWriteHeader(w, p.stamp, parent);
  w.string(child);
  const double t[7] = {p.pose.x, p.pose.y, 0.0, 0.0, 0.0, std::sin(p.pose.theta / 2),
                       std::cos(p.pose.theta / 2)};
  w.f64Array(t, 7);
  return w.take();
}

#define LIDARMAP_MSG_SEPARATOR \
  "\n================================================================================\n"

namespace {
#define HEADER_DEFS                                                  \
  "MSG: std_msgs/Header\n"                                           \
  "builtin_interfaces/Time stamp\n"                                  \
  "string frame_id\n" LIDARMAP_MSG_SEPARATOR                          \
  "MSG: builtin_interfaces/Time\n"                                   \
  "int32 sec\n"                                                      \
  "uint32 nanosec\n"
}  // namespace

const char* const kLaserScanRos2Msg =
    "std_msgs/Header header\n"
    "float32 angle_min\n"
    "float32 angle_max\n"
    "float32 angle_increment\n"
    "float32 time_increment\n"
    "float32 scan_time\n"
    "float32 range_min\n"
    "float32 range_max\n"
    "float32[] ranges\n"
    "float32[] intensities\n" LIDARMAP_MSG_SEPARATOR HEADER_DEFS;

const char* const kOdometryRos2Msg =
    "std_msgs/Header header\n"
    "string child_frame_id\n"
    "geometry_msgs/PoseWithCovariance pose\n"
    "geometry_msgs/TwistWithCovariance twist\n" LIDARMAP_MSG_SEPARATOR HEADER_DEFS
        LIDARMAP_MSG_SEPARATOR
    "MSG: geometry_msgs/PoseWithCovariance\n"
    "geometry_msgs/Pose pose\n"
    "float64[36] covariance\n" LIDARMAP_MSG_SEPARATOR
    "MSG: geometry_msgs/Pose\n"
    "geometry_msgs/Point position\n"
    "geometry_msgs/Quaternion orientation\n" LIDARMAP_MSG_SEPARATOR
    "MSG: geometry_msgs/Point\n"
    "float64 x\n"
    "float64 y\n"
    "float64 z\n" LIDARMAP_MSG_SEPARATOR
    "MSG: geometry_msgs/Quaternion\n"
    "float64 x 0\n"
    "float64 y 0\n"
    "float64 z 0\n"
    "float64 w 1\n" LIDARMAP_MSG_SEPARATOR
    "MSG: geometry_msgs/TwistWithCovariance\n"
    "geometry_msgs/Twist twist\n"
    "float64[36] covariance\n" LIDARMAP_MSG_SEPARATOR
    "MSG: geometry_msgs/Twist\n"
    "geometry_msgs/Vector3 linear\n"
    "geometry_msgs/Vector3 angular\n" LIDARMAP_MSG_SEPARATOR
    "MSG: geometry_msgs/Vector3\n"
    "float64 x\n"
    "float64 y\n"
    "float64 z\n";

const char* const kStringRos2Msg = "string data\n";

#undef HEADER_DEFS
#undef LIDARMAP_MSG_SEPARATOR

}  // namespace lidarmap::io
