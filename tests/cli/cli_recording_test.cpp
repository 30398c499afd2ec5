// lidarmap-cli record, convert and info with the recording formats: record writes MCAP unless
// told otherwise; convert goes from any format to any other by the output's name or --format.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli/cli_capture.h"
#include "cli_args.h"
#include "commands.h"
#include "io/recording_io.h"
#include "sensor/lms100_emulator.h"
#include "testing/temp_dir.h"

namespace lidarmap::cli {
namespace {

std::string formatOf(const std::string& path) {
  auto r = io::openRecording(path);
  return r ? r->format : "error: " + r.error();
}

TEST(CliRecording, RecordWritesMcapByDefaultAndRos1OnRequest) {
  testing::TempDir dir;
  sensor::EmulatorOptions eo;
  eo.port = 0;
  eo.speed = 0;
  sensor::Lms100Emulator emu(eo);
  ASSERT_TRUE(emu.start());
  const std::string port = std::to_string(emu.port());
  auto record = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"--host", "127.0.0.1", "--port", port, "--count", "20"};
    args.insert(args.end(), extra.begin(), extra.end());
    return captured(runRecord, args);
  };
  ASSERT_EQ(record({"--out", dir.file("run.mcap")}), 0);
  EXPECT_EQ(formatOf(dir.file("run.mcap")), "mcap");
  ASSERT_EQ(record({"--out", dir.file("run")}), 0);  // no extension: MCAP, the default
  EXPECT_EQ(formatOf(dir.file("run")), "mcap");
  ASSERT_EQ(record({"--out", dir.file("run.bag")}), 0);
  EXPECT_EQ(formatOf(dir.file("run.bag")), "rosbag");
  ASSERT_EQ(record({"--out", dir.file("lz4.rec"), "--format", "mcap", "--compression", "lz4"}), 0);
  EXPECT_EQ(formatOf(dir.file("lz4.rec")), "mcap");
  ASSERT_EQ(record({"--out", dir.file("ros1.rec"), "--format", "ros1"}), 0);
  EXPECT_EQ(formatOf(dir.file("ros1.rec")), "rosbag");
  EXPECT_THROW(record({"--out", dir.file("x"), "--format", "hdf5"}), UsageError);
  EXPECT_THROW(record({"--out", dir.file("x.bag"), "--compression", "lz4"}), UsageError);
  auto rec = io::openRecording(dir.file("run.mcap"));
  ASSERT_TRUE(rec.ok());
  EXPECT_EQ(rec->scans.size(), 20u);
  EXPECT_FALSE(rec->scans[0].raw_telegram.empty());
  EXPECT_FALSE(rec->device_config.empty());
}

TEST(CliRecording, ConvertGoesBetweenEveryFormatAndInfoNamesIt) {
  testing::TempDir dir;
  ASSERT_EQ(captured(runSimulate, {"--out", dir.file("sim.bag"), "--duration", "2"}), 0);
  ASSERT_EQ(captured(runConvert, {dir.file("sim.bag"), dir.file("sim.mcap")}), 0);
  ASSERT_EQ(captured(runConvert, {dir.file("sim.mcap"), dir.file("sim.db3")}), 0);
  ASSERT_EQ(captured(runConvert, {dir.file("sim.db3"), dir.file("back.bag")}), 0);
  ASSERT_EQ(captured(runConvert, {dir.file("sim.db3"), dir.file("none.mcap"), "--compression", "none"}), 0);
  ASSERT_EQ(captured(runConvert, {dir.file("sim.mcap"), dir.file("as-ros1.out"), "--format", "ros1"}), 0);
  EXPECT_EQ(formatOf(dir.file("sim.mcap")), "mcap");
  EXPECT_EQ(formatOf(dir.file("sim.db3")), "sqlite3");
  EXPECT_EQ(formatOf(dir.file("back.bag")), "rosbag");
  EXPECT_EQ(formatOf(dir.file("none.mcap")), "mcap");
  EXPECT_EQ(formatOf(dir.file("as-ros1.out")), "rosbag");
  std::string a, b;
  ASSERT_EQ(captured(runInfo, {dir.file("sim.bag")}, &a), 0);
  ASSERT_EQ(captured(runInfo, {dir.file("back.bag")}, &b), 0);
  // The same recording after three conversions, but for the file's name.
  EXPECT_EQ(a.substr(a.find('\n')), b.substr(b.find('\n')));
  std::string m;
  ASSERT_EQ(captured(runInfo, {dir.file("sim.mcap")}, &m), 0);
  EXPECT_NE(m.find("format:        mcap"), std::string::npos) << m;
  EXPECT_NE(m.find("scans:         101"), std::string::npos) << m;
  EXPECT_NE(m.find("raw telegrams: yes"), std::string::npos) << m;
  EXPECT_NE(m.find("ground truth:  yes"), std::string::npos) << m;
}

}  // namespace
}  // namespace lidarmap::cli
