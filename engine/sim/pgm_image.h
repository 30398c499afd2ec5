#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lidarmap::sim {

// An 8-bit grey image as stored in a Netpbm PGM file: row 0 is the top row.
struct PgmImage {
  int width = 0;
  int height = 0;
  int maxval = 255;             // 1..255; pixel values lie in [0, maxval]
  std::vector<uint8_t> pixels;  // row-major, width * height

  uint8_t at(int col, int row) const {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(col)];
  }
};

// Reads a binary (P5) or plain (P2) PGM with maxval <= 255; comments in the header are skipped.
// Throws std::runtime_error naming the file and the problem (cannot open, PNG or another format,
// bad header, image size, truncated data).
PgmImage readPgm(const std::string& path);
// The same, from the file's bytes; `name` is used in messages.
PgmImage parsePgm(const std::string& bytes, const std::string& name);

}  // namespace lidarmap::sim
