#pragma once

#include <cstdint>

// MCAP's framing (https://mcap.dev/spec, major version 0): magic, then records of
// <opcode u8><content length u64><content>, little endian throughout.
namespace lidarmap::io::mcap {

inline constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
inline constexpr uint8_t kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04,
                         kMessage = 0x05, kChunk = 0x06, kMessageIndex = 0x07, kChunkIndex = 0x08,
                         kAttachment = 0x09, kAttachmentIndex = 0x0A, kStatistics = 0x0B,
                         kMetadata = 0x0C, kMetadataIndex = 0x0D, kSummaryOffset = 0x0E,
                         kDataEnd = 0x0F;
// A record's opcode and length.
inline constexpr uint64_t kRecordPrefix = 9;
// A Message record's fixed fields: channel_id u16, sequence u32, log_time u64, publish_time u64.
inline constexpr uint64_t kMessageFixed = 22;
// The Footer record (prefix + summary_start u64, summary_offset_start u64, summary_crc u32).
inline constexpr uint64_t kFooterRecord = kRecordPrefix + 20;

}  // namespace lidarmap::io::mcap
