#include "sensor/lms100_client.h"

#include <algorithm>
#include <cmath>

#include "sensor/cola_commands.h"

namespace lidarmap::sensor {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

double epochSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

bool isScanFrame(std::string_view p) {
  return (p.rfind("sSN LMDscandata ", 0) == 0 || p.rfind("sRA LMDscandata ", 0) == 0);
}

}  // namespace

const char* toString(ClientState s) {
  switch (s) {
    case ClientState::kDisconnected: return "disconnected";
    case ClientState::kConnecting: return "connecting";
    case ClientState::kConfiguring: return "configuring";
    case ClientState::kStreaming: return "streaming";
    case ClientState::kReconnecting: return "reconnecting";
    case ClientState::kError: return "error";
  }
  return "?";
}

Lms100Client::Lms100Client(ClientOptions options) : options_(std::move(options)) {}

Lms100Client::~Lms100Client() { stop(); }

// ---------------------------------------------------------------- command API

Status Lms100Client::connect() {
  framer_.reset();
  return socket_.connect(options_.host, options_.port, options_.connect_timeout);
}

void Lms100Client::disconnect() { socket_.close(); }

bool Lms100Client::connected() const { return socket_.isOpen(); }

Result<std::string> Lms100Client::readFrame(Clock::time_point deadline) {
  char buf[16384];
  for (;;) {
    if (auto f = framer_.next()) return std::move(*f);
    const auto now = Clock::now();
    if (now >= deadline) return Result<std::string>::failure("timeout");
    const auto left = std::chrono::duration_cast<milliseconds>(deadline - now) + milliseconds(1);
    auto n = socket_.receive(buf, sizeof buf, std::min(left, milliseconds(100)));
    if (!n) {
      socket_.close();
      return Result<std::string>::failure(n.error());
    }
    framer_.feed(buf, *n);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      status_.garbage_bytes = framer_.garbageBytes();
    }
  }
}

Result<std::string> Lms100Client::request(const std::string& payload, std::string_view expect_name) {
  if (!socket_.isOpen()) return Result<std::string>::failure("not connected to the scanner");
  if (auto s = socket_.sendAll(cola::frame(payload)); !s) {
    socket_.close();
    return Result<std::string>::failure("sending '" + payload.substr(0, 24) + "': " + s.error());
  }
  const auto deadline = Clock::now() + options_.reply_timeout;
  const std::string what = payload.substr(0, payload.find(' ', 4));
  for (;;) {
    auto f = readFrame(deadline);
    if (!f) {
      if (f.error() == "timeout") {
        return Result<std::string>::failure("no reply to '" + payload.substr(0, 40) + "' within " +
                                            std::to_string(options_.reply_timeout.count()) + " ms");
      }
      return Result<std::string>::failure("waiting for the reply to '" + payload.substr(0, 40) +
                                          "': " + f.error());
    }
    if (isScanFrame(*f)) {
      if (streaming_) handleScanFrame(std::move(f.value()), epochSeconds());
      continue;
    }
    auto head = cola::commandHead(*f);
    if (!head) continue;  // unreadable frame: counted by nobody but harmless
    if (head->type == "sFA") return Result<std::string>::failure(cola::sopasError(*f));
    if (head->name == expect_name) return std::move(f.value());
    if (streaming_) handleFrame(std::move(f.value()));
  }
}

Status Lms100Client::login() {
  auto r = request(cola::encodeSetAccessMode(options_.access_level, options_.password), "SetAccessMode");
  if (!r) return Status::failure("login: " + r.error());
  auto ok = cola::decodeSetAccessModeReply(*r);
  if (!ok) return Status::failure("login: " + ok.error());
  if (!*ok) return Status::failure("login refused by the scanner (wrong access level or password)");
  return Status::success();
}

Result<DeviceIdent> Lms100Client::deviceIdent() {
  auto r = request(cola::encodeDeviceIdent(), "DeviceIdent");
  if (!r) return Result<DeviceIdent>::failure(r.error());
  return cola::decodeDeviceIdentReply(*r);
}

Result<DeviceStatus> Lms100Client::readStatus() {
  auto r = request(cola::encodeReadStatus(), "STlms");
  if (!r) return Result<DeviceStatus>::failure(r.error());
  return cola::decodeStatusReply(*r);
}

Result<DeviceScanConfig> Lms100Client::readScanConfig() {
  auto r = request(cola::encodeReadScanConfig(), "LMPscancfg");
  if (!r) return Result<DeviceScanConfig>::failure(r.error());
  return cola::decodeScanConfigReply(*r);
}

Result<OutputRange> Lms100Client::readOutputRange() {
  auto r = request(cola::encodeReadOutputRange(), "LMPoutputRange");
  if (!r) return Result<OutputRange>::failure(r.error());
  return cola::decodeOutputRangeReply(*r);
}

Result<MeanFilterConfig> Lms100Client::readMeanFilter() {
  auto r = request(cola::encodeReadMeanFilter(), "LFPmeanfilter");
  if (!r) return Result<MeanFilterConfig>::failure(r.error());
  return cola::decodeMeanFilterReply(*r);
}

Result<DeviceScanConfig> Lms100Client::setScanConfig(const DeviceScanConfig& c) {
  auto r = request(cola::encodeSetScanConfig(c), "mLMPsetscancfg");
  if (!r) return Result<DeviceScanConfig>::failure("set scan configuration: " + r.error());
  auto d = cola::decodeSetScanConfigReply(*r);
  if (!d) return Result<DeviceScanConfig>::failure("set scan configuration: " + d.error());
  if (d->error != SetScanConfigError::kOk) {
    return Result<DeviceScanConfig>::failure(
        "the scanner rejected " + c.describe() + ": " + describe(d->error) + " (error " +
        std::to_string(static_cast<int>(d->error)) + ")");
  }
  return d->config;
}

namespace {
Status writeVariable(Lms100Client& c, const std::string& payload, const char* var) {
  auto r = c.request(payload, var);
  if (!r) return Status::failure(std::string(var) + ": " + r.error());
  return cola::decodeWriteReply(*r, var);
}

Status method(Lms100Client& c, const std::string& payload, const char* name, uint32_t ok_code) {
  auto r = c.request(payload, name);
  if (!r) return Status::failure(std::string(name) + ": " + r.error());
  auto v = cola::decodeMethodReply(*r, name);
  if (!v) return Status::failure(v.error());
  if (*v != ok_code) return Status::failure(std::string(name) + " failed (result " + std::to_string(*v) + ")");
  return Status::success();
}
}  // namespace

Status Lms100Client::setMeanFilter(const MeanFilterConfig& m) {
  if (m.enabled && (m.scans < 2 || m.scans > 100)) {
    return Status::failure("mean filter: the LMS100 averages 2 to 100 scans, not " + std::to_string(m.scans));
  }
  return writeVariable(*this, cola::encodeMeanFilter(m), "LFPmeanfilter");
}

Status Lms100Client::setScanDataContent(const ScanDataContent& c) {
  return writeVariable(*this, cola::encodeScanDataContent(c), "LMDscandatacfg");
}

Status Lms100Client::setOutputRange(const OutputRange& r) {
  return writeVariable(*this, cola::encodeWriteOutputRange(r), "LMPoutputRange");
}

Status Lms100Client::saveToEeprom() { return method(*this, cola::encodeWriteAll(), "mEEwriteall", 1); }
Status Lms100Client::run() { return method(*this, cola::encodeRun(), "Run", 1); }
Status Lms100Client::startMeasurement() {
  return method(*this, cola::encodeStartMeasurement(), "LMCstartmeas", 0);
}
Status Lms100Client::stopMeasurement() {
  return method(*this, cola::encodeStopMeasurement(), "LMCstopmeas", 0);
}

Status Lms100Client::subscribeScans(bool on) {
  auto r = request(cola::encodeScanDataSubscription(on), "LMDscandata");
  if (!r) return Status::failure("scan subscription: " + r.error());
  auto v = cola::decodeScanDataSubscriptionReply(*r);
  if (!v) return Status::failure(v.error());
  if (*v != on) return Status::failure("the scanner did not " + std::string(on ? "start" : "stop") + " streaming");
  return Status::success();
}

Status Lms100Client::configure(const DeviceSettings& s) {
  const bool writes = s.scan || s.mean_filter || s.rssi || s.output_range || s.save_to_eeprom;
  if (writes) {
    if (auto st = login(); !st) return st;
    if (s.scan) {
      if (auto r = setScanConfig(*s.scan); !r) return Status::failure(r.error());
    }
    if (s.mean_filter) {
      if (auto st = setMeanFilter(*s.mean_filter); !st) return st;
    }
    if (s.rssi) {
      ScanDataContent c;
      c.remission = *s.rssi;
      if (auto st = setScanDataContent(c); !st) return st;
    }
    if (s.output_range) {
      if (auto st = setOutputRange(*s.output_range); !st) return st;
    }
    if (s.save_to_eeprom) {
      if (auto st = saveToEeprom(); !st) return st;
    }
    if (auto st = run(); !st) return st;
  }
  if (auto st = startMeasurement(); !st) return st;
  auto cfg = readScanConfig();
  if (!cfg) return Status::failure(cfg.error());
  auto range = readOutputRange();
  if (range) {
    expected_range_ = *range;
  } else {
    expected_range_ = OutputRange{cfg->resolution, cfg->start_angle, cfg->stop_angle};
  }
  auto mean = readMeanFilter();  // not every firmware answers; the setting is then unknown
  std::lock_guard<std::mutex> lock(mutex_);
  status_.config = *cfg;
  if (mean) status_.mean_filter = *mean;
  if (s.rssi) status_.rssi = *s.rssi;  // the scans that follow confirm it
  return Status::success();
}

Result<ReceivedScan> Lms100Client::readScan(milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    auto f = readFrame(deadline);
    if (!f) return Result<ReceivedScan>::failure(f.error() == "timeout" ? "no scan within " + std::to_string(timeout.count()) + " ms" : f.error());
    if (!isScanFrame(*f)) continue;
    auto t = cola::decodeScanData(*f);
    if (!t) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++status_.rejected;
      status_.message = "rejected scan: " + t.error();
      continue;
    }
    const OutputRange* exp = expected_range_ ? &*expected_range_ : nullptr;
    if (auto why = cola::validate(*t, exp); !why.empty()) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++status_.rejected;
      status_.message = "rejected scan: " + why;
      continue;
    }
    ReceivedScan rs;
    rs.host_receive = epochSeconds();
    rs.scan = cola::toLaserScan(*t);
    rs.scan.stamp = mapDeviceTime(t->time_since_startup_us, rs.host_receive);
    rs.raw = std::move(f.value());
    std::lock_guard<std::mutex> lock(mutex_);
    ++status_.scans;
    return rs;
  }
}

// ---------------------------------------------------------------- streaming

void Lms100Client::setStateCallback(std::function<void(const ClientStatus&)> cb) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_cb_ = std::move(cb);
}

ClientStatus Lms100Client::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

void Lms100Client::setState(ClientState s, const std::string& message) {
  std::function<void(const ClientStatus&)> cb;
  ClientStatus copy;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool changed = status_.state != s || status_.message != message;
    status_.state = s;
    status_.message = message;
    if (!changed) return;
    cb = state_cb_;
    copy = status_;
  }
  if (cb) cb(copy);
}

void Lms100Client::start() {
  if (running_) return;
  stop_requested_ = false;
  running_ = true;
  thread_ = std::thread([this] { streamLoop(); });
}

void Lms100Client::stop() {
  stop_requested_ = true;
  stop_cv_.notify_all();
  queue_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  running_ = false;
}

std::optional<ReceivedScan> Lms100Client::nextScan(milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!queue_cv_.wait_for(lock, timeout, [this] { return !queue_.empty() || stop_requested_; })) {
    return std::nullopt;
  }
  if (queue_.empty()) return std::nullopt;
  ReceivedScan s = std::move(queue_.front());
  queue_.pop_front();
  return s;
}

std::future<Status> Lms100Client::applySettings(const DeviceSettings& s) {
  auto p = std::make_shared<PendingApply>();
  p->settings = s;
  auto fut = p->promise.get_future();
  if (!running_) {
    p->promise.set_value(Status::failure("the client is not running"));
    return fut;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back(std::move(p));
  return fut;
}

double Lms100Client::mapDeviceTime(uint32_t device_us, double host_s) {
  // Unwrap the 32-bit microsecond clock (wraps every 71.6 minutes).
  if (device_us < last_device_us_ && last_device_us_ - device_us > 0x80000000u) ++device_wraps_;
  last_device_us_ = device_us;
  const double device_s = (static_cast<double>(device_wraps_) * 4294967296.0 + device_us) * 1e-6;
  const double candidate = host_s - device_s;
  // The smallest host-minus-device difference belongs to the scan that arrived fastest; track it,
  // letting it rise slowly (50 ppm at 50 Hz) so clock drift between device and host is followed.
  if (!time_offset_ || std::abs(candidate - *time_offset_) > 1.0) {
    time_offset_ = candidate;  // first scan, or the device restarted
  } else {
    time_offset_ = std::min(candidate, *time_offset_ + 1e-6);
  }
  return device_s + *time_offset_;
}

void Lms100Client::handleFrame(std::string payload) {
  if (payload.rfind("sRA STlms", 0) == 0) {
    if (auto st = cola::decodeStatusReply(payload)) {
      std::lock_guard<std::mutex> lock(mutex_);
      status_.device_status = *st;
    }
  }
  // Other unsolicited replies (late answers after a timeout) are ignored.
}

void Lms100Client::handleScanFrame(std::string payload, double host_now) {
  auto t = cola::decodeScanData(payload);
  std::string why;
  if (!t) {
    why = t.error();
  } else {
    why = cola::validate(*t, expected_range_ ? &*expected_range_ : nullptr);
  }
  if (!why.empty()) {
    ++rejected_since_scan_;
    std::lock_guard<std::mutex> lock(mutex_);
    ++status_.rejected;
    status_.message = "rejected scan telegram: " + why;
    return;
  }
  ReceivedScan rs;
  rs.host_receive = host_now;
  rs.scan = cola::toLaserScan(*t);
  rs.scan.stamp = mapDeviceTime(t->time_since_startup_us, host_now);
  rs.raw = std::move(payload);
  last_scan_time_ = Clock::now();
  ++session_scans_;

  uint64_t gap = 0;
  if (last_telegram_counter_) {
    const uint32_t d = (t->telegram_counter - *last_telegram_counter_ - 1) & 0xFFFFu;
    if (d > 0 && d < 0x8000u) gap = d;  // a large "gap" is a device restart, not a loss
  }
  // The telegrams rejected since the last scan arrived but took their numbers: they are counted
  // as rejected, not again as dropped.
  gap -= std::min<uint64_t>(gap, rejected_since_scan_);
  rejected_since_scan_ = 0;
  last_telegram_counter_ = t->telegram_counter;

  const auto now = Clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  status_.dropped += gap;
  ++status_.scans;
  status_.serial_number = t->serial_number;
  status_.telegram_status = (t->device_status[0] << 8) | t->device_status[1];
  status_.rssi = t->remission() != nullptr;
  rate_window_count_ += 1;
  if (last_rate_time_ == Clock::time_point{}) last_rate_time_ = now;
  const double dt = std::chrono::duration<double>(now - last_rate_time_).count();
  if (dt >= 0.5) {
    status_.scan_rate_hz = rate_window_count_ / dt;
    rate_window_count_ = 0;
    last_rate_time_ = now;
  }
  if (queue_.size() >= options_.queue_capacity) {
    queue_.pop_front();
    ++status_.queue_overflows;
  }
  queue_.push_back(std::move(rs));
  queue_cv_.notify_one();
}

Lms100Client::SessionEnd Lms100Client::streamSession() {
  setState(ClientState::kConnecting, options_.host + ":" + std::to_string(options_.port));
  if (auto s = connect(); !s) {
    setState(ClientState::kConnecting, s.error());
    return SessionEnd::kRetry;
  }
  setState(ClientState::kConfiguring);
  auto fail = [this](const std::string& m, bool network) {
    socket_.close();
    streaming_ = false;
    setState(network ? ClientState::kReconnecting : ClientState::kError, m);
    return network ? SessionEnd::kRetry : SessionEnd::kFatal;
  };
  if (auto id = deviceIdent()) {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.ident = *id;
  } else if (!socket_.isOpen()) {
    return fail(id.error(), true);
  }
  if (auto s = configure(options_.settings); !s) return fail(s.error(), !socket_.isOpen() || s.error().find("no reply") != std::string::npos);
  if (auto s = subscribeScans(true); !s) return fail(s.error(), true);
  streaming_ = true;
  session_scans_ = 0;
  const auto session_start = Clock::now();
  last_scan_time_ = Clock::time_point{};
  auto last_poll = Clock::now();
  setState(ClientState::kStreaming);
  char buf[16384];
  while (!stop_requested_) {
    // Settings changes requested by the user: stop streaming, apply, restart.
    std::shared_ptr<PendingApply> pending;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!pending_.empty()) {
        pending = pending_.front();
        pending_.pop_front();
      }
    }
    if (pending) {
      setState(ClientState::kConfiguring, "applying new settings");
      streaming_ = false;
      Status st = subscribeScans(false);
      if (st) st = configure(pending->settings);
      if (st) {
        // Keep what was applied for later reconnects (without re-writing the EEPROM each time).
        DeviceSettings keep = pending->settings;
        keep.save_to_eeprom = false;
        if (keep.scan) options_.settings.scan = keep.scan;
        if (keep.mean_filter) options_.settings.mean_filter = keep.mean_filter;
        if (keep.rssi) options_.settings.rssi = keep.rssi;
        if (keep.output_range) options_.settings.output_range = keep.output_range;
      }
      Status sub = socket_.isOpen() ? subscribeScans(true) : Status::failure("link lost");
      pending->promise.set_value(st ? sub : st);
      if (!sub) return fail(sub.error(), true);
      streaming_ = true;
      last_scan_time_ = Clock::time_point{};
      // Telegrams the device made while we were unsubscribed were never meant for us: no gap.
      // The delivered rate starts afresh at the new configuration.
      last_telegram_counter_.reset();
      rejected_since_scan_ = 0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        rate_window_count_ = 0;
        last_rate_time_ = Clock::time_point{};
        status_.scan_rate_hz = 0;  // unknown until measured at the new configuration
      }
      setState(ClientState::kStreaming, st ? "" : st.error());
    }
    if (auto f = framer_.next()) {
      if (isScanFrame(*f)) {
        handleScanFrame(std::move(*f), epochSeconds());
      } else {
        handleFrame(std::move(*f));
      }
      continue;
    }
    auto n = socket_.receive(buf, sizeof buf, milliseconds(20));
    if (!n) return fail("link lost: " + n.error(), true);
    if (*n > 0) {
      framer_.feed(buf, *n);
      std::lock_guard<std::mutex> lock(mutex_);
      status_.garbage_bytes = framer_.garbageBytes();
    }
    const auto now = Clock::now();
    // Silence: no scan for silence_timeout (or startup_timeout before the first one).
    const bool started = last_scan_time_ != Clock::time_point{};
    const auto since = now - (started ? last_scan_time_ : session_start);
    if (since > (started ? options_.silence_timeout : options_.startup_timeout)) {
      return fail("no scan for " + std::to_string(std::chrono::duration_cast<milliseconds>(since).count()) +
                      " ms: the scanner stopped answering",
                  true);
    }
    if (options_.status_poll_interval.count() > 0 && now - last_poll > options_.status_poll_interval) {
      last_poll = now;
      // Fire and forget: the reply is picked up by handleFrame.
      if (auto s = socket_.sendAll(cola::frame(cola::encodeReadStatus())); !s) {
        return fail("link lost: " + s.error(), true);
      }
    }
  }
  // Orderly stop: unsubscribe, then close.
  streaming_ = false;
  if (socket_.isOpen()) (void)socket_.sendAll(cola::frame(cola::encodeScanDataSubscription(false)));
  socket_.close();
  return SessionEnd::kStopped;
}

void Lms100Client::streamLoop() {
  auto backoff = options_.reconnect_backoff_min;
  for (;;) {
    const SessionEnd end = streamSession();
    if (end == SessionEnd::kStopped || stop_requested_) break;
    if (end == SessionEnd::kFatal || !options_.reconnect) {
      if (end != SessionEnd::kFatal) setState(ClientState::kError, status().message);
      break;
    }
    if (session_scans_ > 0) backoff = options_.reconnect_backoff_min;  // the link had worked
    session_scans_ = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++status_.reconnects;
      status_.state = ClientState::kReconnecting;
    }
    std::mutex m;
    std::unique_lock<std::mutex> lock(m);
    stop_cv_.wait_for(lock, backoff, [this] { return stop_requested_.load(); });
    backoff = std::min(backoff * 2, options_.reconnect_backoff_max);
    if (stop_requested_) break;
  }
  // Fail pending requests so nobody waits forever.
  std::deque<std::shared_ptr<PendingApply>> pending;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending.swap(pending_);
  }
  for (auto& p : pending) p->promise.set_value(Status::failure("the client stopped"));
  socket_.close();
  if (status().state != ClientState::kError) setState(ClientState::kDisconnected);
  running_ = false;
  queue_cv_.notify_all();
}

}  // namespace lidarmap::sensor
