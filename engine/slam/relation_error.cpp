#include "slam/relation_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace lidarmap::slam {
namespace {

// The pose nearest in time to `t` (the earlier one on a tie, as bisect_left then min() picks).
std::optional<Pose2D> nearest(const std::vector<TimedPose>& traj, double t, double tol) {
  const auto it = std::lower_bound(traj.begin(), traj.end(), t,
                                   [](const TimedPose& p, double s) { return p.stamp < s; });
  const TimedPose* best = nullptr;
  if (it != traj.begin()) best = &*(it - 1);
  if (it != traj.end() && (!best || std::abs(it->stamp - t) < std::abs(best->stamp - t))) {
    best = &*it;
  }
  if (!best || std::abs(best->stamp - t) > tol) return std::nullopt;
  return best->pose;
}

void meanStd(const std::vector<double>& v, double& mean, double& stddev) {
  double sum = 0.0;
  for (double x : v) sum += x;
  mean = sum / static_cast<double>(v.size());
  double sq = 0.0;
  for (double x : v) sq += (x - mean) * (x - mean);
  stddev = std::sqrt(sq / static_cast<double>(v.size()));
}

// A uniform integer in [0, n), n > 0, from the raw 64-bit output (by rejection, so without the
// modulo bias). std::uniform_int_distribution is not specified bit for bit; std::mt19937_64 is,
// so the relations of a seed are the same with every standard library.
std::uint64_t below(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t limit = max - max % n;
  std::uint64_t x = rng();
  while (x >= limit) x = rng();
  return x % n;
}

template <typename T>
void shuffle(std::vector<T>& v, std::mt19937_64& rng) {
  for (std::size_t k = v.size(); k > 1; --k) std::swap(v[k - 1], v[below(rng, k)]);
}

PoseRelation relationBetween(const std::vector<TimedPose>& truth, std::size_t i, std::size_t j,
                             RelationKind kind) {
  return {truth[i].stamp, truth[j].stamp, truth[i].pose.inverse().compose(truth[j].pose), kind};
}

void sortByStamps(std::vector<PoseRelation>& r) {
  std::sort(r.begin(), r.end(), [](const PoseRelation& a, const PoseRelation& b) {
    return a.t1 != b.t1 ? a.t1 < b.t1 : a.t2 < b.t2;
  });
}

// Indices of the poses the revisit search looks at: the first, then one whenever the path since
// the last one reaches kRevisitKeySpacing.
std::vector<std::size_t> keyPoses(const std::vector<TimedPose>& truth) {
  std::vector<std::size_t> keys;
  if (truth.empty()) return keys;
  keys.push_back(0);
  double travelled = 0.0;
  for (std::size_t k = 1; k < truth.size(); ++k) {
    travelled +=
        std::hypot(truth[k].pose.x - truth[k - 1].pose.x, truth[k].pose.y - truth[k - 1].pose.y);
    if (travelled >= kRevisitKeySpacing) {
      keys.push_back(k);
      travelled = 0.0;
    }
  }
  return keys;
}

using CellKey = std::uint64_t;

CellKey cellKey(std::int64_t cx, std::int64_t cy) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) |
         static_cast<std::uint32_t>(cy);
}

// A uniform sample of at most `capacity` of the pairs offered (reservoir sampling).
struct Reservoir {
  std::size_t seen = 0;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;

  void offer(std::pair<std::size_t, std::size_t> p, std::size_t capacity, std::mt19937_64& rng) {
    ++seen;
    if (pairs.size() < capacity) {
      pairs.push_back(p);
    } else if (const std::uint64_t r = below(rng, seen); r < capacity) {
      pairs[r] = p;
    }
  }
};

}  // namespace

const char* relationKindName(RelationKind kind) {
  switch (kind) {
    case RelationKind::kConsecutive:
      return "consecutive";
    case RelationKind::kRandom:
      return "random";
    case RelationKind::kRevisit:
      return "revisit";
  }
  return "?";
}

Result<RelationKind> parseRelationKind(const std::string& name) {
  for (RelationKind k : kAllRelationKinds) {
    if (name == relationKindName(k)) return k;
  }
  return Result<RelationKind>::failure("unknown relation kind '" + name +
                                       "' (consecutive, random or revisit)");
}

bool RelationOptions::has(RelationKind kind) const {
  return std::find(kinds.begin(), kinds.end(), kind) != kinds.end();
}

Status validate(const RelationOptions& o) {
  if (!(o.step > 0.0) || !std::isfinite(o.step)) return Status::failure("step must be > 0 s");
  if (!(o.revisit_radius > 0.0) || !std::isfinite(o.revisit_radius))
    return Status::failure("revisit_radius must be > 0 m");
  if (!(o.revisit_min_gap >= 0.0) || !std::isfinite(o.revisit_min_gap))
    return Status::failure("revisit_min_gap must be >= 0 s");
  return Status::success();
}

std::vector<PoseRelation> makeConsecutiveRelations(const std::vector<TimedPose>& truth,
                                                   double step) {
  std::vector<PoseRelation> out;
  std::size_t j = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    j = std::max(j, i + 1);
    while (j < truth.size() && truth[j].stamp - truth[i].stamp < step - 1e-9) ++j;
    if (j >= truth.size()) break;
    out.push_back(relationBetween(truth, i, j, RelationKind::kConsecutive));
    i = j - 1;
  }
  return out;
}

std::vector<PoseRelation> makeRandomRelations(const std::vector<TimedPose>& truth,
                                              std::size_t count, std::uint64_t seed) {
  std::vector<PoseRelation> out;
  const std::uint64_t n = truth.size();
  if (n < 2 || count == 0) return out;
  std::mt19937_64 rng(seed);
  const std::uint64_t pairs = n * (n - 1) / 2;
  std::vector<std::pair<std::size_t, std::size_t>> chosen;
  if (count >= pairs / 2) {
    // A short run: all pairs, the first `count` of a shuffle.
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) chosen.emplace_back(i, j);
    shuffle(chosen, rng);
    chosen.resize(std::min<std::size_t>(count, chosen.size()));
  } else {
    // An ordered pair of distinct scans, uniform, then ordered by time; repeats drawn again.
    std::unordered_set<std::uint64_t> seen;
    while (chosen.size() < count) {
      std::uint64_t i = below(rng, n), j = below(rng, n - 1);
      if (j >= i) ++j;
      if (i > j) std::swap(i, j);
      if (seen.insert(i * n + j).second) chosen.emplace_back(i, j);
    }
  }
  out.reserve(chosen.size());
  for (const auto& [i, j] : chosen) {
    if (truth[i].stamp < truth[j].stamp)
      out.push_back(relationBetween(truth, i, j, RelationKind::kRandom));
  }
  sortByStamps(out);
  return out;
}

std::vector<PoseRelation> makeRevisitRelations(const std::vector<TimedPose>& truth, double radius,
                                               double min_gap, std::size_t max_count,
                                               std::uint64_t seed, RevisitStats* stats) {
  std::vector<PoseRelation> out;
  RevisitStats st;
  const std::vector<std::size_t> keys = keyPoses(truth);
  st.key_poses = keys.size();
  if (!(radius > 0.0) || max_count == 0) {
    if (stats) *stats = st;
    return out;
  }
  std::mt19937_64 rng(seed);
  auto cellOf = [radius](const Pose2D& p) {
    return std::pair<std::int64_t, std::int64_t>(
        static_cast<std::int64_t>(std::floor(p.x / radius)),
        static_cast<std::int64_t>(std::floor(p.y / radius)));
  };
  // Cells of `radius` m: a partner within the radius is in the same cell or one of its eight
  // neighbours. Each cell's key poses are in time order.
  std::unordered_map<CellKey, std::vector<std::size_t>> grid;
  std::map<CellKey, Reservoir> places;  // ordered: the same order on every platform
  for (const std::size_t j : keys) {
    const Pose2D& pj = truth[j].pose;
    const auto [cx, cy] = cellOf(pj);
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const auto it = grid.find(cellKey(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (const std::size_t i : it->second) {
          if (!(truth[j].stamp - truth[i].stamp > min_gap)) break;  // the rest are later still
          const Pose2D& pi = truth[i].pose;
          if (std::hypot(pj.x - pi.x, pj.y - pi.y) > radius) continue;
          ++st.candidates;
          const auto [ix, iy] = cellOf(pi);
          places[cellKey(ix, iy)].offer({i, j}, max_count, rng);
        }
      }
    }
    grid[cellKey(cx, cy)].push_back(j);
  }
  st.places = places.size();
  if (stats) *stats = st;

  // One pair from each place in turn (places and each place's pairs in a seeded random order).
  std::vector<Reservoir*> order;
  order.reserve(places.size());
  for (auto& [key, r] : places) {
    shuffle(r.pairs, rng);
    order.push_back(&r);
  }
  shuffle(order, rng);
  for (std::size_t round = 0; out.size() < max_count; ++round) {
    bool any = false;
    for (const Reservoir* r : order) {
      if (round >= r->pairs.size()) continue;
      any = true;
      const auto [i, j] = r->pairs[round];
      out.push_back(relationBetween(truth, i, j, RelationKind::kRevisit));
      if (out.size() == max_count) break;
    }
    if (!any) break;
  }
  sortByStamps(out);
  return out;
}

std::vector<PoseRelation> makeRelations(const std::vector<TimedPose>& truth,
                                        const RelationOptions& o, RevisitStats* revisit_stats) {
  std::vector<PoseRelation> out = makeConsecutiveRelations(truth, o.step);
  const std::size_t quota = out.size();
  if (!o.has(RelationKind::kConsecutive)) out.clear();
  if (o.has(RelationKind::kRandom)) {
    const auto r = makeRandomRelations(truth, o.random_count.value_or(quota), o.seed);
    out.insert(out.end(), r.begin(), r.end());
  }
  if (o.has(RelationKind::kRevisit)) {
    const auto r = makeRevisitRelations(truth, o.revisit_radius, o.revisit_min_gap, quota, o.seed,
                                        revisit_stats);
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

std::vector<PoseRelation> relationsOfKind(const std::vector<PoseRelation>& relations,
                                          RelationKind kind) {
  std::vector<PoseRelation> out;
  for (const PoseRelation& r : relations) {
    if (r.kind == kind) out.push_back(r);
  }
  return out;
}

std::string formatRelations(const std::vector<PoseRelation>& relations, int stamp_decimals) {
  std::string text;
  text.reserve(relations.size() * 72);
  char buf[192];
  for (const PoseRelation& r : relations) {
    std::snprintf(buf, sizeof buf, "%.*f %.*f %.6f %.6f 0 0 0 %.6f\n", stamp_decimals, r.t1,
                  stamp_decimals, r.t2, r.delta.x, r.delta.y, r.delta.theta);
    text += buf;
  }
  return text;
}

std::string relationPathForKind(const std::string& path, RelationKind kind) {
  std::filesystem::path p(path);
  const std::string name =
      p.stem().string() + "." + relationKindName(kind) + p.extension().string();
  return p.replace_filename(name).string();
}

RelationError scoreRelations(const std::vector<TimedPose>& trajectory,
                             const std::vector<PoseRelation>& relations, double tol) {
  RelationError r;
  r.total = relations.size();
  std::vector<double> et, er;
  for (const PoseRelation& rel : relations) {
    const auto a = nearest(trajectory, rel.t1, tol);
    const auto b = nearest(trajectory, rel.t2, tol);
    if (!a || !b) continue;
    const Pose2D est = a->inverse().compose(*b);
    const Pose2D e = rel.delta.inverse().compose(est);
    et.push_back(std::hypot(e.x, e.y));
    er.push_back(std::abs(radToDeg(normalizeAngle(e.theta))));
    r.samples.push_back({rel.t1, rel.t2, et.back(), er.back(), rel.kind});
  }
  r.matched = et.size();
  if (et.empty()) return r;
  meanStd(et, r.trans_mean, r.trans_std);
  meanStd(er, r.rot_mean, r.rot_std);
  r.trans_max = *std::max_element(et.begin(), et.end());
  r.rot_max = *std::max_element(er.begin(), er.end());
  return r;
}

RelationScores scoreRelationsByKind(const std::vector<TimedPose>& trajectory,
                                    const std::vector<PoseRelation>& relations, double tol) {
  RelationScores s;
  s.all = scoreRelations(trajectory, relations, tol);
  for (RelationKind k : kAllRelationKinds) {
    s.by_kind[static_cast<std::size_t>(k)] =
        scoreRelations(trajectory, relationsOfKind(relations, k), tol);
  }
  return s;
}

}  // namespace lidarmap::slam
