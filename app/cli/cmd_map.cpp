// lidarmap-cli map | truth: mapping recordings, and the ground truth to score them against.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>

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
#include "mapper_flags.h"
#include "session/mapping_pipeline.h"
#include "session/point_cloud_builder.h"
#include "slam/mapper_registry.h"
#include "slam/relation_error.h"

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

}  // namespace

int runMap(const std::vector<std::string>& argv) {
  Args a(argv, {"input", "mapper", "options", "range-offset", "resolution", "map", "trajectory",
                "topic", "mode", "image-format", "costmap", "costmap-options", "particles", "odometry-source", "pcd", "pcd-z-per-second",
                "pcd-voxel"},
         {"use-odometry"});
  const slam::MapperRegistry& registry = slam::MapperRegistry::global();
  if (a.help() || !a.has("input")) {
    std::printf(
        "usage: lidarmap-cli map --input REC [--mapper NAME] [--options FILE.yaml]\n"
        "                        [--resolution R] [--particles N] [--range-offset auto|M]\n"
        "                        [--odometry-source auto|wheel|wheel+hector|wheel+laser|laser|laser+wheel]\n"
        "                        [--map OUT.yaml] [--trajectory OUT.txt] [--use-odometry]\n"
        "                        [--topic T] [--mode trinary|scale|raw] [--image-format pgm|png]\n"
        "                        [--costmap DIR [--costmap-options COSTMAP_PARAMS.yaml]]\n"
        "                        [--pcd OUT.pcd [--pcd-z-per-second V] [--pcd-voxel S]]\n"
        "Maps a recording (ROS 2 or ROS 1 bag, or CARMEN log) as the window does (the same mapping\n"
        "pipeline) and writes a map_server map (pgm + yaml) and the trajectory, one line per\n"
        "scan: 'timestamp x y theta' (s, m, rad; timestamps as in the input). The mappers\n"
        "(--mapper, default hector) and the parameter names of their --options files:\n");
    for (const slam::MapperType* t : registry.types()) {
      std::printf("  %-9s %s\n            (options: %s's names)\n", t->name.c_str(),
                  t->description.c_str(), t->options_file.c_str());
    }
    std::printf(
        "--resolution sets the map cells of any mapper; --particles N, --odometry-source S and\n"
        "--use-odometry set the mapper's options particles, odometry_source and use_odometry\n"
        "(an error for a mapper without it). rbpf's odometry_source: what the particle filter\n"
        "runs on; by default (auto) the recording's wheel odometry drives its motion model and a\n"
        "Hector tracker gives the poses between its updates (wheel+hector; wheel+laser: the\n"
        "keyframe scan matcher instead); without wheel odometry laser odometry alone (laser);\n"
        "laser+wheel: the scan matcher seeded with the wheels as the motion.\n"
        "--range-offset: the scanner's systematic range error, subtracted from every reading\n"
        "before the mapper: auto (the default) estimates it from the bend it gives straight\n"
        "walls (0 until the estimate is ready); M (m, e.g. the mean error of `rmse` against a\n"
        "wall at a known distance, 0 = none) subtracts M. RESULT prints range_offset_mm=.\n"
        "--costmap DIR also writes the layered costmap of the final map (static layer), the\n"
        "last scan (obstacle layer) and the inflation, as raw-cost PGM + YAML and PNG (lab\n"
        "robot by default).\n"
        "--pcd writes the registered scans as a binary PCD point cloud (fields x y z intensity\n"
        "time, map frame; z = V m per second of time, 0.05 by default, 0 = flat; one point per\n"
        "S m voxel, 0.05 by default), as the GUI's 3D View shows it.\n"
        "Ends with a line 'RESULT mapper=... scans=... seconds=... scans_per_s=...\n"
        "map_cells=WxH resolution=... peak_rss_mb=...' and the mapper's counters for scripts\n"
        "(hector: map_updates=... poor_matches=... recoveries=... unobservable=...; rbpf:\n"
        "particles=... resamplings=... updates=... odometry=... wheel_fallbacks=...\n"
        "map_memory_mb=...; odometry: keyframes=... failed=... not_converged=...).\n");
    if (!a.help()) throw UsageError("--input is required");
    return 0;
  }
  const std::string mapper = a.get("mapper", "hector");
  Result<slam::MapperConfig> config = registry.defaults(mapper);
  if (!config) throw UsageError("--mapper: " + config.error());
  if (a.has("options")) {
    if (Status s = config->options().load(a.get("options")); !s) {
      std::fprintf(stderr, "lidarmap-cli map: %s\n", s.error().c_str());
      return 1;
    }
  }
  if (a.has("resolution"))
    config->options().setResolution(a.getDouble("resolution", 0.05, 0.02, 0.2));
  if (a.has("particles"))
    setMapperOption(*config, "particles", "particles",
                    static_cast<double>(a.getInt("particles", 30, 1, 1000)));
  if (a.has("odometry-source"))
    setMapperOption(*config, "odometry-source", "odometry_source", a.get("odometry-source"));
  if (a.has("use-odometry")) setMapperOption(*config, "use-odometry", "use_odometry", 1.0);
  if (auto v = config->options().validate(); !v) throw UsageError(v.error());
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
  const bool has_odometry = std::any_of(rec->scans.begin(), rec->scans.end(),
                                        [](auto& s) { return s.odometry.has_value(); });
  std::string warning;
  if (Status s = config->options().checkOdometry(has_odometry, &warning); !s) {
    std::fprintf(stderr, "lidarmap-cli map: %s\n", s.error().c_str());
    return 1;
  }
  if (!warning.empty()) std::fprintf(stderr, "lidarmap-cli map: warning: %s\n", warning.c_str());
  std::FILE* traj = nullptr;
  if (a.has("trajectory")) {
    traj = std::fopen(a.get("trajectory").c_str(), "w");
    if (!traj) {
      std::fprintf(stderr, "lidarmap-cli map: cannot write %s\n", a.get("trajectory").c_str());
      return 1;
    }
  }
  installSignalHandlers();
  // The window's pipeline without the parts whose output depends on wall time (the live costmap,
  // detection) or that only the window shows; no software filters, so that trajectory line i is
  // the recording's scan i.
  session::PipelineOptions po;
  po.mappers = session::settingsFor(*config);
  po.costmap = false;
  po.detect_objects = false;
  po.point_cloud = false;
  if (a.has("range-offset")) {
    po.scan_filter.estimate_range_offset = a.get("range-offset") == "auto";
    if (!po.scan_filter.estimate_range_offset)
      po.scan_filter.range_offset = a.getDouble("range-offset", 0.0, -0.5, 0.5);
  }
  session::MappingPipeline pipeline(po);
  if (Status v = pipeline.validate(); !v) throw UsageError(v.error());
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t done = 0;
  const std::size_t total = rec->scans.size();
  for (const auto& s : rec->scans) {
    if (interrupted()) break;
    pipeline.process(s.scan, s.odometry);
    if (++done % 50 == 0 || done == total) progress(done, total);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The mapper's trajectory as it ends: the particle filter's best history, corrected by later
  // updates, or the poses Hector and laser odometry gave each scan.
  const std::vector<session::StampedPose> trajectory = pipeline.trajectory();
  if (traj) {
    for (const session::StampedPose& p : trajectory) {
      writeStamp(traj, *rec, p.stamp);
      std::fprintf(traj, " %.6f %.6f %.6f\n", p.pose.x, p.pose.y, p.pose.theta);
    }
    std::fclose(traj);
  }
  // The map the window's Save Map writes.
  const Result<io::OccupancyMap> current = pipeline.currentMap();
  if (!current) {
    std::fprintf(stderr, "lidarmap-cli map: %s\n", current.error().c_str());
    return 1;
  }
  const io::OccupancyMap& map = *current;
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
    const Pose2D last_pose = trajectory.empty() ? Pose2D{} : trajectory.back().pose;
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
    // At the mapper's final trajectory (the particle filter's best history, corrected).
    session::PointCloudBuilder cloud(co);
    for (std::size_t i = 0; i < trajectory.size() && i < rec->scans.size(); ++i)
      cloud.add(rec->scans[i].scan, trajectory[i].pose);
    if (auto st = io::writePcd(a.get("pcd"), cloud.cloud()); !st) {
      std::fprintf(stderr, "lidarmap-cli map: %s\n", st.error().c_str());
      return 1;
    }
    std::printf("point cloud: %zu points (%llu merged, %llu dropped) written to %s\n",
                cloud.cloud().size(), static_cast<unsigned long long>(cloud.cloud().merged),
                static_cast<unsigned long long>(cloud.cloud().dropped), a.get("pcd").c_str());
  }
  std::printf(
      "RESULT mapper=%s scans=%zu seconds=%.3f scans_per_s=%.0f map_cells=%dx%d resolution=%g "
      "peak_rss_mb=%.0f",
      mapper.c_str(), done, seconds, seconds > 0 ? done / seconds : 0.0, map.width, map.height,
      map.resolution, peakRssMb());
  const slam::MapperCounters counters = pipeline.mapper()->counters();
  if (!counters.empty()) std::printf(" %s", slam::formatCounters(counters).c_str());
  const session::ScanFilterStats& fs = pipeline.scanFilterStats();
  std::printf(" range_offset_mm=%.2f range_offset_std_mm=%.2f", fs.range_offset * 1000.0,
              fs.range_offset_std * 1000.0);
  if (fs.offset_implausible)
    std::fprintf(stderr,
                 "lidarmap-cli map: warning: the range offset estimated from the walls, %.1f mm, "
                 "is beyond the datasheet's bound (+-35 mm): not applied\n",
                 fs.offset_estimate * 1000.0);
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
