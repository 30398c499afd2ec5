#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "io/carmen_log_reader.h"
#include "io/recording_io.h"
#include "io/ros_bag_reader.h"
#include "io/ros_bag_writer.h"
#include "sensor/lms100_client.h"
#include "sensor/lms100_emulator.h"
#include "testing/emulator_stream.h"
#include "testing/killed_recording.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace lidarmap::io {
namespace {

using std::chrono::milliseconds;

using testing::streamFromEmulator;

bool haveRosbagPython() { return std::system("/usr/bin/python3 -c 'import rosbag' >/dev/null 2>&1") == 0; }

TEST(RosBag, RecordFromEmulatorRoundTripsByteExact) {
  testing::TempDir dir;
  const auto scans = streamFromEmulator(200);
  ASSERT_EQ(scans.size(), 200u);
  const std::string path = dir.file("run.bag");
  {
    auto w = RosBagWriter::open(path);
    ASSERT_TRUE(w.ok()) << w.error();
    for (const auto& s : scans) {
      RecordedScan r;
      r.scan = s.scan;
      r.host_stamp = s.host_receive;
      r.raw_telegram = s.raw;
      ASSERT_TRUE(w.value()->write(r));
    }
    EXPECT_TRUE(std::filesystem::exists(path + ".active"));
    ASSERT_TRUE(w.value()->close());
    EXPECT_EQ(w.value()->stats().scans_written, 200u);
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".active"));
  auto rec = readRosBag(path);
  ASSERT_TRUE(rec.ok()) << rec.error();
  EXPECT_FALSE(rec->truncated);
  ASSERT_EQ(rec->scans.size(), 200u);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const auto& a = scans[i].scan;
    const auto& b = rec->scans[i].scan;
    ASSERT_EQ(rec->scans[i].raw_telegram, scans[i].raw) << i;  // byte for byte
    ASSERT_EQ(b.ranges, a.ranges);
    EXPECT_EQ(b.scan_counter, a.scan_counter);
    EXPECT_NEAR(b.stamp, a.stamp, 1e-6);  // device clock in host time
    EXPECT_NEAR(rec->scans[i].host_stamp, scans[i].host_receive, 1e-6);  // arrival
    EXPECT_FLOAT_EQ(b.angle_min, a.angle_min);
    EXPECT_FLOAT_EQ(b.angle_increment, a.angle_increment);
  }
}

TEST(RosBag, OurBagsOpenInRosbagPython) {
  if (!haveRosbagPython()) GTEST_SKIP() << "python3-rosbag not installed";
  testing::TempDir dir;
  auto carmen = readCarmenLog(testing::sharedPath("data/mit-csail/mit-csail.clf"));
  ASSERT_TRUE(carmen.ok()) << carmen.error();
  ASSERT_TRUE(writeRosBag(*carmen, dir.file("mit.bag")));
  const std::string cmd = "/usr/bin/python3 -c \"import rosbag; b=rosbag.Bag('" + dir.file("mit.bag") +
                          "'); print(b.get_message_count('/scan'), b.get_message_count('/odom'))\" > " +
                          dir.file("out.txt");
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(testing::readFile(dir.file("out.txt")), "1988 1988\n");
}

TEST(RosBag, CarmenToBagKeepsScansAndOdometry) {
  testing::TempDir dir;
  auto carmen = readCarmenLog(testing::sharedPath("data/mit-csail/mit-csail.clf"));
  ASSERT_TRUE(carmen.ok()) << carmen.error();
  ASSERT_TRUE(writeRosBag(*carmen, dir.file("mit.bag")));
  auto bag = openRecording(dir.file("mit.bag"));
  ASSERT_TRUE(bag.ok()) << bag.error();
  ASSERT_EQ(bag->scans.size(), carmen->scans.size());
  for (std::size_t i = 0; i < bag->scans.size(); ++i) {
    const auto& a = carmen->scans[i];
    const auto& b = bag->scans[i];
    ASSERT_EQ(b.scan.ranges, a.scan.ranges) << i;
    EXPECT_NEAR(b.scan.stamp, a.scan.stamp, 2e-6);
    ASSERT_TRUE(a.odometry && b.odometry);
    EXPECT_NEAR(b.odometry->x, a.odometry->x, 1e-9);
    EXPECT_NEAR(b.odometry->y, a.odometry->y, 1e-9);
    EXPECT_NEAR(std::remainder(b.odometry->theta - a.odometry->theta, 2 * M_PI), 0.0, 1e-9);
  }
}

TEST(RosBag, RealLms1xxBagOpensWithRightCountsAndGeometry) {
  const std::string path = testing::sharedPath("data/bags/rms_1xxx_lms_1xx_movement_off.bag");
  auto topics = listBagTopics(path);
  ASSERT_TRUE(topics.ok()) << topics.error();
  bool found = false;
  for (const auto& t : *topics) {
    if (t.topic == "/sick_lms_1xx/scan") {
      found = true;
      EXPECT_EQ(t.type, "sensor_msgs/LaserScan");
      EXPECT_EQ(t.messages, 89u);
    }
  }
  EXPECT_TRUE(found);
  auto rec = openRecording(path);
  ASSERT_TRUE(rec.ok()) << rec.error();
  EXPECT_EQ(rec->scan_topic, "/sick_lms_1xx/scan");
  ASSERT_EQ(rec->scans.size(), 89u);
  const LaserScan& s = rec->scans[0].scan;
  EXPECT_EQ(s.size(), 541u);
  EXPECT_EQ(s.intensities.size(), 541u);
  EXPECT_NEAR(s.angle_min, -2.3561945, 1e-6);
  EXPECT_NEAR(s.angle_increment, 0.0087266, 1e-6);
  EXPECT_NEAR(s.scan_time, 0.02, 1e-6);
  EXPECT_EQ(s.scan_counter, 50120u);  // header.seq of the first message
  EXPECT_NEAR(rec->duration(), 1.764, 0.01);
  // Other topics are reported, not silently dropped.
  bool cloud_reported = false;
  for (const auto& i : rec->issues) cloud_reported |= i.message.find("/cloud (sensor_msgs/PointCloud2): 89") != std::string::npos;
  EXPECT_TRUE(cloud_reported);
}

TEST(RosBag, BagCutInHalfKeepsWhatWasReadable) {
  testing::TempDir dir;
  const std::string src = testing::sharedPath("data/bags/rms_1xxx_lms_1xx_movement_off.bag");
  const std::string bytes = testing::readFile(src);
  {
    std::ofstream out(dir.file("half.bag"), std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  auto rec = openRecording(dir.file("half.bag"));
  ASSERT_TRUE(rec.ok()) << rec.error();
  EXPECT_TRUE(rec->truncated);
  EXPECT_GT(rec->scans.size(), 10u);
  EXPECT_LT(rec->scans.size(), 89u);
  ASSERT_FALSE(rec->issues.empty());
  bool said = false;
  for (const auto& i : rec->issues) said |= i.message.find("cut short") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(RosBag, BadFilesGiveClearErrors) {
  testing::TempDir dir;
  auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream(dir.file(name), std::ios::binary) << content;
    return dir.file(name);
  };
  auto empty = readRosBag(write("empty.bag", ""));
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.error().find("is empty"), std::string::npos);
  auto garbage = readRosBag(write("garbage.bag", std::string(5000, '\x7f')));
  ASSERT_FALSE(garbage.ok());
  EXPECT_NE(garbage.error().find("not a ROS 1 bag"), std::string::npos);
  auto v12 = openRecording(write("old.bag", "#ROSBAG V1.2\nxxxx"));
  ASSERT_FALSE(v12.ok());
  EXPECT_NE(v12.error().find("another version"), std::string::npos);
  auto header_only = readRosBag(write("header.bag", "#ROSBAG V2.0\n"));
  ASSERT_FALSE(header_only.ok());
  EXPECT_NE(header_only.error().find("no sensor_msgs/LaserScan"), std::string::npos);
  auto missing = openRecording(dir.file("does-not-exist.bag"));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("cannot open"), std::string::npos);
  auto topic = readRosBag(testing::sharedPath("data/bags/rms_1xxx_lms_1xx_movement_off.bag"), {"/nope", {}});
  ASSERT_FALSE(topic.ok());
  EXPECT_NE(topic.error().find("/sick_lms_1xx/scan"), std::string::npos);  // lists the choices
}

TEST(RosBag, CompressedChunksFromRosbagPython) {
  if (!haveRosbagPython()) GTEST_SKIP() << "python3-rosbag not installed";
  testing::TempDir dir;
  for (const std::string comp : {"bz2", "lz4"}) {
    const std::string path = dir.file(comp + ".bag");
    const std::string script =
        "import rosbag, rospy\n"
        "from sensor_msgs.msg import LaserScan\n"
        "b = rosbag.Bag('" + path + "', 'w', compression='" + comp + "')\n"
        "for i in range(300):\n"
        "    m = LaserScan(); m.header.seq = i; m.header.stamp = rospy.Time(100 + i * 0.02)\n"
        "    m.angle_min = -1.0; m.angle_increment = 0.01; m.range_min = 0.1; m.range_max = 30.0\n"
        "    m.ranges = [1.0 + 0.001 * i + 0.0001 * k for k in range(201)]\n"
        "    b.write('/laser', m, m.header.stamp)\n"
        "b.close()\n";
    std::ofstream(dir.file("make.py")) << script;
    ASSERT_EQ(std::system(("/usr/bin/python3 " + dir.file("make.py")).c_str()), 0);
    auto rec = readRosBag(path);
    ASSERT_TRUE(rec.ok()) << comp << ": " << rec.error();
    ASSERT_EQ(rec->scans.size(), 300u) << comp;
    EXPECT_EQ(rec->scans[299].scan.scan_counter, 299u);
    EXPECT_NEAR(rec->scans[7].scan.ranges[5], 1.0 + 0.007 + 0.0005, 1e-6);
    EXPECT_EQ(rec->skipped, 0u) << comp;
  }
}

TEST(RosBag, RecordingKilledWithSigkillOpensWithAllButItsLastSecond) {
  testing::TempDir dir;
  const std::string path = dir.file("killed.bag");
  const auto scans = streamFromEmulator(50);
  ASSERT_EQ(scans.size(), 50u);
  const long last = testing::recordUntilKilled(path, scans);
  ASSERT_GE(last, 400);
  ASSERT_FALSE(std::filesystem::exists(path));  // never renamed: it was killed
  auto rec = openRecording(path + ".active");
  ASSERT_TRUE(rec.ok()) << rec.error();
  ASSERT_FALSE(rec->scans.empty());
  // All but the last second (200 scans at 5 ms) are there, in order, with their telegrams.
  EXPECT_GE(rec->scans.size(), 400u - 200u);
  EXPECT_LE(rec->scans.size(), static_cast<std::size_t>(last) + 1);
  for (std::size_t i = 0; i < rec->scans.size(); ++i) {
    ASSERT_EQ(rec->scans[i].scan.scan_counter, i);
    // The last scan may have lost its telegram with the chunk that was being written.
    if (i + 1 == rec->scans.size() && rec->scans[i].raw_telegram.empty()) continue;
    ASSERT_EQ(rec->scans[i].raw_telegram, scans[i % scans.size()].raw) << i << " of " << rec->scans.size();
  }
  EXPECT_GE(rec->scans.back().scan.stamp, 1000.0 + last * 0.005 - 1.0);
}

}  // namespace
}  // namespace lidarmap::io
