#include "edit/apply_edits.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace lidarmap::edit {

namespace {

using io::OccupancyMap;

// The cell holding (x, y), or nullopt.
std::optional<io::CellIndex> cellAt(const OccupancyMap& m, double x, double y) {
  return m.worldToCell(x, y);
}

// The cells a segment passes through, 4-connected (a diagonal step also marks the cell beside
// it), sampled at an eighth of a cell; cells outside the map are left out.
void segmentCells(const OccupancyMap& m, const MapPoint& a, const MapPoint& b,
                  std::vector<std::size_t>& out) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (m.resolution / 8.0))));
  // Unbounded cell coordinates, so that a line through the map's edge is traced right.
  auto cellOf = [&m](double x, double y) {
    return std::pair<long, long>{static_cast<long>(std::floor((x - m.origin_x) / m.resolution)),
                                 static_cast<long>(std::floor((y - m.origin_y) / m.resolution))};
  };
  auto mark = [&m, &out](long cx, long cy) {
    if (cx >= 0 && cy >= 0 && cx < m.width && cy < m.height)
      out.push_back(m.index(static_cast<int>(cx), static_cast<int>(cy)));
  };
  auto prev = cellOf(a.x, a.y);
  mark(prev.first, prev.second);
  for (int k = 1; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    const auto c = cellOf(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
    if (c == prev) continue;
    if (c.first != prev.first && c.second != prev.second) mark(c.first, prev.second);
    mark(c.first, c.second);
    prev = c;
  }
}

void lineCells(const OccupancyMap& m, const std::vector<MapPoint>& pts, bool closed,
               std::vector<std::size_t>& out) {
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) segmentCells(m, pts[k], pts[k + 1], out);
  if (closed && pts.size() > 2) segmentCells(m, pts.back(), pts.front(), out);
}

// Occupancy class for the flood fill.
int cellClass(int8_t v) {
  if (v < 0) return -1;
  if (v <= 24) return 0;
  if (v >= 65) return 100;
  return v;
}

void transformPoints(const Pose2D& t, std::vector<MapPoint>& pts) {
  for (MapPoint& p : pts) t.transformPoint(p.x, p.y, p.x, p.y);
}

// The map (and its edited flags) turned by `angle` about the frame origin.
void rotateMap(EditedMap& e, double angle) {
  const OccupancyMap& src = e.map;
  const double c = std::cos(angle), s = std::sin(angle);
  // The new grid covers the known cells (and edited ones) turned, with a margin of unknown
  // cells, so that turning a map padded with unknown space does not grow it each time.
  int kx0 = src.width, ky0 = src.height, kx1 = -1, ky1 = -1;
  for (int y = 0; y < src.height; ++y) {
    for (int x = 0; x < src.width; ++x) {
      const std::size_t k = src.index(x, y);
      if (src.data[k] < 0 && !e.edited[k]) continue;
      kx0 = std::min(kx0, x), kx1 = std::max(kx1, x);
      ky0 = std::min(ky0, y), ky1 = std::max(ky1, y);
    }
  }
  if (kx1 < 0) kx0 = ky0 = 0, kx1 = src.width - 1, ky1 = src.height - 1;  // nothing known
  constexpr int kMargin = 5;
  kx0 = std::max(0, kx0 - kMargin), ky0 = std::max(0, ky0 - kMargin);
  kx1 = std::min(src.width - 1, kx1 + kMargin), ky1 = std::min(src.height - 1, ky1 + kMargin);
  const double bx0 = src.origin_x + kx0 * src.resolution, by0 = src.origin_y + ky0 * src.resolution;
  const double bx1 = src.origin_x + (kx1 + 1) * src.resolution;
  const double by1 = src.origin_y + (ky1 + 1) * src.resolution;
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  for (const auto& [x, y] : {std::pair{bx0, by0}, {bx1, by0}, {bx0, by1}, {bx1, by1}}) {
    const double rx = c * x - s * y, ry = s * x + c * y;
    min_x = std::min(min_x, rx), max_x = std::max(max_x, rx);
    min_y = std::min(min_y, ry), max_y = std::max(max_y, ry);
  }
  OccupancyMap dst;
  dst.resolution = src.resolution;
  dst.origin_x = min_x;
  dst.origin_y = min_y;
  dst.width = std::max(1, static_cast<int>(std::ceil((max_x - min_x) / src.resolution - 1e-9)));
  dst.height = std::max(1, static_cast<int>(std::ceil((max_y - min_y) / src.resolution - 1e-9)));
  dst.data.assign(static_cast<std::size_t>(dst.width) * dst.height, OccupancyMap::kUnknown);
  std::vector<uint8_t> edited(dst.data.size(), 0);
  const double q = src.resolution / 4.0;
  const double offsets[5][2] = {{0, 0}, {q, q}, {-q, q}, {q, -q}, {-q, -q}};
  for (int j = 0; j < dst.height; ++j) {
    for (int i = 0; i < dst.width; ++i) {
      double x = 0, y = 0;
      dst.cellToWorld(i, j, x, y);
      int8_t value = OccupancyMap::kUnknown;
      uint8_t flag = 0;
      for (int k = 0; k < 5; ++k) {
        const double px = x + offsets[k][0], py = y + offsets[k][1];
        // Back into the source frame: the inverse rotation.
        const auto cell = cellAt(src, c * px + s * py, -s * px + c * py);
        if (!cell) continue;
        const std::size_t idx = src.index(cell->x, cell->y);
        const int8_t v = src.data[idx];
        if (k == 0) {
          value = v;
          flag = e.edited[idx];
        } else if (v >= 65 && v > value) {
          value = v;
          flag = std::max(flag, e.edited[idx]);
        }
      }
      const std::size_t out = dst.index(i, j);
      dst.data[out] = value;
      edited[out] = flag;
    }
  }
  e.map = std::move(dst);
  e.edited = std::move(edited);
}

void crop(EditedMap& e, const MapPoint& a, const MapPoint& b, bool* empty) {
  const OccupancyMap& src = e.map;
  const double x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x);
  const double y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
  // Cells whose centres lie in [x0, x1] x [y0, y1].
  const int i0 = std::max(0, static_cast<int>(std::ceil((x0 - src.origin_x) / src.resolution - 0.5)));
  const int j0 = std::max(0, static_cast<int>(std::ceil((y0 - src.origin_y) / src.resolution - 0.5)));
  const int i1 = std::min(src.width - 1,
                          static_cast<int>(std::floor((x1 - src.origin_x) / src.resolution - 0.5)));
  const int j1 = std::min(src.height - 1,
                          static_cast<int>(std::floor((y1 - src.origin_y) / src.resolution - 0.5)));
  *empty = i1 < i0 || j1 < j0;
  if (*empty) return;
  OccupancyMap dst;
  dst.resolution = src.resolution;
  dst.width = i1 - i0 + 1;
  dst.height = j1 - j0 + 1;
  dst.origin_x = src.origin_x + i0 * src.resolution;
  dst.origin_y = src.origin_y + j0 * src.resolution;
  dst.data.resize(static_cast<std::size_t>(dst.width) * dst.height);
  std::vector<uint8_t> edited(dst.data.size());
  for (int j = 0; j < dst.height; ++j) {
    for (int i = 0; i < dst.width; ++i) {
      dst.data[dst.index(i, j)] = src.at(i0 + i, j0 + j);
      edited[dst.index(i, j)] = e.edited[src.index(i0 + i, j0 + j)];
    }
  }
  e.map = std::move(dst);
  e.edited = std::move(edited);
}

std::size_t floodFill(EditedMap& e, const MapPoint& seed, int8_t value) {
  OccupancyMap& m = e.map;
  const auto start = m.worldToCell(seed.x, seed.y);
  if (!start) return 0;
  const int cls = cellClass(m.at(start->x, start->y));
  std::vector<uint8_t> seen(m.data.size(), 0);
  std::deque<io::CellIndex> queue{*start};
  seen[m.index(start->x, start->y)] = 1;
  std::size_t n = 0;
  while (!queue.empty()) {
    const io::CellIndex c = queue.front();
    queue.pop_front();
    const std::size_t idx = m.index(c.x, c.y);
    m.data[idx] = value;
    e.edited[idx] = 1;
    ++n;
    const io::CellIndex next[4] = {{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}};
    for (const io::CellIndex& d : next) {
      if (!m.contains(d.x, d.y)) continue;
      const std::size_t k = m.index(d.x, d.y);
      if (seen[k] || cellClass(m.data[k]) != cls) continue;
      seen[k] = 1;
      queue.push_back(d);
    }
  }
  return n;
}

}  // namespace

std::vector<std::size_t> polygonCells(const OccupancyMap& m, const std::vector<MapPoint>& poly) {
  std::vector<std::size_t> out;
  if (poly.size() < 3 || m.width <= 0 || m.height <= 0) return out;
  double min_y = poly[0].y, max_y = poly[0].y;
  for (const MapPoint& p : poly) min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  const int j0 = std::max(0, static_cast<int>(std::floor((min_y - m.origin_y) / m.resolution)));
  const int j1 =
      std::min(m.height - 1, static_cast<int>(std::floor((max_y - m.origin_y) / m.resolution)));
  std::vector<double> xs;
  for (int j = j0; j <= j1; ++j) {
    const double y = m.origin_y + (j + 0.5) * m.resolution;
    // Even-odd rule on the row through the cell centres.
    xs.clear();
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const MapPoint& a = poly[k];
      const MapPoint& b = poly[(k + 1) % poly.size()];
      if ((a.y <= y) != (b.y <= y)) xs.push_back(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int i0 = std::max(0, static_cast<int>(std::ceil((xs[k] - m.origin_x) / m.resolution - 0.5)));
      const int i1 = std::min(
          m.width - 1, static_cast<int>(std::floor((xs[k + 1] - m.origin_x) / m.resolution - 0.5)));
      for (int i = i0; i <= i1; ++i) out.push_back(m.index(i, j));
    }
  }
  lineCells(m, poly, true, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Result<EditedMap> applyEdits(const OccupancyMap& raw, const MapEdits& edits) {
  using R = Result<EditedMap>;
  if (raw.width <= 0 || raw.height <= 0 || !(raw.resolution > 0.0) ||
      raw.data.size() != static_cast<std::size_t>(raw.width) * raw.height) {
    return R::failure("map edits: the map is empty or its size does not match its data");
  }
  if (std::abs(raw.origin_yaw) > 1e-9)
    return R::failure("map edits: maps with a rotated origin are not supported");
  EditedMap e;
  e.map = raw;
  e.edited.assign(raw.data.size(), 0);
  e.speed_type = edits.speedLimitType();
  const auto& list = edits.edits();
  std::vector<std::size_t> cells;
  for (std::size_t n = 0; n < list.size(); ++n) {
    const MapEdit& ed = list[n];
    bool off_map = false;
    switch (ed.kind) {
      case EditKind::kPaintPolygon:
      case EditKind::kPaintLine: {
        cells.clear();
        if (ed.kind == EditKind::kPaintPolygon) {
          cells = polygonCells(e.map, ed.points);
        } else {
          lineCells(e.map, ed.points, false, cells);
        }
        off_map = cells.empty();
        for (std::size_t k : cells) {
          e.map.data[k] = ed.value;
          e.edited[k] = 1;
        }
        break;
      }
      case EditKind::kFill:
        off_map = floodFill(e, ed.points[0], ed.value) == 0;
        break;
      case EditKind::kCrop:
        crop(e, ed.points[0], ed.points[1], &off_map);
        break;
      case EditKind::kRotate: {
        const Pose2D t{0.0, 0.0, ed.angle};
        rotateMap(e, ed.angle);
        for (Zone& z : e.zones) transformPoints(t, z.polygon);
        e.frame = t.compose(e.frame);
        break;
      }
      case EditKind::kSetOrigin: {
        const Pose2D t{-ed.points[0].x, -ed.points[0].y, 0.0};
        e.map.origin_x += t.x;
        e.map.origin_y += t.y;
        for (Zone& z : e.zones) transformPoints(t, z.polygon);
        e.frame = t.compose(e.frame);
        break;
      }
      case EditKind::kKeepoutZone:
      case EditKind::kSpeedZone:
        off_map = polygonCells(e.map, ed.points).empty();
        e.zones.push_back(Zone{ed.kind, ed.points, ed.speed});
        break;
    }
    if (off_map) {
      e.warnings.push_back("edit " + std::to_string(n + 1) + " (" + editKindName(ed.kind) +
                           ") is outside the map");
    }
  }
  e.edited_cells = static_cast<std::size_t>(std::count(e.edited.begin(), e.edited.end(), 1));
  return R(std::move(e));
}

io::OccupancyMap withKeepoutOccupied(const EditedMap& edited) {
  io::OccupancyMap m = edited.map;
  for (const Zone& z : edited.zones) {
    if (z.kind != EditKind::kKeepoutZone) continue;
    for (std::size_t k : polygonCells(m, z.polygon)) m.data[k] = io::OccupancyMap::kOccupied;
  }
  return m;
}

}  // namespace lidarmap::edit
