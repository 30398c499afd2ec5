#include "sensor/lms100_emulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <thread>

#include "sensor/cola_commands.h"
#include "sensor/cola_framer.h"
#include "sensor/cola_tokenizer.h"
#include "sensor/scan_data_telegram.h"
#include "sensor/tcp_socket.h"

namespace lidarmap::sensor {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// The part of the device state a connection can change.
struct DeviceModel {
  DeviceScanConfig config;
  MeanFilterConfig mean_filter;
  ScanDataContent content;
  OutputRange output_range;
  bool measuring = true;  // the LMS100 measures after power-up
};

OutputRange fullRange(const DeviceScanConfig& c) {
  return OutputRange{c.resolution, c.start_angle, c.stop_angle};
}

// The offset of the token `skip` tokens after the one starting at `pos` (tokens are separated by
// single spaces, as the device sends them); npos past the end.
std::size_t tokenAfter(const std::string& s, std::size_t pos, int skip) {
  for (int i = 0; i < skip && pos != std::string::npos; ++i) {
    pos = s.find(' ', pos);
    if (pos != std::string::npos) ++pos;
  }
  return pos;
}

// Replaces the token starting at `pos` with `text`.
void replaceToken(std::string& s, std::size_t pos, const std::string& text) {
  const std::size_t end = s.find(' ', pos);
  s.replace(pos, (end == std::string::npos ? s.size() : end) - pos, text);
}

}  // namespace

std::string malformScanTelegram(const std::string& payload, MalformedScan kind) {
  auto decoded = cola::decodeScanData(payload);
  if (!decoded || !decoded->distance() || decoded->distance()->values.size() < 2) return payload;
  cola::ScanDataTelegram t = std::move(decoded.value());
  auto dist = std::find_if(t.channels16.begin(), t.channels16.end(),
                           [](const cola::Channel& c) { return c.content.rfind("DIST", 0) == 0; });
  auto rssi = std::find_if(t.channels16.begin(), t.channels16.end(),
                           [](const cola::Channel& c) { return c.content.rfind("RSSI", 0) == 0; });
  const bool has_rssi = rssi != t.channels16.end();
  switch (kind) {
    case MalformedScan::kFieldCount: {
      // The value left over is read as the next block's first field: RSSI1's content name, or the
      // number of 8-bit channels (0..5), so it is made larger than 5 (mm: a close return).
      dist->values.back() = std::max<uint32_t>(dist->values.back(), 0x100);
      std::string s = cola::encodeScanData(t);
      const std::size_t at = s.find(" " + dist->content + " ") + 1;
      // DIST1, scale factor, scale offset, start angle, step, then the number of values.
      replaceToken(s, tokenAfter(s, at, 5), cola::hex(dist->values.size() - 1));
      return s;
    }
    case MalformedScan::kNonHexToken: {
      std::string s = cola::encodeScanData(t);
      const std::size_t at = s.find(" " + dist->content + " ") + 1;
      replaceToken(s, tokenAfter(s, at, 6 + static_cast<int>(dist->values.size() / 2)), "Z7");
      return s;
    }
    case MalformedScan::kRssiCount:
      if (has_rssi) {
        rssi->values.pop_back();
      } else {
        cola::Channel r = *dist;
        r.content = "RSSI1";
        r.values.assign(dist->values.size() - 1, 0);
        t.channels16.push_back(std::move(r));
      }
      return cola::encodeScanData(t);
    case MalformedScan::kStepMismatch:
      for (auto& c : t.channels16) c.angular_step *= 2;
      return cola::encodeScanData(t);
    case MalformedScan::kBeamCount:
      for (auto& c : t.channels16) c.values.pop_back();
      return cola::encodeScanData(t);
  }
  return payload;
}

struct Lms100Emulator::Impl {
  Lms100Emulator* owner;
  TcpListener listener;
  std::thread thread;
  std::atomic<bool> stop{false};
  mutable std::mutex mutex;  // guards stats, faults, device
  EmulatorStats stats;
  EmulatorFaults faults;
  DeviceModel device;
  std::mt19937_64 rng;

  // Timing: the device clock (µs since power-up) advances by the scan period per measured scan.
  uint64_t measured_scans = 0;   // scans measured since power-up (drives the robot path)
  uint32_t telegram_counter = 0;
  uint32_t scan_counter = 0;
  double device_time_s = 12.5;   // device powered up 12.5 s before the emulator started
  // Mean filter accumulation.
  std::vector<double> sum;
  std::vector<uint32_t> count;
  std::vector<double> rssi_sum;
  uint32_t accumulated = 0;

  std::size_t rec_index = 0;  // next recording scan to send
  uint64_t streamed = 0;      // scan telegrams streamed (sSN), for malformed_scan_every
  uint64_t spoiled = 0;       // of those, malformed on purpose (picks the next MalformedScan)

  void run();
  std::optional<std::string> recordedTelegram();
  // Seconds from the telegram just sent to the next one.
  double periodAfter(const DeviceModel& dev) const;
  void serve(TcpSocket& sock);
  std::string handle(const std::string& req, bool& logged_in, bool& streaming);
  // Measures one scan; returns a telegram payload when one is due for output (mean filter).
  // The caller passes a copy of (or, holding the mutex, a reference to) the device model.
  std::optional<std::string> measure(const DeviceModel& dev);
  void sendTelegram(TcpSocket& sock, const std::string& payload, bool split);
};

namespace {
// The device configuration a recorded scan implies (device angles = robot angles + 90 deg).
DeviceScanConfig configOf(const LaserScan& s) {
  DeviceScanConfig c;
  const double res_deg = s.angle_increment * 180.0 / M_PI;
  c.resolution = static_cast<uint32_t>(std::lround(res_deg * 10000.0));
  c.start_angle = static_cast<int32_t>(std::lround((s.angle_min * 180.0 / M_PI + 90.0) * 10000.0));
  c.stop_angle = static_cast<int32_t>(c.start_angle + static_cast<int64_t>(c.resolution) * (static_cast<int64_t>(s.size()) - 1));
  c.frequency = s.scan_time > 0 ? static_cast<uint32_t>(std::lround(100.0 / s.scan_time)) : 5000;
  return c;
}
}  // namespace

Lms100Emulator::Lms100Emulator(EmulatorOptions options) : options_(std::move(options)) {
  if (options_.recording && !options_.recording->scans.empty()) {
    options_.config = configOf(options_.recording->scans.front().scan);
  }
  sim::World world = sim::World::fromSpec(options_.world);
  sim::RobotPath path = sim::RobotPath::forWorld(world);
  scanner_ = std::make_unique<sim::SimulatedScanner>(std::move(world), std::move(path), options_.sim);
}

Lms100Emulator::~Lms100Emulator() { stop(); }

Status Lms100Emulator::start() {
  if (impl_) return Status::failure("emulator already running");
  auto impl = std::make_unique<Impl>();
  impl->owner = this;
  impl->faults = options_.faults;
  impl->device.config = options_.config;
  impl->device.output_range = fullRange(options_.config);
  impl->rng.seed(options_.sim.seed * 7919 + 17);
  impl->stats.config = options_.config;
  if (auto s = impl->listener.listen(options_.host, options_.port); !s) return s;
  port_ = impl->listener.port();
  address_ = impl->listener.address();
  impl_ = std::move(impl);
  impl_->thread = std::thread([this] { impl_->run(); });
  return Status::success();
}

void Lms100Emulator::stop() {
  if (!impl_) return;
  impl_->stop = true;
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->listener.close();
  impl_.reset();
}

EmulatorStats Lms100Emulator::stats() const {
  if (!impl_) return {};
  std::lock_guard<std::mutex> lock(impl_->mutex);
  EmulatorStats s = impl_->stats;
  s.config = impl_->device.config;
  s.mean_filter = impl_->device.mean_filter;
  s.rssi = impl_->device.content.remission;
  return s;
}

void Lms100Emulator::setFaults(const EmulatorFaults& f) {
  options_.faults = f;
  if (!impl_) return;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->faults = f;
}

void Lms100Emulator::Impl::run() {
  while (!stop) {
    auto acc = listener.accept(milliseconds(50));
    if (!acc || !acc->isOpen()) continue;
    TcpSocket sock = std::move(acc.value());
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++stats.connections;
    }
    serve(sock);
  }
}

void Lms100Emulator::Impl::sendTelegram(TcpSocket& sock, const std::string& payload, bool split) {
  const std::string framed = cola::frame(payload);
  if (!split) {
    (void)sock.sendAll(framed);
    return;
  }
  std::size_t pos = 0;
  while (pos < framed.size()) {
    const std::size_t n = std::min<std::size_t>(framed.size() - pos, 1 + rng() % 700);
    if (!sock.sendAll(framed.data() + pos, n)) return;
    pos += n;
    std::this_thread::sleep_for(std::chrono::microseconds(150));
  }
}

void Lms100Emulator::Impl::serve(TcpSocket& sock) {
  cola::Framer framer;
  bool logged_in = false;
  bool streaming = false;
  uint64_t sent_on_link = 0;
  bool stalled = false;
  Clock::time_point stall_until{};
  const double speed = owner->options_.speed;
  Clock::time_point next_due = Clock::now();
  char buf[8192];
  while (!stop) {
    // A new client replaces this one (the device's CoLa port serves one host in practice).
    if (auto acc = listener.accept(milliseconds(0)); acc && acc->isOpen()) {
      sock = std::move(acc.value());
      framer.reset();
      logged_in = streaming = false;
      sent_on_link = 0;
      std::lock_guard<std::mutex> lock(mutex);
      ++stats.connections;
    }
    // Commands.
    const auto now = Clock::now();
    milliseconds wait(20);
    if (streaming) {
      if (speed <= 0) {
        wait = milliseconds(0);
      } else if (next_due > now) {
        wait = std::min(wait, std::chrono::duration_cast<milliseconds>(next_due - now));
      } else {
        wait = milliseconds(0);
      }
    }
    auto n = sock.receive(buf, sizeof buf, wait);
    if (!n) break;  // client went away
    if (*n > 0) framer.feed(buf, *n);
    while (auto f = framer.next()) {
      const std::string reply = handle(*f, logged_in, streaming);
      if (!reply.empty()) {
        sendTelegram(sock, reply, false);
        if (reply.rfind("sEA LMDscandata 1", 0) == 0) next_due = Clock::now();
      }
    }
    if (!streaming) continue;
    // Scans, on the device's schedule.
    const auto t = Clock::now();
    if (speed > 0 && t < next_due) continue;
    EmulatorFaults fl;
    DeviceModel dev;
    {
      std::lock_guard<std::mutex> lock(mutex);
      fl = faults;
      dev = device;
    }
    const bool measuring = dev.measuring;
    auto advance = [&] {
      const double period = periodAfter(dev);
      next_due += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period / (speed > 0 ? speed : 1)));
      if (speed > 0 && next_due < t - milliseconds(200)) next_due = t;  // fell far behind: resync
    };
    if (stalled) {
      advance();
      if (t < stall_until) continue;
      stalled = false;
    }
    if (!measuring) {
      advance();
      continue;
    }
    std::optional<std::string> telegram = measure(dev);
    advance();
    if (!telegram) continue;
    if (fl.stall_after_scans >= 0 && sent_on_link >= static_cast<uint64_t>(fl.stall_after_scans)) {
      stalled = true;
      stall_until = t + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(fl.stall_seconds));
      std::lock_guard<std::mutex> lock(mutex);
      faults.stall_after_scans = -1;  // once
      continue;
    }
    if (fl.garbage_every > 0 && (telegram_counter % fl.garbage_every) == 0) {
      std::string junk(5 + rng() % 40, ' ');
      for (char& c : junk) {
        c = static_cast<char>(rng() % 256);
        if (c == cola::kStx) c = 'x';
      }
      (void)sock.sendAll(junk);
    }
    ++streamed;
    const bool spoil = fl.malformed_scan_every > 0 && streamed % fl.malformed_scan_every == 0;
    if (spoil) {
      const auto kind = static_cast<MalformedScan>(spoiled++ % kMalformedScanKinds);
      *telegram = malformScanTelegram(*telegram, kind);
    }
    sendTelegram(sock, *telegram, fl.split_frames);
    ++sent_on_link;
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++stats.scans_sent;
      if (spoil) ++stats.malformed_sent;
    }
    if (fl.drop_link_after_scans >= 0 && sent_on_link >= static_cast<uint64_t>(fl.drop_link_after_scans)) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        faults.drop_link_after_scans = -1;  // once
      }
      sock.close();
      break;
    }
  }
  std::lock_guard<std::mutex> lock(mutex);
  stats.streaming = false;
  stats.logged_in = false;
}

double Lms100Emulator::Impl::periodAfter(const DeviceModel& dev) const {
  const auto& rec = owner->options_.recording;
  if (!rec || rec->scans.size() < 2) return 100.0 / dev.config.frequency;
  const std::size_t i = rec_index;  // the next scan to send
  if (i == 0 || i >= rec->scans.size()) return 100.0 / dev.config.frequency;  // wrap: one period
  const double dt = rec->scans[i].scan.stamp - rec->scans[i - 1].scan.stamp;
  return dt > 0 && dt < 10.0 ? dt : 100.0 / dev.config.frequency;
}

std::optional<std::string> Lms100Emulator::Impl::recordedTelegram() {
  const auto& rec = *owner->options_.recording;
  if (rec_index >= rec.scans.size()) {
    if (!owner->options_.loop || rec.scans.empty()) return std::nullopt;
    rec_index = 0;
  }
  const io::RecordedScan& r = rec.scans[rec_index++];
  ++scan_counter;
  ++telegram_counter;
  if (!r.raw_telegram.empty()) return r.raw_telegram;  // byte for byte
  const double since = r.scan.stamp - rec.scans.front().scan.stamp + 12.5;
  const auto t = cola::telegramFromScan(r.scan, owner->options_.serial_number, telegram_counter, scan_counter,
                                        static_cast<uint32_t>(static_cast<uint64_t>(since * 1e6) & 0xFFFFFFFFu));
  return cola::encodeScanData(t);
}

std::optional<std::string> Lms100Emulator::Impl::measure(const DeviceModel& dev) {
  if (owner->options_.recording) return recordedTelegram();
  const DeviceScanConfig& c = dev.config;
  const double period = 100.0 / c.frequency;
  sim::BeamGeometry g;
  g.angle_min = (c.start_angle / 10000.0 - 90.0) * M_PI / 180.0;
  g.angle_increment = c.resolution / 10000.0 * M_PI / 180.0;
  g.count = c.beamCount();
  g.scan_period = period;
  // The robot path is driven by the measured-scan count at the current period.
  const uint64_t index = static_cast<uint64_t>(std::llround(device_time_s / period));
  sim::SimulatedScan s = owner->scanner_->scan(index, g);
  const double scan_start_s = device_time_s;
  device_time_s += period;
  ++measured_scans;
  ++scan_counter;

  const std::size_t nb = s.scan.ranges.size();
  if (sum.size() != nb) {
    sum.assign(nb, 0.0);
    count.assign(nb, 0);
    rssi_sum.assign(nb, 0.0);
    accumulated = 0;
  }
  for (std::size_t i = 0; i < nb; ++i) {
    const float r = s.scan.ranges[i];
    if (r > 0.0f) {
      sum[i] += r * 1000.0;
      ++count[i];
      rssi_sum[i] += s.scan.intensities.empty() ? 0.0 : s.scan.intensities[i];
    }
  }
  ++accumulated;
  const uint32_t n_avg = dev.mean_filter.enabled ? dev.mean_filter.scans : 1;
  if (accumulated < n_avg) return std::nullopt;

  // The output sector (LMPoutputRange) selects beams of the scan.
  const int64_t first = std::max<int64_t>(0, (static_cast<int64_t>(dev.output_range.start_angle) - c.start_angle + c.resolution / 2) / c.resolution);
  const int64_t last = std::min<int64_t>(static_cast<int64_t>(nb) - 1, (static_cast<int64_t>(dev.output_range.stop_angle) - c.start_angle + c.resolution / 2) / c.resolution);

  cola::ScanDataTelegram t;
  t.serial_number = owner->options_.serial_number;
  t.telegram_counter = (++telegram_counter) & 0xFFFF;
  t.scan_counter = scan_counter & 0xFFFF;
  // Stamped with the time of the last averaged scan's first beam, as the device does.
  t.time_since_startup_us = static_cast<uint32_t>(static_cast<uint64_t>(scan_start_s * 1e6) & 0xFFFFFFFFu);
  t.time_of_transmission_us = static_cast<uint32_t>(static_cast<uint64_t>((scan_start_s + period * 0.8) * 1e6) & 0xFFFFFFFFu);
  t.output_status[0] = 7;
  t.scan_frequency = c.frequency;
  t.measurement_frequency = 360;
  cola::Channel dist;
  dist.content = "DIST1";
  dist.start_angle = static_cast<int32_t>(c.start_angle + first * static_cast<int64_t>(c.resolution));
  dist.angular_step = c.resolution;
  cola::Channel rssi = dist;
  rssi.content = "RSSI1";
  for (int64_t i = first; i <= last; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const uint32_t mm = count[k] ? static_cast<uint32_t>(std::lround(sum[k] / count[k])) : 0;
    dist.values.push_back(std::min<uint32_t>(mm, 0xFFFF));
    const uint32_t rv = count[k] ? static_cast<uint32_t>(std::lround(rssi_sum[k] / count[k])) : 0;
    rssi.values.push_back(std::min<uint32_t>(rv, 0xFFFF));
  }
  t.channels16.push_back(std::move(dist));
  if (dev.content.remission) t.channels16.push_back(std::move(rssi));
  t.device_name = std::string("not defined");
  std::fill(sum.begin(), sum.end(), 0.0);
  std::fill(count.begin(), count.end(), 0);
  std::fill(rssi_sum.begin(), rssi_sum.end(), 0.0);
  accumulated = 0;
  return cola::encodeScanData(t);
}

std::string Lms100Emulator::Impl::handle(const std::string& req, bool& logged_in, bool& streaming) {
  auto head = cola::commandHead(req);
  std::lock_guard<std::mutex> lock(mutex);
  ++stats.commands;
  if (!head) return cola::reply::error(0xC);
  const std::string& type = head->type;
  const std::string& name = head->name;
  const auto& opts = owner->options_;

  if (type == "sMN" && name == "SetAccessMode") {
    // Level 3 with the client password, or level 4 with the service password.
    const bool ok = !faults.reject_login &&
                    (req == cola::encodeSetAccessMode(3, cola::kPasswordAuthorisedClient) ||
                     req == cola::encodeSetAccessMode(4, cola::kPasswordService));
    logged_in = ok;
    stats.logged_in = ok;
    return cola::reply::setAccessMode(ok);
  }
  if (type == "sRN") {
    if (name == "LMPscancfg") return cola::reply::scanConfig(device.config);
    if (name == "LMPoutputRange") return cola::reply::outputRange(device.output_range);
    if (name == "LFPmeanfilter") return cola::reply::meanFilter(device.mean_filter);
    if (name == "DeviceIdent") return cola::reply::deviceIdent({opts.device_name, opts.firmware});
    if (name == "STlms") {
      DeviceStatus s;
      s.state = device.measuring ? DeviceState::kMeasurement : DeviceState::kIdle;
      s.time = "00:00:00";
      s.date = "01.01.06";
      return cola::reply::status(s);
    }
    if (name == "LMDscandata") {
      // A poll for one scan: measure now and answer sRA.
      auto t = measure(device);
      if (!t) return cola::reply::error(4);  // the mean filter has not filled yet
      t->replace(0, 3, "sRA");
      return *t;
    }
    ++stats.unknown_commands;
    return cola::reply::error(3);  // VARIABLE_UNKNOWNINDEX
  }
  if (type == "sEN" && name == "LMDscandata") {
    cola::Tokenizer tk(req);
    (void)tk.token("");
    (void)tk.token("");
    auto on = tk.integer("on", 0, 1);
    if (!on) return cola::reply::error(5);
    streaming = *on == 1;
    stats.streaming = streaming;
    return cola::reply::subscription(streaming);
  }
  if (type == "sMN") {
    if (name == "mLMPsetscancfg") {
      if (!logged_in) return cola::reply::error(1);  // METHODIN_ACCESSDENIED
      cola::Tokenizer tk(req);
      (void)tk.token("");
      (void)tk.token("");
      DeviceScanConfig c;
      auto f = tk.u32("frequency");
      auto sec = tk.integer("sectors", 0, 0xFF);
      auto r = tk.u32("resolution");
      auto a = tk.i32("start");
      auto b = tk.i32("stop");
      if (!f || !sec || !r || !a || !b || !tk.atEnd()) return cola::reply::error(5);
      c.frequency = *f;
      c.resolution = *r;
      c.start_angle = *a;
      c.stop_angle = *b;
      SetScanConfigError e = validateScanConfig(c);
      if (opts.recording && c != device.config) e = SetScanConfigError::kOther;  // a recording is fixed
      if (*sec != 1 && e == SetScanConfigError::kOk) e = SetScanConfigError::kInvalidScanArea;
      if (e == SetScanConfigError::kOk) {
        device.config = c;
        device.output_range = fullRange(c);
        stats.config = c;
      }
      return cola::reply::setScanConfig(e, device.config);
    }
    if (name == "mEEwriteall") {
      if (!logged_in) return cola::reply::error(1);
      ++stats.eeprom_writes;
      return cola::reply::method(name, 1);
    }
    if (name == "Run") {
      logged_in = false;  // Run ends the configuration session
      stats.logged_in = false;
      return cola::reply::method(name, 1);
    }
    if (name == "LMCstartmeas") {
      device.measuring = true;
      return cola::reply::method(name, 0);
    }
    if (name == "LMCstopmeas") {
      device.measuring = false;
      return cola::reply::method(name, 0);
    }
    ++stats.unknown_commands;
    return cola::reply::error(2);  // METHODIN_UNKNOWNINDEX
  }
  if (type == "sWN") {
    if (name != "LMDscandatacfg" && name != "LMPoutputRange" && name != "LFPmeanfilter") {
      ++stats.unknown_commands;
      return cola::reply::error(3);
    }
    if (!logged_in) return cola::reply::error(0xA);  // VARIABLE_WRITE_ACCESSDENIED
    if (name == "LMDscandatacfg") {
      auto c = cola::decodeScanDataContentRequest(req);
      if (!c) return cola::reply::error(5);
      device.content = *c;
    } else if (name == "LMPoutputRange") {
      auto r = cola::decodeWriteOutputRangeRequest(req);
      if (!r) return cola::reply::error(5);
      if (r->resolution != device.config.resolution || r->start_angle < device.config.start_angle ||
          r->stop_angle > device.config.stop_angle || r->start_angle >= r->stop_angle) {
        return cola::reply::error(5);
      }
      device.output_range = *r;
    } else {
      auto m = cola::decodeMeanFilterRequest(req);
      if (!m) return cola::reply::error(5);
      device.mean_filter = *m;
      accumulated = 0;
      sum.clear();
    }
    return cola::reply::writeAck(name);
  }
  ++stats.unknown_commands;
  return cola::reply::error(0xC);  // UNKNOWN_COLA_COMMAND
}

}  // namespace lidarmap::sensor
