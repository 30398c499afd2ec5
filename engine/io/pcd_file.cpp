#include "io/pcd_file.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cstring>
#include <filesystem>
#include <system_error>

#include "common/pending_file.h"

namespace lidarmap::io {

namespace {

constexpr const char* kFields[] = {"x", "y", "z", "intensity", "time"};
constexpr std::size_t kFieldCount = 5;

}  // namespace

Status writePcd(const std::string& path, const PointCloud& cloud,
                const ProgressCallback& progress) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path() && !std::filesystem::is_directory(p.parent_path(), ec))
    return Status::failure("cannot write " + path + ": the folder " + p.parent_path().string() +
                           " does not exist");
  pcl::PCLPointCloud2 blob;
  blob.height = 1;
  blob.width = static_cast<uint32_t>(cloud.size());
  blob.is_dense = true;
  blob.point_step = static_cast<uint32_t>(kFieldCount * sizeof(float));
  blob.row_step = blob.point_step * blob.width;
  for (std::size_t k = 0; k < kFieldCount; ++k) {
    pcl::PCLPointField f;
    f.name = kFields[k];
    f.offset = static_cast<uint32_t>(k * sizeof(float));
    f.datatype = pcl::PCLPointField::FLOAT32;
    f.count = 1;
    blob.fields.push_back(f);
  }
  // PCL makes the header; the data of a binary PCD is the packed records, which we append and
  // write with PendingFile (temporary name, fsync, rename) so that a crash leaves no half file.
  std::string bytes;
  try {
    pcl::PCDWriter writer;
    bytes =
        writer.generateHeaderBinary(blob, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity());
    // PCL 1.13 leaves the DATA line to its writers.
    if (bytes.find("\nDATA ") == std::string::npos) bytes += "DATA binary\n";
  } catch (const std::exception& e) {
    return Status::failure("cannot make the PCD header for " + path + ": " + e.what());
  }
  const std::size_t header = bytes.size();
  bytes.resize(header + cloud.size() * blob.point_step);
  char* out = bytes.data() + header;
  constexpr double kPacking = 0.3;  // the share of the work that packing has in the reports
  const std::size_t n = cloud.size();
  std::size_t packed = 0;
  bool stop = false;
  cloud.forEachSpan(0, [&](const CloudPoint* q, std::size_t count) {
    if (stop) return;
    for (std::size_t i = 0; i < count; ++i) {
      const float v[kFieldCount] = {q[i].x, q[i].y, q[i].z, q[i].intensity, q[i].time};
      std::memcpy(out, v, sizeof(v));
      out += sizeof(v);
    }
    packed += count;
    stop = !keepGoing(progress, kPacking * static_cast<double>(packed) / static_cast<double>(n));
  });
  if (stop) return cancelledStatus();
  PendingFile file;
  if (Status s = file.write(path, bytes, progressPart(progress, kPacking, 1.0)); !s) return s;
  if (Status s = file.commit(); !s) return s;
  syncDirectory(p.parent_path());
  return Status::success();
}

Result<PointCloud> readPcd(const std::string& path) {
  using R = Result<PointCloud>;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return R::failure("no such file: " + path);
  pcl::PCLPointCloud2 blob;
  int status = -1;
  try {
    pcl::PCDReader reader;
    // PCL 1.13's read() crashes on a header without fields (any text file): check it first.
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0, data_type = 0;
    unsigned int data_idx = 0;
    if (reader.readHeader(path, blob, origin, orientation, version, data_type, data_idx) < 0 ||
        blob.fields.empty() || blob.point_step == 0)
      return R::failure("cannot read " + path + ": not a PCD file (no valid header)");
    blob = pcl::PCLPointCloud2();
    status = reader.read(path, blob);
  } catch (const std::exception& e) {
    return R::failure("cannot read " + path + ": " + e.what());
  }
  if (status < 0) return R::failure("cannot read " + path + ": not a valid PCD file");
  int offset[kFieldCount];
  for (std::size_t k = 0; k < kFieldCount; ++k) {
    offset[k] = -1;
    for (const pcl::PCLPointField& f : blob.fields) {
      if (f.name == kFields[k]) {
        if (f.datatype != pcl::PCLPointField::FLOAT32 || f.count != 1)
          return R::failure(path + ": field " + f.name + " is not a single float32");
        offset[k] = static_cast<int>(f.offset);
      }
    }
    if (k < 3 && offset[k] < 0)
      return R::failure(path + ": no field " + std::string(kFields[k]) + " (need x, y and z)");
  }
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (blob.point_step < 12 || blob.data.size() < n * blob.point_step)
    return R::failure(path + ": the data is shorter than its header says");
  for (std::size_t k = 0; k < kFieldCount; ++k)
    if (offset[k] >= 0 && offset[k] + sizeof(float) > blob.point_step)
      return R::failure(path + ": field " + std::string(kFields[k]) + " lies outside the record");
  PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i) {
    const uint8_t* rec = blob.data.data() + i * blob.point_step;
    float v[kFieldCount] = {0, 0, 0, 0, 0};
    for (std::size_t k = 0; k < kFieldCount; ++k)
      if (offset[k] >= 0) std::memcpy(&v[k], rec + offset[k], sizeof(float));
    cloud.push_back({v[0], v[1], v[2], v[3], v[4]});
  }
  cloud.has_intensity = offset[3] >= 0;
  return cloud;
}

}  // namespace lidarmap::io
