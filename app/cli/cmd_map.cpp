// lidarmap-cli map | truth: mapping recordings, and the ground truth to score them against.
#include <sys/resource.h>
#include <memory>
#include <optional>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "cli_args.h"
#include "commands.h"
#include "common/pending_file.h"
#include "costmap/costmap_file.h"
#include "costmap/costmap_params.h"
#include "costmap/obstacle_layer.h"
#include "costmap/static_layer.h"
#include "io/map_file.h"
#include "io/pcd_file.h"
#include "io/recording_io.h"
#include "session/point_cloud_builder.h"
#include "slam/hector_mapper.h"
#include "slam/occupancy_grid.h"
#include "slam/particle_filter_mapper.h"
#include "slam/rbpf_odometry.h"
#include "slam/rbpf_options.h"
#include "slam/relation_error.h"
#include "slam/scan_matcher_odometry.h"

namespace lidarmap::cli {
namespace {

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux: kB
}

// Timestamps as in the input: CARMEN logs carry microseconds, bags nanoseconds.
void writeStamp(std::FILE* f, const io::Recording& rec, double t) {
  std::fprintf(f, rec.format == "carmen" ? "%.6f" : "%.9f", t);
}

void progress(std::size_t done, std::size_t total) {
  if (!isatty(2) || total == 0) return;
  const int width = 40;
  const int fill = static_cast<int>(width * done / total);
  std::fprintf(stderr, "\r[%.*s%*s] %3zu%% %zu/%zu scans", fill, "========================================",
               width - fill, "", done * 100 / total, done, total);
  if (done == total) std::fprintf(stderr, "\r%*s\r", width + 40, "");
  std::fflush(stderr);
}

// The known part of a grid (plus a margin) as a map_server map.
io::OccupancyMap toMap(const slam::OccupancyGrid& g) {
  const auto pct = g.toPercent();
  int i0 = g.width(), j0 = g.height(), i1 = -1, j1 = -1;
  for (int j = 0; j < g.height(); ++j) {
    for (int i = 0; i < g.width(); ++i) {
      if (pct[static_cast<std::size_t>(j) * g.width() + i] >= 0) {
        i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j), j1 = std::max(j1, j);
      }
    }
  }
  io::OccupancyMap m;
  m.resolution = g.resolution();
  if (i1 < 0) {
    m.width = m.height = 1;
    m.data = {-1};
    m.origin_x = g.originX();
    m.origin_y = g.originY();
    return m;
  }
  const int margin = 5;
  i0 = std::max(0, i0 - margin), j0 = std::max(0, j0 - margin);
  i1 = std::min(g.width() - 1, i1 + margin), j1 = std::min(g.height() - 1, j1 + margin);
  m.width = i1 - i0 + 1;
  m.height = j1 - j0 + 1;
  m.origin_x = g.originX() + i0 * g.resolution();
  m.origin_y = g.originY() + j0 * g.resolution();
  m.data.resize(static_cast<std::size_t>(m.width) * m.height);
  for (int j = 0; j < m.height; ++j) {
    for (int i = 0; i < m.width; ++i) {
      m.data[static_cast<std::size_t>(j) * m.width + i] = pct[static_cast<std::size_t>(j + j0) * g.width() + (i + i0)];
    }
  }
  return m;
}

}  // namespace

int runMap(const std::vector<std::string>& argv) {
  Args a(argv, {"input", "mapper", "options", "resolution", "map", "trajectory", "topic", "mode", "image-format",
                "costmap", "costmap-options", "particles", "odometry-source", "pcd", "pcd-z-per-second",
                "pcd-voxel"},
         {"use-odometry"});
  if (a.help() || !a.has("input")) {
    std::printf(
        "usage: lidarmap-cli map --input REC [--mapper hector|rbpf|odometry] [--options FILE.yaml] [--resolution R]\n"
        "                        [--particles N] [--odometry-source wheel|wheel+hector|wheel+laser|laser|laser+wheel]\n"
        "                        [--map OUT.yaml] [--trajectory OUT.txt] [--use-odometry] [--topic T]\n"
        "                        [--mode trinary|scale|raw] [--image-format pgm|png]\n"
        "                        [--costmap DIR [--costmap-options COSTMAP_PARAMS.yaml]]\n"
        "                        [--pcd OUT.pcd [--pcd-z-per-second V] [--pcd-voxel S]]\n"
        "Maps a recording (ROS 1 bag or CARMEN log) and writes a map_server map (pgm + yaml) and the\n"
        "trajectory, one line per scan: 'timestamp x y theta' (s, m, rad; timestamps as in the input).\n"
        "Options files use hector_mapping's parameter names (map_resolution, map_multi_res_levels,\n"
        "update_factor_free, update_factor_occupied, map_update_distance_thresh, ...); with\n"
        "--mapper odometry (laser odometry alone, for comparison) laser_scan_matcher's (kf_dist_linear,\n"
        "kf_dist_angular, max_iterations, ...); with --mapper rbpf (the gmapping-style particle filter)\n"
        "gmapping's (particles, delta, sigma, srr, srt, str, stt, linearUpdate, resampleThreshold, ...).\n"
        "--odometry-source: what the particle filter runs on; by default (auto) the recording's wheel\n"
        "odometry drives its motion model and a Hector tracker gives the poses between its updates\n"
        "(wheel+hector; wheel+laser: the keyframe scan matcher instead); without wheel odometry laser\n"
        "odometry alone (laser). laser+wheel: the scan matcher seeded with the wheels as the motion.\n"
        "--costmap DIR also writes the layered costmap of the final map (static layer), the last scan\n"
        "(obstacle layer) and the inflation, as raw-cost PGM + YAML and PNG (lab robot by default).\n"
        "--pcd writes the registered scans as a binary PCD point cloud (fields x y z intensity time,\n"
        "map frame; z = V m per second of time, 0.05 by default, 0 = flat; one point per S m voxel,\n"
        "0.05 by default), as the GUI's 3D View shows it.\n"
        "Ends with a line 'RESULT scans=... seconds=... scans_per_s=... map_cells=WxH resolution=...\n"
        "peak_rss_mb=... poor_matches=... recoveries=...' for scripts (rbpf: particles=...\n"
        "resamplings=... updates=... odometry=... wheel_fallbacks=... map_memory_mb=...).\n");
    if (!a.help()) throw UsageError("--input is required");
    return 0;
  }
  const std::string mapper = a.get("mapper", "hector");
  if (mapper != "hector" && mapper != "odometry" && mapper != "rbpf") {
    throw UsageError("--mapper must be hector, rbpf or odometry");
  }
  slam::HectorOptions opts;
  slam::ScanMatcherOdometryOptions odo_opts;
  slam::RbpfOptions pf_opts;
  if (a.has("options") && mapper == "rbpf") {
    auto o = slam::loadRbpfOptions(a.get("options"));
    if (!o) {
      std::fprintf(stderr, "lidarmap-cli map: %s\n", o.error().c_str());
      return 1;
    }
    pf_opts = *o;
  } else if (a.has("options") && mapper == "odometry") {
    auto o = slam::loadScanMatcherOdometryOptions(a.get("options"));
    if (!o) {
      std::fprintf(stderr, "lidarmap-cli map: %s\n", o.error().c_str());
      return 1;
    }
    odo_opts = *o;
  } else if (a.has("options")) {
    auto o = slam::loadHectorOptions(a.get("options"));
    if (!o) {
      std::fprintf(stderr, "lidarmap-cli map: %s\n", o.error().c_str());
      return 1;
    }
    opts = *o;
  }
  if (a.has("resolution")) opts.map_resolution = a.getDouble("resolution", 0.05, 0.02, 0.2);
  if (a.has("resolution")) pf_opts.delta = opts.map_resolution;
  if (a.has("particles")) pf_opts.particles = static_cast<int>(a.getInt("particles", 30, 1, 1000));
  // rbpf's odometry (slam::RbpfOdometry): by default the wheels for the motion model and a Hector
  // tracker for the poses between updates where the recording has wheel odometry, else laser.
  const auto odo_kind = slam::parseRbpfOdometrySource(a.get("odometry-source", "auto"));
  if (!odo_kind) throw UsageError("--odometry-source must be wheel, laser, laser+wheel, wheel+laser or wheel+hector");
  if (a.has("use-odometry")) opts.use_odometry = true;
  if (auto v = slam::validate(opts); !v) throw UsageError(v.error());
  io::MapSaveOptions save;
  if (a.has("mode")) {
    const std::string m = a.get("mode");
    if (m == "trinary") save.mode = io::MapMode::kTrinary;
    else if (m == "scale") save.mode = io::MapMode::kScale;
    else if (m == "raw") save.mode = io::MapMode::kRaw;
    else throw UsageError("--mode must be trinary, scale or raw");
  }
  save.image_format = a.get("image-format", "pgm");
  if (save.image_format != "pgm" && save.image_format != "png") throw UsageError("--image-format must be pgm or png");

  io::OpenOptions oo;
  oo.scan_topic = a.get("topic");
  auto rec = io::openRecording(a.get("input"), oo);
  if (!rec) {
    std::fprintf(stderr, "lidarmap-cli map: %s\n", rec.error().c_str());
    return 1;
  }
  if (opts.use_odometry && std::none_of(rec->scans.begin(), rec->scans.end(), [](auto& s) { return s.odometry.has_value(); })) {
    std::fprintf(stderr, "lidarmap-cli map: warning: --use-odometry, but the recording has no odometry\n");
  }
  std::FILE* traj = nullptr;
  if (a.has("trajectory")) {
    traj = std::fopen(a.get("trajectory").c_str(), "w");
    if (!traj) {
      std::fprintf(stderr, "lidarmap-cli map: cannot write %s\n", a.get("trajectory").c_str());
      return 1;
    }
  }
  installSignalHandlers();
  // hector: the Hector-style mapper. odometry: laser odometry alone (keyframe ICP), its scans
  // integrated into a grid at the odometry poses, to compare.
  std::unique_ptr<slam::HectorMapper> hector;
  std::unique_ptr<slam::ScanMatcherOdometry> odo;
  std::unique_ptr<slam::OccupancyGrid> odo_grid;
  std::unique_ptr<slam::ParticleFilterMapper> pf;
  std::unique_ptr<slam::RbpfOdometry> pf_odo;
  if (mapper == "rbpf") {
    const bool has_wheel = std::any_of(rec->scans.begin(), rec->scans.end(), [](auto& s) { return s.odometry.has_value(); });
    if ((*odo_kind == slam::RbpfOdometrySource::kWheel || *odo_kind == slam::RbpfOdometrySource::kLaserOnWheel ||
         *odo_kind == slam::RbpfOdometrySource::kWheelLaser || *odo_kind == slam::RbpfOdometrySource::kWheelHector) &&
        !has_wheel) {
      std::fprintf(stderr, "lidarmap-cli map: the recording has no wheel odometry; use --odometry-source laser\n");
      return 1;
    }
    pf = std::make_unique<slam::ParticleFilterMapper>(pf_opts);
    pf_odo = std::make_unique<slam::RbpfOdometry>(*odo_kind, odo_opts);
  } else if (mapper == "hector") {
    hector = std::make_unique<slam::HectorMapper>(opts);
  } else {
    odo = std::make_unique<slam::ScanMatcherOdometry>(odo_opts);
    slam::GridUpdateOptions g;
    g.update_factor_free = opts.update_factor_free;
    g.update_factor_occupied = opts.update_factor_occupied;
    odo_grid = std::make_unique<slam::OccupancyGrid>(opts.map_resolution, 20.0, g);
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t done = 0;
  const std::size_t total = rec->scans.size();
  std::optional<Pose2D> last_odom, last_update;
  std::vector<Pose2D> scan_poses;  // for --pcd
  for (const auto& s : rec->scans) {
    if (interrupted()) break;
    Pose2D p;
    if (pf) {
      const Pose2D motion = pf_odo->process(s.scan, s.odometry);
      p = pf->process(s.scan, motion, pf_odo->localPose());
    } else if (hector) {
      p = hector->process(s.scan, s.odometry);
    } else {
      std::optional<Pose2D> prior;
      if (opts.use_odometry && s.odometry && last_odom) prior = last_odom->inverse().compose(*s.odometry);
      p = odo->process(s.scan, prior);
      if (!last_update || std::hypot(p.x - last_update->x, p.y - last_update->y) >= opts.map_update_distance_thresh ||
          std::abs(normalizeAngle(p.theta - last_update->theta)) >= opts.map_update_angle_thresh) {
        odo_grid->update(s.scan, p, opts.laser_min_dist, opts.laser_max_dist);
        last_update = p;
      }
    }
    if (s.odometry) last_odom = s.odometry;
    if (a.has("pcd")) scan_poses.push_back(p);
    if (traj && !pf) {
      writeStamp(traj, *rec, s.scan.stamp);
      std::fprintf(traj, " %.6f %.6f %.6f\n", p.x, p.y, p.theta);
    }
    if (++done % 50 == 0 || done == total) progress(done, total);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (traj && pf) {
    // The best particle's history: its poses at every scan, as corrected by later updates.
    const std::vector<Pose2D> t = pf->trajectory();
    for (std::size_t i = 0; i < t.size() && i < rec->scans.size(); ++i) {
      writeStamp(traj, *rec, rec->scans[i].scan.stamp);
      std::fprintf(traj, " %.6f %.6f %.6f\n", t[i].x, t[i].y, t[i].theta);
    }
  }
  if (traj) std::fclose(traj);
  std::unique_ptr<slam::OccupancyGrid> pf_grid;
  if (pf) pf_grid = std::make_unique<slam::OccupancyGrid>(pf->map().toOccupancyGrid());
  const io::OccupancyMap map = toMap(pf ? *pf_grid : hector ? hector->map(0) : *odo_grid);
  if (a.has("map")) {
    if (auto st = io::saveMap(map, a.get("map"), save); !st) {
      std::fprintf(stderr, "lidarmap-cli map: %s\n", st.error().c_str());
      return 1;
    }
  }
  if (a.has("costmap")) {
    costmap::CostmapParams cp = costmap::labRobotCostmapParams();
    if (a.has("costmap-options")) {
      auto p = costmap::loadCostmapParams(a.get("costmap-options"));
      if (!p) {
        std::fprintf(stderr, "lidarmap-cli map: %s\n", p.error().c_str());
        return 1;
      }
      cp = p->params;
    }
    cp.costmap.rolling_window = false;
    auto layered = costmap::buildLayeredCostmap(cp);
    if (auto* st = dynamic_cast<costmap::StaticLayer*>(layered->layer("static"))) {
      if (auto s = st->setMap(map); !s) {
        std::fprintf(stderr, "lidarmap-cli map: costmap: %s\n", s.error().c_str());
        return 1;
      }
    }
    const std::vector<Pose2D> pf_traj = pf ? pf->trajectory() : std::vector<Pose2D>{};
    const Pose2D last_pose = pf ? (pf_traj.empty() ? Pose2D{} : pf_traj.back()) : hector ? hector->pose() : odo->pose();
    if (auto* obs = dynamic_cast<costmap::ObstacleLayer*>(layered->layer("obstacle")); obs && !rec->scans.empty()) {
      obs->addScan(rec->scans[done > 0 ? done - 1 : 0].scan, last_pose);
    }
    layered->updateMap(last_pose.x, last_pose.y, last_pose.theta);
    std::error_code ec;
    std::filesystem::create_directories(a.get("costmap"), ec);
    if (auto s = costmap::exportCostmapLayers(*layered, a.get("costmap")); !s) {
      std::fprintf(stderr, "lidarmap-cli map: costmap: %s\n", s.error().c_str());
      return 1;
    }
  }
  if (a.has("pcd")) {
    session::PointCloudOptions co;
    co.z_per_second = a.getDouble("pcd-z-per-second", co.z_per_second, 0.0, 100.0);
    co.voxel_size = a.getDouble("pcd-voxel", co.voxel_size, 0.0, 10.0);
    if (auto v = session::validate(co); !v) throw UsageError("--pcd: " + v.error());
    // The particle filter's best history is corrected by later updates: use it.
    if (pf) scan_poses = pf->trajectory();
    session::PointCloudBuilder cloud(co);
    for (std::size_t i = 0; i < scan_poses.size() && i < rec->scans.size(); ++i)
      cloud.add(rec->scans[i].scan, scan_poses[i]);
    if (auto st = io::writePcd(a.get("pcd"), cloud.cloud()); !st) {
      std::fprintf(stderr, "lidarmap-cli map: %s\n", st.error().c_str());
      return 1;
    }
    std::printf("point cloud: %zu points (%llu merged, %llu dropped) written to %s\n",
                cloud.cloud().size(), static_cast<unsigned long long>(cloud.cloud().merged),
                static_cast<unsigned long long>(cloud.cloud().dropped), a.get("pcd").c_str());
  }
  std::printf("RESULT mapper=%s scans=%zu seconds=%.3f scans_per_s=%.0f map_cells=%dx%d resolution=%g peak_rss_mb=%.0f",
              mapper.c_str(), done, seconds, seconds > 0 ? done / seconds : 0.0, map.width, map.height,
              opts.map_resolution, peakRssMb());
  if (pf) {
    const auto& st = pf->stats();
    std::printf(" particles=%d resamplings=%llu updates=%llu odometry=%s wheel_fallbacks=%llu map_memory_mb=%.1f",
                pf_opts.particles, static_cast<unsigned long long>(st.resamplings),
                static_cast<unsigned long long>(st.updates), pf_odo->describe().c_str(),
                static_cast<unsigned long long>(pf_odo->wheelFallbacks()), pf->memoryBytes() / 1048576.0);
  } else if (hector) {
    const auto& st = hector->stats();
    std::printf(" map_updates=%llu poor_matches=%llu recoveries=%llu unobservable=%llu",
                static_cast<unsigned long long>(st.map_updates), static_cast<unsigned long long>(st.poor_matches),
                static_cast<unsigned long long>(st.recoveries),
                static_cast<unsigned long long>(st.unobservable));
  } else {
    const auto& st = odo->stats();
    std::printf(" keyframes=%llu failed=%llu not_converged=%llu", static_cast<unsigned long long>(st.keyframes),
                static_cast<unsigned long long>(st.failed), static_cast<unsigned long long>(st.not_converged));
  }
  std::printf("\n");
  return interrupted() ? 130 : 0;
}

int runTruth(const std::vector<std::string>& argv) {
  Args a(argv,
         {"input", "trajectory", "relations", "step", "random", "revisit-radius", "revisit-min-gap",
          "seed", "kinds", "topic"},
         {"odometry"});
  if (a.help() || !a.has("input") || (!a.has("trajectory") && !a.has("relations"))) {
    std::printf(
        "usage: lidarmap-cli truth --input REC [--trajectory GT.txt] [--relations OUT.rel] "
        "[--odometry]\n"
        "                          [--kinds consecutive,random,revisit] [--step S] [--random N]\n"
        "                          [--revisit-radius R] [--revisit-min-gap S] [--seed N]\n"
        "Writes a recording's ground truth (simulator recordings) as a trajectory 'timestamp x y "
        "theta'\n"
        "and as Kuemmerle relations 't1 t2 x y z roll pitch yaw' for "
        "../shared/tools/slam_score.py:\n"
        "  consecutive  poses S s apart, one after the other (default 1.0): local tracking;\n"
        "  random       N pairs of scans drawn uniformly over the run (default: as many as the\n"
        "               consecutive ones; --seed N, default 1): drift over any separation;\n"
        "  revisit      pairs of scans whose true positions are within R m (default 1.0) and more\n"
        "               than S s apart (default 30), spread over the places where the run comes "
        "back,\n"
        "               at most as many as the consecutive ones: loop closure. A run that never\n"
        "               comes back has none.\n"
        "OUT.rel gets the kinds asked for (default all three), and each kind goes into its own "
        "file\n"
        "next to it (OUT.consecutive.rel, OUT.random.rel, OUT.revisit.rel). '--kinds consecutive'\n"
        "writes the relations of earlier versions. --odometry writes the odometry instead of the\n"
        "truth as the trajectory (to score raw odometry).\n");
    if (!a.help()) throw UsageError("--input and --trajectory or --relations are required");
    return 0;
  }
  slam::RelationOptions ro;
  ro.step = a.getDouble("step", ro.step, 0.01, 1e6);
  if (a.has("random"))
    ro.random_count = static_cast<std::size_t>(a.getInt("random", 0, 0, 100000000));
  ro.revisit_radius = a.getDouble("revisit-radius", ro.revisit_radius, 1e-3, 1e3);
  ro.revisit_min_gap = a.getDouble("revisit-min-gap", ro.revisit_min_gap, 0.0, 1e6);
  ro.seed = static_cast<std::uint64_t>(
      a.getInt("seed", static_cast<long>(ro.seed), 0, std::numeric_limits<long>::max()));
  if (a.has("kinds")) {
    ro.kinds.clear();
    std::string list = a.get("kinds");
    for (std::size_t pos = 0; pos <= list.size();) {
      const std::size_t comma = std::min(list.find(',', pos), list.size());
      auto kind = slam::parseRelationKind(list.substr(pos, comma - pos));
      if (!kind) throw UsageError("--kinds: " + kind.error());
      if (!ro.has(*kind)) ro.kinds.push_back(*kind);
      pos = comma + 1;
    }
  }
  io::OpenOptions oo;
  oo.scan_topic = a.get("topic");
  auto rec = io::openRecording(a.get("input"), oo);
  if (!rec) {
    std::fprintf(stderr, "lidarmap-cli truth: %s\n", rec.error().c_str());
    return 1;
  }
  const bool odom = a.has("odometry");
  std::vector<std::pair<double, Pose2D>> poses;
  for (const auto& s : rec->scans) {
    const auto& p = odom ? s.odometry : s.truth;
    if (p) poses.push_back({s.scan.stamp, *p});
  }
  if (poses.empty()) {
    std::fprintf(stderr, "lidarmap-cli truth: the recording has no %s\n", odom ? "odometry" : "ground truth");
    return 1;
  }
  if (a.has("trajectory")) {
    std::FILE* f = std::fopen(a.get("trajectory").c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "lidarmap-cli truth: cannot write %s\n", a.get("trajectory").c_str());
      return 1;
    }
    for (const auto& [t, p] : poses) {
      writeStamp(f, *rec, t);
      std::fprintf(f, " %.6f %.6f %.6f\n", p.x, p.y, p.theta);
    }
    std::fclose(f);
  }
  if (a.has("relations")) {
    // The GUI's Compare window and `compare` score with the same relations (slam::makeRelations).
    std::vector<slam::TimedPose> truth;
    truth.reserve(poses.size());
    for (const auto& [t, p] : poses) truth.push_back({t, p});
    slam::RevisitStats revisits;
    const std::vector<slam::PoseRelation> relations = slam::makeRelations(truth, ro, &revisits);
    const int decimals = rec->format == "carmen" ? 6 : 9;  // stamps as in the input
    const std::string out = a.get("relations");
    // Each kind's file, then the one with all of them; each written to a temporary name first.
    for (slam::RelationKind k : slam::kAllRelationKinds) {
      if (!ro.has(k)) continue;
      const std::vector<slam::PoseRelation> of_kind = slam::relationsOfKind(relations, k);
      const std::string path = slam::relationPathForKind(out, k);
      PendingFile f;
      if (Status s = f.write(path, slam::formatRelations(of_kind, decimals));
          !s || !(s = f.commit())) {
        std::fprintf(stderr, "lidarmap-cli truth: cannot write %s: %s\n", path.c_str(),
                     s.error().c_str());
        return 1;
      }
      std::printf("wrote %zu %s relations ", of_kind.size(), slam::relationKindName(k));
      switch (k) {
        case slam::RelationKind::kConsecutive:
          std::printf("%.2f s apart", ro.step);
          break;
        case slam::RelationKind::kRandom:
          std::printf("(pairs of scans drawn uniformly, seed %llu)",
                      static_cast<unsigned long long>(ro.seed));
          break;
        case slam::RelationKind::kRevisit:
          std::printf("(within %.2f m, more than %.1f s apart: ", ro.revisit_radius,
                      ro.revisit_min_gap);
          if (revisits.candidates == 0) {
            std::printf("the run never comes back to a place)");
          } else {
            std::printf("%zu candidate pairs at %zu places)", revisits.candidates, revisits.places);
          }
          break;
      }
      std::printf(" to %s\n", path.c_str());
    }
    PendingFile f;
    if (Status s = f.write(out, slam::formatRelations(relations, decimals));
        !s || !(s = f.commit())) {
      std::fprintf(stderr, "lidarmap-cli truth: cannot write %s: %s\n", out.c_str(),
                   s.error().c_str());
      return 1;
    }
    std::printf("wrote %zu relations to %s\n", relations.size(), out.c_str());
  }
  return 0;
}

}  // namespace lidarmap::cli
