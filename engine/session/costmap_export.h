#pragma once

// Costmap files from what viewers hold (CostmapImages), and the costmap of a map file alone.

#include <memory>
#include <string>

#include "common/progress.h"
#include "common/result.h"
#include "costmap/costmap_2d.h"
#include "costmap/costmap_params.h"
#include "io/map_file.h"
#include "session/cost_image.h"

namespace lidarmap::session {

// The grid of an image (same cells, size, resolution and origin).
costmap::Costmap2D costmapFromImage(const CostImage& image);

// Writes every layer `images` has as <name>.pgm + <name>.yaml (costmap/costmap_file.h: raw
// costs, `mode: raw`) and a colour <name>.png into `directory` (created when missing), for the
// names static, obstacle, inflation and master. Each file is written under a temporary name
// and renamed into place, all of them together at the end: a failure or a cancel leaves none of
// the new files. `progress` hears the fraction done after each layer is encoded (the first 40 %)
// and for each MiB written; when it returns false the temporary files are removed and the status
// is cancelled(). Fails naming the file, or when there is no layer at all.
Status exportCostmapImages(const CostmapImages& images, const std::string& directory,
                           const ProgressCallback& progress = {});

// The costmap that `params` make of `map` as their static map, with no scans: the static layer
// takes the map, the inflation layer inflates its lethal cells (the obstacle layer stays empty).
// Updated once, at the map's centre. Fails for a map the static layer rejects or bad params.
Result<std::shared_ptr<const CostmapImages>> costmapForStaticMap(
    const costmap::CostmapParams& params, const io::OccupancyMap& map);

}  // namespace lidarmap::session
