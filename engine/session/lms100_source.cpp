#include "session/lms100_source.h"

#include <utility>

namespace lidarmap::session {

SourceStatus toSourceStatus(const sensor::ClientStatus& c) {
  SourceStatus s;
  s.state = sensor::toString(c.state);
  s.message = c.message;
  s.connected = c.state == sensor::ClientState::kStreaming;
  s.finished = false;  // a live device never runs out of scans
  s.scans = c.scans;
  s.dropped = c.dropped + c.queue_overflows;
  s.rejected = c.rejected;
  s.scan_rate_hz = c.scan_rate_hz;
  return s;
}

namespace {

sensor::ClientOptions clientOptions(std::string host, uint16_t port,
                                    sensor::DeviceSettings settings) {
  sensor::ClientOptions o;
  o.host = std::move(host);
  o.port = port;
  o.settings = std::move(settings);
  return o;
}

}  // namespace

Lms100Source::Lms100Source(std::string host, uint16_t port, sensor::DeviceSettings settings)
    : client_(clientOptions(std::move(host), port, std::move(settings))) {}

Lms100Source::Lms100Source(sensor::ClientOptions options) : client_(std::move(options)) {}

Lms100Source::~Lms100Source() { client_.stop(); }

Status Lms100Source::start() {
  const sensor::ClientOptions& o = client_.options();
  if (o.host.empty()) return Status::failure("No LMS100 host given (expected HOST:PORT)");
  if (o.port == 0)
    return Status::failure("Port 0 is not a valid LMS100 port (the device uses 2111)");
  if (!client_.running()) client_.start();
  return Status::success();
}

void Lms100Source::stop() { client_.stop(); }

std::optional<LaserScan> Lms100Source::next(std::chrono::milliseconds timeout) {
  std::optional<sensor::ReceivedScan> r = client_.nextScan(timeout);
  if (!r) return std::nullopt;
  return std::move(r->scan);
}

SourceStatus Lms100Source::status() const { return toSourceStatus(client_.status()); }

std::string Lms100Source::describe() const {
  const sensor::ClientOptions& o = client_.options();
  const bool v6 = o.host.find(':') != std::string::npos;
  return "LMS100 at " + (v6 ? "[" + o.host + "]" : o.host) + ":" + std::to_string(o.port);
}

std::future<Status> Lms100Source::applySettings(const sensor::DeviceSettings& settings) {
  return client_.applySettings(settings);
}

sensor::ClientStatus Lms100Source::clientStatus() const { return client_.status(); }

std::optional<sensor::ReceivedScan> Lms100Source::nextReceived(std::chrono::milliseconds timeout) {
  return client_.nextScan(timeout);
}

}  // namespace lidarmap::session
