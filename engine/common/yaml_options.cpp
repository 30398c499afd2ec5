#include "common/yaml_options.h"

namespace lidarmap {

Status applyYamlOptions(const std::string& text, const std::map<std::string, YamlSetter>& setters,
                        const std::string& hint, const std::set<std::string>& ignored) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::failure(std::string("malformed YAML: ") + e.what());
  }
  if (root.IsNull()) return Status::success();
  if (!root.IsMap()) return Status::failure("the options file must be a mapping of key: value");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (ignored.count(key)) {
      if (!kv.second.IsScalar()) return Status::failure("option '" + key + "' must be a scalar");
      continue;
    }
    auto it = setters.find(key);
    if (it == setters.end()) return Status::failure("unknown option '" + key + "' (" + hint + ")");
    try {
      it->second(kv.second);
    } catch (const YAML::Exception&) {
      return Status::failure("option '" + key + "' has a value of the wrong type");
    }
  }
  return Status::success();
}

}  // namespace lidarmap
