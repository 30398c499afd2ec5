#include "detect/object_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace lidarmap::detect {
namespace {

// Slack for comparing stamps: scan times are multiples of the period in floating point.
constexpr double kTimeSlack = 1e-9;  // s

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

const ObjectTrackerOptions& checked(const ObjectTrackerOptions& options) {
  const Status s = ObjectTracker::validate(options);
  if (!s) throw std::invalid_argument(s.error());
  return options;
}

}  // namespace

const char* motionName(MotionState state) {
  switch (state) {
    case MotionState::kStatic:
      return "static";
    case MotionState::kMoving:
      return "moving";
    case MotionState::kUndecided:
      break;
  }
  return "undecided";
}

ObjectTracker::ObjectTracker(const ObjectTrackerOptions& options) : options_(checked(options)) {}

Status ObjectTracker::validate(const ObjectTrackerOptions& o) {
  if (!positive(o.gate)) return Status::failure("gate must be > 0");
  if (!std::isfinite(o.max_unseen_time) || o.max_unseen_time < 0.0) {
    return Status::failure("max_unseen_time must be >= 0");
  }
  if (o.confirm_hits < 1) return Status::failure("confirm_hits must be >= 1");
  if (!positive(o.motion_window)) return Status::failure("motion_window must be > 0");
  if (!positive(o.moving_distance)) return Status::failure("moving_distance must be > 0");
  if (!positive(o.velocity_window) || o.velocity_window > o.motion_window) {
    return Status::failure("velocity_window must be > 0 and <= motion_window");
  }
  if (!positive(o.max_diameter)) return Status::failure("max_diameter must be > 0");
  return Status::success();
}

void ObjectTracker::setStaticMap(OccupancyPredicate is_occupied_in_map) {
  is_occupied_ = std::move(is_occupied_in_map);
}

void ObjectTracker::reset() {
  tracks_.clear();
  states_.clear();
  started_ = false;
  last_stamp_ = 0.0;
}

bool ObjectTracker::tracked(const DetectedObject& o) const {
  if (o.shape == ObjectShape::kLine && !options_.track_lines) return false;
  return o.diameter <= options_.max_diameter;
}

void ObjectTracker::update(double stamp, const Pose2D& sensor_pose,
                           const std::vector<DetectedObject>& objects) {
  if (started_ && stamp < last_stamp_) reset();
  started_ = true;
  last_stamp_ = stamp;

  // Detections in the map frame.
  std::vector<Eigen::Vector2d> measured;
  std::vector<const DetectedObject*> source;
  for (const DetectedObject& o : objects) {
    if (!tracked(o)) continue;
    double x = 0.0, y = 0.0;
    sensor_pose.transformPoint(o.centre.x(), o.centre.y(), x, y);
    measured.emplace_back(x, y);
    source.push_back(&o);
  }

  // Candidate pairs within the gate, nearest first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const Track& track = tracks_[t];
    const Eigen::Vector2d predicted = track.position + track.velocity * (stamp - track.last_seen);
    for (std::size_t d = 0; d < measured.size(); ++d) {
      const double dist = (measured[d] - predicted).norm();
      if (dist <= options_.gate) pairs.emplace_back(dist, t, d);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> track_taken(tracks_.size(), false), detection_taken(measured.size(), false);
  for (const auto& [dist, t, d] : pairs) {
    if (track_taken[t] || detection_taken[d]) continue;
    track_taken[t] = detection_taken[d] = true;
    absorb(tracks_[t], states_[t], stamp, measured[d], *source[d]);
  }

  // Drop the tracks that have been out of sight too long; new tracks for the rest.
  std::size_t kept = 0;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    if (stamp - tracks_[t].last_seen > options_.max_unseen_time + kTimeSlack) continue;
    if (kept != t) {
      tracks_[kept] = std::move(tracks_[t]);
      states_[kept] = std::move(states_[t]);
    }
    ++kept;
  }
  tracks_.resize(kept);
  states_.resize(kept);
  for (std::size_t d = 0; d < measured.size(); ++d) {
    if (detection_taken[d]) continue;
    Track track;
    track.id = next_id_++;
    track.first_seen = stamp;
    tracks_.push_back(track);
    states_.emplace_back();
    absorb(tracks_.back(), states_.back(), stamp, measured[d], *source[d]);
  }
}

void ObjectTracker::absorb(Track& track, State& state, double stamp, const Eigen::Vector2d& p,
                           const DetectedObject& o) const {
  state.history.push_back({stamp, p});
  while (stamp - state.history.front().t > options_.motion_window + kTimeSlack) {
    state.history.pop_front();
  }
  ++track.hits;
  state.diameter_sum += o.diameter;
  track.diameter = state.diameter_sum / track.hits;
  track.shape = o.shape;
  track.last_seen = stamp;
  track.last_measurement = p;
  track.confirmed = track.hits >= options_.confirm_hits;

  // Position and velocity: least-squares line through the samples of the velocity window.
  double n = 0.0, t_mean = 0.0;
  Eigen::Vector2d p_mean = Eigen::Vector2d::Zero();
  for (auto it = state.history.rbegin(); it != state.history.rend(); ++it) {
    if (stamp - it->t > options_.velocity_window + kTimeSlack) break;
    n += 1.0;
    t_mean += it->t;
    p_mean += it->p;
  }
  t_mean /= n;
  p_mean /= n;
  double stt = 0.0;
  Eigen::Vector2d stp = Eigen::Vector2d::Zero();
  for (auto it = state.history.rbegin(); it != state.history.rend(); ++it) {
    if (stamp - it->t > options_.velocity_window + kTimeSlack) break;
    stt += (it->t - t_mean) * (it->t - t_mean);
    stp += (it->t - t_mean) * (it->p - p_mean);
  }
  track.velocity = stt > 0.0 ? Eigen::Vector2d(stp / stt) : Eigen::Vector2d::Zero();
  track.position = p_mean + track.velocity * (stamp - t_mean);

  track.displacement = 0.0;
  for (const Sample& s : state.history) {
    track.displacement = std::max(track.displacement, (s.p - p).norm());
  }

  track.in_static_map = is_occupied_ && is_occupied_(track.position.x(), track.position.y());
  if (track.in_static_map) {
    track.motion = MotionState::kStatic;
  } else if (track.displacement > options_.moving_distance) {
    track.motion = MotionState::kMoving;
    track.has_moved = true;
  } else if (stamp - track.first_seen + kTimeSlack >= options_.motion_window) {
    track.motion = MotionState::kStatic;
  } else {
    track.motion = MotionState::kUndecided;
  }
}

}  // namespace lidarmap::detect
