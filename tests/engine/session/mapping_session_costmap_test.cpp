// The session's costmap and object detection over a simulated lab tour: the master costmap is
// lethal at the walls, the inflation options change at run time, and the table legs are found.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "testing/sim_recording.h"
#include "costmap/cost_values.h"
#include "io/recording_io.h"
#include "session/mapping_session.h"
#include "session/recording_player.h"
#include "sim/simulated_scanner.h"

namespace lidarmap::session {
namespace {

using std::chrono::milliseconds;

using testing::labRecording;

double distanceToSegment(double px, double py, const sim::Segment& s) {
  const double dx = s.x1 - s.x0, dy = s.y1 - s.y0;
  const double len2 = dx * dx + dy * dy;
  const double t =
      len2 > 0 ? std::clamp(((px - s.x0) * dx + (py - s.y0) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(px - (s.x0 + t * dx), py - (s.y0 + t * dy));
}

// The distance from a world point to the nearest wall or circle surface of `world`.
double distanceToStructure(const sim::World& world, double x, double y) {
  double best = std::numeric_limits<double>::infinity();
  for (const sim::Segment& s : world.segments()) best = std::min(best, distanceToSegment(x, y, s));
  for (const sim::Circle& c : world.circles())
    best = std::min(best, std::abs(std::hypot(x - c.cx, y - c.cy) - c.r));
  return best;
}

class MappingSessionCostmap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { rec_ = labRecording(30.0); }
  static void TearDownTestSuite() { rec_.reset(); }
  static std::shared_ptr<io::Recording> rec_;
};
std::shared_ptr<io::Recording> MappingSessionCostmap::rec_;

TEST_F(MappingSessionCostmap, MasterIsLethalAtTheWallsAndTheLegsAreFound) {
  const sim::World world = sim::World::builtin("lab");
  // Map frame -> world frame: the first scan's laser pose is the map's origin.
  const Pose2D map_to_world = *rec_->scans.front().truth;

  MappingSession session(std::make_unique<RecordingPlayer>(rec_, 0.0));
  ASSERT_TRUE(session.start());
  // Per leg: the nearest round object ever reported near it (m, world frame).
  std::vector<double> leg_error(world.circles().size(), std::numeric_limits<double>::infinity());
  std::size_t objects_seen = 0, round_far_from_everything = 0;
  uint64_t last_objects_version = 0;
  for (int i = 0; i < 100000 && !session.finished(); ++i) {
    session.step(milliseconds(50));
    const auto snap = session.snapshot();
    if (!snap->objects || snap->version == last_objects_version) continue;
    last_objects_version = snap->version;
    for (const SeenObject& o : *snap->objects) {
      if (o.shape != detect::ObjectShape::kRound) continue;
      ++objects_seen;
      double wx = 0, wy = 0;
      map_to_world.transformPoint(o.x, o.y, wx, wy);
      bool near_a_leg = false;
      for (std::size_t k = 0; k < world.circles().size(); ++k) {
        const sim::Circle& c = world.circles()[k];
        const double e = std::hypot(wx - c.cx, wy - c.cy);
        if (e < 0.15) {
          near_a_leg = true;
          leg_error[k] = std::min(leg_error[k], e);
        }
      }
      if (!near_a_leg && distanceToStructure(world, wx, wy) > 0.3) ++round_far_from_everything;
    }
  }
  ASSERT_TRUE(session.finished());
  const auto snap = session.snapshot();

  // The costmap: all four layers, geometry of the map, walls lethal.
  ASSERT_TRUE(snap->costmap);
  const CostmapImages& cm = *snap->costmap;
  for (std::size_t l = 0; l < kCostLayerCount; ++l) ASSERT_TRUE(cm.layers[l]) << l;
  const CostImage& master = *cm.layer(CostLayer::kMaster);
  ASSERT_TRUE(snap->map);
  EXPECT_EQ(master.width, snap->map->width);
  EXPECT_EQ(master.height, snap->map->height);
  EXPECT_DOUBLE_EQ(master.resolution, snap->map->resolution);
  EXPECT_EQ(master.costs.size(), static_cast<std::size_t>(master.width) * master.height);
  EXPECT_DOUBLE_EQ(cm.inflation_radius, 0.2);    // the lab robot's
  EXPECT_NEAR(cm.inscribed_radius, 0.20, 1e-9);  // 0.19 m half width + 0.01 m padding

  std::size_t lethal = 0, lethal_at_structure = 0;
  for (int y = 0; y < master.height; ++y) {
    for (int x = 0; x < master.width; ++x) {
      if (master.at(x, y) != costmap::kLethalObstacle) continue;
      ++lethal;
      const double mx = master.origin_x + (x + 0.5) * master.resolution;
      const double my = master.origin_y + (y + 0.5) * master.resolution;
      double wx = 0, wy = 0;
      map_to_world.transformPoint(mx, my, wx, wy);
      if (distanceToStructure(world, wx, wy) < 0.12) ++lethal_at_structure;
    }
  }
  EXPECT_GT(lethal, 500u);
  EXPECT_GT(static_cast<double>(lethal_at_structure), 0.97 * static_cast<double>(lethal))
      << lethal_at_structure << " of " << lethal << " lethal cells lie at a wall or leg";
  // Around every lethal cell the inflation gives the inscribed cost (d <= 0.2 m = inscribed).
  EXPECT_GT(master.count(costmap::kInscribedInflatedObstacle, costmap::kInscribedInflatedObstacle),
            lethal);
  // inflation_radius == inscribed radius: nothing between 1 and 252.
  EXPECT_EQ(cm.layer(CostLayer::kInflation)->count(1, 252), 0u);

  // The footprint is the lab robot's padded rectangle around the final pose.
  ASSERT_TRUE(snap->footprint);
  ASSERT_EQ(snap->footprint->size(), 4u);
  double cx = 0, cy = 0;
  for (const costmap::Point2D& p : *snap->footprint) {
    cx += p.x / 4;
    cy += p.y / 4;
  }
  EXPECT_NEAR(cx, snap->pose.x, 1e-9);
  EXPECT_NEAR(cy, snap->pose.y, 1e-9);
  EXPECT_NEAR(std::hypot((*snap->footprint)[0].x - (*snap->footprint)[1].x,
                         (*snap->footprint)[0].y - (*snap->footprint)[1].y),
              0.40, 1e-6);  // 0.38 m wide + 2 x 0.01 m padding

  // D_min at the LMS100's 0.5 deg: 37.5 mm at 4.3 m.
  EXPECT_NEAR(snap->angle_increment, M_PI / 360.0, 1e-6);
  EXPECT_DOUBLE_EQ(snap->min_detectable[1].range, 4.3);
  EXPECT_NEAR(snap->min_detectable[1].size, 0.0375, 0.0002);

  // Objects: most table legs were found as round objects, close to where they stand.
  std::size_t found = 0;
  double worst = 0.0;
  for (double e : leg_error) {
    if (std::isfinite(e)) {
      ++found;
      worst = std::max(worst, e);
    }
  }
  EXPECT_GT(objects_seen, 0u);
  EXPECT_GE(found, world.circles().size() / 2) << found << " of " << world.circles().size();
  EXPECT_LT(worst, 0.08) << "worst leg position error " << worst << " m";
  // Round objects nowhere near a leg or a wall are false detections.
  EXPECT_LT(static_cast<double>(round_far_from_everything), 0.02 * objects_seen + 1);
  std::cout << "legs found " << found << " of " << world.circles().size() << ", worst error "
            << worst * 1000 << " mm, lethal " << lethal << ", costmap update " << cm.update_ms
            << " ms\n";
}

TEST_F(MappingSessionCostmap, SetInflationWidensTheInflationBandWithoutARestart) {
  MappingSession session(std::make_unique<RecordingPlayer>(rec_, 0.0));
  ASSERT_TRUE(session.start());
  // Map the first few seconds with the lab robot's options.
  for (int i = 0; i < 400 && !session.finished(); ++i) session.step(milliseconds(50));
  session.step(milliseconds(50));
  auto before = session.snapshot();
  ASSERT_TRUE(before->costmap);
  const std::size_t band_before = before->costmap->layer(CostLayer::kInflation)->count(1, 252);

  EXPECT_FALSE(session.setInflation(-1.0, 10.0));  // rejected, nothing changes
  ASSERT_TRUE(session.setInflation(0.6, 5.0));
  ASSERT_TRUE(session.step(milliseconds(50)));  // the next update is due at once
  const auto after = session.snapshot();
  ASSERT_TRUE(after->costmap);
  EXPECT_GT(after->costmap->revision, before->costmap->revision);
  EXPECT_DOUBLE_EQ(after->costmap->inflation_radius, 0.6);
  EXPECT_DOUBLE_EQ(after->costmap->cost_scaling_factor, 5.0);
  const std::size_t band_after = after->costmap->layer(CostLayer::kInflation)->count(1, 252);
  EXPECT_GT(band_after, band_before + 1000);
  EXPECT_GT(after->mapped_scans, before->mapped_scans);  // the same session went on

  // The options survive a map reset.
  session.resetMap();
  for (int i = 0; i < 200 && !session.finished(); ++i) session.step(milliseconds(50));
  ASSERT_TRUE(session.snapshot()->costmap);
  EXPECT_DOUBLE_EQ(session.snapshot()->costmap->inflation_radius, 0.6);
}

TEST_F(MappingSessionCostmap, CanBeSwitchedOff) {
  SessionOptions o;
  o.costmap = false;
  o.detect_objects = false;
  MappingSession session(std::make_unique<RecordingPlayer>(rec_, 0.0), o);
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 100 && !session.finished(); ++i) session.step(milliseconds(50));
  EXPECT_FALSE(session.snapshot()->costmap);
  EXPECT_FALSE(session.snapshot()->footprint);
  EXPECT_FALSE(session.snapshot()->objects);
  EXPECT_FALSE(session.setInflation(0.5, 10.0));
  EXPECT_EQ(session.costmap(), nullptr);
}

}  // namespace
}  // namespace lidarmap::session
