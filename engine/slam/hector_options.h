#pragma once

#include <string>

#include "common/result.h"

namespace lidarmap::slam {

// Options of the Hector-style mapper, named like hector_mapping's parameters where they mean the
// same (defaults as its mapping_default.launch for resolution, its code for the rest), plus the
// recovery search that hector_mapping does not have. Defaults live here and only here.
struct HectorOptions {
  double map_resolution = 0.05;  // m/cell of the finest level (0.02..0.2)
  int map_multi_res_levels = 3;  // each level half the resolution of the one before
  double update_factor_free = 0.4;
  double update_factor_occupied = 0.9;
  double map_update_distance_thresh = 0.4;  // m moved before the map is updated again
  double map_update_angle_thresh = 0.9;     // rad turned before the map is updated again
  double laser_min_dist = 0.4;              // m
  double laser_max_dist = 30.0;             // m
  int iterations_fine = 5;                  // Gauss-Newton iterations on the finest level
  int iterations_coarse = 3;                // ... on the coarser levels
  bool use_odometry = false;                // use the recording's odometry as the prior
  // Motion prior without odometry: continue the last inter-scan motion (true) or stay (false).
  bool constant_velocity_prior = true;
  // The velocity it continues is the least-squares slope of the estimates of the last
  // velocity_window seconds (at least the last two scans): a plain difference of the last two
  // feeds each match's noise back into the next prior, which random-walks along a featureless
  // corridor.
  double velocity_window = 1.0;          // s, for the linear velocity
  double angular_velocity_window = 0.0;  // s, for the turn rate (0: the last two scans)
  // The motion the prior continues is clamped to these (m/s, rad/s): one bad match must not become
  // a velocity that carries the estimate away where the scans cannot correct it.
  double max_velocity_linear = 2.0;
  double max_velocity_angular = 3.0;
  // Recovery: when a match is poor (score below recovery_score_ratio x the recent typical score)
  // or jumps implausibly, a correlative search over +-recovery_search_linear m and
  // +-recovery_search_angular rad on a coarse level finds the basin, then Gauss-Newton refines.
  bool recovery_enabled = true;
  double recovery_score_ratio = 0.75;
  double recovery_search_linear = 0.6;    // m
  double recovery_search_angular = 0.6;   // rad (34 deg)
  double max_jump_linear = 0.5;           // m from the prior counts as implausible
  double max_jump_angular = 0.5;          // rad
  double no_return_clear_distance = 0.0;  // m; no-return beams clear this far (0: not at all)
  // Weight of the motion prior in the Gauss-Newton normal equations (per m^2 and per rad^2).
  // Small against what a scan with structure contributes (~1e4..1e6), it only decides the
  // directions the scan does not constrain, such as along a featureless corridor, where plain
  // Gauss-Newton takes steps from noise. 0 disables it (plain hector_mapping).
  double prior_weight_linear = 50.0;
  double prior_weight_angular = 100.0;
  // The same when the prior is the robot's odometry (use_odometry). With good odometry a stiff
  // prior (2e4) keeps the map's cell texture from pinning the estimate where the scan constrains
  // nothing: the simulated corridor ring maps to 7 mm instead of 166 mm. The MIT CSAIL log's real
  // odometry is too poor for that (81 poor matches at 500, 234 at 2e4, 15 without odometry), so
  // the default stays as weak as the constant-velocity prior's.
  double odometry_prior_weight_linear = 50.0;
  double odometry_prior_weight_angular = 100.0;
  // The grid stops growing beyond this many cells per level (a runaway estimate must not eat the
  // machine's memory); 64 M cells = 400 m x 400 m at 0.05 m.
  double max_map_cells = 64e6;
  // Project each point's map gradient onto the surface normal fitted to its scan neighbours (as
  // point-to-line ICP does) and leave out sparse points on no surface, so that the map's
  // cell-level texture along a wall exerts no pull along it; where the scan's surfaces then
  // constrain one direction not at all (translational conditioning below unobservable_ratio: a
  // corridor with no end in range) the pose along it is the motion prior's ("solution
  // remapping", Zhang et al., ICRA 2016). Plain hector_mapping matching when false: on the
  // simulated corridor ring the texture pins the estimate (161 mm mean error against 8 mm).
  bool normal_projection = true;
  // lambda_min / lambda_max of the translational information below which a direction counts as
  // unobservable: ~1e-4 along a bare corridor, 5e-3..5e-2 with its end wall 10-17 m ahead.
  double unobservable_ratio = 0.003;
  // Along a direction the scan leaves unconstrained (see unobservable_ratio) the pose follows,
  // where the recording has odometry, the odometry's increment (unobservable_odometry: the
  // wheels measure what the scans cannot, the distance driven between two parallel walls; the
  // other directions stay the scan's). Without odometry: no translation while the robot turns
  // faster than cruise_turn_rate (a turn on the spot), else its cruise velocity, the
  // least-squares velocity of the well-constrained poses (conditioning at least
  // cruise_min_conditioning) of its current straight stretch (since the heading last differed
  // by more than cruise_segment_turn) over up to cruise_velocity_window s, or, where that stretch
  // has fewer than cruise_min_span s of them (the robot just turned), the velocity of the
  // stretch before: a robot that stops to turn drives on at its speed. Without either (0 s),
  // the constant-velocity prior of velocity_window. On the simulated `loop` (18 m stretches with
  // nothing ahead in range) without odometry this took the mean error of scans 1 s apart from
  // 21 to 6 mm; the plain prior, fitted over one second that includes the end of a turn, ran
  // 3-7 % slow or fast through each stretch.
  bool unobservable_odometry = true;
  double cruise_velocity_window = 10.0;   // s
  double cruise_min_span = 3.0;           // s
  double cruise_segment_turn = 0.05;      // rad
  double cruise_min_conditioning = 0.05;  // lambda_min / lambda_max, as unobservable_ratio
  double cruise_turn_rate = 0.3;          // rad/s
  // Neighbouring endpoints closer than this are joined by an occupied line in the map (m; 0 off).
  double endpoint_connect_distance = 0.3;
};

// Checks ranges; the message names the option.
Status validate(const HectorOptions& o);
// Loads options from a YAML mapping; unknown keys and out-of-range values are rejected with the
// key named. Keys not given keep their defaults.
Result<HectorOptions> loadHectorOptions(const std::string& yaml_path);
Result<HectorOptions> parseHectorOptions(const std::string& yaml_text);

}  // namespace lidarmap::slam
