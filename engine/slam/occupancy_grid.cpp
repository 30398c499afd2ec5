#include "slam/occupancy_grid.h"

#include <algorithm>
#include <cmath>

namespace lidarmap::slam {
namespace {

float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

constexpr int kBlock = 64;  // growth granularity, cells

int roundUpBlock(int n) { return (n + kBlock - 1) / kBlock * kBlock; }

}  // namespace

OccupancyGrid::OccupancyGrid(double resolution, double initial_size, GridUpdateOptions options)
    : resolution_(resolution), options_(options) {
  free_delta_ = logit(options_.update_factor_free);
  occ_delta_ = logit(options_.update_factor_occupied);
  const int n = roundUpBlock(std::max(1, static_cast<int>(std::ceil(initial_size / resolution))));
  width_ = height_ = n;
  origin_x_ = origin_y_ = -0.5 * n * resolution;
  cells_.assign(static_cast<std::size_t>(n) * n, 0.0f);
  prob_.assign(cells_.size(), 0.5f);
  stamp_.assign(cells_.size(), 0);
  marked_occupied_.assign(cells_.size(), 0);
}

std::size_t OccupancyGrid::memoryBytes() const {
  return cells_.size() * (2 * sizeof(float) + sizeof(uint32_t) + sizeof(uint8_t));
}

double OccupancyGrid::probability(int i, int j) const { return inside(i, j) ? prob_[index(i, j)] : 0.5; }

std::vector<int8_t> OccupancyGrid::toPercent() const {
  std::vector<int8_t> out(cells_.size());
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    const float l = cells_[k];
    if (l == 0.0f) {
      out[k] = -1;
    } else {
      const double p = 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(l)));
      out[k] = static_cast<int8_t>(std::lround(p * 100.0));
    }
  }
  return out;
}

namespace {
float toProbability(float l) { return 1.0f - 1.0f / (1.0f + std::exp(l)); }
}  // namespace

void OccupancyGrid::setLogOdds(int i, int j, float v) {
  if (!inside(i, j)) return;
  cells_[index(i, j)] = v;
  prob_[index(i, j)] = toProbability(v);
}

bool OccupancyGrid::ensureContains(double x0, double y0, double x1, double y1) {
  const double margin = 2.0;  // m
  const int i0 = static_cast<int>(std::floor(toMapX(x0 - margin)));
  const int j0 = static_cast<int>(std::floor(toMapY(y0 - margin)));
  const int i1 = static_cast<int>(std::ceil(toMapX(x1 + margin)));
  const int j1 = static_cast<int>(std::ceil(toMapY(y1 + margin)));
  if (i0 >= 0 && j0 >= 0 && i1 < width_ && j1 < height_) return true;
  // Grow by at least half the current size in each direction that needs it (amortised O(1)).
  const int grow_left = i0 < 0 ? roundUpBlock(std::max(-i0, width_ / 2)) : 0;
  const int grow_down = j0 < 0 ? roundUpBlock(std::max(-j0, height_ / 2)) : 0;
  const int grow_right = i1 >= width_ ? roundUpBlock(std::max(i1 - width_ + 1, width_ / 2)) : 0;
  const int grow_up = j1 >= height_ ? roundUpBlock(std::max(j1 - height_ + 1, height_ / 2)) : 0;
  const int nw = width_ + grow_left + grow_right;
  const int nh = height_ + grow_down + grow_up;
  if (static_cast<double>(nw) * nh > options_.max_cells) {
    ++refused_growths_;
    return false;
  }
  std::vector<float> cells(static_cast<std::size_t>(nw) * nh, 0.0f);
  std::vector<float> prob(cells.size(), 0.5f);
  for (int j = 0; j < height_; ++j) {
    const std::size_t dst = static_cast<std::size_t>(j + grow_down) * nw + grow_left;
    std::copy_n(&cells_[index(0, j)], width_, &cells[dst]);
    std::copy_n(&prob_[index(0, j)], width_, &prob[dst]);
  }
  cells_.swap(cells);
  prob_.swap(prob);
  stamp_.assign(cells_.size(), 0);
  marked_occupied_.assign(cells_.size(), 0);
  pass_ = 0;
  width_ = nw;
  height_ = nh;
  origin_x_ -= grow_left * resolution_;
  origin_y_ -= grow_down * resolution_;
  return true;
}

void OccupancyGrid::markCell(int i, int j, float delta, bool occupied) {
  if (!inside(i, j)) return;
  const std::size_t k = index(i, j);
  if (stamp_[k] == pass_) {
    // Already updated in this pass: an occupied mark replaces an earlier free one, nothing else.
    if (!occupied || marked_occupied_[k]) return;
    cells_[k] -= free_delta_;  // undo the free update of this pass
  }
  stamp_[k] = pass_;
  marked_occupied_[k] = occupied ? 1 : 0;
  const float lim = static_cast<float>(options_.log_odds_limit);
  cells_[k] = std::clamp(cells_[k] + delta, -lim, lim);
  prob_[k] = toProbability(cells_[k]);
}

void OccupancyGrid::update(const LaserScan& scan, const Pose2D& pose, double min_range, double max_range) {
  // Bounds of this scan's endpoints, to grow the grid first.
  double x0 = pose.x, x1 = pose.x, y0 = pose.y, y1 = pose.y;
  const double clear = options_.no_return_clear_distance;
  for (std::size_t b = 0; b < scan.size(); ++b) {
    const double r = scan.ranges[b];
    const bool hit = scan.valid(b) && r >= min_range && r <= max_range;
    const double len = hit ? r : (clear > 0 ? clear : 0.0);
    if (len <= 0) continue;
    const double a = pose.theta + scan.angle(b);
    const double ex = pose.x + len * std::cos(a), ey = pose.y + len * std::sin(a);
    x0 = std::min(x0, ex), x1 = std::max(x1, ex), y0 = std::min(y0, ey), y1 = std::max(y1, ey);
  }
  ensureContains(x0, y0, x1, y1);
  if (++pass_ == 0) {  // wrapped: reset the stamps
    std::fill(stamp_.begin(), stamp_.end(), 0);
    pass_ = 1;
  }
  const double sx = toMapX(pose.x), sy = toMapY(pose.y);
  const int si = static_cast<int>(std::floor(sx)), sj = static_cast<int>(std::floor(sy));
  const double connect = options_.endpoint_connect_distance;
  bool have_prev = false;
  int pi = 0, pj = 0;
  double pxw = 0, pyw = 0;
  for (std::size_t b = 0; b < scan.size(); ++b) {
    const double r = scan.ranges[b];
    const bool hit = scan.valid(b) && r >= min_range && r <= max_range;
    const double len = hit ? r : (clear > 0 && !(scan.valid(b) && r < min_range) ? clear : 0.0);
    if (len <= 0) {
      have_prev = false;
      continue;
    }
    const double a = pose.theta + scan.angle(b);
    const double ex = sx + len * std::cos(a) / resolution_;
    const double ey = sy + len * std::sin(a) / resolution_;
    const int ei = static_cast<int>(std::floor(ex)), ej = static_cast<int>(std::floor(ey));
    markLine(si, sj, ei, ej, free_delta_, false, false);  // free up to the endpoint (exclusive)
    markCell(ei, ej, hit ? occ_delta_ : free_delta_, hit);
    if (hit && connect > 0) {
      const double wx = ex * resolution_, wy = ey * resolution_;
      if (have_prev && std::hypot(wx - pxw, wy - pyw) < connect) {
        markLine(pi, pj, ei, ej, occ_delta_, true, false);
      }
      have_prev = true;
      pi = ei, pj = ej, pxw = wx, pyw = wy;
    } else {
      have_prev = false;
    }
  }
}

void OccupancyGrid::markLine(int i0, int j0, int i1, int j1, float delta, bool occupied, bool last) {
  // Bresenham from (i0, j0) towards (i1, j1).
  int i = i0, j = j0;
  const int di = std::abs(i1 - i0), dj = std::abs(j1 - j0);
  const int step_i = i1 > i0 ? 1 : -1, step_j = j1 > j0 ? 1 : -1;
  int err = di - dj;
  while (i != i1 || j != j1) {
    markCell(i, j, delta, occupied);
    const int e2 = 2 * err;
    if (e2 > -dj) {
      err -= dj;
      i += step_i;
    }
    if (e2 < di) {
      err += di;
      j += step_j;
    }
  }
  if (last) markCell(i1, j1, delta, occupied);
}

double OccupancyGrid::interpolate(double mx, double my, double* dx, double* dy) const {
  // Cell values live at cell centres: shift by half a cell.
  const double x = mx - 0.5, y = my - 0.5;
  const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
  const double fx = x - i, fy = y - j;
  double p00, p10, p01, p11;
  if (i >= 0 && j >= 0 && i + 1 < width_ && j + 1 < height_) {
    const float* row0 = &prob_[index(i, j)];
    const float* row1 = row0 + width_;
    p00 = row0[0], p10 = row0[1], p01 = row1[0], p11 = row1[1];
  } else {
    auto p = [&](int a, int b) -> double { return inside(a, b) ? prob_[index(a, b)] : 0.5; };
    p00 = p(i, j), p10 = p(i + 1, j), p01 = p(i, j + 1), p11 = p(i + 1, j + 1);
  }
  if (dx) *dx = (1 - fy) * (p10 - p00) + fy * (p11 - p01);
  if (dy) *dy = (1 - fx) * (p01 - p00) + fx * (p11 - p10);
  return (1 - fy) * ((1 - fx) * p00 + fx * p10) + fy * ((1 - fx) * p01 + fx * p11);
}

}  // namespace lidarmap::slam
