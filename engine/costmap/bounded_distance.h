#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

namespace lidarmap::costmap {

// Exact squared Euclidean distances on a grid, up to a bound: for each cell of a window, the
// squared centre-to-centre distance in cells (dx^2 + dy^2, an integer) to the nearest source
// cell, when that is at most max_distance^2, else kFar.
//
// Two separable passes, as in the exact distance transforms of Saito & Toriwaki (1994) and
// Felzenszwalb & Huttenlocher (2004): a column pass gives each cell its vertical distance g to
// the nearest source in its column (capped at max_distance + 1), then a row pass takes
// d^2(x) = min over q of g(q)^2 + (x - q)^2. The row pass only looks at columns q with
// g(q) <= max_distance and only at x with (x - q)^2 <= max_distance^2 - g(q)^2: a minimum that
// lies within the bound always comes from such a pair, so the bounded result is exact, and the
// work is proportional to the cells near sources instead of (window x bound). A column whose
// neighbour has a smaller g is dominated on that side and stamps only the other half.
//
// Reuses its buffers between calls; not thread-safe.
class BoundedDistance {
 public:
  static constexpr int32_t kFar = std::numeric_limits<int32_t>::max();

  // cells: the first cell of the region to search (row-major, `stride` cells from one row to the
  // next, `width` x `height` cells); is_source[v]: whether a cell of value v is a source;
  // max_distance: the bound, cells (0..65000). The window [x0, xn) x [y0, yn) is relative to the
  // region. row(y, d2) is called for each window row in increasing y with d2[x - x0] for the
  // window's columns. Returns the number of source cells found in the region.
  std::size_t compute(const uint8_t* cells, std::size_t stride, int width, int height,
                      const std::array<bool, 256>& is_source, int max_distance, int x0, int y0,
                      int xn, int yn, const std::function<void(int, const int32_t*)>& row);

 private:
  std::vector<uint16_t> g_;    // vertical distances, width x height
  std::vector<int32_t> best_;  // one window row
  std::vector<int32_t> sq_;    // sq_[k + max] = k^2 for k in [-max, max]
  std::vector<int32_t> half_;  // half_[g] = floor(sqrt(max^2 - g^2))
  int table_max_ = -1;
};

}  // namespace lidarmap::costmap
