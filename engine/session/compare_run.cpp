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
#include "slam/hector_mapper.h"
#include "slam/occupancy_grid.h"
#include "slam/particle_filter_mapper.h"
#include "slam/rbpf_odometry.h"
#include "slam/scan_matcher_odometry.h"

namespace lidarmap::session {
namespace {

// One configuration's mapper, fed one recorded scan at a time, as `lidarmap-cli map` runs it.
class ConfiguredMapper {
 public:
  explicit ConfiguredMapper(const MapperConfig& c) : config_(c) {
    switch (c.kind) {
      case ComparedMapper::kHector:
        hector_ = std::make_unique<slam::HectorMapper>(c.hector);
        break;
      case ComparedMapper::kRbpf:
        // As the CLI's --odometry-source auto: laser odometry, on top of the wheel odometry
        // where the recording has it.
        pf_ = std::make_unique<slam::ParticleFilterMapper>(c.rbpf);
        pf_odo_ = std::make_unique<slam::RbpfOdometry>(slam::RbpfOdometrySource::kAuto, c.odometry);
        break;
      case ComparedMapper::kOdometry: {
        odo_ = std::make_unique<slam::ScanMatcherOdometry>(c.odometry);
        slam::GridUpdateOptions g;
        g.update_factor_free = c.hector.update_factor_free;
        g.update_factor_occupied = c.hector.update_factor_occupied;
        grid_ = std::make_unique<slam::OccupancyGrid>(c.hector.map_resolution, 20.0, g);
        break;
      }
    }
  }

  Pose2D process(const io::RecordedScan& s) {
    Pose2D p;
    if (pf_) {
      const Pose2D motion = pf_odo_->process(s.scan, s.odometry);
      p = pf_->process(s.scan, motion, pf_odo_->localPose());
    } else if (hector_) {
      p = hector_->process(s.scan, s.odometry);
    } else {
      const slam::HectorOptions& h = config_.hector;
      std::optional<Pose2D> prior;
      if (h.use_odometry && s.odometry && last_odom_)
        prior = last_odom_->inverse().compose(*s.odometry);
      p = odo_->process(s.scan, prior);
      if (!last_update_ ||
          std::hypot(p.x - last_update_->x, p.y - last_update_->y) >=
              h.map_update_distance_thresh ||
          std::abs(normalizeAngle(p.theta - last_update_->theta)) >= h.map_update_angle_thresh) {
        grid_->update(s.scan, p, h.laser_min_dist, h.laser_max_dist);
        last_update_ = p;
      }
    }
    if (s.odometry) last_odom_ = s.odometry;
    return p;
  }

  // The particle filter's best particle's history replaces the poses returned per scan (later
  // updates correct it); the others keep them.
  void finishTrajectory(std::vector<slam::TimedPose>& traj) const {
    if (!pf_) return;
    const std::vector<Pose2D> t = pf_->trajectory();
    for (std::size_t i = 0; i < t.size() && i < traj.size(); ++i) traj[i].pose = t[i];
  }

  std::shared_ptr<const MapImage> map() const {
    if (pf_)
      return std::make_shared<const MapImage>(MapImage::fromGrid(pf_->map().toOccupancyGrid(), 1));
    if (hector_) return std::make_shared<const MapImage>(MapImage::fromGrid(hector_->map(0), 1));
    return std::make_shared<const MapImage>(MapImage::fromGrid(*grid_, 1));
  }

  std::string stats() const {
    char buf[256];
    if (pf_) {
      const auto& st = pf_->stats();
      std::snprintf(buf, sizeof buf,
                    "particles=%d updates=%" PRIu64 " resamplings=%" PRIu64 " odometry=%s",
                    config_.rbpf.particles, st.updates, st.resamplings, pf_odo_->describe().c_str());
    } else if (hector_) {
      const auto& st = hector_->stats();
      std::snprintf(buf, sizeof buf,
                    "map_updates=%" PRIu64 " poor_matches=%" PRIu64 " recoveries=%" PRIu64,
                    st.map_updates, st.poor_matches, st.recoveries);
    } else {
      const auto& st = odo_->stats();
      std::snprintf(buf, sizeof buf,
                    "keyframes=%" PRIu64 " failed=%" PRIu64 " not_converged=%" PRIu64, st.keyframes,
                    st.failed, st.not_converged);
    }
    return buf;
  }

 private:
  const MapperConfig config_;
  std::unique_ptr<slam::HectorMapper> hector_;
  std::unique_ptr<slam::ParticleFilterMapper> pf_;
  std::unique_ptr<slam::RbpfOdometry> pf_odo_;
  std::unique_ptr<slam::ScanMatcherOdometry> odo_;
  std::unique_ptr<slam::OccupancyGrid> grid_;
  std::optional<Pose2D> last_odom_, last_update_;
};

struct RunOutcome {
  MapperRunResult result;
  std::string error;  // an exception's message; empty when fine
};

void runOne(int index, const io::Recording& rec, const CompareOptions& options,
            std::atomic<bool>& stop, RunOutcome& out) {
  const MapperConfig& c = options.configs[static_cast<std::size_t>(index)];
  MapperRunResult& r = out.result;
  r.label = c.label;
  r.kind = c.kind;
  try {
    ConfiguredMapper mapper(c);
    const std::size_t total = rec.scans.size();
    r.trajectory.reserve(total);
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t every = std::max<std::size_t>(1, options.progress_every);
    for (const io::RecordedScan& s : rec.scans) {
      if (stop || (options.cancel && options.cancel->load())) break;
      r.trajectory.push_back({s.scan.stamp, mapper.process(s)});
      const std::size_t done = r.trajectory.size();
      if (options.progress && done % every == 0 && done < total &&
          !options.progress(index, done, total)) {
        stop = true;
      }
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.scans = r.trajectory.size();
    r.scans_per_second = r.seconds > 0 ? r.scans / r.seconds : 0.0;
    mapper.finishTrajectory(r.trajectory);
    r.map = mapper.map();
    r.stats = mapper.stats();
    if (options.progress && !options.progress(index, r.scans, total)) stop = true;
  } catch (const std::exception& e) {
    out.error = e.what();
    stop = true;
  }
}

}  // namespace

const char* comparedMapperName(ComparedMapper kind) {
  switch (kind) {
    case ComparedMapper::kHector:
      return "hector";
    case ComparedMapper::kRbpf:
      return "rbpf";
    case ComparedMapper::kOdometry:
      return "odometry";
  }
  return "?";
}

Result<ComparedMapper> parseComparedMapper(const std::string& name) {
  if (name == "hector") return ComparedMapper::kHector;
  if (name == "rbpf") return ComparedMapper::kRbpf;
  if (name == "odometry") return ComparedMapper::kOdometry;
  return Result<ComparedMapper>::failure("unknown mapper '" + name + "' (hector, rbpf or odometry)");
}

Status loadMapperOptions(MapperConfig& config, const std::string& yaml_path) {
  if (yaml_path.empty()) return Status::success();
  switch (config.kind) {
    case ComparedMapper::kHector: {
      auto o = slam::loadHectorOptions(yaml_path);
      if (!o) return Status::failure(o.error());
      config.hector = *o;
      break;
    }
    case ComparedMapper::kRbpf: {
      auto o = slam::loadRbpfOptions(yaml_path);
      if (!o) return Status::failure(o.error());
      config.rbpf = *o;
      break;
    }
    case ComparedMapper::kOdometry: {
      auto o = slam::loadScanMatcherOdometryOptions(yaml_path);
      if (!o) return Status::failure(o.error());
      config.odometry = *o;
      break;
    }
  }
  return Status::success();
}

void setMapResolution(MapperConfig& config, double resolution) {
  config.hector.map_resolution = resolution;
  config.rbpf.delta = resolution;
}

double mapResolution(const MapperConfig& config) {
  return config.kind == ComparedMapper::kRbpf ? config.rbpf.delta : config.hector.map_resolution;
}

Status validate(const CompareOptions& options) {
  for (std::size_t i = 0; i < options.configs.size(); ++i) {
    const MapperConfig& c = options.configs[i];
    const std::string side = c.label.empty() ? std::string(1, static_cast<char>('A' + i)) : c.label;
    Status s = slam::validate(c.hector);
    if (s && (c.kind == ComparedMapper::kOdometry || c.kind == ComparedMapper::kRbpf))
      s = slam::validate(c.odometry);
    if (s && c.kind == ComparedMapper::kRbpf) s = slam::validate(c.rbpf);
    if (!s) return Status::failure(side + ": " + s.error());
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
