// lidarmap-cli rmse: the wall RMSE test of the LMS100's statistical error (raw and mean-filtered).
#include <cmath>
#include <cstdio>

#include "cli_args.h"
#include "commands.h"
#include "filter/wall_rmse.h"
#include "io/recording_io.h"

namespace lidarmap::cli {
namespace {

void printSummary(const char* label, const filter::WallRmseResult& r) {
  const auto& s = r.summary;
  std::printf("%-14s scans=%zu mean_rmse_mm=%.2f min_mm=%.2f max_mm=%.2f std_mm=%.2f\n", label, s.scans,
              s.mean * 1000, s.min * 1000, s.max * 1000, s.std * 1000);
}

}  // namespace

int runRmse(const std::vector<std::string>& argv) {
  Args a(argv, {"input", "known", "sector", "mean", "csv", "topic"}, {});
  if (a.help() || !a.has("input") || !a.has("known")) {
    std::printf(
        "usage: lidarmap-cli rmse --input FILE --known METRES [--sector 73.5:114.5] [--mean N] [--csv OUT.csv]\n"
        "The classic LMS100 data-reliability test: the scanner faces a wall at a known perpendicular\n"
        "distance; for the beams of a sector (device angles, 90 = straight ahead; default 73.5..114.5,\n"
        "83 beams at 0.5 deg) each point's coordinate perpendicular to the wall is compared with the\n"
        "known distance, and the RMSE is computed per scan. Prints the summary of the raw series and,\n"
        "with --mean N (2..100), of the series after the software mean filter (one averaged scan per N,\n"
        "like the device's filter). --csv writes the series (both, when --mean is given:\n"
        "OUT.csv and OUT_meanN.csv).\n");
    if (!a.help()) throw UsageError(!a.has("input") ? "--input is required" : "--known is required");
    return 0;
  }
  filter::WallRmseOptions o;
  o.known_distance = a.getDouble("known", 1.0, 0.01, 100.0);
  if (a.has("sector")) {
    const std::string s = a.get("sector");
    const auto colon = s.find(':');
    char* e1 = nullptr;
    char* e2 = nullptr;
    const std::string lo = s.substr(0, colon), hi = colon == std::string::npos ? "" : s.substr(colon + 1);
    o.sector_start_deg = std::strtod(lo.c_str(), &e1);
    o.sector_end_deg = std::strtod(hi.c_str(), &e2);
    if (colon == std::string::npos || lo.empty() || hi.empty() || *e1 || *e2) {
      throw UsageError("--sector must be START:END in device degrees, e.g. 73.5:114.5");
    }
  }
  if (auto v = filter::validateWallRmseOptions(o); !v) throw UsageError(v.error());
  const int n = static_cast<int>(a.getInt("mean", 1, 1, 100));
  io::OpenOptions oo;
  oo.scan_topic = a.get("topic");
  auto rec = io::openRecording(a.get("input"), oo);
  if (!rec) {
    std::fprintf(stderr, "lidarmap-cli rmse: %s\n", rec.error().c_str());
    return 1;
  }
  std::vector<LaserScan> scans;
  scans.reserve(rec->scans.size());
  for (const auto& s : rec->scans) scans.push_back(s.scan);
  if (scans.empty()) {
    std::fprintf(stderr, "lidarmap-cli rmse: the recording has no scans\n");
    return 1;
  }
  const filter::RawAndMeanRmse r = filter::compareRawAndMean(scans, o, n);
  std::printf("wall at %.3f m, sector %.2f..%.2f deg (%d beams), %zu scans\n", o.known_distance, o.sector_start_deg,
              o.sector_end_deg, r.raw.sector_beams, scans.size());
  if (r.raw.summary.scans == 0) {
    std::fprintf(stderr, "lidarmap-cli rmse: no scan has a return in the sector\n");
    return 1;
  }
  printSummary("raw", r.raw);
  if (n > 1) {
    char label[32];
    std::snprintf(label, sizeof label, "mean N=%d", n);
    printSummary(label, r.mean);
    if (r.mean.summary.mean > 0) std::printf("improvement    x%.2f (sqrt(N) = %.2f)\n", r.raw.summary.mean / r.mean.summary.mean, std::sqrt(n));
  }
  if (a.has("csv")) {
    const std::string path = a.get("csv");
    if (auto s = filter::writeWallRmseCsv(r.raw, path); !s) {
      std::fprintf(stderr, "lidarmap-cli rmse: %s\n", s.error().c_str());
      return 1;
    }
    if (n > 1) {
      std::string mpath = path;
      const auto dot = mpath.rfind('.');
      const std::string suffix = "_mean" + std::to_string(n);
      mpath = dot == std::string::npos ? mpath + suffix : mpath.substr(0, dot) + suffix + mpath.substr(dot);
      if (auto s = filter::writeWallRmseCsv(r.mean, mpath); !s) {
        std::fprintf(stderr, "lidarmap-cli rmse: %s\n", s.error().c_str());
        return 1;
      }
    }
  }
  return 0;
}

}  // namespace lidarmap::cli
