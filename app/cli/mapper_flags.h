#pragma once

#include <string>

#include "slam/mapper_registry.h"

namespace lidarmap::cli {

// Sets the mapper's option `option` from the command-line flag --`flag` (e.g. --particles sets
// particles). A mapper without that option, or a value it does not take, is a UsageError: a flag
// that would do nothing is a mistake worth saying.
void setMapperOption(slam::MapperConfig& config, const std::string& flag, const std::string& option,
                     const slam::OptionValue& value);

}  // namespace lidarmap::cli
