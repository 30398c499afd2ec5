#pragma once

#include <string>
#include <vector>

namespace lidarmap::cli {

// Each command takes its arguments (without the command name) and returns the exit code.
int runEmulate(const std::vector<std::string>& args);
int runScan(const std::vector<std::string>& args);
int runConfig(const std::vector<std::string>& args);

}  // namespace lidarmap::cli
