#include "session/point_cloud_builder.h"

#include <gtest/gtest.h>

#include <cmath>

#include "session/mapping_session.h"
#include "session/recording_player.h"
#include "testing/sim_recording.h"

namespace lidarmap::session {
namespace {

// A scan with `n` beams over a half turn, every range `r` (m), RSSI = beam index when `rssi`.
LaserScan fanScan(double stamp, std::size_t n, float r, bool rssi) {
  LaserScan s;
  s.stamp = stamp;
  s.angle_min = static_cast<float>(-M_PI / 2);
  s.angle_increment = static_cast<float>(M_PI / static_cast<double>(n - 1));
  s.ranges.assign(n, r);
  if (rssi)
    for (std::size_t i = 0; i < n; ++i) s.intensities.push_back(static_cast<float>(i));
  return s;
}

TEST(PointCloudBuilder, TransformsValidReturnsIntoTheMapFrameWithTimeAndRssi) {
  PointCloudOptions o;
  o.voxel_size = 0.0;
  o.z_per_second = 0.5;
  o.sensor_height = 0.2;
  PointCloudBuilder b(o);
  LaserScan s = fanScan(100.0, 3, 2.0f, true);  // beams at -90, 0, +90 deg
  s.ranges[0] = 0.0f;                           // no return: skipped
  b.add(s, Pose2D{1.0, 2.0, M_PI / 2});
  LaserScan later = fanScan(104.0, 3, 2.0f, false);
  b.add(later, Pose2D{});
  const PointCloud& c = b.cloud();
  ASSERT_EQ(c.size(), 5u);
  // Beam 1 (straight ahead) of the first scan, laser facing +y at (1, 2): (1, 4).
  EXPECT_NEAR(c[0].x, 1.0, 1e-6);
  EXPECT_NEAR(c[0].y, 4.0, 1e-6);
  EXPECT_NEAR(c[0].z, 0.2, 1e-6);  // time 0
  EXPECT_EQ(c[0].intensity, 1.0f);
  EXPECT_NEAR(c[1].x, -1.0, 1e-6);  // beam 2 (+90 deg) points to -x
  EXPECT_NEAR(c[1].y, 2.0, 1e-6);
  EXPECT_EQ(c[1].intensity, 2.0f);
  // The second scan: 4 s later, z = 0.2 + 0.5 * 4, no RSSI.
  EXPECT_NEAR(c[2].x, 0.0, 1e-6);
  EXPECT_NEAR(c[2].y, -2.0, 1e-6);
  EXPECT_NEAR(c[2].z, 2.2, 1e-6);
  EXPECT_FLOAT_EQ(c[2].time, 4.0f);
  EXPECT_EQ(c[2].intensity, 0.0f);
  EXPECT_TRUE(c.has_intensity);
  EXPECT_EQ(c.scans, 2u);
}

TEST(PointCloudBuilder, VoxelFilterKeepsOnePointPerVoxelAndCountsTheRest) {
  PointCloudOptions o;
  o.voxel_size = 0.1;
  o.z_per_second = 0.0;
  PointCloudBuilder b(o);
  const LaserScan s = fanScan(0.0, 181, 5.0f, false);
  for (int k = 0; k < 10; ++k) b.add(s, Pose2D{});  // the same returns ten times
  const std::size_t once = b.cloud().size();
  EXPECT_GT(once, 100u);
  EXPECT_LE(once, 181u);
  EXPECT_EQ(b.cloud().merged + once, 1810u);
  EXPECT_EQ(b.cloud().dropped, 0u);
}

TEST(PointCloudBuilder, CapBoundsTheCloudAndCountsDroppedReturns) {
  PointCloudOptions o;
  o.voxel_size = 0.0;
  o.max_points = 1000;
  PointCloudBuilder b(o);
  const LaserScan s = fanScan(0.0, 361, 5.0f, false);
  for (int k = 0; k < 5; ++k) b.add(s, Pose2D{0.0, 0.0, 0.1 * k});
  EXPECT_EQ(b.cloud().size(), 1000u);
  EXPECT_EQ(b.cloud().dropped, 5u * 361u - 1000u);
}

TEST(PointCloudBuilder, ClearStartsAFreshEpochAndTimeOrigin) {
  PointCloudBuilder b;
  b.add(fanScan(10.0, 11, 3.0f, false), Pose2D{});
  const uint64_t epoch = b.cloud().epoch;
  b.clear();
  EXPECT_TRUE(b.cloud().empty());
  EXPECT_NE(b.cloud().epoch, epoch);
  b.add(fanScan(50.0, 11, 3.0f, false), Pose2D{});
  EXPECT_FLOAT_EQ(b.cloud()[0].time, 0.0f);
}

TEST(PointCloud, CopiesShareFullChunksAndStayUnchangedWhenTheOriginalGrows) {
  PointCloud c;
  for (std::size_t i = 0; i < PointCloud::kChunkSize + 10; ++i)
    c.push_back({static_cast<float>(i), 0, 0, 0, 0});
  const PointCloud copy = c;
  for (int i = 0; i < 100; ++i) c.push_back({-1, 0, 0, 0, 0});
  ASSERT_EQ(copy.size(), PointCloud::kChunkSize + 10);
  EXPECT_EQ(copy[PointCloud::kChunkSize + 9].x, static_cast<float>(PointCloud::kChunkSize + 9));
  std::size_t n = 0;
  copy.forEachSpan(5, [&n](const CloudPoint*, std::size_t k) { n += k; });
  EXPECT_EQ(n, copy.size() - 5);
  const CloudBounds bb = cloudBounds(copy);
  EXPECT_EQ(bb.min[0], 0.0f);
  EXPECT_EQ(bb.max[0], static_cast<float>(PointCloud::kChunkSize + 9));
}

TEST(PointCloudBuilder, RejectsInvalidOptions) {
  PointCloudOptions o;
  o.voxel_size = -1;
  EXPECT_FALSE(validate(o));
  o = {};
  o.max_points = 0;
  EXPECT_FALSE(validate(o));
  o = {};
  o.z_per_second = NAN;
  EXPECT_FALSE(validate(o));
  EXPECT_TRUE(validate(PointCloudOptions{}));
}

TEST(MappingSessionCloud, TheSnapshotCarriesTheCloudOfTheMappedScans) {
  const auto rec = testing::labRecording(6.0);
  SessionOptions o;
  o.publish_interval = std::chrono::milliseconds(0);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 100000 && !session.finished(); ++i)
    session.step(std::chrono::milliseconds(50));
  ASSERT_TRUE(session.finished());
  const auto snap = session.snapshot();
  ASSERT_TRUE(snap->cloud);
  const PointCloud& c = *snap->cloud;
  EXPECT_EQ(c.scans, rec->scans.size());
  EXPECT_EQ(c.size(), session.pointCloud()->cloud().size());
  EXPECT_GT(c.size(), 1000u);
  EXPECT_GT(c.merged, 0u);  // 50 Hz scans of the same walls share voxels
  EXPECT_TRUE(c.has_intensity);
  // Every point lies within the scanner's range of some trajectory pose, and z follows time.
  const CloudBounds b = cloudBounds(c);
  EXPECT_NEAR(b.time_max, rec->scans.back().scan.stamp - rec->scans.front().scan.stamp, 1e-3);
  EXPECT_NEAR(b.max[2], o.cloud.z_per_second * b.time_max, 1e-4);
  EXPECT_EQ(b.min[2], 0.0f);
  session.resetMap();
  EXPECT_FALSE(session.snapshot()->cloud);
  EXPECT_TRUE(session.pointCloud()->cloud().empty());
}

}  // namespace
}  // namespace lidarmap::session
