#include "costmap/bounded_distance.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace lidarmap::costmap {

std::size_t BoundedDistance::compute(const uint8_t* cells, std::size_t stride, int width,
                                     int height, const std::array<bool, 256>& is_source,
                                     int max_distance, int x0, int y0, int xn, int yn,
                                     const std::function<void(int, const int32_t*)>& row) {
  assert(max_distance >= 0 && max_distance <= 65000);
  x0 = std::clamp(x0, 0, width);
  xn = std::clamp(xn, x0, width);
  y0 = std::clamp(y0, 0, height);
  yn = std::clamp(yn, y0, height);
  const int wn = xn - x0;
  if (wn == 0 || yn == y0) return 0;
  const int max_d = max_distance;
  const int32_t max_d2 = max_d * max_d;

  if (table_max_ != max_d) {
    sq_.resize(static_cast<std::size_t>(2 * max_d + 1));
    for (int k = -max_d; k <= max_d; ++k) sq_[static_cast<std::size_t>(k + max_d)] = k * k;
    half_.resize(static_cast<std::size_t>(max_d + 1));
    for (int g = 0; g <= max_d; ++g) {
      int h = static_cast<int>(std::sqrt(static_cast<double>(max_d2 - g * g)));
      while (h * h > max_d2 - g * g) --h;
      while ((h + 1) * (h + 1) <= max_d2 - g * g) ++h;
      half_[static_cast<std::size_t>(g)] = h;
    }
    table_max_ = max_d;
  }

  // Column pass over the whole region: forward (from row 0 up), then backward.
  const auto w = static_cast<std::size_t>(width);
  g_.resize(w * static_cast<std::size_t>(height));
  const uint16_t cap = static_cast<uint16_t>(max_d + 1);
  std::size_t sources = 0;
  for (int y = 0; y < height; ++y) {
    const uint8_t* c = cells + static_cast<std::size_t>(y) * stride;
    uint16_t* g = g_.data() + static_cast<std::size_t>(y) * w;
    const uint16_t* below = y > 0 ? g - w : nullptr;
    for (std::size_t x = 0; x < w; ++x) {
      const bool src = is_source[c[x]];
      sources += src ? 1 : 0;
      const uint16_t from_below =
          below ? static_cast<uint16_t>(std::min<int>(below[x] + 1, cap)) : cap;
      g[x] = src ? 0 : from_below;
    }
  }
  best_.resize(static_cast<std::size_t>(wn));
  if (sources == 0) {
    std::fill(best_.begin(), best_.end(), kFar);
    for (int y = y0; y < yn; ++y) row(y, best_.data());
    return 0;
  }
  for (int y = height - 2; y >= y0; --y) {
    uint16_t* g = g_.data() + static_cast<std::size_t>(y) * w;
    const uint16_t* above = g + w;
    for (std::size_t x = 0; x < w; ++x) {
      const uint16_t from_above = static_cast<uint16_t>(std::min<int>(above[x] + 1, cap));
      g[x] = std::min(g[x], from_above);
    }
  }

  // Row pass over the window's rows, from the columns within max_d of the window.
  const int q0 = std::max(0, x0 - max_d), q1 = std::min(width, xn + max_d);
  const int32_t* sq = sq_.data() + max_d;  // sq[k] = k^2 for |k| <= max_d
  for (int y = y0; y < yn; ++y) {
    const uint16_t* g = g_.data() + static_cast<std::size_t>(y) * w;
    std::fill(best_.begin(), best_.end(), kFar);
    int32_t* best = best_.data() - x0;  // best[x] for x in [x0, xn)
    for (int q = q0; q < q1; ++q) {
      const int gq = g[q];
      if (gq > max_d) continue;
      const int h = half_[static_cast<std::size_t>(gq)];
      int lo = std::max(x0, q - h), hi = std::min(xn - 1, q + h);
      // A neighbour with a smaller g is at least as near for every x on its side (its parabola
      // g'^2 + (x - q -+ 1)^2 lies below when g' <= g - 1), and its range covers that side.
      if (q + 1 < q1 && g[q + 1] < gq) hi = std::min(hi, q);
      if (q - 1 >= q0 && g[q - 1] < gq) lo = std::max(lo, q);
      const int32_t g2 = gq * gq;
      const int32_t* s = sq - q;  // s[x] = (x - q)^2
      for (int x = lo; x <= hi; ++x) best[x] = std::min(best[x], g2 + s[x]);
    }
    row(y, best_.data());
  }
  return sources;
}

}  // namespace lidarmap::costmap
