#pragma once

#include <array>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "testing/test_data.h"

namespace lidarmap::testing {

// What ../shared/tools/slam_score.py says about a trajectory file and a relations file.
struct PyScore {
  std::size_t matched = 0, total = 0;
  double trans_mean = 0, trans_std = 0, trans_max = 0;  // m
  double rot_mean = 0, rot_std = 0, rot_max = 0;        // deg
  std::vector<std::array<double, 4>> per_relation;      // t1 t2 trans_m rot_deg
};

inline std::optional<double> jsonNumber(const std::string& json, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex(pattern + "([-0-9.eE+]+)"))) return std::nullopt;
  return std::stod(m[1]);
}

// True when python3 can run the script (the tests that need it skip otherwise).
inline bool slamScoreAvailable() {
  const std::string script = sharedPath("tools/slam_score.py");
  std::FILE* f = std::fopen(script.c_str(), "r");
  if (!f) return false;
  std::fclose(f);
  return std::system("python3 -c 1 > /dev/null 2>&1") == 0;
}

// Runs slam_score.py --json --per-relation; nullopt when it fails (no python3, no script, or no
// relation matched: exit status 1, or an empty relations file: 2).
inline std::optional<PyScore> pythonScore(const std::string& traj, const std::string& rel,
                                          const std::string& per_relation) {
  const std::string script = sharedPath("tools/slam_score.py");
  const std::string cmd = "python3 " + script + " " + traj + " " + rel + " --json --per-relation " +
                          per_relation + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) return std::nullopt;
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  if (pclose(p) != 0) return std::nullopt;
  PyScore s;
  const auto matched = jsonNumber(out, "\"matched\": ");
  const auto total = jsonNumber(out, "\"total\": ");
  const auto tm = jsonNumber(out, "\"trans_abs_m\": \\{\"mean\": ");
  const auto ts = jsonNumber(out, "\"trans_abs_m\": \\{\"mean\": [-0-9.eE+]+, \"std\": ");
  const auto tx = jsonNumber(out, "\"trans_max_m\": ");
  const auto rm = jsonNumber(out, "\"rot_abs_deg\": \\{\"mean\": ");
  const auto rs = jsonNumber(out, "\"rot_abs_deg\": \\{\"mean\": [-0-9.eE+]+, \"std\": ");
  const auto rx = jsonNumber(out, "\"rot_max_deg\": ");
  if (!matched || !total || !tm || !ts || !tx || !rm || !rs || !rx) return std::nullopt;
  s.matched = static_cast<std::size_t>(*matched);
  s.total = static_cast<std::size_t>(*total);
  s.trans_mean = *tm, s.trans_std = *ts, s.trans_max = *tx;
  s.rot_mean = *rm, s.rot_std = *rs, s.rot_max = *rx;
  std::FILE* f = std::fopen(per_relation.c_str(), "r");
  if (!f) return std::nullopt;
  std::array<double, 4> v{};
  while (std::fscanf(f, "%lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3]) == 4)
    s.per_relation.push_back(v);
  std::fclose(f);
  return s;
}

}  // namespace lidarmap::testing
