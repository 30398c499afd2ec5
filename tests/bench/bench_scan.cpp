// Per-scan costs before the mapper: the simulator's ray casting (541 beams in the lab and in the
// procedural office) and the range offset estimator (filter/range_offset_estimator.h) on a
// simulated 541-beam scan.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "filter/range_offset_estimator.h"
#include "sim/robot_path.h"
#include "sim/simulated_scanner.h"
#include "sim/world.h"

namespace {

using namespace lidarmap;

void raycastScans(benchmark::State& state, const sim::World& w, double x, double y) {
  double sum = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < 541; ++i) {
      const double a = -3.0 * M_PI / 4.0 + i * M_PI / 360.0;
      const double r = w.raycast(x, y, std::cos(a), std::sin(a), 20.0);
      sum += std::isfinite(r) ? r : 0.0;
    }
  }
  benchmark::DoNotOptimize(sum);
  state.counters["scans/s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate);
}

void BM_LabRaycastScan(benchmark::State& state) {
  raycastScans(state, sim::World::builtin("lab"), 0.0, -1.9);
}
BENCHMARK(BM_LabRaycastScan);

void BM_OfficeRaycastScan(benchmark::State& state) {
  const sim::World w = sim::World::office(1);
  const Pose2D start = sim::RobotPath::forWorld(w, 1).startPose();
  raycastScans(state, w, start.x, start.y);
}
BENCHMARK(BM_OfficeRaycastScan);

void BM_RangeOffsetEstimatorScan(benchmark::State& state) {
  sim::SimulatedScanner sim(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
  const sim::BeamGeometry g;
  std::vector<LaserScan> scans;
  for (int k = 0; k < 100; ++k) scans.push_back(sim.scan(static_cast<uint64_t>(k * 10), g).scan);
  filter::RangeOffsetEstimator est;
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(est.add(scans[k++ % scans.size()]));
  state.counters["scans/s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate);
  state.counters["offset_mm"] = est.offset() * 1000.0;
}
BENCHMARK(BM_RangeOffsetEstimatorScan);

}  // namespace

BENCHMARK_MAIN();
