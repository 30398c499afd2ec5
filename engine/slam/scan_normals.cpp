#include "slam/scan_normals.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace lidarmap::slam {

void estimateScanNormals(const std::vector<double>& px, const std::vector<double>& py,
                         std::vector<double>& nx, std::vector<double>& ny, std::vector<char>* sparse) {
  // A line fit (principal axis) over the neighbours within kRadius along the scan: the LMS100's
  // 12 mm noise makes the direction between adjacent points (1 cm apart near the robot) random,
  // so the neighbourhood must span at least kMinSpan. Where a wall is seen at a grazing angle the
  // points are far apart; then the two neighbours, if collinear, define it.
  constexpr double kRadius = 0.3, kRadiusPerMetre = 0.03, kMinSpan = 0.15, kMaxFlatness = 0.05, kFarGap = 2.0,
                   kDenseGap = 0.1;
  const std::size_t n = px.size();
  nx.assign(n, 0.0);
  ny.assign(n, 0.0);
  // Prefix sums of the moments make each window's line fit O(1).
  std::vector<double> sx(n + 1, 0), sy(n + 1, 0), sxx(n + 1, 0), sxy(n + 1, 0), syy(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    sx[i + 1] = sx[i] + px[i];
    sy[i + 1] = sy[i] + py[i];
    sxx[i + 1] = sxx[i] + px[i] * px[i];
    sxy[i + 1] = sxy[i] + px[i] * py[i];
    syy[i + 1] = syy[i] + py[i] * py[i];
  }
  auto d2 = [&](std::size_t a, std::size_t b) {
    const double dx = px[a] - px[b], dy = py[a] - py[b];
    return dx * dx + dy * dy;
  };
  std::size_t lo = 0, hi = 0;
  for (std::size_t k = 0; k < n; ++k) {
    // Far points are sparse: the radius grows with range (3 cm per metre, +-3 beams at 0.5 deg).
    const double radius = std::max(kRadius, kRadiusPerMetre * std::hypot(px[k], py[k]));
    const double r2 = radius * radius;
    // The window [lo, hi] of consecutive points within kRadius of point k (two pointers: it
    // moves forward with k; a jump in range shrinks it to k itself).
    if (lo > k) lo = k;
    while (lo < k && d2(lo, k) >= r2) ++lo;
    if (hi < k) hi = k;
    while (hi + 1 < n && d2(hi + 1, k) < r2) ++hi;
    while (hi > k && d2(hi, k) >= r2) --hi;
    // Extend backwards over points the forward scan skipped (the window must be contiguous).
    std::size_t l = k;
    while (l > lo && d2(l - 1, k) < r2) --l;
    lo = l;
    const double span2 = d2(lo, hi);
    if (hi - lo + 1 >= 5 && span2 >= kMinSpan * kMinSpan) {
      const double cnt = static_cast<double>(hi - lo + 1);
      const double mx = (sx[hi + 1] - sx[lo]) / cnt, my = (sy[hi + 1] - sy[lo]) / cnt;
      const double cxx = (sxx[hi + 1] - sxx[lo]) - cnt * mx * mx;
      const double cxy = (sxy[hi + 1] - sxy[lo]) - cnt * mx * my;
      const double cyy = (syy[hi + 1] - syy[lo]) - cnt * my * my;
      const double tr = cxx + cyy, det = cxx * cyy - cxy * cxy;
      const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
      const double lmax = tr / 2 + disc, lmin = std::max(0.0, tr / 2 - disc);
      if (lmax <= 0 || lmin / lmax > kMaxFlatness) continue;  // not a line: a corner or clutter
      // The normal is the eigenvector of lmin.
      double vx = cxy, vy = lmin - cxx;
      if (std::hypot(vx, vy) < 1e-15) vx = lmin - cyy, vy = cxy;
      const double len = std::hypot(vx, vy);
      if (len < 1e-15) continue;
      nx[k] = vx / len;
      ny[k] = vy / len;
      continue;
    }
    if (k == 0 || k + 1 >= n || hi - lo + 1 >= 3) continue;
    // Sparse points: the two neighbours, when collinear with this one.
    const double ax = px[k + 1] - px[k - 1], ay = py[k + 1] - py[k - 1];
    const double len = std::hypot(ax, ay);
    if (len < 1e-6 || len > 2 * kFarGap) continue;
    if (std::hypot(px[k] - px[k - 1], py[k] - py[k - 1]) > kFarGap ||
        std::hypot(px[k + 1] - px[k], py[k + 1] - py[k]) > kFarGap) {
      continue;
    }
    const double cross = std::abs((px[k] - px[k - 1]) * ay - (py[k] - py[k - 1]) * ax) / len;
    if (cross > 0.03) continue;
    nx[k] = -ay / len;
    ny[k] = ax / len;
  }
  // A point without a surface whose nearer neighbour is farther than kDenseGap is "sparse".
  if (!sparse) return;
  sparse->assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (nx[k] != 0.0 || ny[k] != 0.0) continue;
    double nearest = 1e9;
    if (k > 0) nearest = std::min(nearest, std::sqrt(d2(k - 1, k)));
    if (k + 1 < n) nearest = std::min(nearest, std::sqrt(d2(k + 1, k)));
    (*sparse)[k] = nearest > kDenseGap ? 1 : 0;
  }
}

}  // namespace lidarmap::slam
