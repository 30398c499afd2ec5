#include "costmap/inflation_layer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "costmap/layered_costmap.h"

namespace lidarmap::costmap {

namespace {

// Bounds that cover any map (costmap_2d uses +-FLT_MAX for a full reinflation).
constexpr double kEverywhere = 1e30;
// The cell bound BoundedDistance accepts.
constexpr int kMaxCellRadius = 65000;

}  // namespace

Status validate(const InflationOptions& o) {
  if (!(o.inflation_radius >= 0.0 && o.inflation_radius <= 100.0)) {
    return Status::failure("inflation_radius: must be 0..100 m");
  }
  if (!(o.cost_scaling_factor >= 0.0 && std::isfinite(o.cost_scaling_factor))) {
    return Status::failure("cost_scaling_factor: must be a finite number >= 0 (1/m)");
  }
  return Status::success();
}

uint8_t inflationCost(double distance, double inscribed_radius, double cost_scaling_factor) {
  if (distance == 0.0) return kLethalObstacle;
  if (distance <= inscribed_radius) return kInscribedInflatedObstacle;
  const double factor = std::exp(-1.0 * cost_scaling_factor * (distance - inscribed_radius));
  return static_cast<uint8_t>((kInscribedInflatedObstacle - 1) * factor);
}

InflationLayer::InflationLayer(InflationOptions options, std::string name)
    : Layer(std::move(name)), options_(options) {
  setEnabled(options_.enabled);
}

Status InflationLayer::setOptions(const InflationOptions& options) {
  if (Status s = validate(options); !s) return s;
  options_ = options;
  setEnabled(options_.enabled);
  computeCaches();
  need_reinflation_ = true;
  return Status::success();
}

void InflationLayer::matchSize() {
  if (!parent_) return;
  const Costmap2D& m = parent_->costmap();
  costs_.setDefaultValue(kFreeSpace);
  costs_.resizeMap(m.sizeX(), m.sizeY(), m.resolution(), m.originX(), m.originY());
  computeCaches();
  need_reinflation_ = true;
}

void InflationLayer::onFootprintChanged() {
  inscribed_radius_ = parent_ ? parent_->inscribedRadius() : 0.0;
  computeCaches();
  need_reinflation_ = true;
}

void InflationLayer::reset() {
  costs_.resetMap();
  need_reinflation_ = true;
}

void InflationLayer::computeCaches() {
  resolution_ = parent_ ? parent_->costmap().resolution() : costs_.resolution();
  if (!(resolution_ > 0.0)) return;
  // costmap_2d's cell_inflation_radius_ = cellDistance(inflation_radius): ceil(radius /
  // resolution) in doubles, as Costmap2D::cellDistance computes it; a cell is inflated when its
  // distance in cells to the nearest lethal cell is at most that (InflationLayer::enqueue:
  // `distance > cell_inflation_radius_` returns). So 0.55 m at 0.1 m/cell reaches 6 cells
  // (0.60 m), 0.57 m at 0.05 m/cell 12 cells.
  const double cells = std::max(0.0, std::ceil(options_.inflation_radius / resolution_));
  cell_radius_ = static_cast<int>(std::min(cells, double{kMaxCellRadius}));
  max_d2_ = static_cast<int64_t>(cell_radius_) * cell_radius_;
  cost_by_d2_.resize(static_cast<std::size_t>(max_d2_ + 1));
  for (int64_t d2 = 0; d2 <= max_d2_; ++d2) {
    // costmap_2d: distance in cells times the resolution.
    const double d = std::sqrt(static_cast<double>(d2)) * resolution_;
    cost_by_d2_[static_cast<std::size_t>(d2)] =
        inflationCost(d, inscribed_radius_, options_.cost_scaling_factor);
  }
}

void InflationLayer::updateBounds(double, double, double, double* min_x, double* min_y,
                                  double* max_x, double* max_y) {
  if (parent_ && parent_->isRolling()) {
    costs_.updateOrigin(parent_->costmap().originX(), parent_->costmap().originY());
  }
  if (need_reinflation_) {
    last_min_x_ = *min_x;
    last_min_y_ = *min_y;
    last_max_x_ = *max_x;
    last_max_y_ = *max_y;
    *min_x = *min_y = -kEverywhere;
    *max_x = *max_y = kEverywhere;
    need_reinflation_ = false;
    return;
  }
  // The cells the inflation reaches (ceil(radius / resolution) cells, >= inflation_radius), so
  // that the costs around a removed obstacle are all cleared.
  const double r = std::max(options_.inflation_radius, cell_radius_ * resolution_);
  const double px0 = last_min_x_, py0 = last_min_y_, px1 = last_max_x_, py1 = last_max_y_;
  last_min_x_ = *min_x;
  last_min_y_ = *min_y;
  last_max_x_ = *max_x;
  last_max_y_ = *max_y;
  *min_x = std::min(px0, *min_x) - r;
  *min_y = std::min(py0, *min_y) - r;
  *max_x = std::max(px1, *max_x) + r;
  *max_y = std::max(py1, *max_y) + r;
}

void InflationLayer::updateCosts(Costmap2D& master, int min_i, int min_j, int max_i, int max_j) {
  if (!costs_.sameGeometry(master)) {
    costs_.resizeMap(master.sizeX(), master.sizeY(), master.resolution(), master.originX(),
                     master.originY());
  }
  if (master.resolution() != resolution_) computeCaches();
  min_i = std::max(0, min_i);
  min_j = std::max(0, min_j);
  max_i = std::min(master.sizeX(), max_i);
  max_j = std::min(master.sizeY(), max_j);
  if (max_i <= min_i || max_j <= min_j) return;

  // The region whose lethal cells can reach the window.
  const int R = cell_radius_;
  const int ex0 = std::max(0, min_i - R), ey0 = std::max(0, min_j - R);
  const int exn = std::min(master.sizeX(), max_i + R), eyn = std::min(master.sizeY(), max_j + R);
  std::array<bool, 256> is_source{};
  is_source[kLethalObstacle] = true;
  is_source[kNoInformation] = options_.inflate_around_unknown;

  const bool inflate_unknown = options_.inflate_unknown;
  uint8_t* m = master.data();
  uint8_t* own = costs_.data();
  const std::size_t stride = static_cast<std::size_t>(master.sizeX());
  distance_.compute(
      m + master.index(ex0, ey0), stride, exn - ex0, eyn - ey0, is_source, R, min_i - ex0,
      min_j - ey0, max_i - ex0, max_j - ey0, [&](int y_rel, const int32_t* d2) {
        const std::size_t row = static_cast<std::size_t>(ey0 + y_rel) * stride;
        uint8_t* mrow = m + row + min_i;
        uint8_t* orow = own + row + min_i;
        const int n = max_i - min_i;
        for (int x = 0; x < n; ++x) {
          const uint8_t cost = costAtSquaredCells(d2[x]);
          orow[x] = cost;
          const uint8_t old = mrow[x];
          if (old == kNoInformation) {
            if (inflate_unknown ? cost > kFreeSpace : cost >= kInscribedInflatedObstacle) {
              mrow[x] = cost;
            }
          } else if (cost > old) {
            mrow[x] = cost;
          }
        }
      });
}

}  // namespace lidarmap::costmap
