// lidarmap-cli compare: the GUI's Tools > Compare Mappers, headless.
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "cli_args.h"
#include "commands.h"
#include "io/recording_io.h"
#include "session/compare_run.h"

namespace lidarmap::cli {
namespace {

session::MapperConfig configFrom(const Args& a, const std::string& side, const std::string& def) {
  session::MapperConfig c;
  auto kind = session::parseComparedMapper(a.get(side, def));
  if (!kind) throw UsageError("--" + side + ": " + kind.error());
  c.kind = *kind;
  c.label = side == "a" ? "A" : "B";
  c.label += std::string(": ") + session::comparedMapperName(c.kind);
  if (auto s = session::loadMapperOptions(c, a.get(side + "-options")); !s)
    throw UsageError(s.error());
  if (a.has(side + "-resolution")) {
    session::setMapResolution(c, a.getDouble(side + "-resolution", 0.05, 0.02, 0.2));
  }
  if (a.has(side + "-particles"))
    c.rbpf.particles = static_cast<int>(a.getInt(side + "-particles", 30, 1, 1000));
  return c;
}

}  // namespace

int runCompare(const std::vector<std::string>& argv) {
  Args a(argv,
         {"input", "a", "b", "a-options", "b-options", "a-resolution", "b-resolution",
          "a-particles", "b-particles", "out", "step", "random", "revisit-radius",
          "revisit-min-gap", "seed", "topic"},
         {});
  if (a.help() || !a.has("input")) {
    std::printf(
        "usage: lidarmap-cli compare --input REC [--a hector|rbpf|odometry] [--b "
        "hector|rbpf|odometry]\n"
        "                            [--a-options A.yaml] [--b-options B.yaml] [--a-resolution R] "
        "[--b-resolution R]\n"
        "                            [--a-particles N] [--b-particles N] [--out DIR]\n"
        "                            [--step S] [--random N] [--revisit-radius R] "
        "[--revisit-min-gap S] [--seed N]\n"
        "Maps one recording with two configurations (default: hector against odometry), each on "
        "its\n"
        "own thread, as 'lidarmap-cli map' would, and prints their trajectory difference (both "
        "aligned\n"
        "at their first pose) and, for a recording with ground truth, each one's Kuemmerle "
        "relation\n"
        "error (computed as ../shared/tools/slam_score.py does) on the relations 'lidarmap-cli "
        "truth'\n"
        "writes, per kind and all together: consecutive (S s apart, default 1), random (N pairs, "
        "default\n"
        "as many as the consecutive ones) and revisit (within R m, default 1, more than S s "
        "apart,\n"
        "default 30). --out DIR writes trajectory_a.txt, trajectory_b.txt, relations.txt and\n"
        "relations.KIND.txt (for slam_score.py) and difference.txt ('t translation_m rotation_rad' "
        "per scan).\n"
        "Ends with a line 'RESULT diff_mean_m=... diff_max_m=... a_trans_mean_m=... "
        "b_trans_mean_m=...'\n"
        "(the consecutive relations' mean translational error) and a_random_trans_mean_m, "
        "a_revisit_trans_mean_m,\n"
        "a_all_trans_mean_m and likewise for b (nan where a kind has no relation).\n");
    if (!a.help()) throw UsageError("--input is required");
    return 0;
  }
  session::CompareOptions o;
  o.configs[0] = configFrom(a, "a", "hector");
  o.configs[1] = configFrom(a, "b", "odometry");
  slam::RelationOptions& ro = o.relations;  // the defaults are RelationOptions'
  ro.step = a.getDouble("step", ro.step, 0.01, 1e6);
  if (a.has("random"))
    ro.random_count = static_cast<std::size_t>(a.getInt("random", 0, 0, 100000000));
  ro.revisit_radius = a.getDouble("revisit-radius", ro.revisit_radius, 1e-3, 1e3);
  ro.revisit_min_gap = a.getDouble("revisit-min-gap", ro.revisit_min_gap, 0.0, 1e6);
  ro.seed = static_cast<std::uint64_t>(
      a.getInt("seed", static_cast<long>(ro.seed), 0, std::numeric_limits<long>::max()));
  if (auto v = session::validate(o); !v) throw UsageError(v.error());
  io::OpenOptions oo;
  oo.scan_topic = a.get("topic");
  auto rec = io::openRecording(a.get("input"), oo);
  if (!rec) {
    std::fprintf(stderr, "lidarmap-cli compare: %s\n", rec.error().c_str());
    return 1;
  }
  installSignalHandlers();
  o.progress = [](int, std::size_t, std::size_t) { return !interrupted(); };
  auto r = session::compareMappers(*rec, o);
  if (!r) {
    std::fprintf(stderr, "lidarmap-cli compare: %s\n", r.error().c_str());
    return 1;
  }
  for (const auto& run : r->runs) {
    std::printf("%s: %zu scans in %.2f s (%.0f scans/s), map %dx%d cells known, %s\n",
                run.label.c_str(), run.scans, run.seconds, run.scans_per_second,
                run.map ? run.map->known.width() : 0, run.map ? run.map->known.height() : 0,
                run.stats.c_str());
    if (!run.error) continue;
    for (std::size_t k = 0; k <= slam::kRelationKindCount; ++k) {
      const bool all = k == slam::kRelationKindCount;
      const slam::RelationKind kind =
          all ? slam::RelationKind::kConsecutive : slam::kAllRelationKinds[k];
      if (!all && !r->relation_options.has(kind)) continue;
      const slam::RelationError& e = all ? run.error->all : run.error->of(kind);
      const char* name = all ? "all" : slam::relationKindName(kind);
      if (e.matched > 0) {
        std::printf(
            "  vs ground truth, %s: %zu/%zu relations, trans %.4f +/- %.4f m (max %.4f), rot %.4f "
            "+/- %.4f deg (max %.4f)\n",
            name, e.matched, e.total, e.trans_mean, e.trans_std, e.trans_max, e.rot_mean, e.rot_std,
            e.rot_max);
      } else if (!all && kind == slam::RelationKind::kRevisit && r->revisit_stats.candidates == 0) {
        std::printf(
            "  vs ground truth, revisit: none (the run never comes back within %.2f m after more "
            "than %.1f s)\n",
            r->relation_options.revisit_radius, r->relation_options.revisit_min_gap);
      } else {
        std::printf("  vs ground truth, %s: 0/%zu relations matched\n", name, e.total);
      }
    }
  }
  std::printf(
      "difference over %zu scans: translation mean %.4f m, max %.4f m; rotation mean %.3f deg, max "
      "%.3f deg\n",
      r->difference.size(), r->mean_translation_difference, r->max_translation_difference,
      radToDeg(r->mean_rotation_difference), radToDeg(r->max_rotation_difference));
  if (!r->has_ground_truth) std::printf("the recording has no ground truth\n");
  if (a.has("out")) {
    if (Status s = session::saveCompareResult(*r, a.get("out")); !s) {
      std::fprintf(stderr, "lidarmap-cli compare: %s\n", s.error().c_str());
      return 1;
    }
  }
  // The mean translational error of one kind (nullopt: all kinds), nan without one matched.
  auto trans = [](const session::MapperRunResult& run, std::optional<slam::RelationKind> kind) {
    if (!run.error) return std::nan("");
    const slam::RelationError& e = kind ? run.error->of(*kind) : run.error->all;
    return e.matched ? e.trans_mean : std::nan("");
  };
  using K = slam::RelationKind;
  std::printf(
      "RESULT scans=%zu diff_mean_m=%.6f diff_max_m=%.6f a_trans_mean_m=%.6f b_trans_mean_m=%.6f "
      "a_random_trans_mean_m=%.6f b_random_trans_mean_m=%.6f a_revisit_trans_mean_m=%.6f "
      "b_revisit_trans_mean_m=%.6f a_all_trans_mean_m=%.6f b_all_trans_mean_m=%.6f "
      "a_scans_per_s=%.0f b_scans_per_s=%.0f cancelled=%d\n",
      r->recording_scans, r->mean_translation_difference, r->max_translation_difference,
      trans(r->runs[0], K::kConsecutive), trans(r->runs[1], K::kConsecutive),
      trans(r->runs[0], K::kRandom), trans(r->runs[1], K::kRandom), trans(r->runs[0], K::kRevisit),
      trans(r->runs[1], K::kRevisit), trans(r->runs[0], std::nullopt),
      trans(r->runs[1], std::nullopt), r->runs[0].scans_per_second, r->runs[1].scans_per_second,
      r->cancelled ? 1 : 0);
  return r->cancelled ? 130 : 0;
}

}  // namespace lidarmap::cli
