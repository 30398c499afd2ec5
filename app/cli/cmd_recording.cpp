// lidarmap-cli record | simulate | info | convert: recordings from the command line.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "cli_args.h"
#include "commands.h"
#include "io/recording_io.h"
#include "io/recording_writer.h"
#include "io/ros_bag_writer.h"
#include "sensor/cola_framer.h"
#include "sensor/lms100_client.h"
#include "sensor/scan_data_telegram.h"
#include "sim/simulated_scanner.h"

namespace lidarmap::cli {
namespace {

// --format and --compression; without --format, the output's extension (.mcap, .db3, .bag), and
// for a name with none of them MCAP when `default_mcap` (new recordings), else a ROS 1 bag.
io::RecordingWriterOptions writerOptions(const Args& a, bool default_mcap) {
  io::RecordingWriterOptions o;
  if (a.has("format")) {
    auto f = io::parseRecordingFormat(a.get("format"));
    if (!f) throw UsageError("--format is mcap, ros1 or sqlite, not '" + a.get("format") + "'");
    o.format = *f;
  } else {
    const std::string out = a.has("out") ? a.get("out") : a.positional().back();
    const bool bag = out.size() >= 4 && out.compare(out.size() - 4, 4, ".bag") == 0;
    o.format = io::formatForPath(out);
    if (o.format == io::RecordingFormat::kRos1 && !bag && default_mcap) o.format = io::RecordingFormat::kMcap;
  }
  const std::string c = a.get("compression", "zstd");
  if (c == "zstd") {
    o.compression = io::ChunkCompression::kZstd;
  } else if (c == "lz4") {
    o.compression = io::ChunkCompression::kLz4Frame;
  } else if (c == "none") {
    o.compression = io::ChunkCompression::kNone;
  } else {
    throw UsageError("--compression is zstd, lz4 or none, not '" + c + "'");
  }
  if (a.has("compression") && o.format != io::RecordingFormat::kMcap) {
    throw UsageError("--compression is for MCAP output");
  }
  return o;
}

}  // namespace

int runRecord(const std::vector<std::string>& argv) {
  Args a(argv, {"host", "port", "out", "duration", "count", "format", "compression"}, {});
  if (a.help() || !a.has("host") || !a.has("out")) {
    std::printf(
        "usage: lidarmap-cli record --host H [--port 2111] --out FILE.mcap|FILE.bag [--duration S] [--count N]\n"
        "                           [--format mcap|ros1|sqlite] [--compression zstd|lz4|none]\n"
        "Records the scanner's stream as a ROS 2 bag in one MCAP file (the default; zstd chunks) or\n"
        "a ROS 1 bag (--format ros1, or a name ending in .bag) or rosbag2 SQLite (.db3):\n"
        "sensor_msgs/LaserScan on /scan, the raw CoLa-A telegrams on /lms100/telegram (for a\n"
        "byte-exact replay), the device configuration on /lms100/config. The file is written as\n"
        "FILE.active and renamed when recording ends, so a crash leaves a readable FILE.active (all\n"
        "but its last chunk). Stops after --duration seconds, --count scans, or on Ctrl-C.\n");
    if (!a.help()) throw UsageError(!a.has("host") ? "--host is required" : "--out is required");
    return 0;
  }
  sensor::ClientOptions o;
  o.host = a.get("host");
  o.port = static_cast<uint16_t>(a.getInt("port", 2111, 1, 65535));
  const double duration = a.getDouble("duration", 0, 0, 1e7);
  const long count = a.getInt("count", 0, 0, 1L << 40);
  {
    sensor::TcpSocket probe;
    if (auto s = probe.connect(o.host, o.port, o.connect_timeout); !s) {
      std::fprintf(stderr, "lidarmap-cli record: %s\n", s.error().c_str());
      return 1;
    }
  }
  auto w = io::RecordingWriter::open(a.get("out"), writerOptions(a, /*default_mcap=*/true));
  if (!w) {
    std::fprintf(stderr, "lidarmap-cli record: %s\n", w.error().c_str());
    return 1;
  }
  io::RecordingWriter& writer = *w.value();
  sensor::Lms100Client client(o);
  installSignalHandlers();
  client.start();
  const auto t0 = std::chrono::steady_clock::now();
  long n = 0;
  bool config_written = false;
  double first = 0, last = 0;
  while (!interrupted()) {
    if (duration > 0 && std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(duration)) break;
    if (count > 0 && n >= count) break;
    if (client.status().state == sensor::ClientState::kError) {
      std::fprintf(stderr, "lidarmap-cli record: %s\n", client.status().message.c_str());
      break;
    }
    auto s = client.nextScan(std::chrono::milliseconds(200));
    if (!s) continue;
    if (!config_written) {
      const auto st = client.status();
      std::string cfg = st.config.describe() + ", mean filter " +
                        (st.mean_filter.enabled ? std::to_string(st.mean_filter.scans) + " scans" : "off");
      if (st.ident) cfg = st.ident->name + " " + st.ident->version + ": " + cfg;
      writer.writeDeviceConfig(s->scan.stamp, cfg);
      config_written = true;
      first = s->scan.stamp;
    }
    io::RecordedScan r;
    r.scan = std::move(s->scan);
    r.host_stamp = s->host_receive;
    r.raw_telegram = std::move(s->raw);
    last = r.scan.stamp;
    writer.write(r);
    ++n;
    if (n % 250 == 0) {
      std::fprintf(stderr, "\rrecorded %ld scans (%.1f s)", n, last - first);
    }
  }
  const auto st = client.status();
  client.stop();
  const Status closed = writer.close();
  const auto ws = writer.stats();
  std::fprintf(stderr, "\r");
  std::printf("recorded %llu scans (%.2f s) to %s: sensor dropped %llu, rejected %llu, disk dropped %llu\n",
              static_cast<unsigned long long>(ws.scans_written), last - first, a.get("out").c_str(),
              static_cast<unsigned long long>(st.dropped), static_cast<unsigned long long>(st.rejected),
              static_cast<unsigned long long>(ws.scans_dropped));
  if (!closed) {
    std::fprintf(stderr, "lidarmap-cli record: %s\n", closed.error().c_str());
    return 1;
  }
  if (ws.scans_dropped > 0) std::fprintf(stderr, "warning: the disk was slower than the sensor\n");
  return n > 0 ? 0 : 1;
}

int runSimulate(const std::vector<std::string>& argv) {
  Args a(argv,
         {"world", "out", "duration", "freq", "res", "seed", "people", "systematic", "sigma",
          "odom-slip", "returns", "world-seed"},
         {"no-telegrams"});
  if (a.help() || !a.has("out")) {
    std::printf(
        "usage: lidarmap-cli simulate --out FILE.bag|FILE.mcap|FILE.db3 [--world NAME|MAP.yaml] [--duration S]\n"
        "                             [--returns N] [--world-seed N]\n"
        "                             [--freq 50|25] [--res 0.5|0.25] [--seed N] [--people N]\n"
        "                             [--systematic MM] [--sigma MM] [--odom-slip X]\n"
        "                             [--no-telegrams]\n"
        "Writes a simulated LMS100 recording: scans along the world's robot path with the\n"
        "datasheet noise (sigma 12 mm, a systematic error within +-30 mm drawn from the seed, or\n"
        "--systematic), ground truth on /ground_truth and wheel odometry with slip on /odom\n"
        "(--odom-slip X: after 1 m driven the distance error has the sigma X m and the heading\n"
        "error X rad, after 1 rad turned the heading error X rad, growing with the square root of\n"
        "the length, whatever the scan rate; default 0.02). Scans are quantised to mm as the\n"
        "device sends them, with raw telegrams.\n"
        "The built-in worlds lab, corridor, room and loop have a fixed tour (wall: a standing\n"
        "robot) that --duration cuts or extends. The office and map worlds are explored: for\n"
        "360 s by default, or for about --duration S, recorded to the end of the run, back at\n"
        "the start; --returns N makes it N excursions, each ending at the start (default 1).\n"
        "--world-seed N draws another office building (default 1).\n");
    if (!a.help()) throw UsageError("--out is required");
    return 0;
  }
  const std::string world_spec = a.get("world", "lab");
  const std::vector<std::string> builtins = sim::World::builtinNames();
  const bool office = world_spec == "office";
  // The office and map worlds have no tour: they are explored.
  const bool explored =
      office || std::find(builtins.begin(), builtins.end(), world_spec) == builtins.end();
  if (a.has("world-seed") && !office) throw UsageError("--world-seed is for --world office");
  if (a.has("returns") && !explored) {
    throw UsageError("--returns is for explored worlds (office or a map): " + world_spec +
                     " has a fixed tour");
  }
  const long world_seed = a.getInt("world-seed", 1, 0, 1L << 40);
  sim::World world = office ? sim::World::office(static_cast<uint64_t>(world_seed))
                            : sim::World::fromSpec(world_spec);
  // Without --duration and --returns, the path of today's recordings: forWorld's 360 s.
  const bool planned = explored && (a.has("duration") || a.has("returns"));
  const int returns = static_cast<int>(a.getInt("returns", 1, 1, 100));
  sim::RobotPath path = planned ? sim::RobotPath::forWorld(
                                      world, 1, a.getDouble("duration", 360.0, 0.1, 1e6), returns)
                                : sim::RobotPath::forWorld(world);
  sim::SimOptions so;
  so.seed = static_cast<uint64_t>(a.getInt("seed", 1, 0, 1L << 40));
  so.people = static_cast<int>(a.getInt("people", 0, 0, 20));
  if (a.has("systematic")) {
    so.noise.fixed_systematic = true;
    so.noise.systematic = a.getDouble("systematic", 0, -100, 100) / 1000.0;
  }
  so.noise.sigma = a.getDouble("sigma", 12, 0, 200) / 1000.0;
  if (a.has("odom-slip")) {
    const double slip = a.getDouble("odom-slip", 0.02, 0.0, 1.0);
    so.odometry.translation_slip = slip;
    so.odometry.rotation_slip = slip;
    so.odometry.rotation_per_meter = slip;
  }
  const double freq = a.getDouble("freq", 50, 25, 50);
  const double res = a.getDouble("res", 0.5, 0.25, 0.5);
  sensor::DeviceScanConfig cfg{static_cast<uint32_t>(std::lround(freq * 100)), static_cast<uint32_t>(std::lround(res * 10000)), -450000, 2250000};
  if (auto e = sensor::validateScanConfig(cfg); e != sensor::SetScanConfigError::kOk) {
    throw UsageError("the LMS100 does not run " + cfg.describe() + ": " + sensor::describe(e));
  }
  // A planned exploration is recorded to its end, which is a few per cent past --duration.
  const double duration =
      planned ? path.duration()
              : a.getDouble("duration", path.duration() > 0 ? path.duration() : 20.0, 0.1, 1e6);
  sim::SimulatedScanner scanner(std::move(world), std::move(path), so);
  sim::BeamGeometry g;
  g.angle_increment = res * M_PI / 180.0;
  g.count = cfg.beamCount();
  g.scan_period = 1.0 / freq;
  const auto n = static_cast<uint64_t>(std::floor(duration * freq)) + 1;
  io::RecordingWriterOptions wo;  // the format by the name: .mcap, .db3, else a ROS 1 bag
  wo.queue_capacity = 256;
  wo.block_when_full = true;  // offline: the simulator waits for the disk
  auto w = io::RecordingWriter::open(a.get("out"), wo);
  if (!w) {
    std::fprintf(stderr, "lidarmap-cli simulate: %s\n", w.error().c_str());
    return 1;
  }
  io::RecordingWriter& writer = *w.value();
  const double t0 = 1.7e9;  // stamps as from a host clock (s since the epoch)
  const std::string world_text =
      office ? world_spec + " " + std::to_string(world_seed) : world_spec;
  writer.writeDeviceConfig(t0, "simulated LMS100 (" + world_text + ", seed " +
                                   std::to_string(so.seed) + "): " + cfg.describe() +
                                   ", systematic error " +
                                   std::to_string(scanner.systematicError() * 1000.0) + " mm");
  const bool telegrams = !a.has("no-telegrams");
  for (uint64_t k = 0; k < n; ++k) {
    sim::SimulatedScan s = scanner.scan(k, g);
    io::RecordedScan r;
    // What the device would send: mm ranges. The scan is the decoded telegram, so that a replay of
    // the raw telegrams gives the same scans.
    const auto t = sensor::cola::telegramFromScan(s.scan, 0xA037B9, static_cast<uint32_t>(k + 1),
                                                  static_cast<uint32_t>(k + 1),
                                                  static_cast<uint32_t>((12.5 + s.scan.stamp) * 1e6));
    r.scan = sensor::cola::toLaserScan(t);
    r.scan.stamp = t0 + s.scan.stamp;
    r.scan.range_min = s.scan.range_min;
    r.scan.range_max = s.scan.range_max;
    if (telegrams) r.raw_telegram = sensor::cola::encodeScanData(t);
    r.truth = s.truth;
    r.odometry = s.odometry;
    writer.write(r);
  }
  if (auto st = writer.close(); !st) {
    std::fprintf(stderr, "lidarmap-cli simulate: %s\n", st.error().c_str());
    return 1;
  }
  std::printf("wrote %llu scans (%.1f s, %s) to %s; systematic error %.1f mm\n", static_cast<unsigned long long>(n),
              (n - 1) / freq, cfg.describe().c_str(), a.get("out").c_str(), scanner.systematicError() * 1000.0);
  if (planned) {
    double length = 0.0;
    const std::vector<sim::RobotPath::Waypoint>& wp = scanner.path().waypoints();
    for (std::size_t k = 1; k < wp.size(); ++k)
      length += std::hypot(wp[k].x - wp[k - 1].x, wp[k].y - wp[k - 1].y);
    std::printf("path: explored %.1f s, %.1f m, %d return(s) to the start\n",
                scanner.path().duration(), length, returns);
  }
  return 0;
}

int runInfo(const std::vector<std::string>& argv) {
  Args a(argv, {"topic"}, {});
  if (a.help() || a.positional().size() != 1) {
    std::printf("usage: lidarmap-cli info FILE [--topic T]\n"
                "Describes a recording (ROS 1 bag, ROS 2 bag: MCAP, SQLite .db3 or a bag folder, or a\n"
                "CARMEN log): format, topics, scans, duration, beams,\n"
                "field of view, angular step, range limits, odometry, and what was skipped and why.\n");
    if (!a.help()) throw UsageError("expected one FILE");
    return 0;
  }
  const std::string path = a.positional()[0];
  io::OpenOptions oo;
  oo.scan_topic = a.get("topic");
  auto rec = io::openRecording(path, oo);
  if (!rec) {
    std::fprintf(stderr, "lidarmap-cli info: %s\n", rec.error().c_str());
    return 1;
  }
  std::fputs(io::describeRecording(*rec).c_str(), stdout);
  return 0;
}

int runConvert(const std::vector<std::string>& argv) {
  Args a(argv, {"topic", "format", "compression"}, {});
  if (a.help() || a.positional().size() != 2) {
    std::printf("usage: lidarmap-cli convert IN OUT.mcap|OUT.bag|OUT.db3 [--topic T] [--format mcap|ros1|sqlite]\n"
                "                            [--compression zstd|lz4|none]\n"
                "Converts a recording (CARMEN log, any ROS 1 bag, any ROS 2 bag: MCAP, SQLite or a bag folder)\n"
                "to a LidarMap recording (scans on /scan, telegrams on /lms100/telegram, odometry on /odom,\n"
                "ground truth on /ground_truth): MCAP for OUT.mcap, rosbag2 SQLite for OUT.db3, else a ROS 1\n"
                "bag (or as --format says). Streams: recordings of hours convert in bounded memory.\n");
    if (!a.help()) throw UsageError("expected IN and OUT");
    return 0;
  }
  io::OpenOptions oo;
  oo.scan_topic = a.get("topic");
  auto rec = io::openRecording(a.positional()[0], oo);
  if (!rec) {
    std::fprintf(stderr, "lidarmap-cli convert: %s\n", rec.error().c_str());
    return 1;
  }
  if (auto s = io::writeRecording(*rec, a.positional()[1], writerOptions(a, /*default_mcap=*/false)); !s) {
    std::fprintf(stderr, "lidarmap-cli convert: %s\n", s.error().c_str());
    return 1;
  }
  std::printf("converted %zu scans (%s) to %s", rec->scans.size(), rec->format.c_str(), a.positional()[1].c_str());
  if (rec->skipped) std::printf("; %llu lines/records skipped (see 'lidarmap-cli info')", static_cast<unsigned long long>(rec->skipped));
  std::printf("\n");
  return 0;
}

}  // namespace lidarmap::cli
