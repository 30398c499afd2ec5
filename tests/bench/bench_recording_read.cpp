// Reading recordings from disk: scans per second for a ten-minute 50 Hz LMS100 recording (ROS 1
// bag and MCAP with raw telegrams, 30,000 scans: open, then decode every scan as a replay does)
// and for the MIT CSAIL CARMEN log. The files are written once, before timing; the page cache is
// warm (what a user re-opening a recording sees). Hours-long recordings: bench_long_recording.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>

#include "io/carmen_log_reader.h"
#include "io/recording_io.h"
#include "io/ros_bag_reader.h"
#include "io/ros_bag_writer.h"
#include "sensor/scan_data_telegram.h"
#include "sim/simulated_scanner.h"

using namespace lidarmap;

namespace {

const std::string& tenMinuteBag() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() / "lidarmap-bench-10min.bag").string();
    if (std::filesystem::exists(p)) return p;
    sim::SimulatedScanner scanner(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
    io::BagWriterOptions o;
    o.queue_capacity = 1 << 20;
    auto w = io::RosBagWriter::open(p, o);
    sim::BeamGeometry g;
    for (uint64_t k = 0; k < 30000; ++k) {
      auto s = scanner.scan(k, g);
      auto t = sensor::cola::telegramFromScan(s.scan, 1, static_cast<uint32_t>(k), static_cast<uint32_t>(k),
                                              static_cast<uint32_t>(k * 20000));
      io::RecordedScan r;
      r.scan = sensor::cola::toLaserScan(t);
      r.scan.stamp = 1.7e9 + s.scan.stamp;
      r.raw_telegram = sensor::cola::encodeScanData(t);
      r.truth = s.truth;
      r.odometry = s.odometry;
      w.value()->write(r);
    }
    w.value()->close();
    return p;
  }();
  return path;
}

const std::string& tenMinuteMcap() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() / "lidarmap-bench-10min.mcap").string();
    if (std::filesystem::exists(p)) return p;
    auto bag = io::openRecording(tenMinuteBag());
    io::writeRecording(*bag, p);
    return p;
  }();
  return path;
}

// Opens the file and decodes every scan (ranges, telegram, poses).
void readEveryScan(benchmark::State& state, const std::string& path) {
  std::size_t scans = 0;
  for (auto _ : state) {
    auto r = io::openRecording(path);
    if (!r) {
      state.SkipWithError(r.error().c_str());
      break;
    }
    scans = r->scans.size();
    std::size_t beams = 0;
    for (std::size_t i = 0; i < scans; ++i) beams += r->scans[i].scan.ranges.size();
    benchmark::DoNotOptimize(beams);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(scans));
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(std::filesystem::file_size(path)));
  state.counters["scans"] = static_cast<double>(scans);
}

void BM_ReadTenMinuteBag(benchmark::State& state) { readEveryScan(state, tenMinuteBag()); }
void BM_ReadTenMinuteMcap(benchmark::State& state) { readEveryScan(state, tenMinuteMcap()); }

void BM_ReadMitCarmenLog(benchmark::State& state) {
  const std::string path = std::string(LIDARMAP_SHARED_DIR) + "/data/mit-csail/mit-csail.clf";
  std::size_t scans = 0;
  for (auto _ : state) {
    auto r = io::readCarmenLog(path);
    if (!r) state.SkipWithError(r.error().c_str());
    scans = r->scans.size();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(scans));
  state.counters["scans"] = static_cast<double>(scans);
}

}  // namespace

BENCHMARK(BM_ReadTenMinuteBag)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_ReadTenMinuteMcap)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_ReadMitCarmenLog)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
