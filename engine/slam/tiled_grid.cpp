#include "slam/tiled_grid.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <unordered_set>

namespace lidarmap::slam {
namespace {

float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

// The packed cell with the state of log-odds v.
uint16_t withState(uint16_t c, float v) {
  const uint16_t s = v > 0.0f ? TiledGrid::kOccupied : (v < 0.0f ? TiledGrid::kFree : 0);
  return static_cast<uint16_t>((c & 0x3FFF) | (s << 14));
}

// Per-thread scratch of one update pass: what each cell of the scan's bounding box received.
struct UpdateScratch {
  std::vector<uint8_t> mark;  // 0 untouched, 1 free, 2 occupied
  std::vector<uint32_t> touched;
};

}  // namespace

TiledGrid::TiledGrid(double resolution, GridUpdateOptions options)
    : resolution_(resolution), inv_resolution_(1.0 / resolution), options_(options) {
  free_delta_ = logit(options_.update_factor_free);
  occ_delta_ = logit(options_.update_factor_occupied);
  prob_lim_ = static_cast<float>(std::max(options_.log_odds_limit, 1.0));
  prob_scale_ = kProbTableSize / (2.0f * prob_lim_);
  auto table = std::make_shared<std::vector<float>>(kProbTableSize + 1);
  for (int k = 0; k <= kProbTableSize; ++k) {
    const double l = -prob_lim_ + k / static_cast<double>(prob_scale_);
    (*table)[k] = static_cast<float>(1.0 - 1.0 / (1.0 + std::exp(l)));
  }
  (*table)[kProbTableSize / 2] = 0.5f;  // unknown, exactly
  prob_table_ = std::move(table);
}

void TiledGrid::hitPoint(int i, int j, double& wx, double& wy) const {
  const Tile* t = tile(i >> kTileBits, j >> kTileBits);
  const int k = (j & (kTileSize - 1)) * kTileSize + (i & (kTileSize - 1));
  const double dx = t ? offsetX(t->cell[k]) / kOffsetScale : 0.0;
  const double dy = t ? offsetY(t->cell[k]) / kOffsetScale : 0.0;
  wx = (i + 0.5 + dx) * resolution_;
  wy = (j + 0.5 + dy) * resolution_;
}

double TiledGrid::probability(int i, int j) const {
  const double l = logOdds(i, j);
  return 1.0 - 1.0 / (1.0 + std::exp(l));
}

void TiledGrid::ensureTiles(int tx0, int ty0, int tx1, int ty1) {
  if (ntx_ > 0 && tx0 >= tx0_ && ty0 >= ty0_ && tx1 < tx0_ + ntx_ && ty1 < ty0_ + nty_) return;
  int nx0 = tx0, ny0 = ty0, nx1 = tx1, ny1 = ty1;
  if (ntx_ > 0) {
    // Grow by at least a quarter of the current size on each side that needs it.
    const int gx = std::max(1, ntx_ / 4), gy = std::max(1, nty_ / 4);
    nx0 = tx0 < tx0_ ? std::min(tx0, tx0_ - gx) : tx0_;
    ny0 = ty0 < ty0_ ? std::min(ty0, ty0_ - gy) : ty0_;
    nx1 = tx1 >= tx0_ + ntx_ ? std::max(tx1, tx0_ + ntx_ - 1 + gx) : tx0_ + ntx_ - 1;
    ny1 = ty1 >= ty0_ + nty_ ? std::max(ty1, ty0_ + nty_ - 1 + gy) : ty0_ + nty_ - 1;
  }
  const int nw = nx1 - nx0 + 1, nh = ny1 - ny0 + 1;
  std::vector<std::shared_ptr<const Tile>> table(static_cast<std::size_t>(nw) * nh);
  for (int b = 0; b < nty_; ++b) {
    for (int a = 0; a < ntx_; ++a) {
      table[static_cast<std::size_t>(b + ty0_ - ny0) * nw + (a + tx0_ - nx0)] =
          std::move(tiles_[static_cast<std::size_t>(b) * ntx_ + a]);
    }
  }
  tiles_.swap(table);
  tx0_ = nx0, ty0_ = ny0, ntx_ = nw, nty_ = nh;
}

TiledGrid::Tile* TiledGrid::writableTile(int tx, int ty) {
  auto& slot = tiles_[static_cast<std::size_t>(ty - ty0_) * ntx_ + (tx - tx0_)];
  if (!slot) {
    slot = std::make_shared<Tile>();
  } else if (slot.use_count() > 1) {
    // Shared with another grid: clone before writing. (A use count that drops concurrently
    // only costs an unneeded copy; it can never rise, since only this grid copies its slots.)
    slot = std::make_shared<Tile>(*slot);
  } else {
    // Sole owner. If another grid (on another thread) released the tile just now, its release
    // happens-before our writes.
    std::atomic_thread_fence(std::memory_order_acquire);
  }
  // Every tile is created as a non-const Tile (make_shared<Tile>), and it is ours alone now.
  return const_cast<Tile*>(slot.get());
}

void TiledGrid::setLogOdds(int i, int j, float v) {
  const int tx = i >> kTileBits, ty = j >> kTileBits;
  ensureTiles(tx, ty, tx, ty);
  Tile* t = writableTile(tx, ty);
  const int k = (j & (kTileSize - 1)) * kTileSize + (i & (kTileSize - 1));
  t->log_odds[k] = v;
  t->cell[k] = withState(t->cell[k], v);
}

void TiledGrid::update(const LaserScan& scan, const Pose2D& pose, double min_range,
                       double max_range) {
  // Bounding box of the beams, in cells.
  const double sxw = pose.x, syw = pose.y;
  double x0 = sxw, x1 = sxw, y0 = syw, y1 = syw;
  std::vector<double> ex, ey;  // endpoints in cells (continuous), hits only
  ex.reserve(scan.size());
  ey.reserve(scan.size());
  for (std::size_t b = 0; b < scan.size(); ++b) {
    const double r = scan.ranges[b];
    if (!scan.valid(b) || r < min_range || r > max_range) continue;
    const double a = pose.theta + scan.angle(b);
    const double wx = sxw + r * std::cos(a), wy = syw + r * std::sin(a);
    x0 = std::min(x0, wx), x1 = std::max(x1, wx), y0 = std::min(y0, wy), y1 = std::max(y1, wy);
    ex.push_back(wx * inv_resolution_);
    ey.push_back(wy * inv_resolution_);
  }
  if (ex.empty()) return;
  const int bi0 = cellX(x0) - 1, bj0 = cellY(y0) - 1, bi1 = cellX(x1) + 1, bj1 = cellY(y1) + 1;
  ensureTiles(bi0 >> kTileBits, bj0 >> kTileBits, bi1 >> kTileBits, bj1 >> kTileBits);
  const int bw = bi1 - bi0 + 1, bh = bj1 - bj0 + 1;
  thread_local UpdateScratch scratch;
  if (scratch.mark.size() < static_cast<std::size_t>(bw) * bh)
    scratch.mark.assign(static_cast<std::size_t>(bw) * bh, 0);
  scratch.touched.clear();
  auto mark = [&](int i, int j, uint8_t what) {
    const uint32_t k = static_cast<uint32_t>((j - bj0) * bw + (i - bi0));
    uint8_t& m = scratch.mark[k];
    if (m == 0) scratch.touched.push_back(k);
    if (m < what) m = what;  // occupied wins over free
  };
  const int si = cellX(sxw), sj = cellY(syw);
  for (std::size_t b = 0; b < ex.size(); ++b) {
    const int ei = static_cast<int>(std::floor(ex[b])), ej = static_cast<int>(std::floor(ey[b]));
    // Bresenham from the laser's cell to the endpoint's (exclusive): free.
    int i = si, j = sj;
    const int di = std::abs(ei - si), dj = std::abs(ej - sj);
    const int step_i = ei > si ? 1 : -1, step_j = ej > sj ? 1 : -1;
    int err = di - dj;
    while (i != ei || j != ej) {
      mark(i, j, 1);
      const int e2 = 2 * err;
      if (e2 > -dj) err -= dj, i += step_i;
      if (e2 < di) err += di, j += step_j;
    }
    mark(ei, ej, 2);
  }
  // Apply, once per cell, and reset the scratch.
  const float lim = static_cast<float>(options_.log_odds_limit);
  int last_tx = INT32_MIN, last_ty = INT32_MIN;
  Tile* t = nullptr;
  for (uint32_t k : scratch.touched) {
    const int i = bi0 + static_cast<int>(k % bw), j = bj0 + static_cast<int>(k / bw);
    const int tx = i >> kTileBits, ty = j >> kTileBits;
    if (tx != last_tx || ty != last_ty) {
      t = writableTile(tx, ty);
      last_tx = tx, last_ty = ty;
    }
    const int cell = (j & (kTileSize - 1)) * kTileSize + (i & (kTileSize - 1));
    float& c = t->log_odds[cell];
    c = std::clamp(c + (scratch.mark[k] == 2 ? occ_delta_ : free_delta_), -lim, lim);
    t->cell[cell] = withState(t->cell[cell], c);
    scratch.mark[k] = 0;
  }
  // Every endpoint moves its cell's mean hit point (those tiles are this grid's alone now).
  last_tx = INT32_MIN, last_ty = INT32_MIN;
  for (std::size_t b = 0; b < ex.size(); ++b) {
    const int i = static_cast<int>(std::floor(ex[b])), j = static_cast<int>(std::floor(ey[b]));
    const int tx = i >> kTileBits, ty = j >> kTileBits;
    if (tx != last_tx || ty != last_ty) {
      t = writableTile(tx, ty);
      last_tx = tx, last_ty = ty;
    }
    const int cell = (j & (kTileSize - 1)) * kTileSize + (i & (kTileSize - 1));
    constexpr int kMaxHits = 32;
    const int n = std::min<int>(t->hits[cell] + 1, kMaxHits);
    t->hits[cell] = static_cast<uint8_t>(n);
    auto blend = [n](int q, double offset) {  // offset in cells, in [-0.5, 0.5)
      const double m = q / kOffsetScale;
      const double v = std::clamp(m + (offset - m) / n, -0.5, 0.5);
      return static_cast<int>(std::lround(v * kOffsetScale)) & 127;
    };
    uint16_t& c = t->cell[cell];
    const int qx = blend(offsetX(c), ex[b] - i - 0.5), qy = blend(offsetY(c), ey[b] - j - 0.5);
    c = static_cast<uint16_t>((c & 0xC000) | (qx << 7) | qy);
  }
}

double TiledGrid::nearestOccupiedDistanceSq(double ex, double ey, double fx, double fy,
                                            int kernel) const {
  const int ei = cellX(ex), ej = cellY(ey);
  const int fi = cellX(fx), fj = cellY(fy);
  double best = -1.0;
  constexpr int kMask = kTileSize - 1;
  const int eti = (ei - kernel) >> kTileBits, etj = (ej - kernel) >> kTileBits;
  const int fti = (fi - kernel) >> kTileBits, ftj = (fj - kernel) >> kTileBits;
  if (eti == (ei + kernel) >> kTileBits && etj == (ej + kernel) >> kTileBits &&
      fti == (fi + kernel) >> kTileBits && ftj == (fj + kernel) >> kTileBits) {
    // Fast path (most beams): both windows inside one tile each.
    const Tile* te = tile(eti, etj);
    if (!te) return -1.0;  // nothing occupied
    const Tile* tf = tile(fti, ftj);
    if (!tf) return -1.0;  // nothing free
    const uint16_t* e = te->cell.data();
    const uint16_t* f = tf->cell.data();
    constexpr double kOffset = 1.0 / kOffsetScale;
    for (int dj = -kernel; dj <= kernel; ++dj) {
      const int er = ((ej + dj) & kMask) * kTileSize, fr = ((fj + dj) & kMask) * kTileSize;
      for (int di = -kernel; di <= kernel; ++di) {
        const uint16_t c = e[er + ((ei + di) & kMask)];
        if (cellState(c) != kOccupied || cellState(f[fr + ((fi + di) & kMask)]) != kFree)
          continue;
        const double cx = (ei + di + 0.5 + offsetX(c) * kOffset) * resolution_ - ex,
                     cy = (ej + dj + 0.5 + offsetY(c) * kOffset) * resolution_ - ey;
        const double d2 = cx * cx + cy * cy;
        if (best < 0 || d2 < best) best = d2;
      }
    }
    return best;
  }
  for (int dj = -kernel; dj <= kernel; ++dj) {
    for (int di = -kernel; di <= kernel; ++di) {
      if (!(logOdds(ei + di, ej + dj) > 0.0f)) continue;
      if (!(logOdds(fi + di, fj + dj) < 0.0f)) continue;
      double hx, hy;
      hitPoint(ei + di, ej + dj, hx, hy);
      const double cx = hx - ex, cy = hy - ey;
      const double d2 = cx * cx + cy * cy;
      if (best < 0 || d2 < best) best = d2;
    }
  }
  return best;
}

float TiledGrid::blockLogOdds(int ci, int cj, int level) const {
  const int n = 1 << level;
  const int i0 = ci * n, j0 = cj * n;
  // A block never straddles tiles (the tile side is a multiple of 2^level).
  const Tile* t = tile(i0 >> kTileBits, j0 >> kTileBits);
  if (!t) return 0.0f;
  constexpr int kMask = kTileSize - 1;
  const float* row = t->log_odds.data() + (j0 & kMask) * kTileSize + (i0 & kMask);
  float m = row[0];
  for (int b = 0; b < n; ++b, row += kTileSize) {
    for (int a = 0; a < n; ++a) m = std::max(m, row[a]);
  }
  return m;
}

double TiledGrid::interpolate(double wx, double wy, double* dx, double* dy, int level) const {
  // Cell values live at cell centres: shift by half a (coarse) cell.
  const double inv = level > 0 ? inv_resolution_ / (1 << level) : inv_resolution_;
  const double x = wx * inv - 0.5, y = wy * inv - 0.5;
  const int i = floorInt(x), j = floorInt(y);
  const double fx = x - i, fy = y - j;
  double p00, p10, p01, p11;
  constexpr int kMask = kTileSize - 1;
  if (level == 0 && (i & kMask) != kMask && (j & kMask) != kMask) {
    const Tile* t = tile(i >> kTileBits, j >> kTileBits);
    if (!t) {
      p00 = p10 = p01 = p11 = 0.5;
    } else {
      const float* r0 = t->log_odds.data() + (j & kMask) * kTileSize + (i & kMask);
      const float* r1 = r0 + kTileSize;
      p00 = probabilityOf(r0[0]), p10 = probabilityOf(r0[1]);
      p01 = probabilityOf(r1[0]), p11 = probabilityOf(r1[1]);
    }
  } else {
    p00 = probabilityOf(blockLogOdds(i, j, level));
    p10 = probabilityOf(blockLogOdds(i + 1, j, level));
    p01 = probabilityOf(blockLogOdds(i, j + 1, level));
    p11 = probabilityOf(blockLogOdds(i + 1, j + 1, level));
  }
  if (dx) *dx = ((1 - fy) * (p10 - p00) + fy * (p11 - p01)) * inv;
  if (dy) *dy = ((1 - fx) * (p01 - p00) + fx * (p11 - p10)) * inv;
  return (1 - fy) * ((1 - fx) * p00 + fx * p10) + fy * ((1 - fx) * p01 + fx * p11);
}

std::size_t TiledGrid::tileCount() const {
  std::size_t n = 0;
  for (const auto& t : tiles_) n += t ? 1 : 0;
  return n;
}

std::size_t TiledGrid::memoryBytes() const {
  return tileCount() * sizeof(Tile) + tiles_.size() * sizeof(tiles_[0]);
}

std::size_t TiledGrid::uniqueTileCount(const std::vector<const TiledGrid*>& grids) {
  std::unordered_set<const Tile*> seen;
  for (const TiledGrid* g : grids) {
    for (const auto& t : g->tiles_) {
      if (t) seen.insert(t.get());
    }
  }
  return seen.size();
}

std::size_t TiledGrid::uniqueMemoryBytes(const std::vector<const TiledGrid*>& grids) {
  std::size_t table = 0;
  for (const TiledGrid* g : grids) table += g->tiles_.size() * sizeof(g->tiles_[0]);
  return uniqueTileCount(grids) * sizeof(Tile) + table;
}

void TiledGrid::cellBounds(int& i0, int& j0, int& i1, int& j1) const {
  i0 = tx0_ * kTileSize, j0 = ty0_ * kTileSize;
  i1 = (tx0_ + ntx_) * kTileSize, j1 = (ty0_ + nty_) * kTileSize;
}

OccupancyGrid TiledGrid::toOccupancyGrid() const {
  GridUpdateOptions go = options_;
  go.max_cells = std::max(go.max_cells, static_cast<double>(tiles_.size()) * kTileCells * 4.0);
  OccupancyGrid out(resolution_, kTileSize * resolution_, go);
  if (ntx_ == 0) return out;
  int i0, j0, i1, j1;
  cellBounds(i0, j0, i1, j1);
  out.ensureContains(i0 * resolution_, j0 * resolution_, i1 * resolution_, j1 * resolution_);
  const int oi = static_cast<int>(std::lround(out.originX() / resolution_));
  const int oj = static_cast<int>(std::lround(out.originY() / resolution_));
  for (int b = 0; b < nty_; ++b) {
    for (int a = 0; a < ntx_; ++a) {
      const Tile* t = tiles_[static_cast<std::size_t>(b) * ntx_ + a].get();
      if (!t) continue;
      for (int y = 0; y < kTileSize; ++y) {
        for (int x = 0; x < kTileSize; ++x) {
          const float v = t->log_odds[y * kTileSize + x];
          if (v != 0.0f)
            out.setLogOdds((tx0_ + a) * kTileSize + x - oi, (ty0_ + b) * kTileSize + y - oj, v);
        }
      }
    }
  }
  return out;
}

}  // namespace lidarmap::slam
