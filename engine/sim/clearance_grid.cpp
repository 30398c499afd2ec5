#include "sim/clearance_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/world_raster.h"

namespace lidarmap::sim {
namespace {

// "No blocked pixel seen yet" in the distance transform, squared pixels. Finite, so that the
// intersection of two such parabolas stays a number.
constexpr double kFar = 1e20;
// A world without a raster is drawn into at most this many fine pixels (8 bytes each).
constexpr double kMaxFinePixels = 4e6;

// The squared Euclidean distance transform of one row or column, in place: f[q] becomes
// min_p (q - p)^2 + f[p]. v, z and out are scratch of at least n, n + 1 and n entries.
void distanceTransform1d(double* f, std::ptrdiff_t stride, int n, std::vector<int>& v,
                         std::vector<double>& z, std::vector<double>& out) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  auto at = [&](int q) -> double { return f[q * stride]; };
  // The lower envelope of the parabolas (x - p)^2 + f[p]: parabola v[k] is lowest on
  // [z[k], z[k + 1]).
  std::size_t k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    const double fq = at(q) + static_cast<double>(q) * q;
    double s;
    for (;;) {
      const int p = v[k];
      s = (fq - (at(p) + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;  // never below 0: z[0] = -inf and s is finite
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const int p = v[k];
    out[static_cast<std::size_t>(q)] = static_cast<double>(q - p) * (q - p) + at(p);
  }
  for (int q = 0; q < n; ++q) f[q * stride] = out[static_cast<std::size_t>(q)];
}

// The 2-D squared distance transform of a w x h image (row-major), in place.
void distanceTransform2d(std::vector<double>& f, int w, int h) {
  const int n = std::max(w, h);
  std::vector<int> v(static_cast<std::size_t>(n));
  std::vector<double> z(static_cast<std::size_t>(n) + 1), out(static_cast<std::size_t>(n));
  for (int i = 0; i < w; ++i) distanceTransform1d(f.data() + i, w, h, v, z, out);
  for (int j = 0; j < h; ++j) {
    distanceTransform1d(f.data() + static_cast<std::ptrdiff_t>(j) * w, 1, w, v, z, out);
  }
}

}  // namespace

ClearanceGrid::ClearanceGrid(const World& world, double cell) {
  if (!(cell > 0.0) || !std::isfinite(cell)) {
    throw std::invalid_argument("ClearanceGrid: cell must be > 0 m");
  }
  // The fine image and how many of its pixels (k x k) make one planning cell.
  GridFrame fine;
  int k = 1;
  const World::Raster* raster = world.raster_.get();
  if (raster) {
    fine = raster->grid;
    origin_x_ = raster->origin_x;
    origin_y_ = raster->origin_y;
    origin_yaw_ = raster->origin_yaw;
    k = std::max(1, static_cast<int>(std::lround(cell / fine.cell)));
  } else {
    const Bounds b = world.bounds();
    const double w = b.max_x - b.min_x + 2.0 * cell, h = b.max_y - b.min_y + 2.0 * cell;
    double pixel = cell / 2.0;
    if (w * h / (pixel * pixel) > kMaxFinePixels) pixel = std::sqrt(w * h / kMaxFinePixels);
    k = std::max(1, static_cast<int>(std::lround(cell / pixel)));
    pixel = std::max(pixel, cell / k);
    fine.x0 = b.min_x - cell;
    fine.y0 = b.min_y - cell;
    fine.cell = pixel;
    fine.nx = k * std::max(1, static_cast<int>(std::ceil(w / (k * pixel))));
    fine.ny = k * std::max(1, static_cast<int>(std::ceil(h / (k * pixel))));
  }
  grid_ = GridFrame{fine.x0, fine.y0, fine.cell * k, (fine.nx + k - 1) / k, (fine.ny + k - 1) / k};

  // Blocked pixels are 0, the others kFar, with a blocked border of one pixel all round that
  // stands for everything outside the image.
  const int fw = fine.nx + 2, fh = fine.ny + 2;
  std::vector<double> d2(static_cast<std::size_t>(fw) * static_cast<std::size_t>(fh), kFar);
  auto fineAt = [&](int i, int j) -> double& {
    return d2[static_cast<std::size_t>(j + 1) * static_cast<std::size_t>(fw) +
              static_cast<std::size_t>(i + 1)];
  };
  for (int i = -1; i <= fine.nx; ++i) fineAt(i, -1) = fineAt(i, fine.ny) = 0.0;
  for (int j = -1; j <= fine.ny; ++j) fineAt(-1, j) = fineAt(fine.nx, j) = 0.0;
  if (raster) {
    for (int j = 0; j < fine.ny; ++j) {
      for (int i = 0; i < fine.nx; ++i) {
        const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(fine.nx) +
                              static_cast<std::size_t>(i);
        if (raster->occupied[c] != 0 || raster->unknown[c] != 0) fineAt(i, j) = 0.0;
      }
    }
  }
  // Segments: every pixel the segment pierces (Amanatides & Woo; a segment touching a pixel only
  // at its corner lies in the closed square of a neighbour that is marked).
  for (const Segment& s : world.segments()) {
    double ax, ay, bx, by;
    toGrid(s.x0, s.y0, ax, ay);
    toGrid(s.x1, s.y1, bx, by);
    traverseGrid(fine, ax, ay, bx - ax, by - ay, 1.0, [&](int i, int j, double, double) {
      fineAt(i, j) = 0.0;
      return false;
    });
  }
  // Circles: every pixel whose square meets the disc.
  for (const Circle& c : world.circles()) {
    double cx, cy;
    toGrid(c.cx, c.cy, cx, cy);
    const auto lo = [&](double v, double v0) {
      return static_cast<int>(std::floor((v - c.r - v0) / fine.cell));
    };
    const int i0 = std::max(0, lo(cx, fine.x0)), j0 = std::max(0, lo(cy, fine.y0));
    const int i1 =
        std::min(fine.nx - 1, static_cast<int>(std::floor((cx + c.r - fine.x0) / fine.cell)));
    const int j1 =
        std::min(fine.ny - 1, static_cast<int>(std::floor((cy + c.r - fine.y0) / fine.cell)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const double px = fine.x0 + (i + 0.5) * fine.cell, py = fine.y0 + (j + 0.5) * fine.cell;
        const double ex = std::max(0.0, std::abs(cx - px) - 0.5 * fine.cell);
        const double ey = std::max(0.0, std::abs(cy - py) - 0.5 * fine.cell);
        if (ex * ex + ey * ey <= c.r * c.r) fineAt(i, j) = 0.0;
      }
    }
  }

  distanceTransform2d(d2, fw, fh);

  // A planning cell takes its pixels' smallest distance; pixels past the image (when k does not
  // divide its size) lie outside the map and are blocked.
  const double margin = fine.cell * std::sqrt(2.0);
  clear_.assign(static_cast<std::size_t>(grid_.nx) * static_cast<std::size_t>(grid_.ny), 0.0);
  for (int cj = 0; cj < grid_.ny; ++cj) {
    for (int ci = 0; ci < grid_.nx; ++ci) {
      double best = kFar;
      for (int j = cj * k; j < cj * k + k; ++j) {
        for (int i = ci * k; i < ci * k + k; ++i) {
          best = (i < fine.nx && j < fine.ny) ? std::min(best, fineAt(i, j)) : 0.0;
          if (best == 0.0) break;
        }
        if (best == 0.0) break;
      }
      clear_[index(ci, cj)] = std::max(0.0, std::sqrt(best) * fine.cell - margin);
    }
  }
}

void ClearanceGrid::toGrid(double x, double y, double& gx, double& gy) const {
  if (origin_yaw_ == 0.0) {
    gx = x - origin_x_;
    gy = y - origin_y_;
    return;
  }
  const double c = std::cos(origin_yaw_), s = std::sin(origin_yaw_);
  const double rx = x - origin_x_, ry = y - origin_y_;
  gx = c * rx + s * ry;
  gy = -s * rx + c * ry;
}

bool ClearanceGrid::cellOf(double x, double y, int& i, int& j) const {
  double gx, gy;
  toGrid(x, y, gx, gy);
  const double fi = std::floor((gx - grid_.x0) / grid_.cell);
  const double fj = std::floor((gy - grid_.y0) / grid_.cell);
  if (!(fi >= 0.0 && fj >= 0.0 && fi < grid_.nx && fj < grid_.ny)) return false;  // also NaN
  i = static_cast<int>(fi);
  j = static_cast<int>(fj);
  return true;
}

double ClearanceGrid::clearanceAt(double x, double y) const {
  int i, j;
  return cellOf(x, y, i, j) ? clear_[index(i, j)] : 0.0;
}

void ClearanceGrid::cellCentre(int i, int j, double& x, double& y) const {
  const double gx = grid_.x0 + (i + 0.5) * grid_.cell, gy = grid_.y0 + (j + 0.5) * grid_.cell;
  if (origin_yaw_ == 0.0) {
    x = origin_x_ + gx;
    y = origin_y_ + gy;
    return;
  }
  const double c = std::cos(origin_yaw_), s = std::sin(origin_yaw_);
  x = origin_x_ + c * gx - s * gy;
  y = origin_y_ + s * gx + c * gy;
}

bool ClearanceGrid::segmentClear(double x0, double y0, double x1, double y1,
                                 double clearance) const {
  int i, j;
  if (!cellOf(x0, y0, i, j) || !cellOf(x1, y1, i, j)) return false;
  double ax, ay, bx, by;
  toGrid(x0, y0, ax, ay);
  toGrid(x1, y1, bx, by);
  bool clear = true;
  traverseGrid(grid_, ax, ay, bx - ax, by - ay, 1.0, [&](int ci, int cj, double, double) {
    clear = clear_[index(ci, cj)] >= clearance;
    return !clear;
  });
  return clear;
}

}  // namespace lidarmap::sim
