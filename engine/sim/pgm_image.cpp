#include "sim/pgm_image.h"

#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace lidarmap::sim {
namespace {

// Larger images are refused: at 5 cm a pixel this is a 500 m x 500 m map.
constexpr long long kMaxPixels = 100'000'000;

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw std::runtime_error("image " + name + ": " + what);
}

// A cursor over the header and, for P2, the pixel values: whitespace and '#' comments (to the
// end of the line) separate tokens.
class Tokens {
 public:
  Tokens(const std::string& bytes, std::size_t pos) : b_(bytes), pos_(pos) {}

  // Reads a non-negative decimal integer; returns false at the end of the data or on a
  // non-digit.
  bool next(long long& value) {
    skipSpace();
    if (pos_ >= b_.size() || !std::isdigit(static_cast<unsigned char>(b_[pos_]))) return false;
    value = 0;
    while (pos_ < b_.size() && std::isdigit(static_cast<unsigned char>(b_[pos_]))) {
      value = value * 10 + (b_[pos_] - '0');
      if (value > 1'000'000'000LL) return false;
      ++pos_;
    }
    return true;
  }
  std::size_t pos() const { return pos_; }
  bool atEnd() {
    skipSpace();
    return pos_ >= b_.size();
  }

 private:
  void skipSpace() {
    while (pos_ < b_.size()) {
      const char c = b_[pos_];
      if (c == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n' && b_[pos_] != '\r') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        break;
      }
    }
  }
  const std::string& b_;
  std::size_t pos_;
};

}  // namespace

PgmImage parsePgm(const std::string& bytes, const std::string& name) {
  if (bytes.size() >= 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    fail(name, "PNG images are not supported yet; only PGM (P5 binary or P2 plain) is read");
  }
  if (bytes.size() < 2 || bytes[0] != 'P') {
    fail(name, "unsupported image format (not a PGM file; expected magic P5 or P2)");
  }
  const char kind = bytes[1];
  if (kind != '5' && kind != '2') {
    fail(name, std::string("unsupported Netpbm format P") + kind +
                   " (only grey PGM, P5 binary or P2 plain, is read)");
  }

  Tokens tok(bytes, 2);
  long long w = 0, h = 0, maxval = 0;
  if (!tok.next(w) || !tok.next(h) || !tok.next(maxval)) {
    fail(name, "malformed PGM header (expected width, height and maxval)");
  }
  if (w <= 0 || h <= 0) {
    fail(name, "bad image size " + std::to_string(w) + " x " + std::to_string(h));
  }
  if (w * h > kMaxPixels) {
    fail(name, "image size " + std::to_string(w) + " x " + std::to_string(h) +
                   " is too large (limit " + std::to_string(kMaxPixels) + " pixels)");
  }
  if (maxval <= 0 || maxval > 255) {
    fail(name, "maxval " + std::to_string(maxval) + " is not supported (only 8-bit, 1..255)");
  }

  PgmImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.maxval = static_cast<int>(maxval);
  const std::size_t n = static_cast<std::size_t>(w * h);

  if (kind == '5') {
    // Exactly one whitespace character separates maxval from the binary raster.
    std::size_t start = tok.pos();
    if (start >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[start]))) {
      fail(name, "malformed PGM header (no whitespace after maxval)");
    }
    ++start;
    const std::size_t have = bytes.size() - start;
    if (have < n) {
      fail(name, "truncated pixel data: expected " + std::to_string(n) + " bytes for " +
                     std::to_string(w) + " x " + std::to_string(h) + ", found " +
                     std::to_string(have));
    }
    img.pixels.assign(bytes.begin() + static_cast<std::ptrdiff_t>(start),
                      bytes.begin() + static_cast<std::ptrdiff_t>(start + n));
    for (uint8_t v : img.pixels) {
      if (v > maxval) fail(name, "pixel value " + std::to_string(v) + " exceeds maxval");
    }
  } else {
    img.pixels.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      long long v = 0;
      if (!tok.next(v)) {
        if (tok.atEnd()) {
          fail(name, "truncated pixel data: expected " + std::to_string(n) + " values, found " +
                         std::to_string(k));
        }
        fail(name, "malformed pixel value at position " + std::to_string(k));
      }
      if (v > maxval) fail(name, "pixel value " + std::to_string(v) + " exceeds maxval");
      img.pixels[k] = static_cast<uint8_t>(v);
    }
  }
  return img;
}

PgmImage readPgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parsePgm(ss.str(), path);
}

}  // namespace lidarmap::sim
