// The built-in worlds. All are in metres with the origin in free space; the default robot pose is
// the origin, heading +x.

#include <cmath>
#include <stdexcept>

#include "sim/furniture.h"
#include "sim/world.h"

namespace lidarmap::sim {
namespace {

// The automatic control lab and its corridor.
//
// Lab room: inside x in [-2, 8], y in [-3.5, 3.5] (10 m x 7 m). Its north wall is 0.2 m thick;
// the corridor runs along it, x in [-9, 16], y in [3.7, 5.7] (25 m x 2 m), closed at both ends.
// The lab's doorway is 0.9 m wide, x in [5.0, 5.9] in the north wall, with jambs. The corridor
// has door recesses (0.9 m wide, 0.25 m deep) of the neighbouring rooms on both sides, a
// radiator and a hose box. In the lab: a row of three tables along the south wall, a double
// table island west of centre, a single table east of centre, a table along the east wall,
// cabinets along the west and north walls, a box in the north-east corner, a cart standing at
// an angle, a waste bin and a pillar half in the east wall.
World makeLab() {
  World w;
  w.setName("lab");
  // One closed outline: corridor south face, the doorway jambs, the lab's walls, the corridor's
  // east end, north face (with recesses) and west end.
  w.addPolyline({-9.0, 3.7,  -7.0, 3.7,  -7.0, 3.45, -6.1, 3.45, -6.1, 3.7, 5.0,  3.7, 5.0,
                 3.5,  -2.0, 3.5,  -2.0, -3.5, 8.0,  -3.5, 8.0,  3.5,  5.9, 3.5,  5.9, 3.7,
                 11.0, 3.7,  11.0, 3.45, 11.9, 3.45, 11.9, 3.7,  16.0, 3.7, 16.0, 5.7, 10.4,
                 5.7,  10.4, 5.95, 9.5,  5.95, 9.5,  5.7,  1.4,  5.7,  1.4, 5.95, 0.5, 5.95,
                 0.5,  5.7,  -5.1, 5.7,  -5.1, 5.95, -6.0, 5.95, -6.0, 5.7, -9.0, 5.7},
                true);
  // Corridor furniture.
  w.addRectangle(-3.5, 5.45, 1.2, 0.25);  // radiator
  w.addRectangle(13.0, 5.3, 0.6, 0.4);    // fire hose box

  // Tables, 1.6 m x 0.8 m (legs only).
  addTable(w, -1.5, -3.4, 1.6, 0.8);  // south row
  addTable(w, 0.5, -3.4, 1.6, 0.8);
  addTable(w, 2.5, -3.4, 1.6, 0.8);
  addTable(w, 1.0, -0.8, 1.6, 0.8);  // island, two tables back to back
  addTable(w, 1.0, 0.0, 1.6, 0.8);
  addTable(w, 3.8, -0.4, 1.6, 0.8);  // single table east of centre
  addTable(w, 6.9, -2.2, 0.8, 1.6);  // along the east wall

  // Solid furniture.
  w.addRectangle(-2.0, 0.8, 0.5, 1.6);  // west wall cabinet
  w.addRectangle(-0.5, 3.0, 2.0, 0.5);  // north wall cabinets
  w.addRectangle(6.8, 2.4, 1.0, 0.9);   // north-east corner box (equipment rack)
  addRotatedBox(w, 5.0, -2.9, 0.6, 0.4, 25.0 * M_PI / 180.0);  // cart
  w.addCircle({-1.6, -2.2, 0.15});                             // waste bin
  w.addCircle({8.0, 1.0, 0.25});                               // pillar, half in the east wall
  return w;
}

// A rectangular ring corridor 2 m wide around a 30 m x 12 m block: the robot starts in the
// middle of the south leg. Plain walls and nothing else: the hard case for scan matching.
World makeCorridor() {
  World w;
  w.setName("corridor");
  w.addRectangle(-17.0, -1.0, 34.0, 16.0);  // outer wall
  w.addRectangle(-15.0, 1.0, 30.0, 12.0);   // the block
  return w;
}

// A rectangular ring corridor 2 m wide around a 62 m x 14 m block (outside 66 m x 18 m): the
// robot starts in the middle of the south leg. Its centre line is a 64 m x 16 m rectangle: along
// the middle 26 m of a long leg both end walls are more than 20 m (the LMS100's range) away, and
// the scanner sees two parallel lines only. Bare walls, no door recess, nothing else.
World makeLoop() {
  World w;
  w.setName("loop");
  w.addRectangle(-33.0, -1.0, 66.0, 18.0);  // outer wall
  w.addRectangle(-31.0, 1.0, 62.0, 14.0);   // the block
  return w;
}

// One flat wall 20 m long, 1 m ahead of the origin (perpendicular to +x).
World makeWall() {
  World w;
  w.setName("wall");
  w.addSegment({1.0, -10.0, 1.0, 10.0});
  return w;
}

// A plain 8 m x 6 m room centred on the origin.
World makeRoom() {
  World w;
  w.setName("room");
  w.addRectangle(-4.0, -3.0, 8.0, 6.0);
  return w;
}

}  // namespace

std::vector<std::string> World::builtinNames() {
  return {"lab", "corridor", "wall", "room", "office", "loop"};
}

World World::builtin(const std::string& name) {
  if (name == "lab") return makeLab();
  if (name == "corridor") return makeCorridor();
  if (name == "wall") return makeWall();
  if (name == "room") return makeRoom();
  if (name == "office") return office(1);
  if (name == "loop") return makeLoop();
  std::string known;
  for (const std::string& n : builtinNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown world '" + name + "' (built-in worlds: " + known + ")");
}

World World::fromSpec(const std::string& spec) {
  for (const std::string& n : builtinNames()) {
    if (n == spec) return builtin(spec);
  }
  return fromMapFile(spec);
}

}  // namespace lidarmap::sim
