#pragma once

#include <string>
#include <vector>

#include "common/result.h"
#include "slam/mapper_registry.h"

namespace lidarmap::session {

// Which mapper runs, with the options of every registered mapper, so that switching back to one
// keeps what was set for it: what the window's Controls dock edits and a restart of mapping
// applies. One map resolution serves all of them (normalized()).
struct MapperSettings {
  std::string mapper = "hector";            // the registry name of the one that runs
  std::vector<slam::MapperConfig> configs;  // one per mapper, by name

  // The options of `name`; null when the settings have none.
  slam::MapperConfig* find(const std::string& name);
  const slam::MapperConfig* find(const std::string& name) const;
  // The options of the mapper that runs; null when the settings have none (not normalized).
  const slam::MapperConfig* current() const { return find(mapper); }
  // The map resolution of the mapper that runs (m; 0 without its options).
  double resolution() const;
  // Sets every mapper's map resolution.
  void setResolution(double metres);
};

// Every registered mapper with its defaults; `mapper` runs.
MapperSettings defaultMapperSettings(const std::string& mapper = "hector");
// Settings that run `config` (and hold only it): what the CLI and Compare run.
MapperSettings settingsFor(slam::MapperConfig config);
// The settings as a session runs them: the defaults of every registered mapper they lack, and
// every mapper's resolution that of the one that runs.
MapperSettings normalized(MapperSettings settings);
// Checks that the mapper that runs is registered and every mapper's options; the message names
// the mapper (its title) and the option.
Status validate(const MapperSettings& settings);

}  // namespace lidarmap::session
