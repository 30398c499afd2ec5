#include "session/recording_player.h"

#include <gtest/gtest.h>

#include <thread>

namespace lidarmap::session {
namespace {

using std::chrono::milliseconds;

// A recording of n scans, 20 ms apart, each with one beam holding its index.
std::shared_ptr<io::Recording> makeRecording(int n, double dt = 0.02) {
  auto r = std::make_shared<io::Recording>();
  r->path = "test";
  for (int i = 0; i < n; ++i) {
    io::RecordedScan s;
    s.scan.stamp = 100.0 + i * dt;
    s.scan.scan_counter = static_cast<uint32_t>(i);
    s.scan.ranges.assign(1, 1.0f + static_cast<float>(i));
    r->scans.push_back(s);
  }
  return r;
}

TEST(RecordingPlayer, AsFastAsPossiblePlaysEveryScanInOrder) {
  RecordingPlayer p(makeRecording(500), 0.0);
  ASSERT_TRUE(p.start());
  for (uint32_t i = 0; i < 500; ++i) {
    auto s = p.next(milliseconds(100));
    ASSERT_TRUE(s) << i;
    EXPECT_EQ(s->scan_counter, i);
  }
  EXPECT_FALSE(p.next(milliseconds(10)));
  EXPECT_TRUE(p.finished());
  EXPECT_TRUE(p.status().finished);
  EXPECT_EQ(p.status().scans, 500u);
}

TEST(RecordingPlayer, RealTimeWaitsForTheNextStamp) {
  // At 0.1x, scans 20 ms apart are due 200 ms apart: an immediate second request times out.
  RecordingPlayer p(makeRecording(3), 0.1);
  ASSERT_TRUE(p.start());
  ASSERT_TRUE(p.next(milliseconds(100)));
  EXPECT_FALSE(p.next(milliseconds(0)));
  auto s = p.next(milliseconds(2000));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->scan_counter, 1u);
}

TEST(RecordingPlayer, PauseStepResume) {
  RecordingPlayer p(makeRecording(10), 0.0);
  ASSERT_TRUE(p.start());
  ASSERT_TRUE(p.next(milliseconds(10)));
  p.pause();
  EXPECT_TRUE(p.paused());
  EXPECT_FALSE(p.next(milliseconds(20)));  // paused: nothing
  p.step();
  auto s = p.next(milliseconds(100));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->scan_counter, 1u);
  EXPECT_FALSE(p.next(milliseconds(20)));  // one step, one scan
  p.step();
  p.step();
  EXPECT_EQ(p.next(milliseconds(100))->scan_counter, 2u);
  EXPECT_EQ(p.next(milliseconds(100))->scan_counter, 3u);
  p.resume();
  EXPECT_EQ(p.next(milliseconds(100))->scan_counter, 4u);
}

TEST(RecordingPlayer, SeekIndexWhilePausedThenStep) {
  RecordingPlayer p(makeRecording(100), 0.0);
  ASSERT_TRUE(p.start());
  p.pause();
  p.seekIndex(42);
  EXPECT_EQ(p.index(), 42u);
  EXPECT_NEAR(p.position(), 42 * 0.02, 1e-9);
  EXPECT_FALSE(p.next(milliseconds(20)));  // still paused: the seek releases nothing
  p.step();
  EXPECT_EQ(p.next(milliseconds(100))->scan_counter, 42u);
  p.step();
  p.seekIndex(10);  // the step asked for before the seek is dropped
  EXPECT_FALSE(p.next(milliseconds(20)));
  p.step();
  EXPECT_EQ(p.next(milliseconds(100))->scan_counter, 10u);
  // Backwards and forwards while playing; past the end is the end.
  p.resume();
  p.seekIndex(3);
  EXPECT_EQ(p.next(milliseconds(100))->scan_counter, 3u);
  p.seekIndex(1000);
  EXPECT_EQ(p.index(), 100u);
  EXPECT_FALSE(p.next(milliseconds(10)));
  EXPECT_TRUE(p.finished());
}

TEST(RecordingPlayer, SpeedsOfTheReplayBarAreKept) {
  RecordingPlayer p(makeRecording(3), 1.0);
  for (double v : {0.25, 0.5, 2.0, 4.0, 8.0, 16.0}) {
    p.setSpeed(v);
    EXPECT_DOUBLE_EQ(p.speed(), v);
  }
  // At 16x, scans 20 ms apart are due 1.25 ms apart: three come well within 200 ms.
  ASSERT_TRUE(p.start());
  for (uint32_t i = 0; i < 3; ++i) EXPECT_EQ(p.next(milliseconds(200))->scan_counter, i);
}

TEST(RecordingPlayer, SeekAndPosition) {
  RecordingPlayer p(makeRecording(100), 0.0);
  ASSERT_TRUE(p.start());
  EXPECT_NEAR(p.duration(), 99 * 0.02, 1e-9);
  p.seek(1.0);
  EXPECT_EQ(p.index(), 50u);
  EXPECT_NEAR(p.position(), 1.0, 1e-9);
  EXPECT_EQ(p.next(milliseconds(10))->scan_counter, 50u);
  p.seek(0.0);
  EXPECT_EQ(p.next(milliseconds(10))->scan_counter, 0u);
  p.seek(100.0);  // past the end
  EXPECT_FALSE(p.next(milliseconds(10)));
  EXPECT_TRUE(p.finished());
}

TEST(RecordingPlayer, LoopStartsAgainAndSpeedIsClamped) {
  RecordingPlayer p(makeRecording(3), 0.0);
  p.setLoop(true);
  ASSERT_TRUE(p.start());
  std::vector<uint32_t> seen;
  for (int i = 0; i < 7; ++i) seen.push_back(p.next(milliseconds(10))->scan_counter);
  EXPECT_EQ(seen, (std::vector<uint32_t>{0, 1, 2, 0, 1, 2, 0}));
  p.setSpeed(0.01);
  EXPECT_DOUBLE_EQ(p.speed(), 0.1);
  p.setSpeed(1e6);
  EXPECT_DOUBLE_EQ(p.speed(), 1000.0);
  p.setSpeed(-1);
  EXPECT_DOUBLE_EQ(p.speed(), 0.0);
}

TEST(RecordingPlayer, StopWakesAWaitingReader) {
  RecordingPlayer p(makeRecording(3), 0.0);
  ASSERT_TRUE(p.start());
  p.pause();
  std::thread t([&] {
    std::this_thread::sleep_for(milliseconds(50));
    p.stop();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(p.next(milliseconds(5000)));
  t.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(4));
}

TEST(RecordingPlayer, EmptyRecordingIsAnError) {
  RecordingPlayer p(std::make_shared<io::Recording>(), 1.0);
  auto s = p.start();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("no scans"), std::string::npos);
}

}  // namespace
}  // namespace lidarmap::session
