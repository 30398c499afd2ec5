#include "session/compare_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "io/recording_io.h"
#include "slam/relation_error.h"
#include "testing/sim_recording.h"
#include "testing/slam_score.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace lidarmap::session {
namespace {

using testing::labRecording;

CompareOptions twoConfigs(const std::string& a, const std::string& b) {
  CompareOptions o;
  o.configs[0].label = "A";
  o.configs[0].mapper = *slam::MapperRegistry::global().defaults(a);
  o.configs[1].label = "B";
  o.configs[1].mapper = *slam::MapperRegistry::global().defaults(b);
  return o;
}

// The lab tour's first 8 s (401 scans at 50 Hz, ground truth and wheel odometry), shared.
const io::Recording& lab() {
  static const auto rec = labRecording(8.0);
  return *rec;
}

TEST(CompareRun, IdenticalConfigurationsGiveNoDifference) {
  auto r = compareMappers(lab(), twoConfigs("hector", "hector"));
  ASSERT_TRUE(r) << r.error();
  EXPECT_FALSE(r->cancelled);
  ASSERT_EQ(r->runs[0].scans, lab().scans.size());
  ASSERT_EQ(r->runs[1].scans, lab().scans.size());
  ASSERT_EQ(r->difference.size(), lab().scans.size());
  EXPECT_EQ(r->max_translation_difference, 0.0);
  EXPECT_EQ(r->max_rotation_difference, 0.0);
  // Two threads, the same deterministic mapper: the same map, cell for cell.
  ASSERT_TRUE(r->runs[0].map && r->runs[1].map);
  EXPECT_EQ(r->runs[0].map->cells, r->runs[1].map->cells);
  EXPECT_GT(r->runs[0].map->known_cells, 1000u);
  ASSERT_TRUE(r->has_ground_truth);
  ASSERT_TRUE(r->runs[0].error && r->runs[1].error);
  EXPECT_EQ(r->runs[0].error->all.trans_mean, r->runs[1].error->all.trans_mean);
}

// The particle filter runs its own worker threads inside each run: still the same result.
TEST(CompareRun, TwoParticleFiltersOnTwoThreadsAgree) {
  CompareOptions o = twoConfigs("rbpf", "rbpf");
  for (CompareConfig& c : o.configs) ASSERT_TRUE(c.mapper.options().set("particles", 10.0));
  // The result depends on the seed only.
  ASSERT_TRUE(o.configs[1].mapper.options().set("threads", 1.0));
  auto r = compareMappers(lab(), o);
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->difference.size(), lab().scans.size());
  EXPECT_EQ(r->max_translation_difference, 0.0);
  EXPECT_EQ(r->max_rotation_difference, 0.0);
  ASSERT_TRUE(r->runs[0].map && r->runs[1].map);
  EXPECT_EQ(r->runs[0].map->cells, r->runs[1].map->cells);
  EXPECT_NE(r->runs[0].stats.find("odometry=wheel+hector"), std::string::npos) << r->runs[0].stats;
}

TEST(CompareRun, HectorAndLaserOdometryDiffer) {
  auto r = compareMappers(lab(), twoConfigs("hector", "odometry"));
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->difference.size(), lab().scans.size());
  // Aligned at the first pose, both start at the origin.
  EXPECT_EQ(r->difference.front().translation, 0.0);
  EXPECT_GT(r->max_translation_difference, 1e-3);
  EXPECT_GT(r->mean_translation_difference, 0.0);
  EXPECT_LT(r->max_translation_difference, 1.0);  // both follow the robot through the lab
  EXPECT_NEAR(r->difference.back().stamp, lab().duration(), 1e-9);
  // Both scored against the ground truth on every relation (8 s: 8 relations 1 s apart, as many
  // random pairs, no revisit: nothing is 30 s apart).
  ASSERT_TRUE(r->has_ground_truth);
  using slam::RelationKind;
  EXPECT_EQ(slam::relationsOfKind(r->relations, RelationKind::kConsecutive).size(), 8u);
  EXPECT_EQ(slam::relationsOfKind(r->relations, RelationKind::kRandom).size(), 8u);
  EXPECT_EQ(slam::relationsOfKind(r->relations, RelationKind::kRevisit).size(), 0u);
  EXPECT_EQ(r->relations.size(), 16u);
  EXPECT_EQ(r->revisit_stats.candidates, 0u);
  for (const auto& run : r->runs) {
    ASSERT_TRUE(run.error);
    EXPECT_EQ(run.error->all.matched, r->relations.size());
    const slam::RelationError& e = run.error->of(RelationKind::kConsecutive);
    EXPECT_EQ(e.matched, 8u);
    EXPECT_GT(e.trans_mean, 0.0);
    EXPECT_LT(e.trans_mean, 0.1);
    EXPECT_GE(e.trans_max, e.trans_mean);
    EXPECT_EQ(run.error->of(RelationKind::kRandom).matched, 8u);
    EXPECT_EQ(run.error->of(RelationKind::kRevisit).total, 0u);
    EXPECT_FALSE(run.stats.empty());
    EXPECT_GT(run.scans_per_second, 0.0);
    ASSERT_TRUE(run.map);
    EXPECT_GT(run.map->occupied_cells, 100u);
  }
  EXPECT_NE(r->runs[0].error->all.trans_mean, r->runs[1].error->all.trans_mean);
}

// Each kind's file and the one with all of them, as Save Results writes them, scored by
// slam_score.py: the window's figures. The revisits' gap is 2 s so that 8 s of the lab have some.
TEST(CompareRun, RelationErrorMatchesSlamScorePy) {
  if (!testing::slamScoreAvailable()) GTEST_SKIP() << "python3 or slam_score.py not available";
  CompareOptions o = twoConfigs("hector", "odometry");
  o.relations.revisit_min_gap = 2.0;
  auto r = compareMappers(lab(), o);
  ASSERT_TRUE(r) << r.error();
  for (slam::RelationKind k : slam::kAllRelationKinds)
    ASSERT_GT(slam::relationsOfKind(r->relations, k).size(), 0u) << slam::relationKindName(k);
  testing::TempDir dir;
  ASSERT_TRUE(saveCompareResult(*r, dir.path()));
  for (int i = 0; i < 2; ++i) {
    const std::string traj = dir.file(i == 0 ? "trajectory_a.txt" : "trajectory_b.txt");
    for (std::size_t k = 0; k <= slam::kRelationKindCount; ++k) {
      const bool all = k == slam::kRelationKindCount;
      const std::string rel =
          all ? dir.file("relations.txt")
              : slam::relationPathForKind(dir.file("relations.txt"), slam::kAllRelationKinds[k]);
      const slam::RelationError& e = all ? r->runs[i].error->all : r->runs[i].error->by_kind[k];
      const auto py = testing::pythonScore(traj, rel, dir.file("per.txt"));
      ASSERT_TRUE(py) << rel;
      EXPECT_EQ(py->total, e.total) << rel;
      EXPECT_EQ(py->matched, e.matched) << rel;
      // The files round poses to 1e-6 m / rad (5.7e-5 deg).
      EXPECT_NEAR(py->trans_mean, e.trans_mean, 1e-5) << "run " << i << " " << rel;
      EXPECT_NEAR(py->trans_max, e.trans_max, 1e-5) << "run " << i << " " << rel;
      EXPECT_NEAR(py->rot_mean, e.rot_mean, 1e-3) << "run " << i << " " << rel;
      EXPECT_NEAR(py->rot_max, e.rot_max, 1e-3) << "run " << i << " " << rel;
      ASSERT_EQ(py->per_relation.size(), e.samples.size());
      for (std::size_t j = 0; j < e.samples.size(); ++j) {
        EXPECT_NEAR(py->per_relation[j][0], e.samples[j].t1, 1e-6);
        EXPECT_NEAR(py->per_relation[j][2], e.samples[j].trans, 1e-5) << "relation " << j;
        EXPECT_NEAR(py->per_relation[j][3], e.samples[j].rot, 1e-3) << "relation " << j;
      }
    }
  }
}

// From first principles: an estimate whose positions are the truth's scaled by (1 + s) about the
// origin, headings exact, has relation errors s * |p_j - p_i| and no rotational error.
TEST(RelationError, ScaledTrajectoryFromFirstPrinciples) {
  std::vector<slam::TimedPose> truth, est;
  for (const auto& s : lab().scans) truth.push_back({s.scan.stamp, *s.truth});
  const double scale = 0.03;
  for (auto p : truth) {
    p.pose.x *= 1 + scale;
    p.pose.y *= 1 + scale;
    est.push_back(p);
  }
  const auto rel = slam::makeConsecutiveRelations(truth, 1.0);
  ASSERT_EQ(rel.size(), 8u);
  double sum = 0, mx = 0;
  for (const auto& q : rel) {
    EXPECT_NEAR(q.t2 - q.t1, 1.0, 0.011);
    const double d = scale * std::hypot(q.delta.x, q.delta.y);
    sum += d;
    mx = std::max(mx, d);
  }
  const slam::RelationError e = slam::scoreRelations(est, rel);
  EXPECT_EQ(e.matched, rel.size());
  EXPECT_NEAR(e.trans_mean, sum / rel.size(), 1e-12);
  EXPECT_NEAR(e.trans_max, mx, 1e-12);
  EXPECT_NEAR(e.rot_mean, 0.0, 1e-9);
  // A stamp 6 ms from the nearest pose (scans 20 ms apart) matches with tol 7 ms, not with 5 ms.
  std::vector<slam::PoseRelation> off = rel;
  for (auto& q : off) q.t1 += 0.006;
  EXPECT_EQ(slam::scoreRelations(est, off, 0.005).matched, 0u);
  EXPECT_EQ(slam::scoreRelations(est, off, 0.007).matched, rel.size());
}

TEST(CompareRun, ProgressReturningFalseStopsBothRunsEarly) {
  CompareOptions o = twoConfigs("hector", "odometry");
  o.progress_every = 10;
  // Run 0 asks to stop at 40 scans, but only once run 1 is in its first callback (at 10 scans;
  // a thread may start late on a loaded machine), and run 1 waits there until run 0 has asked,
  // so that both are stopped early whatever the threads' speeds; run 1 must then see the stop.
  std::atomic<bool> asked{false}, run1_waiting{false};
  o.progress = [&](int run, std::size_t done, std::size_t) {
    if (run == 0 && done >= 40) {
      for (int i = 0; i < 20000 && !run1_waiting; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      asked = true;
      return false;
    }
    if (run == 1 && done == 10) {
      run1_waiting = true;
      for (int i = 0; i < 20000 && !asked; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      // Run 0 raises the stop flag right after its callback returns false.
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return true;
  };
  auto r = compareMappers(lab(), o);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(asked.load());
  EXPECT_TRUE(r->cancelled);
  EXPECT_EQ(r->runs[0].scans, 40u);
  EXPECT_EQ(r->runs[1].scans, 10u);
  EXPECT_EQ(r->difference.size(), 10u);
}

TEST(CompareRun, BackgroundRunOnABagMatchesTheBlockingOne) {
  testing::TempDir dir;
  const std::string bag = dir.file("lab.bag");
  io::Recording rec = lab();
  for (auto& s : rec.scans.memory()) s.scan.stamp += 1.7e9;  // a host clock, as recorded
  ASSERT_TRUE(io::writeRosBag(rec, bag));
  CompareOptions o = twoConfigs("hector", "odometry");
  std::atomic<int> finished{0};
  CompareRun run(bag, o);
  run.start([&] { ++finished; });
  run.wait();
  ASSERT_TRUE(run.finished());
  EXPECT_EQ(finished.load(), 1);
  ASSERT_TRUE(run.result()) << run.result().error();
  const CompareResult& bg = *run.result();
  EXPECT_EQ(run.progress(0).done, rec.scans.size());
  EXPECT_EQ(run.progress(1).total, rec.scans.size());
  auto direct = compareMappers(*io::openRecording(bag), o);
  ASSERT_TRUE(direct);
  ASSERT_EQ(bg.difference.size(), direct->difference.size());
  EXPECT_EQ(bg.max_translation_difference, direct->max_translation_difference);
  ASSERT_TRUE(bg.runs[0].error && direct->runs[0].error);
  EXPECT_EQ(bg.runs[0].error->all.trans_mean, direct->runs[0].error->all.trans_mean);
  EXPECT_EQ(bg.relations.size(), direct->relations.size());
  EXPECT_TRUE(bg.has_ground_truth);
}

TEST(CompareRun, CancelStopsABackgroundRun) {
  CompareOptions o = twoConfigs("hector", "hector");
  auto rec = labRecording(30.0);  // 1501 scans
  std::atomic<bool> seen{false};
  o.progress_every = 5;
  o.progress = [&](int, std::size_t done, std::size_t) {
    if (done >= 20) seen = true;
    return true;
  };
  CompareRun run(rec, o);
  run.start();
  while (!seen && !run.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  run.cancel();
  run.wait();
  ASSERT_TRUE(run.result()) << run.result().error();
  EXPECT_TRUE(run.result()->cancelled);
  EXPECT_LT(run.result()->runs[0].scans, rec->scans.size());
  EXPECT_LT(run.result()->runs[1].scans, rec->scans.size());
}

TEST(CompareRun, AnUnreadableRecordingIsAClearError) {
  testing::TempDir dir;
  const std::string path = dir.file("missing.bag");
  CompareRun run(path, twoConfigs("hector", "odometry"));
  run.start();
  run.wait();
  ASSERT_FALSE(run.result());
  EXPECT_NE(run.result().error().find("missing.bag"), std::string::npos) << run.result().error();
}

TEST(CompareRun, SavesTheComparisonIntoADirectory) {
  auto r = compareMappers(lab(), twoConfigs("hector", "odometry"));
  ASSERT_TRUE(r) << r.error();
  testing::TempDir dir;
  const std::string out = dir.file("out/nested");
  ASSERT_TRUE(saveCompareResult(*r, out));
  const auto a = testing::readLines(out + "/trajectory_a.txt");
  const auto b = testing::readLines(out + "/trajectory_b.txt");
  const auto rel = testing::readLines(out + "/relations.txt");
  const auto diff = testing::readLines(out + "/difference.txt");
  ASSERT_EQ(a.size(), lab().scans.size());
  ASSERT_EQ(b.size(), lab().scans.size());
  EXPECT_EQ(rel.size(), r->relations.size());
  // Each kind's own file next to it (the lab's 8 s have no revisit: an empty file).
  for (slam::RelationKind k : slam::kAllRelationKinds) {
    const std::string path = slam::relationPathForKind(out + "/relations.txt", k);
    EXPECT_EQ(testing::readLines(path).size(), slam::relationsOfKind(r->relations, k).size())
        << path;
  }
  ASSERT_EQ(diff.size(), r->difference.size());
  // The last difference line is the last sample.
  double t = 0, tr = 0, rot = 0;
  ASSERT_EQ(std::sscanf(diff.back().c_str(), "%lf %lf %lf", &t, &tr, &rot), 3);
  EXPECT_NEAR(tr, r->difference.back().translation, 1e-6);
  // No temporary files are left behind.
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(out)) files += e.is_regular_file();
  EXPECT_EQ(files, 7u);
  // A directory that cannot be made is an error with its name.
  const Status bad = saveCompareResult(*r, out + "/trajectory_a.txt/x");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("trajectory_a.txt"), std::string::npos) << bad.error();
}

TEST(CompareRun, InvalidOptionsNameTheSide) {
  CompareOptions o = twoConfigs("hector", "hector");
  o.configs[1].mapper.options().setResolution(5.0);
  auto r = compareMappers(lab(), o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().rfind("B: ", 0), 0u) << r.error();
  EXPECT_NE(r.error().find("map_resolution"), std::string::npos) << r.error();
}

TEST(CompareRun, LoadsTheOptionsFileOfTheMapperKind) {
  testing::TempDir dir;
  {
    std::FILE* f = std::fopen(dir.file("h.yaml").c_str(), "w");
    std::fputs("map_resolution: 0.1\n", f);
    std::fclose(f);
  }
  const slam::MapperRegistry& registry = slam::MapperRegistry::global();
  Result<slam::MapperConfig> c = registry.load("hector", dir.file("h.yaml"));
  ASSERT_TRUE(c) << c.error();
  EXPECT_EQ(c->options().resolution(), 0.1);
  c = registry.load("odometry", dir.file("h.yaml"));  // not a laser_scan_matcher key
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().find("map_resolution"), std::string::npos) << c.error();
  c = registry.defaults("gmapping");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().find("hector, rbpf"), std::string::npos) << c.error();
  EXPECT_EQ(registry.defaults("rbpf")->name(), "rbpf");
}

}  // namespace
}  // namespace lidarmap::session
