// `lidarmap-cli map` run in-process (the command's own function, as the tool's main calls it), so
// that a mapper registered by the test goes through the CLI's code path, and so that the CLI's
// output can be compared with what the window's session and Compare make of the same recording.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_capture.h"
#include "cli_args.h"
#include "commands.h"
#include "io/recording_io.h"
#include "session/compare_run.h"
#include "session/mapping_session.h"
#include "session/recording_player.h"
#include "testing/odometry_replay_mapper.h"
#include "testing/sim_recording.h"
#include "testing/temp_dir.h"

namespace lidarmap::cli {
namespace {

using testing::kOdometryReplayMapper;

// Runs `lidarmap-cli map ARGS`; its stdout goes to `out`.
int runMapCommand(const std::vector<std::string>& args, std::string* out = nullptr) {
  return captured(runMap, args, out);
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// A trajectory line as `map --trajectory` writes it for a bag.
std::string line(double stamp, const Pose2D& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.9f %.6f %.6f %.6f", stamp, p.x, p.y, p.theta);
  return buf;
}

class CliMap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    testing::registerOdometryReplayMapper();
    dir_ = new testing::TempDir;
    ASSERT_TRUE(testing::writeSimulatedBag(dir_->file("lab.bag"), "lab", 6.0));
    testing::SimRecordingOptions plain;
    plain.odometry = false;
    ASSERT_TRUE(testing::writeSimulatedBag(dir_->file("plain.bag"), "lab", 1.0, plain));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static testing::TempDir* dir_;
};

testing::TempDir* CliMap::dir_ = nullptr;

// The CLI, the window's session and Compare give the same trajectory for the same recording and
// options, every registered mapper included (the test's own too).
TEST_F(CliMap, TheWindowsSessionAndCompareGiveTheCliTrajectory) {
  const std::string bag = dir_->file("lab.bag");
  auto rec = io::openRecording(bag);
  ASSERT_TRUE(rec) << rec.error();
  auto shared = std::make_shared<const io::Recording>(std::move(rec).value());
  for (const slam::MapperType* t : slam::MapperRegistry::global().types()) {
    const std::string traj = dir_->file(t->name + ".txt");
    std::vector<std::string> args = {
        "--input",      bag,  "--mapper", t->name,
        "--trajectory", traj, "--map",    dir_->file(t->name + ".yaml")};
    slam::MapperConfig config = *slam::MapperRegistry::global().defaults(t->name);
    if (config.options().spec("particles")) {
      args.insert(args.end(), {"--particles", "6"});
      ASSERT_TRUE(config.options().set("particles", 6.0));
    }
    std::string out;
    ASSERT_EQ(runMapCommand(args, &out), 0) << t->name;
    EXPECT_NE(out.find("RESULT mapper=" + t->name + " scans=301 "), std::string::npos) << out;
    const std::vector<std::string> cli = lines(traj);
    ASSERT_EQ(cli.size(), shared->scans.size()) << t->name;

    // The window's session on the same file, through a recording player.
    session::SessionOptions so;
    so.mappers = session::normalized(session::settingsFor(config));
    session::MappingSession session(std::make_unique<session::RecordingPlayer>(shared, 0.0), so);
    ASSERT_TRUE(session.start());
    for (int i = 0; i < 100000 && !session.finished(); ++i)
      session.step(std::chrono::milliseconds(50));
    const std::vector<session::StampedPose> window = session.trajectory();
    // Compare, the same configuration on both sides.
    session::CompareOptions co;
    co.configs[0].mapper = co.configs[1].mapper = config;
    const auto compared = session::compareMappers(*shared, co);
    ASSERT_TRUE(compared) << compared.error();
    ASSERT_EQ(window.size(), cli.size()) << t->name;
    ASSERT_EQ(compared->runs[0].trajectory.size(), cli.size()) << t->name;
    for (std::size_t i = 0; i < cli.size(); ++i) {
      ASSERT_EQ(line(window[i].stamp, window[i].pose), cli[i]) << t->name << " scan " << i;
      const slam::TimedPose& c = compared->runs[0].trajectory[i];
      ASSERT_EQ(line(c.stamp, c.pose), cli[i]) << t->name << " scan " << i;
    }
    // And the window's Save Map is the CLI's map.
    const auto saved = session.currentMap();
    const auto written = io::loadMap(dir_->file(t->name + ".yaml"));
    ASSERT_TRUE(saved && written) << t->name;
    EXPECT_EQ(saved->width, written->map.width) << t->name;
    EXPECT_EQ(saved->height, written->map.height) << t->name;
    EXPECT_EQ(saved->origin_x, written->map.origin_x) << t->name;
  }
}

TEST_F(CliMap, ATestMapperRunsThroughTheCommandByItsName) {
  const std::string traj = dir_->file("replay.txt");
  std::string out;
  ASSERT_EQ(runMapCommand({"--input", dir_->file("lab.bag"), "--mapper", kOdometryReplayMapper,
                           "--trajectory", traj, "--resolution", "0.1"},
                          &out),
            0);
  EXPECT_NE(out.find(std::string("RESULT mapper=") + kOdometryReplayMapper), std::string::npos);
  EXPECT_NE(out.find("resolution=0.1 "), std::string::npos) << out;
  EXPECT_NE(out.find("integrated=301 rewrites=0"), std::string::npos) << out;
  auto rec = io::openRecording(dir_->file("lab.bag"));
  ASSERT_TRUE(rec);
  const std::vector<std::string> got = lines(traj);
  ASSERT_EQ(got.size(), rec->scans.size());
  const Pose2D first = *rec->scans.front().odometry;
  for (std::size_t i = 0; i < got.size(); i += 50) {
    const io::RecordedScan& s = rec->scans[i];
    EXPECT_EQ(got[i], line(s.scan.stamp, first.inverse().compose(*s.odometry))) << i;
  }
  // Its --help lists it with the others.
  std::string help;
  ASSERT_EQ(runMapCommand({"--help"}, &help), 0);
  EXPECT_NE(help.find(kOdometryReplayMapper), std::string::npos) << help;
  EXPECT_NE(help.find("(options: gmapping's names)"), std::string::npos) << help;
  // Its own check of the recording: it needs odometry.
  EXPECT_EQ(runMapCommand({"--input", dir_->file("plain.bag"), "--mapper", kOdometryReplayMapper}),
            1);
}

TEST_F(CliMap, FlagsSetTheOptionsOfTheMapperThatHasThem) {
  const std::string bag = dir_->file("plain.bag");
  EXPECT_THROW(runMapCommand({"--input", bag, "--mapper", "hector", "--particles", "8"}),
               UsageError);
  EXPECT_THROW(
      runMapCommand({"--input", bag, "--mapper", "odometry", "--odometry-source", "wheel"}),
      UsageError);
  EXPECT_THROW(runMapCommand({"--input", bag, "--mapper", "rbpf", "--odometry-source", "gps"}),
               UsageError);
  EXPECT_THROW(runMapCommand({"--input", bag, "--mapper", "gmapping"}), UsageError);
  // The particle filter on wheels a recording does not have: refused before mapping.
  EXPECT_EQ(runMapCommand({"--input", bag, "--mapper", "rbpf", "--odometry-source", "wheel"}), 1);
  std::string out;
  ASSERT_EQ(runMapCommand({"--input", bag, "--mapper", "rbpf", "--particles", "3",
                           "--odometry-source", "laser"},
                          &out),
            0);
  EXPECT_NE(out.find("particles=3 "), std::string::npos) << out;
  EXPECT_NE(out.find("odometry=laser "), std::string::npos) << out;
}

}  // namespace
}  // namespace lidarmap::cli
