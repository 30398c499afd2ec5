#include "io/cdr.h"

#include <algorithm>
#include <cstring>

namespace lidarmap::io {
namespace {
constexpr std::size_t kHeader = 4;

void swapBytes(void* p, std::size_t n) {
  auto* b = static_cast<unsigned char*>(p);
  std::reverse(b, b + n);
}
}  // namespace

CdrReader::CdrReader(std::string_view bytes) {
  if (bytes.size() < kHeader) return;
  // Representation identifier: 0x0000 CDR_BE, 0x0001 CDR_LE (options in the next two bytes).
  if (bytes[0] != 0 || (bytes[1] != 0 && bytes[1] != 1)) return;
  big_endian_ = bytes[1] == 0;
  data_ = bytes.substr(kHeader);
  ok_ = true;
}

bool CdrReader::align(std::size_t n) {
  const std::size_t pad = (n - pos_ % n) % n;
  if (data_.size() - pos_ < pad) return false;
  pos_ += pad;
  return true;
}

bool CdrReader::prim(void* dst, std::size_t n) {
  if (!ok_ || !align(n) || data_.size() - pos_ < n) return false;
  std::memcpy(dst, data_.data() + pos_, n);
  if (big_endian_) swapBytes(dst, n);
  pos_ += n;
  return true;
}

bool CdrReader::sequenceCount(uint32_t& n, std::size_t min_element_bytes) {
  if (!u32(n)) return false;
  return min_element_bytes == 0 || (data_.size() - pos_) / min_element_bytes >= n;
}

bool CdrReader::string(std::string& s) {
  uint32_t n;
  if (!u32(n) || data_.size() - pos_ < n) return false;
  // n counts the terminating NUL; 0 is written by some writers for an empty string.
  const std::size_t len = n > 0 && data_[pos_ + n - 1] == '\0' ? n - 1 : n;
  s.assign(data_.data() + pos_, len);
  pos_ += n;
  return true;
}

bool CdrReader::f32Sequence(std::vector<float>& v) {
  uint32_t n;
  if (!sequenceCount(n, 4)) return false;
  if (n > 0 && !align(4)) return false;
  v.resize(n);
  if (n == 0) return true;
  std::memcpy(v.data(), data_.data() + pos_, std::size_t{n} * 4);
  if (big_endian_) {
    for (float& f : v) swapBytes(&f, 4);
  }
  pos_ += std::size_t{n} * 4;
  return true;
}

bool CdrReader::f64Array(double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!f64(v[i])) return false;
  }
  return true;
}

CdrWriter::CdrWriter() { out_.assign("\x00\x01\x00\x00", kHeader); }

void CdrWriter::align(std::size_t n) {
  const std::size_t pos = out_.size() - kHeader;
  out_.append((n - pos % n) % n, '\0');
}

void CdrWriter::prim(const void* p, std::size_t n) {
  align(n);
  out_.append(static_cast<const char*>(p), n);
}

void CdrWriter::string(std::string_view s) {
  u32(static_cast<uint32_t>(s.size() + 1));
  out_.append(s.data(), s.size());
  out_.push_back('\0');
}

void CdrWriter::f32Sequence(const std::vector<float>& v) {
  u32(static_cast<uint32_t>(v.size()));
  if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), v.size() * 4);
}

void CdrWriter::f64Array(const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) f64(v[i]);
}

}  // namespace lidarmap::io
