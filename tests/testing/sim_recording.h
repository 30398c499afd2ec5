#pragma once

#include <memory>

#include "io/recording.h"
#include "sim/simulated_scanner.h"

namespace lidarmap::testing {

// `seconds` of the simulated lab tour at 50 Hz, with ground truth and odometry, in memory.
inline std::shared_ptr<io::Recording> labRecording(double seconds) {
  sim::SimulatedScanner scanner(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
  const sim::BeamGeometry g;
  auto rec = std::make_shared<io::Recording>();
  rec->format = "memory";
  rec->path = "simulated lab";
  const auto n = static_cast<uint64_t>(seconds / g.scan_period) + 1;
  for (uint64_t k = 0; k < n; ++k) {
    sim::SimulatedScan s = scanner.scan(k, g);
    io::RecordedScan r;
    r.scan = std::move(s.scan);
    r.truth = s.truth;
    r.odometry = s.odometry;
    rec->scans.push_back(std::move(r));
  }
  return rec;
}

}  // namespace lidarmap::testing
