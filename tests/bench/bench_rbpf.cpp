// Particle filter mapper speed and memory on simulated LMS100 scans (541 beams, 0.05 m maps).
//  - BM_RbpfFilterUpdate/<particles>: one filter update (proposal and weight of every particle,
//    resampling when due, every particle's map update), with the map of a few metres of lab
//    already built; linear/angularUpdate 0 so that every scan is an update.
//  - BM_RbpfRun/<particles>: a 10-minute exploration of the lab at 50 Hz with wheel odometry
//    (default slip) and gmapping's throttling (linearUpdate 1 m, angularUpdate 0.5 rad). The
//    scans are simulated outside the timed part. Counters: scans/s, x real time, filter updates,
//    resamplings, the maps' memory (shared tiles once) and the process's peak RSS (getrusage).
//    Second argument 1: the filter's odometry is laser odometry on top of the wheel odometry (the
//    program's default when a recording has wheel odometry), the scan matcher timed with the filter.
//  - BM_RbpfPipelineRun/<particles>: BM_RbpfRun/<particles>/1 through session::MappingPipeline
//    as `lidarmap-cli map` runs it (the registry's "rbpf": the filter on its odometry chain behind
//    slam::Mapper), to see what the pipeline costs against the filter and chain alone.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <memory>

#include "session/mapping_pipeline.h"
#include "sim/simulated_scanner.h"
#include "slam/mappers/rbpf_adapter.h"
#include "slam/particle_filter_mapper.h"
#include "slam/rbpf_odometry.h"

using namespace lidarmap;

namespace {

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

void BM_RbpfFilterUpdate(benchmark::State& state) {
  const int particles = static_cast<int>(state.range(0));
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
  const sim::BeamGeometry g;
  std::vector<sim::SimulatedScan> scans;
  for (uint64_t k = 0; k < 2000; k += 10) scans.push_back(sc.scan(k, g));  // 40 s, 0.2 s apart
  slam::RbpfOptions o;
  o.particles = particles;
  o.linearUpdate = 0.0;
  o.angularUpdate = 0.0;
  std::unique_ptr<slam::ParticleFilterMapper> pf;
  std::size_t next = scans.size();
  for (auto _ : state) {
    if (next == scans.size()) {
      state.PauseTiming();
      pf = std::make_unique<slam::ParticleFilterMapper>(o);
      for (next = 0; next < 20; ++next)
        pf->process(scans[next].scan, scans[next].odometry);  // a map to match on
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(pf->process(scans[next].scan, scans[next].odometry));
    ++next;
  }
  state.counters["beams"] = static_cast<double>(scans.front().scan.size());
  state.counters["resamplings"] = static_cast<double>(pf->stats().resamplings);
  state.counters["maps_MB"] = pf->memoryBytes() / 1e6;
}

void BM_RbpfRun(benchmark::State& state) {
  const int particles = static_cast<int>(state.range(0));
  const bool laser_odometry = state.range(1) != 0;
  const sim::World world = sim::World::builtin("lab");
  const sim::RobotPath path = sim::RobotPath::explore(world, 600.0, 1);
  const sim::BeamGeometry g;
  const uint64_t scans = static_cast<uint64_t>(600.0 / g.scan_period);
  slam::RbpfOptions o;
  o.particles = particles;
  slam::RbpfStats stats;
  std::size_t memory = 0;
  double seconds = 0;
  for (auto _ : state) {
    sim::SimulatedScanner sc(world, path);
    slam::ParticleFilterMapper pf(o);
    slam::RbpfOdometry odo(slam::RbpfOdometrySource::kLaserOnWheel);
    seconds = 0;
    for (uint64_t k = 0; k < scans; ++k) {
      const sim::SimulatedScan s = sc.scan(k, g);
      const auto t0 = std::chrono::steady_clock::now();
      const Pose2D odom = laser_odometry ? odo.process(s.scan, s.odometry) : s.odometry;
      benchmark::DoNotOptimize(pf.process(s.scan, odom));
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    state.SetIterationTime(seconds);
    stats = pf.stats();
    memory = pf.memoryBytes();
  }
  state.counters["scans_per_s"] = scans / seconds;
  state.counters["x_real_time"] = scans * g.scan_period / seconds;
  state.counters["updates"] = static_cast<double>(stats.updates);
  state.counters["ms_per_update"] = 1e3 * seconds / static_cast<double>(stats.updates);
  state.counters["resamplings"] = static_cast<double>(stats.resamplings);
  state.counters["maps_MB"] = memory / 1e6;
  state.counters["peak_rss_MB"] = peakRssMb();
}

void BM_RbpfPipelineRun(benchmark::State& state) {
  const int particles = static_cast<int>(state.range(0));
  const sim::World world = sim::World::builtin("lab");
  const sim::RobotPath path = sim::RobotPath::explore(world, 600.0, 1);
  const sim::BeamGeometry g;
  const uint64_t scans = static_cast<uint64_t>(600.0 / g.scan_period);
  session::PipelineOptions o;
  o.mappers = session::defaultMapperSettings("rbpf");
  o.mappers.find("rbpf")->as<slam::RbpfMapperOptions>()->filter.particles = particles;
  o.costmap = o.detect_objects = o.point_cloud = false;
  double seconds = 0;
  uint64_t updates = 0;
  for (auto _ : state) {
    sim::SimulatedScanner sc(world, path);
    session::MappingPipeline pipeline(o);
    seconds = 0;
    for (uint64_t k = 0; k < scans; ++k) {
      const sim::SimulatedScan s = sc.scan(k, g);
      const auto t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(pipeline.process(s.scan, s.odometry));
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    state.SetIterationTime(seconds);
    updates = pipeline.mapper()->mapRevision();
  }
  state.counters["scans_per_s"] = scans / seconds;
  state.counters["x_real_time"] = scans * g.scan_period / seconds;
  state.counters["updates"] = static_cast<double>(updates);
}

}  // namespace

BENCHMARK(BM_RbpfFilterUpdate)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_RbpfRun)
    ->Args({10, 0})
    ->Args({30, 0})
    ->Args({10, 1})
    ->Args({30, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(1);
BENCHMARK(BM_RbpfPipelineRun)
    ->Arg(10)
    ->Arg(30)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(1);
BENCHMARK_MAIN();
