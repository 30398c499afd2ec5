#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace lidarmap::testing {

inline std::string testDataPath(const std::string& rel) { return std::string(LIDARMAP_TEST_DATA_DIR) + "/" + rel; }
inline std::string sharedPath(const std::string& rel) { return std::string(LIDARMAP_SHARED_DIR) + "/" + rel; }

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open test file " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<std::string> readLines(const std::string& path) {
  std::istringstream in(readFile(path));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  return lines;
}

}  // namespace lidarmap::testing
