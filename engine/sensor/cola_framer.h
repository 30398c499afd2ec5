#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace lidarmap::sensor::cola {

inline constexpr char kStx = 0x02;
inline constexpr char kEtx = 0x03;
// A 1081-beam telegram with RSSI and every optional block is ~12 KB; 64 KiB leaves headroom.
inline constexpr std::size_t kDefaultMaxFrameLength = 64 * 1024;

// Incremental CoLa-A framer over a byte stream: STX <payload> ETX.
// Bytes before an STX are dropped and counted; a frame longer than the maximum is dropped (and
// counted) so a stream without ETX cannot grow memory without bound. Frames split over reads and
// several frames in one read are handled. Not thread-safe.
class Framer {
 public:
  explicit Framer(std::size_t max_frame_length = kDefaultMaxFrameLength);

  // Appends received bytes.
  void feed(std::string_view bytes);
  void feed(const char* data, std::size_t n) { feed(std::string_view(data, n)); }
  // Returns the next complete frame's payload (without STX/ETX), if any.
  std::optional<std::string> next();

  std::size_t bufferedBytes() const { return buffer_.size() - read_pos_; }
  uint64_t garbageBytes() const { return garbage_bytes_; }
  uint64_t oversizeFrames() const { return oversize_frames_; }
  uint64_t frames() const { return frames_; }
  void reset();

 private:
  void compact();

  std::size_t max_frame_length_;
  std::string buffer_;
  std::size_t read_pos_ = 0;  // start of unconsumed data
  std::size_t scan_pos_ = 0;  // where to continue looking for ETX (relative to read_pos_)
  bool in_frame_ = false;     // buffer_[read_pos_] is an STX
  bool discarding_ = false;   // skipping an oversize frame up to its ETX
  uint64_t garbage_bytes_ = 0;
  uint64_t oversize_frames_ = 0;
  uint64_t frames_ = 0;
};

// Wraps a payload as STX payload ETX.
std::string frame(std::string_view payload);

}  // namespace lidarmap::sensor::cola
