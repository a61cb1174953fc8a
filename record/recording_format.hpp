// The mwdd recording format (docs/recording.md is the reference): a file
// header with a version and a JSON description of the run, then blocks of
// records, each with its own length and CRC-32, zstd-compressed. A record is
// a frame as the link delivered it, or an event placed between two frames:
// a display command that changed processing, a link state change, or a note
// that records were lost before reaching the file.
#pragma once

#include <cstdint>
#include <string_view>

#include "drivers/tool_link.hpp"

namespace mwd::record {

inline constexpr std::string_view kFileMagic{"MWDREC\r\n", 8};
inline constexpr std::string_view kBlockMagic{"MWDB", 4};
// Version 2 adds the tool's temperature to every frame; version 1 files are still read.
inline constexpr std::uint16_t kFormatVersion = 2;
inline constexpr std::uint16_t kOldestFormatVersion = 1;
inline constexpr std::size_t kFileHeaderBytes = 20;   // before the header JSON
inline constexpr std::size_t kBlockHeaderBytes = 24;  // before the block payload
// Limits a reader enforces, so that a damaged length cannot ask for gigabytes.
inline constexpr std::uint32_t kMaxHeaderJsonBytes = 16u << 20;
inline constexpr std::uint32_t kMaxBlockRawBytes = 64u << 20;
inline constexpr std::uint32_t kMaxBlockRecords = 1u << 20;
inline constexpr const char* kFileSuffix = ".mwdrec";

enum class Codec : std::uint8_t { none = 0, zstd = 1 };

enum class RecordKind : std::uint8_t {
  frame = 0,
  calibrate = 1,   // a known reference azimuth for the next sweep (value)
  survey = 2,      // a requested station survey: value is md_m (NaN: none), force
  link_state = 3,  // the link changed state after frame after_seq
  lost = 4,        // count records never reached the file (queue full, disk full, write error)
};
const char* to_string(RecordKind k) noexcept;

struct Record {
  RecordKind kind = RecordKind::frame;
  drivers::RawFrame frame{};  // kind == frame
  double value = 0.0;         // calibrate: azimuth (deg); survey: md_m
  bool force = false;         // survey
  drivers::LinkState link_state = drivers::LinkState::closed;
  std::uint64_t after_seq = 0;  // link_state: the last frame delivered before it
  std::uint64_t count = 0;      // lost
  // Commands: the seq of the frame they took effect before (informational;
  // the position in the stream is what a replay follows).
  std::uint64_t effective_seq = 0;

  static Record of_frame(const drivers::RawFrame& f) noexcept {
    Record r;
    r.frame = f;
    return r;
  }
};

}  // namespace mwd::record
