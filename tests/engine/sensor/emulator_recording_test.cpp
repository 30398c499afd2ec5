// The emulator serving a recording: a replay through the real network path.
#include <gtest/gtest.h>

#include "io/carmen_log_reader.h"
#include "sensor/lms100_client.h"
#include "sensor/lms100_emulator.h"
#include "testing/test_data.h"

namespace lidarmap::sensor {
namespace {

using std::chrono::milliseconds;

std::vector<ReceivedScan> collect(Lms100Client& c, std::size_t n) {
  std::vector<ReceivedScan> out;
  for (int i = 0; i < 400 && out.size() < n; ++i) {
    if (auto s = c.nextScan(milliseconds(50))) out.push_back(std::move(*s));
  }
  return out;
}

TEST(EmulatorRecording, RawTelegramsAreReplayedByteForByte) {
  // Record 100 scans from a simulated emulator, then serve them from a second one.
  EmulatorOptions live;
  live.port = 0;
  live.speed = 0;
  Lms100Emulator source(live);
  ASSERT_TRUE(source.start());
  ClientOptions co;
  co.port = source.port();
  Lms100Client rec_client(co);
  rec_client.start();
  auto recorded = collect(rec_client, 100);
  rec_client.stop();
  ASSERT_EQ(recorded.size(), 100u);
  auto rec = std::make_shared<io::Recording>();
  for (auto& r : recorded) rec->scans.push_back({r.scan, r.host_receive, r.raw, std::nullopt, std::nullopt});

  EmulatorOptions replay;
  replay.port = 0;
  replay.speed = 0;
  replay.recording = rec;
  replay.loop = false;
  Lms100Emulator emu(replay);
  ASSERT_TRUE(emu.start());
  co.port = emu.port();
  Lms100Client c(co);
  c.start();
  auto got = collect(c, 100);
  c.stop();
  ASSERT_EQ(got.size(), 100u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].raw, recorded[i].raw) << i;
    ASSERT_EQ(got[i].scan.ranges, recorded[i].scan.ranges);
  }
  EXPECT_EQ(c.status().dropped, 0u);
}

TEST(EmulatorRecording, CarmenLogIsServedAsLms1xxTelegrams) {
  auto log = io::readCarmenLog(testing::sharedPath("data/mit-csail/mit-csail.clf"));
  ASSERT_TRUE(log.ok()) << log.error();
  auto rec = std::make_shared<io::Recording>(std::move(log.value()));
  EmulatorOptions o;
  o.port = 0;
  o.speed = 0;
  o.recording = rec;
  Lms100Emulator emu(o);
  ASSERT_TRUE(emu.start());
  ClientOptions co;
  co.port = emu.port();
  Lms100Client c(co);
  ASSERT_TRUE(c.connect());
  auto cfg = c.readScanConfig();
  ASSERT_TRUE(cfg.ok()) << cfg.error();
  EXPECT_EQ(cfg->start_angle, 0);         // FLASER: -90..90 deg robot = 0..180 deg device
  EXPECT_EQ(cfg->stop_angle, 1800000);
  EXPECT_EQ(cfg->beamCount(), 361);
  ASSERT_TRUE(c.login());
  auto change = c.setScanConfig({5000, 5000, -450000, 2250000});
  ASSERT_FALSE(change.ok());  // a recording's configuration is fixed
  c.disconnect();
  c.start();
  auto got = collect(c, 20);
  c.stop();
  ASSERT_EQ(got.size(), 20u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto& a = rec->scans[i].scan;
    const auto& b = got[i].scan;
    ASSERT_EQ(b.size(), 361u);
    EXPECT_NEAR(b.angle_min, -M_PI / 2, 1e-6);
    for (std::size_t k = 0; k < b.size(); ++k) {
      // Ranges travel as mm: equal within half a millimetre; no-return stays 0.
      if (a.ranges[k] == 0.0f) {
        EXPECT_EQ(b.ranges[k], 0.0f);
      } else {
        EXPECT_NEAR(b.ranges[k], a.ranges[k], 5e-4);
      }
    }
  }
}

}  // namespace
}  // namespace lidarmap::sensor
