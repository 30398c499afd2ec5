// Costmap update speed (engine/costmap): milliseconds per update.
//  - BM_InflationFull2048: the inflation layer over a whole 2048 x 2048 map at 0.05 m (random
//    lethal cells, 1 %, plus room walls), inscribed radius 0.2 m; argument: inflation_radius, cm.
//  - BM_StaticInflationFull2048: the same map through the layered costmap as after a new map
//    arrives: master reset, static layer copy, full inflation.
//  - BM_ObstacleLayerScan: the obstacle layer alone taking one 541-beam scan of the simulated
//    lab (datasheet noise) and writing the master; argument: resolution in mm, on a 10 m x 10 m
//    rolling window.
//  - BM_ObstacleInflationRolling10m: obstacle + inflation for one scan on the 10 m x 10 m rolling
//    window at 0.02 m with the lab robot's footprint (the target: < 5 ms); argument:
//    inflation_radius, cm (20 the lab robot's, 55 costmap_2d's default).
// The scans are made before timing; each iteration takes the next scan of the lab tour.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "costmap/inflation_layer.h"
#include "costmap/layered_costmap.h"
#include "costmap/obstacle_layer.h"
#include "costmap/static_layer.h"
#include "sim/simulated_scanner.h"

using namespace lidarmap;
using namespace lidarmap::costmap;

namespace {

struct TourScan {
  LaserScan scan;
  Pose2D pose;  // the laser's pose in the map frame
};

const std::vector<TourScan>& labScans() {
  static std::vector<TourScan> v;
  if (v.empty()) {
    sim::SimOptions o;
    o.people = 2;
    sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"), o);
    const sim::BeamGeometry g;  // 541 beams, 0.5 deg
    for (uint64_t k = 0; k < 3000; k += 3) {
      sim::SimulatedScan s = sc.scan(k, g);
      v.push_back({std::move(s.scan), s.truth});
    }
  }
  return v;
}

io::OccupancyMap randomMap(int size) {
  io::OccupancyMap map;
  map.width = map.height = size;
  map.resolution = 0.05;
  map.data.assign(static_cast<std::size_t>(size) * size, 0);
  std::mt19937 rng(42);
  for (std::size_t k = 0; k < map.data.size() / 100; ++k) map.data[rng() % map.data.size()] = 100;
  for (int w = 0; w < size; w += 120) {  // rooms of 6 m
    for (int t = 0; t < size; ++t) {
      map.at(w, t) = 100;
      map.at(t, w) = 100;
    }
  }
  return map;
}

CostmapOptions smallRobot() {
  CostmapOptions o;
  o.robot_radius = 0.2;
  o.footprint_padding = 0.0;
  return o;
}

void BM_InflationFull2048(benchmark::State& state) {
  LayeredCostmap costmap(smallRobot());
  auto st = std::make_shared<StaticLayer>();
  if (!st->setMap(randomMap(2048))) state.SkipWithError("map");
  costmap.addLayer(st);
  InflationOptions io;
  io.inflation_radius = static_cast<double>(state.range(0)) / 100.0;
  auto inflation = std::make_shared<InflationLayer>(io);
  costmap.addLayer(inflation);
  costmap.updateMap(0, 0, 0);
  Costmap2D& master = costmap.costmap();
  for (auto _ : state) {
    // Idempotent: the same work every time (max of the same costs).
    inflation->updateCosts(master, 0, 0, master.sizeX(), master.sizeY());
    benchmark::DoNotOptimize(master.data());
  }
  state.counters["cells"] = static_cast<double>(master.sizeX()) * master.sizeY();
}

void BM_StaticInflationFull2048(benchmark::State& state) {
  LayeredCostmap costmap(smallRobot());
  auto st = std::make_shared<StaticLayer>();
  const io::OccupancyMap map = randomMap(2048);
  if (!st->setMap(map)) state.SkipWithError("map");
  costmap.addLayer(st);
  auto inflation = std::make_shared<InflationLayer>();
  costmap.addLayer(inflation);
  for (auto _ : state) {
    state.PauseTiming();
    (void)st->setMap(map);  // a new map: the whole map is rewritten and reinflated
    (void)inflation->setOptions(inflation->options());
    state.ResumeTiming();
    costmap.updateMap(0, 0, 0);
  }
}

CostmapOptions rollingWindow(double resolution) {
  CostmapOptions o;
  o.resolution = resolution;
  o.width = o.height = 10.0;
  o.rolling_window = true;
  o.footprint = labRobotPolygon();
  return o;
}

void BM_ObstacleLayerScan(benchmark::State& state) {
  const auto& scans = labScans();
  auto costmap =
      std::make_unique<LayeredCostmap>(rollingWindow(static_cast<double>(state.range(0)) / 1000.0));
  auto obstacles = std::make_shared<ObstacleLayer>();
  costmap->addLayer(obstacles);
  std::size_t k = 0;
  for (auto _ : state) {
    const TourScan& s = scans[k++ % scans.size()];
    obstacles->addScan(s.scan, s.pose);
    costmap->updateMap(s.pose.x, s.pose.y, s.pose.theta);
  }
  state.counters["beams"] = static_cast<double>(scans.front().scan.size());
}

void BM_ObstacleInflationRolling10m(benchmark::State& state) {
  const auto& scans = labScans();
  auto costmap = std::make_unique<LayeredCostmap>(rollingWindow(0.02));
  auto obstacles = std::make_shared<ObstacleLayer>();
  costmap->addLayer(obstacles);
  InflationOptions io;
  io.inflation_radius = static_cast<double>(state.range(0)) / 100.0;
  costmap->addLayer(std::make_shared<InflationLayer>(io));
  std::size_t k = 0;
  double window_cells = 0.0;
  for (auto _ : state) {
    const TourScan& s = scans[k++ % scans.size()];
    obstacles->addScan(s.scan, s.pose);
    costmap->updateMap(s.pose.x, s.pose.y, s.pose.theta);
    const LayeredCostmap::Window w = costmap->lastUpdateWindow();
    window_cells += static_cast<double>(w.xn - w.x0) * (w.yn - w.y0);
  }
  state.counters["window_cells"] = window_cells / static_cast<double>(state.iterations());
  state.counters["grid_cells"] = 500.0 * 500.0;
}

}  // namespace

BENCHMARK(BM_InflationFull2048)->Arg(55)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StaticInflationFull2048)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ObstacleLayerScan)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ObstacleInflationRolling10m)->Arg(20)->Arg(55)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
