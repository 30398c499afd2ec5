#include "session/mapping_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>

#include "session/compare_run.h"
#include "session/mapping_session.h"
#include "session/recording_player.h"
#include "testing/mapper_testing.h"
#include "testing/odometry_replay_mapper.h"
#include "testing/sim_recording.h"

namespace lidarmap::session {
namespace {

using std::chrono::milliseconds;
using testing::counterOf;
using testing::kOdometryReplayMapper;

// The recording's odometry relative to its first scan's: what the test mapper gives each scan.
std::vector<Pose2D> relativeOdometry(const io::Recording& rec) {
  std::vector<Pose2D> out;
  const Pose2D first = *rec.scans.front().odometry;
  for (const io::RecordedScan& s : rec.scans) out.push_back(first.inverse().compose(*s.odometry));
  return out;
}

std::vector<StampedPose> runSession(const std::shared_ptr<io::Recording>& rec,
                                    SessionOptions o = {}) {
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), std::move(o));
  EXPECT_TRUE(session.start());
  for (int i = 0; i < 100000 && !session.finished(); ++i) session.step(milliseconds(50));
  EXPECT_TRUE(session.finished());
  return session.trajectory();
}

TEST(MappingPipeline, ATestMapperRunsInTheSessionAndInCompareByItsName) {
  testing::registerOdometryReplayMapper();
  const auto rec = testing::labRecording(4.0);
  const std::vector<Pose2D> want = relativeOdometry(*rec);

  // The session: chosen by name, nothing else told about it.
  SessionOptions o;
  o.publish_interval = milliseconds(0);
  o.mappers = defaultMapperSettings(kOdometryReplayMapper);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 100000 && !session.finished(); ++i) session.step(milliseconds(50));
  const auto snap = session.snapshot();
  EXPECT_EQ(snap->mapper, kOdometryReplayMapper);
  ASSERT_EQ(snap->trajectory->size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_NEAR((*snap->trajectory)[i].x, want[i].x, 1e-12) << i;
    ASSERT_NEAR((*snap->trajectory)[i].theta, want[i].theta, 1e-12) << i;
  }
  EXPECT_EQ(counterOf(*snap, "integrated"), static_cast<long long>(rec->scans.size()));
  ASSERT_TRUE(snap->map);
  EXPECT_GT(snap->map->occupied_cells, 500u);
  EXPECT_FALSE(snap->particles);
  ASSERT_TRUE(snap->costmap);  // the rest of the pipeline runs on its poses
  EXPECT_TRUE(session.currentMap());

  // Compare: the test mapper against Hector.
  CompareOptions co;
  co.configs[0].label = "test";
  co.configs[0].mapper = *slam::MapperRegistry::global().defaults(kOdometryReplayMapper);
  ASSERT_TRUE(co.configs[0].mapper.options().set("map_every", 5.0));
  const auto r = compareMappers(*rec, co);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->runs[0].mapper, kOdometryReplayMapper);
  EXPECT_EQ(r->runs[1].mapper, "hector");
  ASSERT_EQ(r->runs[0].trajectory.size(), want.size());
  EXPECT_NEAR(r->runs[0].trajectory.back().pose.x, want.back().x, 1e-12);
  EXPECT_EQ(r->runs[0].stats, "integrated=41 rewrites=0");  // 201 scans, every 5th mapped
}

// The window's session and Compare run what the pipeline runs: the same trajectories, bit for
// bit, for every mapper (the CLI's own run is compared in tests/cli).
TEST(MappingPipeline, SessionAndCompareGiveThePipelinesTrajectories) {
  testing::registerOdometryReplayMapper();
  const auto rec = testing::labRecording(6.0);
  for (const slam::MapperType* t : slam::MapperRegistry::global().types()) {
    slam::MapperConfig config = *slam::MapperRegistry::global().defaults(t->name);
    if (config.options().spec("particles")) {
      ASSERT_TRUE(config.options().set("particles", 6.0));
    }
    PipelineOptions po;
    po.mappers = settingsFor(config);
    po.costmap = po.detect_objects = po.point_cloud = false;
    MappingPipeline pipeline(po);
    ASSERT_TRUE(pipeline.validate()) << t->name;
    for (const io::RecordedScan& s : rec->scans) pipeline.process(s.scan, s.odometry);
    const std::vector<StampedPose> want = pipeline.trajectory();
    ASSERT_EQ(want.size(), rec->scans.size()) << t->name;

    SessionOptions so;  // as the window runs it: costmap, detection and the cloud on
    so.mappers = normalized(settingsFor(config));
    const std::vector<StampedPose> session = runSession(rec, so);
    CompareOptions co;
    co.configs[0].mapper = config;
    co.configs[1].mapper = config;
    const auto compared = compareMappers(*rec, co);
    ASSERT_TRUE(compared) << compared.error();
    ASSERT_EQ(session.size(), want.size()) << t->name;
    ASSERT_EQ(compared->runs[0].trajectory.size(), want.size()) << t->name;
    for (std::size_t i = 0; i < want.size(); ++i) {
      ASSERT_EQ(session[i].stamp, want[i].stamp) << t->name << " " << i;
      ASSERT_EQ(session[i].pose.x, want[i].pose.x) << t->name << " " << i;
      ASSERT_EQ(session[i].pose.y, want[i].pose.y) << t->name << " " << i;
      ASSERT_EQ(session[i].pose.theta, want[i].pose.theta) << t->name << " " << i;
      const slam::TimedPose& c = compared->runs[0].trajectory[i];
      ASSERT_EQ(c.stamp, want[i].stamp) << t->name << " " << i;
      ASSERT_EQ(c.pose.x, want[i].pose.x) << t->name << " " << i;
      ASSERT_EQ(c.pose.theta, want[i].pose.theta) << t->name << " " << i;
    }
    EXPECT_EQ(compared->max_translation_difference, 0.0) << t->name;
  }
}

// A mapper that rewrites its history (as a pose graph after a loop closure): the snapshot shows
// the rewritten trajectory and a map image rebuilt from the mapper's rebuilt map.
TEST(MappingPipeline, ARewrittenHistoryShowsInTheSnapshot) {
  testing::registerOdometryReplayMapper();
  const auto rec = testing::labRecording(4.0);  // 201 scans
  SessionOptions o;
  o.publish_interval = milliseconds(0);
  o.mappers = defaultMapperSettings(kOdometryReplayMapper);
  auto& replay =
      testing::optionsOf<testing::OdometryReplayOptions>(o.mappers, kOdometryReplayMapper);
  replay.rewrite_at = 120;
  replay.rewrite_shift = 1.0;
  replay.map_every = 10;
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  ASSERT_TRUE(session.start());
  const std::vector<Pose2D> odometry = relativeOdometry(*rec);
  std::shared_ptr<const MapImage> before;
  while (!session.finished()) {
    if (!session.step(milliseconds(50))) continue;
    const auto snap = session.snapshot();
    const std::size_t n = snap->trajectory->size();
    if (n == 119) before = snap->map;
    if (n == 0) continue;
    // Every published pose is the mapper's current one: moved by 1 m after the rewrite.
    const double shift = n >= 120 ? 1.0 : 0.0;
    ASSERT_NEAR(snap->trajectory->front().x, odometry.front().x + shift, 1e-9) << n;
    ASSERT_NEAR(snap->trajectory->back().x, odometry[n - 1].x + shift, 1e-9) << n;
  }
  const auto snap = session.snapshot();
  EXPECT_EQ(counterOf(*snap, "rewrites"), 1);
  ASSERT_TRUE(before && snap->map);
  EXPECT_GT(snap->map->revision, before->revision);
  // The image is the mapper's rebuilt map as it is, cell for cell, and it moved by the shift:
  // the occupied cells of the first 119 scans' map reappear 1 m (20 cells) further along x.
  const MapImage rebuilt = MapImage::fromGrid(session.mapper()->map(), 0);
  EXPECT_TRUE(snap->map->cells == rebuilt.cells);
  std::size_t moved = 0, checked = 0;
  for (int y = 0; y < before->height; ++y) {
    for (int x = 0; x < before->width; ++x) {
      if (before->at(x, y) < MapImage::kOccupiedPercent) continue;
      const double wx = before->origin_x + (x + 0.5) * before->resolution + 1.0;
      const double wy = before->origin_y + (y + 0.5) * before->resolution;
      const int nx =
          static_cast<int>(std::floor((wx - snap->map->origin_x) / snap->map->resolution));
      const int ny =
          static_cast<int>(std::floor((wy - snap->map->origin_y) / snap->map->resolution));
      if (nx < 0 || ny < 0 || nx >= snap->map->width || ny >= snap->map->height) continue;
      ++checked;
      if (snap->map->at(nx, ny) >= MapImage::kOccupiedPercent) ++moved;
    }
  }
  EXPECT_GT(checked, 200u);
  EXPECT_GT(moved, checked * 8 / 10) << moved << " of " << checked;
}

TEST(MappingPipeline, RunsTheConfigItIsGivenAndRefusesInvalidOptions) {
  // What a pipeline runs is the config it was given: another mapper's options stay with it.
  MapperSettings s = defaultMapperSettings("rbpf");
  s.setResolution(0.1);
  ASSERT_TRUE(s.find("rbpf")->options().set("particles", 4.0));
  PipelineOptions po;
  po.mappers = s;
  po.costmap = po.detect_objects = po.point_cloud = false;
  MappingPipeline pipeline(po);
  ASSERT_TRUE(pipeline.mapping());
  const auto rec = testing::labRecording(1.0);
  for (const io::RecordedScan& scan : rec->scans) pipeline.process(scan.scan, scan.odometry);
  EXPECT_EQ(*slam::counterValue(pipeline.mapper()->counters(), "particles"), "4");
  EXPECT_DOUBLE_EQ(pipeline.mapper()->map().resolution(), 0.1);
  const auto map = pipeline.currentMap();
  ASSERT_TRUE(map) << map.error();
  EXPECT_DOUBLE_EQ(map->resolution, 0.1);
  // Invalid options: no mapper, and validate() says why, naming the option.
  po.mappers.find("rbpf")->options().set("particles", 0.0);
  MappingPipeline bad(po);
  EXPECT_FALSE(bad.mapping());
  const Status v = bad.validate();
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().find("particles"), std::string::npos) << v.error();
  EXPECT_FALSE(bad.currentMap());
}

}  // namespace
}  // namespace lidarmap::session
