// Decoding LMDscandata telegrams: framing + tokenising + decoding + conversion to a LaserScan.
// items_per_second is scans per second on one core.
#include <benchmark/benchmark.h>

#include <fstream>
#include <random>
#include <sstream>

#include "sensor/cola_framer.h"
#include "sensor/scan_data_telegram.h"

using namespace lidarmap::sensor;

namespace {

// A telegram as the LMS100 sends it: indoor ranges 0.5..8 m with some no-returns.
std::string makeTelegram(int beams, uint32_t resolution, bool rssi) {
  cola::ScanDataTelegram t;
  t.serial_number = 0xA037B9;
  t.scan_frequency = resolution == 2500 ? 2500 : 5000;
  cola::Channel d;
  d.content = "DIST1";
  d.start_angle = -450000;
  d.angular_step = resolution;
  std::mt19937 rng(42);
  std::uniform_int_distribution<uint32_t> mm(500, 8000);
  for (int i = 0; i < beams; ++i) d.values.push_back(i % 37 == 0 ? 0 : mm(rng));
  t.channels16.push_back(d);
  if (rssi) {
    cola::Channel r = d;
    r.content = "RSSI1";
    for (auto& v : r.values) v = 100 + v % 150;
    t.channels16.push_back(r);
  }
  t.device_name = std::string("not defined");
  return cola::frame(cola::encodeScanData(t));
}

void decodeLoop(benchmark::State& state, const std::string& wire) {
  cola::Framer framer;
  std::size_t beams = 0;
  for (auto _ : state) {
    framer.feed(wire);
    auto payload = framer.next();
    auto t = cola::decodeScanData(*payload);
    if (!t || !cola::validate(*t).empty()) state.SkipWithError("decode failed");
    auto scan = cola::toLaserScan(*t);
    beams = scan.size();
    benchmark::DoNotOptimize(scan.ranges.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(wire.size()));
  state.counters["beams"] = static_cast<double>(beams);
}

void BM_Decode541(benchmark::State& state) { decodeLoop(state, makeTelegram(541, 5000, false)); }
void BM_Decode1081(benchmark::State& state) { decodeLoop(state, makeTelegram(1081, 2500, false)); }
void BM_Decode1081Rssi(benchmark::State& state) { decodeLoop(state, makeTelegram(1081, 2500, true)); }

void BM_DecodeRealLms111(benchmark::State& state) {
  std::ifstream in(std::string(LIDARMAP_TEST_DATA_DIR) + "/sick/lms111_scans_cola_a.txt");
  std::string line;
  std::getline(in, line);
  decodeLoop(state, cola::frame(line));
}

void BM_Encode541(benchmark::State& state) {
  const std::string wire = makeTelegram(541, 5000, false);
  auto t = cola::decodeScanData(wire.substr(1, wire.size() - 2));
  for (auto _ : state) {
    std::string s = cola::encodeScanData(*t);
    benchmark::DoNotOptimize(s.data());
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK(BM_Decode541);
BENCHMARK(BM_Decode1081);
BENCHMARK(BM_Decode1081Rssi);
BENCHMARK(BM_DecodeRealLms111);
BENCHMARK(BM_Encode541);
BENCHMARK_MAIN();
