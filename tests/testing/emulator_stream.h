#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "io/recording.h"
#include "sensor/lms100_client.h"
#include "sensor/lms100_emulator.h"

namespace lidarmap::testing {

// Streams n scans from the emulator (as fast as it can) through the real client.
inline std::vector<sensor::ReceivedScan> streamFromEmulator(std::size_t n, const std::string& world = "lab") {
  sensor::EmulatorOptions eo;
  eo.port = 0;
  eo.speed = 0;
  eo.world = world;
  sensor::Lms100Emulator emu(eo);
  if (!emu.start()) return {};
  sensor::ClientOptions co;
  co.port = emu.port();
  sensor::Lms100Client c(co);
  c.start();
  std::vector<sensor::ReceivedScan> out;
  for (int i = 0; i < 2000 && out.size() < n; ++i) {
    if (auto s = c.nextScan(std::chrono::milliseconds(50))) out.push_back(std::move(*s));
  }
  c.stop();
  return out;
}

// A recording in memory of those scans with their telegrams (and arrival times, when asked).
inline io::Recording recordingOf(const std::vector<sensor::ReceivedScan>& scans, bool host_stamps) {
  io::Recording rec;
  for (const auto& s : scans) {
    io::RecordedScan r;
    r.scan = s.scan;
    r.raw_telegram = s.raw;
    if (host_stamps) r.host_stamp = s.host_receive;
    rec.scans.push_back(std::move(r));
  }
  return rec;
}

}  // namespace lidarmap::testing
