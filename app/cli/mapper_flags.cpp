#include "mapper_flags.h"

#include "cli_args.h"

namespace lidarmap::cli {

void setMapperOption(slam::MapperConfig& config, const std::string& flag, const std::string& option,
                     const slam::OptionValue& value) {
  if (!config.options().spec(option))
    throw UsageError("--" + flag + ": the " + config.name() + " mapper has no option " + option);
  if (Status s = config.options().set(option, value); !s)
    throw UsageError("--" + flag + ": " + s.error());
}

}  // namespace lidarmap::cli
