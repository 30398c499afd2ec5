#include "cli_args.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>

namespace lidarmap::cli {

Args::Args(const std::vector<std::string>& argv, const std::vector<std::string>& valued,
           const std::vector<std::string>& flags) {
  auto is = [](const std::vector<std::string>& v, const std::string& k) {
    return std::find(v.begin(), v.end(), k) != v.end();
  };
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    std::string key = a.substr(2), value;
    const auto eq = key.find('=');
    bool has_value = false;
    if (eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
      has_value = true;
    }
    if (is(flags, key)) {
      if (has_value) throw UsageError("option --" + key + " takes no value");
      values_[key] = "1";
    } else if (is(valued, key)) {
      if (!has_value) {
        if (i + 1 >= argv.size()) throw UsageError("option --" + key + " needs a value");
        value = argv[++i];
      }
      values_[key] = value;
    } else {
      throw UsageError("unknown option --" + key);
    }
  }
}

std::string Args::get(const std::string& key, const std::string& def) const {
  auto it = values_.find(key);
  return it == values_.end() ? def : it->second;
}

long Args::getInt(const std::string& key, long def, long min, long max) const {
  if (!has(key)) return def;
  const std::string s = get(key);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end || errno) throw UsageError("--" + key + " must be a whole number, got '" + s + "'");
  if (v < min || v > max) {
    throw UsageError("--" + key + " must be between " + std::to_string(min) + " and " + std::to_string(max));
  }
  return v;
}

double Args::getDouble(const std::string& key, double def, double min, double max) const {
  if (!has(key)) return def;
  const std::string s = get(key);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end) throw UsageError("--" + key + " must be a number, got '" + s + "'");
  if (v < min || v > max) {
    throw UsageError("--" + key + " must be between " + std::to_string(min) + " and " + std::to_string(max));
  }
  return v;
}

std::map<std::string, std::string> parseKeyValues(const std::string& s) {
  std::map<std::string, std::string> out;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    const auto comma = s.find(',', pos);
    const std::string item = s.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    if (!item.empty()) {
      const auto eq = item.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError("expected key=value, got '" + item + "'");
      out[item.substr(0, eq)] = item.substr(eq + 1);
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

}  // namespace lidarmap::cli
