#include "session/mapping_session.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace lidarmap::session {

namespace {

bool sameStatus(const SourceStatus& a, const SourceStatus& b) {
  return a.state == b.state && a.message == b.message && a.connected == b.connected &&
         a.finished == b.finished && a.scans == b.scans && a.dropped == b.dropped &&
         a.rejected == b.rejected;
}

}  // namespace

MappingSession::MappingSession(std::unique_ptr<ScanSource> source, SessionOptions options)
    : options_(options), source_(std::move(source)) {
  auto first = std::make_shared<Snapshot>();
  first->source = source_->describe();
  first->source_status = source_->status();
  snapshot_ = std::move(first);
}

MappingSession::~MappingSession() { stop(); }

Status MappingSession::start() {
  if (running_) return Status::success();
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
  next->scans_per_second = 0;
  next->running = false;
  publish(std::move(next));
}

bool MappingSession::step(std::chrono::milliseconds timeout) {
  if (!running_ || finished_) return false;
  std::optional<LaserScan> scan = source_->next(timeout);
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
  if (!scan && !finished_ && !rate_changed && sameStatus(status, last->source_status)) return false;

  auto next = std::make_shared<Snapshot>(*last);
  if (scan) {
    next->scan = std::make_shared<const LaserScan>(std::move(*scan));
    next->scan_index = total_scans_;
  }
  next->dropped = status.dropped;
  next->source_status = std::move(status);
  next->scans_per_second = rate;
  next->total_scans = total_scans_;
  next->running = running_ && !finished_;
  publish(std::move(next));
  return scan.has_value();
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
