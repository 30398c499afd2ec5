#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace lidarmap {

// One point of a registered cloud, map frame (metres). `time` is seconds since the first scan
// of the cloud; `intensity` is the beam's RSSI (0 when the scan carried none).
struct CloudPoint {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
  float intensity = 0.0f;
  float time = 0.0f;
};

// The axis-aligned bounds of a cloud (all zero when empty).
struct CloudBounds {
  float min[3] = {0, 0, 0};
  float max[3] = {0, 0, 0};
  float time_min = 0, time_max = 0;
  float intensity_min = 0, intensity_max = 0;
};

// A growing point cloud stored in fixed-size chunks. Full chunks are immutable and shared by
// every copy, so copying a cloud of N points costs N / kChunkSize pointers plus the open chunk
// (at most kChunkSize points): a snapshot can carry a copy at a few Hz however big it grows.
class PointCloud {
 public:
  static constexpr std::size_t kChunkSize = 16384;
  using Chunk = std::vector<CloudPoint>;

  std::size_t size() const { return full_.size() * kChunkSize + open_.size(); }
  bool empty() const { return size() == 0; }
  const CloudPoint& operator[](std::size_t i) const {
    const std::size_t c = i / kChunkSize;
    return c < full_.size() ? (*full_[c])[i % kChunkSize] : open_[i - full_.size() * kChunkSize];
  }
  void push_back(const CloudPoint& p) {
    open_.push_back(p);
    if (open_.size() == kChunkSize) {
      full_.push_back(std::make_shared<const Chunk>(std::move(open_)));
      open_ = Chunk();
      open_.reserve(kChunkSize);
    }
  }
  void clear() {
    full_.clear();
    open_.clear();
  }
  // Calls f(const CloudPoint&) for every point, in insertion order.
  template <typename F>
  void forEach(F&& f) const {
    for (const auto& c : full_)
      for (const CloudPoint& p : *c) f(p);
    for (const CloudPoint& p : open_) f(p);
  }
  // Calls f(const CloudPoint*, count) for the points from `first` on, chunk by chunk.
  template <typename F>
  void forEachSpan(std::size_t first, F&& f) const {
    const std::size_t n = size();
    while (first < n) {
      const std::size_t c = first / kChunkSize;
      const Chunk& chunk = c < full_.size() ? *full_[c] : open_;
      const std::size_t off = first % kChunkSize;
      f(chunk.data() + off, chunk.size() - off);
      first += chunk.size() - off;
    }
  }

  // Bookkeeping filled by whoever builds the cloud (session::PointCloudBuilder).
  uint64_t epoch = 0;          // changes when the cloud restarts (a map reset): not a continuation
  uint64_t scans = 0;          // scans that contributed
  uint64_t merged = 0;         // returns that fell into a voxel that already had a point
  uint64_t dropped = 0;        // returns not kept because the cloud reached its cap
  bool has_intensity = false;  // some scan carried RSSI
  double z_per_second = 0.0;   // the z convention the points were made with (see builder)
  double sensor_height = 0.0;

 private:
  std::vector<std::shared_ptr<const Chunk>> full_;
  Chunk open_;
};

// Bounds of x, y, z, time and intensity over all points.
inline CloudBounds cloudBounds(const PointCloud& cloud) {
  CloudBounds b;
  bool first = true;
  cloud.forEach([&](const CloudPoint& p) {
    const float v[3] = {p.x, p.y, p.z};
    if (first) {
      for (int k = 0; k < 3; ++k) b.min[k] = b.max[k] = v[k];
      b.time_min = b.time_max = p.time;
      b.intensity_min = b.intensity_max = p.intensity;
      first = false;
      return;
    }
    for (int k = 0; k < 3; ++k) {
      if (v[k] < b.min[k]) b.min[k] = v[k];
      if (v[k] > b.max[k]) b.max[k] = v[k];
    }
    if (p.time < b.time_min) b.time_min = p.time;
    if (p.time > b.time_max) b.time_max = p.time;
    if (p.intensity < b.intensity_min) b.intensity_min = p.intensity;
    if (p.intensity > b.intensity_max) b.intensity_max = p.intensity;
  });
  return b;
}

}  // namespace lidarmap
