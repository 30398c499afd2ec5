#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/result.h"
#include "io/recording.h"
#include "session/map_image.h"
#include "slam/hector_options.h"
#include "slam/rbpf_options.h"
#include "slam/relation_error.h"
#include "slam/scan_matcher_odometry.h"

namespace lidarmap::session {

// Which mapper a configuration runs, as `lidarmap-cli map --mapper` names them.
enum class ComparedMapper { kHector, kRbpf, kOdometry };

// "hector", "rbpf", "odometry".
const char* comparedMapperName(ComparedMapper kind);
Result<ComparedMapper> parseComparedMapper(const std::string& name);

// One side of a comparison: a mapper and its options, as `lidarmap-cli map --mapper K --options
// F` would run it. The odometry mapper integrates its scans into a grid with the Hector options'
// map_resolution, update factors and update thresholds (as the CLI does).
struct MapperConfig {
  std::string label;  // shown in reports ("A", "hector 0.05 m", ...)
  ComparedMapper kind = ComparedMapper::kHector;
  slam::HectorOptions hector;
  slam::ScanMatcherOdometryOptions odometry;  // kOdometry, and kRbpf's laser odometry
  slam::RbpfOptions rbpf;
};

// Loads the options file of `kind` (hector_mapping, laser_scan_matcher or gmapping names, strict)
// into `config`; an empty path keeps the defaults.
Status loadMapperOptions(MapperConfig& config, const std::string& yaml_path);
// Sets the map resolution of whichever mapper `config` runs (m/cell).
void setMapResolution(MapperConfig& config, double resolution);
double mapResolution(const MapperConfig& config);

// What one configuration made of the recording.
struct MapperRunResult {
  std::string label;
  ComparedMapper kind = ComparedMapper::kHector;
  std::vector<slam::TimedPose> trajectory;  // the laser pose at every processed scan, map frame
  std::shared_ptr<const MapImage> map;      // the final finest grid
  std::size_t scans = 0;                    // scans processed
  double seconds = 0.0;                     // wall time of the mapping (its own thread)
  double scans_per_second = 0.0;
  std::string stats;  // the mapper's own counters, "map_updates=.. poor_matches=.." style
  // Against the recording's ground truth (Kuemmerle relations of each kind and all together),
  // when it has one.
  std::optional<slam::RelationScores> error;
};

// The two trajectories' difference at one scan, after moving each so that its first pose is the
// origin: translation |p_a - p_b| (m) and rotation |wrap(theta_a - theta_b)| (rad).
struct DifferenceSample {
  double stamp = 0.0;  // s from the first scan
  double translation = 0.0;
  double rotation = 0.0;
};

struct CompareResult {
  std::string recording;  // path (or description) of the recording
  std::size_t recording_scans = 0;
  bool cancelled = false;  // stopped early: runs hold what was processed until then
  std::array<MapperRunResult, 2> runs;
  std::vector<DifferenceSample> difference;  // one per scan both runs processed
  double mean_translation_difference = 0.0, max_translation_difference = 0.0;  // m
  double mean_rotation_difference = 0.0, max_rotation_difference = 0.0;        // rad
  bool has_ground_truth = false;
  std::vector<slam::TimedPose> ground_truth;  // per scan that has one
  // From the ground truth, every kind CompareOptions::relations asks for (consecutive, random,
  // revisit, in that order), and what the revisit search found (no candidates: the run never
  // comes back to a place, which is not an error).
  std::vector<slam::PoseRelation> relations;
  slam::RelationOptions relation_options;
  slam::RevisitStats revisit_stats;
};

struct CompareOptions {
  std::array<MapperConfig, 2> configs;
  slam::RelationOptions relations;  // which relations to score against, with ground truth
  double relation_tol = 0.1;        // s, as slam_score.py's --tol
  // Called from the mapping threads (both, concurrently: it must be thread-safe) after every
  // progress_every scans and at a run's end, with the run's index (0, 1), the scans it processed
  // and the recording's scans. Returning false cancels both runs.
  std::function<bool(int run, std::size_t done, std::size_t total)> progress;
  std::size_t progress_every = 20;
  // Checked before every scan (any thread may set it); null: only the progress callback cancels.
  const std::atomic<bool>* cancel = nullptr;
};

// Checks both configurations' options; the message names the side and the option.
Status validate(const CompareOptions& options);

// Maps `recording` with both configurations, each on its own thread, and compares them. Blocks
// until both are done (or cancelled through the progress callback). Deterministic: the result
// does not depend on the timing of the threads.
Result<CompareResult> compareMappers(const io::Recording& recording, const CompareOptions& options);

// The same on a background thread, for a GUI: the recording is opened there too (a recording
// that cannot be opened ends the run with the reader's message as the error). Thread-safe:
// progress(), cancel(), finished() and result() may be called from any thread.
class CompareRun {
 public:
  struct Progress {
    std::size_t done = 0;
    std::size_t total = 0;
  };
  // Reads `recording_path` (ROS 1 bag or CARMEN log) at start().
  CompareRun(std::string recording_path, CompareOptions options);
  // Uses a recording already in memory.
  CompareRun(std::shared_ptr<const io::Recording> recording, CompareOptions options);
  ~CompareRun();  // cancels and joins
  CompareRun(const CompareRun&) = delete;
  CompareRun& operator=(const CompareRun&) = delete;

  // Starts the background thread; `on_finished` is called from it once the result is set
  // (also after a failure or a cancellation). Call once.
  void start(std::function<void()> on_finished = {});
  void cancel() { cancel_ = true; }
  bool cancelRequested() const { return cancel_; }
  bool finished() const { return finished_; }
  // Blocks until finished.
  void wait();
  // The scans each run processed so far (total 0 while the recording is being read).
  Progress progress(int run) const;
  // Only once finished(): the comparison or the error.
  const Result<CompareResult>& result() const;

 private:
  void run();

  const std::string path_;
  std::shared_ptr<const io::Recording> recording_;
  CompareOptions options_;
  std::atomic<bool> cancel_{false};
  std::atomic<bool> finished_{false};
  std::array<std::atomic<std::size_t>, 2> done_{};
  std::atomic<std::size_t> total_{0};
  std::function<void()> on_finished_;
  std::optional<Result<CompareResult>> result_;
  std::thread thread_;
  std::mutex wait_mutex_;
};

// Writes a trajectory as "timestamp x y theta" lines (%.9f s, %.6f m/rad), as `lidarmap-cli map
// --trajectory` does; written to a temporary name and renamed.
Status saveTrajectory(const std::vector<slam::TimedPose>& trajectory, const std::string& path);
// Writes relations as "t1 t2 x y z roll pitch yaw" lines (slam_score.py's RELATIONS).
Status saveRelations(const std::vector<slam::PoseRelation>& relations, const std::string& path);
// Writes a comparison into `directory` (created if missing): trajectory_a.txt, trajectory_b.txt,
// with ground truth relations.txt (all kinds) and relations.KIND.txt for each kind scored
// (`slam_score.py trajectory_a.txt relations.revisit.txt` scores A as the window does), and
// difference.txt ("t translation_m rotation_rad" per scan, t from the first scan). Each file is
// written to a temporary name and renamed.
Status saveCompareResult(const CompareResult& result, const std::string& directory);

}  // namespace lidarmap::session
