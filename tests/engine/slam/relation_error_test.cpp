#include "slam/relation_error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "common/pending_file.h"
#include "testing/slam_score.h"
#include "testing/temp_dir.h"

namespace lidarmap::slam {
namespace {

constexpr double kDt = 0.02;  // s: scans at 50 Hz

std::size_t scans(double seconds) {
  return static_cast<std::size_t>(std::llround(seconds / kDt)) + 1;
}

// Along x at `speed` m/s, heading 0, one pose per scan.
std::vector<TimedPose> straightLine(double seconds, double speed) {
  std::vector<TimedPose> t;
  for (std::size_t k = 0; k < scans(seconds); ++k) t.push_back({k * kDt, {k * kDt * speed, 0, 0}});
  return t;
}

// Counter-clockwise round a circle of `radius` m about the origin at `speed` m/s, heading along
// the path; one lap takes 2 pi radius / speed.
std::vector<TimedPose> circle(double seconds, double radius, double speed) {
  std::vector<TimedPose> t;
  for (std::size_t k = 0; k < scans(seconds); ++k) {
    const double a = k * kDt * speed / radius;
    t.push_back(
        {k * kDt, {radius * std::cos(a), radius * std::sin(a), normalizeAngle(a + M_PI / 2)}});
  }
  return t;
}

// Through `waypoints` one after the other at `speed` m/s, heading along each leg.
std::vector<TimedPose> polyline(const std::vector<std::pair<double, double>>& waypoints,
                                double speed) {
  std::vector<TimedPose> t;
  double stamp = 0.0;
  for (std::size_t w = 1; w < waypoints.size(); ++w) {
    const auto [x0, y0] = waypoints[w - 1];
    const auto [x1, y1] = waypoints[w];
    const double len = std::hypot(x1 - x0, y1 - y0), heading = std::atan2(y1 - y0, x1 - x0);
    const auto steps = static_cast<std::size_t>(std::llround(len / (speed * kDt)));
    for (std::size_t k = 0; k < steps; ++k, stamp += kDt) {
      const double f = static_cast<double>(k) / steps;
      t.push_back({stamp, {x0 + f * (x1 - x0), y0 + f * (y1 - y0), heading}});
    }
  }
  return t;
}

// Dead reckoning of `truth`'s increments with a heading error: before each increment the
// estimate turns by `drift` rad (a gyro bias).
std::vector<TimedPose> withHeadingDrift(const std::vector<TimedPose>& truth, double drift) {
  std::vector<TimedPose> est{truth.front()};
  for (std::size_t k = 1; k < truth.size(); ++k) {
    const Pose2D u = truth[k - 1].pose.inverse().compose(truth[k].pose);
    est.push_back({truth[k].stamp, est.back().pose.compose({0, 0, drift}).compose(u)});
  }
  return est;
}

// The relation error of n scans on the straight line under withHeadingDrift, by hand: the
// estimate takes n steps of d m, the m-th turned by m * drift, so it ends at
// d * sum_m (cos m drift, sin m drift) = d * sin(n drift / 2) / sin(drift / 2) *
// (cos((n + 1) drift / 2), sin((n + 1) drift / 2)) instead of (n d, 0), turned by n drift.
double driftTranslationError(int n, double d, double drift) {
  const double chord = d * std::sin(n * drift / 2) / std::sin(drift / 2);
  return std::hypot(chord * std::cos((n + 1) * drift / 2) - n * d,
                    chord * std::sin((n + 1) * drift / 2));
}

int stepsBetween(double t1, double t2) { return static_cast<int>(std::llround((t2 - t1) / kDt)); }

// The truth pose with exactly this stamp.
const Pose2D& poseAt(const std::vector<TimedPose>& truth, double stamp) {
  const auto it = std::lower_bound(truth.begin(), truth.end(), stamp,
                                   [](const TimedPose& p, double s) { return p.stamp < s; });
  EXPECT_TRUE(it != truth.end() && it->stamp == stamp) << stamp;
  return it->pose;
}

double distance(const Pose2D& a, const Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }

std::size_t count(const std::vector<PoseRelation>& r, RelationKind kind) {
  return relationsOfKind(r, kind).size();
}

TEST(RelationError, HeadingDriftOnAStraightLineFromFirstPrinciples) {
  const double speed = 0.5, d = speed * kDt;
  const auto truth = straightLine(120.0, speed);
  const double drift = degToRad(4.0) / 6000;  // 2 deg/min
  const auto est = withHeadingDrift(truth, drift);
  RevisitStats revisits;
  const auto rel = makeRelations(truth, {}, &revisits);
  const RelationScores s = scoreRelationsByKind(est, rel);

  // Consecutive: 120 relations of exactly 50 scans, all with the same error.
  const RelationError& c = s.of(RelationKind::kConsecutive);
  ASSERT_EQ(c.total, 120u);
  EXPECT_EQ(c.matched, 120u);
  for (const auto& q : relationsOfKind(rel, RelationKind::kConsecutive))
    ASSERT_EQ(stepsBetween(q.t1, q.t2), 50);
  EXPECT_NEAR(c.trans_mean, driftTranslationError(50, d, drift), 1e-12);
  EXPECT_NEAR(c.trans_max, c.trans_mean, 1e-12);
  EXPECT_NEAR(c.trans_std, 0.0, 1e-12);
  EXPECT_NEAR(c.rot_mean, radToDeg(50 * drift), 1e-9);
  // Nearly all sideways: d * sum_m m drift = d drift n (n + 1) / 2 (0.15 mm), the part along the
  // line is 30 nm.
  EXPECT_NEAR(c.trans_mean, d * drift * 50 * 51 / 2, 1e-9);

  // Random: as many; each one's error is that of its separation, growing with it.
  const RelationError& r = s.of(RelationKind::kRandom);
  ASSERT_EQ(r.total, 120u);
  ASSERT_EQ(r.matched, 120u);
  const RelationSample* longest = &r.samples.front();
  double largest = 0.0;
  for (const RelationSample& q : r.samples) {
    const int n = stepsBetween(q.t1, q.t2);
    EXPECT_NEAR(q.trans, driftTranslationError(n, d, drift), 1e-9) << n;
    EXPECT_NEAR(q.rot, radToDeg(n * drift), 1e-9) << n;
    if (q.t2 - q.t1 > longest->t2 - longest->t1) longest = &q;
    largest = std::max(largest, q.trans);
  }
  EXPECT_EQ(longest->trans, largest);
  EXPECT_EQ(r.trans_max, largest);
  // A third of the run apart on average (40 s, 20 m turned by 1.3 deg: ~0.23 m), far more than
  // over 1 s (0.15 mm).
  EXPECT_GT(r.trans_mean, 100 * c.trans_mean);

  // A straight line never comes back: no revisit, and that is no error.
  EXPECT_EQ(s.of(RelationKind::kRevisit).total, 0u);
  EXPECT_EQ(revisits.candidates, 0u);
  // One key pose per 0.2 m, at the first scan (1 cm apart) that reaches it.
  EXPECT_GE(revisits.key_poses, static_cast<std::size_t>(60.0 / (kRevisitKeySpacing + 0.01)));
  EXPECT_LE(revisits.key_poses, static_cast<std::size_t>(60.0 / kRevisitKeySpacing) + 1);
  // All together: the two kinds' relations.
  EXPECT_EQ(s.all.total, 240u);
  EXPECT_NEAR(s.all.trans_mean, (c.trans_mean + r.trans_mean) / 2, 1e-12);
  EXPECT_EQ(s.all.trans_max, std::max(c.trans_max, r.trans_max));
}

TEST(RelationError, RevisitErrorIsTheLoopMisclosure) {
  // A 5 m circle at 0.5 m/s (one lap in 62.8 s) for 1.9 laps, and an estimate that drifts by
  // c m/s along x (a bias in the world frame). Any relation's error is then c (t2 - t1), and a
  // revisit one lap later has the misclosure of the estimated loop, c * 62.8 s = 0.63 m.
  const double radius = 5.0, speed = 0.5, lap = 2 * M_PI * radius / speed, c = 0.01;
  const auto truth = circle(1.9 * lap, radius, speed);
  std::vector<TimedPose> est = truth;
  for (auto& p : est) p.pose.x += c * p.stamp;
  RevisitStats st;
  const auto rel = makeRelations(truth, {}, &st);
  const RelationScores s = scoreRelationsByKind(est, rel);
  for (const RelationSample& q : s.all.samples) EXPECT_NEAR(q.trans, c * (q.t2 - q.t1), 1e-9);

  const RelationError& c1 = s.of(RelationKind::kConsecutive);
  EXPECT_EQ(c1.total, 119u);
  EXPECT_NEAR(c1.trans_mean, c * 1.0, 1e-9);

  // As many revisits as consecutive relations (there are far more candidates), each one lap
  // apart give or take the 1 m radius (2 s at 0.5 m/s), so their error is the misclosure.
  const RelationError& v = s.of(RelationKind::kRevisit);
  ASSERT_EQ(v.total, c1.total);
  EXPECT_EQ(v.matched, v.total);
  EXPECT_GT(st.candidates, 5 * v.total);
  const double within = 2 * radius * std::asin(1.0 / (2 * radius)) / speed;  // 1 m chord: 2.003 s
  for (const auto& q : relationsOfKind(rel, RelationKind::kRevisit)) {
    EXPECT_NEAR(q.t2 - q.t1, lap, within + 1e-9);
    EXPECT_LE(distance(poseAt(truth, q.t1), poseAt(truth, q.t2)), 1.0);
  }
  EXPECT_NEAR(v.trans_mean, c * lap, c * within);
  EXPECT_NEAR(v.trans_mean, 0.628, 0.03);
  EXPECT_NEAR(v.rot_mean, 0.0, 1e-9);
}

TEST(RelationError, AScaleErrorClosesTheLoop) {
  // Positions 2 % too large about the circle's centre, headings exact: each relation's error is
  // 2 % of the true distance between its poses, so a revisit's is at most 2 % of the radius
  // (the scaled loop still closes) while random pairs see up to 2 % of the diameter.
  const double s = 0.02;
  const auto truth = circle(120.0, 5.0, 0.5);
  std::vector<TimedPose> est = truth;
  for (auto& p : est) p.pose.x *= 1 + s, p.pose.y *= 1 + s;
  const auto rel = makeRelations(truth);
  ASSERT_GT(count(rel, RelationKind::kRevisit), 50u);
  const RelationScores sc = scoreRelationsByKind(est, rel);
  for (const RelationSample& q : sc.all.samples) {
    EXPECT_NEAR(q.trans, s * distance(poseAt(truth, q.t1), poseAt(truth, q.t2)), 1e-12);
    EXPECT_NEAR(q.rot, 0.0, 1e-9);
  }
  EXPECT_LE(sc.of(RelationKind::kRevisit).trans_max, s * 1.0 + 1e-12);
  EXPECT_NEAR(sc.of(RelationKind::kConsecutive).trans_mean, s * 0.5, 1e-4);  // 0.5 m chords
  EXPECT_GT(sc.of(RelationKind::kRandom).trans_max, s * 8.0);
}

TEST(RelationError, RandomPairsAreDeterministicAndSpreadOverTheRun) {
  const auto truth = straightLine(100.0, 0.5);  // 5,001 scans
  const auto a = makeRandomRelations(truth, 2000, 7);
  ASSERT_EQ(a.size(), 2000u);
  const auto b = makeRandomRelations(truth, 2000, 7);
  const auto other = makeRandomRelations(truth, 2000, 8);
  std::size_t same = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].t1, b[k].t1);
    EXPECT_EQ(a[k].t2, b[k].t2);
    same += a[k].t1 == other[k].t1 && a[k].t2 == other[k].t2;
  }
  EXPECT_LT(same, 10u);

  // Distinct pairs, t1 < t2, sorted, the truth's own motion, kind random.
  std::set<std::pair<double, double>> distinct;
  std::array<int, 10> bins{};
  double separation = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const PoseRelation& q = a[k];
    EXPECT_EQ(q.kind, RelationKind::kRandom);
    EXPECT_LT(q.t1, q.t2);
    if (k > 0) {
      EXPECT_TRUE(a[k - 1].t1 < q.t1 || (a[k - 1].t1 == q.t1 && a[k - 1].t2 < q.t2));
    }
    distinct.insert({q.t1, q.t2});
    EXPECT_NEAR(q.delta.x, 0.5 * (q.t2 - q.t1), 1e-9);
    for (double t : {q.t1, q.t2})
      ++bins[std::min<std::size_t>(9, static_cast<std::size_t>(t / 10.0))];
    separation += q.t2 - q.t1;
  }
  EXPECT_EQ(distinct.size(), a.size());
  // Every scan equally likely at either end: 400 of the 4,000 ends per tenth of the run.
  for (int c : bins) EXPECT_NEAR(c, 400, 80);
  // Two scans drawn uniformly are a third of the run apart on average.
  EXPECT_NEAR(separation / a.size(), 100.0 / 3, 2.0);

  // A short run has fewer pairs than asked for: all of them.
  const std::vector<TimedPose> five(truth.begin(), truth.begin() + 5);
  EXPECT_EQ(makeRandomRelations(five, 100, 1).size(), 10u);
  EXPECT_TRUE(makeRandomRelations(five, 0, 1).empty());
  EXPECT_TRUE(makeRandomRelations({truth.front()}, 5, 1).empty());
  // By default as many as there are consecutive relations; random_count says otherwise.
  RelationOptions o;
  EXPECT_EQ(count(makeRelations(truth, o), RelationKind::kRandom), 100u);
  o.random_count = 33;
  o.kinds = {RelationKind::kRandom};
  const auto only = makeRelations(truth, o);
  EXPECT_EQ(only.size(), 33u);
  EXPECT_EQ(count(only, RelationKind::kRandom), 33u);
}

// A hub and four 6 m arms, driven out and back three times round at 0.5 m/s (~290 s): the hub
// is passed twelve times, each arm three times, 96 s apart.
std::vector<TimedPose> star() {
  std::vector<std::pair<double, double>> wp{{0, 0}};
  for (int round = 0; round < 3; ++round) {
    for (auto [dx, dy] : {std::pair{1.0, 0.0}, {0.0, 1.0}, {-1.0, 0.0}, {0.0, -1.0}}) {
      wp.push_back({6 * dx, 6 * dy});
      wp.push_back({0, 0});
    }
  }
  return polyline(wp, 0.5);
}

// The key poses as the header says: the first, then one per kRevisitKeySpacing of travel.
std::vector<std::size_t> keyPoses(const std::vector<TimedPose>& t) {
  std::vector<std::size_t> keys{0};
  double travelled = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    travelled += distance(t[k - 1].pose, t[k].pose);
    if (travelled >= kRevisitKeySpacing) keys.push_back(k), travelled = 0;
  }
  return keys;
}

TEST(RelationError, RevisitsRespectRadiusAndGapAndFindEveryPair) {
  const auto truth = star();
  const double radius = 0.7, gap = 40.0;
  // Every pair of key poses, by brute force.
  const auto keys = keyPoses(truth);
  std::set<std::pair<double, double>> expected;
  for (std::size_t a = 0; a < keys.size(); ++a)
    for (std::size_t b = a + 1; b < keys.size(); ++b) {
      const TimedPose &p = truth[keys[a]], &q = truth[keys[b]];
      if (distance(p.pose, q.pose) <= radius && q.stamp - p.stamp > gap)
        expected.insert({p.stamp, q.stamp});
    }
  ASSERT_GT(expected.size(), 500u);
  RevisitStats st;
  const auto all = makeRevisitRelations(truth, radius, gap, 1000000, 3, &st);
  EXPECT_EQ(st.key_poses, keys.size());
  EXPECT_EQ(st.candidates, expected.size());
  ASSERT_EQ(all.size(), expected.size());
  for (const PoseRelation& q : all) {
    EXPECT_EQ(q.kind, RelationKind::kRevisit);
    EXPECT_EQ(expected.count({q.t1, q.t2}), 1u) << q.t1 << " " << q.t2;
    EXPECT_LE(distance(poseAt(truth, q.t1), poseAt(truth, q.t2)), radius);
    EXPECT_GT(q.t2 - q.t1, gap);
    const Pose2D delta = poseAt(truth, q.t1).inverse().compose(poseAt(truth, q.t2));
    EXPECT_NEAR(q.delta.x, delta.x, 1e-12);
    EXPECT_NEAR(q.delta.theta, delta.theta, 1e-12);
  }
  // A larger gap or a smaller radius: fewer, and still within both.
  const auto strict = makeRevisitRelations(truth, 0.3, 100.0, 1000000, 3);
  EXPECT_LT(strict.size(), all.size());
  EXPECT_FALSE(strict.empty());
  for (const PoseRelation& q : strict) {
    EXPECT_LE(distance(poseAt(truth, q.t1), poseAt(truth, q.t2)), 0.3);
    EXPECT_GT(q.t2 - q.t1, 100.0);
  }
  // No pair is more than the run apart.
  EXPECT_TRUE(makeRevisitRelations(truth, radius, truth.back().stamp, 100, 3).empty());
}

TEST(RelationError, RevisitSubsampleIsSpreadOverThePlaces) {
  const auto truth = star();
  const double radius = 1.0, gap = 30.0;
  RevisitStats st;
  const auto all = makeRevisitRelations(truth, radius, gap, 1000000, 1, &st);
  // The cell of a pair's first pose, as the search groups them.
  auto place = [&](const PoseRelation& q) {
    const Pose2D& p = poseAt(truth, q.t1);
    return std::pair<long, long>(std::lround(std::floor(p.x / radius)),
                                 std::lround(std::floor(p.y / radius)));
  };
  std::map<std::pair<long, long>, std::size_t> per_place;
  for (const auto& q : all) ++per_place[place(q)];
  EXPECT_EQ(per_place.size(), st.places);
  ASSERT_GT(st.places, 20u);  // the hub's four cells and the arms' cells
  // The hub's four cells hold far more than their share of the places' pairs (30 % for 4 of 23
  // places): uniform over pairs would mostly measure the hub.
  std::size_t hub = 0;
  for (const auto& [cell, n] : per_place) {
    if ((cell.first == 0 || cell.first == -1) && (cell.second == 0 || cell.second == -1)) hub += n;
  }
  const double hub_share = static_cast<double>(hub) / all.size();
  EXPECT_GT(hub_share, 1.5 * 4 / st.places) << hub << " of " << all.size();

  // Fewer than there are places: every pick from another place.
  const std::size_t few = st.places / 2;
  const auto picked = makeRevisitRelations(truth, radius, gap, few, 1);
  ASSERT_EQ(picked.size(), few);
  std::set<std::pair<long, long>> places;
  for (const auto& q : picked) places.insert(place(q));
  EXPECT_EQ(places.size(), few);
  // Twice as many as places: one from each place per round, so each place gives two (or all it
  // has), and none more than the rounds needed to reach the number.
  const std::size_t cap = 2 * st.places;
  std::size_t rounds = 0;
  for (std::size_t taken = 0; taken < cap; ++rounds) {
    taken = 0;
    for (const auto& [cell, n] : per_place) taken += std::min(n, rounds + 1);
  }
  const auto twice = makeRevisitRelations(truth, radius, gap, cap, 1);
  ASSERT_EQ(twice.size(), cap);
  std::map<std::pair<long, long>, std::size_t> n_twice;
  for (const auto& q : twice) ++n_twice[place(q)];
  for (const auto& [cell, n] : per_place) {
    EXPECT_GE(n_twice[cell], std::min<std::size_t>(2, n));
    EXPECT_LE(n_twice[cell], rounds);
  }
  // Deterministic for a seed; another seed picks other pairs.
  const auto again = makeRevisitRelations(truth, radius, gap, few, 1);
  const auto other = makeRevisitRelations(truth, radius, gap, few, 2);
  ASSERT_EQ(again.size(), picked.size());
  bool differs = false;
  for (std::size_t k = 0; k < few; ++k) {
    EXPECT_EQ(again[k].t1, picked[k].t1);
    EXPECT_EQ(again[k].t2, picked[k].t2);
    differs |= other[k].t1 != picked[k].t1 || other[k].t2 != picked[k].t2;
  }
  EXPECT_TRUE(differs);
  // makeRelations caps the revisits at the consecutive relations' number.
  const auto rel = makeRelations(truth);
  EXPECT_EQ(count(rel, RelationKind::kRevisit),
            std::min(st.candidates, count(rel, RelationKind::kConsecutive)));
}

TEST(RelationError, ConsecutiveRelationsAsBefore) {
  const auto truth = straightLine(10.0, 0.5);
  const auto rel = makeConsecutiveRelations(truth, 1.0);
  ASSERT_EQ(rel.size(), 10u);
  for (std::size_t k = 0; k < rel.size(); ++k) {
    EXPECT_NEAR(rel[k].t1, static_cast<double>(k), 1e-9);
    EXPECT_NEAR(rel[k].t2, k + 1.0, 1e-9);
    EXPECT_NEAR(rel[k].delta.x, 0.5, 1e-9);
    EXPECT_EQ(rel[k].kind, RelationKind::kConsecutive);
  }
  RelationOptions o;
  o.kinds = {RelationKind::kConsecutive};
  const auto only = makeRelations(truth, o);
  ASSERT_EQ(only.size(), rel.size());
  EXPECT_EQ(formatRelations(only), formatRelations(rel));
  EXPECT_EQ(makeConsecutiveRelations(truth, 2.5).size(), 4u);
}

TEST(RelationError, NamesPathsAndFileLines) {
  for (RelationKind k : kAllRelationKinds) EXPECT_EQ(*parseRelationKind(relationKindName(k)), k);
  const auto bad = parseRelationKind("loop");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("loop"), std::string::npos);
  EXPECT_EQ(relationPathForKind("out/lab.rel", RelationKind::kRevisit), "out/lab.revisit.rel");
  EXPECT_EQ(relationPathForKind("lab", RelationKind::kRandom), "lab.random");
  EXPECT_EQ(relationPathForKind("a.d/lab", RelationKind::kRandom), "a.d/lab.random");
  EXPECT_EQ(relationPathForKind("lab.rel20", RelationKind::kConsecutive), "lab.consecutive.rel20");
  const PoseRelation q{1.5, 2.5, {0.1234567, -2.0, 3.0}, RelationKind::kRandom};
  EXPECT_EQ(formatRelations({q}), "1.500000000 2.500000000 0.123457 -2.000000 0 0 0 3.000000\n");
  EXPECT_EQ(formatRelations({q}, 6), "1.500000 2.500000 0.123457 -2.000000 0 0 0 3.000000\n");
  RelationOptions o;
  EXPECT_TRUE(validate(o));
  o.revisit_radius = 0;
  EXPECT_NE(validate(o).error().find("revisit_radius"), std::string::npos);
  o = {};
  o.step = -1;
  EXPECT_NE(validate(o).error().find("step"), std::string::npos);
  o = {};
  o.revisit_min_gap = -1;
  EXPECT_NE(validate(o).error().find("revisit_min_gap"), std::string::npos);
}

// The files `lidarmap-cli truth` writes, scored by slam_score.py: the same numbers per kind and
// for all of them as scoreRelationsByKind, up to the files' rounding (1e-6 m / rad in the
// relations; trajectory written with 9 decimals here).
TEST(RelationError, FilesScoreTheSameInSlamScorePy) {
  if (!testing::slamScoreAvailable()) GTEST_SKIP() << "python3 or slam_score.py not available";
  const auto truth = circle(130.0, 5.0, 0.5);
  auto est = withHeadingDrift(truth, degToRad(2.0) / 3000);
  for (auto& p : est) p.pose.x += 0.002 * p.stamp;
  const auto rel = makeRelations(truth);
  for (RelationKind k : kAllRelationKinds) ASSERT_GT(count(rel, k), 50u);
  const RelationScores s = scoreRelationsByKind(est, rel);
  testing::TempDir dir;
  auto write = [](const std::string& path, const std::string& text) {
    PendingFile f;
    return f.write(path, text).ok() && f.commit().ok();
  };
  std::string traj;
  char buf[128];
  for (const auto& p : est) {
    std::snprintf(buf, sizeof buf, "%.9f %.9f %.9f %.9f\n", p.stamp, p.pose.x, p.pose.y,
                  p.pose.theta);
    traj += buf;
  }
  ASSERT_TRUE(write(dir.file("est.txt"), traj));
  const std::string all = dir.file("truth.rel");
  ASSERT_TRUE(write(all, formatRelations(rel)));
  for (RelationKind k : kAllRelationKinds)
    ASSERT_TRUE(write(relationPathForKind(all, k), formatRelations(relationsOfKind(rel, k))));

  for (std::size_t k = 0; k <= kRelationKindCount; ++k) {
    const bool whole = k == kRelationKindCount;
    const std::string file = whole ? all : relationPathForKind(all, kAllRelationKinds[k]);
    const RelationError& e = whole ? s.all : s.by_kind[k];
    const auto py = testing::pythonScore(dir.file("est.txt"), file, dir.file("per.txt"));
    ASSERT_TRUE(py) << file;
    EXPECT_EQ(py->total, e.total) << file;
    EXPECT_EQ(py->matched, e.matched) << file;
    EXPECT_NEAR(py->trans_mean, e.trans_mean, 1.5e-5) << file;
    EXPECT_NEAR(py->trans_std, e.trans_std, 1.5e-5) << file;
    EXPECT_NEAR(py->trans_max, e.trans_max, 1.5e-5) << file;
    EXPECT_NEAR(py->rot_mean, e.rot_mean, 1e-4) << file;
    EXPECT_NEAR(py->rot_std, e.rot_std, 1e-4) << file;
    EXPECT_NEAR(py->rot_max, e.rot_max, 1e-4) << file;
    ASSERT_EQ(py->per_relation.size(), e.samples.size());
    for (std::size_t j = 0; j < e.samples.size(); ++j) {
      const RelationSample& q = e.samples[j];
      EXPECT_NEAR(py->per_relation[j][0], q.t1, 1e-6);
      EXPECT_NEAR(py->per_relation[j][1], q.t2, 1e-6);
      // The relation's yaw rounded by 5e-7 rad moves the error by that much times its length.
      EXPECT_NEAR(py->per_relation[j][2], q.trans, 1e-6 * (1 + 11.0)) << file << " " << j;
      EXPECT_NEAR(py->per_relation[j][3], q.rot, 1e-4) << file << " " << j;
    }
  }
  // A kind without relations is an empty file: slam_score.py says so (exit status 2).
  const auto line = straightLine(60.0, 0.5);
  const std::string none = dir.file("line.revisit.rel");
  ASSERT_TRUE(write(none, formatRelations(makeRevisitRelations(line, 1.0, 30.0, 60, 1))));
  EXPECT_EQ(testing::readFile(none), "");
  EXPECT_FALSE(testing::pythonScore(dir.file("est.txt"), none, dir.file("per.txt")));
}

TEST(RelationError, ScoresEachKindAndAll) {
  const auto truth = circle(100.0, 5.0, 0.5);
  std::vector<TimedPose> est = truth;
  for (auto& p : est) p.pose.y += 0.001 * p.stamp;
  const auto rel = makeRelations(truth);
  const RelationScores s = scoreRelationsByKind(est, rel);
  std::size_t total = 0;
  for (RelationKind k : kAllRelationKinds) {
    const RelationError& e = s.of(k);
    EXPECT_EQ(e.total, count(rel, k));
    total += e.total;
    for (const auto& q : e.samples) EXPECT_EQ(q.kind, k);
  }
  EXPECT_EQ(s.all.total, total);
  EXPECT_EQ(s.all.total, rel.size());
  const RelationError direct = scoreRelations(est, rel);
  EXPECT_EQ(direct.trans_mean, s.all.trans_mean);
  EXPECT_EQ(direct.rot_max, s.all.rot_max);
  // Only a trajectory's first half: the later stamps find no pose within 0.1 s.
  const std::vector<TimedPose> half(est.begin(), est.begin() + est.size() / 2);
  const RelationScores h = scoreRelationsByKind(half, rel);
  EXPECT_LT(h.all.matched, h.all.total);
  EXPECT_EQ(h.of(RelationKind::kRevisit).matched, 0u);  // 30 s apart on a 62.8 s loop, none in 50 s
}

}  // namespace
}  // namespace lidarmap::slam
