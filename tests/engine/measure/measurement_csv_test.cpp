#include "measure/measurement_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "testing/temp_dir.h"

namespace lidarmap::measure {
namespace {

std::vector<NumberedMeasurement> sample() {
  return {{1, {MeasurementKind::kDistance, {{-3.975, 0.025}, {3.975, 0.025}}}},
          {2, {MeasurementKind::kPolyline, {{0, 0}, {1.5, -2.25}, {3.125, 4.0}}}},
          {7, {MeasurementKind::kAngle, {{1, 0}, {0, 0}, {-0.5, 0.866}}}}};
}

TEST(MeasurementCsv, RoundTripThroughAFile) {
  testing::TempDir dir;
  const std::string path = dir.file("m.csv");
  const UncertaintyModel model;
  ASSERT_TRUE(writeMeasurementsCsv(path, sample(), model));
  // Only the file itself: no temporary left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  const auto back = readMeasurementsCsv(path);
  ASSERT_TRUE(back.ok()) << back.error();
  const auto want = sample();
  ASSERT_EQ(back->size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ((*back)[i].id, want[i].id);
    EXPECT_EQ((*back)[i].measurement.kind, want[i].measurement.kind);
    ASSERT_EQ((*back)[i].measurement.points.size(), want[i].measurement.points.size());
    for (std::size_t k = 0; k < want[i].measurement.points.size(); ++k) {
      EXPECT_NEAR((*back)[i].measurement.points[k].x, want[i].measurement.points[k].x, 1e-6);
      EXPECT_NEAR((*back)[i].measurement.points[k].y, want[i].measurement.points[k].y, 1e-6);
    }
  }
}

TEST(MeasurementCsv, WritesValuesUncertaintiesAndUnits) {
  const auto text = formatMeasurementsCsv(sample(), UncertaintyModel{});
  ASSERT_TRUE(text.ok());
  std::istringstream in(*text);
  std::string header, first, second, third;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  std::getline(in, third);
  EXPECT_EQ(header, "id,kind,value,unit,sigma,uncertainty_k,k,points");
  const double sigma = std::sqrt(2.0) * UncertaintyModel{}.pointSigma();
  char buf[200];
  std::snprintf(buf, sizeof buf, "1,distance,7.950000,m,%.6f,%.6f,2.00,", sigma, 2 * sigma);
  EXPECT_EQ(first.rfind(buf, 0), 0u) << first << " vs " << buf;
  EXPECT_NE(third.find(",deg,"), std::string::npos) << third;
  EXPECT_EQ(third.rfind("7,angle,120.", 0), 0u) << third;
}

TEST(MeasurementCsv, ReadingNamesTheLineOfAProblem) {
  const std::string header = "id,kind,value,unit,sigma,uncertainty_k,k,points\n";
  const auto bad_kind = parseMeasurementsCsv(header + "1,circle,1,m,0,0,2,0 0;1 1\n");
  ASSERT_FALSE(bad_kind.ok());
  EXPECT_NE(bad_kind.error().find("line 2"), std::string::npos) << bad_kind.error();
  EXPECT_NE(bad_kind.error().find("circle"), std::string::npos);
  const auto bad_point = parseMeasurementsCsv(header + "\n1,distance,1,m,0,0,2,0 0;1 x\n");
  ASSERT_FALSE(bad_point.ok());
  EXPECT_NE(bad_point.error().find("line 3"), std::string::npos) << bad_point.error();
  EXPECT_FALSE(parseMeasurementsCsv(header + "1,distance,1,m,0,0,2,0 0\n").ok());       // 1 point
  EXPECT_FALSE(parseMeasurementsCsv(header + "1,angle,1,m,0,0,2,0 0;1 0;1 1\n").ok());  // unit
  EXPECT_FALSE(parseMeasurementsCsv("a,b\n").ok());
  EXPECT_FALSE(parseMeasurementsCsv("").ok());
  EXPECT_TRUE(parseMeasurementsCsv(header).ok());
  EXPECT_FALSE(readMeasurementsCsv("/nonexistent/dir/m.csv").ok());
}

TEST(MeasurementCsv, WriteFailsCleanlyWhereItCannot) {
  const auto s = writeMeasurementsCsv("/nonexistent/dir/m.csv", sample(), UncertaintyModel{});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("/nonexistent/dir"), std::string::npos) << s.error();
  // An invalid measurement is not written.
  testing::TempDir dir;
  const auto bad = writeMeasurementsCsv(
      dir.file("bad.csv"), {{1, {MeasurementKind::kDistance, {{0, 0}}}}}, UncertaintyModel{});
  EXPECT_FALSE(bad.ok());
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.csv")));
}

}  // namespace
}  // namespace lidarmap::measure
