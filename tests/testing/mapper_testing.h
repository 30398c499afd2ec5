#pragma once

#include <cassert>
#include <string>

#include "session/mapper_settings.h"
#include "session/snapshot.h"
#include "slam/mapper.h"

namespace lidarmap::testing {

// The mapper counter `name` of a snapshot as a number; -1 when the snapshot has none.
inline long long counterOf(const session::Snapshot& s, const std::string& name) {
  if (!s.mapper_counters) return -1;
  const auto v = slam::counterValue(*s.mapper_counters, name);
  return v ? std::stoll(*v) : -1;
}

// The typed options of mapper `name` in `settings` (which must hold them, as T).
template <typename T>
T& optionsOf(session::MapperSettings& settings, const std::string& name) {
  slam::MapperConfig* c = settings.find(name);
  assert(c && c->as<T>());
  return *c->as<T>();
}
template <typename T>
const T& optionsOf(const session::MapperSettings& settings, const std::string& name) {
  const slam::MapperConfig* c = settings.find(name);
  assert(c && c->as<T>());
  return *c->as<T>();
}

}  // namespace lidarmap::testing
