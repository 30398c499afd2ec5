#include "slam/mapper_registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "slam/hector_mapper.h"
#include "slam/mappers/hector_adapter.h"
#include "slam/mappers/odometry_adapter.h"
#include "slam/mappers/rbpf_adapter.h"
#include "slam/particle_filter_mapper.h"
#include "slam/rbpf_odometry.h"
#include "slam/scan_matcher_odometry.h"
#include "testing/sim_recording.h"
#include "testing/temp_dir.h"

namespace lidarmap::slam {
namespace {

const io::Recording& lab() {
  static const auto rec = testing::labRecording(8.0);
  return *rec;
}

MapperConfig defaults(const std::string& name) {
  Result<MapperConfig> c = MapperRegistry::global().defaults(name);
  EXPECT_TRUE(c) << c.error();
  return std::move(c).value();
}

std::unique_ptr<Mapper> make(const MapperConfig& c) {
  Result<std::unique_ptr<Mapper>> m = MapperRegistry::global().make(c);
  EXPECT_TRUE(m) << m.error();
  return std::move(m).value();
}

void expectSameGrid(const OccupancyGrid& a, const OccupancyGrid& b) {
  EXPECT_EQ(a.width(), b.width());
  EXPECT_EQ(a.height(), b.height());
  EXPECT_EQ(a.originX(), b.originX());
  EXPECT_EQ(a.originY(), b.originY());
  EXPECT_TRUE(a.toPercent() == b.toPercent());
}

TEST(MapperRegistry, KnowsTheBuiltInMappersByName) {
  MapperRegistry registry;
  const std::vector<std::string> want = {"hector", "rbpf", "odometry"};
  EXPECT_EQ(registry.names(), want);
  EXPECT_EQ(registry.namesText(), "hector, rbpf or odometry");
  for (const MapperType* t : registry.types()) {
    EXPECT_FALSE(t->title.empty()) << t->name;
    EXPECT_FALSE(t->description.empty()) << t->name;
    EXPECT_FALSE(t->options_file.empty()) << t->name;
    const Result<MapperConfig> c = registry.defaults(t->name);
    ASSERT_TRUE(c) << c.error();
    EXPECT_EQ(c->name(), t->name);
    EXPECT_TRUE(c->options().validate()) << t->name;
    EXPECT_DOUBLE_EQ(c->options().resolution(), 0.05) << t->name;
    EXPECT_TRUE(registry.make(*c)) << t->name;
  }
  const Result<MapperConfig> unknown = registry.defaults("gmapping");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().find("'gmapping'"), std::string::npos) << unknown.error();
  EXPECT_NE(unknown.error().find("hector, rbpf or odometry"), std::string::npos);
  EXPECT_FALSE(registry.make(MapperConfig()));
}

TEST(MapperRegistry, AddsAMapperOnceByName) {
  MapperRegistry registry;
  MapperType t = hectorMapperType();
  EXPECT_FALSE(registry.add(t));  // the name is taken
  t.name = "hector2";
  EXPECT_TRUE(registry.add(t));
  EXPECT_EQ(registry.namesText(), "hector, rbpf, odometry or hector2");
  ASSERT_NE(registry.find("hector2"), nullptr);
  EXPECT_EQ(registry.find("hector2")->title, "Hector");
  EXPECT_TRUE(registry.defaults("hector2"));
  t.name.clear();
  EXPECT_FALSE(registry.add(t));
  // Options of one mapper do not make another.
  MapperConfig wrong("hector", registry.find("rbpf")->defaults());
  const auto m = registry.make(wrong);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().find("another mapper's"), std::string::npos) << m.error();
}

TEST(MapperOptions, SetByNameChecksTheKindAndValidateTheRange) {
  MapperConfig c = defaults("rbpf");
  MapperOptions& o = c.options();
  ASSERT_NE(o.spec("particles"), nullptr);
  EXPECT_EQ(o.spec("particles")->type, OptionType::kInt);
  EXPECT_TRUE(o.spec("particles")->control);
  EXPECT_EQ(std::get<double>(*o.get("particles")), 30.0);
  EXPECT_TRUE(o.set("particles", 7.0));
  EXPECT_EQ(c.as<RbpfMapperOptions>()->filter.particles, 7);
  EXPECT_FALSE(o.set("particles", 7.5));  // not an integer
  EXPECT_FALSE(o.set("particles", std::string("seven")));
  EXPECT_FALSE(o.set("no_such_option", 1.0));
  EXPECT_FALSE(o.get("no_such_option"));
  EXPECT_EQ(c.as<RbpfMapperOptions>()->filter.particles, 7);  // failures changed nothing
  // A choice: one of its texts.
  EXPECT_EQ(std::get<std::string>(*o.get("odometry_source")), "auto");
  EXPECT_TRUE(o.set("odometry_source", std::string("wheel")));
  EXPECT_EQ(c.as<RbpfMapperOptions>()->odometry_source, RbpfOdometrySource::kWheel);
  const Status bad = o.set("odometry_source", std::string("gps"));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("auto, wheel, wheel+hector, wheel+laser, laser, laser+wheel"),
            std::string::npos)
      << bad.error();
  EXPECT_FALSE(o.set("odometry_source", 1.0));
  // The range is validate()'s, with the option named.
  ASSERT_TRUE(o.set("particles", 0.0));
  const Status v = o.validate();
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().find("particles"), std::string::npos) << v.error();
  const auto m = MapperRegistry::global().make(c);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().rfind("rbpf: particles", 0), 0u) << m.error();
  // The map resolution is gmapping's delta.
  o.setResolution(0.1);
  EXPECT_EQ(c.as<RbpfMapperOptions>()->filter.delta, 0.1);
  EXPECT_EQ(c.as<HectorOptions>(), nullptr);
  // A bool.
  MapperConfig h = defaults("hector");
  EXPECT_TRUE(h.options().set("use_odometry", 1.0));
  EXPECT_TRUE(h.as<HectorOptions>()->use_odometry);
  EXPECT_FALSE(h.options().set("use_odometry", 0.5));
  EXPECT_EQ(formatOptionValue(*h.options().spec("use_odometry"), 1.0), "true");
  EXPECT_EQ(formatOptionValue(*h.options().spec("map_multi_res_levels"), 3.0), "3");
}

TEST(MapperOptions, ConfigsCopyTheirOptions) {
  MapperConfig a = defaults("hector");
  MapperConfig b = a;
  b.options().setResolution(0.1);
  EXPECT_EQ(a.options().resolution(), 0.05);
  EXPECT_EQ(b.options().resolution(), 0.1);
  a = b;
  EXPECT_EQ(a.options().resolution(), 0.1);
  b.options().setResolution(0.2);
  EXPECT_EQ(a.options().resolution(), 0.1);
}

TEST(MapperOptions, LoadTheMappersOwnFileFormats) {
  testing::TempDir dir;
  const auto write = [&dir](const char* name, const char* text) {
    std::FILE* f = std::fopen(dir.file(name).c_str(), "w");
    std::fputs(text, f);
    std::fclose(f);
    return dir.file(name);
  };
  const MapperRegistry& registry = MapperRegistry::global();
  // gmapping's names for rbpf, laser_scan_matcher's for odometry, hector_mapping's for hector.
  Result<MapperConfig> rbpf = registry.load("rbpf", write("g.yaml", "particles: 12\ndelta: 0.1\n"));
  ASSERT_TRUE(rbpf) << rbpf.error();
  EXPECT_EQ(rbpf->as<RbpfMapperOptions>()->filter.particles, 12);
  EXPECT_EQ(rbpf->options().resolution(), 0.1);
  Result<MapperConfig> odo = registry.load("odometry", write("l.yaml", "kf_dist_linear: 0.2\n"));
  ASSERT_TRUE(odo) << odo.error();
  EXPECT_EQ(odo->as<OdometryMapperOptions>()->matcher.kf_dist_linear, 0.2);
  EXPECT_EQ(odo->as<OdometryMapperOptions>()->map_resolution, HectorOptions{}.map_resolution);
  // Strict: another mapper's key fails naming it, and the options stay as they were.
  MapperConfig h = defaults("hector");
  h.options().setResolution(0.1);
  const Status s = h.options().load(dir.file("g.yaml"));
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("particles"), std::string::npos) << s.error();
  EXPECT_EQ(h.options().resolution(), 0.1);
  EXPECT_TRUE(registry.load("hector", ""));  // no file: the defaults
}

TEST(MapperOptions, SayWhatTheyNeedOfTheRecordingsOdometry) {
  std::string warning;
  MapperConfig rbpf = defaults("rbpf");
  EXPECT_TRUE(rbpf.options().checkOdometry(false, &warning));  // auto does without
  ASSERT_TRUE(rbpf.options().set("odometry_source", std::string("laser+wheel")));
  const Status s = rbpf.options().checkOdometry(false, &warning);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("no wheel odometry"), std::string::npos) << s.error();
  EXPECT_TRUE(rbpf.options().checkOdometry(true, &warning));
  EXPECT_TRUE(warning.empty());
  MapperConfig hector = defaults("hector");
  ASSERT_TRUE(hector.options().set("use_odometry", 1.0));
  EXPECT_TRUE(hector.options().checkOdometry(false, &warning));  // mapping goes on...
  EXPECT_NE(warning.find("use_odometry"), std::string::npos);    // ... with a word
}

// The registry's mappers are the algorithms as they were, wrapped: the same poses and maps as
// driving them directly (so `lidarmap-cli map` writes the same files as before).
TEST(MapperAdapters, HectorGivesTheHectorMappersPosesAndMap) {
  HectorMapper direct;
  std::unique_ptr<Mapper> m = make(defaults("hector"));
  for (const io::RecordedScan& s : lab().scans) {
    const Pose2D a = direct.process(s.scan, s.odometry);
    const Pose2D b = m->process(s.scan, s.odometry);
    ASSERT_EQ(a.x, b.x);
    ASSERT_EQ(a.theta, b.theta);
  }
  EXPECT_EQ(m->scans(), lab().scans.size());
  EXPECT_EQ(m->trajectory().back().y, direct.pose().y);
  EXPECT_EQ(m->mapRevision(), direct.stats().map_updates);
  expectSameGrid(m->map(), direct.map(0));
  const MapperCounters c = m->counters();
  EXPECT_EQ(formatCounters(c).rfind("map_updates=" + std::to_string(direct.stats().map_updates), 0),
            0u)
      << formatCounters(c);
  EXPECT_EQ(*counterValue(c, "unobservable"), std::to_string(direct.stats().unobservable));
  std::vector<Pose2D> hypotheses;
  EXPECT_EQ(m->hypotheses(&hypotheses), -1);
  EXPECT_TRUE(hypotheses.empty());
}

TEST(MapperAdapters, RbpfIsTheFilterOnItsOdometryChain) {
  MapperConfig c = defaults("rbpf");
  ASSERT_TRUE(c.options().set("particles", 6.0));
  const RbpfMapperOptions o = *c.as<RbpfMapperOptions>();
  ParticleFilterMapper filter(o.filter);
  RbpfOdometry chain(o.odometry_source, o.laser);
  std::unique_ptr<Mapper> m = make(c);
  std::vector<Pose2D> hypotheses;
  EXPECT_EQ(m->hypotheses(&hypotheses), -1);  // no particles before the first scan
  EXPECT_EQ(m->map().width(), OccupancyGrid(o.filter.delta).width());
  for (const io::RecordedScan& s : lab().scans) {
    const Pose2D motion = chain.process(s.scan, s.odometry);
    const Pose2D a = filter.process(s.scan, motion, chain.localPose());
    const Pose2D b = m->process(s.scan, s.odometry);
    ASSERT_EQ(a.x, b.x);
    ASSERT_EQ(a.y, b.y);
  }
  // The trajectory is the best particle's history, as the filter has it at the end.
  const std::vector<Pose2D> want = filter.trajectory();
  const std::vector<Pose2D> got = m->trajectory();
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i].x, want[i].x) << i;
  EXPECT_EQ(m->mapRevision(), filter.stats().updates);
  expectSameGrid(m->map(), filter.map().toOccupancyGrid());
  EXPECT_EQ(m->hypotheses(&hypotheses), filter.bestIndex());
  ASSERT_EQ(hypotheses.size(), 6u);
  EXPECT_EQ(hypotheses[static_cast<std::size_t>(filter.bestIndex())].x, filter.best().pose.x);
  const MapperCounters counters = m->counters();
  EXPECT_EQ(*counterValue(counters, "particles"), "6");
  EXPECT_EQ(*counterValue(counters, "odometry"), "wheel+hector");
  EXPECT_EQ(*counterValue(counters, "resamplings"), std::to_string(filter.stats().resamplings));
}

TEST(MapperAdapters, OdometryIsLaserOdometryIntoAGrid) {
  MapperConfig c = defaults("odometry");
  ASSERT_TRUE(c.options().set("use_odometry", 1.0));
  std::unique_ptr<Mapper> m = make(c);
  ScanMatcherOdometry direct;
  std::optional<Pose2D> last;
  for (const io::RecordedScan& s : lab().scans) {
    std::optional<Pose2D> prior;
    if (s.odometry && last) prior = last->inverse().compose(*s.odometry);
    if (s.odometry) last = s.odometry;
    const Pose2D a = direct.process(s.scan, prior);
    const Pose2D b = m->process(s.scan, s.odometry);
    ASSERT_EQ(a.x, b.x);
    ASSERT_EQ(a.theta, b.theta);
  }
  EXPECT_GT(m->mapRevision(), 5u);
  EXPECT_LT(m->mapRevision(), lab().scans.size() / 4);  // after 0.4 m or 0.9 rad only
  EXPECT_EQ(*counterValue(m->counters(), "keyframes"), std::to_string(direct.stats().keyframes));
}

}  // namespace
}  // namespace lidarmap::slam
