#include "session/edited_snapshot.h"

#include "costmap/static_layer.h"
#include "edit/apply_edits.h"
#include "session/costmap_export.h"

namespace lidarmap::session {

Result<std::shared_ptr<Snapshot>> reeditSnapshot(const Snapshot& last,
                                                 std::shared_ptr<const edit::MapEdits> edits,
                                                 const costmap::CostmapParams& params) {
  using R = Result<std::shared_ptr<Snapshot>>;
  const std::shared_ptr<const MapImage> raw = last.raw_map ? last.raw_map : last.map;
  if (!raw) return R::failure("there is no map to edit");
  auto next = std::make_shared<Snapshot>(last);
  ++next->version;
  const Pose2D old_frame = last.edits ? last.edits->frame : Pose2D{};
  Pose2D frame;
  io::OccupancyMap costmap_map;
  if (!edits || edits->empty()) {
    next->map = raw;
    next->raw_map = nullptr;
    next->edits = nullptr;
    costmap_map = toOccupancyMap(*raw);
  } else {
    auto e = edit::applyEdits(toOccupancyMap(*raw), *edits);
    if (!e) return R::failure(e.error());
    auto edited = std::make_shared<const edit::EditedMap>(std::move(e).value());
    frame = edited->frame;
    next->map = std::make_shared<const MapImage>(MapImage::fromOccupancyMap(edited->map, raw->revision));
    next->raw_map = raw;
    next->edits = edited;
    costmap_map = edit::withKeepoutOccupied(*edited);
  }
  // Old edited frame -> raw -> new edited frame.
  const Pose2D delta = frame.compose(old_frame.inverse());
  const auto move = [&delta](Pose2D p) { return delta.compose(p); };
  next->pose = move(last.pose);
  auto path = std::make_shared<std::vector<Pose2D>>(*last.trajectory);
  for (Pose2D& p : *path) p = move(p);
  next->trajectory = std::move(path);
  if (last.particles) {
    auto particles = std::make_shared<std::vector<Pose2D>>(*last.particles);
    for (Pose2D& p : *particles) p = move(p);
    next->particles = std::move(particles);
  }
  if (last.footprint) {
    auto footprint = std::make_shared<std::vector<costmap::Point2D>>(*last.footprint);
    for (costmap::Point2D& q : *footprint) delta.transformPoint(q.x, q.y, q.x, q.y);
    next->footprint = std::move(footprint);
  }
  if (last.objects) {
    auto objects = std::make_shared<std::vector<SeenObject>>(*last.objects);
    for (SeenObject& o : *objects) delta.transformPoint(o.x, o.y, o.x, o.y);
    next->objects = std::move(objects);
  }
  auto costmap = costmapForStaticMap(params, costmap::trinaryMap(std::move(costmap_map)));
  next->costmap = costmap ? costmap.value() : nullptr;
  return R(std::move(next));
}

}  // namespace lidarmap::session
