#include "io/ros_bag_reader.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>

#include "io/bag_contents.h"
#include "io/byte_cursor.h"
#include "io/byte_source.h"

namespace lidarmap::io {
namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicLen = 13;
constexpr uint8_t kOpMessage = 0x02, kOpBagHeader = 0x03, kOpIndex = 0x04, kOpChunk = 0x05,
                  kOpChunkInfo = 0x06, kOpConnection = 0x07;
// A record header or body larger than this is treated as corruption, not allocated.
constexpr uint32_t kMaxRecordPart = 512u * 1024u * 1024u;

using Fields = std::map<std::string, std::string>;

// Record header: a sequence of (uint32 len, "name=value").
bool parseFields(std::string_view bytes, Fields& out) {
  ByteCursor c(bytes);
  while (c.left() > 0) {
    uint32_t len;
    std::string_view f;
    if (!c.u32(len) || !c.view(len, f)) return false;
    const auto eq = f.find('=');
    if (eq == std::string_view::npos) return false;
    out.emplace(std::string(f.substr(0, eq)), std::string(f.substr(eq + 1)));
  }
  return true;
}

template <typename T>
bool fieldAs(const Fields& f, const char* name, T& v) {
  auto it = f.find(name);
  if (it == f.end() || it->second.size() != sizeof(T)) return false;
  std::memcpy(&v, it->second.data(), sizeof(T));
  return true;
}

uint64_t rosTimeNs(const Fields& f) {
  auto it = f.find("time");
  if (it == f.end() || it->second.size() != 8) return 0;
  uint32_t sec = 0, nsec = 0;
  std::memcpy(&sec, it->second.data(), 4);
  std::memcpy(&nsec, it->second.data() + 4, 4);
  return uint64_t{sec} * 1000000000ull + nsec;
}

// Records in memory (a decompressed chunk) or in the file, read front to back.
class RecordStream {
 public:
  virtual ~RecordStream() = default;
  virtual uint64_t left() const = 0;
  virtual uint64_t position() const = 0;  // offset of the next byte (file or chunk)
  virtual bool take(std::size_t n, std::string& out) = 0;
  virtual bool skip(uint64_t n) = 0;
};

class FileRecords : public RecordStream {
 public:
  FileRecords(SequentialReader& r, uint64_t end) : r_(r), end_(end) {}
  uint64_t left() const override { return end_ > r_.position() ? end_ - r_.position() : 0; }
  uint64_t position() const override { return r_.position(); }
  bool take(std::size_t n, std::string& out) override { return n <= left() && r_.take(n, out); }
  bool skip(uint64_t n) override { return n <= left() && r_.skip(n); }

 private:
  SequentialReader& r_;
  uint64_t end_;
};

class MemoryRecords : public RecordStream {
 public:
  explicit MemoryRecords(const std::string& b) : b_(b) {}
  uint64_t left() const override { return b_.size() - pos_; }
  uint64_t position() const override { return pos_; }
  bool take(std::size_t n, std::string& out) override {
    if (n > left()) return false;
    out.assign(b_, pos_, n);
    pos_ += n;
    return true;
  }
  bool skip(uint64_t n) override {
    if (n > left()) return false;
    pos_ += static_cast<std::size_t>(n);
    return true;
  }

 private:
  const std::string& b_;
  std::size_t pos_ = 0;
};

// Walks a bag's records once, filling BagContents with references to the messages.
class Walker {
 public:
  Walker(const ByteSource& src, const std::function<bool(double)>* progress)
      : src_(src), progress_(progress), contents(MessageDialect::kRos1) {}

  void run() {
    SequentialReader reader(src_, kMagicLen);
    FileRecords top(reader, src_.size());
    records(top, -1, true);
  }

  BagContents contents;
  std::vector<ChunkRef> chunks;
  bool cancelled = false;
  // Topics and message counts, for listBagTopics.
  std::map<uint32_t, std::pair<std::string, std::string>> connection_names;
  std::map<uint32_t, uint64_t> connection_messages;

 private:
  // `chunk` < 0: records in the file (refs are file offsets); else in decompressed chunk `chunk`.
  void records(RecordStream& s, int32_t chunk, bool top) {
    uint64_t index = 0;
    std::string header, data;
    while (s.left() > 0 && !cancelled) {
      ++index;
      std::string len;
      uint32_t hlen = 0, dlen = 0;
      if (!s.take(4, len) || (std::memcpy(&hlen, len.data(), 4), hlen > kMaxRecordPart) || !s.take(hlen, header)) {
        contents.truncated = true;
        contents.issue(index, top ? "the file ends inside a record header (cut short or still being written)"
                                  : "a chunk ends inside a record header");
        return;
      }
      if (!s.take(4, len) || (std::memcpy(&dlen, len.data(), 4), dlen > kMaxRecordPart) || s.left() < dlen) {
        contents.truncated = true;
        contents.issue(index, top ? "the file ends inside a record (cut short or still being written): "
                                    "the rest is lost"
                                  : "a chunk ends inside a record");
        return;
      }
      const uint64_t data_pos = s.position();
      Fields f;
      uint8_t op = 0;
      if (!parseFields(header, f)) {
        contents.issue(index, "malformed record header skipped");
        s.skip(dlen);
        continue;
      }
      if (!fieldAs(f, "op", op)) {
        contents.issue(index, "record without op code skipped");
        s.skip(dlen);
        continue;
      }
      switch (op) {
        case kOpConnection:
          s.take(dlen, data);
          connection(f, data, index);
          break;
        case kOpMessage: message(s, f, dlen, data_pos, chunk, index); break;
        case kOpChunk:
          if (top) {
            chunkRecord(s, f, dlen, data_pos, index);
          } else {
            s.skip(dlen);
          }
          break;
        case kOpBagHeader:
        case kOpIndex:
        case kOpChunkInfo: s.skip(dlen); break;
        default:
          contents.issue(index, "unknown record op " + std::to_string(op) + " skipped");
          s.skip(dlen);
      }
      if (top && progress_ && *progress_ && (index % 64) == 0) {
        if (!(*progress_)(static_cast<double>(s.position()) / std::max<uint64_t>(1, src_.size()))) cancelled = true;
      }
    }
  }

  void connection(const Fields& f, const std::string& data, uint64_t where) {
    uint32_t id;
    if (!fieldAs(f, "conn", id)) return contents.issue(where, "connection record without id skipped");
    Fields inner;
    if (!parseFields(data, inner)) return contents.issue(where, "malformed connection header skipped");
    if (conn_topic_.count(id)) return;  // the index section repeats the connections
    auto t = f.find("topic");
    const std::string topic = t != f.end() ? t->second : inner["topic"];
    conn_topic_[id] = contents.topic(topic, inner["type"]);
    connection_names[id] = {topic, inner["type"]};
  }

  void message(RecordStream& s, const Fields& f, uint32_t dlen, uint64_t data_pos, int32_t chunk, uint64_t where) {
    uint32_t id;
    if (!fieldAs(f, "conn", id)) {
      s.skip(dlen);
      return contents.issue(where, "message without connection id skipped");
    }
    ++connection_messages[id];
    auto it = conn_topic_.find(id);
    if (it == conn_topic_.end()) {
      s.skip(dlen);
      return contents.issue(where, "message on an unknown connection skipped");
    }
    MessageRef ref;
    ref.pos = data_pos;
    ref.size = dlen;
    ref.chunk = chunk;
    if (BagContents::eager(contents.use(it->second))) {
      std::string data;
      s.take(dlen, data);
      contents.add(it->second, rosTimeNs(f), ref, data, where);
    } else {
      s.skip(dlen);
      contents.add(it->second, rosTimeNs(f), ref, {}, where);
    }
  }

  void chunkRecord(RecordStream& s, const Fields& f, uint32_t dlen, uint64_t data_pos, uint64_t where) {
    auto comp = f.find("compression");
    uint32_t size = 0;
    fieldAs(f, "size", size);
    const std::string c = comp == f.end() ? "none" : comp->second;
    if (c == "none") {
      // Read in place: the messages are referenced by their file offsets.
      chunkInPlace(s, data_pos + dlen);
      return;
    }
    ChunkRef ref;
    ref.pos = data_pos;
    ref.stored_size = dlen;
    ref.size = size;
    if (c == "bz2") {
      ref.compression = ChunkCompression::kBz2;
    } else if (c == "lz4") {
      ref.compression = ChunkCompression::kRosLz4;
    } else {
      s.skip(dlen);
      return contents.issue(where, "chunk with unknown compression '" + c + "' skipped");
    }
    if (size > kMaxRecordPart) {
      s.skip(dlen);
      return contents.issue(where, "chunk too large, skipped");
    }
    std::string stored, out, error;
    s.take(dlen, stored);
    if (!decompressChunk(ref.compression, stored, size, out, error)) return contents.issue(where, error + ", skipped");
    ref.size = out.size();
    chunks.push_back(ref);
    MemoryRecords inner(out);
    records(inner, static_cast<int32_t>(chunks.size() - 1), false);
  }

  // An uncompressed chunk's records, walked in the file.
  void chunkInPlace(RecordStream& s, uint64_t end) {
    struct Bounded : RecordStream {
      Bounded(RecordStream& s, uint64_t end) : s_(s), end_(end) {}
      uint64_t left() const override { return end_ > s_.position() ? std::min(end_ - s_.position(), s_.left()) : 0; }
      uint64_t position() const override { return s_.position(); }
      bool take(std::size_t n, std::string& out) override { return n <= left() && s_.take(n, out); }
      bool skip(uint64_t n) override { return n <= left() && s_.skip(n); }
      RecordStream& s_;
      uint64_t end_;
    } inner(s, end);
    records(inner, -1, false);
    s.skip(inner.left());
  }

  const ByteSource& src_;
  const std::function<bool(double)>* progress_;
  std::map<uint32_t, uint32_t> conn_topic_;
};

Status checkMagic(const ByteSource& src, const std::string& path) {
  std::string head;
  src.read(0, 64, head);
  if (head.size() >= kMagicLen && std::memcmp(head.data(), kMagic, kMagicLen) == 0) return Status::success();
  if (head.rfind("#ROSBAG V", 0) == 0) {
    return Status::failure(path + " is a ROS bag of another version (only V2.0 is read): '" +
                           head.substr(0, head.find('\n')) + "'");
  }
  return Status::failure(head.empty() ? path + " is empty" : path + " is not a ROS 1 bag (no '#ROSBAG V2.0' header)");
}

Result<Recording> readFrom(std::shared_ptr<const ByteSource> src, const std::string& path,
                           const BagReadOptions& options) {
  if (auto st = checkMagic(*src, path); !st) return Result<Recording>::failure(st.error());
  Walker w(*src, &options.progress);
  w.run();
  if (w.cancelled) return Result<Recording>::failure("cancelled");
  auto cache = std::make_shared<ChunkCache>(src, std::move(w.chunks));
  auto payloads = std::make_shared<ChunkedPayloads>(std::move(cache));
  return w.contents.finish({"rosbag", path, options.scan_topic}, std::move(payloads));
}

}  // namespace

bool looksLikeRosBag(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char b[kMagicLen] = {};
  in.read(b, kMagicLen);
  return in.gcount() == static_cast<std::streamsize>(kMagicLen) && std::memcmp(b, kMagic, kMagicLen) == 0;
}

Result<std::vector<BagTopic>> listBagTopics(const std::string& path) {
  using R = Result<std::vector<BagTopic>>;
  std::string error;
  auto src = openFileSource(path, error);
  if (!src) return R::failure(error);
  if (auto st = checkMagic(*src, path); !st) return R::failure(st.error());
  Walker w(*src, nullptr);
  w.run();
  std::map<std::string, BagTopic> by_topic;
  for (const auto& [id, name] : w.connection_names) {
    BagTopic& t = by_topic[name.first];
    t.topic = name.first;
    t.type = name.second;
    t.messages += w.connection_messages[id];
  }
  std::vector<BagTopic> out;
  for (auto& [name, t] : by_topic) out.push_back(t);
  return out;
}

Result<Recording> readRosBag(const std::string& path, const BagReadOptions& options) {
  std::string error;
  auto src = openFileSource(path, error);
  if (!src) return Result<Recording>::failure(error);
  return readFrom(std::move(src), path, options);
}

Result<Recording> parseRosBag(const std::string& bytes, const std::string& name, const BagReadOptions& options) {
  return readFrom(memorySource(bytes), name, options);
}

}  // namespace lidarmap::io
