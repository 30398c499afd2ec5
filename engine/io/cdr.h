#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace lidarmap::io {

// OMG CDR (XCDR1, what ROS 2's rmw layers write in bags): a 4-byte encapsulation header
// (0x00 0x01 = little endian, 0x00 0x00 = big endian), then the fields, each primitive aligned to
// its own size counted from the end of that header. Strings are a uint32 length that includes a
// terminating NUL, then the bytes and the NUL; sequences are a uint32 count, then the elements.
class CdrReader {
 public:
  // Fails (ok() false) when the header is missing or is not a plain CDR encapsulation.
  explicit CdrReader(std::string_view bytes);
  bool ok() const { return ok_; }

  bool u32(uint32_t& v) { return prim(&v, 4); }
  bool i32(int32_t& v) { return prim(&v, 4); }
  bool f32(float& v) { return prim(&v, 4); }
  bool f64(double& v) { return prim(&v, 8); }
  bool string(std::string& s);
  bool f32Sequence(std::vector<float>& v);
  bool f64Array(double* v, std::size_t n);  // a fixed-size array: no count
  // Reads a sequence count and checks that at least count * min_element_bytes are left.
  bool sequenceCount(uint32_t& n, std::size_t min_element_bytes);

 private:
  bool align(std::size_t n);
  bool prim(void* dst, std::size_t n);

  std::string_view data_;  // after the encapsulation header
  std::size_t pos_ = 0;
  bool big_endian_ = false;
  bool ok_ = false;
};

// Writes little-endian CDR with the encapsulation header.
class CdrWriter {
 public:
  CdrWriter();
  void u32(uint32_t v) { prim(&v, 4); }
  void i32(int32_t v) { prim(&v, 4); }
  void f32(float v) { prim(&v, 4); }
  void f64(double v) { prim(&v, 8); }
  void string(std::string_view s);
  void f32Sequence(const std::vector<float>& v);
  void f64Array(const double* v, std::size_t n);
  void sequenceCount(uint32_t n) { u32(n); }
  std::string take() { return std::move(out_); }

 private:
  void align(std::size_t n);
  void prim(const void* p, std::size_t n);
  std::string out_;
};

}  // namespace lidarmap::io
