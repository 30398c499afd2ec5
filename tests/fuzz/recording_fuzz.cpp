// libFuzzer target: the recording readers on arbitrary bytes — the ROS 1 bag record walker, the
// MCAP reader (summary, chunk and message indexes, the linear walk, zstd/lz4 chunks), the CDR
// message decoders and the CARMEN log parser. A reader may refuse an input, never crash, hang or
// grow without bound; scans of what opened are decoded too (first, middle, last), as a replay
// would.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/carmen_log_reader.h"
#include "io/mcap_reader.h"
#include "io/ros_bag_reader.h"
#include "io/ros_messages.h"

namespace {

void touch(const lidarmap::Result<lidarmap::io::Recording>& r) {
  if (!r) return;
  (void)r->duration();
  const auto& scans = r->scans;
  if (scans.empty()) return;
  (void)scans[scans.size() / 2];
  (void)scans[scans.size() - 1];
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lidarmap::io;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  // As a bag: with the magic prepended, so the walker sees records, and as it is.
  touch(parseRosBag("#ROSBAG V2.0\n" + bytes, "fuzz.bag"));
  touch(parseRosBag(bytes, "fuzz.bag"));
  // As MCAP: as it is (seeds are whole files), and as records after a magic and a ros2 header.
  touch(parseMcap(bytes, "fuzz.mcap"));
  static const std::string mcap_head("\x89MCAP0\r\n\x01\x0c\0\0\0\0\0\0\0\x04\0\0\0ros2\0\0\0\0", 29);
  touch(parseMcap(mcap_head + bytes, "fuzz.mcap"));
  // The CDR decoders alone.
  lidarmap::LaserScan scan;
  (void)decodeLaserScan(MessageDialect::kCdr, bytes, scan);
  PoseSample pose;
  (void)decodeOdometry(MessageDialect::kCdr, bytes, pose);
  std::vector<PoseSample> poses;
  (void)decodeTfBasePoses(bytes, "odom", poses);
  std::string s;
  (void)decodeString(MessageDialect::kCdr, bytes, s);
  touch(parseCarmenLog(bytes, "fuzz.clf"));
  return 0;
}
