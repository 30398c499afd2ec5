#include "common/pending_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <system_error>

namespace lidarmap {

std::string errnoText(int err) { return std::error_code(err, std::generic_category()).message(); }

PendingFile::~PendingFile() { discard(); }

void PendingFile::discard() {
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
}

Status PendingFile::write(const std::string& final_path, const std::string& bytes,
                          const ProgressCallback& progress) {
  discard();  // a second write replaces the first
  final_ = final_path;
  const std::filesystem::path p(final_path);
  const std::string name = "." + p.filename().string() + ".tmp-XXXXXX";
  std::string tmpl = p.has_parent_path() ? (p.parent_path() / name).string() : name;
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) {
    return Status::failure("cannot create a temporary file next to " + final_path + ": " + errnoText(errno));
  }
  temp_ = tmpl;
  ::fchmod(fd, 0644);  // mkstemp makes 0600; maps and costmaps are meant to be shared
  std::size_t done = 0;
  while (done < bytes.size()) {
    const std::size_t want = progress ? std::min(kChunkBytes, bytes.size() - done)
                                      : bytes.size() - done;
    const ssize_t n = ::write(fd, bytes.data() + done, want);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      return Status::failure("cannot write " + temp_ + ": " + errnoText(err));
    }
    done += static_cast<std::size_t>(n);
    if (progress && !progress(static_cast<double>(done) / static_cast<double>(bytes.size()))) {
      ::close(fd);
      discard();
      return cancelledStatus();
    }
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    return Status::failure("cannot sync " + temp_ + ": " + errnoText(err));
  }
  if (::close(fd) != 0) return Status::failure("cannot close " + temp_ + ": " + errnoText(errno));
  return Status::success();
}

Status PendingFile::commit() {
  if (::rename(temp_.c_str(), final_.c_str()) != 0) {
    return Status::failure("cannot rename " + temp_ + " to " + final_ + ": " + errnoText(errno));
  }
  temp_.clear();
  return Status::success();
}

void syncDirectory(const std::filesystem::path& dir) {
  const std::string d = dir.empty() ? "." : dir.string();
  const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace lidarmap
