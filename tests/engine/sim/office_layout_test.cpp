#include "sim/office_layout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "sim/clearance_grid.h"
#include "sim/world.h"

namespace lidarmap::sim {
namespace {

using Rect = OfficeLayout::Rect;
using RoomKind = OfficeLayout::RoomKind;

// The seeds the layout tests walk through; each builds a different building.
constexpr uint64_t kSeeds[] = {1, 2, 3, 4, 5, 6, 7, 8};
// The clearance the office is explored with (RobotPath::forWorld) and the planning cell the
// explorer uses for it (the 0.08 m cap of robot_path_explore.cpp).
constexpr double kClearance = 0.3;  // m
constexpr double kPlanCell = 0.08;  // m

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool sameWorld(const World& a, const World& b) {
  if (a.segments().size() != b.segments().size()) return false;
  if (a.circles().size() != b.circles().size()) return false;
  for (std::size_t k = 0; k < a.segments().size(); ++k) {
    const Segment &s = a.segments()[k], &t = b.segments()[k];
    if (!sameBits(s.x0, t.x0) || !sameBits(s.y0, t.y0) || !sameBits(s.x1, t.x1) ||
        !sameBits(s.y1, t.y1)) {
      return false;
    }
  }
  for (std::size_t k = 0; k < a.circles().size(); ++k) {
    const Circle &c = a.circles()[k], &d = b.circles()[k];
    if (!sameBits(c.cx, d.cx) || !sameBits(c.cy, d.cy) || !sameBits(c.r, d.r)) return false;
  }
  return true;
}

bool inside(const Rect& outer, const Rect& r) {
  return r.x0 >= outer.x0 && r.y0 >= outer.y0 && r.x1 <= outer.x1 && r.y1 <= outer.y1;
}

bool overlaps(const Rect& a, const Rect& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

// The cells of `grid` whose bound reaches `clearance`, 8-connected to the cell of (x, y).
std::vector<uint8_t> reachable(const ClearanceGrid& grid, double x, double y, double clearance) {
  const int nx = grid.nx(), ny = grid.ny();
  std::vector<uint8_t> seen(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0);
  int si = 0, sj = 0;
  if (!grid.cellOf(x, y, si, sj) || grid.clearance(si, sj) < clearance) return seen;
  std::vector<std::pair<int, int>> stack{{si, sj}};
  seen[grid.index(si, sj)] = 1;
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= nx || b >= ny || seen[grid.index(a, b)] != 0) continue;
        if (grid.clearance(a, b) < clearance) continue;
        seen[grid.index(a, b)] = 1;
        stack.push_back({a, b});
      }
    }
  }
  return seen;
}

// The area of the reached cells whose centres lie in r, m^2.
double reachedIn(const ClearanceGrid& grid, const std::vector<uint8_t>& seen, const Rect& r) {
  double area = 0.0;
  for (int j = 0; j < grid.ny(); ++j) {
    for (int i = 0; i < grid.nx(); ++i) {
      if (seen[grid.index(i, j)] == 0) continue;
      double x, y;
      grid.cellCentre(i, j, x, y);
      if (x > r.x0 && x < r.x1 && y > r.y0 && y < r.y1) area += grid.cellSize() * grid.cellSize();
    }
  }
  return area;
}

TEST(OfficeLayoutTest, DeterministicForASeed) {
  const OfficeLayout a(1), b(1), c(2);
  EXPECT_TRUE(sameWorld(a.world(), b.world()));
  EXPECT_TRUE(sameWorld(a.world(), World::office(1)));
  EXPECT_TRUE(sameWorld(a.world(), World::builtin("office")));
  EXPECT_EQ(World::builtin("office").name(), "office");
  EXPECT_FALSE(sameWorld(a.world(), c.world()));
  // Every seed another building.
  for (const uint64_t s : kSeeds) {
    if (s == 1) continue;
    EXPECT_FALSE(sameWorld(a.world(), World::office(s))) << "seed " << s;
  }
}

// The building is at least 60 m x 40 m, its rooms lie inside it, apart from each other and from
// the corridors, each has a door, doors are 0.9-1.0 m wide, and there are rooms with two doors,
// open-plan areas and a lobby.
TEST(OfficeLayoutTest, PlanHasRoomsDoorsAndOpenAreas) {
  for (const uint64_t s : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(s));
    const OfficeLayout office(s);
    const Rect& o = office.outline();
    EXPECT_GE(o.width(), 64.0);
    EXPECT_LE(o.width(), 72.0 + 1e-9);
    EXPECT_GE(o.height(), 40.0 - 1e-9);
    EXPECT_LE(o.height(), 44.0 + 1e-9);
    const Bounds b = office.world().bounds();
    EXPECT_NEAR(b.max_x - b.min_x, o.width(), 1e-9);
    EXPECT_NEAR(b.max_y - b.min_y, o.height(), 1e-9);
    EXPECT_GE(b.max_x - b.min_x, 60.0);
    EXPECT_GE(b.max_y - b.min_y, 40.0);

    ASSERT_GE(office.corridors().size(), 5u);  // two long ones and three or four across
    EXPECT_GE(office.corridors()[0].width(), 60.0);
    EXPECT_GE(office.corridors()[1].width(), 60.0);
    int two_doors = 0, open = 0, lobbies = 0;
    for (std::size_t k = 0; k < office.rooms().size(); ++k) {
      const OfficeLayout::Room& room = office.rooms()[k];
      EXPECT_TRUE(inside(o, room.interior)) << "room " << k;
      EXPECT_GE(std::min(room.interior.width(), room.interior.height()), 2.5) << "room " << k;
      for (const Rect& c : office.corridors()) EXPECT_FALSE(overlaps(room.interior, c));
      for (std::size_t m = k + 1; m < office.rooms().size(); ++m) {
        EXPECT_FALSE(overlaps(room.interior, office.rooms()[m].interior)) << k << " " << m;
      }
      ASSERT_FALSE(room.doors.empty()) << "room " << k;
      two_doors += room.doors.size() >= 2 ? 1 : 0;
      open += room.kind == RoomKind::kOpenPlan ? 1 : 0;
      lobbies += room.kind == RoomKind::kLobby ? 1 : 0;
    }
    EXPECT_GE(office.rooms().size(), 30u);
    EXPECT_GE(two_doors, 3);
    EXPECT_GE(open, 1);
    EXPECT_EQ(lobbies, 1);
    for (const OfficeLayout::Door& d : office.doors()) {
      if (d.open_plan) continue;
      const double width = std::max(d.gap.width(), d.gap.height());
      const double thickness = std::min(d.gap.width(), d.gap.height());
      EXPECT_GE(width, 0.9 - 1e-9);
      EXPECT_LE(width, 1.0 + 1e-9);
      EXPECT_NEAR(thickness, 0.15, 1e-9);  // inner walls; no door in an outer wall
    }
  }
}

// Walls have two faces: a beam from the middle of a corridor across it meets the corridor's
// wall, and a beam through the middle of each door's gap passes the wall (open-plan openings
// have a pillar in the middle).
TEST(OfficeLayoutTest, DoorsAreOpeningsInSolidWalls) {
  const OfficeLayout office(1);
  const World& w = office.world();
  for (const OfficeLayout::Door& d : office.doors()) {
    if (d.open_plan) continue;
    const double cx = 0.5 * (d.gap.x0 + d.gap.x1), cy = 0.5 * (d.gap.y0 + d.gap.y1);
    const bool across_x = d.gap.width() < d.gap.height();  // a wall along y: pass along x
    const double dx = across_x ? 1.0 : 0.0, dy = across_x ? 0.0 : 1.0;
    const double half = 0.5 * (across_x ? d.gap.width() : d.gap.height());
    // From 0.3 m before the wall to 0.3 m past it nothing is hit.
    const double r = w.raycast(cx - (half + 0.3) * dx, cy - (half + 0.3) * dy, dx, dy, 20.0);
    EXPECT_GT(r, 2.0 * half + 0.6) << "door at (" << cx << ", " << cy << ")";
  }
  // The long corridors' walls are 0.15 m thick: beside the gap the beam stops at the face.
  const Rect& a = office.corridors()[0];
  int solid = 0;
  for (double x = a.x0 + 0.5; x < a.x1 - 0.5; x += 0.5) {
    const double up = w.raycast(x, 0.5 * (a.y0 + a.y1), 0.0, 1.0, 20.0);
    if (std::abs(up - 0.5 * a.height()) < 1e-9) ++solid;
  }
  EXPECT_GT(solid, 60);
}

// From the start (the origin, in the lobby), the region that keeps the exploring clearance on
// the explorer's grid reaches every room and every corridor, and stays inside the building.
TEST(OfficeLayoutTest, EveryRoomIsReachableFromTheStart) {
  double least = 1e9;
  for (const uint64_t s : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(s));
    const OfficeLayout office(s);
    const ClearanceGrid grid(office.world(), kPlanCell);
    ASSERT_NEAR(grid.cellSize(), kPlanCell, 1e-12);
    const std::vector<uint8_t> seen = reachable(grid, 0.0, 0.0, kClearance);
    bool origin_in_lobby = false;
    for (const OfficeLayout::Room& room : office.rooms()) {
      if (room.kind == RoomKind::kLobby) {
        origin_in_lobby = room.interior.x0 < 0 && room.interior.x1 > 0 && room.interior.y0 < 0 &&
                          room.interior.y1 > 0;
      }
    }
    EXPECT_TRUE(origin_in_lobby);
    for (std::size_t k = 0; k < office.rooms().size(); ++k) {
      const double area = reachedIn(grid, seen, office.rooms()[k].interior);
      least = std::min(least, area);
      EXPECT_GE(area, 1.0) << "room " << k;
    }
    for (const Rect& c : office.corridors()) {
      EXPECT_GE(reachedIn(grid, seen, c), 0.3 * c.width() * c.height());
    }
    const Rect& o = office.outline();
    EXPECT_DOUBLE_EQ(reachedIn(grid, seen, o),
                     reachedIn(grid, seen, {o.x0 - 10, o.y0 - 10, o.x1 + 10, o.y1 + 10}));
  }
  RecordProperty("least_room_reached_m2", std::to_string(least));
}

}  // namespace
}  // namespace lidarmap::sim
