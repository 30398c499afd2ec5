#include "costmap/costmap_params.h"

#include <gtest/gtest.h>

#include <fstream>

#include "testing/temp_dir.h"

namespace lidarmap::costmap {
namespace {

// A ROS 1 navigation tutorial's costmap_common_params.yaml, with the usual comments.
const char* const kRos1Common = R"(
obstacle_range: 2.5
raytrace_range: 3.0
footprint: [[0.31, 0.19], [0.31, -0.19], [-0.31, -0.19], [-0.31, 0.19]]
#robot_radius: ir_of_robot
inflation_radius: 0.2
cost_scaling_factor: 5.0
transform_tolerance: 0.2
map_type: costmap

observation_sources: laser_scan_sensor
laser_scan_sensor: {sensor_frame: laser, data_type: LaserScan, topic: scan, marking: true, clearing: true, inf_is_valid: true}
)";

// Its local_costmap_params.yaml, with the hydro-style plugins.
const char* const kRos1Local = R"(
local_costmap:
  global_frame: odom
  robot_base_frame: base_link
  update_frequency: 5.0
  publish_frequency: 2.0
  static_map: false
  rolling_window: true
  width: 6.0
  height: 6.0
  resolution: 0.02
  footprint: "[[0.31, 0.19], [0.31, -0.19], [-0.31, -0.19], [-0.31, 0.19]]"
  footprint_padding: 0.02
  plugins:
    - {name: obstacles, type: "costmap_2d::ObstacleLayer"}
    - {name: inflater, type: "costmap_2d::InflationLayer"}
  obstacles:
    observation_sources: scan
    scan: {data_type: LaserScan, topic: /scan, marking: true, clearing: true, obstacle_range: 2.0, raytrace_range: 2.8}
    combination_method: 1
    max_obstacle_height: 0.6
  inflater:
    inflation_radius: 0.35
    cost_scaling_factor: 8.0
)";

// A nav2_params.yaml global costmap.
const char* const kNav2Global = R"(
global_costmap:
  global_costmap:
    ros__parameters:
      update_frequency: 1.0
      publish_frequency: 1.0
      global_frame: map
      robot_base_frame: base_link
      use_sim_time: True
      robot_radius: 0.22
      resolution: 0.05
      track_unknown_space: true
      plugins: ["static_layer", "obstacle_layer", "inflation_layer"]
      obstacle_layer:
        plugin: "nav2_costmap_2d::ObstacleLayer"
        enabled: True
        observation_sources: scan
        scan:
          topic: /scan
          max_obstacle_height: 2.0
          clearing: True
          marking: True
          data_type: "LaserScan"
          raytrace_max_range: 3.0
          raytrace_min_range: 0.0
          obstacle_max_range: 2.5
          obstacle_min_range: 0.0
      static_layer:
        plugin: "nav2_costmap_2d::StaticLayer"
        map_subscribe_transient_local: True
      inflation_layer:
        plugin: "nav2_costmap_2d::InflationLayer"
        cost_scaling_factor: 3.0
        inflation_radius: 0.55
      always_send_full_costmap: True
)";

TEST(CostmapParamsTest, Ros1CommonParams) {
  auto r = parseCostmapParams(kRos1Common);
  ASSERT_TRUE(r) << r.error();
  const CostmapParams& p = r->params;
  EXPECT_EQ(p.costmap.footprint.size(), 4u);
  EXPECT_DOUBLE_EQ(p.costmap.footprint[1].y, -0.19);
  EXPECT_DOUBLE_EQ(p.obstacle_layer.obstacle_range, 2.5);
  EXPECT_DOUBLE_EQ(p.obstacle_layer.raytrace_range, 3.0);
  EXPECT_TRUE(p.obstacle_layer.inf_is_valid);  // from the source
  EXPECT_DOUBLE_EQ(p.inflation_layer.inflation_radius, 0.2);
  EXPECT_DOUBLE_EQ(p.inflation_layer.cost_scaling_factor, 5.0);
  EXPECT_EQ(p.plugins.size(), 3u);  // no plugins: static, obstacle, inflation
  EXPECT_TRUE(r->warnings.empty());
  // The costmap it describes: the lab robot with padding 0.01 (the default).
  auto costmap = buildLayeredCostmap(p);
  EXPECT_NEAR(costmap->inscribedRadius(), 0.20, 1e-12);
  ASSERT_EQ(costmap->layers().size(), 3u);
  EXPECT_EQ(costmap->layers()[0]->name(), "static");
  EXPECT_EQ(costmap->layers()[2]->name(), "inflation");
}

TEST(CostmapParamsTest, Ros1LocalCostmapWithPlugins) {
  auto r = parseCostmapParams(kRos1Local);
  ASSERT_TRUE(r) << r.error();
  const CostmapParams& p = r->params;
  EXPECT_TRUE(p.costmap.rolling_window);
  EXPECT_DOUBLE_EQ(p.costmap.width, 6.0);
  EXPECT_DOUBLE_EQ(p.costmap.resolution, 0.02);
  EXPECT_DOUBLE_EQ(p.costmap.footprint_padding, 0.02);
  EXPECT_EQ(p.costmap.footprint.size(), 4u);  // the footprint as a string
  ASSERT_EQ(p.plugins.size(), 2u);
  EXPECT_EQ(p.plugins[0], LayerKind::kObstacle);
  EXPECT_EQ(p.plugins[1], LayerKind::kInflation);
  EXPECT_DOUBLE_EQ(p.obstacle_layer.obstacle_range, 2.0);
  EXPECT_DOUBLE_EQ(p.obstacle_layer.raytrace_range, 2.8);
  EXPECT_EQ(p.obstacle_layer.combination_method, CombinationMethod::kMaximum);
  EXPECT_DOUBLE_EQ(p.inflation_layer.inflation_radius, 0.35);
  EXPECT_DOUBLE_EQ(p.inflation_layer.cost_scaling_factor, 8.0);
  EXPECT_TRUE(r->warnings.empty());
}

TEST(CostmapParamsTest, Nav2GlobalCostmap) {
  auto r = parseCostmapParams(kNav2Global);
  ASSERT_TRUE(r) << r.error();
  const CostmapParams& p = r->params;
  EXPECT_DOUBLE_EQ(p.costmap.robot_radius, 0.22);
  EXPECT_TRUE(p.costmap.footprint.empty());
  EXPECT_TRUE(p.costmap.track_unknown_space);
  EXPECT_EQ(p.plugins.size(), 3u);
  EXPECT_DOUBLE_EQ(p.obstacle_layer.obstacle_range, 2.5);  // obstacle_max_range
  EXPECT_DOUBLE_EQ(p.obstacle_layer.raytrace_range, 3.0);  // raytrace_max_range
  EXPECT_DOUBLE_EQ(p.inflation_layer.cost_scaling_factor, 3.0);
  EXPECT_DOUBLE_EQ(p.inflation_layer.inflation_radius, 0.55);
  // The same file, section named.
  auto s = parseCostmapParams(kNav2Global, "global_costmap");
  ASSERT_TRUE(s) << s.error();
  EXPECT_DOUBLE_EQ(s->params.costmap.robot_radius, 0.22);
  EXPECT_FALSE(parseCostmapParams(kNav2Global, "local_costmap"));
}

TEST(CostmapParamsTest, UnknownKeysAreRejectedByName) {
  auto r = parseCostmapParams("inflation_radius: 0.3\ninflation_radios: 0.4\n");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("'inflation_radios'"), std::string::npos) << r.error();
  auto s = parseCostmapParams("inflation_layer:\n  inflation_radius: 0.3\n  cost_scaling: 2\n");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("'inflation_layer.cost_scaling'"), std::string::npos) << s.error();
  auto t = parseCostmapParams(
      "observation_sources: scan\nscan: {topic: /scan, marking: yes, "
      "clearing: true, buffer: 3}\n");
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().find("'scan.buffer'"), std::string::npos) << t.error();
}

TEST(CostmapParamsTest, BadValuesNameTheKey) {
  auto r = parseCostmapParams("inflation_radius: wide\n");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("inflation_radius"), std::string::npos) << r.error();
  auto s = parseCostmapParams("resolution: -0.05\n");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("resolution"), std::string::npos) << s.error();
  auto t = parseCostmapParams("footprint: \"[[0, 0], [1, 1]]\"\n");
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().find("footprint"), std::string::npos) << t.error();
  auto u = parseCostmapParams("static_layer:\n  lethal_cost_threshold: 300\n");
  ASSERT_FALSE(u);
  EXPECT_NE(u.error().find("static_layer.lethal_cost_threshold"), std::string::npos) << u.error();
  auto v = parseCostmapParams("obstacle_layer:\n  combination_method: 7\n");
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().find("combination_method"), std::string::npos) << v.error();
}

TEST(CostmapParamsTest, DocumentedKeysWeDoNotUseAreAccepted) {
  auto r = parseCostmapParams(
      "global_frame: map\nrobot_base_frame: base_link\nupdate_frequency: 5.0\n"
      "publish_frequency: 1.0\ntransform_tolerance: 0.3\nmap_topic: /map\n"
      "static_layer: {map_topic: /map, first_map_only: false}\n");
  ASSERT_TRUE(r) << r.error();
  const auto keys = ignoredCostmapKeys();
  EXPECT_NE(std::find(keys.begin(), keys.end(), "costmap.update_frequency"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "source.topic"), keys.end());
}

TEST(CostmapParamsTest, WarningsForWhatIsLeftOut) {
  auto r = parseCostmapParams(
      "robot_radius: 0.3\nfootprint: [[0.2, 0.2], [0.2, -0.2], [-0.2, -0.2]]\n"
      "plugins: [static_layer, sonar]\nsonar: {plugin: "
      "\"range_sensor_layer::RangeSensorLayer\"}\n");
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->params.plugins.size(), 1u);
  ASSERT_EQ(r->warnings.size(), 2u);
  EXPECT_NE(r->warnings[0].find("'sonar'"), std::string::npos) << r->warnings[0];
  EXPECT_NE(r->warnings[1].find("robot_radius"), std::string::npos) << r->warnings[1];
}

TEST(CostmapParamsTest, FormatReadsBack) {
  CostmapParams p = labRobotCostmapParams();
  p.costmap.rolling_window = true;
  p.costmap.resolution = 0.02;
  p.obstacle_layer.inf_is_valid = true;
  p.obstacle_layer.combination_method = CombinationMethod::kOverwrite;
  p.obstacle_layer.track_unknown_space = true;
  p.inflation_layer.cost_scaling_factor = 2.5;
  p.plugins = {LayerKind::kObstacle, LayerKind::kInflation};
  const std::string text = formatCostmapParams(p);
  auto r = parseCostmapParams(text);
  ASSERT_TRUE(r) << r.error() << "\n" << text;
  const CostmapParams& q = r->params;
  EXPECT_EQ(formatCostmapParams(q), text);
  EXPECT_TRUE(q.costmap.rolling_window);
  EXPECT_EQ(q.costmap.footprint.size(), 4u);
  EXPECT_EQ(q.obstacle_layer.combination_method, CombinationMethod::kOverwrite);
  EXPECT_EQ(q.obstacle_layer.track_unknown_space, std::optional<bool>(true));
  EXPECT_EQ(q.plugins, p.plugins);
  EXPECT_TRUE(r->warnings.empty());

  lidarmap::testing::TempDir dir;
  std::ofstream(dir.file("costmap.yaml")) << text;
  auto f = loadCostmapParams(dir.file("costmap.yaml"));
  ASSERT_TRUE(f) << f.error();
  EXPECT_DOUBLE_EQ(f->params.inflation_layer.cost_scaling_factor, 2.5);
  auto missing = loadCostmapParams(dir.file("nope.yaml"));
  EXPECT_FALSE(missing);
}

}  // namespace
}  // namespace lidarmap::costmap
