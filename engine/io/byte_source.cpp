#include "io/byte_source.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace lidarmap::io {
namespace {

class FileSource : public ByteSource {
 public:
  FileSource(int fd, uint64_t size) : fd_(fd), size_(size) {}
  ~FileSource() override { ::close(fd_); }
  uint64_t size() const override { return size_; }
  bool read(uint64_t pos, std::size_t n, std::string& out) const override {
    if (pos >= size_) {
      out.clear();
      return true;
    }
    n = static_cast<std::size_t>(std::min<uint64_t>(n, size_ - pos));
    out.resize(n);
    std::size_t done = 0;
    while (done < n) {
      const ssize_t r = ::pread(fd_, out.data() + done, n - done, static_cast<off_t>(pos + done));
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) return false;
      if (r == 0) break;
      done += static_cast<std::size_t>(r);
    }
    out.resize(done);
    return true;
  }

 private:
  int fd_;
  uint64_t size_;
};

class MemorySource : public ByteSource {
 public:
  explicit MemorySource(std::string b) : bytes_(std::move(b)) {}
  uint64_t size() const override { return bytes_.size(); }
  bool read(uint64_t pos, std::size_t n, std::string& out) const override {
    if (pos >= bytes_.size()) {
      out.clear();
      return true;
    }
    out.assign(bytes_, static_cast<std::size_t>(pos), n);
    return true;
  }

 private:
  std::string bytes_;
};

}  // namespace

std::shared_ptr<const ByteSource> openFileSource(const std::string& path, std::string& error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error = "cannot open " + path + ": " + std::strerror(errno);
    return nullptr;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    error = "cannot read " + path + ": not a regular file";
    ::close(fd);
    return nullptr;
  }
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
  return std::make_shared<FileSource>(fd, static_cast<uint64_t>(st.st_size));
}

std::shared_ptr<const ByteSource> memorySource(std::string bytes) {
  return std::make_shared<MemorySource>(std::move(bytes));
}

SequentialReader::SequentialReader(const ByteSource& src, uint64_t start, std::size_t window)
    : src_(src), size_(src.size()), pos_(start), window_(window), buf_pos_(start) {}

bool SequentialReader::fill(std::size_t n) {
  const uint64_t have_end = buf_pos_ + buf_.size();
  if (pos_ >= buf_pos_ && pos_ + n <= have_end) return true;
  if (pos_ + n > size_) return false;
  std::string fresh;
  if (!src_.read(pos_, std::max(n, window_), fresh)) return false;
  buf_ = std::move(fresh);
  buf_pos_ = pos_;
  return buf_.size() >= n;
}

bool SequentialReader::take(std::size_t n, std::string& out) {
  if (n > window_) {  // large: read it directly
    if (pos_ + n > size_ || !src_.read(pos_, n, out) || out.size() != n) return false;
    pos_ += n;
    return true;
  }
  if (!fill(n)) return false;
  out.assign(buf_, static_cast<std::size_t>(pos_ - buf_pos_), n);
  pos_ += n;
  return true;
}

bool SequentialReader::peek(std::size_t n, const char*& p) {
  if (n > window_ || !fill(n)) return false;
  p = buf_.data() + (pos_ - buf_pos_);
  return true;
}

bool SequentialReader::skip(uint64_t n) {
  if (n > left()) return false;
  pos_ += n;
  return true;
}

ChunkCache::ChunkCache(std::shared_ptr<const ByteSource> src, std::vector<ChunkRef> chunks,
                       std::size_t capacity)
    : src_(std::move(src)), chunks_(std::move(chunks)), capacity_(std::max<std::size_t>(1, capacity)) {}

std::shared_ptr<const std::string> ChunkCache::get(uint32_t chunk, std::string& error) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = lru_.begin(); it != lru_.end(); ++it) {
      if (it->first == chunk) {
        lru_.splice(lru_.begin(), lru_, it);
        return lru_.front().second;
      }
    }
  }
  if (chunk >= chunks_.size()) {
    error = "no chunk " + std::to_string(chunk);
    return nullptr;
  }
  const ChunkRef& c = chunks_[chunk];
  std::string stored;
  if (!src_->read(c.pos, static_cast<std::size_t>(c.stored_size), stored) ||
      stored.size() != c.stored_size) {
    error = "chunk " + std::to_string(chunk) + " cannot be read";
    return nullptr;
  }
  auto out = std::make_shared<std::string>();
  if (c.compression == ChunkCompression::kNone) {
    *out = std::move(stored);
  } else if (!decompressChunk(c.compression, stored, c.size, *out, error)) {
    return nullptr;
  }
  if (c.crc != 0 && crc32Of(*out) != c.crc) {
    error = "chunk " + std::to_string(chunk) + " fails its CRC check";
    return nullptr;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  lru_.emplace_front(chunk, out);
  if (lru_.size() > capacity_) lru_.pop_back();
  return out;
}

bool ChunkedPayloads::payload(const MessageRef& ref, std::string& out) const {
  if (ref.chunk < 0) {
    return cache_->source().read(ref.pos, ref.size, out) && out.size() == ref.size;
  }
  std::string error;
  const auto chunk = cache_->get(static_cast<uint32_t>(ref.chunk), error);
  if (!chunk) return false;
  if (ref.size == MessageRef::kSizeFromRecord) return recordPayload(*chunk, ref.pos, out);
  if (ref.pos > chunk->size() || chunk->size() - ref.pos < ref.size) return false;
  out.assign(*chunk, static_cast<std::size_t>(ref.pos), ref.size);
  return true;
}

}  // namespace lidarmap::io
