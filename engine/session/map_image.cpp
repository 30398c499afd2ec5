#include "session/map_image.h"

#include <algorithm>

namespace lidarmap::session {

MapImage MapImage::fromGrid(const slam::OccupancyGrid& grid, uint64_t revision) {
  MapImage m;
  m.width = grid.width();
  m.height = grid.height();
  m.resolution = grid.resolution();
  m.origin_x = grid.originX();
  m.origin_y = grid.originY();
  m.revision = revision;
  m.cells = grid.toPercent();
  m.summarize();
  return m;
}

MapImage MapImage::fromOccupancyMap(const io::OccupancyMap& map, uint64_t revision) {
  MapImage m;
  m.width = map.width;
  m.height = map.height;
  m.resolution = map.resolution;
  m.origin_x = map.origin_x;
  m.origin_y = map.origin_y;
  m.revision = revision;
  m.cells = map.data;
  m.summarize();
  return m;
}

void MapImage::summarize() {
  MapImage& m = *this;
  m.known_cells = 0;
  m.occupied_cells = 0;
  m.known = CellBox{m.width, m.height, -1, -1};
  for (int y = 0; y < m.height; ++y) {
    const int8_t* row = m.cells.data() + static_cast<std::size_t>(y) * m.width;
    int first = -1, last = -1;
    for (int x = 0; x < m.width; ++x) {
      const int8_t v = row[x];
      if (v < 0) continue;
      if (first < 0) first = x;
      last = x;
      ++m.known_cells;
      if (v >= kOccupiedPercent) ++m.occupied_cells;
    }
    if (first < 0) continue;
    m.known.min_x = std::min(m.known.min_x, first);
    m.known.max_x = std::max(m.known.max_x, last);
    m.known.min_y = std::min(m.known.min_y, y);
    m.known.max_y = y;
  }
  if (m.known_cells == 0) m.known = CellBox{};
}

io::OccupancyMap toOccupancyMap(const MapImage& image) {
  io::OccupancyMap out;
  out.width = image.width;
  out.height = image.height;
  out.resolution = image.resolution;
  out.origin_x = image.origin_x;
  out.origin_y = image.origin_y;
  out.data = image.cells;
  return out;
}

io::OccupancyMap cropToKnown(const MapImage& image, int margin) {
  io::OccupancyMap out;
  out.resolution = image.resolution;
  if (image.known.empty()) {
    out.width = out.height = 1;
    out.origin_x = image.origin_x;
    out.origin_y = image.origin_y;
    out.data = {io::OccupancyMap::kUnknown};
    return out;
  }
  margin = std::max(0, margin);
  const int x0 = std::max(0, image.known.min_x - margin);
  const int y0 = std::max(0, image.known.min_y - margin);
  const int x1 = std::min(image.width - 1, image.known.max_x + margin);
  const int y1 = std::min(image.height - 1, image.known.max_y + margin);
  out.width = x1 - x0 + 1;
  out.height = y1 - y0 + 1;
  out.origin_x = image.origin_x + x0 * image.resolution;
  out.origin_y = image.origin_y + y0 * image.resolution;
  out.data.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  for (int y = 0; y < out.height; ++y) {
    const auto from =
        image.cells.begin() +
        static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y + y0) * image.width + x0);
    std::copy(
        from, from + out.width,
        out.data.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * out.width));
  }
  return out;
}

}  // namespace lidarmap::session
