// Map edits in the mapping session: the snapshot's map is the edited map, the raw one is kept,
// the trajectory and pose turn with a rotation, the costmap shows a keepout zone lethal, the
// edits stay through a reset, and a finished session's snapshot can be edited again.
#include <gtest/gtest.h>

#include <cmath>

#include "session/edited_snapshot.h"
#include "session/mapping_session.h"
#include "session/recording_player.h"
#include "testing/sim_recording.h"

namespace lidarmap::session {
namespace {

using std::chrono::milliseconds;

std::shared_ptr<const edit::MapEdits> rotateAndKeepout(double angle) {
  auto e = std::make_shared<edit::MapEdits>();
  edit::MapEdit rot;
  rot.kind = edit::EditKind::kRotate;
  rot.angle = angle;
  EXPECT_TRUE(e->push(rot).ok());
  edit::MapEdit zone;
  zone.kind = edit::EditKind::kKeepoutZone;
  zone.points = {{0.5, 0.5}, {1.3, 0.5}, {1.3, 1.3}, {0.5, 1.3}};
  EXPECT_TRUE(e->push(zone).ok());
  return e;
}

uint8_t masterAt(const Snapshot& s, double x, double y) {
  const CostImage& c = *s.costmap->layer(CostLayer::kMaster);
  const int cx = static_cast<int>(std::floor((x - c.origin_x) / c.resolution));
  const int cy = static_cast<int>(std::floor((y - c.origin_y) / c.resolution));
  return c.at(cx, cy);
}

TEST(EditedMapSession, MapPathAndCostmapFollowTheEdits) {
  const auto rec = testing::simulatedRecording("room", 6.0);
  SessionOptions o;
  o.publish_interval = milliseconds(0);
  o.costmap_interval = milliseconds(0);
  const double angle = M_PI / 2;
  o.edits = rotateAndKeepout(angle);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 100000 && !session.finished(); ++i) session.step(milliseconds(50));
  const auto snap = session.snapshot();
  ASSERT_TRUE(snap->map && snap->raw_map && snap->edits && snap->costmap);
  // A quarter turn: the edited grid holds the raw one's known cells turned (width and height of
  // their box swap), with 5 unknown cells around them.
  EXPECT_EQ(snap->raw_map->known_cells, snap->map->known_cells);
  EXPECT_EQ(snap->map->known.width(), snap->raw_map->known.height());
  EXPECT_EQ(snap->map->known.height(), snap->raw_map->known.width());
  EXPECT_NEAR(snap->map->width, snap->raw_map->known.height() + 10, 1);
  EXPECT_NEAR(snap->map->height, snap->raw_map->known.width() + 10, 1);
  // The path turns with the map: every pose is the raw pose turned by the angle.
  const std::vector<StampedPose> raw = session.trajectory();
  ASSERT_EQ(raw.size(), snap->trajectory->size());
  const Pose2D turn{0, 0, angle};
  for (std::size_t k = 0; k < raw.size(); ++k) {
    const Pose2D want = turn.compose(raw[k].pose);
    ASSERT_NEAR((*snap->trajectory)[k].x, want.x, 1e-9) << k;
    ASSERT_NEAR((*snap->trajectory)[k].y, want.y, 1e-9) << k;
    ASSERT_NEAR((*snap->trajectory)[k].theta, want.theta, 1e-9) << k;
  }
  EXPECT_NEAR(snap->pose.theta, turn.compose(raw.back().pose).theta, 1e-9);
  // The costmap is in the edited frame: the keepout zone is lethal, the master matches the map.
  const CostImage& master = *snap->costmap->layer(CostLayer::kMaster);
  EXPECT_EQ(master.width, snap->map->width);
  EXPECT_NEAR(master.origin_x, snap->map->origin_x, 1e-9);
  EXPECT_EQ(masterAt(*snap, 0.9, 0.9), costmap::kLethalObstacle);
  // The map saved is the edited one, uncropped (so that masks line up with it).
  auto saved = session.currentMap();
  ASSERT_TRUE(saved.ok());
  EXPECT_EQ(saved->width, snap->map->width);
  EXPECT_EQ(saved->data, snap->map->cells);

  // A finished session's snapshot, edited again: without edits the raw map and path come back.
  auto plain = reeditSnapshot(*snap, nullptr, o.costmap_params);
  ASSERT_TRUE(plain.ok()) << plain.error();
  EXPECT_EQ((*plain)->map, snap->raw_map);
  EXPECT_FALSE((*plain)->edits);
  for (std::size_t k = 0; k < raw.size(); ++k)
    ASSERT_NEAR((*(*plain)->trajectory)[k].x, raw[k].pose.x, 1e-9) << k;
  EXPECT_LT(masterAt(**plain, 0.9, 0.9), costmap::kInscribedInflatedObstacle);
  // And with the edits again: the same map as the session made.
  auto again = reeditSnapshot(**plain, o.edits, o.costmap_params);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ((*again)->map->cells, snap->map->cells);
  EXPECT_NEAR((*(*again)->trajectory)[7].x, (*snap->trajectory)[7].x, 1e-9);
  EXPECT_EQ(masterAt(**again, 0.9, 0.9), costmap::kLethalObstacle);
}

TEST(EditedMapSession, EditsSurviveAResetAndApplyToTheNewMap) {
  const auto rec = testing::simulatedRecording("room", 8.0);
  SessionOptions o;
  o.publish_interval = milliseconds(0);
  o.costmap_interval = milliseconds(0);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 150; ++i) session.step(milliseconds(50));
  session.setEdits(rotateAndKeepout(0.0));
  ASSERT_TRUE(session.snapshot()->edits);
  EXPECT_EQ(masterAt(*session.snapshot(), 0.9, 0.9), costmap::kLethalObstacle);
  session.resetMap();
  EXPECT_FALSE(session.snapshot()->edits);  // no map yet
  for (int i = 0; i < 100000 && !session.finished(); ++i) session.step(milliseconds(50));
  const auto snap = session.snapshot();
  ASSERT_TRUE(snap->edits && snap->map);
  EXPECT_EQ(snap->edits->zones.size(), 1u);
  EXPECT_EQ(masterAt(*snap, 0.9, 0.9), costmap::kLethalObstacle);
  // Edits off again.
  session.setEdits(nullptr);
  EXPECT_FALSE(session.snapshot()->edits);
  EXPECT_FALSE(session.snapshot()->raw_map);
  EXPECT_LT(masterAt(*session.snapshot(), 0.9, 0.9), costmap::kInscribedInflatedObstacle);
}

}  // namespace
}  // namespace lidarmap::session
