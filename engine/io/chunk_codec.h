#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace lidarmap::io {

// Chunk compressions of the bag formats we read: MCAP "zstd" and "lz4" (LZ4 frame format),
// ROS 1 "bz2" and "lz4" (roslz4's frame format).
enum class ChunkCompression : uint8_t { kNone, kZstd, kLz4Frame, kBz2, kRosLz4, kUnknown };

ChunkCompression mcapCompression(std::string_view name);
const char* compressionName(ChunkCompression c);

// Decompresses into `out` (exactly `uncompressed_size` bytes expected). False with a reason.
bool decompressChunk(ChunkCompression c, std::string_view in, uint64_t uncompressed_size,
                     std::string& out, std::string& error);
// Compresses for MCAP (zstd or LZ4 frame); kNone copies.
std::string compressChunk(ChunkCompression c, std::string_view in);

// CRC-32 (ISO-HDLC, zlib's), as MCAP uses it.
uint32_t crc32Of(std::string_view data, uint32_t crc = 0);

}  // namespace lidarmap::io
