#include "io/mcap_reader.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>

#include "io/bag_contents.h"
#include "io/byte_cursor.h"
#include "io/byte_source.h"
#include "io/mcap_format.h"

namespace lidarmap::io {
namespace {

// Summary sections or chunks beyond this are corruption, not an allocation.
constexpr uint64_t kMaxSection = 1ull << 30;

// Message payloads of MCAP chunks located by a message index: the record at the offset.
class McapPayloads : public ChunkedPayloads {
 public:
  using ChunkedPayloads::ChunkedPayloads;

 protected:
  bool recordPayload(const std::string& chunk, uint64_t offset, std::string& out) const override {
    if (offset > chunk.size()) return false;
    ByteCursor c(chunk.data() + offset, chunk.size() - offset);
    uint8_t op;
    uint64_t len;
    if (!c.u8(op) || !c.u64(len) || op != mcap::kMessage || len < mcap::kMessageFixed || len > c.left()) return false;
    out.assign(c.ptr() + mcap::kMessageFixed, len - mcap::kMessageFixed);
    return true;
  }
};

struct ChunkHeader {
  uint64_t start = 0, end = 0, size = 0;
  uint32_t crc = 0;
  std::string compression;
  uint64_t stored = 0;
  uint64_t records_offset = 0;  // from the start of the chunk record's content
};

bool parseChunkHeader(ByteCursor& c, ChunkHeader& h) {
  const std::size_t at = c.offset();
  if (!c.u64(h.start) || !c.u64(h.end) || !c.u64(h.size) || !c.u32(h.crc) || !c.str32(h.compression) ||
      !c.u64(h.stored)) {
    return false;
  }
  h.records_offset = c.offset() - at;
  return true;
}

class Indexer {
 public:
  Indexer(std::shared_ptr<const ByteSource> src, MessageDialect d, const McapReadOptions& o)
      : src_(std::move(src)), options_(o), contents(d), dialect_(d) {}

  BagContents contents;
  std::vector<ChunkRef> chunks;
  bool cancelled = false;

  // With the summary: true when it was usable (else the caller walks the file).
  bool fromSummary() {
    const uint64_t size = src_->size();
    if (size < 8 + mcap::kFooterRecord + 8 + 8) return false;
    std::string tail;
    if (!src_->read(size - mcap::kFooterRecord - 8, mcap::kFooterRecord + 8, tail) ||
        tail.size() != mcap::kFooterRecord + 8 || std::memcmp(tail.data() + mcap::kFooterRecord, mcap::kMagic, 8) != 0) {
      return false;
    }
    ByteCursor f(tail.data(), mcap::kFooterRecord);
    uint8_t op;
    uint64_t len, summary_start, summary_offset_start;
    if (!f.u8(op) || !f.u64(len) || op != mcap::kFooter || len != 20 || !f.u64(summary_start) ||
        !f.u64(summary_offset_start)) {
      return false;
    }
    const uint64_t footer_pos = size - mcap::kFooterRecord - 8;
    if (summary_start == 0 || summary_start < 8 || summary_start >= footer_pos ||
        footer_pos - summary_start > kMaxSection) {
      return false;
    }
    std::string summary;
    if (!src_->read(summary_start, footer_pos - summary_start, summary)) return false;
    struct ChunkIndex {
      uint64_t offset, length, index_length;
      std::map<uint16_t, uint64_t> index_offsets;
      std::string compression;
    };
    std::vector<ChunkIndex> indexes;
    ByteCursor c(summary);
    while (c.left() > 0) {
      std::string_view body;
      if (!c.u8(op) || !c.u64(len) || !c.view(len, body)) return false;  // damaged: walk instead
      ByteCursor b(body);
      if (op == mcap::kSchema) {
        schema(b);
      } else if (op == mcap::kChannel) {
        channel(b, 0);
      } else if (op == mcap::kChunkIndex) {
        ChunkIndex ci;
        uint64_t t0, t1, stored, usize;
        uint32_t map_len;
        if (!b.u64(t0) || !b.u64(t1) || !b.u64(ci.offset) || !b.u64(ci.length) || !b.u32(map_len) ||
            map_len % 10 != 0 || map_len > b.left()) {
          return false;
        }
        for (uint32_t k = 0; k < map_len / 10; ++k) {
          uint16_t ch;
          uint64_t off;
          b.u16(ch);
          b.u64(off);
          ci.index_offsets[ch] = off;
        }
        if (!b.u64(ci.index_length) || !b.str32(ci.compression) || !b.u64(stored) || !b.u64(usize)) return false;
        indexes.push_back(std::move(ci));
      }
    }
    if (indexes.empty()) return false;  // no chunks (or messages outside chunks): walk the file
    std::sort(indexes.begin(), indexes.end(), [](auto& a, auto& b) { return a.offset < b.offset; });
    for (std::size_t k = 0; k < indexes.size() && !cancelled; ++k) {
      const ChunkIndex& ci = indexes[k];
      if (ci.offset >= size || ci.length > size - ci.offset || ci.length < mcap::kRecordPrefix) {
        contents.issue(k + 1, "chunk index " + std::to_string(k + 1) + " points outside the file, skipped");
        continue;
      }
      std::string head;
      src_->read(ci.offset, static_cast<std::size_t>(std::min<uint64_t>(ci.length, 128 + ci.compression.size())), head);
      ByteCursor hc(head);
      ChunkHeader h;
      if (!hc.u8(op) || !hc.u64(len) || op != mcap::kChunk || len + mcap::kRecordPrefix != ci.length ||
          !parseChunkHeader(hc, h) || h.stored > len - h.records_offset) {
        contents.issue(k + 1, "chunk " + std::to_string(k + 1) + " does not match its index, skipped");
        continue;
      }
      ChunkRef ref{ci.offset + mcap::kRecordPrefix + h.records_offset, h.stored, h.size, mcapCompression(h.compression), h.crc};
      if (ref.compression == ChunkCompression::kUnknown) {
        contents.issue(k + 1, "chunk " + std::to_string(k + 1) + " has a compression we do not read ('" +
                                  h.compression + "'; zstd, lz4 and none are read), skipped");
        continue;
      }
      bool walk = ci.index_offsets.empty() || ci.index_length == 0;
      for (const auto& [ch, off] : ci.index_offsets) {
        auto it = channels_.find(ch);
        if (it == channels_.end() || BagContents::eager(contents.use(it->second))) walk = true;
      }
      chunks.push_back(ref);
      const auto chunk_id = static_cast<int32_t>(chunks.size() - 1);
      if (walk) {
        walkChunk(chunk_id, k + 1);
      } else {
        messageIndexes(ci.offset + ci.length, ci.index_length, chunk_id, k + 1);
      }
      progress(static_cast<double>(k + 1) / indexes.size());
    }
    return true;
  }

  // Without a usable summary: every record from the start, up to the first damage.
  void walkFile() {
    SequentialReader r(*src_, 8);
    uint64_t index = 0;
    std::string body;
    while (r.left() > 0 && !cancelled) {
      ++index;
      const char* p;
      if (!r.peek(static_cast<std::size_t>(std::min<uint64_t>(r.left(), mcap::kRecordPrefix)), p) ||
          r.left() < mcap::kRecordPrefix) {
        cutShort(index);
        return;
      }
      uint8_t op = static_cast<uint8_t>(p[0]);
      uint64_t len;
      std::memcpy(&len, p + 1, 8);
      if (len > r.left() - mcap::kRecordPrefix) {
        cutShort(index);
        return;
      }
      const uint64_t content_pos = r.position() + mcap::kRecordPrefix;
      r.skip(mcap::kRecordPrefix);
      if (op == mcap::kDataEnd || op == mcap::kFooter) return;
      if (op == mcap::kMessage && len >= mcap::kMessageFixed) {
        const char* m;
        r.peek(mcap::kMessageFixed, m);
        uint16_t ch;
        uint64_t log_time;
        std::memcpy(&ch, m, 2);
        std::memcpy(&log_time, m + 6, 8);
        MessageRef ref{content_pos + mcap::kMessageFixed, static_cast<uint32_t>(std::min<uint64_t>(len - mcap::kMessageFixed, UINT32_MAX - 1)), -1};
        auto it = channels_.find(ch);
        if (it != channels_.end() && BagContents::eager(contents.use(it->second))) {
          r.take(static_cast<std::size_t>(len), body);
          message(ch, log_time, ref, std::string_view(body).substr(mcap::kMessageFixed), index);
        } else {
          r.skip(len);
          message(ch, log_time, ref, {}, index);
        }
      } else if (op == mcap::kSchema || op == mcap::kChannel || op == mcap::kChunk) {
        if (len > kMaxSection || !r.take(static_cast<std::size_t>(len), body)) {
          cutShort(index);
          return;
        }
        ByteCursor b(body);
        if (op == mcap::kSchema) {
          schema(b);
        } else if (op == mcap::kChannel) {
          channel(b, index);
        } else {
          ChunkHeader h;
          if (!parseChunkHeader(b, h) || h.stored > b.left()) {
            contents.issue(index, "malformed chunk skipped");
            continue;
          }
          ChunkRef ref{content_pos + h.records_offset, h.stored, h.size, mcapCompression(h.compression), h.crc};
          if (ref.compression == ChunkCompression::kUnknown) {
            contents.issue(index, "a chunk has a compression we do not read ('" + h.compression +
                                      "'; zstd, lz4 and none are read), skipped");
            continue;
          }
          chunks.push_back(ref);
          walkChunkBytes(std::string_view(b.ptr(), h.stored), static_cast<int32_t>(chunks.size() - 1), index);
        }
      } else {
        r.skip(len);
      }
      if (index % 256 == 0) progress(static_cast<double>(r.position()) / std::max<uint64_t>(1, src_->size()));
    }
  }

 private:
  void progress(double f) {
    if (options_.progress && !options_.progress(f)) cancelled = true;
  }

  void cutShort(uint64_t index) {
    contents.truncated = true;
    contents.issue(index, "the file ends inside a record (cut short or still being written): read up to its "
                          "last whole chunk");
  }

  void schema(ByteCursor& b) {
    uint16_t id;
    std::string name, encoding;
    if (!b.u16(id) || !b.str32(name) || !b.str32(encoding)) return;
    schemas_[id] = name;
  }

  void channel(ByteCursor& b, uint64_t where) {
    uint16_t id, schema;
    std::string topic, encoding;
    if (!b.u16(id) || !b.u16(schema) || !b.str32(topic) || !b.str32(encoding)) {
      return contents.issue(where, "malformed channel record skipped");
    }
    if (channels_.count(id)) return;  // the summary repeats the channels
    auto s = schemas_.find(schema);
    std::string type = s == schemas_.end() ? "(no schema)" : s->second;
    const bool ours = (dialect_ == MessageDialect::kCdr && encoding == "cdr") ||
                      (dialect_ == MessageDialect::kRos1 && encoding == "ros1");
    if (!ours) type += " [" + encoding + "]";  // not decoded: reported as an unused topic
    channels_[id] = contents.topic(topic, type);
  }

  void message(uint16_t ch, uint64_t log_time, const MessageRef& ref, std::string_view data, uint64_t where) {
    auto it = channels_.find(ch);
    if (it == channels_.end()) return contents.issue(where, "message on an unknown channel " + std::to_string(ch) + " skipped");
    contents.add(it->second, log_time, ref, data, where);
  }

  void walkChunk(int32_t chunk_id, uint64_t where) {
    const ChunkRef& ref = chunks[static_cast<std::size_t>(chunk_id)];
    std::string stored;
    if (!src_->read(ref.pos, static_cast<std::size_t>(ref.stored_size), stored) || stored.size() != ref.stored_size) {
      return contents.issue(where, "chunk " + std::to_string(where) + " cannot be read, skipped");
    }
    walkChunkBytes(stored, chunk_id, where);
  }

  void walkChunkBytes(std::string_view stored, int32_t chunk_id, uint64_t where) {
    ChunkRef& ref = chunks[static_cast<std::size_t>(chunk_id)];
    std::string data, error;
    if (!decompressChunk(ref.compression, stored, ref.size, data, error)) {
      return contents.issue(where, error + ", skipped");
    }
    if (ref.crc != 0 && crc32Of(data) != ref.crc) return contents.issue(where, "a chunk fails its CRC check, skipped");
    ByteCursor c(data);
    while (c.left() > 0) {
      const std::size_t at = c.offset();
      uint8_t op;
      uint64_t len;
      std::string_view body;
      if (!c.u8(op) || !c.u64(len) || !c.view(len, body)) {
        return contents.issue(where, "a chunk ends inside a record");
      }
      ByteCursor b(body);
      if (op == mcap::kSchema) {
        schema(b);
      } else if (op == mcap::kChannel) {
        channel(b, where);
      } else if (op == mcap::kMessage) {
        uint16_t ch;
        uint32_t seq;
        uint64_t log_time, pub;
        if (!b.u16(ch) || !b.u32(seq) || !b.u64(log_time) || !b.u64(pub)) {
          contents.issue(where, "malformed message skipped");
          continue;
        }
        MessageRef m{at + mcap::kRecordPrefix + mcap::kMessageFixed, static_cast<uint32_t>(b.left()), chunk_id};
        message(ch, log_time, m, std::string_view(b.ptr(), b.left()), where);
      }
    }
  }

  void messageIndexes(uint64_t pos, uint64_t length, int32_t chunk_id, uint64_t where) {
    std::string bytes;
    if (length > kMaxSection || !src_->read(pos, static_cast<std::size_t>(length), bytes) || bytes.size() != length) {
      contents.issue(where, "message indexes of chunk " + std::to_string(where) + " cannot be read; walking it");
      return walkChunk(chunk_id, where);
    }
    ByteCursor c(bytes);
    while (c.left() > 0) {
      uint8_t op;
      uint64_t len;
      std::string_view body;
      if (!c.u8(op) || !c.u64(len) || !c.view(len, body)) break;
      if (op != mcap::kMessageIndex) continue;
      ByteCursor b(body);
      uint16_t ch;
      uint32_t n;
      if (!b.u16(ch) || !b.u32(n) || n > b.left() || n % 16 != 0) continue;
      auto it = channels_.find(ch);
      for (uint32_t k = 0; k < n / 16; ++k) {
        uint64_t t, off;
        b.u64(t);
        b.u64(off);
        if (it == channels_.end()) continue;
        contents.add(it->second, t, MessageRef{off, MessageRef::kSizeFromRecord, chunk_id}, {}, where);
      }
    }
  }

  std::shared_ptr<const ByteSource> src_;
  const McapReadOptions& options_;
  MessageDialect dialect_;
  std::map<uint16_t, std::string> schemas_;
  std::map<uint16_t, uint32_t> channels_;
};

Result<Recording> readFrom(std::shared_ptr<const ByteSource> src, const std::string& path, const McapReadOptions& o) {
  using R = Result<Recording>;
  std::string head;
  src->read(0, 8 + 4096, head);
  if (head.size() < 8 || std::memcmp(head.data(), mcap::kMagic, 5) != 0) {
    return R::failure(head.empty() ? path + " is empty" : path + " is not an MCAP file (no MCAP magic)");
  }
  if (head[5] != '0') return R::failure(path + " is MCAP of major version '" + std::string(1, head[5]) + "' (only 0 is read)");
  // The Header record: its profile says how messages are encoded ("ros1"; else ROS 2's CDR).
  ByteCursor c(head.data() + 8, head.size() - 8);
  uint8_t op = 0;
  uint64_t len = 0;
  std::string profile;
  if (!c.u8(op) || !c.u64(len) || op != mcap::kHeader || !c.str32(profile)) {
    return R::failure(path + " is cut short or damaged: no MCAP header record after the magic");
  }
  const MessageDialect d = profile == "ros1" ? MessageDialect::kRos1 : MessageDialect::kCdr;
  Indexer ix(src, d, o);
  if (!ix.fromSummary()) {
    if (ix.cancelled) return R::failure("cancelled");
    Indexer walker(src, d, o);
    walker.walkFile();
    if (walker.cancelled) return R::failure("cancelled");
    auto payloads = std::make_shared<McapPayloads>(std::make_shared<ChunkCache>(src, std::move(walker.chunks)));
    return walker.contents.finish({"mcap", path, o.scan_topic}, std::move(payloads));
  }
  if (ix.cancelled) return R::failure("cancelled");
  auto payloads = std::make_shared<McapPayloads>(std::make_shared<ChunkCache>(src, std::move(ix.chunks)));
  return ix.contents.finish({"mcap", path, o.scan_topic}, std::move(payloads));
}

}  // namespace

bool looksLikeMcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char b[5] = {};
  in.read(b, 5);
  return in.gcount() == 5 && std::memcmp(b, mcap::kMagic, 5) == 0;
}

Result<Recording> readMcap(const std::string& path, const McapReadOptions& options) {
  std::string error;
  auto src = openFileSource(path, error);
  if (!src) return Result<Recording>::failure(error);
  return readFrom(std::move(src), path, options);
}

Result<Recording> parseMcap(const std::string& bytes, const std::string& name, const McapReadOptions& options) {
  return readFrom(memorySource(bytes), name, options);
}

}  // namespace lidarmap::io
