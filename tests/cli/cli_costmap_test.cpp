// `lidarmap-cli costmap` against a reference built here, independently of engine/costmap, from
// costmap_2d's rules (costmap_2d: static_layer.cpp interpretValue, inflation_layer.cpp
// computeCost / enqueue, Costmap2D::cellDistance, CostmapLayer::updateWithTrueOverwrite), on a
// real floor plan at 0.05 m and the same cells at 0.1 m:
//  - the static layer: -1 -> 255 (track_unknown_space), >= 100 -> 254, else 0;
//  - the inflation reaches cell_inflation_radius = ceil(inflation_radius / resolution) cells: a
//    cell at distance d cells (to the nearest lethal cell) <= that radius costs 254 at d = 0,
//    253 for d * res <= inscribed radius, else (unsigned char)(252 exp(-k (d res - inscribed)));
//  - the master: an unknown cell takes the inflation cost only when it is >= 253 (inflate_unknown
//    false), any other cell the maximum.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "cli/cli_capture.h"
#include "commands.h"
#include "io/map_file.h"
#include "testing/temp_dir.h"

namespace lidarmap::cli {
namespace {

const std::string kMap =
    std::string(LIDARMAP_SHARED_DIR) + "/data/maps/turtlebot3_navigation2_map/map.yaml";

int runCostmapCommand(const std::vector<std::string>& args, std::string* out = nullptr) {
  return captured(runCostmap, args, out, /*with_stderr=*/true);
}

// The reference master costmap of `map` (values -1, 0, 100), from costmap_2d's rules.
std::vector<uint8_t> referenceMaster(const io::OccupancyMap& map, double inflation_radius,
                                     double inscribed_radius, double cost_scaling_factor) {
  const int w = map.width, h = map.height;
  const double res = map.resolution;
  std::vector<uint8_t> master(map.data.size());
  for (std::size_t k = 0; k < master.size(); ++k)
    master[k] = map.data[k] < 0 ? 255 : map.data[k] >= 100 ? 254 : 0;
  const int c = static_cast<int>(std::max(0.0, std::ceil(inflation_radius / res)));
  std::vector<uint8_t> out = master;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double best = 1e9;
      for (int dy = -c; dy <= c; ++dy) {
        for (int dx = -c; dx <= c; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u < 0 || v < 0 || u >= w || v >= h || master[v * w + u] != 254) continue;
          best = std::min(best, std::hypot(dx, dy));
        }
      }
      if (best > c) continue;
      uint8_t cost;
      if (best == 0.0) {
        cost = 254;
      } else if (best * res <= inscribed_radius) {
        cost = 253;
      } else {
        cost = static_cast<uint8_t>(252 * std::exp(-cost_scaling_factor * (best * res - inscribed_radius)));
      }
      uint8_t& m = out[y * w + x];
      if (m == 255) {
        if (cost >= 253) m = cost;
      } else if (cost > m) {
        m = cost;
      }
    }
  }
  return out;
}

// The master costmap the command wrote (raw PGM: the costs as they are), row-major from the
// bottom row like the map.
std::vector<uint8_t> writtenMaster(const std::string& dir, int* w, int* h) {
  std::ifstream in(dir + "/master.pgm", std::ios::binary);
  std::string magic;
  in >> magic;
  EXPECT_EQ(magic, "P5");
  in >> std::ws;
  while (in.peek() == '#') {
    std::string comment;
    std::getline(in, comment);
  }
  int maxval = 0;
  in >> *w >> *h >> maxval;
  in.get();
  std::vector<uint8_t> image(static_cast<std::size_t>(*w) * *h);
  in.read(reinterpret_cast<char*>(image.data()), static_cast<std::streamsize>(image.size()));
  std::vector<uint8_t> cells(image.size());
  for (int row = 0; row < *h; ++row)
    std::copy_n(image.begin() + static_cast<std::ptrdiff_t>(row) * *w, *w,
                cells.begin() + static_cast<std::ptrdiff_t>(*h - 1 - row) * *w);
  return cells;
}

struct Case {
  double resolution;
  double inflation_radius;
};

class CliCostmap : public ::testing::TestWithParam<Case> {};

// The floor plan at the case's resolution (the same cells), written next to the options.
std::string writeMapAt(const testing::TempDir& dir, double resolution, io::OccupancyMap* out) {
  auto loaded = io::loadMap(kMap);
  EXPECT_TRUE(loaded.ok()) << loaded.error();
  io::OccupancyMap m = loaded->map;
  m.resolution = resolution;
  const std::string path = dir.file("map.yaml");
  EXPECT_TRUE(io::saveMap(m, path).ok());
  *out = m;
  return path;
}

TEST_P(CliCostmap, MasterEqualsCostmap2dReference) {
  const Case c = GetParam();
  testing::TempDir dir;
  io::OccupancyMap map;
  const std::string map_path = writeMapAt(dir, c.resolution, &map);
  // The lab robot's inscribed radius (0.19 m + 0.01 m padding) and the given inflation radius.
  const std::string options = dir.file("costmap.yaml");
  std::ofstream(options) << "track_unknown_space: true\nrobot_radius: 0.19\nfootprint_padding: 0.01\n"
                         << "inflation_radius: " << c.inflation_radius << "\ncost_scaling_factor: 10.0\n";
  std::string text;
  ASSERT_EQ(runCostmapCommand({"--map", map_path, "--options", options, "--out", dir.file("out")},
                              &text),
            0)
      << text;
  int w = 0, h = 0;
  const std::vector<uint8_t> got = writtenMaster(dir.file("out"), &w, &h);
  ASSERT_EQ(w, map.width);
  ASSERT_EQ(h, map.height);
  const std::vector<uint8_t> want = referenceMaster(map, c.inflation_radius, 0.20, 10.0);
  std::size_t differ = 0, unknown = 0, beyond_radius = 0;
  for (std::size_t k = 0; k < want.size(); ++k) {
    differ += got[k] != want[k];
    unknown += want[k] == 255;
    // Known cells with an inflated cost below inscribed.
    beyond_radius += want[k] > 0 && want[k] < 253 && map.data[k] >= 0;
  }
  EXPECT_EQ(differ, 0u) << "of " << want.size() << " cells";
  EXPECT_GT(unknown, 1000u);  // the plan's outside stays unknown
  EXPECT_GT(beyond_radius, 0u);
  EXPECT_NE(text.find(std::to_string(unknown) + " unknown"), std::string::npos) << text;
}

INSTANTIATE_TEST_SUITE_P(Resolutions, CliCostmap,
                         ::testing::Values(Case{0.05, 0.55}, Case{0.1, 0.55}, Case{0.05, 0.57},
                                           Case{0.1, 0.3}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return "res" + std::to_string(static_cast<int>(i.param.resolution * 100)) +
                                  "cm_radius" +
                                  std::to_string(static_cast<int>(std::lround(i.param.inflation_radius * 100))) +
                                  "cm";
                         });

// With the inflation cut at inflation_radius (the previous rule) 0.55 m at 0.1 m cells would
// leave the 6th ring free: the reference inflates it.
TEST(CliCostmapReference, InflationReachesTheCeilOfTheRadiusInCells) {
  io::OccupancyMap m;
  m.width = m.height = 21;
  m.resolution = 0.1;
  m.data.assign(21 * 21, 0);
  m.at(10, 10) = 100;
  const std::vector<uint8_t> r = referenceMaster(m, 0.55, 0.2, 10.0);
  EXPECT_EQ(r[m.index(16, 10)], static_cast<uint8_t>(252 * std::exp(-10.0 * (0.6 - 0.2))));  // 4
  EXPECT_EQ(r[m.index(16, 10)], 4);
  EXPECT_EQ(r[m.index(17, 10)], 0);
}

// Without --options: the map's unknown cells stay 255 in the master (track_unknown_space, the
// static layer's default), at both resolutions; and an options file whose obstacle layer does
// not track unknown space clears them as costmap_2d does, with a warning.
TEST(CliCostmapUnknown, KeepsUnknownCellsByDefault) {
  for (double res : {0.05, 0.1}) {
    testing::TempDir dir;
    io::OccupancyMap map;
    const std::string map_path = writeMapAt(dir, res, &map);
    std::string text;
    ASSERT_EQ(runCostmapCommand({"--map", map_path, "--out", dir.file("out")}, &text), 0) << text;
    int w = 0, h = 0;
    const std::vector<uint8_t> got = writtenMaster(dir.file("out"), &w, &h);
    ASSERT_EQ(got.size(), map.data.size());
    std::size_t unknown_map = 0, unknown_master = 0, unknown_kept = 0;
    for (std::size_t k = 0; k < got.size(); ++k) {
      unknown_map += map.data[k] < 0;
      unknown_master += got[k] == 255;
      unknown_kept += map.data[k] < 0 && got[k] == 255;
    }
    EXPECT_GT(unknown_map, 10000u);
    EXPECT_EQ(unknown_kept, unknown_master);  // no known cell became unknown
    // Only unknown cells within the inscribed radius of a wall become 253/254.
    EXPECT_GT(unknown_master, unknown_map * 9 / 10) << res;

    const std::string options = dir.file("costmap.yaml");
    std::ofstream(options) << "track_unknown_space: false\nrobot_radius: 0.2\n";
    ASSERT_EQ(runCostmapCommand({"--map", map_path, "--options", options, "--out", dir.file("o2")},
                                &text),
              0);
    EXPECT_NE(text.find("warning: track_unknown_space is false"), std::string::npos) << text;
    EXPECT_NE(text.find(" 0 unknown cells"), std::string::npos) << text;
  }
}

// lidarmap-cli edit: an edit file applied to the real floor plan; the navigation set lines up with
// the map cell for cell and reloads the same under ROS 1 and Nav2 rules, and the costmap of the
// edited map has the keepout zone lethal.
TEST(CliEdit, WritesTheNavigationSetAndTheCostmapOfTheEditedMap) {
  testing::TempDir dir;
  const std::string edits = dir.file("edits.yaml");
  std::ofstream(edits) << "speed_limit_type: percent\n"
                       << "edits:\n"
                       << "  - {kind: paint_polygon, value: 0, points: [[-1, -1], [-0.5, -1], [-0.5, -0.5], [-1, -0.5]]}\n"
                       << "  - {kind: keepout_zone, points: [[0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [0.5, 1.5]]}\n"
                       << "  - {kind: speed_zone, speed: 40, points: [[-2, 1], [-1, 1], [-1, 2], [-2, 2]]}\n";
  std::string out;
  const int rc = captured(runEdit, {"--map", kMap, "--edits", edits, "--out", dir.file("site.yaml"),
                                    "--costmap", dir.file("costmap")}, &out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("1 keepout and 1 speed zones"), std::string::npos) << out;
  auto original = io::loadMap(kMap);
  ASSERT_TRUE(original.ok());
  for (auto rules : {io::MapLoadOptions::Rules::kRos1, io::MapLoadOptions::Rules::kNav2}) {
    io::MapLoadOptions o;
    o.rules = rules;
    auto map = io::loadMap(dir.file("site.yaml"), o);
    auto keepout = io::loadMap(dir.file("site_keepout_mask.yaml"), o);
    auto speed = io::loadMap(dir.file("site_speed_mask.yaml"), o);
    ASSERT_TRUE(map.ok() && keepout.ok() && speed.ok());
    for (const io::OccupancyMap* m : {&keepout->map, &speed->map}) {
      EXPECT_EQ(m->width, map->map.width);
      EXPECT_EQ(m->height, map->map.height);
      EXPECT_EQ(m->resolution, map->map.resolution);
      EXPECT_EQ(m->origin_x, map->map.origin_x);
      EXPECT_EQ(m->origin_y, map->map.origin_y);
    }
    // Outside the erased square the map is the original, cell for cell.
    std::size_t changed = 0;
    for (std::size_t k = 0; k < map->map.data.size(); ++k) changed += map->map.data[k] != original->map.data[k];
    EXPECT_LE(changed, 12u * 12u);
    const auto at = [](const io::OccupancyMap& m, double x, double y) {
      const auto c = m.worldToCell(x, y);
      return c ? static_cast<int>(m.at(c->x, c->y)) : -2;
    };
    EXPECT_EQ(at(map->map, -0.75, -0.75), 0);
    EXPECT_EQ(at(keepout->map, 1.0, 1.0), 100);
    EXPECT_EQ(at(keepout->map, 0.0, 0.0), 0);
    EXPECT_EQ(at(speed->map, -1.5, 1.5), 40);
    EXPECT_EQ(at(speed->map, 1.0, 1.0), 0);
  }
  int w = 0, h = 0;
  const std::vector<uint8_t> master = writtenMaster(dir.file("costmap"), &w, &h);
  ASSERT_EQ(w, original->map.width);
  const auto c = original->map.worldToCell(1.0, 1.0);
  EXPECT_EQ(master[original->map.index(c->x, c->y)], 254);
}

}  // namespace
}  // namespace lidarmap::cli
