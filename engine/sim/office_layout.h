#pragma once

#include <cstdint>
#include <vector>

#include "sim/world.h"

namespace lidarmap::sim {

// A procedural office building, drawn from a seed: the floor plan (rooms, corridors, doors) and
// the World built from it. World::office(seed) is OfficeLayout(seed).world().
//
// The plan: two corridors run the length of the building (x), joined by cross corridors at both
// ends and one or two in between, so that the corridors form two or three loops. Rooms line the
// outer walls south and north of the corridors and fill the blocks between the cross corridors
// in two rows, each opening onto its corridor by a door 0.9-1.0 m wide; rooms wider than 6 m
// often have a second door, some neighbours a door between them, and block-end rooms a door
// onto the cross corridor. A lobby on the south side (where the robot starts), an open-plan
// office on the north side and, for some seeds, an open-plan hall in a block are open to their
// corridor between pillars. Walls are solid with two faces: 0.15 m inside, 0.30 m outside.
// Furniture is tables on 40 mm legs, cabinets, shelves and racks (rectangles), carts standing
// at an angle, bins and pillars; it keeps 1.4 m in front of every door free, and free-standing
// pieces keep an aisle of 0.6-1.2 m. Everything is in metres, with the origin in the lobby.
// Deterministic: the same seed gives the same segments and circles, bit for bit (the draws come
// from std::mt19937_64, whose output the standard fixes, not from the library's distributions).
class OfficeLayout {
 public:
  struct Rect {
    double x0, y0, x1, y1;  // m, x0 < x1 and y0 < y1
    double width() const { return x1 - x0; }
    double height() const { return y1 - y0; }
  };
  enum class RoomKind { kOffice, kMeeting, kLab, kStorage, kOpenPlan, kLobby };
  // A gap in a wall, as a rectangle through the wall's thickness (one side of it is the wall's
  // face in the room, the other the face on the far side).
  struct Door {
    Rect gap;
    bool open_plan = false;  // a wide opening between pillars rather than a door
  };
  struct Room {
    Rect interior;  // between the faces of its walls
    RoomKind kind;
    std::vector<int> doors;  // indices into doors()
  };

  explicit OfficeLayout(uint64_t seed);

  uint64_t seed() const { return seed_; }
  // The outer faces of the building's outer walls.
  const Rect& outline() const { return outline_; }
  // The corridors' floors (the cross corridors between the two long ones).
  const std::vector<Rect>& corridors() const { return corridors_; }
  const std::vector<Room>& rooms() const { return rooms_; }
  const std::vector<Door>& doors() const { return doors_; }
  // The world: walls, pillars and furniture, named "office".
  const World& world() const { return world_; }

 private:
  class Builder;
  uint64_t seed_;
  Rect outline_{};
  std::vector<Rect> corridors_;
  std::vector<Room> rooms_;
  std::vector<Door> doors_;
  World world_;
};

}  // namespace lidarmap::sim
