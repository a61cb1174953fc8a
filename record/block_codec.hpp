// One block of a recording: records to bytes and back. Frames are stored as
// columns of zigzag varint deltas (seq, monotonic time, UTC minus monotonic,
// each axis, counter, status), which zstd then compresses well; events are
// listed after them with the number of frames that precede each.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "record/recording_format.hpp"

namespace mwd::record {

struct BlockHeader {
  std::uint32_t stored_bytes = 0;  // the payload as written (compressed)
  std::uint32_t raw_bytes = 0;     // the payload before compression
  std::uint32_t records = 0;
  Codec codec = Codec::zstd;
  std::uint32_t crc = 0;  // CRC-32 of the header's first 20 bytes and the stored payload
};

// Appends the records to out as one block (header and payload), or as
// several consecutive blocks when there are more than a block may hold
// (2^19 records), so that a reader never refuses them. zstd_level 0 stores
// the payload uncompressed. Returns false only when compression fails.
bool encode_block(std::span<const Record> records, int zstd_level, std::string& out, std::string& error);

enum class BlockStatus : std::uint8_t { ok, need_more, bad };

// Parses the 24-byte block header at the front of bytes (need_more when
// shorter; bad with a reason for a wrong magic or an impossible length).
BlockStatus parse_block_header(std::string_view bytes, BlockHeader& header, std::string& error) noexcept;

// Checks the CRC and decodes the block whose header was parsed; bytes holds
// the header and at least header.stored_bytes of payload. Appends to out.
// format_version is the file's: version 1 blocks have no temperature column
// (their frames read as kNoTemperature).
bool decode_block(std::string_view bytes, const BlockHeader& header, std::vector<Record>& out, std::string& error,
                  std::uint16_t format_version = kFormatVersion);

}  // namespace mwd::record
