#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "geometry/pose2d.h"

namespace lidarmap::slam {

// A pose with the stamp of the scan it belongs to (s).
struct TimedPose {
  double stamp = 0.0;
  Pose2D pose;
};

// What a relation measures:
// - kConsecutive: poses `step` s apart, one relation after the other (local tracking, as the
//   Freiburg *.relations files);
// - kRandom: pairs of scans drawn uniformly over the whole run (errors that grow with the
//   separation: drift, scale, bends);
// - kRevisit: pairs of scans at the same place (true positions within a radius) far apart in
//   time (what a loop closure should fix).
enum class RelationKind { kConsecutive, kRandom, kRevisit };
inline constexpr std::size_t kRelationKindCount = 3;
inline constexpr std::array<RelationKind, kRelationKindCount> kAllRelationKinds = {
    RelationKind::kConsecutive, RelationKind::kRandom, RelationKind::kRevisit};

// "consecutive", "random", "revisit" (as `lidarmap-cli truth --kinds` and the file names say).
const char* relationKindName(RelationKind kind);
Result<RelationKind> parseRelationKind(const std::string& name);

// One Kuemmerle relation: the motion from the pose at t1 to the pose at t2, in the frame of the
// pose at t1 (m, rad).
struct PoseRelation {
  double t1 = 0.0;
  double t2 = 0.0;
  Pose2D delta;
  RelationKind kind = RelationKind::kConsecutive;
};

// How makeRelations builds relations from a ground-truth trajectory. The defaults are here only.
struct RelationOptions {
  std::vector<RelationKind> kinds{kAllRelationKinds.begin(), kAllRelationKinds.end()};
  double step = 1.0;  // s between the two poses of a consecutive relation
  // Random pairs; none given: as many as there are consecutive relations.
  std::optional<std::size_t> random_count;
  double revisit_radius = 1.0;    // m: at most this far apart (true positions)
  double revisit_min_gap = 30.0;  // s: and more than this apart in time
  std::uint64_t seed = 1;         // of the random pairs and of the revisits' subsample

  bool has(RelationKind kind) const;
};

// step > 0, revisit_radius > 0, revisit_min_gap >= 0; the message names the option.
Status validate(const RelationOptions& options);

// What the revisit search found before it subsampled.
struct RevisitStats {
  std::size_t key_poses = 0;   // poses searched (one per kRevisitKeySpacing of travel)
  std::size_t candidates = 0;  // pairs of them that qualify
  std::size_t places = 0;      // revisit_radius-sized cells those pairs start in
};

// The revisit search looks at one pose per 0.2 m of travel (path length of the truth): a pass
// through a place 1 m across still gives ~10 poses, standing still gives none, and a 10-min run
// at 0.4 m/s has ~1,200 of them instead of 30,000 scans.
inline constexpr double kRevisitKeySpacing = 0.2;  // m

// Relations between ground-truth poses about `step` s apart, non-overlapping (the next relation
// starts where one ended), kind kConsecutive. `truth` sorted by stamp, here and below.
std::vector<PoseRelation> makeConsecutiveRelations(const std::vector<TimedPose>& truth,
                                                   double step);

// `count` distinct pairs of poses (t1 < t2), each pair of scans equally likely (so separations
// from one scan to the whole run), kind kRandom, sorted by t1 then t2. Deterministic for a seed
// (its own generator, the same on every platform). Fewer when the run has fewer pairs.
std::vector<PoseRelation> makeRandomRelations(const std::vector<TimedPose>& truth,
                                              std::size_t count, std::uint64_t seed);

// Pairs of key poses (one per kRevisitKeySpacing of travel) whose true positions are at most
// `radius` m apart and whose stamps more than `min_gap` s apart, found with a hash grid of
// radius-sized cells, then at most `max_count` of them, kind kRevisit, sorted by t1 then t2.
// The subsample is spread over places: the pairs are grouped by the cell of their first pose and
// taken one cell after the other in turn (cells and pairs within a cell in a seeded random
// order), so every revisited place counts alike. Uniform over all pairs would let one place that
// the robot passes many times or slowly fill the quota (its pairs grow with the square of its
// passes) and the figure would measure one loop closure. None when the run does not come back.
std::vector<PoseRelation> makeRevisitRelations(const std::vector<TimedPose>& truth, double radius,
                                               double min_gap, std::size_t max_count,
                                               std::uint64_t seed, RevisitStats* stats = nullptr);

// The kinds `options` asks for, in the order consecutive, random, revisit. The random and the
// revisit relations are as many (at most) as there are consecutive ones unless random_count says
// otherwise (also when consecutive relations are not asked for).
std::vector<PoseRelation> makeRelations(const std::vector<TimedPose>& truth,
                                        const RelationOptions& options = {},
                                        RevisitStats* revisit_stats = nullptr);

// Those of `relations` of `kind`, in order.
std::vector<PoseRelation> relationsOfKind(const std::vector<PoseRelation>& relations,
                                          RelationKind kind);

// slam_score.py's RELATIONS lines "t1 t2 x y z roll pitch yaw": stamps with `stamp_decimals`
// decimals (9 for bags, 6 for CARMEN logs), x, y, yaw in m and rad with 6, z roll pitch 0.
std::string formatRelations(const std::vector<PoseRelation>& relations, int stamp_decimals = 9);

// Where one kind's relations go next to a file of all of them: "OUT.rel" -> "OUT.revisit.rel",
// "OUT" -> "OUT.revisit" (the stem, the kind, the extension).
std::string relationPathForKind(const std::string& path, RelationKind kind);

// The relations metric of Kuemmerle et al., "On measuring the accuracy of SLAM algorithms",
// Autonomous Robots 27(4), 2009, computed as ../shared/tools/slam_score.py does (without --interp):
// for each relation the trajectory poses nearest in time to t1 and t2 (none farther than `tol`
// s), e = delta* (-) delta_est, trans = |e.xy| (m), rot = |wrap(e.theta)| (deg); mean, population
// std and max over the matched relations.
// One matched relation's error (slam_score.py --per-relation's line).
struct RelationSample {
  double t1 = 0.0, t2 = 0.0;  // s
  double trans = 0.0;         // m
  double rot = 0.0;           // deg
  RelationKind kind = RelationKind::kConsecutive;
};

struct RelationError {
  std::size_t total = 0;    // relations given
  std::size_t matched = 0;  // relations whose both stamps found a pose within tol
  double trans_mean = 0.0, trans_std = 0.0, trans_max = 0.0;  // m
  double rot_mean = 0.0, rot_std = 0.0, rot_max = 0.0;        // deg
  std::vector<RelationSample> samples;                        // the matched ones, in order
};

// Scores `trajectory` (sorted by stamp) against all of `relations`, whatever their kind, as
// slam_score.py scores a file of them; matched == 0 when none matched.
RelationError scoreRelations(const std::vector<TimedPose>& trajectory,
                             const std::vector<PoseRelation>& relations, double tol = 0.1);

// The same per kind (as slam_score.py scores each OUT.KIND.rel) and for all of them (OUT.rel).
// A kind without relations has total 0.
struct RelationScores {
  RelationError all;
  std::array<RelationError, kRelationKindCount> by_kind;  // indexed by RelationKind

  const RelationError& of(RelationKind kind) const {
    return by_kind[static_cast<std::size_t>(kind)];
  }
};

RelationScores scoreRelationsByKind(const std::vector<TimedPose>& trajectory,
                                    const std::vector<PoseRelation>& relations, double tol = 0.1);

}  // namespace lidarmap::slam
