#pragma once

#include <string>
#include <vector>

namespace lidarmap::cli {

// Each command takes its arguments (without the command name) and returns the exit code.
int runEmulate(const std::vector<std::string>& args);
int runScan(const std::vector<std::string>& args);
int runConfig(const std::vector<std::string>& args);
int runRecord(const std::vector<std::string>& args);
int runInfo(const std::vector<std::string>& args);
int runConvert(const std::vector<std::string>& args);
int runSimulate(const std::vector<std::string>& args);
int runRmse(const std::vector<std::string>& args);
int runMap(const std::vector<std::string>& args);
int runTruth(const std::vector<std::string>& args);
int runCompare(const std::vector<std::string>& args);
int runCostmap(const std::vector<std::string>& args);
int runEdit(const std::vector<std::string>& args);

// Shared by the commands: Ctrl-C / SIGTERM set this flag.
void installSignalHandlers();
bool interrupted();

}  // namespace lidarmap::cli
