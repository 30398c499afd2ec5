// lidarmap-cli: the headless tool. Everything the GUI does can be done from here.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli_args.h"
#include "commands.h"

namespace {

const char* kUsage =
    "usage: lidarmap-cli <command> [options]\n"
    "\n"
    "commands:\n"
    "  emulate   run the built-in LMS100 emulator (a TCP server speaking CoLa-A)\n"
    "  scan      connect to an LMS100, optionally configure it, and print scans\n"
    "  config    print a scanner's identity, status and configuration\n"
    "  record    record an LMS100 stream as a ROS 2 bag (MCAP) or ROS 1 bag (scans + raw telegrams)\n"
    "  simulate  write a simulated recording (world, robot path, datasheet noise, ground truth)\n"
    "  info      describe a recording (ROS 2 bag: MCAP/SQLite, ROS 1 bag or CARMEN log)\n"
    "  convert   convert a recording between formats (e.g. ROS 1 bag -> MCAP)\n"
    "  rmse      the wall RMSE test of the scanner's statistical error, raw and mean-filtered\n"
    "  map       map a recording (Hector-style scan matching) to a map_server map + trajectory\n"
    "  truth     write a simulated recording's ground truth (trajectory, relations for slam_score)\n"
    "  compare   map a recording with two mappers / option sets; their difference and errors\n"
    "  costmap   layered costmap (static, obstacle, inflation, master) from a map and scans\n"
    "  edit      a map edit file applied to a map: the navigation set (map, keepout and speed masks)\n"
    "\n"
    "'lidarmap-cli <command> --help' describes each command.\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::fputs(kUsage, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  const std::string cmd = args[0];
  args.erase(args.begin());
  try {
    if (cmd == "emulate") return lidarmap::cli::runEmulate(args);
    if (cmd == "scan") return lidarmap::cli::runScan(args);
    if (cmd == "config") return lidarmap::cli::runConfig(args);
    if (cmd == "record") return lidarmap::cli::runRecord(args);
    if (cmd == "simulate") return lidarmap::cli::runSimulate(args);
    if (cmd == "info") return lidarmap::cli::runInfo(args);
    if (cmd == "convert") return lidarmap::cli::runConvert(args);
    if (cmd == "rmse") return lidarmap::cli::runRmse(args);
    if (cmd == "map") return lidarmap::cli::runMap(args);
    if (cmd == "truth") return lidarmap::cli::runTruth(args);
    if (cmd == "compare") return lidarmap::cli::runCompare(args);
    if (cmd == "costmap") return lidarmap::cli::runCostmap(args);
    if (cmd == "edit") return lidarmap::cli::runEdit(args);
    std::fprintf(stderr, "lidarmap-cli: unknown command '%s'\n\n%s", cmd.c_str(), kUsage);
    return 2;
  } catch (const lidarmap::cli::UsageError& e) {
    std::fprintf(stderr, "lidarmap-cli %s: %s (see 'lidarmap-cli %s --help')\n", cmd.c_str(), e.what(), cmd.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lidarmap-cli %s: error: %s\n", cmd.c_str(), e.what());
    return 1;
  }
}
