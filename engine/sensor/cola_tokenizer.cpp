#include "sensor/cola_tokenizer.h"

#include <cinttypes>
#include <cstdio>
#include <cstring>

namespace lidarmap::sensor::cola {
namespace {

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

std::string quote(std::string_view t) {
  std::string out = "'";
  for (char c : t.substr(0, 24)) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  if (t.size() > 24) out += "...";
  return out + "'";
}

}  // namespace

Result<int64_t> parseNumber(std::string_view tok) {
  if (tok.empty()) return Result<int64_t>::failure("empty number");
  if (tok[0] == '+' || tok[0] == '-') {
    if (tok.size() < 2 || tok.size() > 20) return Result<int64_t>::failure("bad decimal " + quote(tok));
    int64_t v = 0;
    for (std::size_t i = 1; i < tok.size(); ++i) {
      if (tok[i] < '0' || tok[i] > '9') return Result<int64_t>::failure("bad decimal " + quote(tok));
      if (v > (INT64_MAX - 9) / 10) return Result<int64_t>::failure("decimal overflow " + quote(tok));
      v = v * 10 + (tok[i] - '0');
    }
    return tok[0] == '-' ? -v : v;
  }
  if (tok.size() > 8) return Result<int64_t>::failure("hex number longer than 32 bits " + quote(tok));
  int64_t v = 0;
  for (char c : tok) {
    const int d = hexDigit(c);
    if (d < 0) return Result<int64_t>::failure("bad hex number " + quote(tok));
    v = v * 16 + d;
  }
  return v;
}

bool Tokenizer::atEnd() const { return pos_ >= s_.size(); }

std::string_view Tokenizer::rest() const { return pos_ >= s_.size() ? std::string_view() : s_.substr(pos_); }

std::string_view Tokenizer::peek() const {
  if (atEnd()) return {};
  const auto sp = s_.find(' ', pos_);
  return s_.substr(pos_, sp == std::string_view::npos ? std::string_view::npos : sp - pos_);
}

Result<std::string_view> Tokenizer::token(const char* what) {
  if (atEnd()) return Result<std::string_view>::failure(std::string("missing field ") + what);
  const auto sp = s_.find(' ', pos_);
  std::string_view t;
  if (sp == std::string_view::npos) {
    t = s_.substr(pos_);
    pos_ = s_.size();
  } else {
    t = s_.substr(pos_, sp - pos_);
    pos_ = sp + 1;
  }
  if (t.empty()) return Result<std::string_view>::failure(std::string("empty field ") + what + " (two spaces)");
  return t;
}

Result<int64_t> Tokenizer::integer(const char* what, int64_t min, int64_t max) {
  auto t = token(what);
  if (!t) return Result<int64_t>::failure(t.error());
  auto v = parseNumber(*t);
  if (!v) return Result<int64_t>::failure(std::string(what) + ": " + v.error());
  if (*v < min || *v > max) {
    return Result<int64_t>::failure(std::string(what) + ": value " + std::to_string(*v) +
                                    " outside " + std::to_string(min) + ".." + std::to_string(max));
  }
  return *v;
}

Result<int32_t> Tokenizer::i32(const char* what) {
  auto t = token(what);
  if (!t) return Result<int32_t>::failure(t.error());
  auto v = parseNumber(*t);
  if (!v) return Result<int32_t>::failure(std::string(what) + ": " + v.error());
  const char c = (*t)[0];
  if (c == '+' || c == '-') {
    if (*v < INT32_MIN || *v > INT32_MAX) return Result<int32_t>::failure(std::string(what) + ": out of 32-bit range");
    return static_cast<int32_t>(*v);
  }
  return static_cast<int32_t>(static_cast<uint32_t>(*v));
}

Result<float> Tokenizer::hexFloat(const char* what) {
  auto t = token(what);
  if (!t) return Result<float>::failure(t.error());
  if (t->size() != 8 && *t != "0") {
    return Result<float>::failure(std::string(what) + ": float must be 8 hex digits, got " + quote(*t));
  }
  auto v = parseNumber(*t);
  if (!v || (*t)[0] == '+' || (*t)[0] == '-') return Result<float>::failure(std::string(what) + ": bad hex float " + quote(*t));
  const uint32_t bits = static_cast<uint32_t>(*v);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

Result<std::string> Tokenizer::lengthString(const char* what) {
  auto len = integer(what, 0, 0xFFFF);
  if (!len) return Result<std::string>::failure(len.error());
  const auto n = static_cast<std::size_t>(*len);
  if (n == 0) return std::string();
  if (pos_ + n > s_.size()) {
    return Result<std::string>::failure(std::string(what) + ": string of " + std::to_string(n) +
                                        " characters runs past the end of the telegram");
  }
  std::string out(s_.substr(pos_, n));
  pos_ += n;
  if (pos_ < s_.size()) {
    if (s_[pos_] != ' ') return Result<std::string>::failure(std::string(what) + ": no space after the string");
    ++pos_;
  }
  return out;
}

std::string hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%" PRIX64, v);
  return buf;
}

std::string hexI32(int32_t v) { return hex(static_cast<uint32_t>(v)); }

std::string signedDecimal(int64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%+" PRId64, v);
  return buf;
}

std::string hexFloat(float v) {
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  char buf[12];
  std::snprintf(buf, sizeof buf, "%08X", bits);
  return buf;
}

std::string lengthString(std::string_view s) {
  std::string out = hex(s.size());
  if (!s.empty()) {
    out += ' ';
    out.append(s.data(), s.size());
  }
  return out;
}

}  // namespace lidarmap::sensor::cola
