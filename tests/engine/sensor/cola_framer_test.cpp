#include "sensor/cola_framer.h"

#include <gtest/gtest.h>

namespace lidarmap::sensor::cola {
namespace {

std::vector<std::string> drain(Framer& f) {
  std::vector<std::string> out;
  while (auto p = f.next()) out.push_back(*p);
  return out;
}

TEST(ColaFramer, SingleFrame) {
  Framer f;
  f.feed(frame("sAN SetAccessMode 1"));
  auto frames = drain(f);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], "sAN SetAccessMode 1");
  EXPECT_EQ(f.garbageBytes(), 0u);
  EXPECT_EQ(f.bufferedBytes(), 0u);
}

TEST(ColaFramer, FrameSplitOverEveryByte) {
  Framer f;
  const std::string wire = frame("sRA LMPscancfg 1388 1 1388 FFF92230 225510");
  std::vector<std::string> frames;
  for (char c : wire) {
    f.feed(std::string(1, c));
    for (auto& p : drain(f)) frames.push_back(p);
  }
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], "sRA LMPscancfg 1388 1 1388 FFF92230 225510");
}

TEST(ColaFramer, BackToBackFramesInOneRead) {
  Framer f;
  f.feed(frame("sWA LMDscandatacfg") + frame("sAN Run 1") + frame("sEA LMDscandata 1"));
  auto frames = drain(f);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0], "sWA LMDscandatacfg");
  EXPECT_EQ(frames[1], "sAN Run 1");
  EXPECT_EQ(frames[2], "sEA LMDscandata 1");
}

TEST(ColaFramer, GarbageBeforeStxIsDroppedAndCounted) {
  Framer f;
  f.feed("noise\x03junk");
  EXPECT_TRUE(drain(f).empty());
  f.feed(std::string("xx") + frame("sAN Run 1") + "tail");
  auto frames = drain(f);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], "sAN Run 1");
  EXPECT_EQ(f.garbageBytes(), std::string("noise\x03junk").size() + 2 + 4);
}

TEST(ColaFramer, UnterminatedFrameIsAbandonedAtNextStx) {
  Framer f;
  f.feed(std::string("\x02sSN LMDscandata 1 1 cut") + frame("sAN Run 1"));
  auto frames = drain(f);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], "sAN Run 1");
  EXPECT_EQ(f.garbageBytes(), std::string("\x02sSN LMDscandata 1 1 cut").size());
}

TEST(ColaFramer, OversizeFrameIsDroppedWithoutGrowingMemory) {
  Framer f(100);
  f.feed("\x02");
  for (int i = 0; i < 1000; ++i) {
    f.feed(std::string(50, 'A'));
    EXPECT_TRUE(drain(f).empty());
    EXPECT_LE(f.bufferedBytes(), 200u);
  }
  EXPECT_EQ(f.oversizeFrames(), 1u);
  // The rest of the oversize frame up to its ETX is skipped; framing resumes after it.
  f.feed(std::string(10, 'B') + "\x03" + frame("sAN Run 1"));
  auto frames = drain(f);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], "sAN Run 1");
}

TEST(ColaFramer, OversizeFrameCompleteInOneReadIsDropped) {
  Framer f(10);
  f.feed(frame(std::string(50, 'x')) + frame("ok"));
  auto frames = drain(f);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], "ok");
  EXPECT_EQ(f.oversizeFrames(), 1u);
}

TEST(ColaFramer, ManyFramesKeepBufferSmall) {
  Framer f;
  for (int i = 0; i < 20000; ++i) {
    f.feed(frame("sSN LMDscandata " + std::to_string(i)));
    auto p = f.next();
    ASSERT_TRUE(p);
    EXPECT_EQ(*p, "sSN LMDscandata " + std::to_string(i));
  }
  EXPECT_EQ(f.frames(), 20000u);
  EXPECT_EQ(f.bufferedBytes(), 0u);
}

}  // namespace
}  // namespace lidarmap::sensor::cola
