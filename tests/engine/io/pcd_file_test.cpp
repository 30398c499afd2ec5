#include "io/pcd_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "testing/temp_dir.h"

namespace lidarmap::io {
namespace {

PointCloud sampleCloud(std::size_t n) {
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    const float f = static_cast<float>(i);
    c.push_back({0.01f * f, -0.02f * f, 0.5f + 0.001f * f, f * 3.0f, 0.02f * f});
  }
  return c;
}

TEST(PcdFile, RoundTripKeepsEveryFieldOfEveryPoint) {
  testing::TempDir dir;
  const PointCloud c = sampleCloud(PointCloud::kChunkSize + 123);
  const std::string path = dir.file("cloud.pcd");
  ASSERT_TRUE(writePcd(path, c));
  // A PCD 0.7 header as PCL writes it, with our five fields.
  std::ifstream in(path);
  std::string line, header;
  while (std::getline(in, line) && line.rfind("DATA", 0) != 0) header += line + "\n";
  EXPECT_NE(header.find("FIELDS x y z intensity time"), std::string::npos) << header;
  EXPECT_NE(header.find("POINTS " + std::to_string(c.size())), std::string::npos) << header;
  EXPECT_EQ(line, "DATA binary");
  const Result<PointCloud> r = readPcd(path);
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->size(), c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_EQ((*r)[i].x, c[i].x) << i;
    ASSERT_EQ((*r)[i].y, c[i].y) << i;
    ASSERT_EQ((*r)[i].z, c[i].z) << i;
    ASSERT_EQ((*r)[i].intensity, c[i].intensity) << i;
    ASSERT_EQ((*r)[i].time, c[i].time) << i;
  }
  // No temporary file is left next to it.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(PcdFile, EmptyCloudRoundTrips) {
  testing::TempDir dir;
  const std::string path = dir.file("empty.pcd");
  ASSERT_TRUE(writePcd(path, PointCloud()));
  const Result<PointCloud> r = readPcd(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->empty());
}

TEST(PcdFile, UnwritablePathsFailWithAMessageAndLeaveNothing) {
  testing::TempDir dir;
  const Status missing = writePcd(dir.file("no/such/folder/c.pcd"), sampleCloud(10));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find("does not exist"), std::string::npos) << missing.error();
  const std::string ro = dir.file("ro");
  ASSERT_EQ(::mkdir(ro.c_str(), 0555), 0);
  if (::geteuid() != 0) {  // root may write anywhere
    const Status denied = writePcd(ro + "/c.pcd", sampleCloud(10));
    ASSERT_FALSE(denied);
    EXPECT_NE(denied.error().find("c.pcd"), std::string::npos) << denied.error();
  }
  // A folder where the file should go: the rename fails, the folder stays.
  const std::string clash = dir.file("clash.pcd");
  ASSERT_EQ(::mkdir(clash.c_str(), 0755), 0);
  const Status s = writePcd(clash, sampleCloud(10));
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("clash.pcd"), std::string::npos) << s.error();
  EXPECT_TRUE(std::filesystem::is_directory(clash));
}

TEST(PcdFile, ReadRejectsMissingGarbageAndFieldlessFiles) {
  testing::TempDir dir;
  EXPECT_FALSE(readPcd(dir.file("absent.pcd")));
  const std::string garbage = dir.file("garbage.pcd");
  std::ofstream(garbage) << "this is not a point cloud\n";
  const Result<PointCloud> g = readPcd(garbage);
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().find("garbage.pcd"), std::string::npos) << g.error();
  // A valid ASCII PCD without z.
  const std::string xy = dir.file("xy.pcd");
  std::ofstream(xy) << "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 2\n"
                       "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2\n3 4\n";
  const Result<PointCloud> r = readPcd(xy);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("no field z"), std::string::npos) << r.error();
}

TEST(PcdFile, ReadsAnAsciiPcdWithoutIntensityOrTime) {
  testing::TempDir dir;
  const std::string p = dir.file("xyz.pcd");
  std::ofstream(p) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\n"
                      "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n";
  const Result<PointCloud> r = readPcd(p);
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[1].z, 6.0f);
  EXPECT_EQ((*r)[1].intensity, 0.0f);
  EXPECT_FALSE(r->has_intensity);
}

}  // namespace
}  // namespace lidarmap::io
