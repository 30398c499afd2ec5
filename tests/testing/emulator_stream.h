#pragma once

#include <chrono>
#include <string>
#include <vector>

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

}  // namespace lidarmap::testing
