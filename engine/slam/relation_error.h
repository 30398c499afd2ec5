#pragma once

#include <cstddef>
#include <vector>

#include "geometry/pose2d.h"

namespace lidarmap::slam {

// A pose with the stamp of the scan it belongs to (s).
struct TimedPose {
  double stamp = 0.0;
  Pose2D pose;
};

// One Kuemmerle relation: the motion from the pose at t1 to the pose at t2, in the frame of the
// pose at t1 (m, rad).
struct PoseRelation {
  double t1 = 0.0;
  double t2 = 0.0;
  Pose2D delta;
};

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
};

struct RelationError {
  std::size_t total = 0;    // relations given
  std::size_t matched = 0;  // relations whose both stamps found a pose within tol
  double trans_mean = 0.0, trans_std = 0.0, trans_max = 0.0;  // m
  double rot_mean = 0.0, rot_std = 0.0, rot_max = 0.0;        // deg
  std::vector<RelationSample> samples;                        // the matched ones, in order
};

// Relations between ground-truth poses about `step` s apart, non-overlapping (the next relation
// starts where one ended), as `lidarmap-cli truth --relations` writes them. `truth` sorted by
// stamp.
std::vector<PoseRelation> makeRelations(const std::vector<TimedPose>& truth, double step = 1.0);

// Scores `trajectory` (sorted by stamp) against `relations`; matched == 0 when none matched.
RelationError scoreRelations(const std::vector<TimedPose>& trajectory,
                             const std::vector<PoseRelation>& relations, double tol = 0.1);

}  // namespace lidarmap::slam
