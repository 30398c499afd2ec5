#include "session/mapping_session.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "io/recording_io.h"
#include "session/emulated_lms100_source.h"
#include "session/lms100_source.h"
#include "session/map_image.h"
#include "session/recording_player.h"
#include "session/recording_source.h"
#include "session/sensor_control.h"
#include "session/source_spec.h"
#include "sim/simulated_scanner.h"
#include "slam/mappers/hector_adapter.h"
#include "slam/mappers/rbpf_adapter.h"
#include "testing/mapper_testing.h"
#include "testing/sim_recording.h"
#include "testing/temp_dir.h"

namespace lidarmap::session {
namespace {

using std::chrono::milliseconds;

using testing::counterOf;
using testing::labRecording;
using testing::optionsOf;

const slam::ParticleFilterMapper* filterOf(const MappingSession& session) {
  const auto* rbpf = dynamic_cast<const slam::RbpfAdapter*>(session.mapper());
  return rbpf ? &rbpf->filter() : nullptr;
}

const slam::HectorMapper* hectorOf(const MappingSession& session) {
  const auto* hector = dynamic_cast<const slam::HectorAdapter*>(session.mapper());
  return hector ? &hector->hector() : nullptr;
}

// Steps `session` until its source is finished (at most `limit` steps).
void runToEnd(MappingSession& session, int limit = 100000) {
  for (int i = 0; i < limit && !session.finished(); ++i) session.step(milliseconds(50));
  ASSERT_TRUE(session.finished());
}

std::size_t knownCells(const io::OccupancyMap& m) {
  return static_cast<std::size_t>(
      std::count_if(m.data.begin(), m.data.end(), [](int8_t v) { return v >= 0; }));
}

TEST(MappingSession, ParticleFilterMapsTheLabAndPublishesItsParticles) {
  const auto rec = labRecording(30.0);
  SessionOptions o;
  o.mappers.mapper = "rbpf";
  slam::RbpfOptions& rbpf = optionsOf<slam::RbpfMapperOptions>(o.mappers, "rbpf").filter;
  rbpf.particles = 12;
  rbpf.linearUpdate = 0.5;
  rbpf.angularUpdate = 0.25;
  o.publish_interval = milliseconds(0);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  EXPECT_EQ(hectorOf(session), nullptr);
  ASSERT_NE(filterOf(session), nullptr);
  ASSERT_TRUE(session.start());
  bool saw_particles = false;
  for (int i = 0; i < 100000 && !session.finished(); ++i) {
    session.step(milliseconds(50));
    const auto snap = session.snapshot();
    if (snap->particles && snap->particles->size() == 12u) saw_particles = true;
  }
  ASSERT_TRUE(session.finished());
  EXPECT_TRUE(saw_particles);
  const auto snap = session.snapshot();
  const auto* pf = filterOf(session);
  ASSERT_TRUE(snap->particles);
  ASSERT_EQ(snap->particles->size(), 12u);
  ASSERT_GE(snap->best_particle, 0);
  EXPECT_EQ(snap->best_particle, pf->bestIndex());
  EXPECT_EQ((*snap->particles)[snap->best_particle].x, pf->best().pose.x);
  EXPECT_EQ(snap->mapper, "rbpf");
  EXPECT_EQ(session.mapper()->scans(), rec->scans.size());
  EXPECT_EQ(counterOf(*snap, "updates"), static_cast<long long>(pf->stats().updates));
  EXPECT_EQ(counterOf(*snap, "particles"), 12);
  EXPECT_GT(pf->stats().updates, 10u);
  // The map is the best particle's; the trajectory its history, in the first scan's frame.
  ASSERT_TRUE(snap->map);
  EXPECT_EQ(snap->map->known_cells, MapImage::fromGrid(pf->map().toOccupancyGrid(), 0).known_cells);
  EXPECT_GT(snap->map->occupied_cells, 500u);
  ASSERT_EQ(snap->trajectory->size(), rec->scans.size());
  const Pose2D truth = rec->scans.front().truth->inverse().compose(*rec->scans.back().truth);
  const Pose2D& est = snap->trajectory->back();
  EXPECT_GT(std::hypot(truth.x, truth.y), 2.0);
  EXPECT_LT(std::hypot(est.x - truth.x, est.y - truth.y), 0.1)
      << "estimate " << est.x << ", " << est.y << " truth " << truth.x << ", " << truth.y;
  // Every particle is near the best one.
  for (const Pose2D& p : *snap->particles) EXPECT_LT(std::hypot(p.x - est.x, p.y - est.y), 0.5);
  EXPECT_TRUE(session.currentMap().ok());
  // A reset starts the filter afresh: no particles until the next scan.
  session.resetMap();
  EXPECT_FALSE(session.snapshot()->particles);
  EXPECT_EQ(filterOf(session)->stats().scans, 0u);
}

TEST(MappingSession, ParticleFilterRunsOnLaserOdometryOnTopOfPoorWheelOdometry) {
  // Wheel odometry that slips badly (0.1 m of distance sigma per metre driven): the filter's
  // odometry is the scan matcher's with the wheel increment as prior, so its poses between
  // updates follow the scans, not the wheels. Scored as the largest error of the motion over
  // 1 s (50 scans), against the truth.
  testing::SimRecordingOptions ro;
  ro.sim.odometry = {0.1, 0.1, 0.1};
  const auto rec = testing::simulatedRecording("lab", 30.0, ro);
  SessionOptions o;
  o.mappers.mapper = "rbpf";
  optionsOf<slam::RbpfMapperOptions>(o.mappers, "rbpf").filter.particles = 8;
  o.publish_interval = milliseconds(0);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  ASSERT_TRUE(session.start());
  runToEnd(session);
  const auto traj = session.snapshot()->trajectory;
  ASSERT_TRUE(traj);
  ASSERT_EQ(traj->size(), rec->scans.size());
  auto worst = [&](auto pose_of) {
    double w = 0.0;
    for (std::size_t k = 50; k < rec->scans.size(); k += 10) {
      const Pose2D a = pose_of(k - 50).inverse().compose(pose_of(k));
      const Pose2D b = rec->scans[k - 50].truth->inverse().compose(*rec->scans[k].truth);
      w = std::max(w, std::hypot(a.x - b.x, a.y - b.y));
    }
    return w;
  };
  const double filter = worst([&](std::size_t k) { return (*traj)[k]; });
  const double wheels = worst([&](std::size_t k) { return *rec->scans[k].odometry; });
  std::printf("largest 1-s motion error: filter %.4f m, wheel odometry %.4f m\n", filter, wheels);
  EXPECT_GT(wheels, 0.1);
  EXPECT_LT(filter, 0.03);
}

TEST(MappingSession, RejectsBadParticleFilterOptionsAtStart) {
  SessionOptions o;
  o.mappers.mapper = "rbpf";
  optionsOf<slam::RbpfMapperOptions>(o.mappers, "rbpf").filter.particles = 0;
  MappingSession session(std::make_unique<RecordingPlayer>(labRecording(1.0), 0.0), o);
  const Status st = session.start();
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().find("particles"), std::string::npos) << st.error();
}

TEST(MappingSession, MapsAReplayedLabRecordingOntoTheGroundTruth) {
  const auto rec = labRecording(20.0);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0));
  ASSERT_TRUE(session.start());
  runToEnd(session);

  const auto& trajectory = session.trajectory();
  ASSERT_EQ(trajectory.size(), rec->scans.size());
  EXPECT_DOUBLE_EQ(trajectory.back().stamp, rec->scans.back().scan.stamp);
  // The map frame is the first scan's pose: compare with the truth relative to the first one.
  const Pose2D truth = rec->scans.front().truth->inverse().compose(*rec->scans.back().truth);
  const Pose2D& est = trajectory.back().pose;
  EXPECT_LT(std::hypot(est.x - truth.x, est.y - truth.y), 0.1)
      << "estimate " << est.x << ", " << est.y << " truth " << truth.x << ", " << truth.y;
  EXPECT_LT(std::abs(normalizeAngle(est.theta - truth.theta)), degToRad(2.0));
  EXPECT_GT(std::hypot(truth.x, truth.y), 2.0);  // the robot did go somewhere

  // The final snapshot has everything: the last map image, the whole path, the pose.
  const auto snap = session.snapshot();
  EXPECT_TRUE(snap->mapping);
  ASSERT_TRUE(snap->map);
  EXPECT_GE(snap->map->revision, 1u);
  EXPECT_GT(snap->map->known_cells, 20000u);  // > 50 m^2 at 5 cm
  EXPECT_GT(snap->map->occupied_cells, 500u);
  EXPECT_LT(snap->map->occupied_cells, snap->map->known_cells);
  EXPECT_EQ(snap->map->cells.size(),
            static_cast<std::size_t>(snap->map->width) * snap->map->height);
  ASSERT_EQ(snap->trajectory->size(), trajectory.size());
  EXPECT_EQ(snap->trajectory->back().x, est.x);
  EXPECT_TRUE(snap->has_pose);
  EXPECT_EQ(snap->pose.x, est.x);
  EXPECT_EQ(session.mapper()->scans(), rec->scans.size());
  EXPECT_EQ(counterOf(*snap, "map_updates"),
            static_cast<long long>(hectorOf(session)->stats().map_updates));
  EXPECT_TRUE(snap->replay.active);
  EXPECT_EQ(snap->replay.index, rec->scans.size());

  // The map to save: the known cells and a margin, nothing lost.
  const Result<io::OccupancyMap> saved = session.currentMap();
  ASSERT_TRUE(saved.ok()) << saved.error();
  EXPECT_EQ(knownCells(*saved), snap->map->known_cells);
  EXPECT_LE(saved->width, snap->map->width);
  EXPECT_LE(saved->height, snap->map->height);
  EXPECT_EQ(saved->width,
            std::min(snap->map->width, snap->map->known.width() + 2 * kSavedMapMargin));
  EXPECT_DOUBLE_EQ(saved->resolution, 0.05);
}

TEST(MappingSession, SameRecordingGivesTheSameMapBitForBit) {
  const auto rec = labRecording(6.0);
  std::vector<io::OccupancyMap> maps;
  for (int run = 0; run < 2; ++run) {
    // Different publication timing must not change the result.
    SessionOptions o;
    o.publish_interval = milliseconds(run == 0 ? 0 : 100000);
    MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
    ASSERT_TRUE(session.start());
    runToEnd(session);
    auto m = session.currentMap();
    ASSERT_TRUE(m.ok());
    maps.push_back(std::move(m).value());
  }
  EXPECT_EQ(maps[0].width, maps[1].width);
  EXPECT_EQ(maps[0].origin_x, maps[1].origin_x);
  EXPECT_TRUE(maps[0].data == maps[1].data);
}

TEST(MappingSession, MapImageIsRenewedOnlyWhenTheMapperUpdatedTheMap) {
  const auto rec = labRecording(8.0);
  SessionOptions o;
  o.publish_interval = milliseconds(0);  // no time limit: every change is published at once
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  ASSERT_TRUE(session.start());
  std::shared_ptr<const MapImage> last_map;
  uint64_t last_updates = 0, last_revision = 0;
  int images = 0;
  while (!session.finished()) {
    session.step(milliseconds(50));
    const auto snap = session.snapshot();
    const auto updates = static_cast<uint64_t>(std::max(0LL, counterOf(*snap, "map_updates")));
    const bool changed = updates != last_updates;
    EXPECT_EQ(snap->map != last_map, changed) << "at scan " << snap->total_scans;
    if (snap->map != last_map) {
      ++images;
      EXPECT_GT(snap->map->revision, last_revision);
      last_revision = snap->map->revision;
    }
    last_map = snap->map;
    last_updates = updates;
  }
  EXPECT_EQ(static_cast<uint64_t>(images), hectorOf(session)->stats().map_updates);
  EXPECT_LT(images, static_cast<int>(rec->scans.size()) / 4);  // not one per scan
}

TEST(MappingSession, MapImageAndTrajectoryAreRateLimited) {
  const auto rec = labRecording(8.0);
  SessionOptions o;
  o.publish_interval = std::chrono::hours(1);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  ASSERT_TRUE(session.start());
  std::shared_ptr<const MapImage> first;
  std::shared_ptr<const std::vector<Pose2D>> first_path;
  while (!session.finished()) {
    session.step(milliseconds(50));
    const auto snap = session.snapshot();
    if (!first && snap->map) {
      first = snap->map;
      first_path = snap->trajectory;
    }
    if (!session.finished() && first) {
      // Within the hour only the first image and path were built; the pose moves on.
      EXPECT_EQ(snap->map, first);
      EXPECT_EQ(snap->trajectory, first_path);
      EXPECT_EQ(snap->pose.x, session.trajectory().back().pose.x);
    }
  }
  // The end of the source forces the final ones out.
  const auto last = session.snapshot();
  EXPECT_NE(last->map, first);
  EXPECT_EQ(last->trajectory->size(), rec->scans.size());
}

TEST(MappingSession, RecordedOdometryReachesTheMapper) {
  // Scans without returns cannot be matched: the pose is the motion prior, which with
  // use_odometry is the recorded odometry (0.5 m per scan along x).
  auto rec = std::make_shared<io::Recording>();
  for (int i = 0; i < 5; ++i) {
    io::RecordedScan r;
    r.scan.stamp = 10.0 + 0.1 * i;
    r.scan.angle_min = -2.0f;
    r.scan.angle_increment = 0.01f;
    r.scan.ranges.assign(400, 0.0f);
    r.odometry = Pose2D{0.5 * i, 0.0, 0.0};
    rec->scans.push_back(r);
  }
  for (const bool use : {true, false}) {
    SessionOptions o;
    slam::HectorOptions& h = optionsOf<slam::HectorOptions>(o.mappers, "hector");
    h.use_odometry = use;
    h.constant_velocity_prior = false;
    MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
    ASSERT_TRUE(session.start());
    runToEnd(session);
    ASSERT_EQ(session.trajectory().size(), 5u);
    EXPECT_NEAR(session.trajectory().back().pose.x, use ? 2.0 : 0.0, 1e-9) << use;
  }
}

TEST(MappingSession, ResetMapStartsAfresh) {
  const auto rec = labRecording(6.0);
  auto player = std::make_unique<RecordingPlayer>(rec, 0.0);
  MappingSession session(std::move(player));
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 150; ++i) session.step(milliseconds(50));
  ASSERT_TRUE(session.snapshot()->map);
  const uint64_t revision = session.snapshot()->map->revision;
  session.resetMap();
  const auto cleared = session.snapshot();
  EXPECT_FALSE(cleared->map);
  EXPECT_FALSE(cleared->has_pose);
  EXPECT_TRUE(cleared->trajectory->empty());
  EXPECT_FALSE(cleared->mapper_counters);
  EXPECT_EQ(session.mapper()->scans(), 0u);
  EXPECT_TRUE(session.trajectory().empty());
  EXPECT_FALSE(session.currentMap().ok());
  session.step(milliseconds(50));
  const auto again = session.snapshot();
  ASSERT_TRUE(again->map);
  EXPECT_GT(again->map->revision, revision);  // revisions only grow within a session
  EXPECT_EQ(session.trajectory().size(), 1u);
  EXPECT_EQ(again->pose.x, 0.0);  // the first scan after the reset is the new origin
}

TEST(MappingSession, RestartMappingSwitchesTheMapperWithNewOptions) {
  const auto rec = labRecording(6.0);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0));
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 40; ++i) session.step(milliseconds(50));
  ASSERT_NE(hectorOf(session), nullptr);

  MapperSettings m = session.mapperSettings();
  EXPECT_EQ(m.mapper, "hector");
  m.mapper = "rbpf";
  optionsOf<slam::RbpfMapperOptions>(m, "rbpf").filter.particles = 5;
  optionsOf<slam::RbpfMapperOptions>(m, "rbpf").filter.linearUpdate = 0.2;
  m.setResolution(0.1);                                              // every mapper's cells
  optionsOf<slam::HectorOptions>(m, "hector").map_resolution = 0.3;  // follows the running one's
  ASSERT_TRUE(session.restartMapping(m));
  EXPECT_EQ(hectorOf(session), nullptr);
  ASSERT_NE(filterOf(session), nullptr);
  EXPECT_EQ(session.mapperSettings().mapper, "rbpf");
  const auto& running = optionsOf<slam::RbpfMapperOptions>(session.mapperSettings(), "rbpf");
  EXPECT_EQ(running.filter.particles, 5);
  EXPECT_DOUBLE_EQ(running.filter.delta, 0.1);
  EXPECT_DOUBLE_EQ(
      optionsOf<slam::HectorOptions>(session.mapperSettings(), "hector").map_resolution, 0.1);
  EXPECT_EQ(optionsOf<slam::RbpfMapperOptions>(session.options().mappers, "rbpf").filter.particles,
            5);
  EXPECT_FALSE(session.snapshot()->particles);  // a new map
  for (int i = 0; i < 40; ++i) session.step(milliseconds(50));
  const auto snap = session.snapshot();
  ASSERT_TRUE(snap->particles);
  EXPECT_EQ(snap->particles->size(), 5u);
  EXPECT_EQ(snap->mapper, "rbpf");
  ASSERT_TRUE(snap->map);
  EXPECT_DOUBLE_EQ(snap->map->resolution, 0.1);

  // Invalid settings of either mapper are refused with the option named; nothing changes.
  MapperSettings bad = session.mapperSettings();
  bad.mapper = "hector";
  optionsOf<slam::HectorOptions>(bad, "hector").update_factor_free = 0.5;
  Status st = session.restartMapping(bad);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().find("Hector: update_factor_free"), std::string::npos) << st.error();
  bad = session.mapperSettings();
  optionsOf<slam::RbpfMapperOptions>(bad, "rbpf").filter.particles = 0;
  st = session.restartMapping(bad);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().find("Particle filter: particles"), std::string::npos) << st.error();
  EXPECT_FALSE(validate(bad));
  bad = session.mapperSettings();
  bad.mapper = "no-such-mapper";
  st = session.restartMapping(bad);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().find("hector, rbpf"), std::string::npos) << st.error();
  EXPECT_EQ(session.mapperSettings().mapper, "rbpf");
  EXPECT_EQ(session.snapshot()->particles->size(), 5u);

  // Only the resolution changes: the mapper and the filter's options stay.
  MapperSettings finer = session.mapperSettings();
  finer.setResolution(0.05);
  ASSERT_TRUE(session.restartMapping(finer));
  EXPECT_EQ(session.mapperSettings().mapper, "rbpf");
  EXPECT_EQ(optionsOf<slam::RbpfMapperOptions>(session.mapperSettings(), "rbpf").filter.particles,
            5);
  EXPECT_DOUBLE_EQ(session.mapperSettings().resolution(), 0.05);
}

TEST(MappingSession, MappingOffLeavesTheMapOut) {
  SessionOptions o;
  o.mapping = false;
  MappingSession session(std::make_unique<RecordingPlayer>(labRecording(1.0), 0.0), o);
  ASSERT_TRUE(session.start());
  runToEnd(session);
  const auto snap = session.snapshot();
  EXPECT_FALSE(snap->mapping);
  EXPECT_FALSE(snap->map);
  EXPECT_FALSE(snap->has_pose);
  EXPECT_TRUE(snap->trajectory->empty());
  EXPECT_EQ(snap->total_scans, 51u);
  const auto map = session.currentMap();
  ASSERT_FALSE(map.ok());
  EXPECT_NE(map.error().find("mapping is off"), std::string::npos);
}

TEST(MappingSession, SnapshotsCarryTheLatestScansInOrder) {
  SessionOptions o;
  o.mapping = false;
  const auto rec = labRecording(4.0);  // 201 scans, more than kRecentScans
  ASSERT_GT(rec->scans.size(), kRecentScans);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  EXPECT_TRUE(session.snapshot()->recent_scans->empty());
  ASSERT_TRUE(session.start());
  std::size_t checked = 0;
  for (int i = 0; i < 100000 && !session.finished(); ++i) {
    if (!session.step(milliseconds(50))) continue;
    const auto snap = session.snapshot();
    const ScanList& recent = *snap->recent_scans;
    ASSERT_EQ(recent.size(), std::min<std::size_t>(snap->scan_index, kRecentScans));
    ASSERT_EQ(recent.back(), snap->scan);
    // Element k is scan number scan_index - (n - 1 - k), i.e. recording scan scan_index - n + k.
    for (std::size_t k = 0; k < recent.size(); ++k) {
      const std::size_t number = snap->scan_index - recent.size() + k;  // 0-based
      ASSERT_EQ(recent[k]->stamp, rec->scans[number].scan.stamp) << "k " << k;
    }
    ++checked;
  }
  EXPECT_EQ(checked, rec->scans.size());
}

TEST(MappingSession, ScanTapSeesEveryScanInOrderUntilRemoved) {
  SessionOptions o;
  o.mapping = false;
  auto rec = labRecording(1.0);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  std::vector<double> stamps;
  session.setScanTap([&stamps](const io::RecordedScan& r) { stamps.push_back(r.scan.stamp); });
  ASSERT_TRUE(session.start());
  while (stamps.size() < 20) ASSERT_TRUE(session.step(std::chrono::milliseconds(100)));
  session.setScanTap({});
  runToEnd(session);
  ASSERT_EQ(stamps.size(), 20u);
  for (std::size_t i = 0; i < stamps.size(); ++i) EXPECT_EQ(stamps[i], rec->scans[i].scan.stamp);
  EXPECT_EQ(session.snapshot()->total_scans, rec->scans.size());
}

TEST(MappingSession, OnlyLms100SourcesOfferSensorControl) {
  MappingSession replay(std::make_unique<RecordingPlayer>(labRecording(0.1), 0.0));
  EXPECT_EQ(replay.sensorControl(), nullptr);
  MappingSession live(std::make_unique<Lms100Source>("127.0.0.1", 2111));
  EXPECT_NE(live.sensorControl(), nullptr);
  MappingSession emulated(std::make_unique<EmulatedLms100Source>());
  ASSERT_NE(emulated.sensorControl(), nullptr);
  // Before start the emulated source has no client: the request fails at once, with a reason.
  auto f = emulated.sensorControl()->applySettings({});
  ASSERT_EQ(f.wait_for(std::chrono::seconds(0)), std::future_status::ready);
  const Status s = f.get();
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.error().find("not running"), std::string::npos) << s.error();
}

TEST(MappingSession, InvalidMapperOptionsFailTheStart) {
  SessionOptions o;
  o.mappers.setResolution(5.0);
  MappingSession session(std::make_unique<RecordingPlayer>(labRecording(0.1), 0.0), o);
  const Status s = session.start();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("map_resolution"), std::string::npos) << s.error();
  EXPECT_EQ(session.snapshot()->source_status.state, "error");
  EXPECT_FALSE(session.running());
}

TEST(MapImage, CropsToTheKnownCellsWithAMargin) {
  slam::OccupancyGrid grid(0.1, 4.0);  // 40 x 40 cells around (0, 0)
  grid.setLogOdds(20, 21, 3.0f);       // occupied
  grid.setLogOdds(24, 18, -2.0f);      // free
  const MapImage image = MapImage::fromGrid(grid, 7);
  EXPECT_EQ(image.revision, 7u);
  EXPECT_EQ(image.known_cells, 2u);
  EXPECT_EQ(image.occupied_cells, 1u);
  EXPECT_EQ(image.known.min_x, 20);
  EXPECT_EQ(image.known.max_x, 24);
  EXPECT_EQ(image.known.min_y, 18);
  EXPECT_EQ(image.known.max_y, 21);
  EXPECT_EQ(image.at(20, 21), 95);
  EXPECT_EQ(image.at(0, 0), -1);

  const io::OccupancyMap m = cropToKnown(image, 2);
  EXPECT_EQ(m.width, 5 + 4);
  EXPECT_EQ(m.height, 4 + 4);
  EXPECT_NEAR(m.origin_x, image.origin_x + 18 * 0.1, 1e-12);
  EXPECT_NEAR(m.origin_y, image.origin_y + 16 * 0.1, 1e-12);
  EXPECT_EQ(m.at(2, 5), 95);
  EXPECT_EQ(m.at(6, 2), 12);
  EXPECT_EQ(knownCells(m), 2u);
  // The world position of a cell is kept.
  double wx = 0, wy = 0, ox = 0, oy = 0;
  m.cellToWorld(2, 5, wx, wy);
  ox = image.origin_x + 20.5 * 0.1;
  oy = image.origin_y + 21.5 * 0.1;
  EXPECT_NEAR(wx, ox, 1e-9);
  EXPECT_NEAR(wy, oy, 1e-9);

  // A margin beyond the grid is clipped; an empty image gives one unknown cell.
  EXPECT_EQ(cropToKnown(image, 1000).width, image.width);
  const MapImage empty = MapImage::fromGrid(slam::OccupancyGrid(0.1, 2.0), 1);
  EXPECT_TRUE(empty.known.empty());
  const io::OccupancyMap none = cropToKnown(empty);
  EXPECT_EQ(none.width, 1);
  EXPECT_EQ(none.data, std::vector<int8_t>{-1});
}

TEST(SourceSpec, RecordingsAreNamedWithFile) {
  auto a = parseSourceSpec("file:/data/run 1.bag");
  ASSERT_TRUE(a.ok()) << a.error();
  EXPECT_EQ(a->kind, SourceSpec::Kind::kRecording);
  EXPECT_EQ(a->path, "/data/run 1.bag");
  EXPECT_EQ(a->text(), "file:/data/run 1.bag");
  EXPECT_EQ(parseSourceSpec(a->text())->path, a->path);
  auto b = parseSourceSpec("  FILE:///tmp/x.log ");
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->path, "/tmp/x.log");
  auto c = parseSourceSpec("file:relative/run.bag");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->path, "relative/run.bag");
  auto d = parseSourceSpec("file:");
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().find("file:/data/run1.bag"), std::string::npos);
  // Other sources are as before.
  EXPECT_EQ(parseSourceSpec("10.0.0.2:2111")->kind, SourceSpec::Kind::kLms100);
  EXPECT_EQ(recordingSpec("/a.bag", 4.0).speed, 4.0);
}

TEST(SourceSpec, OpensARecordingAsAPlayer) {
  testing::TempDir dir;
  const std::string path = dir.file("lab.bag");
  ASSERT_TRUE(io::writeRosBag(*labRecording(1.0), path));

  std::unique_ptr<ScanSource> source = makeSource(recordingSpec(path, 0.0));
  auto* player = dynamic_cast<RecordingPlayer*>(source.get());
  ASSERT_NE(player, nullptr);
  EXPECT_EQ(player->size(), 51u);
  EXPECT_EQ(player->speed(), 0.0);
  EXPECT_NE(source->describe().find("lab.bag"), std::string::npos);

  // Progress is reported and can cancel.
  std::vector<double> fractions;
  RecordingSourceOptions o;
  o.speed = 2.0;
  o.progress = [&](double f) {
    fractions.push_back(f);
    return true;
  };
  auto opened = openRecordingSource(path, o);
  ASSERT_TRUE(opened.ok()) << opened.error();
  EXPECT_EQ(opened.value()->speed(), 2.0);
  o.progress = [](double) { return false; };
  auto cancelled = openRecordingSource(path, o);
  if (!fractions.empty()) {  // the reader reports progress: so it can be cancelled too
    ASSERT_FALSE(cancelled.ok());
    EXPECT_NE(cancelled.error().find("cancelled"), std::string::npos);
  }

  // A missing file names itself.
  try {
    makeSource(recordingSpec(dir.file("missing.bag")));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.bag"), std::string::npos) << e.what();
  }
}

TEST(SourceSpec, AnEmptyRecordingIsRefused) {
  testing::TempDir dir;
  const std::string path = dir.file("empty.log");
  { std::ofstream(path) << "# CARMEN log without laser lines\n"; }
  auto r = openRecordingSource(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("empty.log"), std::string::npos) << r.error();
}

}  // namespace
}  // namespace lidarmap::session
