// RobotPath::explore and RobotPath::forWorld: a mapping run through any World, planned on a
// ClearanceGrid.
//
// Steps: (1) the cells whose clearance bound reaches the required clearance, split into
// 8-connected regions; (2) the start: the origin when its region is one of the large ones, else
// the cell of the largest region nearest that region's centroid; (3) per leg, Dijkstra from the
// robot's cell over the region, with a step cost that grows near obstacles and where the robot
// has already been; kCandidates random goals, scored by how much new ground the cheapest way
// there crosses against its length (newness is the geodesic distance from everything driven
// through so far, kept up to date incrementally), among those from which the way home still
// fits in the time; the cheapest grid path to the winner, straightened greedily where the
// straight line keeps the clearance; (4) once the way home fills the time left, the way home;
// with several returns, (3) and (4) again for each excursion, from the start.
//
// Each straight line between waypoints keeps the clearance by the ClearanceGrid's bound: the
// straightening checks every line it makes with segmentClear, and the steps it keeps between
// neighbouring grid cells are safe by construction (see kSteps).

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iterator>
#include <limits>
#include <queue>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/clearance_grid.h"
#include "sim/robot_path.h"
#include "sim/world.h"

namespace lidarmap::sim {
namespace {

using Waypoint = RobotPath::Waypoint;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The planning cell: 0.05 m, coarser for large worlds so that the grid stays near kMaxPlanCells
// cells (a map world rounds it to whole pixels: 0.09 m for the 30 m x 50 m Nav2 warehouse), but
// not coarser than kMaxPlanCell: a cell's bound can fall short of the distance to the nearest
// obstacle by cell/2 + pixel/2 (where the cell lies) + pixel * 1.5 * sqrt(2) (the distance
// transform, see ClearanceGrid) = 0.145 m with 0.08 m cells and 0.04 m pixels, so a door
// 0.9 m wide keeps a passage of cells whose bound is 0.305 m, enough for a clearance of 0.3 m.
// (Uncapped, the office's 3,000 m2 would get 0.115 m cells, and at 0.3 m 7 of the 337 rooms of
// seeds 1-8 would be shut off.)
constexpr double kMinPlanCell = 0.05;  // m
constexpr double kMaxPlanCell = 0.08;  // m
constexpr double kMaxPlanCells = 250000.0;
// The step cost is the step length times 1 + kNearWeight * (1 - (c - clearance) / kCostBand) in
// cells whose clearance bound c is less than kCostBand beyond the required clearance, times 1
// further out: the robot keeps to the middle of passages up to 2 * (clearance + kCostBand) wide,
// as a cautious driver (or a costmap's inflation layer) would.
constexpr double kNearWeight = 2.0;
constexpr double kCostBand = 1.0;  // m
// Straightening may bring the path this much nearer to obstacles than the stretch of grid path
// it replaces (never below the clearance), m; a few cells, so that a path through the middle of
// a corridor stays there.
constexpr double kShortcutSlack = 0.15;
constexpr int kCandidates = 32;  // random goals weighed per leg
constexpr double kMinLeg = 2.0;  // m of grid path: nearer goals are not worth a leg
// A leg's gain is the length of its grid path weighted by how new each step is: a cell counts
// in full when it is kNewAt or more from everything driven through so far, in proportion when
// nearer. kNewAt is about twice the distance within which a pass sees the floor plan in detail,
// so that passes spread out: with 5 m, 92-97% of the Nav2 depot's floor lies within 3 m of a
// 300 s path for seeds 1-6, with 3 m about 82-95%. A goal scores gain - kTravelWeight * length.
constexpr double kNewAt = 5.0;  // m
constexpr double kTravelWeight = 0.5;
// The step cost grows by up to this factor in cells driven past (see kNewAt): the planner takes
// a new way where one is not much longer, so that the robot drives loops rather than out and
// back, as a person mapping a building does.
constexpr double kOldWeight = 1.0;
// The origin's region is the start region unless it is smaller than this fraction of the
// largest one (a closet the origin happens to fall in).
constexpr double kMinStartRegion = 0.5;

// The SplitMix64 finaliser (Steele, Lea & Flood, OOPSLA 2014), to spread small seeds.
uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// The 8-connected grid steps. A diagonal step between two free cells is safe without its side
// cells: the segment between their centres runs through the two cells and their shared corner,
// and a cell's bound holds on its closed square.
struct Step {
  int di, dj;
  double length;  // cells
};
constexpr Step kSteps[8] = {{1, 0, 1.0},
                            {-1, 0, 1.0},
                            {0, 1, 1.0},
                            {0, -1, 1.0},
                            {1, 1, 1.4142135623730951},
                            {1, -1, 1.4142135623730951},
                            {-1, 1, 1.4142135623730951},
                            {-1, -1, 1.4142135623730951}};

class Explorer {
 public:
  Explorer(const ClearanceGrid& grid, double clearance, double speed, double turn_rate)
      : grid_(grid), clearance_(clearance), speed_(speed), turn_rate_(turn_rate) {}

  // Finds the region to drive in and the start; false when no cell has the clearance.
  bool prepare();
  // The region's area, m^2 (after prepare()).
  double regionArea() const {
    return static_cast<double>(region_cells_.size()) * grid_.cellSize() * grid_.cellSize();
  }
  // The path (after a successful prepare()): `returns` excursions from the start.
  RobotPath run(double duration, uint64_t seed, int returns);

 private:
  // The cheapest grid paths from one cell to every cell of the region.
  struct Field {
    std::vector<double> cost;    // in cost metres
    std::vector<double> length;  // m along the path
    std::vector<double> gain;    // m, see kNewAt
    std::vector<int> parent;     // -1 at the source and outside the region
  };

  std::size_t cellCount() const {
    return static_cast<std::size_t>(grid_.nx()) * static_cast<std::size_t>(grid_.ny());
  }
  double clearanceOf(int c) const { return grid_.clearance(c % grid_.nx(), c / grid_.nx()); }
  Waypoint centre(int c) const {
    Waypoint w{};
    grid_.cellCentre(c % grid_.nx(), c / grid_.nx(), w.x, w.y);
    return w;
  }
  template <typename Relax>
  void forNeighbours(int c, Relax&& relax) const;
  // The step cost factor of a region cell: kNearWeight near obstacles, kOldWeight where the
  // robot has been.
  double factorOf(std::size_t c) const {
    return factor_[c] + kOldWeight * std::max(0.0, 1.0 - novelty_[c] / kNewAt);
  }
  void plan(int source, Field& f) const;
  int chooseGoal(const Field& here, const Field& home, double time, double duration,
                 std::mt19937_64& rng) const;
  std::vector<Waypoint> leg(const Field& f, const Waypoint& from, int to_cell,
                            const Waypoint& to) const;
  double legTime(const std::vector<Waypoint>& leg, double& heading) const;
  void markVisited(const std::vector<Waypoint>& leg);

  const ClearanceGrid& grid_;
  double clearance_, speed_, turn_rate_;
  Waypoint start_{};
  int start_cell_ = -1;
  std::vector<uint8_t> region_;  // 1 for the cells of the region driven in
  std::vector<int> region_cells_;
  std::vector<double> factor_;   // step cost factor of each region cell
  std::vector<double> novelty_;  // m along the region from the nearest cell driven through
};

template <typename Relax>
void Explorer::forNeighbours(int c, Relax&& relax) const {
  const int nx = grid_.nx(), ny = grid_.ny();
  const int i = c % nx, j = c / nx;
  for (const Step& s : kSteps) {
    const int ni = i + s.di, nj = j + s.dj;
    if (ni < 0 || nj < 0 || ni >= nx || nj >= ny) continue;
    const int n = nj * nx + ni;
    if (region_[static_cast<std::size_t>(n)] != 0) relax(n, s.length * grid_.cellSize());
  }
}

bool Explorer::prepare() {
  const std::size_t n = cellCount();
  const int nx = grid_.nx(), ny = grid_.ny();
  auto free = [&](int c) { return clearanceOf(c) >= clearance_; };
  std::vector<int> label(n, -1);
  std::vector<std::size_t> sizes;
  std::vector<int> stack;
  for (std::size_t c0 = 0; c0 < n; ++c0) {
    if (label[c0] >= 0 || !free(static_cast<int>(c0))) continue;
    const int id = static_cast<int>(sizes.size());
    std::size_t size = 0;
    label[c0] = id;
    stack.assign(1, static_cast<int>(c0));
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      ++size;
      const int i = c % nx, j = c / nx;
      for (const Step& s : kSteps) {
        const int ni = i + s.di, nj = j + s.dj;
        if (ni < 0 || nj < 0 || ni >= nx || nj >= ny) continue;
        const int nc = nj * nx + ni;
        if (label[static_cast<std::size_t>(nc)] >= 0 || !free(nc)) continue;
        label[static_cast<std::size_t>(nc)] = id;
        stack.push_back(nc);
      }
    }
    sizes.push_back(size);
  }
  if (sizes.empty()) return false;
  const int largest =
      static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());

  int chosen = largest;
  int oi = 0, oj = 0;
  const int origin = grid_.cellOf(0.0, 0.0, oi, oj) ? oj * nx + oi : -1;
  const int origin_label = origin >= 0 ? label[static_cast<std::size_t>(origin)] : -1;
  if (origin_label >= 0 &&
      static_cast<double>(sizes[static_cast<std::size_t>(origin_label)]) >=
          kMinStartRegion * static_cast<double>(sizes[static_cast<std::size_t>(largest)])) {
    chosen = origin_label;
    start_ = {0.0, 0.0};
    start_cell_ = origin;
  } else {
    double sx = 0.0, sy = 0.0;
    for (std::size_t c = 0; c < n; ++c) {
      if (label[c] != largest) continue;
      const Waypoint p = centre(static_cast<int>(c));
      sx += p.x;
      sy += p.y;
    }
    const double count = static_cast<double>(sizes[static_cast<std::size_t>(largest)]);
    sx /= count;
    sy /= count;
    double best = kInf;
    for (std::size_t c = 0; c < n; ++c) {
      if (label[c] != largest) continue;
      const Waypoint p = centre(static_cast<int>(c));
      const double d = std::hypot(p.x - sx, p.y - sy);
      if (d < best) {
        best = d;
        start_cell_ = static_cast<int>(c);
      }
    }
    start_ = centre(start_cell_);
  }

  region_.assign(n, 0);
  factor_.assign(n, 1.0);
  region_cells_.clear();
  for (std::size_t c = 0; c < n; ++c) {
    if (label[c] != chosen) continue;
    region_[c] = 1;
    region_cells_.push_back(static_cast<int>(c));
    const double beyond = clearanceOf(static_cast<int>(c)) - clearance_;
    factor_[c] = 1.0 + kNearWeight * std::max(0.0, 1.0 - beyond / kCostBand);
  }
  return true;
}

void Explorer::plan(int source, Field& f) const {
  const std::size_t n = cellCount();
  f.cost.assign(n, kInf);
  f.length.assign(n, kInf);
  f.gain.assign(n, 0.0);
  f.parent.assign(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const auto src = static_cast<std::size_t>(source);
  f.cost[src] = 0.0;
  f.length[src] = 0.0;
  open.push({0.0, source});
  while (!open.empty()) {
    const double cost = open.top().first;
    const int c = open.top().second;
    open.pop();
    const auto cu = static_cast<std::size_t>(c);
    if (cost > f.cost[cu]) continue;  // a stale entry
    forNeighbours(c, [&](int nb, double step) {
      const auto nu = static_cast<std::size_t>(nb);
      const double next = cost + step * 0.5 * (factorOf(cu) + factorOf(nu));
      if (next >= f.cost[nu]) return;
      f.cost[nu] = next;
      f.length[nu] = f.length[cu] + step;
      f.gain[nu] = f.gain[cu] + step * std::min(1.0, novelty_[nu] / kNewAt);
      f.parent[nu] = c;
      open.push({next, nb});
    });
  }
}

// Draws kCandidates cells and keeps the best scored one whose estimated round trip (there, then
// home) fits in the time left. When none fits, the best of all cells that fit, else the cell
// that overshoots least; -1 when no cell is far enough away for a leg.
int Explorer::chooseGoal(const Field& here, const Field& home, double time, double duration,
                         std::mt19937_64& rng) const {
  auto usable = [&](int c) { return here.length[static_cast<std::size_t>(c)] >= kMinLeg; };
  auto finish = [&](int c) {
    const auto u = static_cast<std::size_t>(c);
    return time + (here.length[u] + home.length[u]) / speed_;
  };
  auto score = [&](int c) {
    const auto u = static_cast<std::size_t>(c);
    return here.gain[u] - kTravelWeight * here.length[u];
  };
  int best = -1;
  for (int k = 0; k < kCandidates; ++k) {
    const int c = region_cells_[static_cast<std::size_t>(rng() % region_cells_.size())];
    if (usable(c) && finish(c) <= duration && (best < 0 || score(c) > score(best))) best = c;
  }
  if (best >= 0) return best;
  int least_over = -1;
  for (const int c : region_cells_) {
    if (!usable(c)) continue;
    if (finish(c) <= duration) {
      if (best < 0 || score(c) > score(best)) best = c;
    } else if (least_over < 0 || finish(c) < finish(least_over)) {
      least_over = c;
    }
  }
  return best >= 0 ? best : least_over;
}

// The waypoints from `from` (a point in f's source cell) along f's grid path to `to` (a point in
// to_cell). Greedy straightening: from each waypoint, the farthest point of the grid path up to
// which every straight line still keeps the clearance and at most kShortcutSlack less than the
// grid path between; the next point along the grid path is always allowed (see Step).
std::vector<Waypoint> Explorer::leg(const Field& f, const Waypoint& from, int to_cell,
                                    const Waypoint& to) const {
  std::vector<int> cells;
  for (int c = to_cell; c >= 0; c = f.parent[static_cast<std::size_t>(c)]) cells.push_back(c);
  std::reverse(cells.begin(), cells.end());

  std::vector<Waypoint> pts;
  std::vector<double> clear;  // the bound of each point's cell
  auto add = [&](const Waypoint& p, int cell) {
    if (!pts.empty() && pts.back().x == p.x && pts.back().y == p.y) return;
    pts.push_back(p);
    clear.push_back(clearanceOf(cell));
  };
  add(from, cells.front());
  for (const int c : cells) add(centre(c), c);
  add(to, cells.back());

  std::vector<Waypoint> out{pts.front()};
  std::size_t i = 0;
  while (i + 1 < pts.size()) {
    std::size_t reach = i + 1;
    double lowest = std::min(clear[i], clear[i + 1]);
    for (std::size_t k = i + 2; k < pts.size(); ++k) {
      lowest = std::min(lowest, clear[k]);
      const double need =
          std::max(clearance_, std::min(lowest - kShortcutSlack, clearance_ + kCostBand));
      if (!grid_.segmentClear(pts[i].x, pts[i].y, pts[k].x, pts[k].y, need)) break;
      reach = k;
    }
    out.push_back(pts[reach]);
    i = reach;
  }
  return out;
}

// Time to drive through the points, turning in place first where the heading changes (no turn
// before the first drive when `heading` is NaN); `heading` becomes the final heading.
double Explorer::legTime(const std::vector<Waypoint>& pts, double& heading) const {
  double t = 0.0;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const double dx = pts[k].x - pts[k - 1].x, dy = pts[k].y - pts[k - 1].y;
    const double d = std::hypot(dx, dy);
    if (d < 1e-9) continue;
    const double h = std::atan2(dy, dx);
    if (!std::isnan(heading)) t += std::abs(normalizeAngle(h - heading)) / turn_rate_;
    t += d / speed_;
    heading = h;
  }
  return t;
}

// Sets the novelty of the cells the polyline crosses to 0 and lowers the others' to their
// distance from those (multi-source Dijkstra that stops where nothing improves).
void Explorer::markVisited(const std::vector<Waypoint>& pts) {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  auto seed = [&](double x, double y) {
    int i, j;
    if (!grid_.cellOf(x, y, i, j)) return;
    const std::size_t c = grid_.index(i, j);
    if (region_[c] == 0 || novelty_[c] == 0.0) return;
    novelty_[c] = 0.0;
    open.push({0.0, static_cast<int>(c)});
  };
  seed(pts.front().x, pts.front().y);
  const double spacing = 0.5 * grid_.cellSize();
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const Waypoint& a = pts[k - 1];
    const Waypoint& b = pts[k];
    const int n =
        std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / spacing)));
    for (int s = 1; s <= n; ++s) {
      const double u = static_cast<double>(s) / n;
      seed(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y));
    }
  }
  while (!open.empty()) {
    const double d = open.top().first;
    const int c = open.top().second;
    open.pop();
    if (d > novelty_[static_cast<std::size_t>(c)]) continue;
    forNeighbours(c, [&](int nb, double step) {
      const auto nu = static_cast<std::size_t>(nb);
      if (d + step >= novelty_[nu]) return;
      novelty_[nu] = d + step;
      open.push({d + step, nb});
    });
  }
}

RobotPath Explorer::run(double duration, uint64_t seed, int returns) {
  const Waypoint start = start_;
  const int start_cell = start_cell_;
  if (duration <= 0.0) return RobotPath({start}, speed_, turn_rate_);
  novelty_.assign(cellCount(), kInf);
  markVisited({start});

  Field home, here;
  std::mt19937_64 rng(mix64(seed));
  std::vector<Waypoint> path{start};
  double time = 0.0;
  double heading = std::numeric_limits<double>::quiet_NaN();
  Waypoint at = start;
  int at_cell = start_cell;
  for (int trip = 1; trip <= returns; ++trip) {
    // Excursion `trip` ends at the start after this time; an overshoot of one excursion is
    // taken from the next, so only the last one's adds to the run.
    const double deadline = duration * trip / returns;
    for (;;) {
      plan(at_cell, here);
      plan(start_cell, home);
      // The way home from here, taken once it fills the time left.
      std::vector<Waypoint> back{start};
      if (at.x != start.x || at.y != start.y) back = leg(here, at, start_cell, start);
      double back_heading = heading;
      const double back_time = legTime(back, back_heading);
      const int goal =
          time + back_time >= deadline ? -1 : chooseGoal(here, home, time, deadline, rng);
      if (goal < 0) {
        path.insert(path.end(), back.begin() + 1, back.end());
        time += back_time;
        heading = back_heading;
        // The way home is ground driven over for the excursions that follow.
        if (trip < returns) markVisited(back);
        at = start;
        at_cell = start_cell;
        break;
      }
      const Waypoint target = centre(goal);
      const std::vector<Waypoint> out = leg(here, at, goal, target);
      time += legTime(out, heading);
      path.insert(path.end(), out.begin() + 1, out.end());
      markVisited(out);
      at = target;
      at_cell = goal;
    }
  }

  const double initial_heading =
      path.size() > 1 ? std::atan2(path[1].y - path[0].y, path[1].x - path[0].x) : 0.0;
  RobotPath result(std::move(path), speed_, turn_rate_, false, initial_heading);
  assert(std::abs(result.duration() - time) < 1e-6);
  return result;
}

double planCellFor(const World& world) {
  const Bounds b = world.bounds();
  const double area = (b.max_x - b.min_x) * (b.max_y - b.min_y);
  return std::max(kMinPlanCell, std::min(kMaxPlanCell, std::sqrt(area / kMaxPlanCells)));
}

[[noreturn]] void throwNoFreeSpace(const World& world, double clearance) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", clearance);
  throw std::runtime_error("RobotPath::explore: world '" + world.name() +
                           "' has no free space with " + text + " m clearance");
}

}  // namespace

RobotPath RobotPath::explore(const World& world, double duration_s, uint64_t seed, double clearance,
                             double speed, double turn_rate, int returns) {
  if (!std::isfinite(duration_s)) {
    throw std::invalid_argument("RobotPath::explore: duration must be finite");
  }
  if (returns < 1) throw std::invalid_argument("RobotPath::explore: returns must be >= 1");
  if (!(clearance > 0.0) || !std::isfinite(clearance)) {
    throw std::invalid_argument("RobotPath::explore: clearance must be > 0 m");
  }
  if (!(speed > 0.0) || !std::isfinite(speed)) {
    throw std::invalid_argument("RobotPath::explore: speed must be > 0 m/s");
  }
  if (!(turn_rate > 0.0) || !std::isfinite(turn_rate)) {
    throw std::invalid_argument("RobotPath::explore: turn_rate must be > 0 rad/s");
  }
  const ClearanceGrid grid(world, planCellFor(world));
  Explorer explorer(grid, clearance, speed, turn_rate);
  if (!explorer.prepare()) throwNoFreeSpace(world, clearance);
  return explorer.run(duration_s, seed, returns);
}

RobotPath RobotPath::forWorld(const World& world, uint64_t seed) {
  // Six minutes, about as long as the lab tour.
  constexpr double kDuration = 360.0;  // s
  return forWorld(world, seed, kDuration, 1);
}

RobotPath RobotPath::forWorld(const World& world, uint64_t seed, double duration_s, int returns) {
  if (!std::isfinite(duration_s)) {
    throw std::invalid_argument("RobotPath::forWorld: duration must be finite");
  }
  if (returns < 1) throw std::invalid_argument("RobotPath::forWorld: returns must be >= 1");
  const std::string& name = world.name();
  if (name == "lab" || name == "corridor" || name == "room" || name == "wall" || name == "loop") {
    return builtinFor(name);
  }
  // The clearances tried, widest first: 0.5 m suits a warehouse; an arena built for a 0.2 m
  // robot (the TurtleBot3 world: 0.8 m between its pillars) leaves almost no room at 0.5 m, so
  // the widest clearance is taken that keeps kKeepArea of the area of the narrowest. In the
  // office the doors (0.9-1.0 m) decide: of the area 0.2 m leaves, 0.5 m keeps 13-24% (the
  // corridors and open-plan areas), 0.4 m 25-38% (a few rooms), 0.3 m 90-91% (every room) for
  // seeds 1-8, so it is explored at 0.3 m.
  constexpr double kClearances[] = {0.5, 0.4, 0.3, 0.25, 0.2};  // m
  constexpr double kKeepArea = 0.5;
  const ClearanceGrid grid(world, planCellFor(world));
  double areas[std::size(kClearances)] = {};
  for (std::size_t k = 0; k < std::size(kClearances); ++k) {
    Explorer probe(grid, kClearances[k], 0.4, 0.8);
    areas[k] = probe.prepare() ? probe.regionArea() : 0.0;
  }
  const double narrowest = areas[std::size(kClearances) - 1];
  if (!(narrowest > 0.0)) throwNoFreeSpace(world, kClearances[std::size(kClearances) - 1]);
  std::size_t pick = 0;
  while (areas[pick] < kKeepArea * narrowest) ++pick;
  Explorer explorer(grid, kClearances[pick], 0.4, 0.8);
  explorer.prepare();
  return explorer.run(duration_s, seed, returns);
}

}  // namespace lidarmap::sim
