#include "detect/leg_recall.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "detect/min_detectable_size.h"
#include "sim/simulated_scanner.h"

namespace lidarmap::detect {
namespace {

constexpr double kRoomSize = 30.0;      // m
constexpr double kBearingSpan = 120.0;  // deg, legs spread over ±60°

}  // namespace

LegRecallResult measureLegRecall(const LegRecallOptions& options) {
  if (options.ranges.empty()) throw std::invalid_argument("ranges must not be empty");
  for (double r : options.ranges) {
    if (!(r > 2.0 * options.leg_radius) || r > options.noise.range_max) {
      throw std::invalid_argument("every range must lie in (2 leg radii, range_max]");
    }
  }
  const ObjectDetector detector(options.detector);
  const std::size_t n_legs = options.ranges.size();

  sim::World world;
  world.addRectangle(-0.5 * kRoomSize, -0.5 * kRoomSize, kRoomSize, kRoomSize);
  std::vector<sim::Circle> legs;
  for (std::size_t k = 0; k < n_legs; ++k) {
    const double bearing =
        n_legs == 1 ? 0.0
                    : degToRad(-0.5 * kBearingSpan + kBearingSpan * static_cast<double>(k) /
                                                         static_cast<double>(n_legs - 1));
    const double r = options.ranges[k];
    legs.push_back({r * std::cos(bearing), r * std::sin(bearing), options.leg_radius});
    world.addCircle(legs.back());
  }
  world.raycast(0.0, 0.0, 1.0, 0.0, 1.0);  // builds the index once; the scanners share it

  // The full 270° field of view at the requested step.
  sim::BeamGeometry geometry;
  const double step = std::abs(options.angle_increment);
  geometry.angle_increment = step;
  geometry.count = static_cast<int>(std::floor(1.5 * M_PI / step + 1e-6)) + 1;
  geometry.angle_min = -0.75 * M_PI;
  geometry.scan_period = options.scan_period;

  LegRecallResult result;
  std::vector<double> error_sum(n_legs, 0.0);
  result.rows.resize(n_legs);
  int spurious = 0;
  for (uint64_t seed : options.seeds) {
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 7);
    std::uniform_real_distribution<double> phase(-step, step);
    sim::SimOptions sim_options;
    sim_options.noise = options.noise;
    sim_options.seed = seed;
    for (int k = 0; k < options.scans_per_seed; ++k) {
      const Pose2D pose{0.0, 0.0, phase(rng)};
      sim::SimulatedScanner scanner(world, sim::RobotPath::stationary(pose), sim_options);
      const sim::SimulatedScan s = scanner.scan(static_cast<uint64_t>(k), geometry);
      const std::vector<DetectedObject> objects = detector.detect(s.scan);
      std::vector<Eigen::Vector2d> centres;
      for (const DetectedObject& o : objects) {
        double x = 0.0, y = 0.0;
        s.truth.transformPoint(o.centre.x(), o.centre.y(), x, y);
        centres.emplace_back(x, y);
      }
      for (std::size_t l = 0; l < n_legs; ++l) {
        const Eigen::Vector2d truth(legs[l].cx, legs[l].cy);
        double best = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector2d& c : centres) best = std::min(best, (c - truth).norm());
        LegRecallRow& row = result.rows[l];
        ++row.pairs;
        if (best <= options.match_distance) {
          ++row.found;
          error_sum[l] += best;
          row.max_error = std::max(row.max_error, best);
        }
      }
      for (std::size_t i = 0; i < objects.size(); ++i) {
        if (objects[i].shape != ObjectShape::kRound) continue;
        bool near_leg = false;
        for (const sim::Circle& leg : legs) {
          near_leg |=
              (centres[i] - Eigen::Vector2d(leg.cx, leg.cy)).norm() <= options.match_distance;
        }
        spurious += near_leg ? 0 : 1;
      }
      ++result.scans;
    }
  }

  for (std::size_t l = 0; l < n_legs; ++l) {
    LegRecallRow& row = result.rows[l];
    row.range = options.ranges[l];
    row.min_detectable = minDetectableSizeAtRange(row.range, step);
    const double width = 2.0 * std::asin(options.leg_radius / row.range);
    row.expected_hit_fraction = std::min(1.0, width / step);
    row.recall = row.pairs > 0 ? static_cast<double>(row.found) / row.pairs : 0.0;
    row.mean_error = row.found > 0 ? error_sum[l] / row.found : 0.0;
  }
  result.spurious_round_per_scan =
      result.scans > 0 ? static_cast<double>(spurious) / result.scans : 0.0;
  return result;
}

}  // namespace lidarmap::detect
