#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/result.h"
#include "io/chunk_codec.h"

namespace lidarmap::io {

struct McapWriterOptions {
  ChunkCompression compression = ChunkCompression::kZstd;  // kNone, kZstd or kLz4Frame
  // Uncompressed bytes per chunk; a crash loses at most the chunks still open (one per group).
  std::size_t chunk_bytes = 64 * 1024;
  std::string profile = "ros2";
};

// Writes an MCAP file: schemas and channels in the data section, messages in chunks (compressed)
// each followed by its message indexes, then at close a Data End record and the summary
// (schemas, channels, statistics, chunk indexes, summary offsets) and the footer. Every chunk is
// handed to the OS when it is complete, so a process killed mid-recording leaves a file that
// opens with all but its open chunks. Channels are grouped (`group` in addChannel): each group
// fills chunks of its own, so that a reader can find small groups (poses) without decompressing
// big ones (scans and telegrams). Not thread-safe: one writer thread.
class McapWriter {
 public:
  ~McapWriter();
  static Result<std::unique_ptr<McapWriter>> open(const std::string& path, McapWriterOptions options = {});

  uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t addChannel(const std::string& topic, uint16_t schema, const std::string& message_encoding,
                      int group = 0);
  // Times in ns since the epoch: log_time = record (arrival) time, publish_time = header stamp.
  Status write(uint16_t channel, uint64_t log_time, uint64_t publish_time, const std::string& data);
  // Closes the chunks that are full. Called between messages that belong together (a scan and
  // its telegram), so that a chunk lost in a crash takes both or neither.
  Status commit();
  // Flushes the open chunks, writes the summary and footer and closes the file.
  Status close();

 private:
  struct ChunkIndexEntry {
    uint64_t start = 0, end = 0, offset = 0, length = 0, index_length = 0, stored = 0, size = 0;
    std::map<uint16_t, uint64_t> index_offsets;
  };
  struct Group {
    std::string records;
    std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> index;  // channel -> (time, offset)
    uint64_t start = UINT64_MAX, end = 0;
  };
  McapWriter() = default;
  Status put(const std::string& bytes);
  Status flush(Group& g);

  std::FILE* file_ = nullptr;
  std::string path_;
  McapWriterOptions options_;
  uint64_t offset_ = 0;
  std::string error_;
  std::vector<std::string> schema_records_, channel_records_;
  std::map<uint16_t, int> channel_group_;
  std::map<int, Group> groups_;
  std::vector<ChunkIndexEntry> chunks_;
  std::map<uint16_t, uint64_t> channel_counts_;
  std::map<uint16_t, uint32_t> sequence_;
  uint64_t messages_ = 0, first_ = UINT64_MAX, last_ = 0;
};

}  // namespace lidarmap::io
