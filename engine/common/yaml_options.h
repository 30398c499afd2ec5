#pragma once

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "common/result.h"

namespace lidarmap {

// Stores one option's value; throws YAML::Exception when the value has the wrong type.
using YamlSetter = std::function<void(const YAML::Node&)>;

// The strict options loading every component shares: `text` is a YAML mapping (empty text is an
// empty mapping); each key goes to its setter. An unknown key fails naming it (followed by
// `hint`, e.g. "hector options: map_resolution, ..."), a value of the wrong type fails naming its
// key; keys in `ignored` (documented keys of the tool we mirror that mean nothing here) are
// accepted when scalar.
Status applyYamlOptions(const std::string& text, const std::map<std::string, YamlSetter>& setters,
                        const std::string& hint, const std::set<std::string>& ignored = {});

// Reads an options file and parses it with `parse`; errors are prefixed with the path.
template <typename T>
Result<T> loadOptionsFile(const std::string& path, Result<T> (*parse)(const std::string&)) {
  std::ifstream in(path);
  if (!in) return Result<T>::failure("cannot open options file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  auto r = parse(ss.str());
  if (!r) return Result<T>::failure(path + ": " + r.error());
  return r;
}

}  // namespace lidarmap
