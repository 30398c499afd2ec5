// Hector-style mapper throughput: scans per second at 0.05 m with 3 levels on 541-beam scans of
// the simulated lab (datasheet noise), the usual 0.4 m / 0.9 rad map-update throttling. The
// scans are made before timing; the mapper runs from an empty map through the whole tour.
// BM_HectorPipeline*: the same through session::MappingPipeline as `lidarmap-cli map` runs it
// (the registry's "hector" behind slam::Mapper, the filter stage, the trajectory's stamps), to
// see what the pipeline costs against the mapper alone.
#include <benchmark/benchmark.h>

#include <map>

#include "session/mapping_pipeline.h"
#include "sim/simulated_scanner.h"
#include "slam/hector_mapper.h"

using namespace lidarmap;

namespace {

const std::vector<LaserScan>& labScans(int count, double res_deg) {
  static std::map<std::pair<int, double>, std::vector<LaserScan>> cache;
  auto& v = cache[{count, res_deg}];
  if (v.empty()) {
    sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
    sim::BeamGeometry g;
    g.angle_increment = degToRad(res_deg);
    g.count = static_cast<int>(270.0 / res_deg) + 1;
    g.scan_period = res_deg < 0.5 ? 0.04 : 0.02;
    for (int k = 0; k < count; ++k) v.push_back(sc.scan(static_cast<uint64_t>(k), g).scan);
  }
  return v;
}

void run(benchmark::State& state, int count, double res_deg, int levels) {
  const auto& scans = labScans(count, res_deg);
  slam::HectorOptions o;
  o.map_multi_res_levels = levels;
  uint64_t updates = 0;
  for (auto _ : state) {
    slam::HectorMapper m(o);
    for (const auto& s : scans) benchmark::DoNotOptimize(m.process(s));
    updates = m.stats().map_updates;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(scans.size()));
  state.counters["beams"] = static_cast<double>(scans.front().size());
  state.counters["map_updates"] = static_cast<double>(updates);
}

void runPipeline(benchmark::State& state, int count, double res_deg) {
  const auto& scans = labScans(count, res_deg);
  session::PipelineOptions o;  // the defaults: hector, 0.05 m, 3 levels
  o.costmap = o.detect_objects = o.point_cloud = false;
  for (auto _ : state) {
    session::MappingPipeline pipeline(o);
    for (const auto& s : scans) benchmark::DoNotOptimize(pipeline.process(s, std::nullopt));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(scans.size()));
}

// 60 s of the lab tour at 50 Hz (3,000 scans).
void BM_Hector541Beams3Levels(benchmark::State& state) { run(state, 3000, 0.5, 3); }
void BM_Hector541Beams2Levels(benchmark::State& state) { run(state, 3000, 0.5, 2); }
// 120 s at 25 Hz, 0.25 deg (3,000 scans of 1081 beams).
void BM_Hector1081Beams3Levels(benchmark::State& state) { run(state, 3000, 0.25, 3); }
void BM_HectorPipeline541Beams3Levels(benchmark::State& state) { runPipeline(state, 3000, 0.5); }

}  // namespace

BENCHMARK(BM_Hector541Beams3Levels)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_Hector541Beams2Levels)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_Hector1081Beams3Levels)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_HectorPipeline541Beams3Levels)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_MAIN();
