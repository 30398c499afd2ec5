#pragma once

#include <filesystem>
#include <string>

#include "common/result.h"

namespace lidarmap {

// A file written under a temporary name next to its final path (".NAME.tmp-XXXXXX", mode 0644),
// synced to disk, and renamed onto the final path by commit() — atomic on POSIX file systems, so
// a crash never leaves half a file. Removed unless committed. Commit several PendingFiles in the
// order a reader needs (an image before the YAML that names it), then syncDirectory().
class PendingFile {
 public:
  PendingFile() = default;
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  ~PendingFile();

  // Creates the temporary file, writes `bytes` and syncs them.
  Status write(const std::string& final_path, const std::string& bytes);
  // Renames the temporary file onto the final path.
  Status commit();

 private:
  std::string final_;
  std::string temp_;
};

// Makes renames in `dir` durable; failures are ignored (the files themselves are synced).
void syncDirectory(const std::filesystem::path& dir);

// strerror-like text for an errno value.
std::string errnoText(int err);

}  // namespace lidarmap
