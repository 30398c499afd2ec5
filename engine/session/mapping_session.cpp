#include "session/mapping_session.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "session/recording_player.h"
#include "session/sensor_control.h"

namespace lidarmap::session {

namespace {

bool sameStatus(const SourceStatus& a, const SourceStatus& b) {
  return a.state == b.state && a.message == b.message && a.connected == b.connected &&
         a.finished == b.finished && a.scans == b.scans && a.dropped == b.dropped &&
         a.rejected == b.rejected;
}

}  // namespace

MappingSession::MappingSession(std::unique_ptr<ScanSource> source, SessionOptions options)
    : options_(std::move(options)), source_(std::move(source)), pipeline_(options_) {
  options_.mappers = pipeline_.mapperSettings();
  player_ = dynamic_cast<RecordingPlayer*>(source_.get());
  sensor_ = dynamic_cast<SensorControl*>(source_.get());
  auto first = std::make_shared<Snapshot>();
  first->source = source_->describe();
  first->source_status = source_->status();
  first->replay = replayStatus();
  first->mapping = options_.mapping;
  snapshot_ = std::move(first);
}

MappingSession::~MappingSession() { stop(); }

Status MappingSession::start() {
  if (running_) return Status::success();
  if (const Status valid = pipeline_.validate(); !valid) {
    auto next = std::make_shared<Snapshot>(*snapshot());
    next->source_status.state = "error";
    next->source_status.message = valid.error();
    publish(std::move(next));
    return valid;
  }
  const Status s = source_->start();
  running_ = s.ok();
  finished_ = false;
  started_at_ = Clock::now();
  recent_.clear();
  auto next = std::make_shared<Snapshot>(*snapshot());
  next->source = source_->describe();  // may name what start() chose, e.g. a port
  next->source_status = source_->status();
  if (!s) {
    if (next->source_status.message.empty()) next->source_status.message = s.error();
    next->source_status.state = "error";
  }
  next->running = running_;
  next->replay = replayStatus();
  publish(std::move(next));
  return s;
}

void MappingSession::stop() {
  if (!running_) return;
  source_->stop();
  running_ = false;
  recent_.clear();
  auto next = std::make_shared<Snapshot>(*snapshot());
  next->source_status = source_->status();
  next->replay = replayStatus();
  next->scans_per_second = 0;
  next->running = false;
  pipeline_.publishInto(*next, Clock::now(), true);
  publish(std::move(next));
}

bool MappingSession::step(std::chrono::milliseconds timeout) {
  if (!running_ || finished_) return false;
  std::optional<LaserScan> scan;
  std::optional<Pose2D> odometry;
  io::RecordedScan tapped;  // what the tap gets besides the scan (filled only when tapped)
  if (player_) {
    if (std::optional<io::RecordedScan> r = player_->nextRecord(timeout)) {
      scan = std::move(r->scan);
      odometry = r->odometry;
      if (tap_) {
        tapped = std::move(*r);
        tapped.scan = LaserScan();
      }
    }
  } else if (sensor_) {
    if (std::optional<sensor::ReceivedScan> r = sensor_->nextReceived(timeout)) {
      scan = std::move(r->scan);
      tapped.raw_telegram = std::move(r->raw);
      tapped.host_stamp = r->host_receive;
    }
  } else {
    scan = source_->next(timeout);
  }
  const Clock::time_point arrival = Clock::now();
  std::shared_ptr<const LaserScan> mapped;
  if (scan && tap_) {
    tapped.scan = *scan;
    tap_(tapped);
  }
  if (scan) mapped = pipeline_.process(*scan, odometry);
  const Clock::time_point now = Clock::now();
  if (scan) {
    ++total_scans_;
    recent_.push_back(now);
  }
  const double rate = currentRate(now);
  SourceStatus status = source_->status();
  if (!scan && status.finished) finished_ = true;

  const std::shared_ptr<const Snapshot> last = snapshot();
  const bool rate_changed = std::abs(rate - last->scans_per_second) >= 0.05;
  if (!scan && !finished_ && !rate_changed && !pipeline_.due(now) &&
      sameStatus(status, last->source_status))
    return false;

  auto next = std::make_shared<Snapshot>(*last);
  if (scan) {
    if (mapped) next->mapped_scan = mapped;
    next->scan = std::make_shared<const LaserScan>(std::move(*scan));
    next->scan_index = total_scans_;
    next->scan_arrival = arrival;
    // Without filters the mapper used the scan as delivered: one object, not two copies.
    const ScanFilterOptions& filters = pipeline_.options().scan_filter;
    if (mapped && !filters.mean_filter && !filters.range_gate) next->mapped_scan = next->scan;
    recent_scans_.push_back(next->scan);
    if (recent_scans_.size() > kRecentScans) recent_scans_.pop_front();
    next->recent_scans =
        std::make_shared<const ScanList>(recent_scans_.begin(), recent_scans_.end());
  }
  next->dropped = status.dropped;
  next->source_status = std::move(status);
  next->scans_per_second = finished_ ? 0.0 : rate;  // nothing more comes
  next->total_scans = total_scans_;
  next->mapped_scans = pipeline_.mappedScans();
  next->filter_stats = pipeline_.scanFilterStats();
  next->running = running_ && !finished_;
  next->replay = replayStatus();
  pipeline_.publishInto(*next, now, finished_);
  publish(std::move(next));
  return scan.has_value();
}

void MappingSession::resetMap() {
  if (!options_.mapping) return;
  auto next = std::make_shared<Snapshot>(*snapshot());
  pipeline_.reset(*next);
  publish(std::move(next));
}

Status MappingSession::restartMapping(const MapperSettings& settings) {
  auto next = std::make_shared<Snapshot>(*snapshot());
  if (const Status s = pipeline_.restart(settings, *next); !s) return s;
  options_.mappers = pipeline_.mapperSettings();
  publish(std::move(next));
  return Status::success();
}

Status MappingSession::setScanFilter(const ScanFilterOptions& options) {
  if (const Status s = pipeline_.setScanFilter(options); !s) return s;
  options_.scan_filter = options;
  auto next = std::make_shared<Snapshot>(*snapshot());
  next->filter_stats = pipeline_.scanFilterStats();
  publish(std::move(next));
  return Status::success();
}

Status MappingSession::setFootprint(const costmap::CostmapOptions& footprint) {
  if (const Status s = pipeline_.setFootprint(footprint); !s) return s;
  options_.costmap_params.costmap = pipeline_.options().costmap_params.costmap;
  return Status::success();
}

Status MappingSession::setInflation(double inflation_radius, double cost_scaling_factor) {
  return pipeline_.setInflation(inflation_radius, cost_scaling_factor);
}

Status MappingSession::setStaticMap(std::shared_ptr<const io::OccupancyMap> map) {
  return pipeline_.setStaticMap(std::move(map));
}

void MappingSession::setEdits(std::shared_ptr<const edit::MapEdits> edits) {
  pipeline_.setEdits(std::move(edits));
  options_.edits = pipeline_.edits();
  auto next = std::make_shared<Snapshot>(*snapshot());
  pipeline_.publishInto(*next, Clock::now(), true);
  publish(std::move(next));
}

ReplayStatus MappingSession::replayStatus() const {
  ReplayStatus r;
  if (!player_) return r;
  r.active = true;
  r.position = player_->position();
  r.duration = player_->duration();
  r.speed = player_->speed();
  r.index = player_->index();
  r.size = player_->size();
  r.paused = player_->paused();
  return r;
}

std::shared_ptr<const Snapshot> MappingSession::snapshot() const {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return snapshot_;
}

double MappingSession::currentRate(Clock::time_point now) {
  const auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  const Clock::time_point horizon = now - options_.rate_window;
  while (!recent_.empty() && recent_.front() <= horizon) recent_.pop_front();
  const std::size_t n = recent_.size();
  // While scans keep coming: the mean inter-arrival rate, which (unlike a count in a window)
  // has no +-1 scan of phase error. When they stop for longer than two mean periods: the count
  // in the window, which decays to 0 as the window empties.
  if (n >= 2) {
    const double span = seconds(recent_.back() - recent_.front());
    const double period = span / static_cast<double>(n - 1);
    if (span > 0.0 && seconds(now - recent_.back()) <= 2.0 * period)
      return static_cast<double>(n - 1) / span;
  }
  // Until a full window has passed, divide by the time since start (but at least a fifth of the
  // window, so one early scan is no burst).
  const Clock::duration window = options_.rate_window;
  const Clock::duration elapsed =
      std::clamp<Clock::duration>(now - started_at_, window / 5, window);
  const double window_s = seconds(elapsed);
  return window_s > 0.0 ? static_cast<double>(n) / window_s : 0.0;
}

void MappingSession::publish(std::shared_ptr<Snapshot> next) {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  next->version = snapshot_->version + 1;
  snapshot_ = std::move(next);
}

}  // namespace lidarmap::session
