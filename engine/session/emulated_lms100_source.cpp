#include "session/emulated_lms100_source.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <system_error>
#include <utility>

#include "sim/world.h"

namespace lidarmap::session {

EmulatedLms100Source::EmulatedLms100Source(EmulatedSourceOptions options)
    : options_(std::move(options)) {}

EmulatedLms100Source::~EmulatedLms100Source() { stop(); }

namespace {

// "" when `world` names a built-in world or an existing file (a map yaml), else the reason.
std::string checkWorld(const std::string& world) {
  const std::vector<std::string> names = sim::World::builtinNames();
  if (std::find(names.begin(), names.end(), world) != names.end()) return {};
  std::error_code ec;
  if (std::filesystem::is_regular_file(world, ec)) return {};
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  return "unknown world \"" + world + "\": the built-in worlds are " + known +
         "; anything else must be a map_server yaml file";
}

}  // namespace

Status EmulatedLms100Source::start() {
  stop();
  if (const std::string why = checkWorld(options_.world); !why.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    start_error_ = "The built-in emulator could not start: " + why;
    return Status::failure(start_error_);
  }
  sensor::EmulatorOptions eo;
  eo.host = "127.0.0.1";
  eo.port = 0;
  eo.world = options_.world;
  eo.speed = options_.speed;
  eo.sim = options_.sim;

  std::unique_ptr<sensor::Lms100Emulator> emulator;
  std::string error;
  try {
    emulator = std::make_unique<sensor::Lms100Emulator>(std::move(eo));
    const Status s = emulator->start();
    if (!s) error = s.error();
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!error.empty()) {
    const std::string message =
        "The built-in emulator could not start (world \"" + options_.world + "\"): " + error;
    std::lock_guard<std::mutex> lock(mutex_);
    start_error_ = message;
    return Status::failure(message);
  }

  auto client = std::make_unique<Lms100Source>("127.0.0.1", emulator->port(), options_.settings);
  const Status s = client->start();
  std::lock_guard<std::mutex> lock(mutex_);
  emulator_ = std::move(emulator);
  client_ = std::move(client);
  start_error_ = s ? std::string() : s.error();
  return s;
}

void EmulatedLms100Source::stop() {
  // Stop the client before the server so it does not see the link drop and try to reconnect.
  // The objects stay so that status() still reports the final counts.
  Lms100Source* client = nullptr;
  sensor::Lms100Emulator* emulator = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    client = client_.get();
    emulator = emulator_.get();
  }
  if (client) client->stop();
  if (emulator) emulator->stop();
}

std::optional<LaserScan> EmulatedLms100Source::next(std::chrono::milliseconds timeout) {
  // next() is called from the owning thread only, as start() and stop(): no lock needed to read.
  if (!client_) return std::nullopt;
  return client_->next(timeout);
}

SourceStatus EmulatedLms100Source::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (client_) return client_->status();
  SourceStatus s;
  s.state = start_error_.empty() ? "disconnected" : "error";
  s.message = start_error_;
  return s;
}

std::string EmulatedLms100Source::describe() const {
  std::string d = "built-in emulator, world " + options_.world;
  std::lock_guard<std::mutex> lock(mutex_);
  if (emulator_) d += ", 127.0.0.1:" + std::to_string(emulator_->port());
  return d;
}

std::optional<sensor::EmulatorStats> EmulatedLms100Source::emulatorStats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!emulator_) return std::nullopt;
  return emulator_->stats();
}

std::future<Status> EmulatedLms100Source::applySettings(const sensor::DeviceSettings& settings) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (client_) return client_->applySettings(settings);
  std::promise<Status> failed;
  failed.set_value(Status::failure("the built-in emulator is not running"));
  return failed.get_future();
}

std::optional<sensor::ReceivedScan> EmulatedLms100Source::nextReceived(
    std::chrono::milliseconds timeout) {
  if (!client_) return std::nullopt;  // owning thread only, as next()
  return client_->nextReceived(timeout);
}

sensor::ClientStatus EmulatedLms100Source::clientStatus() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (client_) return client_->clientStatus();
  return {};
}

}  // namespace lidarmap::session
