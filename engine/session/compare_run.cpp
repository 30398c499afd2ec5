#include "session/compare_run.h"

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>

#include "common/pending_file.h"
#include "io/recording_io.h"
#include "session/mapping_pipeline.h"

namespace lidarmap::session {
namespace {

struct RunOutcome {
  MapperRunResult result;
  std::string error;  // an exception's message; empty when fine
};

void runOne(int index, const io::Recording& rec, const CompareOptions& options,
            std::atomic<bool>& stop, RunOutcome& out) {
  const CompareConfig& c = options.configs[static_cast<std::size_t>(index)];
  MapperRunResult& r = out.result;
  r.label = c.label;
  r.mapper = c.mapper.name();
  try {
    // The pipeline `lidarmap-cli map` runs: no filters, costmap, detection or point cloud.
    PipelineOptions po;
    po.mappers = settingsFor(c.mapper);
    po.costmap = false;
    po.detect_objects = false;
    po.point_cloud = false;
    MappingPipeline pipeline(po);
    if (const Status v = pipeline.validate(); !v) {
      out.error = v.error();
      stop = true;
      return;
    }
    const std::size_t total = rec.scans.size();
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t every = std::max<std::size_t>(1, options.progress_every);
    std::size_t done = 0;
    for (const io::RecordedScan& s : rec.scans) {
      if (stop || (options.cancel && options.cancel->load())) break;
      pipeline.process(s.scan, s.odometry);
      ++done;
      if (options.progress && done % every == 0 && done < total &&
          !options.progress(index, done, total)) {
        stop = true;
      }
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const StampedPose& p : pipeline.trajectory()) r.trajectory.push_back({p.stamp, p.pose});
    r.scans = r.trajectory.size();
    r.scans_per_second = r.seconds > 0 ? r.scans / r.seconds : 0.0;
    const slam::Mapper& mapper = *pipeline.mapper();
    r.map = std::make_shared<const MapImage>(MapImage::fromGrid(mapper.map(), 1));
    r.stats = slam::formatCounters(mapper.counters());
    if (options.progress && !options.progress(index, r.scans, total)) stop = true;
  } catch (const std::exception& e) {
    out.error = e.what();
    stop = true;
  }
}

}  // namespace

Status validate(const CompareOptions& options) {
  for (std::size_t i = 0; i < options.configs.size(); ++i) {
    const CompareConfig& c = options.configs[i];
    const std::string side = c.label.empty() ? std::string(1, static_cast<char>('A' + i)) : c.label;
    const slam::MapperRegistry& registry = slam::MapperRegistry::global();
    if (c.mapper.empty() || !registry.find(c.mapper.name()))
      return Status::failure(side + ": unknown mapper '" + c.mapper.name() + "' (" +
                             registry.namesText() + ")");
    if (Status s = c.mapper.options().validate(); !s)
      return Status::failure(side + ": " + s.error());
  }
  if (Status s = slam::validate(options.relations); !s)
    return Status::failure("relations: " + s.error());
  if (!(options.relation_tol >= 0)) return Status::failure("relation_tol must be >= 0 s");
  return Status::success();
}

Result<CompareResult> compareMappers(const io::Recording& rec, const CompareOptions& options) {
  if (auto v = validate(options); !v) return Result<CompareResult>::failure(v.error());
  if (rec.scans.empty()) {
    return Result<CompareResult>::failure("the recording " + rec.path + " has no scans to map");
  }
  std::atomic<bool> stop{false};
  std::array<RunOutcome, 2> outcomes;
  {
    // One thread per configuration; each mapper is deterministic and touches only its own state.
    std::thread a(runOne, 0, std::cref(rec), std::cref(options), std::ref(stop),
                  std::ref(outcomes[0]));
    std::thread b(runOne, 1, std::cref(rec), std::cref(options), std::ref(stop),
                  std::ref(outcomes[1]));
    a.join();
    b.join();
  }
  for (std::size_t i = 0; i < 2; ++i) {
    if (!outcomes[i].error.empty()) {
      const std::string& label = options.configs[i].label;
      return Result<CompareResult>::failure(
          (label.empty() ? std::string(1, static_cast<char>('A' + i)) : label) +
          ": mapping failed: " + outcomes[i].error);
    }
  }
  CompareResult out;
  out.recording = rec.path;
  out.recording_scans = rec.scans.size();
  out.relation_options = options.relations;
  out.runs[0] = std::move(outcomes[0].result);
  out.runs[1] = std::move(outcomes[1].result);
  out.cancelled = out.runs[0].scans < rec.scans.size() || out.runs[1].scans < rec.scans.size();

  // Difference after aligning both trajectories at their first pose.
  const auto& ta = out.runs[0].trajectory;
  const auto& tb = out.runs[1].trajectory;
  const std::size_t n = std::min(ta.size(), tb.size());
  if (n > 0) {
    const Pose2D a0 = ta[0].pose.inverse(), b0 = tb[0].pose.inverse();
    out.difference.reserve(n);
    double sum_t = 0, sum_r = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Pose2D a = a0.compose(ta[k].pose), b = b0.compose(tb[k].pose);
      DifferenceSample d;
      d.stamp = ta[k].stamp - ta[0].stamp;
      d.translation = std::hypot(a.x - b.x, a.y - b.y);
      d.rotation = std::abs(normalizeAngle(a.theta - b.theta));
      sum_t += d.translation;
      sum_r += d.rotation;
      out.max_translation_difference = std::max(out.max_translation_difference, d.translation);
      out.max_rotation_difference = std::max(out.max_rotation_difference, d.rotation);
      out.difference.push_back(d);
    }
    out.mean_translation_difference = sum_t / n;
    out.mean_rotation_difference = sum_r / n;
  }

  for (const io::RecordedScan& s : rec.scans) {
    if (s.truth) out.ground_truth.push_back({s.scan.stamp, *s.truth});
  }
  out.has_ground_truth = out.ground_truth.size() >= 2;
  if (out.has_ground_truth) {
    out.relations = slam::makeRelations(out.ground_truth, options.relations, &out.revisit_stats);
    if (!out.relations.empty()) {
      for (auto& r : out.runs)
        r.error = slam::scoreRelationsByKind(r.trajectory, out.relations, options.relation_tol);
    }
  }
  return out;
}

CompareRun::CompareRun(std::string recording_path, CompareOptions options)
    : path_(std::move(recording_path)), options_(std::move(options)) {}

CompareRun::CompareRun(std::shared_ptr<const io::Recording> recording, CompareOptions options)
    : recording_(std::move(recording)), options_(std::move(options)) {}

CompareRun::~CompareRun() {
  cancel_ = true;
  wait();
}

void CompareRun::start(std::function<void()> on_finished) {
  on_finished_ = std::move(on_finished);
  thread_ = std::thread([this] { run(); });
}

void CompareRun::wait() {
  std::lock_guard<std::mutex> lock(wait_mutex_);
  if (thread_.joinable()) thread_.join();
}

CompareRun::Progress CompareRun::progress(int run) const {
  return {done_[static_cast<std::size_t>(run)].load(), total_.load()};
}

const Result<CompareResult>& CompareRun::result() const { return *result_; }

void CompareRun::run() {
  std::shared_ptr<const io::Recording> rec = recording_;
  try {
    if (!rec) {
      io::OpenOptions oo;
      oo.progress = [this](double) { return !cancel_.load(); };
      auto opened = io::openRecording(path_, oo);
      if (!opened) {
        result_.emplace(Result<CompareResult>::failure(cancel_ ? "cancelled while reading " + path_
                                                               : opened.error()));
      } else {
        rec = std::make_shared<const io::Recording>(std::move(opened).value());
      }
    }
    if (rec) {
      total_ = rec->scans.size();
      CompareOptions o = options_;
      auto user = options_.progress;
      o.progress = [this, user](int i, std::size_t done, std::size_t total) {
        done_[static_cast<std::size_t>(i)] = done;
        if (user && !user(i, done, total)) cancel_ = true;
        return !cancel_.load();
      };
      o.cancel = &cancel_;
      result_.emplace(compareMappers(*rec, o));
    }
  } catch (const std::exception& e) {
    result_.emplace(Result<CompareResult>::failure(std::string("comparison failed: ") + e.what()));
  }
  finished_ = true;
  if (on_finished_) on_finished_();
}

namespace {

Status writeLines(const std::string& path, const std::string& text) {
  PendingFile f;
  if (auto s = f.write(path, text); !s) return s;
  if (auto s = f.commit(); !s) return s;
  syncDirectory(std::filesystem::path(path).parent_path());
  return Status::success();
}

}  // namespace

Status saveTrajectory(const std::vector<slam::TimedPose>& trajectory, const std::string& path) {
  std::string text;
  text.reserve(trajectory.size() * 48);
  char buf[128];
  for (const auto& p : trajectory) {
    std::snprintf(buf, sizeof buf, "%.9f %.6f %.6f %.6f\n", p.stamp, p.pose.x, p.pose.y,
                  p.pose.theta);
    text += buf;
  }
  return writeLines(path, text);
}

Status saveRelations(const std::vector<slam::PoseRelation>& relations, const std::string& path) {
  return writeLines(path, slam::formatRelations(relations, 9));
}

Status saveCompareResult(const CompareResult& result, const std::string& directory) {
  const std::filesystem::path dir(directory);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::failure("cannot create " + directory + ": " + ec.message());
  Status s = saveTrajectory(result.runs[0].trajectory, (dir / "trajectory_a.txt").string());
  if (s) s = saveTrajectory(result.runs[1].trajectory, (dir / "trajectory_b.txt").string());
  if (s && result.has_ground_truth) {
    const std::string all = (dir / "relations.txt").string();
    s = saveRelations(result.relations, all);
    for (slam::RelationKind k : slam::kAllRelationKinds) {
      if (s && result.relation_options.has(k))
        s = saveRelations(slam::relationsOfKind(result.relations, k),
                          slam::relationPathForKind(all, k));
    }
  }
  if (s) {
    std::string text;
    text.reserve(result.difference.size() * 32);
    char buf[96];
    for (const auto& d : result.difference) {
      std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f\n", d.stamp, d.translation, d.rotation);
      text += buf;
    }
    s = writeLines((dir / "difference.txt").string(), text);
  }
  return s;
}

}  // namespace lidarmap::session
