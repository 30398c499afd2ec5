#pragma once

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "io/chunk_codec.h"

namespace lidarmap::io {

// Random access to the bytes of a recording: a file (pread, nothing held in memory) or a buffer
// (tests, fuzzing). Thread-safe.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual uint64_t size() const = 0;
  // Reads up to n bytes at pos into out (resized to what was read); false on an I/O error.
  virtual bool read(uint64_t pos, std::size_t n, std::string& out) const = 0;
};

std::shared_ptr<const ByteSource> openFileSource(const std::string& path, std::string& error);
std::shared_ptr<const ByteSource> memorySource(std::string bytes);

// Reads a ByteSource front to back through a window of `window` bytes, so that walking records
// costs one system call per window, not per record.
class SequentialReader {
 public:
  SequentialReader(const ByteSource& src, uint64_t start, std::size_t window = 4u << 20);
  uint64_t position() const { return pos_; }
  uint64_t left() const { return size_ > pos_ ? size_ - pos_ : 0; }
  // Exactly n bytes at the current position (false at the end of the file, position unchanged).
  bool take(std::size_t n, std::string& out);
  // A view of the next n bytes, valid until the next call (n <= the window).
  bool peek(std::size_t n, const char*& p);
  bool skip(uint64_t n);

 private:
  bool fill(std::size_t n);
  const ByteSource& src_;
  uint64_t size_;
  uint64_t pos_;
  std::size_t window_;
  std::string buf_;
  uint64_t buf_pos_ = 0;  // file position of buf_[0]
};

// Where a chunk of a bag or MCAP file lies and how it is stored.
struct ChunkRef {
  uint64_t pos = 0;          // file offset of the stored (compressed) bytes
  uint64_t stored_size = 0;  // bytes in the file
  uint64_t size = 0;         // bytes once decompressed
  ChunkCompression compression = ChunkCompression::kNone;
  uint32_t crc = 0;          // CRC-32 of the decompressed bytes (MCAP); 0: not checked
};

// The last few decompressed chunks, shared by the readers of a streamed recording. Thread-safe;
// the chunks handed out stay valid while their shared_ptr is held.
class ChunkCache {
 public:
  ChunkCache(std::shared_ptr<const ByteSource> src, std::vector<ChunkRef> chunks,
             std::size_t capacity = 4);
  std::shared_ptr<const std::string> get(uint32_t chunk, std::string& error) const;
  const ByteSource& source() const { return *src_; }
  std::size_t chunkCount() const { return chunks_.size(); }

 private:
  std::shared_ptr<const ByteSource> src_;
  std::vector<ChunkRef> chunks_;
  std::size_t capacity_;
  mutable std::mutex mutex_;
  mutable std::list<std::pair<uint32_t, std::shared_ptr<const std::string>>> lru_;
};

// Where one message's bytes are: in the file (chunk < 0: pos is a file offset) or inside a
// decompressed chunk (pos is an offset in it). size is the payload's length; formats that learn
// it only on decoding (MCAP's message index) mark it kSizeFromRecord.
struct MessageRef {
  static constexpr uint32_t kSizeFromRecord = 0xffffffffu;
  uint64_t pos = 0;
  uint32_t size = 0;
  int32_t chunk = -1;
};

// Turns a MessageRef back into the message's serialized bytes. Thread-safe.
class PayloadSource {
 public:
  virtual ~PayloadSource() = default;
  virtual bool payload(const MessageRef& ref, std::string& out) const = 0;
};

// PayloadSource over a ChunkCache: file refs are read directly, chunk refs from the chunk.
// Subclasses say how a kSizeFromRecord ref is read (MCAP: a message record at pos).
class ChunkedPayloads : public PayloadSource {
 public:
  explicit ChunkedPayloads(std::shared_ptr<ChunkCache> cache) : cache_(std::move(cache)) {}
  bool payload(const MessageRef& ref, std::string& out) const override;

 protected:
  // The payload of the record starting at `offset` in `chunk` (kSizeFromRecord refs).
  virtual bool recordPayload(const std::string& chunk, uint64_t offset, std::string& out) const {
    (void)chunk, (void)offset, (void)out;
    return false;
  }
  std::shared_ptr<ChunkCache> cache_;
};

}  // namespace lidarmap::io
