#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace lidarmap::io {

// Little-endian reads from a byte range, bounds-checked: every read returns false (and reads
// nothing) when fewer bytes are left than it needs. Used by the bag, MCAP and CDR readers.
class ByteCursor {
 public:
  ByteCursor(const char* p, std::size_t n) : begin_(p), p_(p), end_(p + n) {}
  explicit ByteCursor(std::string_view s) : ByteCursor(s.data(), s.size()) {}

  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  std::size_t offset() const { return static_cast<std::size_t>(p_ - begin_); }
  const char* ptr() const { return p_; }

  bool raw(void* dst, std::size_t n) {
    if (left() < n) return false;
    if (n == 0) return true;  // dst may be an empty string's or vector's null data()
    std::memcpy(dst, p_, n);
    p_ += n;
    return true;
  }
  bool u8(uint8_t& v) { return raw(&v, 1); }
  bool u16(uint16_t& v) { return raw(&v, 2); }
  bool u32(uint32_t& v) { return raw(&v, 4); }
  bool u64(uint64_t& v) { return raw(&v, 8); }
  bool i32(int32_t& v) { return raw(&v, 4); }
  bool f32(float& v) { return raw(&v, 4); }
  bool f64(double& v) { return raw(&v, 8); }
  bool skip(std::size_t n) {
    if (left() < n) return false;
    p_ += n;
    return true;
  }
  // A byte string behind a uint32 length (ROS 1 strings, MCAP strings and byte arrays).
  bool str32(std::string& s) {
    uint32_t n;
    if (!u32(n) || left() < n) return false;
    s.assign(p_, n);
    p_ += n;
    return true;
  }
  bool view(std::size_t n, std::string_view& v) {
    if (left() < n) return false;
    v = std::string_view(p_, n);
    p_ += n;
    return true;
  }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
};

// Little-endian appends to a byte string.
class ByteSink {
 public:
  explicit ByteSink(std::string& out) : out_(out) {}
  void raw(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  void u8(uint8_t v) { raw(&v, 1); }
  void u16(uint16_t v) { raw(&v, 2); }
  void u32(uint32_t v) { raw(&v, 4); }
  void u64(uint64_t v) { raw(&v, 8); }
  void str32(std::string_view s) {
    u32(static_cast<uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
  std::string& bytes() { return out_; }

 private:
  std::string& out_;
};

}  // namespace lidarmap::io
