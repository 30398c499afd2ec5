#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace lidarmap::cli {

// A user error on the command line: printed to stderr with the command's usage hint, exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parses "--key value", "--key=value" and boolean "--flag" options. Unknown options are errors.
class Args {
 public:
  // `valued` are options that take a value, `flags` are options that don't.
  Args(const std::vector<std::string>& argv, const std::vector<std::string>& valued,
       const std::vector<std::string>& flags);

  bool has(const std::string& key) const { return values_.count(key) > 0; }
  bool help() const { return help_; }
  std::string get(const std::string& key, const std::string& def = {}) const;
  long getInt(const std::string& key, long def, long min, long max) const;
  double getDouble(const std::string& key, double def, double min, double max) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

// "a=1,b=2" -> {a:1, b:2}; throws UsageError on a malformed item.
std::map<std::string, std::string> parseKeyValues(const std::string& s);

}  // namespace lidarmap::cli
