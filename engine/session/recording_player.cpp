#include "session/recording_player.h"

#include <algorithm>
#include <cstdio>

namespace lidarmap::session {

using Clock = std::chrono::steady_clock;

RecordingPlayer::RecordingPlayer(std::shared_ptr<const io::Recording> recording, double speed)
    : recording_(std::move(recording)) {
  setSpeed(speed);
}

Status RecordingPlayer::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (recording_->scans.empty()) return Status::failure("the recording has no scans");
  started_ = true;
  stopped_ = false;
  rebaseLocked();
  return Status::success();
}

void RecordingPlayer::stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  stopped_ = true;
  cv_.notify_all();
}

void RecordingPlayer::rebaseLocked() {
  wall_base_ = Clock::now();
  stamp_base_ = index_ < recording_->scans.size() ? pendingLocked().scan.stamp : 0.0;
}

const io::RecordedScan& RecordingPlayer::pendingLocked() {
  // Streamed recordings decode on every access: decode the next scan once, for its stamp and
  // for delivery.
  if (!pending_ || pending_index_ != index_) {
    pending_ = recording_->scans[index_];
    pending_index_ = index_;
  }
  return *pending_;
}

std::optional<LaserScan> RecordingPlayer::next(std::chrono::milliseconds timeout) {
  auto r = nextRecord(timeout);
  if (!r) return std::nullopt;
  return std::move(r->scan);
}

std::optional<io::RecordedScan> RecordingPlayer::nextRecord(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (stopped_ || !started_) return std::nullopt;
    if (index_ >= recording_->scans.size()) {
      if (!loop_) return std::nullopt;
      index_ = 0;
      rebaseLocked();
    }
    Clock::time_point due = Clock::now();
    if (paused_) {
      if (steps_ > 0) {
        --steps_;
      } else {
        if (cv_.wait_until(lock, deadline) == std::cv_status::timeout) return std::nullopt;
        continue;
      }
    } else if (speed_ > 0) {
      const double dt = (pendingLocked().scan.stamp - stamp_base_) / speed_;
      due = wall_base_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(0.0, dt)));
    }
    if (due > Clock::now()) {
      // Wait until the scan is due; controls (pause, seek, speed) wake us.
      const auto until = std::min(due, deadline);
      cv_.wait_until(lock, until);
      if (Clock::now() >= deadline && Clock::now() < due) return std::nullopt;
      continue;
    }
    pendingLocked();
    io::RecordedScan out = std::move(*pending_);
    pending_.reset();
    ++index_;
    ++delivered_;
    if (paused_) rebaseLocked();  // stepping: resume later from here
    return out;
  }
}

void RecordingPlayer::pause() {
  std::lock_guard<std::mutex> lock(mutex_);
  paused_ = true;
  cv_.notify_all();
}

void RecordingPlayer::resume() {
  std::lock_guard<std::mutex> lock(mutex_);
  paused_ = false;
  steps_ = 0;
  rebaseLocked();
  cv_.notify_all();
}

bool RecordingPlayer::paused() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return paused_;
}

void RecordingPlayer::step() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (paused_) ++steps_;
  cv_.notify_all();
}

void RecordingPlayer::seek(double t) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& s = recording_->scans;
  if (s.empty()) return;
  const double target = s.front().scan.stamp + t;
  auto it = std::lower_bound(s.begin(), s.end(), target,
                             [](const io::RecordedScan& r, double x) { return r.scan.stamp < x; });
  index_ = static_cast<std::size_t>(it - s.begin());
  rebaseLocked();
  cv_.notify_all();
}

void RecordingPlayer::seekIndex(std::size_t index) {
  std::lock_guard<std::mutex> lock(mutex_);
  index_ = std::min(index, recording_->scans.size());
  steps_ = 0;  // a step asked for before the seek belongs to the old place
  rebaseLocked();
  cv_.notify_all();
}

void RecordingPlayer::setSpeed(double speed) {
  std::lock_guard<std::mutex> lock(mutex_);
  speed_ = speed <= 0 ? 0.0 : std::clamp(speed, 0.1, 1000.0);
  rebaseLocked();
  cv_.notify_all();
}

double RecordingPlayer::speed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return speed_;
}

double RecordingPlayer::position() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& s = recording_->scans;
  if (s.empty()) return 0.0;
  const std::size_t i = std::min(index_, s.size() - 1);
  return s[i].scan.stamp - s.front().scan.stamp;
}

double RecordingPlayer::duration() const { return recording_->duration(); }

std::size_t RecordingPlayer::index() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return index_;
}

bool RecordingPlayer::finished() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !loop_ && index_ >= recording_->scans.size();
}

void RecordingPlayer::setLoop(bool loop) {
  std::lock_guard<std::mutex> lock(mutex_);
  loop_ = loop;
}

SourceStatus RecordingPlayer::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  SourceStatus s;
  const bool done = !loop_ && index_ >= recording_->scans.size();
  s.state = stopped_ ? "stopped" : done ? "finished" : paused_ ? "paused" : started_ ? "playing" : "ready";
  s.connected = started_ && !stopped_;
  s.finished = done;
  s.scans = delivered_;
  s.rejected = recording_->skipped;
  if (recording_->scans.size() >= 2 && speed_ > 0) {
    s.scan_rate_hz = (recording_->scans.size() - 1) / std::max(1e-9, recording_->duration()) * speed_;
  }
  return s;
}

std::string RecordingPlayer::describe() const {
  char buf[64];
  std::snprintf(buf, sizeof buf, " (%zu scans, %.1f s)", recording_->scans.size(), recording_->duration());
  return "recording " + recording_->path + buf;
}

}  // namespace lidarmap::session
