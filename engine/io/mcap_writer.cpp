#include "io/mcap_writer.h"

#include <cerrno>
#include <cstring>

#include "io/byte_cursor.h"
#include "io/mcap_format.h"

namespace lidarmap::io {
namespace {

std::string record(uint8_t op, const std::string& content) {
  std::string r;
  ByteSink s(r);
  s.u8(op);
  s.u64(content.size());
  r += content;
  return r;
}

}  // namespace

McapWriter::~McapWriter() { (void)close(); }

Result<std::unique_ptr<McapWriter>> McapWriter::open(const std::string& path, McapWriterOptions options) {
  using R = Result<std::unique_ptr<McapWriter>>;
  std::unique_ptr<McapWriter> w(new McapWriter());
  w->path_ = path;
  w->options_ = options;
  w->file_ = std::fopen(path.c_str(), "wb");
  if (!w->file_) return R::failure("cannot write " + path + ": " + std::strerror(errno));
  std::string header;
  ByteSink h(header);
  h.str32(options.profile);
  h.str32("lidarmap");
  if (auto st = w->put(std::string(mcap::kMagic, 8) + record(mcap::kHeader, header)); !st) {
    return R::failure(st.error());
  }
  return R(std::move(w));
}

Status McapWriter::put(const std::string& bytes) {
  if (!error_.empty()) return Status::failure(error_);
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    error_ = "writing " + path_ + " failed: " + std::strerror(errno);
    return Status::failure(error_);
  }
  offset_ += bytes.size();
  return Status::success();
}

uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  const auto id = static_cast<uint16_t>(schema_records_.size() + 1);  // 0 = no schema
  std::string c;
  ByteSink s(c);
  s.u16(id);
  s.str32(name);
  s.str32(encoding);
  s.str32(data);
  schema_records_.push_back(record(mcap::kSchema, c));
  put(schema_records_.back());
  return id;
}

uint16_t McapWriter::addChannel(const std::string& topic, uint16_t schema, const std::string& encoding, int group) {
  const auto id = static_cast<uint16_t>(channel_records_.size());
  std::string c;
  ByteSink s(c);
  s.u16(id);
  s.u16(schema);
  s.str32(topic);
  s.str32(encoding);
  s.u32(0);  // metadata: an empty map
  channel_records_.push_back(record(mcap::kChannel, c));
  channel_group_[id] = group;
  put(channel_records_.back());
  return id;
}

Status McapWriter::write(uint16_t channel, uint64_t log_time, uint64_t publish_time, const std::string& data) {
  if (!file_) return Status::failure("the MCAP writer is closed");
  Group& g = groups_[channel_group_[channel]];
  g.index[channel].emplace_back(log_time, g.records.size());
  ByteSink s(g.records);
  s.u8(mcap::kMessage);
  s.u64(mcap::kMessageFixed + data.size());
  s.u16(channel);
  s.u32(sequence_[channel]++);
  s.u64(log_time);
  s.u64(publish_time);
  s.raw(data.data(), data.size());
  g.start = std::min(g.start, log_time);
  g.end = std::max(g.end, log_time);
  first_ = std::min(first_, log_time);
  last_ = std::max(last_, log_time);
  ++messages_;
  ++channel_counts_[channel];
  return Status::success();
}

Status McapWriter::commit() {
  for (auto& [id, g] : groups_) {
    if (g.records.size() >= options_.chunk_bytes) {
      if (auto st = flush(g); !st) return st;
    }
  }
  return Status::success();
}

Status McapWriter::flush(Group& g) {
  if (g.records.empty()) return Status::success();
  ChunkIndexEntry ci;
  ci.start = g.start;
  ci.end = g.end;
  ci.offset = offset_;
  ci.size = g.records.size();
  const std::string stored = compressChunk(options_.compression, g.records);
  ci.stored = stored.size();
  std::string c;
  ByteSink s(c);
  s.u64(g.start);
  s.u64(g.end);
  s.u64(g.records.size());
  s.u32(crc32Of(g.records));
  s.str32(compressionName(options_.compression));
  s.u64(stored.size());
  s.raw(stored.data(), stored.size());
  std::string out = record(mcap::kChunk, c);
  ci.length = out.size();
  // The message indexes, one per channel, right after the chunk.
  for (const auto& [channel, entries] : g.index) {
    ci.index_offsets[channel] = offset_ + out.size();
    std::string m;
    ByteSink ms(m);
    ms.u16(channel);
    ms.u32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      ms.u64(t);
      ms.u64(off);
    }
    out += record(mcap::kMessageIndex, m);
  }
  ci.index_length = out.size() - ci.length;
  g.records.clear();
  g.index.clear();
  g.start = UINT64_MAX;
  g.end = 0;
  chunks_.push_back(std::move(ci));
  if (auto st = put(out); !st) return st;
  // Handed to the OS: a process killed after this keeps the chunk.
  if (std::fflush(file_) != 0) {
    error_ = "writing " + path_ + " failed: " + std::strerror(errno);
    return Status::failure(error_);
  }
  return Status::success();
}

Status McapWriter::close() {
  if (!file_) return error_.empty() ? Status::success() : Status::failure(error_);
  for (auto& [id, g] : groups_) flush(g);
  std::string de;
  ByteSink(de).u32(0);  // no data-section CRC (0: readers skip the check)
  put(record(mcap::kDataEnd, de));

  // Summary: schemas, channels, statistics, chunk indexes; then the summary offsets.
  const uint64_t summary_start = offset_;
  std::string summary, offsets;
  auto group = [&](uint8_t op, const std::string& bytes) {
    if (bytes.empty()) return;
    std::string o;
    ByteSink s(o);
    s.u8(op);
    s.u64(summary_start + summary.size());
    s.u64(bytes.size());
    offsets += record(mcap::kSummaryOffset, o);
    summary += bytes;
  };
  std::string schemas, channels, chunk_indexes;
  for (const auto& r : schema_records_) schemas += r;
  for (const auto& r : channel_records_) channels += r;
  std::string st;
  {
    ByteSink s(st);
    s.u64(messages_);
    s.u16(static_cast<uint16_t>(schema_records_.size()));
    s.u32(static_cast<uint32_t>(channel_records_.size()));
    s.u32(0);  // attachments
    s.u32(0);  // metadata
    s.u32(static_cast<uint32_t>(chunks_.size()));
    s.u64(messages_ ? first_ : 0);
    s.u64(messages_ ? last_ : 0);
    s.u32(static_cast<uint32_t>(channel_counts_.size() * 10));
    for (const auto& [ch, n] : channel_counts_) {
      s.u16(ch);
      s.u64(n);
    }
  }
  for (const ChunkIndexEntry& ci : chunks_) {
    std::string c;
    ByteSink s(c);
    s.u64(ci.start);
    s.u64(ci.end);
    s.u64(ci.offset);
    s.u64(ci.length);
    s.u32(static_cast<uint32_t>(ci.index_offsets.size() * 10));
    for (const auto& [ch, off] : ci.index_offsets) {
      s.u16(ch);
      s.u64(off);
    }
    s.u64(ci.index_length);
    s.str32(compressionName(options_.compression));
    s.u64(ci.stored);
    s.u64(ci.size);
    chunk_indexes += record(mcap::kChunkIndex, c);
  }
  group(mcap::kSchema, schemas);
  group(mcap::kChannel, channels);
  group(mcap::kStatistics, record(mcap::kStatistics, st));
  group(mcap::kChunkIndex, chunk_indexes);
  const uint64_t summary_offset_start = summary_start + summary.size();
  std::string footer;
  {
    ByteSink s(footer);
    s.u8(mcap::kFooter);
    s.u64(20);
    s.u64(summary_start);
    s.u64(summary_offset_start);
  }
  const uint32_t crc = crc32Of(footer, crc32Of(offsets, crc32Of(summary)));
  ByteSink(footer).u32(crc);
  put(summary + offsets + footer + std::string(mcap::kMagic, 8));
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0 && error_.empty()) error_ = "closing " + path_ + " failed: " + std::strerror(errno);
  return error_.empty() ? Status::success() : Status::failure(error_);
}

}  // namespace lidarmap::io
