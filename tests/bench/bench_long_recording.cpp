// Long recordings: a two-hour (or --minutes M) 50 Hz LMS100 recording with raw telegrams and
// odometry, written as MCAP (zstd) and as a ROS 1 bag, then each opened in a fresh process that
// reads every scan. Prints the time to open, scans per second and the reader's peak memory.
// Not a CI test (figures, not pass/fail).
//   bench_long_recording all DIR [MINUTES]     generate both (if missing) and read both
//   bench_long_recording generate FILE MINUTES  one file (.mcap or .bag)
//   bench_long_recording read FILE              open + read every scan, one line of figures
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "io/recording_io.h"
#include "io/recording_writer.h"
#include "sensor/scan_data_telegram.h"
#include "sim/simulated_scanner.h"

using namespace lidarmap;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

long peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

int generate(const std::string& path, double minutes) {
  // 500 simulated scans of the lab (ranges with noise, their telegrams), cycled with advancing
  // stamps, counters and odometry: what a 50 Hz recording holds, without hours of ray casting.
  sim::SimulatedScanner scanner(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
  sim::BeamGeometry g;
  std::vector<sim::SimulatedScan> base;
  for (uint64_t k = 0; k < 500; ++k) base.push_back(scanner.scan(k, g));
  const auto n = static_cast<uint64_t>(minutes * 60 * 50);
  const auto t = Clock::now();
  io::RecordingWriterOptions o;
  o.queue_capacity = 256;
  o.block_when_full = true;
  auto w = io::RecordingWriter::open(path, o);
  if (!w) {
    std::fprintf(stderr, "%s\n", w.error().c_str());
    return 1;
  }
  for (uint64_t k = 0; k < n; ++k) {
    const sim::SimulatedScan& s = base[k % base.size()];
    auto tg = sensor::cola::telegramFromScan(s.scan, 0xA037B9, static_cast<uint32_t>(k + 1), static_cast<uint32_t>(k + 1),
                                             static_cast<uint32_t>(k * 20000));
    io::RecordedScan r;
    r.scan = sensor::cola::toLaserScan(tg);
    r.scan.stamp = 1.7e9 + k * 0.02;
    r.host_stamp = r.scan.stamp + 0.004;
    r.raw_telegram = sensor::cola::encodeScanData(tg);
    r.odometry = Pose2D{k * 1e-4, 0.0, 0.0};
    r.truth = s.truth;
    w.value()->write(r);
  }
  if (auto st = w.value()->close(); !st) {
    std::fprintf(stderr, "%s\n", st.error().c_str());
    return 1;
  }
  std::printf("wrote %s: %llu scans (%.0f min), %.0f MB in %.1f s\n", path.c_str(), static_cast<unsigned long long>(n),
              minutes, std::filesystem::file_size(path) / 1e6, since(t));
  return 0;
}

int read(const std::string& path) {
  const auto t0 = Clock::now();
  auto rec = io::openRecording(path);
  if (!rec) {
    std::fprintf(stderr, "%s\n", rec.error().c_str());
    return 1;
  }
  const double open_s = since(t0);
  const long rss_open = peakRssMb();
  const auto t1 = Clock::now();
  std::size_t beams = 0, telegram_bytes = 0, with_odom = 0;
  for (std::size_t i = 0; i < rec->scans.size(); ++i) {
    const io::RecordedScan s = rec->scans[i];
    beams += s.scan.ranges.size();
    telegram_bytes += s.raw_telegram.size();
    with_odom += s.odometry ? 1 : 0;
  }
  const double read_s = since(t1);
  const auto t2 = Clock::now();
  const io::RecordedScan middle = rec->scans[rec->scans.size() / 2];  // a seek
  const double seek_ms = since(t2) * 1e3;
  std::printf("%-6s %9zu scans %7.0f MB  open %6.2f s  read %7.1f s  %8.0f scans/s  seek %.2f ms  "
              "peak RSS %4ld MB (after open %ld MB)  beams %zu telegram MB %.0f odometry %zu\n",
              rec->format.c_str(), rec->scans.size(), std::filesystem::file_size(path) / 1e6, open_s, read_s,
              rec->scans.size() / read_s, seek_ms, peakRssMb(), rss_open, beams, telegram_bytes / 1e6, with_odom);
  (void)middle;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "generate" && argc == 4) return generate(argv[2], std::atof(argv[3]));
  if (mode == "read" && argc == 3) return read(argv[2]);
  if (mode == "all" && argc >= 3) {
    const std::string dir = argv[2];
    const double minutes = argc > 3 ? std::atof(argv[3]) : 120.0;
    std::filesystem::create_directories(dir);
    const std::string tag = std::to_string(static_cast<int>(minutes)) + "min";
    for (const std::string ext : {".mcap", ".bag"}) {
      const std::string file = dir + "/lidarmap-" + tag + ext;
      if (!std::filesystem::exists(file) && generate(file, minutes) != 0) return 1;
    }
    // Each read in a fresh process, so that its peak memory is the reader's alone.
    for (const std::string ext : {".mcap", ".bag"}) {
      const std::string file = dir + "/lidarmap-" + tag + ext;
      const pid_t pid = fork();
      if (pid == 0) {
        const int rc = read(file);
        std::fflush(stdout);
        _exit(rc);
      }
      int status = 0;
      waitpid(pid, &status, 0);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return 1;
    }
    return 0;
  }
  std::fprintf(stderr,
               "usage: bench_long_recording all DIR [MINUTES=120] | generate FILE.mcap|FILE.bag MINUTES | read FILE\n");
  return 2;
}
