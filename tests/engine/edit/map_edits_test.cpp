#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "edit/apply_edits.h"
#include "edit/edit_file.h"
#include "edit/map_edits.h"
#include "edit/nav_masks.h"
#include "io/map_file.h"
#include "testing/temp_dir.h"

namespace lidarmap::edit {
namespace {

using io::OccupancyMap;

// A 10 m x 8 m room at 0.05 m (200 x 160 cells, origin (-2, -1)): free inside, walls two cells
// thick around, unknown outside them; a 0.3 m "ghost" blob in the middle.
OccupancyMap room() {
  OccupancyMap m;
  m.width = 200;
  m.height = 160;
  m.resolution = 0.05;
  m.origin_x = -2.0;
  m.origin_y = -1.0;
  m.data.assign(200 * 160, OccupancyMap::kUnknown);
  for (int y = 10; y < 150; ++y) {
    for (int x = 10; x < 190; ++x) {
      const bool wall = x < 12 || x >= 188 || y < 12 || y >= 148;
      m.at(x, y) = wall ? 100 : 0;
    }
  }
  for (int y = 77; y < 83; ++y)
    for (int x = 97; x < 103; ++x) m.at(x, y) = 100;  // the ghost, centre (3.0, 3.0)
  return m;
}

MapEdit polygon(EditKind kind, std::vector<MapPoint> pts, int8_t value = 0, double speed = 0) {
  MapEdit e;
  e.kind = kind;
  e.points = std::move(pts);
  e.value = value;
  e.speed = speed;
  return e;
}

std::vector<MapPoint> square(double cx, double cy, double half) {
  return {{cx - half, cy - half}, {cx + half, cy - half}, {cx + half, cy + half}, {cx - half, cy + half}};
}

EditedMap apply(const OccupancyMap& raw, const MapEdits& edits) {
  auto r = applyEdits(raw, edits);
  EXPECT_TRUE(r.ok()) << r.error();
  return r.ok() ? std::move(r).value() : EditedMap{};
}

int8_t valueAt(const OccupancyMap& m, double x, double y) {
  auto c = m.worldToCell(x, y);
  return c ? m.at(c->x, c->y) : int8_t{-2};
}

TEST(MapEditsTest, ErasesAGhostToFreeAndMarksTheEditedCells) {
  const OccupancyMap raw = room();
  MapEdits edits;
  ASSERT_TRUE(edits.push(polygon(EditKind::kPaintPolygon, square(3.0, 3.0, 0.3), 0)).ok());
  const EditedMap e = apply(raw, edits);
  EXPECT_EQ(valueAt(raw, 3.0, 3.0), 100);
  EXPECT_EQ(valueAt(e.map, 3.0, 3.0), 0);
  std::size_t occupied_inside = 0;
  for (int y = 12; y < 148; ++y)
    for (int x = 12; x < 188; ++x) occupied_inside += e.map.at(x, y) == 100;
  EXPECT_EQ(occupied_inside, 0u);
  // 0.6 m square: 12 x 12 cell centres inside plus its outline's cells.
  EXPECT_GE(e.edited_cells, 144u);
  EXPECT_LE(e.edited_cells, 14u * 14u);
  EXPECT_EQ(e.edited[e.map.index(100, 80)], 1);
  EXPECT_EQ(e.edited[e.map.index(20, 20)], 0);
  // The raw map is untouched, and nothing else changed.
  std::size_t changed = 0;
  for (std::size_t k = 0; k < raw.data.size(); ++k) changed += raw.data[k] != e.map.data[k];
  EXPECT_EQ(changed, 36u);
}

TEST(MapEditsTest, AWallLineIsFourConnected) {
  const OccupancyMap raw = room();
  MapEdits edits;
  MapEdit line = polygon(EditKind::kPaintLine, {{0.0, 0.0}, {2.0, 1.3}}, 100);
  ASSERT_TRUE(edits.push(line).ok());
  const EditedMap e = apply(raw, edits);
  // Every painted cell has a painted 4-neighbour (no diagonal-only steps), ends included.
  std::size_t painted = 0;
  for (int y = 1; y + 1 < e.map.height; ++y) {
    for (int x = 1; x + 1 < e.map.width; ++x) {
      if (!e.edited[e.map.index(x, y)]) continue;
      ++painted;
      const int n = e.edited[e.map.index(x + 1, y)] + e.edited[e.map.index(x - 1, y)] +
                    e.edited[e.map.index(x, y + 1)] + e.edited[e.map.index(x, y - 1)];
      EXPECT_GE(n, 1) << x << "," << y;
      EXPECT_EQ(e.map.at(x, y), 100);
    }
  }
  EXPECT_GE(painted, 40u + 26u);  // |dx| + |dy| cells at least
  EXPECT_EQ(valueAt(e.map, 1.0, 0.65), 100);
}

TEST(MapEditsTest, FillsTheConnectedRegionOfTheSameClass) {
  const OccupancyMap raw = room();
  MapEdits edits;
  ASSERT_TRUE(edits.push(polygon(EditKind::kFill, {{-1.5, -0.7}}, 0)).ok());  // outside: unknown
  const EditedMap e = apply(raw, edits);
  EXPECT_EQ(valueAt(e.map, -1.9, -0.9), 0);
  EXPECT_EQ(valueAt(e.map, 3.0, 3.0), 100);  // inside the walls: another region
  EXPECT_EQ(valueAt(e.map, 1.0, 1.0), 0);
  EXPECT_EQ(e.edited_cells, static_cast<std::size_t>(200 * 160 - 180 * 140));
}

TEST(MapEditsTest, CropsToTheCellsInTheRectangle) {
  const OccupancyMap raw = room();
  MapEdits edits;
  ASSERT_TRUE(edits.push(polygon(EditKind::kCrop, {{7.97, 6.99}, {-1.51, -0.52}})).ok());
  const EditedMap e = apply(raw, edits);
  // Centres from x = -1.475 (cell 10) to 7.925 (cell 198); y = -0.475 (cell 10) to 6.975 (159).
  EXPECT_EQ(e.map.width, 189);
  EXPECT_EQ(e.map.height, 150);
  EXPECT_NEAR(e.map.origin_x, -1.5, 1e-12);
  EXPECT_NEAR(e.map.origin_y, -0.5, 1e-12);
  EXPECT_EQ(e.map.at(0, 0), raw.at(10, 10));
  EXPECT_EQ(valueAt(e.map, 3.0, 3.0), 100);
}

TEST(MapEditsTest, RotatesSoThatTheChosenWallIsLevelAndTheFrameFollows) {
  // A room turned by 10 degrees: its walls run at 10 degrees; levelling one turns it back.
  OccupancyMap raw;
  raw.width = raw.height = 240;
  raw.resolution = 0.05;
  raw.origin_x = raw.origin_y = -6.0;
  raw.data.assign(240 * 240, -1);
  const double a = 10.0 * M_PI / 180.0;
  for (int y = 0; y < 240; ++y) {
    for (int x = 0; x < 240; ++x) {
      double wx, wy;
      raw.cellToWorld(x, y, wx, wy);
      const double u = std::cos(a) * wx + std::sin(a) * wy, v = -std::sin(a) * wx + std::cos(a) * wy;
      if (std::abs(u) < 4.0 && std::abs(v) < 3.0) raw.at(x, y) = (std::abs(u) > 3.9 || std::abs(v) > 2.9) ? 100 : 0;
    }
  }
  const MapPoint w0{std::cos(a) * -3.0 - std::sin(a) * 2.95, std::sin(a) * -3.0 + std::cos(a) * 2.95};
  const MapPoint w1{std::cos(a) * 3.0 - std::sin(a) * 2.95, std::sin(a) * 3.0 + std::cos(a) * 2.95};
  EXPECT_NEAR(levellingAngle(w0, w1), -a, 1e-12);
  EXPECT_NEAR(levellingAngle(w1, w0), -a, 1e-12);  // a wall has no direction
  MapEdits edits;
  MapEdit rot;
  rot.kind = EditKind::kRotate;
  rot.angle = levellingAngle(w0, w1);
  ASSERT_TRUE(edits.push(rot).ok());
  const EditedMap e = apply(raw, edits);
  EXPECT_NEAR(e.frame.theta, -a, 1e-12);
  // The top wall now lies on the rows of y = 2.9..3.0: count its occupied cells per row.
  int rows_with_wall = 0;
  for (int y = 0; y < e.map.height; ++y) {
    int n = 0;
    for (int x = 0; x < e.map.width; ++x) {
      double wx, wy;
      e.map.cellToWorld(x, y, wx, wy);
      if (wy > 2.0 && std::abs(wx) < 3.0 && e.map.at(x, y) == 100) ++n;
    }
    if (n > 60) ++rows_with_wall;  // a level row of the wall (120 cells long)
  }
  EXPECT_GE(rows_with_wall, 2);
  EXPECT_LE(rows_with_wall, 4);
  // A pose of the trajectory turns with the map.
  const Pose2D p = e.frame.compose(Pose2D{w0.x, w0.y, a});
  EXPECT_NEAR(p.x, -3.0, 1e-9);
  EXPECT_NEAR(p.y, 2.95, 1e-9);
  EXPECT_NEAR(p.theta, 0.0, 1e-12);
  EXPECT_EQ(valueAt(e.map, 0.0, 0.0), 0);
  EXPECT_EQ(valueAt(e.map, 0.0, 2.97), 100);
}

TEST(MapEditsTest, SetsTheOriginAndCarriesZonesThroughFrameChanges) {
  const OccupancyMap raw = room();
  MapEdits edits;
  ASSERT_TRUE(edits.push(polygon(EditKind::kKeepoutZone, square(3.0, 3.0, 0.5))).ok());
  ASSERT_TRUE(edits.push(polygon(EditKind::kSetOrigin, {{1.0, 2.0}})).ok());
  const EditedMap e = apply(raw, edits);
  EXPECT_NEAR(e.map.origin_x, -3.0, 1e-12);
  EXPECT_NEAR(e.map.origin_y, -3.0, 1e-12);
  EXPECT_EQ(e.map.data, raw.data);  // the cells do not move
  ASSERT_EQ(e.zones.size(), 1u);
  EXPECT_NEAR(e.zones[0].polygon[0].x, 1.5, 1e-12);
  EXPECT_NEAR(e.zones[0].polygon[0].y, 0.5, 1e-12);
  const Pose2D p = e.frame.compose(Pose2D{1.0, 2.0, 0.3});
  EXPECT_NEAR(p.x, 0.0, 1e-12);
  EXPECT_NEAR(p.y, 0.0, 1e-12);
  EXPECT_NEAR(p.theta, 0.3, 1e-12);
  // The keepout cells follow: they are occupied in the costmap's map and in the mask.
  EXPECT_EQ(valueAt(withKeepoutOccupied(e), 2.0, 1.0), 100);
  EXPECT_EQ(valueAt(keepoutMask(e), 2.0, 1.0), 100);
  EXPECT_EQ(valueAt(keepoutMask(e), 0.0, 0.0), 0);
}

// Every kind: push changes the result, undo gives the previous one back, redo the same again.
TEST(MapEditsTest, UndoAndRedoOverEveryEditKind) {
  const OccupancyMap raw = room();
  MapEdit rot;
  rot.kind = EditKind::kRotate;
  rot.angle = 0.2;
  const std::vector<MapEdit> all = {
      polygon(EditKind::kPaintPolygon, square(3.0, 3.0, 0.3), 0),
      polygon(EditKind::kPaintLine, {{0.0, 0.0}, {1.0, 0.0}}, 100),
      polygon(EditKind::kFill, {{-1.9, -0.9}}, 0),
      polygon(EditKind::kCrop, {{-1.0, -0.5}, {7.0, 6.0}}),
      rot,
      polygon(EditKind::kSetOrigin, {{0.5, 0.5}}),
      polygon(EditKind::kKeepoutZone, square(1.0, 1.0, 0.4)),
      polygon(EditKind::kSpeedZone, square(2.0, 1.0, 0.4), 0, 30.0),
  };
  MapEdits edits;
  std::vector<EditedMap> states{apply(raw, edits)};
  for (const MapEdit& ed : all) {
    ASSERT_TRUE(edits.push(ed).ok()) << editKindName(ed.kind);
    states.push_back(apply(raw, edits));
    const EditedMap& before = states[states.size() - 2];
    const EditedMap& after = states.back();
    const bool differs = before.map.data != after.map.data || before.map.width != after.map.width ||
                         before.map.origin_x != after.map.origin_x ||
                         before.zones.size() != after.zones.size();
    EXPECT_TRUE(differs) << editKindName(ed.kind);
    EXPECT_TRUE(after.warnings.empty()) << after.warnings.front();
  }
  for (std::size_t k = all.size(); k > 0; --k) {
    ASSERT_TRUE(edits.undo());
    const EditedMap e = apply(raw, edits);
    EXPECT_EQ(e.map.data, states[k - 1].map.data) << editKindName(all[k - 1].kind);
    EXPECT_EQ(e.map.origin_x, states[k - 1].map.origin_x);
    EXPECT_EQ(e.zones.size(), states[k - 1].zones.size());
  }
  EXPECT_FALSE(edits.undo());
  for (std::size_t k = 1; k <= all.size(); ++k) {
    ASSERT_TRUE(edits.redo());
    const EditedMap e = apply(raw, edits);
    EXPECT_EQ(e.map.data, states[k].map.data) << editKindName(all[k - 1].kind);
    EXPECT_EQ(e.frame.theta, states[k].frame.theta);
  }
  EXPECT_FALSE(edits.redo());
  // A new edit after an undo forgets what could have been redone.
  edits.undo();
  ASSERT_TRUE(edits.push(all[0]).ok());
  EXPECT_FALSE(edits.canRedo());
}

TEST(MapEditsTest, RejectsBadEdits) {
  MapEdits edits;
  EXPECT_FALSE(edits.push(polygon(EditKind::kPaintPolygon, {{0, 0}, {1, 0}}, 0)).ok());
  EXPECT_FALSE(edits.push(polygon(EditKind::kPaintLine, {{0, 0}, {1, 0}}, 50)).ok());
  EXPECT_FALSE(edits.push(polygon(EditKind::kCrop, {{0, 0}, {1, 0}})).ok());
  EXPECT_FALSE(edits.push(polygon(EditKind::kSpeedZone, square(0, 0, 1), 0, 120.0)).ok());
  EXPECT_TRUE(edits.empty());
}

TEST(MapEditsTest, ReappliedToANewMapSkipsWhatFallsOffIt) {
  MapEdits edits;
  ASSERT_TRUE(edits.push(polygon(EditKind::kPaintPolygon, square(3.0, 3.0, 0.3), 0)).ok());
  ASSERT_TRUE(edits.push(polygon(EditKind::kPaintPolygon, square(30.0, 3.0, 0.3), 0)).ok());
  const EditedMap e = apply(room(), edits);
  EXPECT_EQ(valueAt(e.map, 3.0, 3.0), 0);
  ASSERT_EQ(e.warnings.size(), 1u);
  EXPECT_EQ(e.warnings[0], "edit 2 (paint_polygon) is outside the map");
}

TEST(EditFileTest, RoundTripsExactlyAndIsStrict) {
  MapEdits edits;
  edits.setSpeedLimitType(SpeedLimitType::kAbsolute);
  MapEdit rot;
  rot.kind = EditKind::kRotate;
  rot.angle = 0.1234567890123;
  ASSERT_TRUE(edits.push(polygon(EditKind::kPaintPolygon, square(3.1, 2.9, 0.3), -1)).ok());
  ASSERT_TRUE(edits.push(rot).ok());
  ASSERT_TRUE(edits.push(polygon(EditKind::kSpeedZone, square(1.0 / 3.0, 1.0, 0.4), 0, 0.35)).ok());
  ASSERT_TRUE(edits.push(polygon(EditKind::kSetOrigin, {{0.1, 0.7}})).ok());
  testing::TempDir dir;
  ASSERT_TRUE(saveEdits(edits, dir.file("e.yaml")).ok());
  auto back = loadEdits(dir.file("e.yaml"));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_TRUE(*back == edits);
  EXPECT_FALSE(parseEdits("edits: [{kind: fill, value: 0, points: [[0, 0]], colour: 3}]\n").ok());
  EXPECT_FALSE(parseEdits("edits: [{kind: fill, points: [[0, 0]]}]\n").ok());
  EXPECT_FALSE(parseEdits("edits: [{kind: smudge, points: [[0, 0]]}]\n").ok());
  EXPECT_FALSE(parseEdits("edit: []\n").ok());
  auto err = parseEdits("edits: [{kind: speed_zone, speed: 300, points: [[0, 0], [1, 0], [1, 1]]}]\n");
  ASSERT_FALSE(err.ok());
  EXPECT_NE(err.error().find("edit 1"), std::string::npos) << err.error();
}

// The navigation set: map, keepout and speed masks of the map's size, resolution and origin,
// cell for cell; reloaded with our loader under ROS 1 and Nav2 rules they give the same cells.
TEST(NavMasksTest, ExportedSetLinesUpAndReloadsUnderBothRules) {
  const OccupancyMap raw = room();
  MapEdits edits;
  ASSERT_TRUE(edits.push(polygon(EditKind::kPaintPolygon, square(3.0, 3.0, 0.3), 0)).ok());
  ASSERT_TRUE(edits.push(polygon(EditKind::kKeepoutZone, square(1.0, 1.0, 0.4))).ok());
  ASSERT_TRUE(edits.push(polygon(EditKind::kSpeedZone, square(5.0, 4.0, 1.0), 0, 30.0)).ok());
  ASSERT_TRUE(edits.push(polygon(EditKind::kSpeedZone, square(5.5, 4.0, 0.5), 0, 55.0)).ok());
  ASSERT_TRUE(edits.push(polygon(EditKind::kSetOrigin, {{-1.0, -0.5}})).ok());
  const EditedMap e = apply(raw, edits);
  testing::TempDir dir;
  auto paths = exportNavigationSet(e, dir.file("site.yaml"));
  ASSERT_TRUE(paths.ok()) << paths.error();
  EXPECT_EQ(paths->keepout_mask, dir.file("site_keepout_mask.yaml"));
  const OccupancyMap keepout = keepoutMask(e);
  const SpeedMask speed = speedMask(e);
  EXPECT_EQ(speed.info.type, 1);
  for (auto rules : {io::MapLoadOptions::Rules::kRos1, io::MapLoadOptions::Rules::kNav2}) {
    io::MapLoadOptions o;
    o.rules = rules;
    auto map = io::loadMap(paths->map, o);
    auto km = io::loadMap(paths->keepout_mask, o);
    auto sm = io::loadMap(paths->speed_mask, o);
    ASSERT_TRUE(map.ok() && km.ok() && sm.ok());
    for (const auto* m : {&map->map, &km->map, &sm->map}) {
      EXPECT_EQ(m->width, e.map.width);
      EXPECT_EQ(m->height, e.map.height);
      EXPECT_EQ(m->resolution, e.map.resolution);
      EXPECT_NEAR(m->origin_x, e.map.origin_x, 1e-9);
      EXPECT_NEAR(m->origin_y, e.map.origin_y, 1e-9);
    }
    EXPECT_EQ(map->map.data, e.map.data);  // the room's cells are 0 / 100 / -1: trinary exact
    EXPECT_EQ(km->map.data, keepout.data);
    EXPECT_EQ(sm->map.data, speed.mask.data);
    // Cell for cell: the keepout zone's centre, (2, 1.5) in the new frame, in map and mask.
    const auto c = km->map.worldToCell(2.0, 1.5);
    ASSERT_TRUE(c);
    EXPECT_EQ(km->map.at(c->x, c->y), 100);
    EXPECT_EQ(map->map.worldToCell(2.0, 1.5)->x, c->x);
    EXPECT_EQ(speedLimit(speed.info, valueAt(sm->map, 5.5, 4.5)), 30.0);
    EXPECT_EQ(speedLimit(speed.info, valueAt(sm->map, 6.5, 4.5)), 55.0);  // the later zone wins
    EXPECT_EQ(speedLimit(speed.info, sm->map.at(0, 0)), 0.0);  // no limit
  }
  std::ifstream in(paths->speed_params);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("type: 1"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("base: 0.0"), std::string::npos);
  EXPECT_NE(text.str().find("multiplier: 1.0"), std::string::npos);
  EXPECT_NE(text.str().find("yaml_filename: \"site_speed_mask.yaml\""), std::string::npos);
  std::ifstream mask_yaml(paths->speed_mask);
  std::stringstream my;
  my << mask_yaml.rdbuf();
  EXPECT_NE(my.str().find("mode: raw"), std::string::npos) << my.str();
}

TEST(NavMasksTest, AbsoluteSpeedLimits) {
  MapEdits edits;
  edits.setSpeedLimitType(SpeedLimitType::kAbsolute);
  ASSERT_TRUE(edits.push(polygon(EditKind::kSpeedZone, square(5.0, 4.0, 1.0), 0, 0.3)).ok());
  ASSERT_TRUE(edits.push(polygon(EditKind::kSpeedZone, square(2.0, 4.0, 1.0), 0, 1.5)).ok());
  const SpeedMask s = speedMask(apply(room(), edits));
  EXPECT_EQ(s.info.type, 2);
  EXPECT_DOUBLE_EQ(s.info.multiplier, 0.015);
  EXPECT_NEAR(speedLimit(s.info, valueAt(s.mask, 5.0, 4.0)), 0.3, 0.0075);
  EXPECT_NEAR(speedLimit(s.info, valueAt(s.mask, 2.0, 4.0)), 1.5, 1e-12);
}

}  // namespace
}  // namespace lidarmap::edit
