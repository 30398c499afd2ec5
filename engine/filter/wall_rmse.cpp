#include "filter/wall_rmse.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "geometry/pose2d.h"

namespace lidarmap::filter {
namespace {

// Device angle of the LMS100 straight ahead, deg.
constexpr double kDeviceAhead = 90.0;
// Slack when matching beam angles to the sector ends, deg: far below any beam spacing, far above
// the float rounding of angle_min + i * angle_increment.
constexpr double kAngleSlack = 1e-3;

double deviceAngleDeg(const LaserScan& scan, std::size_t i) {
  const double a = static_cast<double>(scan.angle_min) +
                   static_cast<double>(scan.angle_increment) * static_cast<double>(i);
  return radToDeg(a) + kDeviceAhead;
}

bool inSector(double device_deg, const WallRmseOptions& o) {
  return device_deg >= o.sector_start_deg - kAngleSlack &&
         device_deg <= o.sector_end_deg + kAngleSlack;
}

WallRmseSummary summarize(const std::vector<double>& rmse) {
  WallRmseSummary s;
  double sum = 0.0;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -std::numeric_limits<double>::infinity();
  for (double v : rmse) {
    if (std::isnan(v)) continue;
    ++s.scans;
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  if (s.scans == 0) return WallRmseSummary{};
  s.mean = sum / static_cast<double>(s.scans);
  if (s.scans > 1) {
    double sq = 0.0;
    for (double v : rmse) {
      if (!std::isnan(v)) sq += (v - s.mean) * (v - s.mean);
    }
    s.std = std::sqrt(sq / static_cast<double>(s.scans - 1));
  }
  return s;
}

}  // namespace

Status validateWallRmseOptions(const WallRmseOptions& o) {
  if (!std::isfinite(o.known_distance) || o.known_distance <= 0.0) {
    return Status::failure("wall RMSE: known_distance must be a positive distance in m, got " +
                           std::to_string(o.known_distance));
  }
  if (!std::isfinite(o.sector_start_deg) || !std::isfinite(o.sector_end_deg) ||
      o.sector_start_deg > o.sector_end_deg) {
    return Status::failure(
        "wall RMSE: the sector must have sector_start_deg <= sector_end_deg, got " +
        std::to_string(o.sector_start_deg) + ".." + std::to_string(o.sector_end_deg));
  }
  return Status::success();
}

int sectorBeamCount(const LaserScan& scan, const WallRmseOptions& options) {
  int n = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) n += inSector(deviceAngleDeg(scan, i), options);
  return n;
}

WallRmseResult computeWallRmse(const std::vector<LaserScan>& scans,
                               const WallRmseOptions& options) {
  WallRmseResult out;
  out.rmse.reserve(scans.size());
  out.beams_used.reserve(scans.size());
  out.beams_missing.reserve(scans.size());
  out.stamps.reserve(scans.size());
  if (!scans.empty()) out.sector_beams = sectorBeamCount(scans.front(), options);

  for (const LaserScan& scan : scans) {
    double sum_sq = 0.0;
    int used = 0, missing = 0;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const double device_deg = deviceAngleDeg(scan, i);
      if (!inSector(device_deg, options)) continue;
      if (scan.ranges[i] <= 0.0f || !scan.valid(i)) {
        ++missing;
        continue;
      }
      // The thesis' y = r sin(device angle): the coordinate perpendicular to the wall.
      const double y = static_cast<double>(scan.ranges[i]) * std::sin(degToRad(device_deg));
      const double e = y - options.known_distance;
      sum_sq += e * e;
      ++used;
    }
    out.rmse.push_back(used > 0 ? std::sqrt(sum_sq / used)
                                : std::numeric_limits<double>::quiet_NaN());
    out.beams_used.push_back(used);
    out.beams_missing.push_back(missing);
    out.stamps.push_back(scan.stamp);
  }
  out.summary = summarize(out.rmse);
  return out;
}

std::string wallRmseCsv(const WallRmseResult& result) {
  std::string csv = "scan_index,stamp,rmse_m,beams\n";
  char line[128];
  for (std::size_t k = 0; k < result.rmse.size(); ++k) {
    char rmse[32] = "";
    if (!std::isnan(result.rmse[k])) std::snprintf(rmse, sizeof rmse, "%.6f", result.rmse[k]);
    std::snprintf(line, sizeof line, "%zu,%.6f,%s,%d\n", k, result.stamps[k], rmse,
                  result.beams_used[k]);
    csv += line;
  }
  return csv;
}

Status writeWallRmseCsv(const WallRmseResult& result, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return Status::failure("cannot write '" + path + "': " + std::strerror(errno));
  const std::string csv = wallRmseCsv(result);
  const bool written = std::fwrite(csv.data(), 1, csv.size(), f) == csv.size();
  const int err = errno;
  if (std::fclose(f) != 0 || !written) {
    return Status::failure("cannot write '" + path + "': " + std::strerror(written ? errno : err));
  }
  return Status::success();
}

RawAndMeanRmse compareRawAndMean(const std::vector<LaserScan>& scans,
                                 const WallRmseOptions& options, int mean_scans,
                                 MeanFilterOptions::Mode mode) {
  if (mean_scans < 1 || mean_scans > 100) {
    throw std::invalid_argument("wall RMSE: mean_scans must be in 1..100, got " +
                                std::to_string(mean_scans));
  }
  RawAndMeanRmse out;
  out.raw = computeWallRmse(scans, options);
  if (mean_scans == 1) {
    out.mean = out.raw;
    return out;
  }
  MeanFilterOptions mo;
  mo.scans = mean_scans;
  mo.mode = mode;
  MeanFilter filter(mo);
  std::vector<LaserScan> averaged;
  averaged.reserve(mode == MeanFilterOptions::kDevice
                       ? scans.size() / static_cast<std::size_t>(mean_scans)
                       : scans.size());
  for (const LaserScan& s : scans) {
    if (std::optional<LaserScan> m = filter.add(s)) averaged.push_back(std::move(*m));
  }
  out.mean = computeWallRmse(averaged, options);
  return out;
}

}  // namespace lidarmap::filter
