#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/clearance_grid.h"
#include "sim/robot_path.h"
#include "sim/simulated_scanner.h"
#include "sim/world.h"
#include "testing/test_data.h"

namespace lidarmap::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The raycast check allows 5 cm below the requested clearance for the 36 beams' coarse sampling
// of the surroundings (10 deg apart, 8 cm at 0.45 m).
constexpr double kCheckSlack = 0.05;  // m

std::string mapPath(const std::string& rel) { return testing::sharedPath("data/maps/" + rel); }

// The nearest surface around (x, y) seen by 36 beams, or +inf when none is within max_range.
double nearestByBeams(const World& world, double x, double y, double max_range) {
  double best = kInf;
  for (int k = 0; k < 36; ++k) {
    const double a = k * M_PI / 18.0;
    best = std::min(best, world.raycast(x, y, std::cos(a), std::sin(a), max_range));
  }
  return best;
}

// The fraction of the traversable area (cells of `grid` whose bound reaches `clearance`,
// 8-connected to the start's cell) within `radius` (m) of a pose sampled every 0.5 s.
double coverage(const ClearanceGrid& grid, const RobotPath& path, double clearance, double radius,
                double* area_m2) {
  const int nx = grid.nx(), ny = grid.ny();
  std::vector<uint8_t> region(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0);
  const Pose2D s = path.startPose();
  int si = 0, sj = 0;
  if (!grid.cellOf(s.x, s.y, si, sj) || grid.clearance(si, sj) < clearance) return 0.0;
  std::vector<std::pair<int, int>> stack{{si, sj}};
  region[grid.index(si, sj)] = 1;
  std::size_t total = 0;
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    ++total;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= nx || b >= ny || region[grid.index(a, b)] != 0) continue;
        if (grid.clearance(a, b) < clearance) continue;
        region[grid.index(a, b)] = 1;
        stack.push_back({a, b});
      }
    }
  }
  std::vector<uint8_t> seen(region.size(), 0);
  const int reach = static_cast<int>(std::ceil(radius / grid.cellSize())) + 1;
  for (double t = 0.0; t <= path.duration() + 0.5; t += 0.5) {
    const Pose2D p = path.poseAt(t);
    int ci = 0, cj = 0;
    if (!grid.cellOf(p.x, p.y, ci, cj)) continue;
    for (int j = std::max(0, cj - reach); j <= std::min(ny - 1, cj + reach); ++j) {
      for (int i = std::max(0, ci - reach); i <= std::min(nx - 1, ci + reach); ++i) {
        double x, y;
        grid.cellCentre(i, j, x, y);
        if (std::hypot(x - p.x, y - p.y) <= radius) seen[grid.index(i, j)] = 1;
      }
    }
  }
  std::size_t covered = 0;
  for (std::size_t c = 0; c < region.size(); ++c) covered += region[c] & seen[c];
  *area_m2 = static_cast<double>(total) * grid.cellSize() * grid.cellSize();
  return static_cast<double>(covered) / static_cast<double>(total);
}

bool samePoses(const RobotPath& a, const RobotPath& b) {
  if (a.duration() != b.duration()) return false;
  for (double t = 0.0; t <= a.duration(); t += 0.1) {
    const Pose2D p = a.poseAt(t), q = b.poseAt(t);
    if (p.x != q.x || p.y != q.y || p.theta != q.theta) return false;
  }
  return true;
}

// The nearest the path comes to its start between t0 and t1 (s), sampled every 0.02 s (8 mm at
// 0.4 m/s), m.
double nearestToStart(const RobotPath& path, double t0, double t1) {
  const Pose2D s = path.startPose();
  double best = kInf;
  for (double t = std::max(0.0, t0); t <= t1; t += 0.02) {
    const Pose2D p = path.poseAt(t);
    best = std::min(best, std::hypot(p.x - s.x, p.y - s.y));
  }
  return best;
}

// The farthest the path goes from its start between t0 and t1 (s), m.
double farthestFromStart(const RobotPath& path, double t0, double t1) {
  const Pose2D s = path.startPose();
  double best = 0.0;
  for (double t = std::max(0.0, t0); t <= t1; t += 0.5) {
    const Pose2D p = path.poseAt(t);
    best = std::max(best, std::hypot(p.x - s.x, p.y - s.y));
  }
  return best;
}

// Places passed from the other side: 1 m cells that the robot drives through twice, more than
// 30 s apart, with headings more than 90 degrees apart (poses every 0.5 s, only while driving).
// `cells` is set to the number of cells driven through.
int otherSideRevisits(const RobotPath& path, int* cells) {
  std::map<std::pair<int, int>, std::vector<std::pair<double, double>>> passes;
  for (double t = 0.0; t <= path.duration(); t += 0.5) {
    const Pose2D a = path.poseAt(t), b = path.poseAt(t + 0.5);
    if (std::hypot(b.x - a.x, b.y - a.y) < 0.1) continue;  // turning on the spot
    const std::pair<int, int> cell{static_cast<int>(std::floor(a.x)),
                                   static_cast<int>(std::floor(a.y))};
    passes[cell].push_back({t, a.theta});
  }
  int revisited = 0;
  for (const auto& [cell, v] : passes) {
    bool found = false;
    for (std::size_t i = 0; i < v.size() && !found; ++i) {
      for (std::size_t j = i + 1; j < v.size() && !found; ++j) {
        found = v[j].first - v[i].first > 30.0 &&
                std::abs(normalizeAngle(v[j].second - v[i].second)) > M_PI / 2.0;
      }
    }
    revisited += found ? 1 : 0;
  }
  *cells = static_cast<int>(passes.size());
  return revisited;
}

// Checks a run planned by forWorld for `duration` s with `returns` excursions: it comes back to
// the start `returns` times, excursion k by k * duration / returns plus at most `overshoot` s,
// lasts at most `overshoot` s longer than asked, keeps `clearance` everywhere (also from the
// circles, exactly) and revisits at least `min_revisits` places from the other side.
void checkReturns(const World& world, double duration, int returns, double clearance,
                  double overshoot, int min_revisits) {
  const RobotPath path = RobotPath::forWorld(world, 1, duration, returns);
  EXPECT_GE(path.duration(), duration);
  EXPECT_LE(path.duration(), duration + overshoot);
  // Excursion k ends at the start between k * duration / returns and `overshoot` s later, after
  // going out more than 3 m. (An excursion may pass the start on its way, too.)
  for (int k = 1; k <= returns; ++k) {
    const double due = duration * k / returns, before = duration * (k - 1) / returns;
    EXPECT_LT(nearestToStart(path, due, due + overshoot), 0.01) << "return " << k;
    EXPECT_GT(farthestFromStart(path, before + overshoot, due), 3.0) << "excursion " << k;
  }
  const Pose2D start = path.startPose();
  const Pose2D end = path.poseAt(path.duration());
  EXPECT_LT(std::hypot(end.x - start.x, end.y - start.y), 1e-9);
  for (double t = 0.0; t <= path.duration(); t += 0.1) {
    const Pose2D p = path.poseAt(t);
    ASSERT_EQ(nearestByBeams(world, p.x, p.y, clearance - kCheckSlack), kInf)
        << "t=" << t << " at (" << p.x << ", " << p.y << ")";
    for (const Circle& c : world.circles()) {
      ASSERT_GE(std::hypot(p.x - c.cx, p.y - c.cy) - c.r, clearance) << "t=" << t;
    }
  }
  int cells = 0;
  const int revisits = otherSideRevisits(path, &cells);
  ::testing::Test::RecordProperty("duration_s", std::to_string(path.duration()));
  ::testing::Test::RecordProperty("other_side_revisits", revisits);
  ::testing::Test::RecordProperty("cells_driven", cells);
  EXPECT_GE(revisits, min_revisits) << "of " << cells << " cells of 1 m driven through";
  // Deterministic.
  EXPECT_TRUE(samePoses(path, RobotPath::forWorld(world, 1, duration, returns)));
}

// Checks a 300 s exploration of a map with the given clearance; the coverage bound (of the area
// within `radius` of the path) is the figure measured for seed 1 less a margin, below those of
// seeds 2-6 (see the cases below).
void checkMapExploration(const std::string& yaml, double clearance, double radius,
                         double min_coverage) {
  SCOPED_TRACE(yaml);
  const World world = World::fromMapFile(mapPath(yaml));
  EXPECT_EQ(world.name(), mapPath(yaml));
  const RobotPath path = RobotPath::explore(world, 300.0, 1, clearance);

  // Explores for 300 s, then drives back; the way home is planned to fill the time left, so
  // the overshoot is small.
  EXPECT_GE(path.duration(), 300.0);
  EXPECT_LE(path.duration(), 330.0);
  ::testing::Test::RecordProperty("duration_s", std::to_string(path.duration()));

  // Starts in free space, facing the first leg, with walls in view, and ends where it started.
  const Pose2D start = path.startPose();
  ASSERT_GE(path.waypoints().size(), 3u);
  const RobotPath::Waypoint& second = path.waypoints()[1];
  EXPECT_NEAR(normalizeAngle(start.theta - std::atan2(second.y - start.y, second.x - start.x)), 0.0,
              1e-12);
  int walls_in_view = 0;
  for (int k = 0; k < 36; ++k) {
    const double a = k * M_PI / 18.0;
    walls_in_view += std::isfinite(world.raycast(start.x, start.y, std::cos(a), std::sin(a), 20.0));
  }
  EXPECT_GE(walls_in_view, 18) << "of 36 beams within 20 m at the start";
  const Pose2D end = path.poseAt(path.duration());
  EXPECT_LT(std::hypot(end.x - start.x, end.y - start.y), 0.5);

  // Every pose keeps the clearance (less the beams' sampling slack).
  for (double t = 0.0; t <= path.duration(); t += 0.1) {
    const Pose2D p = path.poseAt(t);
    ASSERT_EQ(nearestByBeams(world, p.x, p.y, clearance - kCheckSlack), kInf)
        << "t=" << t << " at (" << p.x << ", " << p.y << ")";
  }

  const ClearanceGrid grid(world, 0.05);
  double area = 0.0;
  const double covered = coverage(grid, path, clearance, radius, &area);
  ::testing::Test::RecordProperty("traversable_m2", std::to_string(area));
  ::testing::Test::RecordProperty("covered_within_3m", std::to_string(covered));
  EXPECT_GT(covered, min_coverage) << "of " << area << " m2";

  // Deterministic: the same seed gives the same run, another seed another.
  EXPECT_TRUE(samePoses(path, RobotPath::explore(world, 300.0, 1, clearance)));
  EXPECT_FALSE(samePoses(path, RobotPath::explore(world, 300.0, 2, clearance)));
}

// A 12-minute run through the office in three excursions. Measured (seed 1): 722.2 s, back at
// 243.4, 486.8 and 722.2 s; 61 of 200 cells revisited from the other side (one excursion of
// 720 s: 9 of 273). The office is explored at 0.3 m (its doors, see forWorld).
TEST(RobotPathExploreTest, ExcursionsReturnToTheStartInTheOffice) {
  checkReturns(World::builtin("office"), 720.0, 3, 0.3, 20.0, 30);
}

// The same in the Nav2 depot and the two AWS maps, with the clearances forWorld picks (0.5 m,
// 0.5 m in the small house, 0.4 m in the bookstore). Measured for seed 1: depot 723.1 s, 46 of
// 189 cells revisited from the other side (one excursion: 30 of 214); small house 721.5 s, 36
// of 79 (37 of 75); bookstore 725.3 s, 37 of 88 (41 of 93). Small maps are crossed both ways
// without returns; the office needs them.
TEST(RobotPathExploreTest, ExcursionsReturnToTheStartInMaps) {
  const std::pair<const char*, double> maps[] = {{"nav2_depot/depot.yaml", 0.5},
                                                 {"aws_small_house/map.yaml", 0.5},
                                                 {"aws_bookstore/map.yaml", 0.4}};
  for (const auto& [yaml, clearance] : maps) {
    SCOPED_TRACE(yaml);
    checkReturns(World::fromMapFile(mapPath(yaml)), 720.0, 3, clearance, 20.0, 20);
  }
}

// returns = 1 is the single exploration; more returns are more excursions from the same start.
TEST(RobotPathExploreTest, OneReturnIsTheSingleRunAndReturnsAreChecked) {
  const World depot = World::fromMapFile(mapPath("nav2_depot/depot.yaml"));
  EXPECT_TRUE(samePoses(RobotPath::explore(depot, 200.0, 2, 0.5),
                        RobotPath::explore(depot, 200.0, 2, 0.5, 0.4, 0.8, 1)));
  EXPECT_TRUE(samePoses(RobotPath::forWorld(depot, 2), RobotPath::forWorld(depot, 2, 360.0, 1)));
  const RobotPath two = RobotPath::explore(depot, 200.0, 2, 0.5, 0.4, 0.8, 2);
  EXPECT_LT(nearestToStart(two, 100.0, 120.0), 0.01);
  EXPECT_GT(nearestToStart(RobotPath::explore(depot, 200.0, 2, 0.5), 100.0, 120.0), 1.0);
  EXPECT_EQ(two.startPose().x, RobotPath::explore(depot, 200.0, 2, 0.5).startPose().x);
  EXPECT_THROW(RobotPath::explore(depot, 200.0, 2, 0.5, 0.4, 0.8, 0), std::invalid_argument);
  EXPECT_THROW(RobotPath::forWorld(depot, 2, 200.0, 0), std::invalid_argument);
}

// The TurtleBot3 world is an arena for a 0.2 m robot: 0.8 m between its pillars, about 1.2 m
// between the outer pillars and the walls. No connected stretch of it keeps 0.45 m (the largest
// is under 1 m2), so it is driven with 0.3 m, which leaves 7.1 m2, all within 3 m of any tour;
// coverage is counted within 0.3 m instead, i.e. the tour drives down every lane between the
// pillars. Measured: 304.9 s, 92.5% within 0.3 m (86-97% for seeds 1-6).
TEST(RobotPathExploreTest, ExploresTheTurtlebot3World) {
  checkMapExploration("turtlebot3_navigation2_map/map.yaml", 0.3, 0.3, 0.85);
}

// The Nav2 depot: a 30 m x 15 m hall with pillars and shelves, 297 m2 that keep 0.5 m.
// Measured: 300.2 s, 94.6% within 3 m (92-97% for seeds 1-6).
TEST(RobotPathExploreTest, ExploresTheNav2Depot) {
  checkMapExploration("nav2_depot/depot.yaml", 0.5, 3.0, 0.85);
}

// The Nav2 warehouse: 30 m x 50 m with long shelves, 989 m2 that keep 0.5 m. 300 s at 0.4 m/s
// is at most 120 m of driving, which could sweep ~70% of it within 3 m if no two passes came
// within 6 m of each other; measured: 301.5 s, 40.9% (36-42% for seeds 1-6).
TEST(RobotPathExploreTest, ExploresTheNav2Warehouse) {
  checkMapExploration("nav2_warehouse/warehouse.yaml", 0.5, 3.0, 0.33);
}

// In a segment world the origin has room, so the run starts there; the exact distances to the
// table legs (thin circles the beams may miss) keep the clearance too. 0.3 m, as the lab's
// doorway is 0.9 m wide.
TEST(RobotPathExploreTest, ExploresABuiltinWorldFromTheOrigin) {
  const World world = World::builtin("lab");
  const RobotPath path = RobotPath::explore(world, 200.0, 3, 0.3);
  EXPECT_GE(path.duration(), 200.0);
  EXPECT_LE(path.duration(), 230.0);
  const Pose2D start = path.startPose();
  EXPECT_EQ(start.x, 0.0);
  EXPECT_EQ(start.y, 0.0);
  const Pose2D end = path.poseAt(path.duration());
  EXPECT_NEAR(end.x, 0.0, 1e-9);
  EXPECT_NEAR(end.y, 0.0, 1e-9);
  bool left_the_lab = false;
  for (double t = 0.0; t <= path.duration(); t += 0.1) {
    const Pose2D p = path.poseAt(t);
    ASSERT_EQ(nearestByBeams(world, p.x, p.y, 0.3 - kCheckSlack), kInf) << "t=" << t;
    for (const Circle& c : world.circles()) {
      ASSERT_GE(std::hypot(p.x - c.cx, p.y - c.cy) - c.r, 0.3) << "t=" << t;
    }
    // Inside the building: a beam along +x always meets a wall.
    ASSERT_TRUE(std::isfinite(world.raycast(p.x, p.y, 1.0, 0.0, 40.0))) << "t=" << t;
    left_the_lab = left_the_lab || p.y > 3.7;  // in the corridor
  }
  EXPECT_TRUE(left_the_lab) << "the corridor is the far half of the world";
}

// Where the origin is blocked (the TurtleBot3 world's centre pillar), the run starts in the
// free cell nearest the middle of the free area.
TEST(RobotPathExploreTest, StartsInTheMiddleWhenTheOriginIsBlocked) {
  const World world = World::fromMapFile(mapPath("turtlebot3_navigation2_map/map.yaml"));
  ASSERT_LT(nearestByBeams(world, 0.0, 0.0, 0.3), 0.3);
  const RobotPath path = RobotPath::explore(world, 30.0, 1, 0.3);
  const Pose2D start = path.startPose();
  EXPECT_LT(std::hypot(start.x, start.y), 1.0);
  EXPECT_EQ(nearestByBeams(world, start.x, start.y, 0.3 - kCheckSlack), kInf);
}

TEST(RobotPathExploreTest, ForWorldKeepsBuiltinToursAndExploresMaps) {
  for (const std::string name : {"lab", "corridor", "room", "wall", "loop"}) {
    const RobotPath a = RobotPath::forWorld(World::builtin(name));
    const RobotPath b = RobotPath::builtinFor(name);
    ASSERT_EQ(a.waypoints().size(), b.waypoints().size()) << name;
    EXPECT_EQ(a.duration(), b.duration()) << name;
    EXPECT_TRUE(samePoses(a, b)) << name;
    // A tour ignores the duration and the returns asked for.
    EXPECT_TRUE(samePoses(a, RobotPath::forWorld(World::builtin(name), 1, 100.0, 3))) << name;
  }
  EXPECT_EQ(RobotPath::forWorld(World::builtin("wall")).duration(), 0.0);

  // A map: six minutes and back. The depot has room for 0.5 m; the TurtleBot3 arena does not,
  // and gets 0.3 m (see ExploresTheTurtlebot3World).
  const World depot = World::fromMapFile(mapPath("nav2_depot/depot.yaml"));
  const RobotPath d = RobotPath::forWorld(depot, 4);
  EXPECT_GE(d.duration(), 360.0);
  EXPECT_TRUE(samePoses(d, RobotPath::explore(depot, 360.0, 4)));
  const World tb3 = World::fromMapFile(mapPath("turtlebot3_navigation2_map/map.yaml"));
  EXPECT_TRUE(samePoses(RobotPath::forWorld(tb3), RobotPath::explore(tb3, 360.0, 1, 0.3)));
}

// The simulator on a map's run: the first scan, from the start, sees the walls around.
TEST(RobotPathExploreTest, FirstScanOfAMapRunSeesWalls) {
  for (const char* yaml :
       {"turtlebot3_navigation2_map/map.yaml", "nav2_warehouse/warehouse.yaml"}) {
    World world = World::fromMapFile(mapPath(yaml));
    RobotPath path = RobotPath::forWorld(world);
    const Pose2D start = path.startPose();
    SimulatedScanner sim(std::move(world), std::move(path));
    const SimulatedScan s = sim.scan(0, BeamGeometry{});
    EXPECT_NEAR(s.truth.x, start.x, 1e-9) << yaml;
    EXPECT_NEAR(s.truth.y, start.y, 1e-9) << yaml;
    EXPECT_GT(s.scan.validCount(), s.scan.size() / 2) << yaml;
  }
}

TEST(RobotPathExploreTest, RejectsBadArgumentsAndWorldsWithoutRoom) {
  const World room = World::builtin("room");
  EXPECT_THROW(RobotPath::explore(room, kInf, 1), std::invalid_argument);
  EXPECT_THROW(RobotPath::explore(room, 10.0, 1, 0.0), std::invalid_argument);
  EXPECT_THROW(RobotPath::explore(room, 10.0, 1, 0.5, -0.4), std::invalid_argument);
  EXPECT_THROW(RobotPath::explore(room, 10.0, 1, 0.5, 0.4, 0.0), std::invalid_argument);
  // The 8 m x 6 m room has no spot 3.5 m from its walls; an empty world has no floor at all.
  EXPECT_THROW(RobotPath::explore(room, 10.0, 1, 3.5), std::runtime_error);
  EXPECT_THROW(RobotPath::explore(World(), 10.0, 1), std::runtime_error);
  // No time: a standing robot at the start.
  const RobotPath still = RobotPath::explore(room, 0.0, 1);
  EXPECT_EQ(still.duration(), 0.0);
  EXPECT_EQ(still.startPose().x, 0.0);
  EXPECT_EQ(still.startPose().y, 0.0);
}

}  // namespace
}  // namespace lidarmap::sim
