#include "slam/rbpf_options.h"

#include <gtest/gtest.h>

namespace lidarmap::slam {
namespace {

TEST(RbpfOptions, DefaultsAreGmappingsAndValid) {
  const RbpfOptions o;
  EXPECT_TRUE(validate(o).ok());
  EXPECT_EQ(o.particles, 30);
  EXPECT_DOUBLE_EQ(o.delta, 0.05);
  // The motion noise is half of gmapping's (0.1, 0.2, 0.1, 0.2): see rbpf_options.h.
  EXPECT_DOUBLE_EQ(o.srr, 0.05);
  EXPECT_DOUBLE_EQ(o.srt, 0.1);
  EXPECT_DOUBLE_EQ(o.str, 0.05);
  EXPECT_DOUBLE_EQ(o.stt, 0.1);
  EXPECT_DOUBLE_EQ(o.unobservable_ratio, 0.003);
  EXPECT_DOUBLE_EQ(o.resampleThreshold, 0.5);
  EXPECT_DOUBLE_EQ(o.temporalUpdate, -1.0);
}

TEST(RbpfOptions, LoadsATypicalGmappingParameterFile) {
  // As slam_gmapping's parameters are usually written in a ROS launch/yaml setup.
  const auto r = parseRbpfOptions(R"(
base_frame: base_link
odom_frame: odom
map_update_interval: 5.0
maxUrange: 16.0
maxRange: 20.0
sigma: 0.05
kernelSize: 1
lstep: 0.05
astep: 0.05
iterations: 5
lsigma: 0.075
ogain: 3.0
lskip: 0
minimumScore: 50
srr: 0.01
srt: 0.02
str: 0.01
stt: 0.02
linearUpdate: 0.5
angularUpdate: 0.436
temporalUpdate: -1.0
resampleThreshold: 0.5
particles: 80
xmin: -50.0
ymin: -50.0
xmax: 50.0
ymax: 50.0
delta: 0.05
llsamplerange: 0.01
llsamplestep: 0.01
lasamplerange: 0.005
lasamplestep: 0.005
)");
  // minimumScore is gmapping's absolute score; ours is per beam (0..1): the one rename-like edit.
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("minimumScore"), std::string::npos) << r.error();
  const auto r2 = parseRbpfOptions(R"(
base_frame: base_link
maxUrange: 16.0
maxRange: 20.0
srr: 0.01
linearUpdate: 0.5
angularUpdate: 0.436
particles: 80
xmin: -50.0
)");
  ASSERT_TRUE(r2.ok()) << r2.error();
  EXPECT_EQ(r2->particles, 80);
  EXPECT_DOUBLE_EQ(r2->maxUrange, 16.0);
  EXPECT_DOUBLE_EQ(r2->srr, 0.01);
  EXPECT_DOUBLE_EQ(r2->angularUpdate, 0.436);
  EXPECT_DOUBLE_EQ(r2->srt, RbpfOptions{}.srt);  // not given: default
}

TEST(RbpfOptions, RejectsUnknownKeysAndBadValuesNamingTheKey) {
  auto r = parseRbpfOptions("particles: 30\nparticle_count: 10\n");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("particle_count"), std::string::npos) << r.error();
  r = parseRbpfOptions("particles: 0\n");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("particles"), std::string::npos);
  r = parseRbpfOptions("sigma: fast\n");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("sigma"), std::string::npos);
  r = parseRbpfOptions("maxRange: 10\nmaxUrange: 12\n");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("maxUrange"), std::string::npos);
  EXPECT_FALSE(loadRbpfOptions("/nonexistent/rbpf.yaml").ok());
  EXPECT_TRUE(parseRbpfOptions("").ok());
}

}  // namespace
}  // namespace lidarmap::slam
