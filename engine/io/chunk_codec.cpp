#include "io/chunk_codec.h"

#include <bzlib.h>
#include <lz4frame.h>
#include <roslz4/lz4s.h>
#include <zlib.h>
#include <zstd.h>

namespace lidarmap::io {
namespace {
// Larger than any chunk a sane writer makes; larger sizes are corruption, not an allocation.
constexpr uint64_t kMaxChunk = 256ull << 20;
}  // namespace

ChunkCompression mcapCompression(std::string_view name) {
  if (name.empty()) return ChunkCompression::kNone;
  if (name == "zstd") return ChunkCompression::kZstd;
  if (name == "lz4") return ChunkCompression::kLz4Frame;
  return ChunkCompression::kUnknown;
}

const char* compressionName(ChunkCompression c) {
  switch (c) {
    case ChunkCompression::kNone: return "";
    case ChunkCompression::kZstd: return "zstd";
    case ChunkCompression::kLz4Frame: return "lz4";
    case ChunkCompression::kBz2: return "bz2";
    case ChunkCompression::kRosLz4: return "lz4";
    case ChunkCompression::kUnknown: break;
  }
  return "unknown";
}

bool decompressChunk(ChunkCompression c, std::string_view in, uint64_t size, std::string& out,
                     std::string& error) {
  if (size > kMaxChunk) {
    error = "chunk of " + std::to_string(size) + " bytes is too large";
    return false;
  }
  if (c == ChunkCompression::kZstd) {
    // The frame says its size: a chunk that declares another is damaged (and not allocated).
    const unsigned long long framed = ZSTD_getFrameContentSize(in.data(), in.size());
    if (framed == ZSTD_CONTENTSIZE_ERROR || (framed != ZSTD_CONTENTSIZE_UNKNOWN && framed != size)) {
      error = "zstd chunk does not decompress: not a zstd frame of the declared size";
      return false;
    }
  }
  out.resize(size);
  switch (c) {
    case ChunkCompression::kNone:
      if (in.size() != size) {
        error = "uncompressed chunk has the wrong size";
        return false;
      }
      out.assign(in.data(), in.size());
      return true;
    case ChunkCompression::kZstd: {
      const std::size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
      if (ZSTD_isError(n) || n != size) {
        error = std::string("zstd chunk does not decompress: ") +
                (ZSTD_isError(n) ? ZSTD_getErrorName(n) : "wrong size");
        return false;
      }
      return true;
    }
    case ChunkCompression::kLz4Frame: {
      LZ4F_dctx* ctx = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
        error = "lz4: no decompression context";
        return false;
      }
      std::size_t done_in = 0, done_out = 0;
      std::size_t rc = 1;
      while (rc != 0 && done_in < in.size()) {
        std::size_t src = in.size() - done_in, dst = out.size() - done_out;
        rc = LZ4F_decompress(ctx, out.data() + done_out, &dst, in.data() + done_in, &src, nullptr);
        if (LZ4F_isError(rc)) break;
        done_in += src;
        done_out += dst;
        if (src == 0 && dst == 0) break;
      }
      LZ4F_freeDecompressionContext(ctx);
      if (LZ4F_isError(rc) || done_out != size) {
        error = std::string("lz4 chunk does not decompress: ") +
                (LZ4F_isError(rc) ? LZ4F_getErrorName(rc) : "wrong size");
        return false;
      }
      return true;
    }
    case ChunkCompression::kBz2: {
      unsigned int n = static_cast<unsigned int>(size);
      const int rc = BZ2_bzBuffToBuffDecompress(out.data(), &n, const_cast<char*>(in.data()),
                                                static_cast<unsigned int>(in.size()), 0, 0);
      if (rc != BZ_OK) {
        error = "bz2 chunk does not decompress (code " + std::to_string(rc) + ")";
        return false;
      }
      out.resize(n);
      return true;
    }
    case ChunkCompression::kRosLz4: {
      unsigned int n = static_cast<unsigned int>(size);
      const int rc = roslz4_buffToBuffDecompress(const_cast<char*>(in.data()),
                                                 static_cast<unsigned int>(in.size()), out.data(), &n);
      if (rc != ROSLZ4_OK) {
        error = "lz4 chunk does not decompress (code " + std::to_string(rc) + ")";
        return false;
      }
      out.resize(n);
      return true;
    }
    case ChunkCompression::kUnknown: break;
  }
  error = "unknown compression";
  return false;
}

std::string compressChunk(ChunkCompression c, std::string_view in) {
  std::string out;
  if (c == ChunkCompression::kZstd) {
    out.resize(ZSTD_compressBound(in.size()));
    // Level 3 (zstd's default): ~4x on telegram-laden chunks at a few hundred MB/s.
    const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
    out.resize(ZSTD_isError(n) ? 0 : n);
  } else if (c == ChunkCompression::kLz4Frame) {
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentSize = in.size();
    out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
    out.resize(LZ4F_isError(n) ? 0 : n);
  } else {
    out.assign(in.data(), in.size());
  }
  return out;
}

uint32_t crc32Of(std::string_view data, uint32_t crc) {
  uLong c = crc;
  const auto* p = reinterpret_cast<const Bytef*>(data.data());
  std::size_t left = data.size();
  while (left > 0) {
    const auto n = static_cast<uInt>(std::min<std::size_t>(left, 1u << 30));
    c = ::crc32(c, p, n);
    p += n;
    left -= n;
  }
  return static_cast<uint32_t>(c);
}

}  // namespace lidarmap::io
