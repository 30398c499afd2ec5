#pragma once

#include <filesystem>
#include <string>

#include "common/progress.h"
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

  // Creates the temporary file, writes `bytes` and syncs them. With `progress`, writes in chunks
  // of kChunkBytes and reports the fraction written after each; when it returns false the
  // temporary file is removed and the status is cancelledStatus().
  Status write(const std::string& final_path, const std::string& bytes,
               const ProgressCallback& progress = {});
  // Renames the temporary file onto the final path.
  Status commit();

 static constexpr std::size_t kChunkBytes = std::size_t{1} << 20;  // 1 MiB

 private:
  void discard();  // removes the temporary file, if any

  std::string final_;
  std::string temp_;
};

// Makes renames in `dir` durable; failures are ignored (the files themselves are synced).
void syncDirectory(const std::filesystem::path& dir);

// strerror-like text for an errno value.
std::string errnoText(int err);

}  // namespace lidarmap
