#include "sim/simulated_scanner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "sim/clearance_grid.h"

namespace lidarmap::sim {
namespace {

// Independent random streams, so that e.g. the odometry noise does not depend on the beam count.
enum Stream : uint64_t {
  kSystematicStream = 1,
  kRangeStream = 2,
  kOdometryStream = 3,
  kPeopleStream = 4,
};

// The SplitMix64 finaliser (Steele, Lea & Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014): a bijective 64-bit hash with good avalanche.
uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// The seed of the generator for scan `index` of one stream.
uint64_t streamSeed(uint64_t seed, Stream stream, uint64_t index) {
  return mix64(mix64(mix64(seed) ^ static_cast<uint64_t>(stream)) + index);
}

// A plausible LMS100 RSSI (8-bit scale) for a return at range r: strong up close, fading with
// distance. The real value also depends on the surface and the incidence angle, which the
// world does not model.
double rssiAt(double r) { return 40.0 + 200.0 * std::exp(-r / 8.0); }

constexpr double kLegRadius = 0.06;    // m
constexpr double kLegSpacing = 0.20;   // m, between the leg centres, across the walk
constexpr double kLegSwing = 0.15;     // m, amplitude of a leg's swing along the walk
constexpr double kStrideLength = 1.4;  // m walked in one full gait cycle (two steps)

// Where a person walking back and forth between A and B is at time t: centre (m), unit walking
// direction, and the distance walked in the current round trip (m).
struct WalkState {
  double x, y, ux, uy, walked;
};

// The same after `walked` m of the round trip (0 <= walked < 2 * |AB|).
WalkState walkedTo(double ax, double ay, double bx, double by, double walked) {
  const double ex = bx - ax, ey = by - ay;
  const double len = std::hypot(ex, ey);
  const bool outward = walked <= len;
  const double s = outward ? walked : 2.0 * len - walked;
  const double sign = outward ? 1.0 : -1.0;
  return {ax + ex * (s / len), ay + ey * (s / len), sign * ex / len, sign * ey / len, walked};
}

WalkState walkAt(double ax, double ay, double bx, double by, double speed, double phase, double t) {
  const double len = std::hypot(bx - ax, by - ay);
  const double period = 2.0 * len / speed;  // there and back
  const double walked = std::fmod(std::fmod(t + phase, period) + period, period) * speed;
  return walkedTo(ax, ay, bx, by, walked);
}

// The two legs of a person in state s: side by side across the walk, swinging in opposition
// along it. The swing follows the distance walked, so the legs' places along a walk do not
// depend on the speed.
void legsOf(const WalkState& s, Circle legs[2]) {
  const double swing = kLegSwing * std::sin(2.0 * M_PI * s.walked / kStrideLength);
  const double half = kLegSpacing / 2.0;
  legs[0] = {s.x - s.uy * half + s.ux * swing, s.y + s.ux * half + s.uy * swing, kLegRadius};
  legs[1] = {s.x + s.uy * half - s.ux * swing, s.y - s.ux * half - s.uy * swing, kLegRadius};
}

// Distance from point p to segment ab, m.
double pointSegment(double px, double py, double ax, double ay, double bx, double by) {
  const double ex = bx - ax, ey = by - ay, l2 = ex * ex + ey * ey;
  const double u = l2 > 0.0 ? std::clamp(((px - ax) * ex + (py - ay) * ey) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(ax + u * ex - px, ay + u * ey - py);
}

}  // namespace

SimulatedScanner::SimulatedScanner(World world, RobotPath path, SimOptions options)
    : world_(std::move(world)), path_(std::move(path)), options_(options) {
  const NoiseModel& n = options_.noise;
  if (n.fixed_systematic) {
    systematic_ = n.systematic;
  } else if (n.systematic_limit > 0.0) {
    std::mt19937_64 rng(streamSeed(options_.seed, kSystematicStream, 0));
    systematic_ =
        std::uniform_real_distribution<double>(-n.systematic_limit, n.systematic_limit)(rng);
  }
  placeWalkers();
}

// Each person is placed where the robot can see them from some point of its path: a start point
// 1-5 m from the robot in free space and in line of sight, and a straight walk of 1-5 m that
// stays clear of obstacles. The first tries also want the walk kPathClear away from the whole
// robot path, so that people walk beside the robot rather than into it; where the path leaves
// no such room (a corridor driven on its centre line), later tries let the walk cross the path:
// people do not avoid the robot then, and a leg close to the laser reads as no return. People
// are placed independently of each other and may overlap; a person for whom no place is found
// is left out.
//
// The clearance is checked with 12 beams around points of the walk, which can miss a table leg
// (40 mm, 0.2 m between the beams at 0.4 m) or a thin piece of furniture: in the office people
// walked through table legs. So the legs, followed over a round trip of the walk, must also
// keep clear of every segment and circle, measured exactly. And in a map world the beams pass
// through unknown pixels and the space outside the map, where a walk could lead (in the Nav2
// warehouse, off the map's open south edge), so there the walk also keeps kKnownClear on a
// ClearanceGrid, which counts those as obstacles. Where no leg touched anything the people are
// as before: the same recordings for the lab, corridor and room with 1, 3 and 6 people and
// seeds 1-3, and for the Nav2 maps and the TurtleBot3 world with 3 and 6 people on their
// six-minute runs; in the lab with 10 people, seed 3, one walked through a table leg, and now
// walks elsewhere.
void SimulatedScanner::placeWalkers() {
  if (options_.people <= 0) return;
  std::mt19937_64 rng(streamSeed(options_.seed, kPeopleStream, 0));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kClear = 0.4;      // m, from a person's walk line to any obstacle
  constexpr double kPathClear = 0.8;  // m, from the walk line to the robot path, when wanted
  constexpr int kTries = 400, kTriesAwayFromPath = 250;
  constexpr double kLegGap = 0.01;  // m, between a leg and an obstacle
  // m, from the walk line to unknown map space, on the ClearanceGrid's bound: more than the
  // legs' reach (0.24 m) and at least 0.1 m less than kClear, the most the bound of a 5 cm cell
  // falls short of the distance, so that only walks into unknown space are turned down.
  constexpr double kKnownClear = 0.26;

  auto clearAt = [&](double x, double y, double radius) {
    for (int k = 0; k < 12; ++k) {
      const double a = k * M_PI / 6.0;
      if (world_.raycast(x, y, std::cos(a), std::sin(a), radius) != kInf) return false;
    }
    return true;
  };

  const double duration = path_.duration();
  std::vector<Pose2D> path_samples;  // 0.1 m apart at 0.4 m/s
  for (double t = 0.0; t <= duration; t += 0.25) path_samples.push_back(path_.poseAt(t));
  path_samples.push_back(path_.poseAt(duration));
  auto awayFromPath = [&](double x0, double y0, double x1, double y1) {
    const double ex = x1 - x0, ey = y1 - y0, l2 = ex * ex + ey * ey;
    for (const Pose2D& q : path_samples) {
      const double u = std::clamp(((q.x - x0) * ex + (q.y - y0) * ey) / l2, 0.0, 1.0);
      if (std::hypot(x0 + u * ex - q.x, y0 + u * ey - q.y) < kPathClear) return false;
    }
    return true;
  };

  // The legs over a round trip, every 1 cm walked (they move up to 12 mm between samples),
  // against the segments and circles near the walk, with kLegGap to spare.
  auto legsClear = [&](double x0, double y0, double x1, double y1) {
    const double len = std::hypot(x1 - x0, y1 - y0);
    const double reach = kLegSpacing / 2.0 + kLegSwing + kLegRadius;
    const double lo_x = std::min(x0, x1) - reach, hi_x = std::max(x0, x1) + reach;
    const double lo_y = std::min(y0, y1) - reach, hi_y = std::max(y0, y1) + reach;
    std::vector<Segment> near_segments;
    std::vector<Circle> near_circles;
    for (const Segment& s : world_.segments()) {
      if (std::max(s.x0, s.x1) >= lo_x && std::min(s.x0, s.x1) <= hi_x &&
          std::max(s.y0, s.y1) >= lo_y && std::min(s.y0, s.y1) <= hi_y) {
        near_segments.push_back(s);
      }
    }
    for (const Circle& c : world_.circles()) {
      if (c.cx + c.r >= lo_x && c.cx - c.r <= hi_x && c.cy + c.r >= lo_y && c.cy - c.r <= hi_y) {
        near_circles.push_back(c);
      }
    }
    const int n = static_cast<int>(std::ceil(2.0 * len / 0.01));
    for (int k = 0; k < n; ++k) {
      Circle legs[2];
      legsOf(walkedTo(x0, y0, x1, y1, 2.0 * len * k / n), legs);
      for (const Circle& leg : legs) {
        for (const Segment& s : near_segments) {
          if (pointSegment(leg.cx, leg.cy, s.x0, s.y0, s.x1, s.y1) < leg.r + kLegGap) {
            return false;
          }
        }
        for (const Circle& c : near_circles) {
          if (std::hypot(leg.cx - c.cx, leg.cy - c.cy) < leg.r + c.r + kLegGap) return false;
        }
      }
    }
    return true;
  };
  std::optional<ClearanceGrid> grid;
  if (world_.hasRaster()) grid.emplace(world_, 0.05);
  auto knownFree = [&](double x0, double y0, double x1, double y1) {
    if (!grid) return true;
    const double len = std::hypot(x1 - x0, y1 - y0);
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.05)));
    for (int k = 0; k <= n; ++k) {
      const double u = static_cast<double>(k) / n;
      if (grid->clearanceAt(x0 + u * (x1 - x0), y0 + u * (y1 - y0)) < kKnownClear) return false;
    }
    return true;
  };

  for (int p = 0; p < options_.people; ++p) {
    for (int attempt = 0; attempt < kTries; ++attempt) {
      const Pose2D robot = path_.poseAt(unit(rng) * duration);
      const double r = 1.0 + 4.0 * unit(rng);
      const double a = (2.0 * unit(rng) - 1.0) * M_PI;
      const double ca = std::cos(a), sa = std::sin(a);
      if (world_.raycast(robot.x, robot.y, ca, sa, r + kClear) != kInf) continue;
      const double ax = robot.x + r * ca, ay = robot.y + r * sa;
      if (!clearAt(ax, ay, kClear)) continue;

      const double b = (2.0 * unit(rng) - 1.0) * M_PI;
      const double cb = std::cos(b), sb = std::sin(b);
      double free_len = world_.raycast(ax, ay, cb, sb, 6.0);
      if (free_len == kInf) free_len = 6.0;
      const double len = std::min(1.0 + 4.0 * unit(rng), free_len - kClear - 0.2);
      if (len < 1.0) continue;
      const double bx = ax + len * cb, by = ay + len * sb;
      bool clear = clearAt(bx, by, kClear);
      for (double s = 0.25; s < len && clear; s += 0.25) {
        clear = clearAt(ax + s * cb, ay + s * sb, kClear);
      }
      if (!clear) continue;
      if (attempt < kTriesAwayFromPath && !awayFromPath(ax, ay, bx, by)) continue;
      if (!legsClear(ax, ay, bx, by) || !knownFree(ax, ay, bx, by)) continue;

      const double speed = 0.8 + 0.6 * unit(rng);
      const double phase = unit(rng) * 2.0 * len / speed;
      walkers_.push_back({ax, ay, bx, by, speed, phase});
      break;
    }
  }
}

std::vector<Circle> SimulatedScanner::peopleAt(double t) const {
  std::vector<Circle> legs;
  legs.reserve(2 * walkers_.size());
  for (const Walker& w : walkers_) {
    Circle two[2];
    legsOf(walkAt(w.ax, w.ay, w.bx, w.by, w.speed, w.phase, t), two);
    legs.push_back(two[0]);
    legs.push_back(two[1]);
  }
  return legs;
}

SimulatedScan SimulatedScanner::scan(uint64_t index, const BeamGeometry& geometry) {
  const NoiseModel& noise = options_.noise;
  const double t = static_cast<double>(index) * geometry.scan_period;
  SimulatedScan out;
  out.truth = path_.poseAt(t).compose({options_.sensor_offset_x, 0.0, 0.0});
  out.people = peopleAt(t);

  LaserScan& s = out.scan;
  s.stamp = t;
  s.device_stamp = t;
  s.scan_counter = static_cast<uint32_t>(index & 0xFFFF);
  s.telegram_counter = s.scan_counter;
  s.angle_min = static_cast<float>(geometry.angle_min);
  s.angle_increment = static_cast<float>(geometry.angle_increment);
  // The mirror turns once per scan period, whatever part of the turn is measured.
  s.time_increment =
      static_cast<float>(geometry.scan_period * std::abs(geometry.angle_increment) / (2.0 * M_PI));
  s.scan_time = static_cast<float>(geometry.scan_period);
  s.range_min = static_cast<float>(noise.range_min);
  s.range_max = static_cast<float>(noise.range_max);

  const std::size_t n = static_cast<std::size_t>(std::max(0, geometry.count));
  s.ranges.assign(n, 0.0f);
  s.intensities.assign(n, 0.0f);
  std::mt19937_64 rng(streamSeed(options_.seed, kRangeStream, index));
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    // Every beam draws the same numbers whether or not it returns, so the noise of a beam does
    // not depend on what the others hit.
    const double z_range = gauss(rng);
    const double z_rssi = gauss(rng);
    const double u_drop = unit(rng);

    const double a =
        out.truth.theta + geometry.angle_min + static_cast<double>(i) * geometry.angle_increment;
    const double d = world_.raycast(out.truth.x, out.truth.y, std::cos(a), std::sin(a),
                                    noise.range_max, out.people);
    if (!std::isfinite(d) || d < noise.range_min || d > noise.range_max) continue;
    if (u_drop < noise.dropout_probability) continue;
    const double r = d + systematic_ + noise.sigma * z_range;
    // A reading outside the device's range is not reported either.
    if (r < noise.range_min || r > noise.range_max) continue;
    s.ranges[i] = static_cast<float>(r);
    s.intensities[i] =
        static_cast<float>(std::clamp(std::round(rssiAt(d) + 4.0 * z_rssi), 1.0, 255.0));
  }

  // Odometry: the ground-truth increment since the last requested scan, corrupted.
  if (!have_last_) {
    odom_ = out.truth;
  } else {
    const Pose2D d = last_truth_.inverse().compose(out.truth);
    const OdometryNoise& on = options_.odometry;
    std::mt19937_64 orng(streamSeed(options_.seed, kOdometryStream, index));
    std::normal_distribution<double> ogauss(0.0, 1.0);  // a fresh one: no cached value
    const double z_trans = ogauss(orng);
    const double z_rot = ogauss(orng);
    const double z_drift = ogauss(orng);
    const double trans = std::hypot(d.x, d.y);
    // Variances proportional to the increment (not to its square): independent per-scan errors
    // then add up to the same error per metre at any scan rate.
    const double trans_err = on.translation_slip * std::sqrt(trans) * z_trans;
    const double k = trans > 1e-12 ? 1.0 + trans_err / trans : 1.0;
    const double rot = d.theta + on.rotation_slip * std::sqrt(std::abs(d.theta)) * z_rot +
                       on.rotation_per_meter * std::sqrt(trans) * z_drift;
    odom_ = odom_.compose({d.x * k, d.y * k, rot});
  }
  have_last_ = true;
  last_index_ = index;
  last_truth_ = out.truth;
  out.odometry = odom_;
  return out;
}

}  // namespace lidarmap::sim
