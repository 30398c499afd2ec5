#pragma once

#include <memory>
#include <string>

#include "io/recording.h"
#include "io/recording_io.h"
#include "sim/simulated_scanner.h"

namespace lidarmap::testing {

// What a simulated test recording carries besides the scans.
struct SimRecordingOptions {
  bool truth = true;          // the ground-truth pose per scan
  bool odometry = true;       // the simulated wheel odometry per scan
  double stamp_offset = 0.0;  // added to every scan's stamp (1.7e9: a host clock)
  sim::SimOptions sim;        // noise, seed, ...
};

// `seconds` of the built-in `world`'s tour at 50 Hz (its built-in robot path), in memory.
inline std::shared_ptr<io::Recording> simulatedRecording(const std::string& world, double seconds,
                                                         const SimRecordingOptions& o = {}) {
  sim::SimulatedScanner scanner(sim::World::builtin(world), sim::RobotPath::builtinFor(world), o.sim);
  const sim::BeamGeometry g;
  auto rec = std::make_shared<io::Recording>();
  rec->format = "memory";
  rec->path = "simulated " + world;
  const auto n = static_cast<uint64_t>(seconds / g.scan_period) + 1;
  for (uint64_t k = 0; k < n; ++k) {
    sim::SimulatedScan s = scanner.scan(k, g);
    io::RecordedScan r;
    r.scan = std::move(s.scan);
    r.scan.stamp += o.stamp_offset;
    if (o.truth) r.truth = s.truth;
    if (o.odometry) r.odometry = s.odometry;
    rec->scans.push_back(std::move(r));
  }
  return rec;
}

// The same written as a ROS 1 bag at `path`; false when it could not be written.
inline bool writeSimulatedBag(const std::string& path, const std::string& world, double seconds,
                              SimRecordingOptions o = {}) {
  if (o.stamp_offset == 0.0) o.stamp_offset = 1.7e9;  // bags carry host-clock stamps
  return io::writeRosBag(*simulatedRecording(world, seconds, o), path).ok();
}

// `seconds` of the simulated lab tour at 50 Hz, with ground truth and odometry, in memory.
inline std::shared_ptr<io::Recording> labRecording(double seconds) {
  auto rec = simulatedRecording("lab", seconds);
  rec->path = "simulated lab";
  return rec;
}

}  // namespace lidarmap::testing
