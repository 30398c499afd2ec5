#pragma once

// Measurements as CSV, one line per measurement after a header:
//
//   id,kind,value,unit,sigma,uncertainty_k,k,points
//   1,distance,7.950000,m,0.036056,0.072111,2,-3.975000 0.025000;3.975000 0.025000
//
// value, sigma and uncertainty_k (U = k sigma) are in `unit`: metres for distance and polyline,
// degrees for an angle. `points` lists the map-frame points (m) as "x y" pairs separated by ';'
// (no commas, so the field needs no quoting). Numbers use '.' whatever the locale.
// Reading takes the kind and the points (the values are recomputed from them), checks the
// header and every field, and names the line of the first problem.

#include <string>
#include <vector>

#include "common/result.h"
#include "measure/measurement.h"

namespace lidarmap::measure {

struct NumberedMeasurement {
  int id = 0;  // shown to the user; any integer
  Measurement measurement;
};

// The whole file's text.
Result<std::string> formatMeasurementsCsv(const std::vector<NumberedMeasurement>& items,
                                          const UncertaintyModel& model);
// Writes the file under a temporary name next to `path`, syncs it and renames it into place.
Status writeMeasurementsCsv(const std::string& path, const std::vector<NumberedMeasurement>& items,
                            const UncertaintyModel& model);

Result<std::vector<NumberedMeasurement>> parseMeasurementsCsv(const std::string& text);
Result<std::vector<NumberedMeasurement>> readMeasurementsCsv(const std::string& path);

}  // namespace lidarmap::measure
