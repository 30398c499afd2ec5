#include "io/carmen_log_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <system_error>
#include <vector>

namespace lidarmap::io {
namespace {

// FLASER carries no maximum range. SICK LMS2xx logs write 81.91 m (8191 cm, the 13-bit maximum)
// for "no return"; the real readings of such a laser stay far below 80 m (the MIT CSAIL log's
// largest is 42.40 m), so anything from 80 m up is taken as no return.
constexpr double kFlaserNoReturn = 80.0;  // m
// CARMEN logs carry no minimum range. A small positive value keeps 0 ("no return") invalid
// under LaserScan::valid() while accepting every real reading (the MIT log's smallest: 0.27 m).
constexpr float kCarmenRangeMin = 0.01f;  // m
// A bound on declared counts, so that a corrupt count cannot ask for gigabytes.
constexpr long kMaxReadings = 100000;

// The laser message types scans may come from, in order of preference.
enum class LaserType { kRobotLaser1, kFlaser, kRawLaser1, kRawLaser2, kRawLaser3, kRawLaser4 };
constexpr std::array<const char*, 6> kLaserNames = {"ROBOTLASER1", "FLASER",    "RAWLASER1",
                                                    "RAWLASER2",   "RAWLASER3", "RAWLASER4"};
constexpr const char* kLaserList = "FLASER/ROBOTLASER1/RAWLASER1-4";

std::optional<LaserType> laserTypeOf(std::string_view type) {
  for (std::size_t k = 0; k < kLaserNames.size(); ++k) {
    if (type == kLaserNames[k]) return static_cast<LaserType>(k);
  }
  return std::nullopt;
}

// Message types CARMEN's logger writes that this reader does not use (reported as "not read"
// rather than "unknown").
bool isKnownUnreadType(std::string_view type) {
  static constexpr const char* kKnown[] = {
      "PARAM",        "SYNC",     "ROBOTLASER0",  "ROBOTLASER2", "RLASER",          "LASER3",
      "LASER4",       "LASER1",   "LASER2",       "TRUEPOS",     "REMISSIONFLASER", "GPSNMEA",
      "SONAR",        "BUMPER",   "IMU",          "VERSION",     "NMEAGGA",         "NMEARMC",
      "BASEVELOCITY", "ARMSTATE", "POSITIONLASER"};
  for (const char* k : kKnown) {
    if (type == k) return true;
  }
  return false;
}

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// True when the line holds bytes no text log has: NUL or other control characters.
bool looksBinary(std::string_view line) {
  for (char ch : line) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 && !isBlank(ch)) return true;
    if (c == 0x7F) return true;
  }
  return false;
}

// A message type is an identifier: a letter, then letters, digits or '_'.
bool isIdentifier(std::string_view t) {
  if (t.empty() || t.size() > 64) return false;
  auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
  if (!alpha(t[0])) return false;
  for (char c : t) {
    if (!alpha(c) && !(c >= '0' && c <= '9') && c != '_') return false;
  }
  return true;
}

std::string_view firstToken(std::string_view line) {
  std::size_t b = 0;
  while (b < line.size() && isBlank(line[b])) ++b;
  std::size_t e = b;
  while (e < line.size() && !isBlank(line[e])) ++e;
  return line.substr(b, e - b);
}

void splitTokens(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && isBlank(line[i])) ++i;
    const std::size_t b = i;
    while (i < n && !isBlank(line[i])) ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
}

// A short printable excerpt for messages.
std::string excerpt(std::string_view t, std::size_t max_chars = 32) {
  std::string s;
  for (std::size_t i = 0; i < t.size() && i < max_chars; ++i) {
    const auto c = static_cast<unsigned char>(t[i]);
    s += (c >= 0x20 && c < 0x7F) ? static_cast<char>(c) : '?';
  }
  if (t.size() > max_chars) s += "...";
  return s;
}

// Numbers are parsed with from_chars: correctly rounded like strtod, but independent of the C
// locale (a Qt application sets it from the environment, and strtod would then stop at the '.'
// of "1.40" under a locale with a decimal comma).
bool parseDouble(std::string_view t, double& v) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && p == e;
}

bool parseLong(std::string_view t, long& v) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && p == e;
}

// The tokens of one message with typed, checked access. Errors are messages without the line.
class Fields {
 public:
  explicit Fields(const std::vector<std::string_view>& tokens) : t_(tokens) {}

  std::size_t size() const { return t_.size(); }
  std::string_view type() const { return t_[0]; }

  // A finite number in field i (0 = the message type).
  bool number(std::size_t i, double& v) {
    if (!parseDouble(t_[i], v) || !std::isfinite(v)) return fail(i);
    return true;
  }
  bool count(std::size_t i, long& v) {
    if (!parseLong(t_[i], v) || v < 0 || v > kMaxReadings) {
      error_ = "bad count '" + excerpt(t_[i]) + "' in " + std::string(type()) + " field " +
               std::to_string(i);
      return false;
    }
    return true;
  }
  // A range reading: no return (0) when not finite, negative or at/above no_return.
  bool range(std::size_t i, double no_return, float& r) {
    double v = 0.0;
    if (!parseDouble(t_[i], v)) return fail(i);
    r = (std::isfinite(v) && v > 0.0 && v < no_return) ? static_cast<float>(v) : 0.0f;
    return true;
  }
  bool pose(std::size_t i, Pose2D& p) {
    return number(i, p.x) && number(i + 1, p.y) && number(i + 2, p.theta);
  }
  const std::string& error() const { return error_; }
  void setError(std::string e) { error_ = std::move(e); }

 private:
  bool fail(std::size_t i) {
    error_ = "bad number '" + excerpt(t_[i]) + "' in " + std::string(type()) + " field " +
             std::to_string(i);
    return false;
  }
  const std::vector<std::string_view>& t_;
  std::string error_;
};

// FLASER num_readings [range_readings] x y theta odom_x odom_y odom_theta ipc_timestamp
// ipc_hostname logger_timestamp
bool parseFlaser(Fields& f, RecordedScan& out) {
  constexpr std::size_t kTail = 9;  // two poses, timestamp, hostname, logger timestamp
  long n = 0;
  if (f.size() < 2 || !f.count(1, n)) {
    if (f.size() < 2) f.setError("FLASER without a reading count");
    return false;
  }
  const std::size_t declared = static_cast<std::size_t>(n);
  const std::size_t after_count = f.size() - 2;
  if (after_count != declared + kTail) {
    if (after_count < kTail) {
      f.setError("FLASER declares " + std::to_string(declared) + " readings, the line has only " +
                 std::to_string(after_count) + " fields after the count");
    } else {
      f.setError("FLASER declares " + std::to_string(declared) + " readings, " +
                 std::to_string(after_count - kTail) + " present");
    }
    return false;
  }
  LaserScan& s = out.scan;
  s.ranges.resize(declared);
  for (std::size_t i = 0; i < declared; ++i) {
    if (!f.range(2 + i, kFlaserNoReturn, s.ranges[i])) return false;
  }
  const std::size_t p = 2 + declared;
  Pose2D laser, odom;
  double stamp = 0.0, logger_stamp = 0.0;
  if (!f.pose(p, laser) || !f.pose(p + 3, odom) || !f.number(p + 6, stamp) ||
      !f.number(p + 8, logger_stamp)) {
    return false;
  }
  s.stamp = stamp;
  s.angle_min = static_cast<float>(-M_PI / 2.0);
  s.angle_increment =
      declared > 1 ? static_cast<float>(M_PI / static_cast<double>(declared - 1)) : 0.0f;
  s.range_min = kCarmenRangeMin;
  s.range_max = static_cast<float>(kFlaserNoReturn);
  out.odometry = odom;
  return true;
}

// ROBOTLASER1 / RAWLASERn: laser_type start_angle field_of_view angular_resolution maximum_range
// accuracy remission_mode num_readings [range_readings] num_remissions [remission values], then
// for ROBOTLASER1 laser_pose robot_pose laser_tv laser_rv forward_safety_dist side_safety_dist
// turn_axis, then ipc_timestamp ipc_hostname logger_timestamp.
bool parseGeometryLaser(Fields& f, bool with_poses, RecordedScan& out) {
  const std::string type(f.type());
  const std::size_t tail = with_poses ? 14 : 3;
  long n = 0, m = 0;
  if (f.size() < 10) {
    f.setError(type + " has only " + std::to_string(f.size() - 1) + " fields");
    return false;
  }
  if (!f.count(8, n)) return false;
  const std::size_t declared = static_cast<std::size_t>(n);
  const std::size_t m_at = 9 + declared;
  if (f.size() <= m_at) {
    f.setError(type + " declares " + std::to_string(declared) + " readings, " +
               std::to_string(f.size() - 9) + " fields follow");
    return false;
  }
  if (!f.count(m_at, m)) return false;
  const std::size_t remissions = static_cast<std::size_t>(m);
  const std::size_t expected = m_at + 1 + remissions + tail;
  if (f.size() != expected) {
    f.setError(type + " declares " + std::to_string(declared) + " readings and " +
               std::to_string(remissions) + " remissions: " + std::to_string(expected - 1) +
               " fields expected, " + std::to_string(f.size() - 1) + " present");
    return false;
  }
  double start = 0.0, fov = 0.0, resolution = 0.0, max_range = 0.0, unused = 0.0;
  if (!f.number(1, unused) || !f.number(2, start) || !f.number(3, fov) ||
      !f.number(4, resolution) || !f.number(5, max_range) || !f.number(6, unused) ||
      !f.number(7, unused)) {
    return false;
  }
  if (!(max_range > 0.0)) max_range = kFlaserNoReturn;
  if (!(resolution > 0.0) && declared > 1) resolution = fov / static_cast<double>(declared - 1);

  LaserScan& s = out.scan;
  s.ranges.resize(declared);
  for (std::size_t i = 0; i < declared; ++i) {
    if (!f.range(9 + i, max_range, s.ranges[i])) return false;
  }
  if (remissions == declared && declared > 0) {
    s.intensities.resize(declared);
    for (std::size_t i = 0; i < declared; ++i) {
      double v = 0.0;
      if (!f.number(m_at + 1 + i, v)) return false;
      s.intensities[i] = static_cast<float>(v);
    }
  }
  std::size_t p = m_at + 1 + remissions;
  if (with_poses) {
    Pose2D laser, robot;
    double v = 0.0;
    if (!f.pose(p, laser) || !f.pose(p + 3, robot)) return false;
    for (std::size_t k = p + 6; k < p + 11; ++k) {
      if (!f.number(k, v)) return false;
    }
    out.odometry = robot;
    p += 11;
  }
  double stamp = 0.0, logger_stamp = 0.0;
  if (!f.number(p, stamp) || !f.number(p + 2, logger_stamp)) return false;
  s.stamp = stamp;
  s.angle_min = static_cast<float>(start);
  s.angle_increment = static_cast<float>(resolution);
  s.range_min = kCarmenRangeMin;
  s.range_max = static_cast<float>(max_range);
  return true;
}

// ODOM x y theta tv rv accel timestamp hostname logger_timestamp
bool parseOdom(Fields& f, PoseSample& out) {
  if (f.size() != 10) {
    f.setError("ODOM has " + std::to_string(f.size() - 1) + " fields, 9 expected");
    return false;
  }
  double v = 0.0;
  for (std::size_t k = 4; k <= 6; ++k) {
    if (!f.number(k, v)) return false;
  }
  return f.pose(1, out.pose) && f.number(7, out.stamp) && f.number(9, v);
}

// One line of the log.
struct Line {
  std::string_view text;
  uint64_t number = 0;        // 1-based
  bool unterminated = false;  // the last line, without a newline
};

// Calls visit(Line) for each line of text.
template <typename Visit>
void forEachLine(std::string_view text, Visit&& visit) {
  uint64_t number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const void* nl = std::memchr(text.data() + pos, '\n', text.size() - pos);
    const std::size_t end =
        nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - text.data()) : text.size();
    visit(Line{text.substr(pos, end - pos), ++number, nl == nullptr});
    pos = end + 1;
  }
}

// What the first pass learns about one message type.
struct TypeCount {
  uint64_t lines = 0;
  uint64_t first_line = 0;
};

std::string plural(uint64_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// Adds one issue standing for `count` skipped lines.
void addGroupIssue(Recording& r, uint64_t where, uint64_t count, std::string message) {
  addIssue(r, where, std::move(message));
  r.skipped += count - 1;
}

}  // namespace

Result<Recording> parseCarmenLog(std::string_view text, const std::string& path) {
  const std::string quoted = "'" + path + "'";
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // BOM

  // Pass 1: count the lines of each message type, to choose the laser and to report the types
  // that are not read once each, ahead of the per-line issues.
  std::map<std::string, TypeCount, std::less<>> types;
  uint64_t content_lines = 0, comment_lines = 0, binary_lines = 0, garbage_lines = 0;
  forEachLine(text, [&](const Line& line) {
    const std::string_view type = firstToken(line.text);
    if (type.empty()) return;
    ++content_lines;
    if (type[0] == '#') {
      ++comment_lines;
    } else if (looksBinary(line.text)) {
      ++binary_lines;
    } else if (!isIdentifier(type)) {
      ++garbage_lines;
    } else {
      auto it = types.find(type);
      if (it == types.end()) it = types.emplace(std::string(type), TypeCount{0, line.number}).first;
      ++it->second.lines;
    }
  });
  if (content_lines == 0) return Result<Recording>::failure("empty file: " + quoted);

  std::optional<LaserType> laser;
  for (std::size_t k = 0; k < kLaserNames.size() && !laser; ++k) {
    if (types.count(kLaserNames[k]) > 0) laser = static_cast<LaserType>(k);
  }

  Recording rec;
  rec.format = "carmen";
  rec.path = path;
  if (laser) rec.scan_topic = kLaserNames[static_cast<std::size_t>(*laser)];

  // Types that are not read: one issue each, ordered by first appearance.
  std::vector<std::pair<const std::string*, const TypeCount*>> unread;
  for (const auto& [name, count] : types) {
    if (name == "ODOM" || (laser && name == rec.scan_topic)) continue;
    unread.emplace_back(&name, &count);
  }
  std::sort(unread.begin(), unread.end(), [](const auto& a, const auto& b) {
    return a.second->first_line < b.second->first_line;
  });
  for (const auto& [name, count] : unread) {
    const std::string lines = "(" + plural(count->lines, "line") + ", first at line " +
                              std::to_string(count->first_line) + ")";
    std::string message;
    if (laserTypeOf(*name)) {
      message = "laser message type '" + *name + "' " + lines + " not read: scans come from " +
                rec.scan_topic;
    } else if (isKnownUnreadType(*name)) {
      message = "message type '" + *name + "' " + lines + " not read";
    } else {
      message = "unknown message type '" + *name + "' " + lines + " skipped";
    }
    addGroupIssue(rec, count->first_line, count->lines, std::move(message));
  }

  // Pass 2: parse the chosen laser's lines and the ODOM lines, in file order.
  uint64_t bad_laser_lines = 0;
  std::string first_laser_problem;
  std::vector<std::string_view> tokens;
  tokens.reserve(512);
  forEachLine(text, [&](const Line& line) {
    const std::string_view type = firstToken(line.text);
    if (type.empty() || type[0] == '#') return;
    auto where = [&line] { return "line " + std::to_string(line.number) + ": "; };
    if (looksBinary(line.text)) {
      addIssue(rec, line.number, where() + "binary data, not a CARMEN message");
      return;
    }
    if (!isIdentifier(type)) {
      addIssue(rec, line.number, where() + "not a CARMEN message: '" + excerpt(line.text) + "'");
      return;
    }
    const std::optional<LaserType> lt = laserTypeOf(type);
    const bool is_laser = lt && lt == laser;
    const bool is_odom = type == "ODOM";
    if (!is_laser && !is_odom) return;  // reported once per type above

    splitTokens(line.text, tokens);
    Fields fields(tokens);
    bool ok = false;
    if (is_laser) {
      RecordedScan scan;
      if (*lt == LaserType::kFlaser) {
        ok = parseFlaser(fields, scan);
      } else {
        ok = parseGeometryLaser(fields, *lt == LaserType::kRobotLaser1, scan);
      }
      if (ok) {
        scan.scan.scan_counter = static_cast<uint32_t>(rec.scans.size());
        rec.scans.push_back(std::move(scan));
      }
    } else {
      PoseSample odom;
      ok = parseOdom(fields, odom);
      if (ok) rec.odometry.push_back(odom);
    }
    if (ok) return;
    std::string message = where() + fields.error();
    if (line.unterminated) {
      rec.truncated = true;
      message += " (the file ends in the middle of this line)";
    }
    if (is_laser && bad_laser_lines++ == 0) first_laser_problem = message;
    addIssue(rec, line.number, std::move(message));
  });

  if (rec.scans.empty()) {
    if (bad_laser_lines == 0 && binary_lines > 0) {
      return Result<Recording>::failure(
          quoted + " is not a CARMEN log: " + plural(binary_lines, "line") + " of binary data");
    }
    std::string message = std::string("no laser lines (") + kLaserList + ") in " + quoted;
    if (bad_laser_lines > 0) {
      message += ": " +
                 (bad_laser_lines == 1 ? std::string("the only ")
                                       : "all " + std::to_string(bad_laser_lines) + " ") +
                 rec.scan_topic + (bad_laser_lines == 1 ? " line is" : " lines are") +
                 " malformed (first: " + first_laser_problem + ")";
    } else if (types.empty()) {
      if (garbage_lines > 0) {
        message += ": no CARMEN messages in it (" + plural(garbage_lines, "unreadable line") + ")";
      } else {
        message += ": it holds only comments";
      }
    } else {
      std::string found;
      for (const auto& [name, count] : unread) {
        found += (found.empty() ? "" : ", ") + *name + " (" + std::to_string(count->lines) + ")";
      }
      if (!rec.odometry.empty()) {
        found = "ODOM (" + std::to_string(rec.odometry.size()) + ")" +
                (found.empty() ? "" : ", " + found);
      }
      message += ": found only " + found;
    }
    return Result<Recording>::failure(std::move(message));
  }
  return rec;
}

Result<Recording> readCarmenLog(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    return Result<Recording>::failure("cannot open '" + path + "': " + std::strerror(errno));
  }
  std::string bytes;
  struct stat st {};
  if (::fstat(::fileno(f), &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      std::fclose(f);
      return Result<Recording>::failure("cannot read '" + path + "': it is a directory");
    }
    if (S_ISREG(st.st_mode) && st.st_size > 0) bytes.reserve(static_cast<std::size_t>(st.st_size));
  }
  char buffer[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, f)) > 0) bytes.append(buffer, got);
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed)
    return Result<Recording>::failure("cannot read '" + path + "': " + std::strerror(err));
  return parseCarmenLog(bytes, path);
}

}  // namespace lidarmap::io
