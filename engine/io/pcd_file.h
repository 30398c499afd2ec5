#pragma once

#include <string>

#include "common/progress.h"
#include "common/result.h"
#include "geometry/point_cloud.h"

namespace lidarmap::io {

// Point clouds as PCD files (PCL's format, version 0.7), written and read through PCL
// (pcd_file.cpp is the only file that includes PCL headers).
//
// Fields: x y z intensity time, all float32 (m, m, m, RSSI, s since the first scan), one
// record per point, unorganized (HEIGHT 1), VIEWPOINT at the origin. Binary data; the file is
// written under a temporary name and renamed into place. `progress` hears the fraction done
// after each chunk of points packed (the first 30 %) and each MiB written; when it returns false
// the temporary file is removed, nothing appears at `path` and the status is cancelled().
Status writePcd(const std::string& path, const PointCloud& cloud,
                const ProgressCallback& progress = {});

// Reads a PCD file (ASCII, binary or binary_compressed) with at least float fields x, y and z;
// intensity and time are read when present (0 otherwise). The cloud's counters stay 0.
Result<PointCloud> readPcd(const std::string& path);

}  // namespace lidarmap::io
