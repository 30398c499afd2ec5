#include "session/scan_filter_stage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "session/mapping_session.h"
#include "session/recording_player.h"
#include "testing/sim_recording.h"

namespace lidarmap::session {
namespace {

using std::chrono::milliseconds;

LaserScan ramp(std::size_t beams, float first, float step) {
  LaserScan s;
  s.angle_min = -1.0f;
  s.angle_increment = 0.01f;
  s.range_min = 0.0f;
  s.range_max = 80.0f;
  for (std::size_t i = 0; i < beams; ++i) s.ranges.push_back(first + step * static_cast<float>(i));
  return s;
}

void expectAccounted(const ScanFilterStats& st) {
  EXPECT_EQ(st.scans_in, st.passed_on + st.averaged + static_cast<uint64_t>(st.window));
}

TEST(ScanFilterStage, PassesEveryScanUnchangedWhenOff) {
  ScanFilterOptions off;
  off.estimate_range_offset = false;
  ScanFilterStage stage(off);
  for (int k = 0; k < 5; ++k) {
    const auto out = stage.process(ramp(10, 1.0f, 1.0f));
    ASSERT_TRUE(out);
    EXPECT_EQ(out->ranges, ramp(10, 1.0f, 1.0f).ranges);
  }
  EXPECT_EQ(stage.stats().scans_in, 5u);
  EXPECT_EQ(stage.stats().passed_on, 5u);
  expectAccounted(stage.stats());
}

TEST(ScanFilterStage, RangeGateClearsReadingsOutsideTheBandAndCountsThem) {
  ScanFilterOptions o;
  o.range_gate = true;
  o.range_gate_options.min_range = 2.5;
  o.range_gate_options.max_range = 5.0;
  ScanFilterStage stage(o);
  const auto out = stage.process(ramp(10, 1.0f, 1.0f));  // 1, 2, ..., 10 m
  ASSERT_TRUE(out);
  for (std::size_t i = 0; i < out->ranges.size(); ++i) {
    const float r = 1.0f + static_cast<float>(i);
    EXPECT_EQ(out->ranges[i], r >= 2.5f && r <= 5.0f ? r : 0.0f) << i;
  }
  EXPECT_EQ(stage.stats().last_gated, 7u);  // 1, 2 and 6..10
  EXPECT_EQ(stage.stats().gated_readings, 7u);
}

TEST(ScanFilterStage, DeviceModeMeanPassesOnePerWindowAndAccountsForTheRest) {
  ScanFilterOptions o;
  o.mean_filter = true;
  o.mean_filter_options.scans = 4;
  o.mean_filter_options.mode = filter::MeanFilterOptions::kDevice;
  ScanFilterStage stage(o);
  int outputs = 0;
  for (int k = 0; k < 10; ++k) {
    if (const auto out = stage.process(ramp(5, 2.0f + 0.01f * static_cast<float>(k), 0.0f))) {
      ++outputs;
      // The mean of the window's four scans.
      const float first = 2.0f + 0.01f * static_cast<float>(k - 3);
      EXPECT_NEAR(out->ranges[0], first + 0.015f, 1e-5);
    }
    expectAccounted(stage.stats());
  }
  EXPECT_EQ(outputs, 2);
  EXPECT_EQ(stage.stats().passed_on, 2u);
  EXPECT_EQ(stage.stats().averaged, 6u);
  EXPECT_EQ(stage.stats().window, 2);
  // A geometry change throws the window away; new options do too. Still all accounted for.
  EXPECT_FALSE(stage.process(ramp(7, 2.0f, 0.0f)));
  expectAccounted(stage.stats());
  EXPECT_EQ(stage.stats().window, 1);
  o.mean_filter_options.mode = filter::MeanFilterOptions::kSliding;
  ASSERT_TRUE(stage.setOptions(o));
  EXPECT_EQ(stage.stats().window, 0);
  expectAccounted(stage.stats());
  EXPECT_TRUE(stage.process(ramp(7, 2.0f, 0.0f)));
  expectAccounted(stage.stats());
}

TEST(ScanFilterStage, RejectsInvalidOptionsAndKeepsTheOldOnes) {
  ScanFilterOptions bad;
  bad.range_gate = true;
  bad.range_gate_options.min_range = 6.0;
  bad.range_gate_options.max_range = 5.0;
  const Status s = validate(bad);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("range gate"), std::string::npos) << s.error();
  ScanFilterStage stage;
  EXPECT_FALSE(stage.setOptions(bad));
  EXPECT_FALSE(stage.options().range_gate);
  bad = {};
  bad.mean_filter = true;
  bad.mean_filter_options.scans = 1;
  EXPECT_FALSE(validate(bad));
  EXPECT_THROW(ScanFilterStage{bad}, std::invalid_argument);
}

// --- in the session ---

float maxReading(const LaserScan& s) {
  float m = 0.0f;
  for (float r : s.ranges) m = std::max(m, r);
  return m;
}

TEST(MappingSessionFilters, EveryScanIsMappedAndAccountedForWithoutFilters) {
  const auto rec = testing::labRecording(4.0);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0));
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 100000 && !session.finished(); ++i) session.step(milliseconds(50));
  const auto snap = session.snapshot();
  EXPECT_EQ(snap->total_scans, rec->scans.size());
  EXPECT_EQ(snap->mapped_scans, rec->scans.size());
  EXPECT_EQ(snap->trajectory->size(), rec->scans.size());  // the mapper's poses
  EXPECT_EQ(snap->source_status.scans, rec->scans.size());
  EXPECT_EQ(snap->dropped, 0u);
  EXPECT_EQ(snap->mapped_scan, snap->scan);  // no copy without filters
  EXPECT_NE(snap->scan_arrival, std::chrono::steady_clock::time_point{});
}

TEST(MappingSessionFilters, RangeGateSetAtRunTimeReachesTheMapperButNotTheRawScan) {
  const auto rec = testing::labRecording(4.0);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0));
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 20; ++i) session.step(milliseconds(50));
  ASSERT_GT(maxReading(*session.snapshot()->mapped_scan), 5.5f);  // the lab has far walls

  ScanFilterOptions o;
  o.range_gate = true;
  o.range_gate_options.min_range = 0.5;
  o.range_gate_options.max_range = 5.0;
  ASSERT_TRUE(session.setScanFilter(o));
  ASSERT_TRUE(session.step(milliseconds(50)));
  const auto snap = session.snapshot();
  ASSERT_TRUE(snap->mapped_scan);
  ASSERT_NE(snap->mapped_scan, snap->scan);
  EXPECT_LE(maxReading(*snap->mapped_scan), 5.0f);
  EXPECT_GT(maxReading(*snap->scan), 5.5f);  // the scan as delivered keeps them
  EXPECT_GT(snap->filter_stats.last_gated, 0u);
  EXPECT_EQ(snap->filter_stats.scans_in, 21u);
  EXPECT_EQ(snap->mapped_scans, 21u);

  o.range_gate_options.max_range = 0.1;  // below min_range: rejected, the old gate stays
  EXPECT_FALSE(session.setScanFilter(o));
  ASSERT_TRUE(session.step(milliseconds(50)));
  EXPECT_LE(maxReading(*session.snapshot()->mapped_scan), 5.0f);
  EXPECT_GT(maxReading(*session.snapshot()->mapped_scan), 0.5f);
}

TEST(MappingSessionFilters, DeviceMeanFilterMapsOneScanPerWindow) {
  const auto rec = testing::labRecording(2.0);  // 101 scans
  SessionOptions so;
  so.scan_filter.mean_filter = true;
  so.scan_filter.mean_filter_options.scans = 5;
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), so);
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 100000 && !session.finished(); ++i) session.step(milliseconds(50));
  const auto snap = session.snapshot();
  EXPECT_EQ(snap->total_scans, 101u);
  EXPECT_EQ(snap->mapped_scans, 20u);
  EXPECT_EQ(snap->trajectory->size(), 20u);
  EXPECT_EQ(snap->filter_stats.window, 1);
  EXPECT_EQ(snap->filter_stats.scans_in,
            snap->filter_stats.passed_on + snap->filter_stats.averaged + 1u);
  EXPECT_EQ(session.trajectory().size(), 20u);
}

TEST(MappingSessionFilters, InvalidFilterOptionsFailTheStartWithAMessage) {
  SessionOptions so;
  so.scan_filter.range_gate = true;
  so.scan_filter.range_gate_options.min_range = -1.0;
  MappingSession session(std::make_unique<RecordingPlayer>(testing::labRecording(0.5), 0.0), so);
  const Status s = session.start();
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("range gate"), std::string::npos) << s.error();
}

TEST(MappingSessionFilters, RestartMappingTakesTheNewResolution) {
  const auto rec = testing::labRecording(6.0);
  SessionOptions so;
  so.publish_interval = milliseconds(0);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), so);
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 50; ++i) session.step(milliseconds(50));
  ASSERT_TRUE(session.snapshot()->map);
  EXPECT_DOUBLE_EQ(session.snapshot()->map->resolution, 0.05);

  MapperSettings h = session.mapperSettings();
  h.setResolution(0.1);
  ASSERT_TRUE(session.restartMapping(h));
  EXPECT_FALSE(session.snapshot()->map);  // the old map is gone
  EXPECT_TRUE(session.trajectory().empty());
  for (int i = 0; i < 50; ++i) session.step(milliseconds(50));
  ASSERT_TRUE(session.snapshot()->map);
  EXPECT_DOUBLE_EQ(session.snapshot()->map->resolution, 0.1);
  EXPECT_EQ(session.trajectory().size(), 50u);

  h.setResolution(5.0);  // out of range: refused, mapping goes on at 0.1
  EXPECT_FALSE(session.restartMapping(h));
  EXPECT_DOUBLE_EQ(session.mapperSettings().resolution(), 0.1);
}

TEST(MappingSessionFilters, FootprintChangesTheInscribedRadiusWithoutRestart) {
  const auto rec = testing::labRecording(3.0);
  SessionOptions so;
  so.publish_interval = milliseconds(0);
  so.costmap_interval = milliseconds(0);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), so);
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 40; ++i) session.step(milliseconds(50));
  ASSERT_TRUE(session.snapshot()->costmap);
  const double before = session.snapshot()->costmap->inscribed_radius;
  const std::size_t poses = session.trajectory().size();

  costmap::CostmapOptions f;
  f.footprint.clear();
  f.robot_radius = 0.3;
  f.footprint_padding = 0.0;
  ASSERT_TRUE(session.setFootprint(f));
  for (int i = 0; i < 3; ++i) session.step(milliseconds(50));
  const auto snap = session.snapshot();
  EXPECT_NEAR(snap->costmap->inscribed_radius, 0.3, 1e-9);
  EXPECT_NE(before, snap->costmap->inscribed_radius);
  EXPECT_EQ(session.trajectory().size(), poses + 3);  // mapping went on
  f.robot_radius = -1.0;
  EXPECT_FALSE(session.setFootprint(f));
}

}  // namespace
}  // namespace lidarmap::session
