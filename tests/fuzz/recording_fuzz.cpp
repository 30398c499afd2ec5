// libFuzzer target: the recording readers on arbitrary bytes — the ROS bag record walker and the
// CARMEN log parser. A reader may refuse an input, never crash, hang or grow without bound.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/carmen_log_reader.h"
#include "io/ros_bag_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  // As a bag: with the magic prepended, so the walker sees records, and as it is.
  auto a = lidarmap::io::parseRosBag("#ROSBAG V2.0\n" + bytes, "fuzz.bag");
  auto b = lidarmap::io::parseRosBag(bytes, "fuzz.bag");
  auto c = lidarmap::io::parseCarmenLog(bytes, "fuzz.clf");
  if (a) (void)a->duration();
  if (c) (void)c->duration();
  (void)b;
  return 0;
}
