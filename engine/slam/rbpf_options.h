#pragma once

#include <cstdint>
#include <string>

#include "common/result.h"

namespace lidarmap::slam {

// Options of the Rao-Blackwellized particle filter mapper, named like gmapping's parameters
// (slam_gmapping's defaults; see ../shared/reference/parameter-defaults.md). Defaults live here
// and only here. Where our meaning differs from gmapping's, the comment says so.
struct RbpfOptions {
  int particles = 30;   // number of particles (1..1000)
  double delta = 0.05;  // m/cell of every particle's map (0.01..0.5)
  // Beams longer than maxRange are no returns; beams up to maxUrange are used for matching and
  // mapping. 0 = the scan's own range_max - 0.01 (as slam_gmapping does), maxUrange at most
  // maxRange. Unlike gmapping, beams between maxUrange and maxRange clear no cells.
  double maxUrange = 0.0;  // m
  double maxRange = 0.0;   // m
  // Scan matching. The filter matches with Gauss-Newton on the interpolated occupancy
  // (RbpfScanMatcher::gaussNewton); sigma and kernelSize define the kernel score and likelihood
  // (RbpfScanMatcher::evaluate); lstep, astep and iterations only drive the hill climbing of
  // RbpfScanMatcher::optimize, which the filter no longer calls (kept for gmapping files).
  // sigma: std of the endpoint-to-nearest-occupied-cell distance in the matching score (m).
  // gmapping writes exp(-d^2/sigma); we use exp(-d^2 / (2 sigma^2)) so that the score keeps a
  // slope below a cell and the match is sub-cell.
  double sigma = 0.05;
  int kernelSize = 1;   // cells searched around each endpoint for an occupied cell (0..5)
  double lstep = 0.05;  // m, initial translational step of the hill climbing
  double astep = 0.05;  // rad, initial angular step
  int iterations = 5;   // step halvings of the hill climbing (1..20)
  // Observation likelihood (proposal and weights): std of the endpoint distance (m); a beam with
  // no occupied cell in the kernel counts as one (kernelSize + 1) cells away.
  double lsigma = 0.075;
  // Likelihood gain: a particle's log-weight grows by log(normaliser) / ogain, which flattens
  // the weights against the overconfidence of independent beams ("smoothing the resampling").
  double ogain = 3.0;
  int lskip = 0;              // beams skipped between two used ones in matching (0 = all beams)
  double minimumScore = 0.0;  // a match scoring below this (mean per used beam, 0..1) is rejected
  // Motion model (odometry increment of translation t (m) and rotation r (rad) since the last
  // filter update): translation noise sigma = srr*t + srt*|r| (m, on x and on y of the
  // increment), rotation noise sigma = stt*|r| + str*t (rad). As gmapping's documentation
  // names them: srr translation/translation, srt translation/rotation, str rotation/translation,
  // stt rotation/rotation.
  // Half of gmapping's defaults (0.1, 0.2, 0.1, 0.2): with gmapping's, the samples of each 1-m
  // update spread by 10 cm and 6 degrees, and the simulated office building's whole-run error
  // was 33 mm against 29 mm (wheels slipping 2 cm per metre; 0.02/0.05/0.02/0.05 gave the same
  // as 0.05).
  double srr = 0.05;
  double srt = 0.1;
  double str = 0.05;
  double stt = 0.1;
  // A filter update (matching, weighting, resampling, map update) happens only after the robot
  // moved linearUpdate m or turned angularUpdate rad since the last one, or temporalUpdate s
  // passed (temporalUpdate < 0: never by time). In between, particles follow the odometry.
  double linearUpdate = 1.0;
  double angularUpdate = 0.5;
  double temporalUpdate = -1.0;
  // Resample when N_eff = 1 / sum(w^2) falls below resampleThreshold * particles.
  double resampleThreshold = 0.5;
  // The improved proposal samples poses around the matched mode on a grid of
  // +-llsamplerange m in steps of llsamplestep (x and y) and +-lasamplerange rad in steps of
  // lasamplestep (theta).
  double llsamplerange = 0.01;
  double llsamplestep = 0.01;
  double lasamplerange = 0.005;
  double lasamplestep = 0.005;
  // lambda_min / lambda_max of the translational information a scan gives on a particle's map
  // below which a direction counts as one the scan leaves open: there the match keeps the motion
  // model's prediction (as HectorMapper's unobservable_ratio). 0 = off.
  double unobservable_ratio = 0.003;
  // Log-odds update rule of the particles' maps (as OccupancyGrid / hector_mapping).
  double update_factor_free = 0.4;
  double update_factor_occupied = 0.9;
  uint64_t seed = 1;  // the filter is deterministic for a given seed (and any thread count)
  int threads = 2;    // worker threads for the per-particle work (1..64)
};

// Checks ranges; the message names the option.
Status validate(const RbpfOptions& o);
// Loads options from a YAML mapping; unknown keys and out-of-range values are rejected with the
// key named. Keys not given keep their defaults. Keys of slam_gmapping's ROS wrapper that do not
// concern the filter (frames, publishing periods, initial map extent, occ_thresh, throttle_scans)
// are accepted and ignored, so that a gmapping parameter file loads as it is.
Result<RbpfOptions> loadRbpfOptions(const std::string& yaml_path);
Result<RbpfOptions> parseRbpfOptions(const std::string& yaml_text);

}  // namespace lidarmap::slam
