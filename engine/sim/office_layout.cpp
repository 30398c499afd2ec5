// The procedural office building: OfficeLayout's floor plan and its World.
//
// Steps: (1) the sizes (building, corridor width, band depths) and the cross corridors' places;
// (2) each band and block row split into rooms from west to east, their kinds and doors, with
// the lobby in the south band and the open-plan areas; (3) the walls as runs along their
// mid-lines, cut where doors and corridor mouths are, each piece a solid rectangle; (4) the
// furniture, room by room, placed by trial against the walls or free-standing, never in front
// of a door; (5) everything moved so that the lobby's middle is the origin.

#include "sim/office_layout.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "sim/furniture.h"

namespace lidarmap::sim {
namespace {

using Rect = OfficeLayout::Rect;
using RoomKind = OfficeLayout::RoomKind;

constexpr double kOuterWall = 0.30;  // m, outer wall thickness
constexpr double kInnerWall = 0.15;  // m, inner wall thickness
// Plans are drawn in steps of 5 cm.
constexpr double kPlanStep = 0.05;  // m
// A room is at least this wide; the last room of a row takes what is left.
constexpr double kMinRoom = 2.5;  // m
// In front of a door, on both sides of the wall, this much floor stays free, and this much
// either side of the opening along the wall.
constexpr double kDoorFrontDepth = 1.4;  // m
constexpr double kDoorFrontSide = 0.3;   // m
// Furniture against a wall stands this far off it.
constexpr double kWallGap = 0.05;  // m
// Open-plan areas are open to their corridor except for pillars about this far apart and a
// stretch of wall this long at each end.
constexpr double kOpeningPillarSpacing = 4.5;  // m
constexpr double kOpeningEnd = 0.6;            // m
constexpr double kOpeningPillar = 0.4;         // m, square
// Placement tries per piece of furniture.
constexpr int kTries = 30;

// The SplitMix64 finaliser (Steele, Lea & Flood, OOPSLA 2014), to spread small seeds.
uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

bool overlaps(const Rect& a, const Rect& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

Rect grown(const Rect& r, double d) { return {r.x0 - d, r.y0 - d, r.x1 + d, r.y1 + d}; }

// The sides of a room or corridor.
enum Side { kSouth = 0, kNorth = 1, kWest = 2, kEast = 3 };

// A wall along its mid-line: horizontal (along x at y = c) or vertical (along y at x = c), from
// a0 to a1, `thickness` thick, with openings [g0, g1] along it.
struct WallRun {
  bool horizontal;
  double c, a0, a1, thickness;
  std::vector<std::pair<double, double>> gaps;

  Rect piece(double p0, double p1) const {
    const double h = thickness / 2.0;
    return horizontal ? Rect{p0, c - h, p1, c + h} : Rect{c - h, p0, c + h, p1};
  }
};

// A piece of furniture or a pillar, as drawn into the world.
struct Item {
  enum Kind { kBox, kTable, kRotatedBox, kRound } kind;
  Rect box;                      // the outline (kBox), table top (kTable), bounding box
  double length = 0, width = 0;  // kRotatedBox
  double yaw = 0;                // kRotatedBox, rad
};

// A row of rooms between two walls: its floor's y span, the wall run of the corridor it opens
// onto and on which side that wall is.
struct Row {
  double y0, y1;
  int corridor_run;
  Side corridor_side;  // kSouth or kNorth
};

// A room of a row: its floor's x span and kind.
struct Slot {
  double x0, x1;
  RoomKind kind;
};

// A room drawn before it is placed in its row.
struct Draft {
  RoomKind kind;
  double width;
};

}  // namespace

class OfficeLayout::Builder {
 public:
  Builder(OfficeLayout& out, uint64_t seed) : out_(out), rng_(mix64(seed)) {}
  void run();

 private:
  // Uniform in [0, 1), from the top 53 bits (the same on every platform).
  double unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  bool chance(double p) { return unit() < p; }
  int pick(int n) { return static_cast<int>(rng_() % static_cast<uint64_t>(n)); }
  static double snap(double v) { return std::round(v / kPlanStep) * kPlanStep; }
  // A length in [lo, hi] in plan steps.
  double length(double lo, double hi) { return snap(uniform(lo, hi)); }

  Draft drawBandRoom();
  Draft drawBlockRoom();
  static RoomKind fitKind(RoomKind kind, double width);
  std::vector<Slot> split(double a0, double a1, bool block);
  int addRun(bool horizontal, double c, double a0, double a1, double thickness);
  int addDoor(int run, double g0, double g1, bool open_plan);
  void addRow(const Row& row, const std::vector<Slot>& slots, bool block_row);
  void addRoomDoors(const Row& row, std::size_t room);
  void addOpening(const Row& row, std::size_t room);

  bool fits(const Rect& box, double aisle, const Rect& room) const;
  void place(const Rect& box, double aisle) { placed_.push_back({box, aisle}); }
  Rect againstWall(const Rect& room, Side side, double along, double length, double depth);
  bool wallBox(const Rect& room, Side side, double length, double depth, Item::Kind kind);
  bool wallTable(const Rect& room, Side side, double length, double depth);
  bool freeTables(const Rect& room, double length, double depth, int nx, int ny, double aisle);
  bool freeRotatedBox(const Rect& room, double length, double width, double aisle);
  bool wallBin(const Rect& room);
  Side randomSide() { return static_cast<Side>(pick(4)); }
  void furnish(const Room& room, Side corridor_side);
  void furnishOpenPlan(const Rect& r, Side corridor_side);
  void furnishCorridor(const Rect& r, bool along_x);
  void build(double shift_x, double shift_y);

  OfficeLayout& out_;
  std::mt19937_64 rng_;
  std::vector<WallRun> runs_;
  std::vector<Item> items_;
  struct Placed {
    Rect box;
    double aisle;
  };
  std::vector<Placed> placed_;        // furniture footprints, with the aisle each keeps
  std::vector<Rect> keep_free_;       // door fronts, corridor mouths and the start
  std::vector<Side> corridor_sides_;  // per room
};

OfficeLayout::OfficeLayout(uint64_t seed) : seed_(seed) { Builder(*this, seed).run(); }

Draft OfficeLayout::Builder::drawBandRoom() {
  const double r = unit();
  if (r < 0.55) return {RoomKind::kOffice, length(3.0, 4.5)};
  if (r < 0.75) return {RoomKind::kMeeting, length(5.0, 7.0)};
  if (r < 0.87) return {RoomKind::kStorage, length(2.6, 3.6)};
  return {RoomKind::kLab, length(6.0, 9.0)};
}

// The rooms between the corridors are 8-14.5 m deep: mostly labs and meeting rooms.
Draft OfficeLayout::Builder::drawBlockRoom() {
  const double r = unit();
  if (r < 0.45) return {RoomKind::kLab, length(6.0, 10.0)};
  if (r < 0.65) return {RoomKind::kMeeting, length(5.0, 8.0)};
  if (r < 0.80) return {RoomKind::kStorage, length(3.0, 5.0)};
  return {RoomKind::kOffice, length(4.0, 6.0)};
}

// The last room of a row takes the rest of it and may be wider than its kind's range.
RoomKind OfficeLayout::Builder::fitKind(RoomKind kind, double width) {
  if (kind == RoomKind::kStorage && width > 5.0) kind = RoomKind::kOffice;
  if (kind == RoomKind::kOffice && width > 6.0) kind = RoomKind::kMeeting;
  if (kind == RoomKind::kMeeting && width > 8.0) kind = RoomKind::kLab;
  return kind;
}

// Rooms from a0 to a1 (floor), kInnerWall apart.
std::vector<Slot> OfficeLayout::Builder::split(double a0, double a1, bool block) {
  std::vector<Slot> slots;
  double x = a0;
  for (;;) {
    const Draft d = block ? drawBlockRoom() : drawBandRoom();
    const double rest = a1 - x;
    if (rest <= d.width + kInnerWall + kMinRoom) {
      slots.push_back({x, a1, fitKind(d.kind, rest)});
      return slots;
    }
    slots.push_back({x, x + d.width, d.kind});
    x += d.width + kInnerWall;
  }
}

int OfficeLayout::Builder::addRun(bool horizontal, double c, double a0, double a1,
                                  double thickness) {
  runs_.push_back({horizontal, c, a0, a1, thickness, {}});
  return static_cast<int>(runs_.size()) - 1;
}

int OfficeLayout::Builder::addDoor(int run, double g0, double g1, bool open_plan) {
  WallRun& w = runs_[static_cast<std::size_t>(run)];
  w.gaps.push_back({g0, g1});
  const Rect gap = w.piece(g0, g1);
  out_.doors_.push_back({gap, open_plan});
  // The floor in front of the opening on both sides stays free.
  keep_free_.push_back(w.horizontal ? Rect{g0 - kDoorFrontSide, gap.y0 - kDoorFrontDepth,
                                           g1 + kDoorFrontSide, gap.y1 + kDoorFrontDepth}
                                    : Rect{gap.x0 - kDoorFrontDepth, g0 - kDoorFrontSide,
                                           gap.x1 + kDoorFrontDepth, g1 + kDoorFrontSide});
  return static_cast<int>(out_.doors_.size()) - 1;
}

// A door 0.9-1.0 m wide onto the corridor near either end of the room's corridor wall or in its
// middle; a room 6 m or wider often gets a second one at its other end.
void OfficeLayout::Builder::addRoomDoors(const Row& row, std::size_t index) {
  Room& room = out_.rooms_[index];
  const double x0 = room.interior.x0, x1 = room.interior.x1;
  const double width = length(0.9, 1.0);
  const double off = length(0.35, 0.9);
  const int where = pick(3);
  double g0 = 0;
  if (where == 0) {
    g0 = x0 + off;
  } else if (where == 1) {
    g0 = x1 - off - width;
  } else {
    g0 = snap(0.5 * (x0 + x1 - width));
  }
  room.doors.push_back(addDoor(row.corridor_run, g0, g0 + width, false));
  if (where != 2 && x1 - x0 >= 6.0 && chance(0.6)) {
    const double w2 = length(0.9, 1.0), off2 = length(0.35, 0.9);
    const double h0 = where == 0 ? x1 - off2 - w2 : x0 + off2;
    room.doors.push_back(addDoor(row.corridor_run, h0, h0 + w2, false));
  }
}

// An open-plan area: its corridor wall is a stretch at each end and pillars in between.
void OfficeLayout::Builder::addOpening(const Row& row, std::size_t index) {
  Room& room = out_.rooms_[index];
  const double g0 = room.interior.x0 + kOpeningEnd, g1 = room.interior.x1 - kOpeningEnd;
  room.doors.push_back(addDoor(row.corridor_run, g0, g1, true));
  const WallRun& w = runs_[static_cast<std::size_t>(row.corridor_run)];
  const int n = std::max(1, static_cast<int>((g1 - g0) / kOpeningPillarSpacing));
  const double h = kOpeningPillar / 2.0;
  for (int k = 1; k <= n; ++k) {
    const double x = snap(g0 + (g1 - g0) * k / (n + 1));
    items_.push_back({Item::kBox, {x - h, w.c - h, x + h, w.c + h}});
  }
}

// The rooms of one row: walls between them (with a door now and then), their doors onto the
// corridor, and for block rows a door onto the cross corridor at either end now and then.
void OfficeLayout::Builder::addRow(const Row& row, const std::vector<Slot>& slots, bool block_row) {
  // The walls between rooms run from the mid-line of the wall south of the row to that of the
  // wall north of it: the outer wall's for the south and north bands.
  const bool outer_south = !block_row && row.corridor_side == kNorth;
  const bool outer_north = !block_row && row.corridor_side == kSouth;
  const double sep_y0 = row.y0 - (outer_south ? kOuterWall : kInnerWall) / 2.0;
  const double sep_y1 = row.y1 + (outer_north ? kOuterWall : kInnerWall) / 2.0;
  const auto open = [](const Room& r) {
    return r.kind == RoomKind::kOpenPlan || r.kind == RoomKind::kLobby;
  };
  const std::size_t first = out_.rooms_.size();
  for (const Slot& s : slots) {
    out_.rooms_.push_back({{s.x0, row.y0, s.x1, row.y1}, s.kind, {}});
    corridor_sides_.push_back(row.corridor_side);
    const std::size_t index = out_.rooms_.size() - 1;
    if (open(out_.rooms_[index])) {
      addOpening(row, index);
    } else {
      addRoomDoors(row, index);
    }
  }
  for (std::size_t k = first + 1; k < out_.rooms_.size(); ++k) {
    Room& a = out_.rooms_[k - 1];
    Room& b = out_.rooms_[k];
    const int sep =
        addRun(false, 0.5 * (a.interior.x1 + b.interior.x0), sep_y0, sep_y1, kInnerWall);
    if (open(a) || open(b) || !chance(0.2)) continue;
    // A door between neighbours, near the corridor or near the back wall.
    const double width = length(0.9, 1.0), off = length(0.5, 1.0);
    const bool near_corridor = chance(0.5);
    const bool corridor_north = row.corridor_side == kNorth;
    const double g0 = near_corridor == corridor_north ? row.y1 - off - width : row.y0 + off;
    const int door = addDoor(sep, g0, g0 + width, false);
    a.doors.push_back(door);
    b.doors.push_back(door);
  }
}

void OfficeLayout::Builder::run() {
  // (1) Sizes. Outside 64-72 m x 40-44 m; the depth left between the two corridors is split
  // into the two block rows (8-14.5 m deep each).
  const double width = length(64.0, 72.0);
  const double depth = length(40.0, 44.0);
  const double wc = length(1.8, 2.4);  // corridor width
  const double ds = length(6.0, 8.0), dn = length(6.0, 8.0);
  const double rows = depth - 2 * kOuterWall - 5 * kInnerWall - ds - dn - 2 * wc;
  const double dm1 = snap(0.5 * rows + uniform(-1.0, 1.0));
  const double dm2 = rows - dm1;

  double y = kOuterWall;
  const double s0 = y, s1 = y + ds;
  y = s1 + kInnerWall;
  const double a0 = y, a1 = y + wc;
  y = a1 + kInnerWall;
  const double m10 = y, m11 = y + dm1;
  y = m11 + kInnerWall;
  const double m20 = y, m21 = y + dm2;
  y = m21 + kInnerWall;
  const double b0 = y, b1 = y + wc;
  y = b1 + kInnerWall;
  const double n0 = y, n1 = y + dn;
  const double top = n1 + kOuterWall;
  const double in0 = kOuterWall, in1 = width - kOuterWall;  // inside the outer walls
  out_.outline_ = {0.0, 0.0, width, top};

  // Cross corridors at both ends and 1 or 2 between; the blocks between them share what is left
  // in proportions drawn within +-15%.
  const int crossings = chance(0.5) ? 3 : 4;
  const int blocks = crossings - 1;
  const double block_total = (in1 - in0) - crossings * wc - 2.0 * blocks * kInnerWall;
  std::vector<double> weights;
  double weight_sum = 0.0;
  for (int k = 0; k < blocks; ++k) {
    weights.push_back(uniform(0.85, 1.15));
    weight_sum += weights.back();
  }
  std::vector<std::pair<double, double>> cross, block;
  double x = in0;
  double used = 0.0;
  for (int k = 0; k < blocks; ++k) {
    cross.push_back({x, x + wc});
    const double w = k + 1 < blocks
                         ? snap(block_total * weights[static_cast<std::size_t>(k)] / weight_sum)
                         : block_total - used;
    used += w;
    const double bx0 = x + wc + kInnerWall;
    block.push_back({bx0, bx0 + w});
    x = bx0 + w + kInnerWall;
  }
  cross.push_back({x, x + wc});

  // (3, the runs first so that doors can cut them) Outer walls, the corridors' long walls, the
  // walls between the block rows and the cross corridors' walls.
  const double ho = kOuterWall / 2.0, hi = kInnerWall / 2.0;
  addRun(true, ho, 0.0, width, kOuterWall);
  addRun(true, top - ho, 0.0, width, kOuterWall);
  addRun(false, ho, 0.0, top, kOuterWall);
  addRun(false, width - ho, 0.0, top, kOuterWall);
  const int run_sa = addRun(true, s1 + hi, ho, width - ho, kInnerWall);
  const int run_am = addRun(true, a1 + hi, ho, width - ho, kInnerWall);
  const int run_mb = addRun(true, b0 - hi, ho, width - ho, kInnerWall);
  const int run_bn = addRun(true, n0 - hi, ho, width - ho, kInnerWall);
  for (const auto& c : cross) {
    runs_[static_cast<std::size_t>(run_am)].gaps.push_back(c);
    runs_[static_cast<std::size_t>(run_mb)].gaps.push_back(c);
  }
  std::vector<int> cross_west(cross.size(), -1), cross_east(cross.size(), -1);
  for (std::size_t k = 0; k < cross.size(); ++k) {
    if (k > 0) cross_west[k] = addRun(false, cross[k].first - hi, a1 + hi, b0 - hi, kInnerWall);
    if (k + 1 < cross.size()) {
      cross_east[k] = addRun(false, cross[k].second + hi, a1 + hi, b0 - hi, kInnerWall);
    }
  }
  out_.corridors_.push_back({in0, a0, in1, a1});
  out_.corridors_.push_back({in0, b0, in1, b1});
  for (const auto& c : cross) out_.corridors_.push_back({c.first, a1, c.second, b0});
  // The mouths of the cross corridors stay free of corridor furniture.
  for (const auto& c : cross) {
    keep_free_.push_back({c.first - kDoorFrontSide, a0, c.second + kDoorFrontSide, a1});
    keep_free_.push_back({c.first - kDoorFrontSide, b0, c.second + kDoorFrontSide, b1});
  }

  // (2) The south band with the lobby 10-14 m wide within 6 m of the middle, the north band
  // with an open-plan office 12-18 m wide 4-12 m from either end.
  const double lobby_w = length(10.0, 14.0);
  const double lobby_x0 = snap(0.5 * (width - lobby_w) + uniform(-6.0, 6.0));
  std::vector<Slot> south = split(in0, lobby_x0 - kInnerWall, false);
  south.push_back({lobby_x0, lobby_x0 + lobby_w, RoomKind::kLobby});
  for (const Slot& s : split(lobby_x0 + lobby_w + kInnerWall, in1, false)) south.push_back(s);
  addRow({s0, s1, run_sa, kNorth}, south, false);

  const double open_w = length(12.0, 18.0);
  const double open_off = length(4.0, 12.0);
  const double open_x0 = chance(0.5) ? in0 + open_off : in1 - open_off - open_w;
  std::vector<Slot> north = split(in0, open_x0 - kInnerWall, false);
  north.push_back({open_x0, open_x0 + open_w, RoomKind::kOpenPlan});
  for (const Slot& s : split(open_x0 + open_w + kInnerWall, in1, false)) north.push_back(s);
  addRow({n0, n1, run_bn, kSouth}, north, false);

  // The blocks: two rows back to back, one of them an open-plan hall for half the seeds.
  const int hall = chance(0.5) ? pick(2 * blocks) : -1;
  for (int k = 0; k < blocks; ++k) {
    const auto [bx0, bx1] = block[static_cast<std::size_t>(k)];
    addRun(true, m11 + hi, bx0 - hi, bx1 + hi, kInnerWall);
    for (int r = 0; r < 2; ++r) {
      const Row row = r == 0 ? Row{m10, m11, run_am, kSouth} : Row{m20, m21, run_mb, kNorth};
      const std::vector<Slot> slots = hall == 2 * k + r
                                          ? std::vector<Slot>{{bx0, bx1, RoomKind::kOpenPlan}}
                                          : split(bx0, bx1, true);
      const std::size_t first = out_.rooms_.size();
      addRow(row, slots, true);
      // Block-end rooms: a door onto the cross corridor now and then.
      const std::size_t last = out_.rooms_.size() - 1;
      const auto k_index = static_cast<std::size_t>(k);
      const std::pair<std::size_t, int> ends[2] = {{first, cross_east[k_index]},
                                                   {last, cross_west[k_index + 1]}};
      for (const auto& [index, run] : ends) {
        Room& room = out_.rooms_[index];
        if (room.kind == RoomKind::kOpenPlan || !chance(0.5)) continue;
        const double w = length(0.9, 1.0);
        const double g0 = snap(uniform(row.y0 + 0.5, row.y1 - 0.5 - w));
        room.doors.push_back(addDoor(run, g0, g0 + w, false));
      }
    }
  }

  // (4) Furniture. The robot's start, the lobby's middle, keeps 1.5 m all round.
  std::size_t lobby = 0;
  for (std::size_t k = 0; k < out_.rooms_.size(); ++k) {
    if (out_.rooms_[k].kind == RoomKind::kLobby) lobby = k;
  }
  const Rect& lr = out_.rooms_[lobby].interior;
  const double start_x = snap(0.5 * (lr.x0 + lr.x1)), start_y = snap(0.5 * (lr.y0 + lr.y1));
  keep_free_.push_back({start_x - 1.5, start_y - 1.5, start_x + 1.5, start_y + 1.5});
  for (std::size_t k = 0; k < out_.rooms_.size(); ++k) {
    furnish(out_.rooms_[k], corridor_sides_[k]);
  }
  furnishCorridor(out_.corridors_[0], true);
  furnishCorridor(out_.corridors_[1], true);
  for (std::size_t k = 2; k < out_.corridors_.size(); ++k) {
    // Off the mouths, where the cross corridor has no walls.
    const Rect& c = out_.corridors_[k];
    const Rect walled{c.x0, c.y0 + kInnerWall + 0.5, c.x1, c.y1 - kInnerWall - 0.5};
    if (chance(0.5)) furnishCorridor(walled, false);
  }

  // (5)
  build(start_x, start_y);
}

// Whether `box` lies in `room` (free-standing pieces keep `aisle` from its walls), off the
// kept-free floor, and keeps the larger of the two aisles from every piece placed.
bool OfficeLayout::Builder::fits(const Rect& box, double aisle, const Rect& room) const {
  const double wall = aisle > kWallGap ? aisle : 0.0;
  if (box.x0 < room.x0 + wall || box.y0 < room.y0 + wall || box.x1 > room.x1 - wall ||
      box.y1 > room.y1 - wall) {
    return false;
  }
  for (const Rect& z : keep_free_) {
    if (overlaps(box, z)) return false;
  }
  for (const Placed& p : placed_) {
    if (overlaps(grown(box, std::max(aisle, p.aisle)), p.box)) return false;
  }
  return true;
}

// A piece `length` along the wall on `side` and `depth` into the room, starting `along` (m)
// from the wall's west or south end.
Rect OfficeLayout::Builder::againstWall(const Rect& r, Side side, double along, double len,
                                        double depth) {
  switch (side) {
    case kSouth:
      return {r.x0 + along, r.y0 + kWallGap, r.x0 + along + len, r.y0 + kWallGap + depth};
    case kNorth:
      return {r.x0 + along, r.y1 - kWallGap - depth, r.x0 + along + len, r.y1 - kWallGap};
    case kWest:
      return {r.x0 + kWallGap, r.y0 + along, r.x0 + kWallGap + depth, r.y0 + along + len};
    case kEast:
    default:
      return {r.x1 - kWallGap - depth, r.y0 + along, r.x1 - kWallGap, r.y0 + along + len};
  }
}

bool OfficeLayout::Builder::wallBox(const Rect& r, Side side, double len, double depth,
                                    Item::Kind kind) {
  const double span = (side == kSouth || side == kNorth) ? r.width() : r.height();
  if (span < len + 2 * kWallGap) return false;
  for (int t = 0; t < kTries; ++t) {
    const Rect box =
        againstWall(r, side, snap(uniform(kWallGap, span - len - kWallGap)), len, depth);
    if (!fits(box, kWallGap, r)) continue;
    place(box, kWallGap);
    items_.push_back({kind, box});
    return true;
  }
  return false;
}

bool OfficeLayout::Builder::wallTable(const Rect& r, Side side, double len, double depth) {
  return wallBox(r, side, len, depth, Item::kTable);
}

// nx x ny tables of length x depth pushed together (a desk cluster, an island), free-standing.
bool OfficeLayout::Builder::freeTables(const Rect& r, double len, double depth, int nx, int ny,
                                       double aisle) {
  const bool along_x = chance(0.5);
  const double w = along_x ? nx * len : ny * depth, h = along_x ? ny * depth : nx * len;
  if (r.width() < w + 2 * aisle || r.height() < h + 2 * aisle) return false;
  for (int t = 0; t < kTries; ++t) {
    const double x = snap(uniform(r.x0 + aisle, r.x1 - aisle - w));
    const double y = snap(uniform(r.y0 + aisle, r.y1 - aisle - h));
    const Rect box{x, y, x + w, y + h};
    if (!fits(box, aisle, r)) continue;
    place(box, aisle);
    const double tw = along_x ? len : depth, th = along_x ? depth : len;
    const int cols = along_x ? nx : ny, rows = along_x ? ny : nx;
    for (int j = 0; j < rows; ++j) {
      for (int i = 0; i < cols; ++i) {
        items_.push_back(
            {Item::kTable, {x + i * tw, y + j * th, x + (i + 1) * tw, y + (j + 1) * th}});
      }
    }
    return true;
  }
  return false;
}

// A cart or a crate standing at an angle of 10-80 degrees.
bool OfficeLayout::Builder::freeRotatedBox(const Rect& r, double len, double wid, double aisle) {
  const double yaw = uniform(10.0, 80.0) * M_PI / 180.0 * (chance(0.5) ? 1.0 : -1.0);
  const double c = std::abs(std::cos(yaw)), s = std::abs(std::sin(yaw));
  const double hx = 0.5 * (c * len + s * wid), hy = 0.5 * (s * len + c * wid);
  if (r.width() < 2 * (hx + aisle) || r.height() < 2 * (hy + aisle)) return false;
  for (int t = 0; t < kTries; ++t) {
    const double cx = uniform(r.x0 + aisle + hx, r.x1 - aisle - hx);
    const double cy = uniform(r.y0 + aisle + hy, r.y1 - aisle - hy);
    const Rect box{cx - hx, cy - hy, cx + hx, cy + hy};
    if (!fits(box, aisle, r)) continue;
    place(box, aisle);
    Item item{Item::kRotatedBox, box};
    item.length = len;
    item.width = wid;
    item.yaw = yaw;
    items_.push_back(item);
    return true;
  }
  return false;
}

// A waste bin (0.15 m radius) against a wall.
bool OfficeLayout::Builder::wallBin(const Rect& r) {
  return wallBox(r, randomSide(), 0.3, 0.3, Item::kRound);
}

void OfficeLayout::Builder::furnish(const Room& room, Side corridor_side) {
  const Rect& r = room.interior;
  const Side back = corridor_side == kNorth ? kSouth : kNorth;
  const Side ends[2] = {kWest, kEast};
  switch (room.kind) {
    case RoomKind::kOffice: {
      const int desks = r.width() >= 4.0 ? 2 : 1;
      for (int k = 0; k < desks; ++k) wallTable(r, back, length(1.4, 1.6), length(0.7, 0.8));
      if (chance(0.5)) wallTable(r, ends[pick(2)], 1.6, 0.8);
      if (chance(0.8)) wallBox(r, randomSide(), length(0.8, 1.2), length(0.4, 0.5), Item::kBox);
      if (chance(0.5)) wallBin(r);
      if (chance(0.4)) freeRotatedBox(r, 0.6, 0.45, 0.8);
      break;
    }
    case RoomKind::kMeeting: {
      const bool long_room = std::max(r.width(), r.height()) >= 6.5;
      freeTables(r, 1.6, 0.8, long_room ? 2 : 1, 2, 1.0);
      if (chance(0.7)) wallBox(r, randomSide(), length(1.2, 1.8), 0.45, Item::kBox);
      if (chance(0.4)) wallBox(r, randomSide(), 1.5, 0.1, Item::kBox);  // whiteboard
      break;
    }
    case RoomKind::kLab: {
      const int along = 4 + pick(4);
      for (int k = 0; k < along; ++k) wallTable(r, randomSide(), 1.6, 0.8);
      const int islands = r.width() * r.height() > 60.0 ? 2 : 1;
      for (int k = 0; k < islands; ++k) freeTables(r, 1.6, 0.8, 1, 2, 1.1);
      if (chance(0.8)) wallBox(r, randomSide(), 1.0, 0.9, Item::kBox);  // equipment rack
      if (chance(0.7)) freeRotatedBox(r, 0.6, 0.4, 0.8);                // cart
      if (chance(0.5)) wallBin(r);
      if (chance(0.3)) {
        // A pillar half in the back wall, off the door fronts.
        const double x = snap(uniform(r.x0 + 1.0, r.x1 - 1.0));
        const double wy = back == kSouth ? r.y0 : r.y1;
        const Rect box{x - 0.25, wy - 0.25, x + 0.25, wy + 0.25};
        bool clear = true;
        for (const Rect& z : keep_free_) clear = clear && !overlaps(box, z);
        for (const Placed& p : placed_) clear = clear && !overlaps(box, p.box);
        if (clear) {
          place(box, kWallGap);
          items_.push_back({Item::kRound, box});
        }
      }
      break;
    }
    case RoomKind::kStorage: {
      // Shelves 0.5 m deep along the long walls, a double shelf down the middle when the room
      // leaves 1.2 m aisles either side of it, a crate or two.
      const bool long_x = r.width() >= r.height();
      const double span = long_x ? r.width() : r.height();
      const double across = long_x ? r.height() : r.width();
      const Side sides[2] = {long_x ? kSouth : kWest, long_x ? kNorth : kEast};
      for (const Side s : sides) wallBox(r, s, snap(span * uniform(0.4, 0.75)), 0.5, Item::kBox);
      if (across >= 4.4) {
        const double len = snap(span * uniform(0.4, 0.6));
        const double w = long_x ? len : 1.0, h = long_x ? 1.0 : len;
        for (int t = 0; t < kTries; ++t) {
          const double x = snap(uniform(r.x0 + 1.2, r.x1 - 1.2 - w));
          const double y = snap(uniform(r.y0 + 1.2, r.y1 - 1.2 - h));
          const Rect box{x, y, x + w, y + h};
          if (!fits(box, 1.2, r)) continue;
          place(box, 1.2);
          items_.push_back({Item::kBox, box});
          break;
        }
      }
      const int crates = pick(3);
      for (int k = 0; k < crates; ++k) freeRotatedBox(r, 0.8, 0.6, 0.8);
      break;
    }
    case RoomKind::kOpenPlan:
      furnishOpenPlan(r, corridor_side);
      break;
    case RoomKind::kLobby: {
      wallBox(r, back, 2.4, 0.8, Item::kBox);  // reception desk
      for (int k = 0; k < 2; ++k) {
        // Pillars, 0.5 m square, free-standing.
        for (int t = 0; t < kTries; ++t) {
          const double x = snap(uniform(r.x0 + 1.5, r.x1 - 2.0));
          const double y = snap(uniform(r.y0 + 1.5, r.y1 - 2.0));
          const Rect box{x, y, x + 0.5, y + 0.5};
          if (!fits(box, 0.8, r)) continue;
          place(box, 0.8);
          items_.push_back({Item::kBox, box});
          break;
        }
      }
      const int tables = 2 + pick(2);
      for (int k = 0; k < tables; ++k) freeTables(r, 0.8, 0.8, 1, 1, 0.9);
      wallBox(r, ends[pick(2)], 1.6, 0.45, Item::kBox);  // a bench
      break;
    }
  }
}

// Pillars on a grid 5.5-7 m apart (round or square for the whole area), desk clusters of four
// tables with 1.2 m aisles, cabinets along the walls, a cart or two.
void OfficeLayout::Builder::furnishOpenPlan(const Rect& r, Side corridor_side) {
  const double spacing = length(5.5, 7.0);
  const bool round = chance(0.5);
  const int nx = std::max(1, static_cast<int>((r.width() - 3.0) / spacing) + 1);
  const int ny = std::max(1, static_cast<int>((r.height() - 3.0) / spacing) + 1);
  const double gx = r.x0 + 0.5 * (r.width() - (nx - 1) * spacing);
  const double gy = r.y0 + 0.5 * (r.height() - (ny - 1) * spacing);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double cx = snap(gx + i * spacing), cy = snap(gy + j * spacing);
      const double h = round ? 0.25 : 0.225;
      const Rect box{cx - h, cy - h, cx + h, cy + h};
      if (!fits(box, 0.6, r)) continue;
      place(box, 0.6);
      items_.push_back({round ? Item::kRound : Item::kBox, box});
    }
  }
  const int clusters = static_cast<int>(r.width() * r.height() / 30.0);
  for (int k = 0; k < clusters; ++k) freeTables(r, 1.6, 0.8, 2, 2, 1.2);
  const Side back = corridor_side == kNorth ? kSouth : kNorth;
  const int cabinets = 2 + pick(3);
  for (int k = 0; k < cabinets; ++k) {
    wallBox(r, chance(0.5) ? back : static_cast<Side>(kWest + pick(2)), length(0.8, 1.6), 0.45,
            Item::kBox);
  }
  const int carts = 1 + pick(2);
  for (int k = 0; k < carts; ++k) freeRotatedBox(r, 0.6, 0.4, 0.8);
}

// Radiators and fire hose boxes on a corridor's long walls.
void OfficeLayout::Builder::furnishCorridor(const Rect& r, bool along_x) {
  const int n = 1 + pick(3);
  for (int k = 0; k < n; ++k) {
    const Side side = along_x ? static_cast<Side>(pick(2)) : static_cast<Side>(kWest + pick(2));
    if (chance(0.6)) {
      wallBox(r, side, length(1.0, 1.4), 0.2, Item::kBox);  // radiator
    } else {
      wallBox(r, side, 0.6, 0.3, Item::kBox);  // hose box
    }
  }
}

// Draws the walls and furniture into the world, everything moved by (-shift_x, -shift_y).
void OfficeLayout::Builder::build(double shift_x, double shift_y) {
  auto move = [&](Rect& r) {
    r.x0 -= shift_x;
    r.x1 -= shift_x;
    r.y0 -= shift_y;
    r.y1 -= shift_y;
  };
  World& w = out_.world_;
  w.setName("office");
  auto box = [&](Rect r) {
    move(r);
    w.addPolyline({r.x0, r.y0, r.x1, r.y0, r.x1, r.y1, r.x0, r.y1}, true);
  };
  for (WallRun& run : runs_) {
    std::sort(run.gaps.begin(), run.gaps.end());
    double from = run.a0;
    for (const auto& [g0, g1] : run.gaps) {
      if (g0 > from) box(run.piece(from, g0));
      from = std::max(from, g1);
    }
    if (run.a1 > from) box(run.piece(from, run.a1));
  }
  for (const Item& item : items_) {
    Rect r = item.box;
    switch (item.kind) {
      case Item::kBox:
        box(r);
        break;
      case Item::kTable:
        move(r);
        addTable(w, r.x0, r.y0, r.width(), r.height());
        break;
      case Item::kRotatedBox:
        move(r);
        addRotatedBox(w, 0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), item.length, item.width,
                      item.yaw);
        break;
      case Item::kRound:
        move(r);
        w.addCircle({0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), 0.5 * r.width()});
        break;
    }
  }
  move(out_.outline_);
  for (Rect& c : out_.corridors_) move(c);
  for (Room& room : out_.rooms_) move(room.interior);
  for (Door& d : out_.doors_) move(d.gap);
}

World World::office(uint64_t seed) { return OfficeLayout(seed).world(); }

}  // namespace lidarmap::sim
