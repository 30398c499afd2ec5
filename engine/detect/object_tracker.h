#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <functional>
#include <vector>

#include "common/result.h"
#include "detect/detected_object.h"
#include "geometry/pose2d.h"

namespace lidarmap::detect {

struct ObjectTrackerOptions {
  // m; a detection joins a track when it lies within this distance of the track's predicted
  // position. A person at 1.5 m/s moves 30 mm between 50 Hz scans; a far leg's centre jumps by
  // up to its diameter from scan to scan.
  double gate = 0.25;
  // s; a track not seen for longer is dropped (a far leg is missed on some scans).
  double max_unseen_time = 0.5;
  // Detections before a track counts as confirmed.
  int confirm_hits = 3;
  // A track is moving when its position moved more than moving_distance (m) within the last
  // motion_window (s), and static when it has been tracked for a whole window without doing so.
  // 0.2 m is many times the centre noise of a leg (a few cm) and what a walker covers in 0.2 s.
  double motion_window = 1.0;
  double moving_distance = 0.20;
  // s; the track's velocity and smoothed position come from its detections of the last
  // velocity_window (at most motion_window): long enough to average a leg's centre noise over
  // ~15 scans at 50 Hz, short enough that a walker who turns round is not lost behind the fit.
  double velocity_window = 0.30;
  // Which detections are tracked: lines (walls) are structure and their visible middle slides as
  // the robot drives, so they are left out unless asked for; so is anything wider than
  // max_diameter (m).
  bool track_lines = false;
  double max_diameter = 0.60;
};

enum class MotionState {
  kUndecided,  // tracked for less than a window and not (yet) seen to move
  kStatic,
  kMoving,
};

const char* motionName(MotionState state);

// One tracked object, in the map frame.
struct Track {
  uint64_t id = 0;                                     // unique for the tracker's lifetime, from 1
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, smoothed (see ObjectTracker)
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s
  Eigen::Vector2d last_measurement = Eigen::Vector2d::Zero();  // m, the latest detection
  double diameter = 0.0;                      // m, mean of the detections' diameters
  ObjectShape shape = ObjectShape::kUnknown;  // of the latest detection
  double first_seen = 0.0, last_seen = 0.0;   // s, scan stamps
  int hits = 0;                               // detections associated
  bool confirmed = false;                     // hits >= confirm_hits
  MotionState motion = MotionState::kUndecided;
  bool has_moved = false;      // was kMoving at some time (a person who stopped)
  bool in_static_map = false;  // the static-map predicate says its position is occupied
  double displacement = 0.0;   // m, the largest move within the motion window
};

// Associates the objects of successive scans and tells static objects from moving ones.
//
// Each update: the detections (scan frame) go to the map frame with the sensor pose; each
// track's position is predicted at the scan's time with its velocity; detection-track pairs
// within the gate are associated greedily, nearest pair first (global nearest neighbour, greedy),
// each track and detection at most once; unassociated detections start tracks; tracks unseen for
// longer than max_unseen_time are dropped.
//
// A track keeps its detections of the last motion_window seconds. Its velocity is the
// least-squares slope of position against time over those of the last velocity_window, and its
// position that line's value at the latest time (for a static object the mean, so a leg's
// centre noise averages out).
// Motion: see ObjectTrackerOptions. With a static-map predicate set, a track on an occupied map
// cell is static whatever its displacement: the map already holds it.
//
// Not thread-safe; one tracker per scan stream.
class ObjectTracker {
 public:
  // True when the map cell at (x, y) (map frame, m) is occupied.
  using OccupancyPredicate = std::function<bool(double x, double y)>;

  // Throws std::invalid_argument with validate()'s message on bad options.
  explicit ObjectTracker(const ObjectTrackerOptions& options = {});

  static Status validate(const ObjectTrackerOptions& options);

  // Sets (or clears, with an empty function) the static map the tracks are compared with.
  void setStaticMap(OccupancyPredicate is_occupied_in_map);

  // One scan's detections, in the scan's frame, taken at `stamp` (s, non-decreasing) with the
  // sensor at `sensor_pose` (map frame). A stamp earlier than the last one resets the tracker.
  void update(double stamp, const Pose2D& sensor_pose, const std::vector<DetectedObject>& objects);

  // The live tracks, oldest first.
  const std::vector<Track>& tracks() const { return tracks_; }
  void reset();

  const ObjectTrackerOptions& options() const { return options_; }

 private:
  struct Sample {
    double t;
    Eigen::Vector2d p;
  };
  struct State {
    std::deque<Sample> history;  // within motion_window of the latest
    double diameter_sum = 0.0;
  };

  bool tracked(const DetectedObject& o) const;
  void absorb(Track& track, State& state, double stamp, const Eigen::Vector2d& p,
              const DetectedObject& o) const;

  const ObjectTrackerOptions options_;
  OccupancyPredicate is_occupied_;
  std::vector<Track> tracks_;
  std::vector<State> states_;  // parallel to tracks_
  uint64_t next_id_ = 1;
  double last_stamp_ = 0.0;
  bool started_ = false;
};

}  // namespace lidarmap::detect
