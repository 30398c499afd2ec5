#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"

namespace lidarmap::sensor::cola {

// Reads the fields of a CoLa-A payload one at a time. Fields are separated by single spaces.
// Numbers are hex without sign ("1388", "FFF92230") or decimal with a sign ("+2500", "-450000").
// Strings are length-prefixed ("B not defined": 11 characters that may contain spaces); the
// length is hex. Every read reports a clear error naming the field on malformed input.
class Tokenizer {
 public:
  explicit Tokenizer(std::string_view payload) : s_(payload) {}

  bool atEnd() const;
  // The next space-delimited token.
  Result<std::string_view> token(const char* what);
  // Peeks at the next token without consuming it ("" at the end).
  std::string_view peek() const;
  // Unsigned hex or signed decimal, as 64-bit; checked against [min, max].
  Result<int64_t> integer(const char* what, int64_t min = INT64_MIN, int64_t max = INT64_MAX);
  Result<uint32_t> u32(const char* what) {
    auto v = integer(what, 0, UINT32_MAX);
    if (!v) return Result<uint32_t>::failure(v.error());
    return static_cast<uint32_t>(*v);
  }
  // A 32-bit two's-complement field sent as hex (FFF92230 = -450000) or signed decimal.
  Result<int32_t> i32(const char* what);
  // An IEEE-754 float sent as 8 hex digits (3F800000 = 1.0).
  Result<float> hexFloat(const char* what);
  // A length-prefixed string: "<len> <chars>", len in hex (may be 0: "0").
  Result<std::string> lengthString(const char* what);
  // Everything not yet consumed.
  std::string_view rest() const;
  std::size_t position() const { return pos_; }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
};

// Parses one number token (hex or signed decimal). Exposed for tests.
Result<int64_t> parseNumber(std::string_view tok);

// Encoders for request fields.
std::string hex(uint64_t v);                 // "1388"
std::string hexI32(int32_t v);               // two's complement: -450000 -> "FFF92230"
std::string signedDecimal(int64_t v);        // "+2500", "-450000"
std::string hexFloat(float v);               // 1.0 -> "3F800000"
std::string lengthString(std::string_view s);  // "B not defined"

}  // namespace lidarmap::sensor::cola
