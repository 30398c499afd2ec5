// MCAP against clients we did not write: files written by Foxglove's @mcap/core (compressed or
// not, indexed or not, with and without chunks, odometry on /odom or /tf) open with the values
// they were written with; our MCAP files, read by @mcap/core + @foxglove/rosmsg2-serialization,
// give our ranges, stamps, telegrams and odometry. Node and the npm packages come from
// installer/npm_deps.sh (the test command runs it; the npm_packages fixture in CTest too); without
// them the tests skip and say why.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "io/recording_io.h"
#include "testing/emulator_stream.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace lidarmap::io {
namespace {

const std::string kScript = std::string(LIDARMAP_TEST_SOURCE_DIR) + "/engine/io/mcap_interop.cjs";

std::string nodeModules() {
  const char* env = std::getenv("LIDARMAP_NPM_DIR");
  return (env && *env ? std::string(env) : std::string(LIDARMAP_NPM_DIR)) + "/node_modules";
}

// Empty when node and the packages are there; else why not.
std::string whyNoNode() {
  if (std::system("node --version >/dev/null 2>&1") != 0) return "node is not installed (apt install nodejs)";
  for (const char* p : {"@mcap/core", "@mcap/nodejs", "@foxglove/rosmsg2-serialization", "@foxglove/wasm-zstd", "lz4js"}) {
    if (!std::filesystem::exists(nodeModules() + "/" + p)) {
      return std::string("npm package ") + p + " is not in " + nodeModules() +
             " (installer/npm_deps.sh installs it; was the npm registry unreachable?)";
    }
  }
  return {};
}

int node(const std::string& args, const std::string& out = "") {
  const std::string cmd = "NODE_PATH='" + nodeModules() + "' node '" + kScript + "' " + args +
                          (out.empty() ? "" : " > '" + out + "'");
  return std::system(cmd.c_str());
}

float fixtureRange(int i, int k) { return k == 0 ? 0.0f : static_cast<float>(1 + 0.001 * i + 0.0001 * k); }

TEST(McapInterop, FilesWrittenByMcapCoreOpen) {
  if (const std::string why = whyNoNode(); !why.empty()) GTEST_SKIP() << why;
  testing::TempDir dir;
  ASSERT_EQ(node("write '" + dir.path() + "'"), 0);
  for (const char* name : {"indexed-none.mcap", "indexed-zstd.mcap", "indexed-lz4.mcap", "unindexed-zstd.mcap",
                           "no-chunks.mcap", "tf-small-chunks.mcap"}) {
    SCOPED_TRACE(name);
    auto rec = openRecording(dir.file(name));
    ASSERT_TRUE(rec.ok()) << rec.error();
    EXPECT_EQ(rec->format, "mcap");
    EXPECT_FALSE(rec->truncated);
    EXPECT_EQ(rec->skipped, 0u);
    ASSERT_EQ(rec->scans.size(), 120u);
    bool unused_reported = false;
    for (const auto& i : rec->issues) unused_reported |= i.message.find("/diagnostics_text") != std::string::npos;
    EXPECT_TRUE(unused_reported);
    for (int i = 0; i < 120; ++i) {
      const RecordedScan s = rec->scans[static_cast<std::size_t>(i)];
      ASSERT_EQ(s.scan.ranges.size(), 541u);
      for (int k = 0; k < 541; k += 60) ASSERT_EQ(s.scan.ranges[static_cast<std::size_t>(k)], fixtureRange(i, k)) << i << " " << k;
      ASSERT_EQ(s.scan.ranges[540], fixtureRange(i, 540));
      const double stamp = 1700000000.0 + i / 50 + (i % 50) * 0.02;
      ASSERT_NEAR(s.scan.stamp, stamp, 1e-6) << i;
      ASSERT_NEAR(s.host_stamp, stamp, 1e-6) << i;
      ASSERT_TRUE(s.odometry) << i;
      ASSERT_NEAR(s.odometry->x, 0.01 * i, 1e-9);
      ASSERT_NEAR(s.odometry->y, -0.005 * i, 1e-9);
      ASSERT_NEAR(s.odometry->theta, 0.002 * i, 1e-9);
    }
  }
}

TEST(McapInterop, OurMcapFilesReadByFoxgloveGiveOurRangesStampsAndTelegrams) {
  if (const std::string why = whyNoNode(); !why.empty()) GTEST_SKIP() << why;
  testing::TempDir dir;
  const auto scans = testing::streamFromEmulator(80);
  ASSERT_EQ(scans.size(), 80u);
  Recording rec = testing::recordingOf(scans, true);
  for (std::size_t i = 0; i < scans.size(); ++i) rec.scans.mutableAt(i).odometry = Pose2D{0.02 * i, 0.01 * i, 0.003 * i};
  for (const auto& [name, c] : {std::pair{"zstd", ChunkCompression::kZstd}, {"lz4", ChunkCompression::kLz4Frame},
                                {"none", ChunkCompression::kNone}}) {
    SCOPED_TRACE(name);
    const std::string file = dir.file(std::string("ours-") + name + ".mcap");
    RecordingWriterOptions o;
    o.compression = c;
    ASSERT_TRUE(writeRecording(rec, file, o));
    ASSERT_EQ(node("read '" + file + "'", dir.file("read.txt")), 0);
    std::istringstream in(testing::readFile(dir.file("read.txt")));
    std::size_t n_scan = 0, n_tel = 0, n_odom = 0;
    for (std::string line; std::getline(in, line);) {
      std::istringstream l(line);
      std::string kind;
      l >> kind;
      if (kind == "scan") {
        ASSERT_LT(n_scan, scans.size());
        const LaserScan& s = scans[n_scan].scan;
        uint64_t log_time;
        int64_t sec, nsec;
        std::size_t count;
        l >> log_time >> sec >> nsec >> count;
        ASSERT_NEAR(log_time * 1e-9, scans[n_scan].host_receive, 1e-6);
        ASSERT_NEAR(sec + nsec * 1e-9, s.stamp, 1e-6);
        ASSERT_EQ(count, s.ranges.size());
        for (std::size_t k = 0; k < count; ++k) {
          float v;
          l >> v;
          ASSERT_EQ(v, s.ranges[k]) << n_scan << " " << k;
        }
        ++n_scan;
      } else if (kind == "telegram") {
        uint64_t log_time;
        std::string hex;
        l >> log_time >> hex;
        std::string bytes;
        for (std::size_t k = 0; k + 1 < hex.size(); k += 2) bytes += static_cast<char>(std::stoi(hex.substr(k, 2), nullptr, 16));
        ASSERT_LT(n_tel, scans.size());
        ASSERT_EQ(bytes, scans[n_tel].raw) << n_tel;  // byte for byte
        ++n_tel;
      } else if (kind == "odom") {
        int64_t sec, nsec;
        double x, y, qz, qw;
        l >> sec >> nsec >> x >> y >> qz >> qw;
        ASSERT_NEAR(x, 0.02 * n_odom, 1e-12);
        ASSERT_NEAR(y, 0.01 * n_odom, 1e-12);
        ASSERT_NEAR(2 * std::atan2(qz, qw), 0.003 * n_odom, 1e-12);
        ++n_odom;
      }
    }
    EXPECT_EQ(n_scan, scans.size());
    EXPECT_EQ(n_tel, scans.size());
    EXPECT_EQ(n_odom, scans.size());
  }
}

}  // namespace
}  // namespace lidarmap::io
