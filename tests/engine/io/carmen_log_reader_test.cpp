#include "io/carmen_log_reader.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "testing/test_data.h"

namespace lidarmap::io {
namespace {

const std::string kMitLog = "data/mit-csail/mit-csail.clf";

// A file under the test temp dir holding `content`; removed when the object goes.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& content)
      : path_(::testing::TempDir() + "carmen_test_" + name) {
    std::ofstream out(path_, std::ios::binary);
    out << content;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A FLASER line with `n` readings of `r` metres and the given odometry and stamp.
std::string flaser(int n, double r, double x, double stamp) {
  std::string s = "FLASER " + std::to_string(n);
  char buf[256];
  std::snprintf(buf, sizeof buf, " %.2f", r);
  for (int i = 0; i < n; ++i) s += buf;
  std::snprintf(buf, sizeof buf, " %.6f 0.5 0.1 %.6f 0.5 0.1 %.6f host %.6f\n", x, x, stamp,
                stamp - 1000.0);
  return s + buf;
}

bool hasIssue(const Recording& r, uint64_t line, const std::string& text) {
  for (const ReadIssue& i : r.issues) {
    if (i.line_or_record == line && i.message.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string issuesText(const Recording& r) {
  std::string s;
  for (const ReadIssue& i : r.issues)
    s += std::to_string(i.line_or_record) + ": " + i.message + "\n";
  return s;
}

TEST(CarmenLogReaderTest, ReadsTheMitCsailLog) {
  const auto t0 = std::chrono::steady_clock::now();
  const Result<Recording> r = readCarmenLog(testing::sharedPath(kMitLog));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r.ok()) << r.error();
  RecordProperty("load_ms", std::to_string(ms));
  EXPECT_LT(ms, 1000.0);  // about 30 ms in a release build

  const Recording& rec = *r;
  EXPECT_EQ(rec.format, "carmen");
  EXPECT_EQ(rec.scan_topic, "FLASER");
  EXPECT_TRUE(rec.issues.empty()) << issuesText(rec);  // three '#' lines, then only FLASER
  EXPECT_EQ(rec.skipped, 0u);
  EXPECT_FALSE(rec.truncated);
  EXPECT_TRUE(rec.odometry.empty());  // no ODOM lines in this log
  ASSERT_EQ(rec.scans.size(), 1988u);

  std::size_t no_return = 0, readings = 0;
  float smallest = 1e9f, largest = 0.0f;
  double last_stamp = -1.0;
  for (std::size_t k = 0; k < rec.scans.size(); ++k) {
    const RecordedScan& s = rec.scans[k];
    ASSERT_EQ(s.scan.size(), 361u);
    EXPECT_FLOAT_EQ(s.scan.angle_min, static_cast<float>(-M_PI / 2));
    EXPECT_FLOAT_EQ(s.scan.angle_increment, static_cast<float>(M_PI / 360.0));
    EXPECT_NEAR(s.scan.angleMax(), M_PI / 2, 1e-5);
    EXPECT_EQ(s.scan.scan_counter, k);
    EXPECT_GE(s.scan.stamp, last_stamp);
    last_stamp = s.scan.stamp;
    ASSERT_TRUE(s.odometry.has_value());
    for (std::size_t i = 0; i < s.scan.size(); ++i) {
      ++readings;
      if (s.scan.ranges[i] == 0.0f) {
        ++no_return;
        EXPECT_FALSE(s.scan.valid(i));
        continue;
      }
      EXPECT_TRUE(s.scan.valid(i));
      smallest = std::min(smallest, s.scan.ranges[i]);
      largest = std::max(largest, s.scan.ranges[i]);
    }
  }
  // The README's counts: 81.91 (no return) 23,711 times of 717,668; readings 0.27..42.40 m.
  EXPECT_EQ(readings, 717668u);
  EXPECT_EQ(no_return, 23711u);
  EXPECT_FLOAT_EQ(smallest, 0.27f);
  EXPECT_FLOAT_EQ(largest, 42.40f);

  // The first line: "FLASER 361 1.40 1.39 ... 576.536523 0.106594 -2.255213 576.536523 0.106594
  // -2.255213 1134864629.895182 b21 0.086295".
  const RecordedScan& first = rec.scans.front();
  EXPECT_FLOAT_EQ(first.scan.ranges[0], 1.40f);
  EXPECT_EQ(first.scan.ranges[24], 0.0f);  // 81.91
  EXPECT_DOUBLE_EQ(first.odometry->x, 576.536523);
  EXPECT_DOUBLE_EQ(first.odometry->y, 0.106594);
  EXPECT_DOUBLE_EQ(first.odometry->theta, -2.255213);
  EXPECT_DOUBLE_EQ(first.scan.stamp, 1134864629.895182);
  EXPECT_DOUBLE_EQ(rec.scans.back().scan.stamp, 1134865053.892206);
  EXPECT_NEAR(rec.duration(), 424.0, 0.01);
}

// Printing a stamp with %.6f gives back the text of the log, for every line.
TEST(CarmenLogReaderTest, MitStampsRoundTripExactly) {
  const Result<Recording> r = readCarmenLog(testing::sharedPath(kMitLog));
  ASSERT_TRUE(r.ok()) << r.error();
  std::vector<std::string> logged;
  for (const std::string& line : testing::readLines(testing::sharedPath(kMitLog))) {
    if (line.rfind("FLASER ", 0) != 0) continue;
    // ipc_timestamp is the third field from the end.
    std::size_t end = line.find_last_not_of(" \r");
    for (int k = 0; k < 2; ++k) end = line.find_last_of(' ', end) - 1;
    const std::size_t begin = line.find_last_of(' ', end) + 1;
    logged.push_back(line.substr(begin, end + 1 - begin));
  }
  ASSERT_EQ(logged.size(), r->scans.size());
  char buf[64];
  for (std::size_t k = 0; k < logged.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6f", r->scans[k].scan.stamp);
    ASSERT_EQ(logged[k], buf) << "scan " << k;
  }
}

TEST(CarmenLogReaderTest, KeepsGoodLinesAndNamesBadOnes) {
  std::string text = "# a comment\n";                                   // line 1
  text += flaser(5, 1.5, 1.0, 100.0);                                   // line 2
  text += "FLASER 5 1.0 1.0 1.0 0 0 0 0 0 0 101.0 host 1.0\n";          // line 3: 3 readings of 5
  text += flaser(5, 1.5, 2.0, 102.0);                                   // line 4
  text += "FLASER 5 1.0 abc 1.0 1.0 1.0 0 0 0 0 0 0 103.0 host 1.0\n";  // line 5
  text += "\n";                                                         // line 6: blank
  text += flaser(5, 81.91, 3.0, 104.0);                                 // line 7: all no return
  const TempFile f("mixed.clf", text);
  const Result<Recording> r = readCarmenLog(f.path());
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->scans.size(), 3u);
  EXPECT_EQ(r->issues.size(), 2u) << issuesText(*r);
  EXPECT_EQ(r->skipped, 2u);
  EXPECT_TRUE(hasIssue(*r, 3, "line 3: FLASER declares 5 readings, 3 present")) << issuesText(*r);
  EXPECT_TRUE(hasIssue(*r, 5, "line 5: bad number 'abc'")) << issuesText(*r);
  EXPECT_FALSE(r->truncated);

  EXPECT_DOUBLE_EQ(r->scans[1].odometry->x, 2.0);
  EXPECT_DOUBLE_EQ(r->scans[1].scan.stamp, 102.0);
  EXPECT_EQ(r->scans[1].scan.scan_counter, 1u);
  EXPECT_FLOAT_EQ(r->scans[0].scan.angle_increment, static_cast<float>(M_PI / 4));
  for (float v : r->scans[2].scan.ranges) EXPECT_EQ(v, 0.0f);
  EXPECT_EQ(r->scans[2].scan.validCount(), 0u);
}

TEST(CarmenLogReaderTest, TruncatedLastLineIsReported) {
  std::string text = flaser(5, 1.5, 1.0, 100.0) + flaser(5, 1.5, 2.0, 101.0);
  text += flaser(5, 1.5, 3.0, 102.0).substr(0, 30);  // cut, no newline
  const TempFile f("truncated.clf", text);
  const Result<Recording> r = readCarmenLog(f.path());
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->scans.size(), 2u);
  EXPECT_TRUE(r->truncated);
  ASSERT_EQ(r->issues.size(), 1u);
  EXPECT_TRUE(hasIssue(*r, 3, "ends in the middle of this line")) << issuesText(*r);

  // A last line without a newline that is complete is fine.
  std::string whole = flaser(5, 1.5, 1.0, 100.0);
  whole.pop_back();
  const TempFile g("no_newline.clf", whole);
  const Result<Recording> s = readCarmenLog(g.path());
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(s->scans.size(), 1u);
  EXPECT_FALSE(s->truncated);
  EXPECT_TRUE(s->issues.empty());
}

TEST(CarmenLogReaderTest, GarbageLinesAreIssues) {
  const std::string text = flaser(3, 1.0, 1.0, 1.0) + "@@@ %%% not a message\n" + "FLASER\n" +
                           "FLASER -3\n" + "FLASER 3 1 2 3 0 0 0 0 0 0 nan host 1\n" +
                           flaser(3, 1.0, 2.0, 2.0);
  const TempFile f("garbage.clf", text);
  const Result<Recording> r = readCarmenLog(f.path());
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->scans.size(), 2u);
  EXPECT_EQ(r->skipped, 4u) << issuesText(*r);
  EXPECT_TRUE(hasIssue(*r, 2, "not a CARMEN message: '@@@ %%% not a message'")) << issuesText(*r);
  EXPECT_TRUE(hasIssue(*r, 3, "FLASER without a reading count")) << issuesText(*r);
  EXPECT_TRUE(hasIssue(*r, 4, "bad count '-3'")) << issuesText(*r);
  EXPECT_TRUE(hasIssue(*r, 5, "bad number 'nan'")) << issuesText(*r);  // the timestamp
}

TEST(CarmenLogReaderTest, OtherMessageTypesAreReportedOncePerType) {
  std::string text = "PARAM robot_front_laser_max 81.9 host 0.1\n";  // line 1
  for (int k = 0; k < 12; ++k) {
    text += flaser(3, 1.0, k, 10.0 + k);
    text += "TRUEPOSX 1 2 3 4 5 6 " + std::to_string(10.0 + k) + " host 0.1\n";
  }
  text += "RLASER 3 1 1 1 0 0 0 0 0 0 30.0 host 0.1\n";
  const TempFile f("types.clf", text);
  const Result<Recording> r = readCarmenLog(f.path());
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->scans.size(), 12u);
  ASSERT_EQ(r->issues.size(), 3u) << issuesText(*r);
  EXPECT_TRUE(hasIssue(*r, 3, "unknown message type 'TRUEPOSX' (12 lines, first at line 3)"))
      << issuesText(*r);
  EXPECT_TRUE(hasIssue(*r, 1, "message type 'PARAM' (1 line, first at line 1) not read"));
  EXPECT_TRUE(hasIssue(*r, 26, "'RLASER'"));
  EXPECT_EQ(r->skipped, 14u);  // every skipped line counts
}

TEST(CarmenLogReaderTest, ReadsRobotLaser1AndOdom) {
  // 5 readings from -90 deg in 45 deg steps, maximum range 8 m (the 8.00 reading is no return),
  // 5 remissions; laser pose (1.2, 2, 0.5), robot pose (1, 2, 0.5).
  const std::string robotlaser =
      "ROBOTLASER1 0 -1.5707963 3.1415927 0.78539816 8.0 0.01 0 5 1.00 2.00 8.00 3.50 0.00 "
      "5 10 20 30 40 50 1.2 2.0 0.5 1.0 2.0 0.5 0.3 0.1 0.2 0.1 0.3 1134864629.000001 host 5.5\n";
  const std::string text = "ODOM 1.0 2.0 0.5 0.3 0.1 0 1134864628.9 host 5.4\n" + robotlaser +
                           flaser(3, 1.0, 9.0, 1134864629.1) +  // not read: ROBOTLASER1 wins
                           "ODOM 1.1 2.0 0.5 0.3 0.1 0 1134864629.2 host 5.6\n" +
                           "ODOM 1.1 2.0 0.5 0.3\n";
  const TempFile f("robotlaser.clf", text);
  const Result<Recording> r = readCarmenLog(f.path());
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->scan_topic, "ROBOTLASER1");
  ASSERT_EQ(r->scans.size(), 1u);
  const LaserScan& s = r->scans[0].scan;
  ASSERT_EQ(s.size(), 5u);
  EXPECT_FLOAT_EQ(s.angle_min, -1.5707963f);
  EXPECT_FLOAT_EQ(s.angle_increment, 0.78539816f);
  EXPECT_FLOAT_EQ(s.range_max, 8.0f);
  EXPECT_EQ(s.ranges, (std::vector<float>{1.0f, 2.0f, 0.0f, 3.5f, 0.0f}));
  EXPECT_EQ(s.intensities, (std::vector<float>{10, 20, 30, 40, 50}));
  EXPECT_EQ(s.validCount(), 3u);
  EXPECT_DOUBLE_EQ(s.stamp, 1134864629.000001);
  ASSERT_TRUE(r->scans[0].odometry.has_value());
  EXPECT_DOUBLE_EQ(r->scans[0].odometry->x, 1.0);  // the robot pose, not the laser pose

  ASSERT_EQ(r->odometry.size(), 2u);
  EXPECT_DOUBLE_EQ(r->odometry[0].pose.x, 1.0);
  EXPECT_DOUBLE_EQ(r->odometry[0].pose.theta, 0.5);
  EXPECT_DOUBLE_EQ(r->odometry[1].stamp, 1134864629.2);
  EXPECT_TRUE(hasIssue(*r, 3, "laser message type 'FLASER'")) << issuesText(*r);
  EXPECT_TRUE(hasIssue(*r, 5, "line 5: ODOM has 4 fields, 9 expected")) << issuesText(*r);

  // The same message with a wrong remission count is named.
  const TempFile g("robotlaser_bad.clf",
                   robotlaser + "ROBOTLASER1 0 -1.57 3.14 0.785 8.0 0.01 0 5 1 2 3 4 5 6 1 2\n");
  const Result<Recording> q = readCarmenLog(g.path());
  ASSERT_TRUE(q.ok()) << q.error();
  EXPECT_EQ(q->scans.size(), 1u);
  EXPECT_TRUE(hasIssue(*q, 2, "ROBOTLASER1 declares 5 readings and 6 remissions"))
      << issuesText(*q);
}

TEST(CarmenLogReaderTest, ReadsRawLaser) {
  const TempFile f("rawlaser.clf",
                   "RAWLASER1 0 -2.35619449 4.71238898 0.0087266463 20.0 0.01 0 3 1.0 25.0 2.0 0 "
                   "77.5 host 0.5\n");
  const Result<Recording> r = readCarmenLog(f.path());
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->scan_topic, "RAWLASER1");
  ASSERT_EQ(r->scans.size(), 1u);
  EXPECT_EQ(r->scans[0].scan.ranges, (std::vector<float>{1.0f, 0.0f, 2.0f}));
  EXPECT_TRUE(r->scans[0].scan.intensities.empty());
  EXPECT_FALSE(r->scans[0].odometry.has_value());
  EXPECT_DOUBLE_EQ(r->scans[0].scan.stamp, 77.5);
}

TEST(CarmenLogReaderTest, UnusableFilesFailWithAClearMessage) {
  const Result<Recording> missing = readCarmenLog("/nonexistent/dir/log.clf");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("cannot open '/nonexistent/dir/log.clf'"), std::string::npos)
      << missing.error();

  const Result<Recording> dir = readCarmenLog(::testing::TempDir());
  ASSERT_FALSE(dir.ok());
  EXPECT_NE(dir.error().find("cannot read"), std::string::npos) << dir.error();

  const TempFile empty("empty.clf", "");
  const Result<Recording> e = readCarmenLog(empty.path());
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().find("empty file"), std::string::npos) << e.error();

  const TempFile blank("blank.clf", "\n  \n\t\n");
  EXPECT_NE(readCarmenLog(blank.path()).error().find("empty file"), std::string::npos);

  const TempFile comments("comments.clf", "# just\n# comments\n");
  EXPECT_NE(readCarmenLog(comments.path()).error().find("only comments"), std::string::npos);

  std::string bytes;
  for (int i = 0; i < 4096; ++i) bytes += static_cast<char>((i * 37 + 11) % 256);
  const TempFile binary("binary.clf", bytes);
  const Result<Recording> b = readCarmenLog(binary.path());
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().find("is not a CARMEN log"), std::string::npos) << b.error();
  EXPECT_NE(b.error().find("binary data"), std::string::npos) << b.error();

  const TempFile odom("odom_only.clf",
                      "ODOM 1 2 0.5 0 0 0 10.0 host 0.1\nODOM 1 2 0.5 0 0 0 10.1 host 0.2\n"
                      "PARAM a b host 0.3\n");
  const Result<Recording> o = readCarmenLog(odom.path());
  ASSERT_FALSE(o.ok());
  EXPECT_NE(o.error().find("no laser lines (FLASER/ROBOTLASER1"), std::string::npos) << o.error();
  EXPECT_NE(o.error().find("found only ODOM (2), PARAM (1)"), std::string::npos) << o.error();

  const TempFile bad("all_bad.clf", "FLASER 3 1 2\nFLASER 3 1 2 3 4\n");
  const Result<Recording> a = readCarmenLog(bad.path());
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().find("all 2 FLASER lines are malformed (first: line 1: FLASER declares 3 "
                           "readings, the line has only 2 fields after the count)"),
            std::string::npos)
      << a.error();
}

TEST(CarmenLogReaderTest, ParsesFromMemoryWithCrLf) {
  const std::string text = "FLASER 3 1.0 2.0 3.0 0 0 0 4 5 6 7.25 host 8\r\n";
  const Result<Recording> r = parseCarmenLog(text, "memory");
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->scans.size(), 1u);
  EXPECT_EQ(r->path, "memory");
  EXPECT_EQ(r->scans[0].scan.ranges, (std::vector<float>{1.0f, 2.0f, 3.0f}));
  EXPECT_DOUBLE_EQ(r->scans[0].odometry->x, 4.0);
  EXPECT_DOUBLE_EQ(r->scans[0].scan.stamp, 7.25);
}

}  // namespace
}  // namespace lidarmap::io
