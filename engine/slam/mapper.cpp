#include "slam/mapper.h"

namespace lidarmap::slam {

std::string formatCounters(const MapperCounters& counters) {
  std::string out;
  for (const MapperCounter& c : counters) {
    if (!out.empty()) out += ' ';
    out += c.name + '=' + c.value;
  }
  return out;
}

std::optional<std::string> counterValue(const MapperCounters& counters, const std::string& name) {
  for (const MapperCounter& c : counters)
    if (c.name == name) return c.value;
  return std::nullopt;
}

}  // namespace lidarmap::slam
