#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lidarmap::sim {

// A wall or any straight obstacle edge, in world metres.
struct Segment {
  double x0, y0, x1, y1;
};

// A round obstacle (table leg, pillar, a person's legs), in world metres.
struct Circle {
  double cx, cy, r;
};

struct Bounds {
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
};

// A static 2D world the simulator casts beams into: line segments and circles, optionally an
// occupancy raster loaded from a map_server map (occupied pixels are solid squares).
class World {
 public:
  World();
  ~World();
  World(const World&);
  World& operator=(const World&);
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  void addSegment(const Segment& s);
  void addCircle(const Circle& c);
  // Adds a closed or open polyline as segments; xy holds x0,y0,x1,y1,...
  void addPolyline(const std::vector<double>& xy, bool closed);
  // Adds an axis-aligned rectangle outline (e.g. a room, a box) of the given corner and size.
  void addRectangle(double x, double y, double w, double h);

  const std::vector<Segment>& segments() const { return segments_; }
  const std::vector<Circle>& circles() const { return circles_; }
  Bounds bounds() const;
  // Whether occupied cells of a map_server map are part of the world (fromMapFile).
  bool hasRaster() const { return raster_ != nullptr; }
  const std::string& name() const { return name_; }
  void setName(std::string n) { name_ = std::move(n); }

  // Distance in metres from (ox, oy) along the unit direction (dx, dy) to the first surface, or
  // +infinity when nothing is hit within max_range. Extra circles (moving people) are tested too.
  double raycast(double ox, double oy, double dx, double dy, double max_range,
                 const std::vector<Circle>& extra = {}) const;

  // Built-in worlds: "lab" (the automatic control lab with tables on 40 mm legs and a doorway to
  // its corridor), "corridor" (a long, featureless corridor loop), "wall" (one flat wall 1 m in
  // front of the origin, for the RMSE test), "room" (a plain 8 m x 6 m room), "office"
  // (office(1)) and "loop" (a bare ring corridor 2 m wide with legs of 66 m and 18 m outside).
  static std::vector<std::string> builtinNames();
  // Throws std::invalid_argument naming the known worlds when `name` is unknown.
  static World builtin(const std::string& name);
  // A procedural office building of 64-72 m x 40-44 m drawn from `seed`, named "office"; see
  // OfficeLayout (office_layout.h), which also gives its rooms and doors.
  static World office(uint64_t seed);
  // Loads a map_server map (yaml + pgm/png) and uses its occupied cells as solid squares.
  // Throws std::runtime_error with a readable message on a bad file.
  static World fromMapFile(const std::string& yaml_path);
  // builtin(name) when `spec` names a built-in world, else fromMapFile(spec).
  static World fromSpec(const std::string& spec);

 private:
  // Reads the raster (occupied and unknown pixels) to build its distance transform.
  friend class ClearanceGrid;
  struct Raster;
  // Uniform-grid index over segments_ and circles_, built on the first raycast after a change
  // and shared (immutable) between copies; raycast() may run on several threads at once.
  struct Index;
  std::shared_ptr<const Index> index() const;

  std::string name_;
  std::vector<Segment> segments_;
  std::vector<Circle> circles_;
  std::unique_ptr<Raster> raster_;
  mutable std::shared_ptr<const Index> index_;
};

}  // namespace lidarmap::sim
