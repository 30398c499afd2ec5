#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "common/result.h"
#include "filter/mean_filter.h"
#include "scan/laser_scan.h"

namespace lidarmap::filter {

// The LMS100 statistical-error test of the thesis (thesis-lidar-mapping-2016, section 4, eq. 4.4
// and figures 4.6-4.8): the scanner faces a flat wall at a known perpendicular distance; each
// reading of a sector around the wall normal becomes a Cartesian point, and a scan's error is
// the RMSE of the points' perpendicular coordinate against the known distance.
//
// Angles: the thesis works in device angles (the LMS100 counts -45..225 deg, 90 deg straight
// ahead) and takes y = r sin(device angle). A LaserScan is in the robot frame (0 straight ahead),
// so robot angle = device angle - 90 deg and y = r cos(robot angle), the robot-frame x.
struct WallRmseOptions {
  double known_distance = 1.0;  // m, scanner to wall, perpendicular
  // Sector in device angles, degrees, both ends included: the thesis' theta_1..theta_n, which at
  // 0.5 deg resolution is N = 83 beams.
  double sector_start_deg = 73.5;
  double sector_end_deg = 114.5;
};

// Statistics of a series of per-scan RMSE values, over the scans that have one.
struct WallRmseSummary {
  std::size_t scans = 0;  // scans with at least one usable beam
  double mean = 0.0;      // m
  double min = 0.0;       // m
  double max = 0.0;       // m
  double std = 0.0;       // m, sample standard deviation (n - 1); 0 for one scan
};

struct WallRmseResult {
  // Per input scan, in input order.
  std::vector<double> rmse;        // m; NaN when no beam of the sector returned
  std::vector<int> beams_used;     // sector beams with a return
  std::vector<int> beams_missing;  // sector beams without one (excluded from the RMSE)
  std::vector<double> stamps;      // the scans' stamps, s
  int sector_beams = 0;            // beams of the sector in the first scan's geometry
  WallRmseSummary summary;
};

// Checks the options: a finite positive distance and start <= end.
Status validateWallRmseOptions(const WallRmseOptions& options);

// How many beams of `scan`'s geometry lie in the sector (83 for 73.5..114.5 deg at 0.5 deg).
int sectorBeamCount(const LaserScan& scan, const WallRmseOptions& options);

// Per-scan RMSE of the sector's perpendicular coordinate against options.known_distance. A
// reading takes part when it is non-zero and valid() in its scan. Options are not validated
// here (see validateWallRmseOptions); a sector with start > end is empty.
WallRmseResult computeWallRmse(const std::vector<LaserScan>& scans, const WallRmseOptions& options);

// The series as CSV: "scan_index,stamp,rmse_m,beams", stamp in s (6 decimals), rmse in m
// (6 decimals, empty when the scan had no usable beam), beams = beams used.
std::string wallRmseCsv(const WallRmseResult& result);
Status writeWallRmseCsv(const WallRmseResult& result, const std::string& path);

// The test without and with a mean filter, as in the thesis' figures 4.7 and 4.8.
struct RawAndMeanRmse {
  WallRmseResult raw;
  WallRmseResult mean;  // over the MeanFilter's output scans
};

// Runs the test on `scans` and on their MeanFilter output over `mean_scans` scans (mode as
// given; device mode gives one scan per `mean_scans` inputs). mean_scans = 1 means no filter
// (mean = raw). Throws std::invalid_argument when mean_scans is outside 1..100.
RawAndMeanRmse compareRawAndMean(const std::vector<LaserScan>& scans,
                                 const WallRmseOptions& options, int mean_scans,
                                 MeanFilterOptions::Mode mode = MeanFilterOptions::kDevice);

}  // namespace lidarmap::filter
