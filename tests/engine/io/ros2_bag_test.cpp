// ROS 2 bags: MCAP and SQLite, written by us and read back; conversions between every format;
// a recording killed mid-way; bad input. (Files by Foxglove's own writer and our files read by
// Foxglove's libraries: tests/engine/io/mcap_interop_test.sh.)
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "io/carmen_log_reader.h"
#include "io/mcap_reader.h"
#include "io/mcap_writer.h"
#include "io/recording_io.h"
#include "io/recording_writer.h"
#include "io/ros2_sqlite.h"
#include "io/ros_messages.h"
#include "testing/emulator_stream.h"
#include "testing/killed_recording.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace lidarmap::io {
namespace {

using std::chrono::milliseconds;

std::string writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Ranges, stamps and odometry of two recordings agree scan for scan.
void expectSameScans(const Recording& a, const Recording& b, const std::string& what) {
  ASSERT_EQ(a.scans.size(), b.scans.size()) << what;
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    const RecordedScan x = a.scans[i], y = b.scans[i];
    ASSERT_EQ(x.scan.ranges, y.scan.ranges) << what << " scan " << i;
    ASSERT_EQ(x.scan.intensities, y.scan.intensities) << what << " scan " << i;
    ASSERT_NEAR(x.scan.stamp, y.scan.stamp, 2e-6) << what << " scan " << i;
    ASSERT_NEAR(x.scan.angle_min, y.scan.angle_min, 1e-6) << what;
    ASSERT_NEAR(x.scan.angle_increment, y.scan.angle_increment, 1e-7) << what;
    ASSERT_EQ(x.odometry.has_value(), y.odometry.has_value()) << what << " scan " << i;
    if (x.odometry) {
      ASSERT_NEAR(x.odometry->x, y.odometry->x, 1e-6) << what << " scan " << i;
      ASSERT_NEAR(x.odometry->y, y.odometry->y, 1e-6) << what << " scan " << i;
      ASSERT_NEAR(std::remainder(x.odometry->theta - y.odometry->theta, 2 * M_PI), 0.0, 1e-6) << what;
    }
    ASSERT_EQ(x.truth.has_value(), y.truth.has_value()) << what << " scan " << i;
  }
}

TEST(Ros2Bag, EmulatorToMcapRoundTripsTelegramsByteExact) {
  testing::TempDir dir;
  const auto scans = testing::streamFromEmulator(200);
  ASSERT_EQ(scans.size(), 200u);
  for (ChunkCompression c : {ChunkCompression::kZstd, ChunkCompression::kLz4Frame, ChunkCompression::kNone}) {
    const std::string path = dir.file(std::string("run-") + compressionName(c) + ".mcap");
    RecordingWriterOptions o;
    o.compression = c;
    auto w = RecordingWriter::open(path, o);
    ASSERT_TRUE(w.ok()) << w.error();
    EXPECT_EQ(w.value()->format(), RecordingFormat::kMcap);
    w.value()->writeDeviceConfig(scans.front().scan.stamp, "LMS100 test config");
    for (const auto& s : scans) {
      RecordedScan r;
      r.scan = s.scan;
      r.host_stamp = s.host_receive;
      r.raw_telegram = s.raw;
      ASSERT_TRUE(w.value()->write(r));
    }
    EXPECT_TRUE(std::filesystem::exists(path + ".active"));
    ASSERT_TRUE(w.value()->close());
    EXPECT_FALSE(std::filesystem::exists(path + ".active"));
    auto rec = openRecording(path);
    ASSERT_TRUE(rec.ok()) << rec.error();
    EXPECT_EQ(rec->format, "mcap");
    EXPECT_TRUE(rec->scans.streamed());
    EXPECT_FALSE(rec->truncated);
    EXPECT_EQ(rec->skipped, 0u);
    EXPECT_EQ(rec->device_config, "LMS100 test config");
    ASSERT_EQ(rec->scans.size(), 200u);
    for (std::size_t i = 0; i < scans.size(); ++i) {
      const RecordedScan b = rec->scans[i];
      ASSERT_EQ(b.raw_telegram, scans[i].raw) << i;  // byte for byte
      ASSERT_EQ(b.scan.ranges, scans[i].scan.ranges);
      ASSERT_EQ(b.scan.intensities, scans[i].scan.intensities);
      EXPECT_NEAR(b.scan.stamp, scans[i].scan.stamp, 1e-6);
      EXPECT_NEAR(b.host_stamp, scans[i].host_receive, 1e-6);
      EXPECT_FLOAT_EQ(b.scan.angle_min, scans[i].scan.angle_min);
      EXPECT_FLOAT_EQ(b.scan.angle_increment, scans[i].scan.angle_increment);
    }
    // Seeking is a lookup: the last scan, then the first, in any order.
    EXPECT_EQ(rec->scans[199].raw_telegram, scans[199].raw);
    EXPECT_EQ(rec->scans[0].raw_telegram, scans[0].raw);
  }
}

TEST(Ros2Bag, Ros1McapSqliteConversionsKeepRangesStampsAndOdometry) {
  testing::TempDir dir;
  auto carmen = readCarmenLog(testing::sharedPath("data/mit-csail/mit-csail.clf"));
  ASSERT_TRUE(carmen.ok()) << carmen.error();
  carmen->scans.truncate(600);
  ASSERT_TRUE(writeRosBag(*carmen, dir.file("a.bag")));
  auto ros1 = openRecording(dir.file("a.bag"));
  ASSERT_TRUE(ros1.ok()) << ros1.error();
  expectSameScans(*carmen, *ros1, "CARMEN -> ROS 1");
  ASSERT_TRUE(writeRecording(*ros1, dir.file("b.mcap")));
  auto mcap = openRecording(dir.file("b.mcap"));
  ASSERT_TRUE(mcap.ok()) << mcap.error();
  expectSameScans(*ros1, *mcap, "ROS 1 -> MCAP");
  ASSERT_TRUE(writeRecording(*mcap, dir.file("c.db3")));
  auto sqlite = openRecording(dir.file("c.db3"));
  ASSERT_TRUE(sqlite.ok()) << sqlite.error();
  EXPECT_EQ(sqlite->format, "sqlite3");
  expectSameScans(*mcap, *sqlite, "MCAP -> SQLite");
  ASSERT_TRUE(writeRecording(*sqlite, dir.file("d.bag")));
  auto back = openRecording(dir.file("d.bag"));
  ASSERT_TRUE(back.ok()) << back.error();
  expectSameScans(*carmen, *back, "CARMEN -> ROS 1 -> MCAP -> SQLite -> ROS 1");
  EXPECT_EQ(back->odometry.size(), carmen->scans.size());
}

TEST(Ros2Bag, SimulatedRecordingKeepsGroundTruthAndTelegramsThroughMcap) {
  testing::TempDir dir;
  const auto scans = testing::streamFromEmulator(60);
  ASSERT_EQ(scans.size(), 60u);
  Recording rec = testing::recordingOf(scans, false);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    rec.scans.mutableAt(i).odometry = Pose2D{0.1 * i, -0.02 * i, 0.01 * i};
    rec.scans.mutableAt(i).truth = Pose2D{0.1 * i, 0.0, 0.0};
  }
  ASSERT_TRUE(writeRecording(rec, dir.file("sim.mcap")));
  auto back = openRecording(dir.file("sim.mcap"));
  ASSERT_TRUE(back.ok()) << back.error();
  expectSameScans(rec, *back, "memory -> MCAP");
  for (std::size_t i = 0; i < scans.size(); ++i) ASSERT_EQ(back->scans[i].raw_telegram, scans[i].raw);
  EXPECT_EQ(back->ground_truth.size(), 60u);
}

TEST(Ros2Bag, McapKilledWithSigkillOpensWithAllButItsLastChunk) {
  testing::TempDir dir;
  const std::string path = dir.file("killed.mcap");
  const auto scans = testing::streamFromEmulator(50);
  ASSERT_EQ(scans.size(), 50u);
  const long last = testing::recordUntilKilled(path, scans);
  ASSERT_GE(last, 400);
  ASSERT_FALSE(std::filesystem::exists(path));  // never renamed: it was killed
  auto rec = openRecording(path + ".active");
  ASSERT_TRUE(rec.ok()) << rec.error();
  EXPECT_EQ(rec->format, "mcap");
  // A 64 KiB chunk holds ~7 scans with their telegrams: all but the last second are there, in
  // order, with their telegrams and odometry.
  EXPECT_GE(rec->scans.size(), 400u - 200u);
  EXPECT_LE(rec->scans.size(), static_cast<std::size_t>(last) + 1);
  for (std::size_t i = 0; i < rec->scans.size(); ++i) {
    const RecordedScan r = rec->scans[i];
    ASSERT_NEAR(r.scan.stamp, 1000.0 + i * 0.005, 1e-6) << i;
    ASSERT_EQ(r.raw_telegram, scans[i % scans.size()].raw) << i << " of " << rec->scans.size();
  }
  EXPECT_GE(rec->scans.back().scan.stamp, 1000.0 + last * 0.005 - 1.0);
}

TEST(Ros2Bag, SqliteKilledWithSigkillOpensWithItsCommittedScans) {
  testing::TempDir dir;
  const std::string path = dir.file("killed.db3");
  const auto scans = testing::streamFromEmulator(50);
  ASSERT_EQ(scans.size(), 50u);
  const long last = testing::recordUntilKilled(path, scans);
  ASSERT_GE(last, 400);
  ASSERT_FALSE(std::filesystem::exists(path));
  auto rec = openRecording(path + ".active");
  ASSERT_TRUE(rec.ok()) << rec.error();
  EXPECT_EQ(rec->format, "sqlite3");
  // Transactions of 64 messages (a scan is 3: scan, telegram, odometry): all but the last ~21.
  EXPECT_GE(rec->scans.size(), 400u - 200u);
  EXPECT_LE(rec->scans.size(), static_cast<std::size_t>(last) + 1);
  for (std::size_t i = 0; i < rec->scans.size(); ++i) {
    const RecordedScan r = rec->scans[i];
    ASSERT_NEAR(r.scan.stamp, 1000.0 + i * 0.005, 1e-6) << i;
    ASSERT_EQ(r.raw_telegram, scans[i % scans.size()].raw) << i;
    ASSERT_TRUE(r.odometry);
  }
}

// A small MCAP of ours, for damaging.
std::string smallMcap(const testing::TempDir& dir, ChunkCompression c = ChunkCompression::kZstd) {
  Recording rec = testing::recordingOf(testing::streamFromEmulator(20), false);
  for (std::size_t i = 0; i < rec.scans.size(); ++i) rec.scans.mutableAt(i).odometry = Pose2D{1, 2, 0.5};
  RecordingWriterOptions o;
  o.compression = c;
  o.chunk_bytes = 16 * 1024;
  EXPECT_TRUE(writeRecording(rec, dir.file("small.mcap"), o));
  return testing::readFile(dir.file("small.mcap"));
}

TEST(Ros2Bag, McapCutAnywhereOpensWhatIsWholeOrSaysWhy) {
  testing::TempDir dir;
  const std::string bytes = smallMcap(dir);
  auto whole = parseMcap(bytes, "whole.mcap");
  ASSERT_TRUE(whole.ok()) << whole.error();
  ASSERT_EQ(whole->scans.size(), 20u);
  std::size_t opened = 0;
  for (std::size_t n = 0; n < bytes.size(); n += 97) {
    auto r = parseMcap(bytes.substr(0, n), "cut.mcap");
    if (!r) {
      EXPECT_FALSE(r.error().empty());
      continue;
    }
    ++opened;
    EXPECT_LE(r->scans.size(), 20u);
    for (std::size_t i = 0; i < r->scans.size(); ++i) {
      const RecordedScan s = r->scans[i];
      ASSERT_EQ(s.raw_telegram, whole->scans[i].raw_telegram) << "cut at " << n;
    }
    if (r->scans.size() < 20) EXPECT_TRUE(r->truncated) << n;  // a cut in the summary loses nothing
  }
  EXPECT_GT(opened, 0u);
  auto half = parseMcap(bytes.substr(0, bytes.size() / 2), "half.mcap");
  ASSERT_TRUE(half.ok()) << half.error();
  bool said = false;
  for (const auto& i : half->issues) said |= contains(i.message, "cut short");
  EXPECT_TRUE(said);
}

TEST(Ros2Bag, BadMcapAndSqliteGiveClearErrors) {
  testing::TempDir dir;
  auto empty = openRecording(writeFile(dir.file("empty.mcap"), ""));
  ASSERT_FALSE(empty.ok());
  auto garbage = parseMcap(std::string("\x89MCAP0\r\n", 8) + std::string(3000, '\x7f'), "garbage.mcap");
  ASSERT_FALSE(garbage.ok());
  EXPECT_TRUE(contains(garbage.error(), "no MCAP header")) << garbage.error();
  auto version = parseMcap(std::string("\x89MCAP1\r\n", 8) + "xx", "v1.mcap");
  ASSERT_FALSE(version.ok());
  EXPECT_TRUE(contains(version.error(), "major version")) << version.error();

  // A compression we do not read: every chunk says so, and the error says why nothing opened.
  std::string bytes = smallMcap(dir);
  for (std::size_t p = 0; (p = bytes.find("zstd", p)) != std::string::npos; p += 4) bytes.replace(p, 4, "brot");
  auto unknown = parseMcap(bytes, "brotli.mcap");
  ASSERT_FALSE(unknown.ok());
  EXPECT_TRUE(contains(unknown.error(), "compression we do not read ('brot'")) << unknown.error();

  // Wrong schema: the /scan channel holds Odometry messages.
  {
    auto w = McapWriter::open(dir.file("schema.mcap"));
    ASSERT_TRUE(w.ok());
    const uint16_t s = w.value()->addSchema("sensor_msgs/msg/LaserScan", "ros2msg", kLaserScanRos2Msg);
    const uint16_t c = w.value()->addChannel("/scan", s, "cdr");
    for (int i = 0; i < 5; ++i) w.value()->write(c, 1000 + i, 1000 + i, encodeStringCdr("not a scan"));
    ASSERT_TRUE(w.value()->close());
    auto wrong = openRecording(dir.file("schema.mcap"));
    ASSERT_FALSE(wrong.ok());
    EXPECT_TRUE(contains(wrong.error(), "do not decode as sensor_msgs/LaserScan")) << wrong.error();
  }
  // Not our encoding (JSON): reported as a topic not used, so no LaserScan.
  {
    auto w = McapWriter::open(dir.file("json.mcap"));
    const uint16_t s = w.value()->addSchema("sensor_msgs/msg/LaserScan", "jsonschema", "{}");
    const uint16_t c = w.value()->addChannel("/scan", s, "json");
    w.value()->write(c, 1, 1, "{}");
    w.value()->close();
    auto json = openRecording(dir.file("json.mcap"));
    ASSERT_FALSE(json.ok());
    EXPECT_TRUE(contains(json.error(), "no sensor_msgs/LaserScan")) << json.error();
  }
  // SQLite that is not a rosbag2 database, and one that is cut short.
  {
    auto w = SqliteBagWriter::open(dir.file("x.db3"));
    ASSERT_TRUE(w.ok()) << w.error();
    w.value()->close();
    const std::string db = testing::readFile(dir.file("x.db3"));
    auto no_scans = openRecording(dir.file("x.db3"));
    ASSERT_FALSE(no_scans.ok());
    EXPECT_TRUE(contains(no_scans.error(), "no sensor_msgs/LaserScan")) << no_scans.error();
    auto cut = openRecording(writeFile(dir.file("cut.db3"), db.substr(0, db.size() / 2)));
    ASSERT_FALSE(cut.ok());
    EXPECT_FALSE(cut.error().empty());
    auto plain = openRecording(writeFile(dir.file("plain.db3"), std::string("SQLite format 3\0", 16) + std::string(4080, '\0')));
    ASSERT_FALSE(plain.ok());
    EXPECT_FALSE(plain.error().empty());
  }
}

TEST(Ros2Bag, BagFolderWithMetadataOpensItsStorageFile) {
  testing::TempDir dir;
  smallMcap(dir);
  std::filesystem::create_directory(dir.file("bag"));
  std::filesystem::rename(dir.file("small.mcap"), dir.file("bag/bag_0.mcap"));
  std::ofstream(dir.file("bag/metadata.yaml")) << "rosbag2_bagfile_information:\n  version: 5\n"
                                                  "  storage_identifier: mcap\n"
                                                  "  relative_file_paths:\n    - bag_0.mcap\n";
  auto rec = openRecording(dir.file("bag"));
  ASSERT_TRUE(rec.ok()) << rec.error();
  EXPECT_EQ(rec->scans.size(), 20u);
  auto meta = openRecording(dir.file("bag/metadata.yaml"));
  ASSERT_TRUE(meta.ok()) << meta.error();
  EXPECT_EQ(meta->scans.size(), 20u);
}

TEST(Ros2Bag, OdometryFromTfWhereThereIsNoOdomTopic) {
  testing::TempDir dir;
  auto w = McapWriter::open(dir.file("tf.mcap"));
  ASSERT_TRUE(w.ok());
  const uint16_t ss = w.value()->addSchema("sensor_msgs/msg/LaserScan", "ros2msg", kLaserScanRos2Msg);
  const uint16_t ts = w.value()->addSchema("tf2_msgs/msg/TFMessage", "ros2msg", "geometry_msgs/TransformStamped[] transforms\n");
  const uint16_t scan = w.value()->addChannel("/scan", ss, "cdr");
  const uint16_t tf = w.value()->addChannel("/tf", ts, "cdr");
  for (int i = 0; i < 10; ++i) {
    const double t = 100.0 + 0.1 * i;
    LaserScan s;
    s.stamp = t;
    s.angle_increment = 0.01f;
    s.ranges.assign(10, 2.0f);
    const auto ns = static_cast<uint64_t>(std::llround(t * 1e9));
    w.value()->write(tf, ns, ns, encodeTfCdr({t, Pose2D{0.5 * i, 0.0, 0.1 * i}}, "odom", "base_link"));
    w.value()->write(scan, ns, ns, encodeLaserScanCdr(s, "laser"));
  }
  ASSERT_TRUE(w.value()->close());
  auto rec = openRecording(dir.file("tf.mcap"));
  ASSERT_TRUE(rec.ok()) << rec.error();
  ASSERT_EQ(rec->scans.size(), 10u);
  ASSERT_EQ(rec->odometry.size(), 10u);
  const RecordedScan s = rec->scans[4];
  ASSERT_TRUE(s.odometry);
  EXPECT_NEAR(s.odometry->x, 2.0, 1e-9);
  EXPECT_NEAR(s.odometry->theta, 0.4, 1e-9);
}

}  // namespace
}  // namespace lidarmap::io
