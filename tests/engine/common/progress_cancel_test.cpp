// Cancelling long writes through their progress callback: nothing half-written is left behind,
// neither at the final path nor as a temporary file, and what was there before stays.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/pending_file.h"
#include "common/progress.h"
#include "io/map_file.h"
#include "io/pcd_file.h"
#include "session/costmap_export.h"
#include "testing/temp_dir.h"

namespace lidarmap {
namespace {

std::vector<std::string> filesIn(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Records the fractions it hears and stops after `stop_after` calls (0: never).
struct Recorder {
  std::vector<double> seen;
  std::size_t stop_after = 0;
  ProgressCallback callback() {
    return [this](double f) {
      seen.push_back(f);
      return stop_after == 0 || seen.size() < stop_after;
    };
  }
};

void expectRisingToOne(const std::vector<double>& seen) {
  ASSERT_FALSE(seen.empty());
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]) << i;
  EXPECT_GE(seen.front(), 0.0);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
}

TEST(PendingFile, ReportsEachChunkAndCancelsWithoutATrace) {
  testing::TempDir dir;
  const std::string path = dir.file("big.bin");
  const std::string bytes(PendingFile::kChunkBytes * 3 + 17, 'x');
  {
    Recorder r;
    PendingFile f;
    ASSERT_TRUE(f.write(path, bytes, r.callback()));
    ASSERT_TRUE(f.commit());
    EXPECT_EQ(r.seen.size(), 4u);  // three full chunks and the rest
    expectRisingToOne(r.seen);
    EXPECT_EQ(readAll(path), bytes);
  }
  // Cancelled after the first chunk: the old file stays as it was, no temporary file.
  const std::string other(PendingFile::kChunkBytes * 2, 'y');
  Recorder r;
  r.stop_after = 1;
  PendingFile f;
  const Status s = f.write(path, other, r.callback());
  EXPECT_TRUE(cancelled(s)) << s.error();
  EXPECT_EQ(r.seen.size(), 1u);
  EXPECT_EQ(filesIn(dir.path()), std::vector<std::string>{"big.bin"});
  EXPECT_EQ(readAll(path), bytes);
}

PointCloud bigCloud(std::size_t n) {
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    const float v = static_cast<float>(i);
    c.push_back({v * 1e-3f, -v * 1e-3f, 0.1f, v, v * 0.02f});
  }
  return c;
}

TEST(ProgressCancel, PcdExportCancelledAfterTheFirstChunkLeavesNoFile) {
  testing::TempDir dir;
  const std::string path = dir.file("cloud.pcd");
  const PointCloud cloud = bigCloud(200000);  // 4 MB of records
  // Without cancelling: the fractions rise to 1 and the file reads back.
  {
    Recorder r;
    ASSERT_TRUE(io::writePcd(path, cloud, r.callback()));
    expectRisingToOne(r.seen);
    EXPECT_GT(r.seen.size(), 4u);
    ASSERT_TRUE(io::readPcd(path));
    std::filesystem::remove(path);
  }
  // Cancelled while packing the points (the first report) and while writing (the first
  // report past the packing share): nothing in the folder either way.
  Recorder packing;
  packing.stop_after = 1;
  EXPECT_TRUE(cancelled(io::writePcd(path, cloud, packing.callback())));
  EXPECT_LT(packing.seen.back(), 0.3 + 1e-9);
  EXPECT_TRUE(filesIn(dir.path()).empty());
  Recorder writing;
  const Status s = io::writePcd(path, cloud, [&](double f) {
    writing.seen.push_back(f);
    return f <= 0.3 + 1e-9;  // the first MiB written reports more than the packing share
  });
  EXPECT_TRUE(cancelled(s)) << s.error();
  EXPECT_GT(writing.seen.back(), 0.3);
  EXPECT_LT(writing.seen.back(), 1.0);
  EXPECT_TRUE(filesIn(dir.path()).empty());
}

TEST(ProgressCancel, MapSaveCancelledPartWayKeepsTheOldMap) {
  testing::TempDir dir;
  const std::string yaml = dir.file("map.yaml");
  io::OccupancyMap small;
  small.width = small.height = 10;
  small.data.assign(100, io::OccupancyMap::kFree);
  ASSERT_TRUE(io::saveMap(small, yaml));
  const std::string old_yaml = readAll(yaml), old_pgm = readAll(dir.file("map.pgm"));
  io::OccupancyMap big;
  big.width = big.height = 2000;  // a 4 MB image: several chunks
  big.data.assign(static_cast<std::size_t>(big.width) * big.height, io::OccupancyMap::kUnknown);
  for (int x = 0; x < big.width; ++x) big.at(x, x) = io::OccupancyMap::kOccupied;
  for (std::size_t stop_after : {1u, 2u, 3u}) {
    Recorder r;
    r.stop_after = stop_after;
    EXPECT_TRUE(cancelled(io::saveMap(big, yaml, {}, r.callback()))) << stop_after;
    EXPECT_EQ(filesIn(dir.path()), (std::vector<std::string>{"map.pgm", "map.yaml"}));
    EXPECT_EQ(readAll(yaml), old_yaml);
    EXPECT_EQ(readAll(dir.file("map.pgm")), old_pgm);
  }
  Recorder r;
  ASSERT_TRUE(io::saveMap(big, yaml, {}, r.callback()));
  expectRisingToOne(r.seen);
  const auto loaded = io::loadMap(yaml);
  ASSERT_TRUE(loaded) << loaded.error();
  EXPECT_EQ(loaded->map.width, 2000);
}

TEST(ProgressCancel, CostmapExportCancelledWritesNoLayerAtAll) {
  testing::TempDir dir;
  session::CostmapImages images;
  for (std::size_t k = 0; k < session::kCostLayerCount; ++k) {
    auto image = std::make_shared<session::CostImage>();
    image->width = image->height = 1200;
    image->resolution = 0.05;
    image->costs.assign(1200u * 1200u, 0);
    for (int i = 0; i < 1200; ++i) image->costs[static_cast<std::size_t>(i) * 1201] = 254;
    images.layers[k] = image;
  }
  const std::string out = dir.file("costmap");
  // Cancelled at each of the first reports (encoding, then writing): the folder stays empty.
  for (std::size_t stop_after : {1u, 3u, 5u, 6u}) {
    Recorder r;
    r.stop_after = stop_after;
    const Status s = session::exportCostmapImages(images, out, r.callback());
    EXPECT_TRUE(cancelled(s)) << stop_after << ": " << s.error();
    EXPECT_TRUE(filesIn(out).empty()) << stop_after;
  }
  Recorder r;
  ASSERT_TRUE(session::exportCostmapImages(images, out, r.callback()));
  expectRisingToOne(r.seen);
  EXPECT_EQ(filesIn(out).size(), 12u);  // four layers as .pgm, .yaml and .png
}

}  // namespace
}  // namespace lidarmap
