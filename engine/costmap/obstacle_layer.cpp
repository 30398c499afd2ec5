#include "costmap/obstacle_layer.h"

#include <algorithm>
#include <cmath>

#include "costmap/layered_costmap.h"
#include "costmap/raytrace.h"

namespace lidarmap::costmap {

Status validate(const ObstacleLayerOptions& o) {
  auto bad = [](const char* key, const std::string& why) {
    return Status::failure(std::string(key) + ": " + why);
  };
  if (!(o.obstacle_range >= 0.0 && o.obstacle_range <= 1000.0)) {
    return bad("obstacle_range", "must be 0..1000 m");
  }
  if (!(o.obstacle_min_range >= 0.0 && o.obstacle_min_range <= o.obstacle_range)) {
    return bad("obstacle_min_range", "must be 0..obstacle_range m");
  }
  if (!(o.raytrace_range >= 0.0 && o.raytrace_range <= 1000.0)) {
    return bad("raytrace_range", "must be 0..1000 m");
  }
  if (!(o.raytrace_min_range >= 0.0 && o.raytrace_min_range <= o.raytrace_range)) {
    return bad("raytrace_min_range", "must be 0..raytrace_range m");
  }
  return Status::success();
}

ObstacleLayer::ObstacleLayer(ObstacleLayerOptions options, std::string name)
    : Layer(std::move(name)), options_(options) {
  setEnabled(options_.enabled);
}

uint8_t ObstacleLayer::defaultValue() const {
  const bool track = options_.track_unknown_space.value_or(parent_ && parent_->isTrackingUnknown());
  return track ? kNoInformation : kFreeSpace;
}

void ObstacleLayer::matchSize() {
  if (!parent_) return;
  const Costmap2D& m = parent_->costmap();
  Costmap2D old = std::move(grid_);
  grid_ = Costmap2D();
  grid_.setDefaultValue(defaultValue());
  grid_.resizeMap(m.sizeX(), m.sizeY(), m.resolution(), m.originX(), m.originY());
  if (old.sizeX() == 0 || std::abs(old.resolution() - m.resolution()) > 1e-9 * m.resolution()) {
    return;
  }
  // Old cell (x, y) is new cell (x + dx, y + dy) when the origins differ by whole cells.
  const double fx = (old.originX() - m.originX()) / m.resolution();
  const double fy = (old.originY() - m.originY()) / m.resolution();
  const double rx = std::round(fx), ry = std::round(fy);
  if (std::abs(fx - rx) > 1e-3 || std::abs(fy - ry) > 1e-3) return;
  const int dx = static_cast<int>(rx), dy = static_cast<int>(ry);
  for (int y = std::max(0, -dy); y < std::min(old.sizeY(), grid_.sizeY() - dy); ++y) {
    for (int x = std::max(0, -dx); x < std::min(old.sizeX(), grid_.sizeX() - dx); ++x) {
      grid_.setCost(x + dx, y + dy, old.getCost(x, y));
    }
  }
}

void ObstacleLayer::reset() {
  grid_.resetMap();
  pending_.clear();
}

void ObstacleLayer::addScan(const LaserScan& scan, const Pose2D& sensor_pose) {
  if (pending_.size() >= kMaxPendingScans) {
    pending_.erase(pending_.begin());
    ++stats_.dropped_scans;
  }
  pending_.push_back({scan, sensor_pose});
}

void ObstacleLayer::updateBounds(double robot_x, double robot_y, double robot_yaw, double* min_x,
                                 double* min_y, double* max_x, double* max_y) {
  if (parent_) {
    const Costmap2D& m = parent_->costmap();
    if (parent_->isRolling()) grid_.updateOrigin(m.originX(), m.originY());
    if (!grid_.sameGeometry(m)) matchSize();
  }
  for (const Observation& obs : pending_) takeScan(obs, min_x, min_y, max_x, max_y);
  pending_.clear();

  transformed_footprint_.clear();
  if (options_.footprint_clearing_enabled && parent_) {
    transformed_footprint_ = parent_->footprint().transformed({robot_x, robot_y, robot_yaw});
    for (const Point2D& p : transformed_footprint_) touch(p.x, p.y, min_x, min_y, max_x, max_y);
  }
}

void ObstacleLayer::takeScan(const Observation& obs, double* min_x, double* min_y, double* max_x,
                             double* max_y) {
  ++stats_.scans;
  const LaserScan& scan = obs.scan;
  const double ox = obs.pose.x, oy = obs.pose.y;
  uint8_t* cells = grid_.data();
  const int size_x = grid_.sizeX();
  const double map_x0 = grid_.originX(), map_y0 = grid_.originY();
  const double map_x1 = map_x0 + grid_.sizeInMetersX(), map_y1 = map_y0 + grid_.sizeInMetersY();
  // A hair inside the far edges, so that a point on them maps into the last cell.
  const double inset = 1e-6 * grid_.resolution();

  // Beam directions in the costmap frame, once per scan.
  dirs_.resize(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double a = obs.pose.theta + static_cast<double>(scan.angle(i));
    dirs_[i] = {std::cos(a), std::sin(a)};
  }

  int sx = 0, sy = 0;
  const bool sensor_inside = grid_.worldToMap(ox, oy, sx, sy);
  if (!sensor_inside) ++stats_.sensor_outside;

  if (options_.clearing && sensor_inside) {
    touch(ox, oy, min_x, min_y, max_x, max_y);
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const float r = scan.ranges[i];
      const bool hit = scan.valid(i);
      const bool no_return = r == 0.0f || std::isinf(r);
      if (!hit && !(no_return && options_.inf_is_valid)) continue;
      double len = hit ? static_cast<double>(r) : options_.raytrace_range;
      bool end_is_obstacle = hit;
      if (len > options_.raytrace_range) {
        len = options_.raytrace_range;
        end_is_obstacle = false;
      }
      if (len <= options_.raytrace_min_range) continue;
      const double dx = dirs_[i].x, dy = dirs_[i].y;
      // Cut the ray at the map's edge (the sensor is inside, so t_exit > 0).
      double t = len;
      if (dx > 0.0) t = std::min(t, (map_x1 - inset - ox) / dx);
      if (dx < 0.0) t = std::min(t, (map_x0 - ox) / dx);
      if (dy > 0.0) t = std::min(t, (map_y1 - inset - oy) / dy);
      if (dy < 0.0) t = std::min(t, (map_y0 - oy) / dy);
      if (t < len) end_is_obstacle = false;
      const double ex = ox + dx * t, ey = oy + dy * t;
      double bx = ox, by = oy;
      if (options_.raytrace_min_range > 0.0) {
        if (options_.raytrace_min_range >= t) continue;
        bx = ox + dx * options_.raytrace_min_range;
        by = oy + dy * options_.raytrace_min_range;
      }
      // In cells, divided as worldToMap divides, so that the end cell is the marked one.
      const double res = grid_.resolution();
      const int size_y = grid_.sizeY();
      const double gx1 = (ex - map_x0) / res, gy1 = (ey - map_y0) / res;
      const int ecx = static_cast<int>(std::floor(gx1)), ecy = static_cast<int>(std::floor(gy1));
      traverseSegment((bx - map_x0) / res, (by - map_y0) / res, gx1, gy1, [&](int x, int y) {
        if (end_is_obstacle && x == ecx && y == ecy) return false;
        if (x < 0 || y < 0 || x >= size_x || y >= size_y) return false;
        cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(size_x) +
              static_cast<std::size_t>(x)] = kFreeSpace;
        return true;
      });
      touch(ex, ey, min_x, min_y, max_x, max_y);
      ++stats_.cleared_beams;
    }
  }

  const double max_r2 = options_.obstacle_range * options_.obstacle_range;
  const double min_r2 = options_.obstacle_min_range * options_.obstacle_min_range;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!scan.valid(i)) {
      const float r = scan.ranges[i];
      if (!(r == 0.0f || std::isinf(r))) ++stats_.ignored_beams;
      continue;
    }
    if (!options_.marking) continue;
    const double r = scan.ranges[i];
    const double r2 = r * r;
    if (r2 >= max_r2 || r2 < min_r2) continue;
    const double px = ox + r * dirs_[i].x, py = oy + r * dirs_[i].y;
    int mx = 0, my = 0;
    if (!grid_.worldToMap(px, py, mx, my)) continue;
    grid_.setCost(mx, my, kLethalObstacle);
    touch(px, py, min_x, min_y, max_x, max_y);
    ++stats_.marked_points;
  }
}

void ObstacleLayer::updateCosts(Costmap2D& master, int min_i, int min_j, int max_i, int max_j) {
  if (!grid_.sameGeometry(master)) return;  // matchSize runs in updateBounds
  if (options_.footprint_clearing_enabled && !transformed_footprint_.empty()) {
    grid_.setConvexPolygonCost(transformed_footprint_, kFreeSpace);
  }
  combine(options_.combination_method, master, grid_, min_i, min_j, max_i, max_j);
}

}  // namespace lidarmap::costmap
