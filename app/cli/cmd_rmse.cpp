// lidarmap-cli rmse: placeholder removed when engine/filter lands.
#include "cli_args.h"
#include "commands.h"
#include <cstdio>
namespace lidarmap::cli {
int runRmse(const std::vector<std::string>&) {
  std::fprintf(stderr, "lidarmap-cli rmse: not built yet\n");
  return 1;
}
}  // namespace lidarmap::cli
