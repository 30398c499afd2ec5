#include "slam/rbpf_options.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "common/yaml_options.h"

namespace lidarmap::slam {

Status validate(const RbpfOptions& o) {
  auto bad = [](const char* key, const std::string& why) {
    return Status::failure(std::string(key) + ": " + why);
  };
  if (o.particles < 1 || o.particles > 1000) return bad("particles", "must be 1..1000");
  if (!(o.delta >= 0.01 && o.delta <= 0.5)) return bad("delta", "must be 0.01..0.5 m");
  if (!(o.maxUrange >= 0)) return bad("maxUrange", "must be >= 0 (0: the scan's range_max)");
  if (!(o.maxRange >= 0)) return bad("maxRange", "must be >= 0 (0: the scan's range_max)");
  if (o.maxRange > 0 && o.maxUrange > o.maxRange) return bad("maxUrange", "must be <= maxRange");
  if (!(o.sigma > 0)) return bad("sigma", "must be > 0");
  if (o.kernelSize < 0 || o.kernelSize > 5) return bad("kernelSize", "must be 0..5");
  if (!(o.lstep > 0 && o.lstep <= 1)) return bad("lstep", "must be in (0, 1] m");
  if (!(o.astep > 0 && o.astep <= 1)) return bad("astep", "must be in (0, 1] rad");
  if (o.iterations < 1 || o.iterations > 20) return bad("iterations", "must be 1..20");
  if (!(o.lsigma > 0)) return bad("lsigma", "must be > 0");
  if (!(o.ogain > 0)) return bad("ogain", "must be > 0");
  if (o.lskip < 0 || o.lskip > 100) return bad("lskip", "must be 0..100");
  if (!(o.minimumScore >= 0 && o.minimumScore <= 1)) return bad("minimumScore", "must be 0..1");
  if (!(o.srr >= 0)) return bad("srr", "must be >= 0");
  if (!(o.srt >= 0)) return bad("srt", "must be >= 0");
  if (!(o.str >= 0)) return bad("str", "must be >= 0");
  if (!(o.stt >= 0)) return bad("stt", "must be >= 0");
  if (!(o.linearUpdate >= 0)) return bad("linearUpdate", "must be >= 0");
  if (!(o.angularUpdate >= 0)) return bad("angularUpdate", "must be >= 0");
  if (!(o.resampleThreshold >= 0 && o.resampleThreshold <= 1))
    return bad("resampleThreshold", "must be 0..1");
  if (!(o.unobservable_ratio >= 0 && o.unobservable_ratio <= 1))
    return bad("unobservable_ratio", "must be 0..1");
  if (!(o.llsamplerange >= 0)) return bad("llsamplerange", "must be >= 0");
  if (!(o.llsamplestep > 0)) return bad("llsamplestep", "must be > 0");
  if (!(o.lasamplerange >= 0)) return bad("lasamplerange", "must be >= 0");
  if (!(o.lasamplestep > 0)) return bad("lasamplestep", "must be > 0");
  if (o.llsamplerange / o.llsamplestep > 20)
    return bad("llsamplestep", "too small for llsamplerange (> 41 samples per axis)");
  if (o.lasamplerange / o.lasamplestep > 20)
    return bad("lasamplestep", "too small for lasamplerange (> 41 samples)");
  if (!(o.update_factor_free > 0 && o.update_factor_free < 0.5))
    return bad("update_factor_free", "must be in (0, 0.5)");
  if (!(o.update_factor_occupied > 0.5 && o.update_factor_occupied < 1))
    return bad("update_factor_occupied", "must be in (0.5, 1)");
  if (o.threads < 1 || o.threads > 64) return bad("threads", "must be 1..64");
  return Status::success();
}

Result<RbpfOptions> parseRbpfOptions(const std::string& text) {
  using R = Result<RbpfOptions>;
  RbpfOptions o;
  auto d = [](double& field) { return [&field](const YAML::Node& n) { field = n.as<double>(); }; };
  auto i = [](int& field) { return [&field](const YAML::Node& n) { field = n.as<int>(); }; };
  std::map<std::string, std::function<void(const YAML::Node&)>> setters = {
      {"particles", i(o.particles)},
      {"delta", d(o.delta)},
      {"maxUrange", d(o.maxUrange)},
      {"maxRange", d(o.maxRange)},
      {"sigma", d(o.sigma)},
      {"kernelSize", i(o.kernelSize)},
      {"lstep", d(o.lstep)},
      {"astep", d(o.astep)},
      {"iterations", i(o.iterations)},
      {"lsigma", d(o.lsigma)},
      {"ogain", d(o.ogain)},
      {"lskip", i(o.lskip)},
      {"minimumScore", d(o.minimumScore)},
      {"srr", d(o.srr)},
      {"srt", d(o.srt)},
      {"str", d(o.str)},
      {"stt", d(o.stt)},
      {"linearUpdate", d(o.linearUpdate)},
      {"angularUpdate", d(o.angularUpdate)},
      {"temporalUpdate", d(o.temporalUpdate)},
      {"resampleThreshold", d(o.resampleThreshold)},
      {"unobservable_ratio", d(o.unobservable_ratio)},
      {"llsamplerange", d(o.llsamplerange)},
      {"llsamplestep", d(o.llsamplestep)},
      {"lasamplerange", d(o.lasamplerange)},
      {"lasamplestep", d(o.lasamplestep)},
      {"update_factor_free", d(o.update_factor_free)},
      {"update_factor_occupied", d(o.update_factor_occupied)},
      {"seed", [&](const YAML::Node& n) { o.seed = n.as<uint64_t>(); }},
      {"threads", i(o.threads)},
  };
  // slam_gmapping ROS-wrapper keys without meaning here: accepted (scalars only) and ignored.
  static const std::set<std::string> kIgnoredGmappingKeys = {"base_frame",
                                                             "odom_frame",
                                                             "map_frame",
                                                             "map_update_interval",
                                                             "transform_publish_period",
                                                             "throttle_scans",
                                                             "occ_thresh",
                                                             "xmin",
                                                             "ymin",
                                                             "xmax",
                                                             "ymax",
                                                             "tf_delay"};
  if (auto s = applyYamlOptions(
          text, setters,
          "rbpf options are gmapping's: particles, delta, maxUrange, sigma, srr, linearUpdate, ...",
          kIgnoredGmappingKeys);
      !s) {
    return Result<RbpfOptions>::failure(s.error());
  }
  if (auto s = validate(o); !s) return R::failure(s.error());
  return o;
}

Result<RbpfOptions> loadRbpfOptions(const std::string& path) {
  return loadOptionsFile(path, &parseRbpfOptions);
}

}  // namespace lidarmap::slam
