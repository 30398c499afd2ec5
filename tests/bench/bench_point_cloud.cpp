// The 3D view's point cloud (engine/session/point_cloud_builder, engine/io/pcd_file):
//  - BM_CloudAddScan: one 541-beam scan of the simulated lab tour (truth poses) into the cloud,
//    5 cm voxels, z = 0.05 m/s of time, after `range(0)` thousand scans already went in (the voxel
//    index is then that big); items/s = scans per second.
//  - BM_CloudSnapshotCopy: the copy a snapshot takes of a cloud of `range(0)` thousand points
//    (shared full chunks + the open one).
//  - BM_WritePcd: a binary PCD of `range(0)` thousand points to /tmp (temp + fsync + rename).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "io/pcd_file.h"
#include "session/point_cloud_builder.h"
#include "sim/simulated_scanner.h"

using namespace lidarmap;

namespace {

struct Tour {
  std::vector<LaserScan> scans;
  std::vector<Pose2D> poses;
};

const Tour& tour() {
  static const Tour t = [] {
    Tour r;
    sim::SimulatedScanner scanner(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
    const sim::BeamGeometry g;
    for (uint64_t k = 0; k < 3000; ++k) {
      sim::SimulatedScan s = scanner.scan(k, g);
      r.scans.push_back(std::move(s.scan));
      r.poses.push_back(s.truth);
    }
    return r;
  }();
  return t;
}

PointCloud filledCloud(std::size_t points) {
  PointCloud c;
  for (std::size_t i = 0; i < points; ++i) {
    const float f = static_cast<float>(i);
    c.push_back({f * 1e-3f, -f * 1e-3f, f * 1e-5f, 100.0f, f * 1e-4f});
  }
  return c;
}

void BM_CloudAddScan(benchmark::State& state) {
  const Tour& t = tour();
  session::PointCloudBuilder b;
  const std::size_t warm = static_cast<std::size_t>(state.range(0)) * 1000;
  for (std::size_t k = 0; k < warm; ++k) {
    const std::size_t i = k % t.scans.size();
    LaserScan s = t.scans[i];
    s.stamp = 0.02 * static_cast<double>(k);
    b.add(s, t.poses[i]);
  }
  std::size_t k = warm;
  for (auto _ : state) {
    state.PauseTiming();
    const std::size_t i = k % t.scans.size();
    LaserScan s = t.scans[i];
    s.stamp = 0.02 * static_cast<double>(k++);
    state.ResumeTiming();
    b.add(s, t.poses[i]);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["points"] = static_cast<double>(b.cloud().size());
  state.counters["merged_pct"] =
      100.0 * static_cast<double>(b.cloud().merged) /
      static_cast<double>(b.cloud().merged + b.cloud().size() + b.cloud().dropped);
}
BENCHMARK(BM_CloudAddScan)->Arg(0)->Arg(10)->Unit(benchmark::kMicrosecond);

void BM_CloudSnapshotCopy(benchmark::State& state) {
  const PointCloud c = filledCloud(static_cast<std::size_t>(state.range(0)) * 1000);
  for (auto _ : state) {
    auto copy = std::make_shared<const PointCloud>(c);
    benchmark::DoNotOptimize(copy);
  }
}
BENCHMARK(BM_CloudSnapshotCopy)->Arg(100)->Arg(2000)->Unit(benchmark::kMicrosecond);

void BM_WritePcd(benchmark::State& state) {
  const PointCloud c = filledCloud(static_cast<std::size_t>(state.range(0)) * 1000);
  const std::string path = "/tmp/lidarmap_bench_cloud.pcd";
  for (auto _ : state) {
    const Status s = io::writePcd(path, c);
    if (!s) state.SkipWithError(s.error().c_str());
  }
  std::remove(path.c_str());
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(c.size() * 20));
}
BENCHMARK(BM_WritePcd)->Arg(200)->Arg(2000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
