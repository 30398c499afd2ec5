// Laser odometry throughput: scans per second of ScanMatcherOdometry (point-to-line ICP against
// keyframes, default options) on 541-beam scans of the simulated lab tour at 50 Hz with the
// datasheet noise. The scans are made before timing; each iteration runs the odometry from the
// first scan through the whole stretch, on one core.
#include <benchmark/benchmark.h>

#include <vector>

#include "sim/simulated_scanner.h"
#include "slam/scan_matcher_odometry.h"

using namespace lidarmap;

namespace {

const std::vector<LaserScan>& labScans(int count) {
  static std::vector<LaserScan> v;
  if (v.empty()) {
    sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
    const sim::BeamGeometry g;  // 541 beams, 0.5 deg, 50 Hz
    for (int k = 0; k < count; ++k) v.push_back(sc.scan(static_cast<uint64_t>(k), g).scan);
  }
  return v;
}

// 60 s of the lab tour (3,000 scans).
void BM_Odometry541Beams(benchmark::State& state) {
  const auto& scans = labScans(3000);
  slam::ScanMatcherOdometryStats stats;
  for (auto _ : state) {
    slam::ScanMatcherOdometry odo;
    for (const auto& s : scans) benchmark::DoNotOptimize(odo.process(s));
    stats = odo.stats();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(scans.size()));
  state.counters["beams"] = static_cast<double>(scans.front().size());
  state.counters["keyframes"] = static_cast<double>(stats.keyframes);
  state.counters["not_converged"] = static_cast<double>(stats.not_converged);
  state.counters["failed"] = static_cast<double>(stats.failed);
  state.counters["iter_per_scan"] =
      static_cast<double>(stats.iterations) / static_cast<double>(scans.size());
}

}  // namespace

BENCHMARK(BM_Odometry541Beams)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_MAIN();
