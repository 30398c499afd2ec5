#pragma once

// New map edits on what a finished session left: its last snapshot with the edits applied to its
// raw map, the poses moved into the new frame and the costmap of the edited map alone.

#include <memory>

#include "common/result.h"
#include "costmap/costmap_params.h"
#include "edit/map_edits.h"
#include "session/snapshot.h"

namespace lidarmap::session {

// `last` with `edits` (null or empty: none) instead of the ones it was made with: the map is the
// raw map (last.raw_map, or last.map without edits) edited; pose, trajectory, footprint,
// particles and objects move from the old edited frame to the new one; the costmap is that of
// the edited map with its keepout zones occupied, under `params` (costmapForStaticMap: no
// obstacles, the session is over). Fails without a map.
Result<std::shared_ptr<Snapshot>> reeditSnapshot(const Snapshot& last,
                                                 std::shared_ptr<const edit::MapEdits> edits,
                                                 const costmap::CostmapParams& params);

}  // namespace lidarmap::session
