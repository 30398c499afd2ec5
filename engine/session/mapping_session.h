#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "common/result.h"
#include "geometry/pose2d.h"
#include "io/map_file.h"
#include "session/scan_source.h"
#include "session/snapshot.h"
#include "slam/hector_mapper.h"
#include "slam/hector_options.h"

namespace lidarmap::session {

class RecordingPlayer;

// Unknown cells kept around the known part of a saved map.
inline constexpr int kSavedMapMargin = 5;

struct SessionOptions {
  std::chrono::milliseconds rate_window{1000};  // scans per second are counted over this window
  bool mapping = true;                          // run the mapper on every scan
  slam::HectorOptions hector;  // the mapper's options (use_odometry: a recording's odometry)
  // The snapshot's map image and trajectory are rebuilt at most this often (wall time), since
  // building them copies the grid. The interval stretches to 5x the time the last image took to
  // build, so that a huge map never takes more than a sixth of the mapping thread.
  std::chrono::milliseconds publish_interval{200};
};

// A pose of the trajectory with the stamp of the scan it belongs to (s, the scan's clock).
struct StampedPose {
  double stamp = 0.0;
  Pose2D pose;
};

// The pipeline, one scan at a time: pulls scans from a ScanSource, maps them with a
// slam::HectorMapper and publishes what it has made of them as an immutable Snapshot (the latest
// scan, the map image, the pose and trajectory, statistics). Costmaps and detection join it in
// later issues. When the source is a RecordingPlayer, the recorded odometry goes to the mapper
// with each scan (used when options.hector.use_odometry). Deterministic: the same scans and
// options give the same map and trajectory, whatever the timing.
//
// Threads: start(), stop(), step(), resetMap(), currentMap(), trajectory() and recordingPlayer()
// belong to one thread (the mapping worker); snapshot() may be called from any thread and never
// waits for a step.
class MappingSession {
 public:
  explicit MappingSession(std::unique_ptr<ScanSource> source, SessionOptions options = {});
  ~MappingSession();  // stops the source
  MappingSession(const MappingSession&) = delete;
  MappingSession& operator=(const MappingSession&) = delete;

  Status start();
  // Stops the source; the map and trajectory stay (the final snapshot has them).
  void stop();
  // Waits up to `timeout` for one scan and processes it. Returns true when a scan was processed.
  // The snapshot is renewed when a scan arrived or the source's status changed.
  bool step(std::chrono::milliseconds timeout);
  // The latest snapshot (never null; version 0 before anything happened).
  std::shared_ptr<const Snapshot> snapshot() const;
  // The source reported that no more scans will come.
  bool finished() const { return finished_; }
  bool running() const { return running_; }
  const ScanSource& source() const { return *source_; }
  // The source as a recording player, or nullptr when it is another kind of source. Its
  // controls (speed, pause, seek) may then be used from any thread.
  RecordingPlayer* recordingPlayer() const { return player_; }
  const SessionOptions& options() const { return options_; }

  // Forgets the map and the trajectory and starts mapping afresh from the next scan (whose pose
  // becomes the new origin). The source goes on.
  void resetMap();
  // The map so far for saving: the known cells of the finest grid plus a margin of 5 cells.
  // Fails when mapping is off or nothing has been mapped yet. Copies the grid: call it on
  // request, not per scan.
  Result<io::OccupancyMap> currentMap() const;
  // Every scan's pose so far, oldest first.
  const std::vector<StampedPose>& trajectory() const { return trajectory_; }
  // The mapper (nullptr when mapping is off).
  const slam::HectorMapper* mapper() const { return mapper_.get(); }

 private:
  using Clock = std::chrono::steady_clock;
  double currentRate(Clock::time_point now);
  void publish(std::shared_ptr<Snapshot> next);
  // Unpublished map or trajectory changes whose interval has passed.
  bool mappingDue(Clock::time_point now) const;
  // Renews the map image and trajectory of `next` when they are due (or `force`d and changed).
  void refreshMapping(Snapshot& next, Clock::time_point now, bool force);
  ReplayStatus replayStatus() const;

  const SessionOptions options_;
  std::unique_ptr<ScanSource> source_;
  RecordingPlayer* player_ = nullptr;  // source_ when it is a recording player
  bool running_ = false;
  bool finished_ = false;
  uint64_t total_scans_ = 0;
  std::deque<Clock::time_point> recent_;  // arrival times within the rate window
  Clock::time_point started_at_{};

  // Mapping state (worker thread).
  std::unique_ptr<slam::HectorMapper> mapper_;
  std::vector<StampedPose> trajectory_;
  uint64_t map_revision_ = 0;        // revisions of the map image handed out
  uint64_t imaged_map_updates_ = 0;  // the mapper's map_updates when the image was built
  std::size_t published_poses_ = 0;  // trajectory_.size() when the snapshot's was built
  Clock::time_point last_map_image_{};
  Clock::time_point last_trajectory_{};
  Clock::duration map_interval_{};  // publish_interval, stretched by slow image builds

  mutable std::mutex snapshot_mutex_;  // guards snapshot_ (the pointer, not the value)
  std::shared_ptr<const Snapshot> snapshot_;
};

}  // namespace lidarmap::session
