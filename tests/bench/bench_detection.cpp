// Detection figures (issue 6): recall and position error of 40 mm table legs against range, on
// simulated scans with the LMS100 datasheet noise, at 0.5° and 0.25°, next to the minimum
// detectable size of the thesis (eq. 4.38) at each range. A command that prints a table, not a
// Google Benchmark: the figures are accuracies, not timings.
//
//   bench_detection [--scans N] [--seeds K]   (default 200 scans per seed, 5 seeds)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <tuple>

#include "detect/leg_recall.h"
#include "detect/min_detectable_size.h"

namespace {

using lidarmap::detect::LegRecallOptions;
using lidarmap::detect::LegRecallResult;
using lidarmap::detect::LegRecallRow;

int usage(const char* argv0) {
  std::fprintf(stderr, "usage: %s [--scans N] [--seeds K]\n", argv0);
  return 2;
}

// `r` with the datasheet noise; `r0` the same scans with the systematic error held at 0, which
// separates the estimator's own error from the device's constant range offset.
void printTable(const char* title, const LegRecallOptions& o, const LegRecallResult& r,
                const LegRecallResult& r0) {
  const double step_deg = o.angle_increment * 180.0 / M_PI;
  std::printf("\n%s: %.2f deg step, %d scans x %zu legs, leg diameter %.0f mm, match %.0f mm\n",
              title, step_deg, r.scans, o.ranges.size(), 2000.0 * o.leg_radius,
              1000.0 * o.match_distance);
  std::printf("D_min reaches the leg diameter at %.2f m\n",
              lidarmap::detect::maxResolvableRange(2.0 * o.leg_radius, o.angle_increment));
  std::printf("%8s %9s %9s %7s %11s %11s %12s\n", "range_m", "D_min_mm", "hit_geom", "recall",
              "pos_err_mm", "max_err_mm", "err_nosys_mm");
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const LegRecallRow& row = r.rows[i];
    std::printf("%8.1f %9.1f %9.3f %7.3f %11.1f %11.1f %12.1f\n", row.range,
                1000.0 * row.min_detectable, row.expected_hit_fraction, row.recall,
                1000.0 * row.mean_error, 1000.0 * row.max_error, 1000.0 * r0.rows[i].mean_error);
  }
  std::printf("spurious round objects per scan: %.3f\n", r.spurious_round_per_scan);
}

}  // namespace

int main(int argc, char** argv) {
  int scans = 200, seeds = 5;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--scans") == 0 && has_value) {
      scans = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--seeds") == 0 && has_value) {
      seeds = std::atoi(argv[++i]);
    } else {
      return usage(argv[0]);
    }
  }
  if (scans < 1 || seeds < 1) return usage(argv[0]);

  std::printf(
      "Table-leg detection on simulated scans (LMS100 datasheet noise: 12 mm sigma,\n"
      "per-seed systematic error within +-30 mm; heading jittered within +-1 step so\n"
      "beams fall at a random phase across each leg; point beams, no divergence).\n"
      "hit_geom: fraction of scans a point beam hits the leg, min(1, 2 asin(R/r)/step).\n"
      "recall: (scan, leg) pairs with a detected object's centre within match distance.\n"
      "pos_err: mean distance of that centre from the leg's; err_nosys: the same with\n"
      "the systematic error held at 0.\n");
  for (const auto& [title, step, period] :
       {std::tuple<const char*, double, double>{"LMS100 at 50 Hz", M_PI / 360.0, 0.02},
        std::tuple<const char*, double, double>{"LMS100 at 25 Hz", M_PI / 720.0, 0.04}}) {
    LegRecallOptions o;
    o.angle_increment = step;
    o.scan_period = period;
    o.scans_per_seed = scans;
    o.seeds.clear();
    for (int s = 1; s <= seeds; ++s) o.seeds.push_back(static_cast<uint64_t>(s));
    LegRecallOptions no_systematic = o;
    no_systematic.noise.fixed_systematic = true;  // systematic = 0
    printTable(title, o, lidarmap::detect::measureLegRecall(o),
               lidarmap::detect::measureLegRecall(no_systematic));
  }
  return 0;
}
