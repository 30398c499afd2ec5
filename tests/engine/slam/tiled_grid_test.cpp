#include "slam/tiled_grid.h"

#include <gtest/gtest.h>

#include "sim/simulated_scanner.h"

namespace lidarmap::slam {
namespace {

TEST(TiledGrid, UnknownUntilWrittenAndGrowsInAnyDirection) {
  TiledGrid g(0.05);
  EXPECT_EQ(g.tileCount(), 0u);
  EXPECT_EQ(g.logOdds(0, 0), 0.0f);
  EXPECT_DOUBLE_EQ(g.probability(5, -7), 0.5);
  g.setLogOdds(-1000, 3, 1.5f);
  g.setLogOdds(900, -2000, -2.0f);
  g.setLogOdds(0, 0, 0.5f);
  EXPECT_EQ(g.logOdds(-1000, 3), 1.5f);
  EXPECT_EQ(g.logOdds(900, -2000), -2.0f);
  EXPECT_EQ(g.logOdds(0, 0), 0.5f);
  EXPECT_EQ(g.tileCount(), 3u);
  EXPECT_TRUE(g.occupied(-1000, 3));
  EXPECT_FALSE(g.occupied(900, -2000));
  EXPECT_EQ(g.cellX(-0.01), -1);
  EXPECT_EQ(g.cellX(0.049), 0);
}

TEST(TiledGrid, UpdateMarksFreeRaysAndOccupiedEndpointsOncePerScan) {
  // One beam straight ahead to 2 m: free cells up to the endpoint, the endpoint occupied.
  LaserScan s;
  s.angle_min = 0.0f;
  s.angle_increment = 0.001f;
  s.range_min = 0.1f;
  s.range_max = 20.0f;
  s.ranges = {2.0f, 2.0f, 2.0f};  // three nearly identical beams: still one update per cell
  TiledGrid g(0.05);
  g.update(s, Pose2D{0.01, 0.01, 0.0}, 0.1, 19.0);
  const float free = std::log(0.4f / 0.6f), occ = std::log(0.9f / 0.1f);
  EXPECT_NEAR(g.logOdds(10, 0), free, 1e-6);
  EXPECT_NEAR(g.logOdds(0, 0), free, 1e-6);
  EXPECT_NEAR(g.logOdds(40, 0), occ, 1e-6);
  EXPECT_EQ(g.logOdds(41, 0), 0.0f);
  EXPECT_EQ(g.logOdds(10, 3), 0.0f);
  // The wall cell remembers the mean of the three endpoints (to 1/126 of a cell), not its centre.
  double hx, hy;
  const double mean_y = 0.01 + 2.0 * (std::sin(0.0) + std::sin(0.001f) + std::sin(0.002f)) / 3.0;
  g.hitPoint(40, 0, hx, hy);
  EXPECT_NEAR(hx, 2.01, 3e-4);
  EXPECT_NEAR(hy, mean_y, 3e-4);
  g.hitPoint(41, 0, hx, hy);  // no hit: the centre
  EXPECT_NEAR(hx, 2.075, 1e-12);
  EXPECT_NEAR(hy, 0.025, 1e-12);
  // The query: an endpoint at the wall pairs with the wall cell's hit point, with the free side
  // in front.
  const double d2 = g.nearestOccupiedDistanceSq(2.0, 0.01, 1.95, 0.01, 1);
  ASSERT_GE(d2, 0.0);
  EXPECT_NEAR(std::sqrt(d2), std::hypot(2.01 - 2.0, mean_y - 0.01), 5e-4);
  // Seen from behind the wall (free point on the unknown side), no pairing.
  EXPECT_LT(g.nearestOccupiedDistanceSq(2.1, 0.01, 2.15, 0.01, 1), 0.0);
}

TEST(TiledGrid, CopiesShareTilesUntilWritten) {
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::stationary({0.0, 0.0, 0.0}));
  TiledGrid a(0.05);
  const auto s = sc.scan(0, sim::BeamGeometry{});
  a.update(s.scan, s.truth, 0.1, 19.99);
  const std::size_t tiles = a.tileCount();
  ASSERT_GT(tiles, 10u);
  TiledGrid b = a;  // cheap: the pointer table only
  EXPECT_EQ(TiledGrid::uniqueTileCount({&a, &b}), tiles);
  EXPECT_EQ(
      TiledGrid::uniqueMemoryBytes({&a, &b}),
      tiles * sizeof(TiledGrid::Tile) + 2 * (a.memoryBytes() - tiles * sizeof(TiledGrid::Tile)));

  // Writing one cell of the copy clones that one tile; the original is untouched.
  const float before = a.logOdds(3, 4);
  b.setLogOdds(3, 4, 7.0f);
  EXPECT_EQ(b.logOdds(3, 4), 7.0f);
  EXPECT_EQ(a.logOdds(3, 4), before);
  EXPECT_EQ(TiledGrid::uniqueTileCount({&a, &b}), tiles + 1);
  // A second write to the same (now private) tile clones nothing more.
  b.setLogOdds(5, 6, -3.0f);
  EXPECT_EQ(TiledGrid::uniqueTileCount({&a, &b}), tiles + 1);

  // A whole scan from elsewhere writes many tiles of the copy; the original keeps its cells.
  TiledGrid c = a;
  const TiledGrid snapshot = a;
  c.update(s.scan, Pose2D{0.3, 0.1, 0.2}, 0.1, 19.99);
  EXPECT_GT(TiledGrid::uniqueTileCount({&a, &c}), tiles);
  int i0, j0, i1, j1;
  a.cellBounds(i0, j0, i1, j1);
  int changed_in_c = 0;
  for (int j = j0; j < j1; ++j) {
    for (int i = i0; i < i1; ++i) {
      ASSERT_EQ(a.logOdds(i, j), snapshot.logOdds(i, j));
      changed_in_c += c.logOdds(i, j) != a.logOdds(i, j);
    }
  }
  EXPECT_GT(changed_in_c, 1000);
}

TEST(TiledGrid, ExportsToAnOccupancyGrid) {
  TiledGrid g(0.05);
  g.setLogOdds(-70, 20, 2.0f);
  g.setLogOdds(100, -3, -1.0f);
  const OccupancyGrid o = g.toOccupancyGrid();
  auto at = [&](int i, int j) {
    const double wx = (i + 0.5) * 0.05, wy = (j + 0.5) * 0.05;
    return o.logOdds(static_cast<int>(std::floor(o.toMapX(wx))),
                     static_cast<int>(std::floor(o.toMapY(wy))));
  };
  EXPECT_EQ(at(-70, 20), 2.0f);
  EXPECT_EQ(at(100, -3), -1.0f);
  EXPECT_EQ(at(0, 0), 0.0f);
}

TEST(TiledGrid, ThirtyParticlesOnAHundredMetreBuildingFitWellUnderAGigabyte) {
  // A 100 m x 100 m building at 0.05 m, every tile written; 30 particles descended from it, each
  // having rewritten what one scan reaches (a 40 m x 40 m square).
  TiledGrid base(0.05);
  for (int j = 0; j < 2000; j += 16) {
    for (int i = 0; i < 2000; i += 16) base.setLogOdds(i, j, -1.0f);
  }
  const std::size_t tiles = base.tileCount();
  EXPECT_EQ(tiles, 32u * 32u);
  std::vector<TiledGrid> particles(30, base);
  for (std::size_t p = 0; p < particles.size(); ++p) {
    const int i0 = static_cast<int>(p * 40), j0 = static_cast<int>(p * 20);
    for (int j = j0; j < j0 + 800; j += 32) {
      for (int i = i0; i < i0 + 800; i += 32) particles[p].setLogOdds(i, j, 1.0f);
    }
  }
  std::vector<const TiledGrid*> all;
  for (const auto& g : particles) all.push_back(&g);
  const double shared_mb = TiledGrid::uniqueMemoryBytes(all) / 1e6;
  // Without sharing: 30 x 1024 tiles x 28 KiB (log-odds, state and mean hit point, hit count) = 880 MB.
  const double unshared_mb = 30.0 * tiles * sizeof(TiledGrid::Tile) / 1e6;
  // Shared: the base once (29 MB) and each particle's ~200 rewritten tiles (~7 MB).
  EXPECT_LT(shared_mb, 0.25 * unshared_mb) << shared_mb;
  EXPECT_LT(shared_mb, 300.0);
  EXPECT_EQ(base.tileCount(), tiles);
  EXPECT_EQ(base.logOdds(0, 0), -1.0f);  // the ancestor is unchanged
}

}  // namespace
}  // namespace lidarmap::slam
