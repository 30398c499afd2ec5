// lidarmap-cli emulate | scan | config: the LMS100 link from the command line.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <thread>

#include "cli_args.h"
#include "io/recording_io.h"
#include "commands.h"
#include "sensor/lms100_client.h"
#include "sensor/lms100_emulator.h"
#include "sim/world.h"

namespace lidarmap::cli {
namespace {

std::atomic<bool> g_interrupted{false};

void onSignal(int) { g_interrupted = true; }

std::string joinWorlds() {
  std::string s;
  for (const auto& n : sim::World::builtinNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// --set freq=25,res=0.25,start=-45,stop=225,mean=10,rssi=1 -> device settings.
sensor::DeviceSettings parseSettings(const std::string& spec, const sensor::DeviceScanConfig& base) {
  sensor::DeviceSettings s;
  sensor::DeviceScanConfig c = base;
  bool scan_changed = false;
  auto number = [](const std::string& k, const std::string& v) {
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end) throw UsageError("--set " + k + " must be a number, got '" + v + "'");
    return d;
  };
  for (const auto& [k, v] : parseKeyValues(spec)) {
    const double d = number(k, v);
    if (k == "freq") {
      c.frequency = static_cast<uint32_t>(std::lround(d * 100));
      scan_changed = true;
    } else if (k == "res") {
      c.resolution = static_cast<uint32_t>(std::lround(d * 10000));
      scan_changed = true;
    } else if (k == "start") {
      c.start_angle = static_cast<int32_t>(std::lround(d * 10000));
      scan_changed = true;
    } else if (k == "stop") {
      c.stop_angle = static_cast<int32_t>(std::lround(d * 10000));
      scan_changed = true;
    } else if (k == "mean") {
      const long n = std::lround(d);
      if (n != 0 && (n < 2 || n > 100)) throw UsageError("--set mean must be 0 (off) or 2..100");
      s.mean_filter = sensor::MeanFilterConfig{n != 0, static_cast<uint32_t>(n == 0 ? 2 : n)};
    } else if (k == "rssi") {
      s.rssi = d != 0;
    } else {
      throw UsageError("--set: unknown key '" + k + "' (known: freq, res, start, stop, mean, rssi)");
    }
  }
  if (scan_changed) {
    if (auto e = sensor::validateScanConfig(c); e != sensor::SetScanConfigError::kOk) {
      throw UsageError("--set: the LMS100 does not accept " + c.describe() + ": " + sensor::describe(e) +
                       " (it runs 25 Hz at 0.25 or 0.5 deg, 50 Hz at 0.5 deg, -45..225 deg)");
    }
    s.scan = c;
  }
  return s;
}

void printConfig(const sensor::ClientStatus& st) {
  if (st.ident) std::printf("device: %s, firmware %s\n", st.ident->name.c_str(), st.ident->version.c_str());
  std::printf("configuration: %s\n", st.config.describe().c_str());
  std::printf("mean filter: %s\n", st.mean_filter.enabled ? ("on, " + std::to_string(st.mean_filter.scans) + " scans").c_str() : "off");
}

}  // namespace

void installSignalHandlers() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

bool interrupted() { return g_interrupted; }

int runEmulate(const std::vector<std::string>& argv) {
  Args a(argv, {"host", "port", "world", "speed", "seed", "people", "recording", "topic"}, {"once"});
  if (a.help()) {
    std::printf(
        "usage: lidarmap-cli emulate [--host 127.0.0.1] [--port 2111] [--world NAME|MAP.yaml]\n"
        "                            [--speed X] [--seed N] [--people N]\n"
        "       lidarmap-cli emulate --recording FILE [--topic T] [--once] [--port 2111] [--speed X]\n"
        "Runs the built-in LMS100 emulator: a CoLa-A server on TCP that streams a simulated world\n"
        "with the datasheet noise. Built-in worlds: %s. --speed 0 streams as fast as possible.\n"
        "With --recording it serves a recording instead (raw telegrams byte for byte when it has\n"
        "them), in a loop unless --once. Stops on Ctrl-C.\n",
        joinWorlds().c_str());
    return 0;
  }
  sensor::EmulatorOptions o;
  o.host = a.get("host", "127.0.0.1");
  o.port = static_cast<uint16_t>(a.getInt("port", 2111, 0, 65535));
  o.world = a.get("world", "lab");
  o.speed = a.getDouble("speed", 1.0, 0.0, 1000.0);
  o.sim.seed = static_cast<uint64_t>(a.getInt("seed", 1, 0, 1L << 40));
  o.sim.people = static_cast<int>(a.getInt("people", 0, 0, 20));
  if (a.has("recording")) {
    io::OpenOptions oo;
    oo.scan_topic = a.get("topic");
    auto rec = io::openRecording(a.get("recording"), oo);
    if (!rec) {
      std::fprintf(stderr, "lidarmap-cli emulate: %s\n", rec.error().c_str());
      return 1;
    }
    o.recording = std::make_shared<io::Recording>(std::move(rec.value()));
    o.loop = !a.has("once");
    o.world = "room";  // unused while a recording plays
  }
  sensor::Lms100Emulator emu(o);
  if (auto s = emu.start(); !s) {
    std::fprintf(stderr, "lidarmap-cli emulate: %s\n", s.error().c_str());
    return 1;
  }
  installSignalHandlers();
  std::printf("LMS100 emulator listening on %s:%u (%s%s, speed %g)\n", emu.address().c_str(), emu.port(),
              o.recording ? "recording " : "world ", o.recording ? a.get("recording").c_str() : o.world.c_str(), o.speed);
  std::fflush(stdout);
  uint64_t last_connections = 0;
  while (!g_interrupted) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const auto st = emu.stats();
    if (st.connections != last_connections) {
      last_connections = st.connections;
      std::printf("client connected (%llu so far)\n", static_cast<unsigned long long>(st.connections));
      std::fflush(stdout);
    }
  }
  const auto st = emu.stats();
  std::printf("stopped: %llu scans sent, %llu commands\n", static_cast<unsigned long long>(st.scans_sent),
              static_cast<unsigned long long>(st.commands));
  emu.stop();
  return 0;
}

int runScan(const std::vector<std::string>& argv) {
  Args a(argv, {"host", "port", "count", "set", "timeout"}, {"save"});
  if (a.help() || !a.has("host")) {
    std::printf(
        "usage: lidarmap-cli scan --host H [--port 2111] [--count N] [--timeout S]\n"
        "                         [--set freq=25,res=0.25,start=-45,stop=225,mean=10,rssi=1] [--save]\n"
        "Connects to an LMS100, applies the settings given with --set (frequency in Hz, resolution and\n"
        "angles in degrees, device mean filter over N scans or 0 for off, RSSI output 0/1), saves them\n"
        "to the device's EEPROM with --save, then prints the configuration and, per scan, the scan\n"
        "counter, beam count and min/median/max of the valid ranges (m).\n");
    if (!a.help()) throw UsageError("--host is required");
    return 0;
  }
  sensor::ClientOptions o;
  o.host = a.get("host");
  o.port = static_cast<uint16_t>(a.getInt("port", 2111, 1, 65535));
  const long count = a.getInt("count", 10, 1, 100000000);
  const double timeout = a.getDouble("timeout", 40.0, 0.1, 3600.0);
  if (a.has("set")) o.settings = parseSettings(a.get("set"), sensor::DeviceScanConfig{});
  o.settings.save_to_eeprom = a.has("save");
  if (o.settings.save_to_eeprom && !a.has("set")) throw UsageError("--save needs --set");
  o.reconnect = true;

  // Connection problems are reported at once, not after the reconnect loop's first back-off.
  {
    sensor::TcpSocket probe;
    if (auto s = probe.connect(o.host, o.port, o.connect_timeout); !s) {
      std::fprintf(stderr, "lidarmap-cli scan: %s\n", s.error().c_str());
      return 1;
    }
  }
  sensor::Lms100Client client(o);
  installSignalHandlers();
  client.start();
  long printed = 0;
  bool header = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (printed < count && !g_interrupted) {
    auto st = client.status();
    if (st.state == sensor::ClientState::kError) {
      std::fprintf(stderr, "lidarmap-cli scan: %s\n", st.message.c_str());
      return 1;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      std::fprintf(stderr, "lidarmap-cli scan: only %ld of %ld scans within %g s (state %s%s%s)\n", printed,
                   count, timeout, sensor::toString(st.state), st.message.empty() ? "" : ": ", st.message.c_str());
      return 1;
    }
    auto s = client.nextScan(std::chrono::milliseconds(200));
    if (!s) continue;
    if (!header) {
      printConfig(client.status());
      std::printf("%8s %6s %7s %8s %7s %7s\n", "counter", "beams", "valid", "min_m", "median_m", "max_m");
      header = true;
    }
    std::vector<float> v;
    for (std::size_t i = 0; i < s->scan.size(); ++i)
      if (s->scan.valid(i)) v.push_back(s->scan.ranges[i]);
    std::sort(v.begin(), v.end());
    const float mn = v.empty() ? 0 : v.front(), mx = v.empty() ? 0 : v.back(),
                md = v.empty() ? 0 : v[v.size() / 2];
    std::printf("%8u %6zu %7zu %8.3f %7.3f %7.3f\n", s->scan.scan_counter, s->scan.size(), v.size(), mn, md, mx);
    std::fflush(stdout);
    ++printed;
  }
  const auto st = client.status();
  client.stop();
  std::printf("scans=%llu dropped=%llu rejected=%llu reconnects=%llu rate_hz=%.1f\n",
              static_cast<unsigned long long>(st.scans), static_cast<unsigned long long>(st.dropped),
              static_cast<unsigned long long>(st.rejected), static_cast<unsigned long long>(st.reconnects),
              st.scan_rate_hz);
  return 0;
}

int runConfig(const std::vector<std::string>& argv) {
  Args a(argv, {"host", "port"}, {});
  if (a.help() || !a.has("host")) {
    std::printf("usage: lidarmap-cli config --host H [--port 2111]\n"
                "Prints the scanner's identity, status (STlms) and configuration.\n");
    if (!a.help()) throw UsageError("--host is required");
    return 0;
  }
  sensor::ClientOptions o;
  o.host = a.get("host");
  o.port = static_cast<uint16_t>(a.getInt("port", 2111, 1, 65535));
  sensor::Lms100Client c(o);
  if (auto s = c.connect(); !s) {
    std::fprintf(stderr, "lidarmap-cli config: %s\n", s.error().c_str());
    return 1;
  }
  int failures = 0;
  auto report = [&](const char* what, const std::string& err) {
    std::fprintf(stderr, "lidarmap-cli config: %s: %s\n", what, err.c_str());
    ++failures;
  };
  if (auto id = c.deviceIdent()) {
    std::printf("device:        %s\nfirmware:      %s\n", id->name.c_str(), id->version.c_str());
  } else {
    report("identity", id.error());
  }
  if (auto st = c.readStatus()) {
    std::printf("state:         %d (%s)%s\n", static_cast<int>(st->state), sensor::describe(st->state).c_str(),
                st->temperature_out_of_range ? ", TEMPERATURE OUT OF RANGE" : "");
    std::printf("device clock:  %s %s\n", st->date.c_str(), st->time.c_str());
  } else {
    report("status", st.error());
  }
  if (auto cfg = c.readScanConfig()) {
    std::printf("scan:          %s\n", cfg->describe().c_str());
  } else {
    report("scan configuration", cfg.error());
  }
  if (auto r = c.readOutputRange()) {
    std::printf("output range:  %g..%g deg at %g deg\n", r->start_angle / 10000.0, r->stop_angle / 10000.0,
                r->resolution / 10000.0);
  } else {
    report("output range", r.error());
  }
  if (auto m = c.readMeanFilter()) {
    std::printf("mean filter:   %s\n", m->enabled ? ("on, " + std::to_string(m->scans) + " scans").c_str() : "off");
  } else {
    report("mean filter", m.error());
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace lidarmap::cli
