#include "sim/world.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "sim/grid_traversal.h"
#include "sim/world_raster.h"

namespace lidarmap::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Slack for registering items in grid cells and for accepting a hit on a cell boundary, m.
constexpr double kCellEps = 1e-7;

// Distance along the unit ray o + t*d to segment s, or +inf. A ray parallel to the segment sees
// nothing (a grazing beam returns no echo).
double raySegment(double ox, double oy, double dx, double dy, const Segment& s) {
  const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
  const double denom = dx * ey - dy * ex;  // d x e
  if (denom == 0.0) return kInf;
  const double wx = s.x0 - ox, wy = s.y0 - oy;
  const double t = (wx * ey - wy * ex) / denom;  // (w x e) / (d x e)
  const double u = (wx * dy - wy * dx) / denom;  // (w x d) / (d x e)
  if (t < 0.0 || u < 0.0 || u > 1.0) return kInf;
  return t;
}

// Distance along the unit ray o + t*d to the first crossing of circle c's boundary; 0 when o is
// inside the circle, +inf on a miss.
double rayCircle(double ox, double oy, double dx, double dy, const Circle& c) {
  const double fx = ox - c.cx, fy = oy - c.cy;
  const double cc = fx * fx + fy * fy - c.r * c.r;
  if (cc <= 0.0) return 0.0;
  const double b = fx * dx + fy * dy;
  if (b >= 0.0) return kInf;  // the centre is behind
  const double disc = b * b - cc;
  if (disc < 0.0) return kInf;
  // t0 * t1 = cc; this form avoids the cancellation of -b - sqrt(disc).
  return cc / (-b + std::sqrt(disc));
}

int cellOf(double v, double v0, double cell, int n) {
  return std::clamp(static_cast<int>(std::floor((v - v0) / cell)), 0, n - 1);
}

// Calls f(i, j) for every cell that segment s touches (conservatively, with kCellEps slack).
template <typename F>
void forSegmentCells(const GridFrame& g, const Segment& s, F&& f) {
  const double ymin = std::min(s.y0, s.y1), ymax = std::max(s.y0, s.y1);
  const int j0 = cellOf(ymin - kCellEps, g.y0, g.cell, g.ny);
  const int j1 = cellOf(ymax + kCellEps, g.y0, g.cell, g.ny);
  const double dy = s.y1 - s.y0;
  for (int j = j0; j <= j1; ++j) {
    double xlo, xhi;
    if (std::abs(dy) < 1e-12) {
      xlo = std::min(s.x0, s.x1);
      xhi = std::max(s.x0, s.x1);
    } else {
      const double ya = std::max(ymin, g.y0 + j * g.cell);
      const double yb = std::min(ymax, g.y0 + (j + 1) * g.cell);
      const double xa = s.x0 + (ya - s.y0) * (s.x1 - s.x0) / dy;
      const double xb = s.x0 + (yb - s.y0) * (s.x1 - s.x0) / dy;
      xlo = std::min(xa, xb);
      xhi = std::max(xa, xb);
    }
    const int i0 = cellOf(xlo - kCellEps, g.x0, g.cell, g.nx);
    const int i1 = cellOf(xhi + kCellEps, g.x0, g.cell, g.nx);
    for (int i = i0; i <= i1; ++i) f(i, j);
  }
}

template <typename F>
void forCircleCells(const GridFrame& g, const Circle& c, F&& f) {
  const int i0 = cellOf(c.cx - c.r - kCellEps, g.x0, g.cell, g.nx);
  const int i1 = cellOf(c.cx + c.r + kCellEps, g.x0, g.cell, g.nx);
  const int j0 = cellOf(c.cy - c.r - kCellEps, g.y0, g.cell, g.ny);
  const int j1 = cellOf(c.cy + c.r + kCellEps, g.y0, g.cell, g.ny);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) f(i, j);
}

void growBounds(Bounds& b, bool& any, double x0, double y0, double x1, double y1) {
  if (!any) {
    b = {x0, y0, x1, y1};
    any = true;
    return;
  }
  b.min_x = std::min(b.min_x, x0);
  b.min_y = std::min(b.min_y, y0);
  b.max_x = std::max(b.max_x, x1);
  b.max_y = std::max(b.max_y, y1);
}

}  // namespace

// Items of cell (i, j) are items[cell_start[c] .. cell_start[c+1]) with c = j * nx + i; an item
// id below segment_count is a segment, the others are circles (id - segment_count).
struct World::Index {
  GridFrame grid;
  std::vector<uint32_t> cell_start;
  std::vector<uint32_t> items;
  uint32_t segment_count = 0;

  static std::shared_ptr<const Index> build(const std::vector<Segment>& segments,
                                            const std::vector<Circle>& circles);
};

World::World() = default;
World::~World() = default;

World::World(const World& o)
    : name_(o.name_),
      segments_(o.segments_),
      circles_(o.circles_),
      raster_(o.raster_ ? std::make_unique<Raster>(*o.raster_) : nullptr),
      index_(std::atomic_load(&o.index_)) {}

World& World::operator=(const World& o) {
  if (this != &o) {
    World copy(o);
    *this = std::move(copy);
  }
  return *this;
}

World::World(World&& o) noexcept = default;
World& World::operator=(World&& o) noexcept = default;

void World::addSegment(const Segment& s) {
  segments_.push_back(s);
  index_.reset();
}

void World::addCircle(const Circle& c) {
  circles_.push_back(c);
  index_.reset();
}

void World::addPolyline(const std::vector<double>& xy, bool closed) {
  if (xy.size() % 2 != 0) {
    throw std::invalid_argument("World::addPolyline: odd number of coordinates");
  }
  const std::size_t n = xy.size() / 2;
  if (n < 2) return;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    addSegment({xy[2 * k], xy[2 * k + 1], xy[2 * k + 2], xy[2 * k + 3]});
  }
  if (closed && n > 2) addSegment({xy[2 * n - 2], xy[2 * n - 1], xy[0], xy[1]});
}

void World::addRectangle(double x, double y, double w, double h) {
  addPolyline({x, y, x + w, y, x + w, y + h, x, y + h}, true);
}

Bounds World::bounds() const {
  Bounds b;
  bool any = false;
  for (const Segment& s : segments_) {
    growBounds(b, any, std::min(s.x0, s.x1), std::min(s.y0, s.y1), std::max(s.x0, s.x1),
               std::max(s.y0, s.y1));
  }
  for (const Circle& c : circles_) {
    growBounds(b, any, c.cx - c.r, c.cy - c.r, c.cx + c.r, c.cy + c.r);
  }
  if (raster_) {
    const Bounds r = raster_->bounds();
    growBounds(b, any, r.min_x, r.min_y, r.max_x, r.max_y);
  }
  return b;
}

std::shared_ptr<const World::Index> World::index() const {
  std::shared_ptr<const Index> idx = std::atomic_load(&index_);
  if (!idx && (!segments_.empty() || !circles_.empty())) {
    // Two threads may both build it; the results are identical and one wins.
    idx = Index::build(segments_, circles_);
    std::atomic_store(&index_, idx);
  }
  return idx;
}

double World::raycast(double ox, double oy, double dx, double dy, double max_range,
                      const std::vector<Circle>& extra) const {
  const double norm = std::hypot(dx, dy);
  if (!(norm > 0.0) || !(max_range >= 0.0) || !std::isfinite(ox) || !std::isfinite(oy)) {
    return kInf;
  }
  dx /= norm;
  dy /= norm;

  double best = kInf;
  if (const std::shared_ptr<const Index> idx = index()) {
    const Index& ix = *idx;
    traverseGrid(ix.grid, ox, oy, dx, dy, max_range, [&](int i, int j, double, double t_exit) {
      const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(ix.grid.nx) +
                            static_cast<std::size_t>(i);
      for (uint32_t k = ix.cell_start[c]; k < ix.cell_start[c + 1]; ++k) {
        const uint32_t id = ix.items[k];
        const double t = id < ix.segment_count
                             ? raySegment(ox, oy, dx, dy, segments_[id])
                             : rayCircle(ox, oy, dx, dy, circles_[id - ix.segment_count]);
        best = std::min(best, t);
      }
      // Every item is registered in each cell it touches, so a hit inside this cell is final.
      return best <= t_exit + kCellEps;
    });
  }
  if (raster_) best = std::min(best, raster_->raycast(ox, oy, dx, dy, std::min(best, max_range)));
  for (const Circle& c : extra) best = std::min(best, rayCircle(ox, oy, dx, dy, c));
  return best <= max_range ? best : kInf;
}

std::shared_ptr<const World::Index> World::Index::build(const std::vector<Segment>& segments,
                                                        const std::vector<Circle>& circles) {
  auto idx = std::make_shared<Index>();
  Bounds b;
  bool any = false;
  for (const Segment& s : segments) {
    growBounds(b, any, std::min(s.x0, s.x1), std::min(s.y0, s.y1), std::max(s.x0, s.x1),
               std::max(s.y0, s.y1));
  }
  for (const Circle& c : circles)
    growBounds(b, any, c.cx - c.r, c.cy - c.r, c.cx + c.r, c.cy + c.r);

  // A margin keeps items off the outer boundary; the cell size aims at a few items a cell.
  const double margin = 0.01;
  const double w = b.max_x - b.min_x + 2 * margin, h = b.max_y - b.min_y + 2 * margin;
  const double n_items = static_cast<double>(segments.size() + circles.size());
  constexpr double kMaxCells = 1 << 20;
  double cell = 0.5 * std::sqrt(w * h / n_items);
  cell = std::max({cell, 0.05, std::sqrt(w * h / kMaxCells)});
  cell = std::min(cell, std::max(w, h));

  GridFrame& g = idx->grid;
  g.x0 = b.min_x - margin;
  g.y0 = b.min_y - margin;
  g.cell = cell;
  g.nx = std::max(1, static_cast<int>(std::ceil(w / cell)));
  g.ny = std::max(1, static_cast<int>(std::ceil(h / cell)));
  const std::size_t n_cells = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
  auto cell_id = [&](int i, int j) {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(g.nx) +
           static_cast<std::size_t>(i);
  };

  // Two passes: count the items per cell, then fill (compressed rows).
  std::vector<uint32_t> count(n_cells + 1, 0);
  for (const Segment& s : segments)
    forSegmentCells(g, s, [&](int i, int j) { ++count[cell_id(i, j)]; });
  for (const Circle& c : circles)
    forCircleCells(g, c, [&](int i, int j) { ++count[cell_id(i, j)]; });
  idx->cell_start.assign(n_cells + 1, 0);
  for (std::size_t c = 0; c < n_cells; ++c) idx->cell_start[c + 1] = idx->cell_start[c] + count[c];
  idx->items.resize(idx->cell_start[n_cells]);
  std::vector<uint32_t> fill(idx->cell_start.begin(), idx->cell_start.end() - 1);
  idx->segment_count = static_cast<uint32_t>(segments.size());
  for (std::size_t k = 0; k < segments.size(); ++k) {
    forSegmentCells(g, segments[k], [&](int i, int j) {
      idx->items[fill[cell_id(i, j)]++] = static_cast<uint32_t>(k);
    });
  }
  for (std::size_t k = 0; k < circles.size(); ++k) {
    forCircleCells(g, circles[k], [&](int i, int j) {
      idx->items[fill[cell_id(i, j)]++] = static_cast<uint32_t>(segments.size() + k);
    });
  }
  return idx;
}

}  // namespace lidarmap::sim
