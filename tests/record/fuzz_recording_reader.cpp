// libFuzzer: any bytes as a recording give blocks, damage or an end, never a
// crash, and the reader always makes progress. The first byte says how the
// rest is used, so that the fuzzer also gets behind the checksums:
//   mode 0: the bytes are the file, as they are;
//   mode 1: a valid file header, then the bytes, every block CRC made to fit;
//   mode 2: the bytes are the file, the header's and every block's CRC made to fit;
//   mode 3: a valid file with one stored block whose payload is the bytes (its
//           record count taken from the payload's own two leading varints).
// Every block read must encode again to a block that decodes to the same
// records (compared by encoding those once more).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/crc32.hpp"
#include "record/block_codec.hpp"
#include "record/recording_file.hpp"
#include "record/recording_format.hpp"

namespace {

using namespace mwd::record;

void put_u32_at(std::string& b, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) b[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}
std::uint32_t get_u32_at(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= std::uint32_t{static_cast<unsigned char>(b[at + i])} << (8 * i);
  return v;
}

// Gives every block header that parses, from at on, the CRC its bytes need.
void fix_block_crcs(std::string& file, std::size_t at) {
  while (at + kBlockHeaderBytes <= file.size()) {
    BlockHeader h;
    std::string error;
    const std::string_view rest = std::string_view(file).substr(at);
    if (parse_block_header(rest, h, error) != BlockStatus::ok) {
      at = file.find(kBlockMagic, at + 1);
      if (at == std::string::npos) return;
      continue;
    }
    if (rest.size() < kBlockHeaderBytes + h.stored_bytes) return;
    std::string crc_input(rest.substr(0, 20));
    crc_input += rest.substr(kBlockHeaderBytes, h.stored_bytes);
    put_u32_at(file, at + 20, mwd::crc32(crc_input));
    at += kBlockHeaderBytes + h.stored_bytes;
  }
}

// The number of records a payload says it holds: its first two varints.
std::uint32_t payload_records(std::string_view p) {
  std::uint64_t sum = 0;
  std::size_t at = 0;
  for (int n = 0; n < 2; ++n) {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64 && at < p.size(); shift += 7) {
      const auto byte = static_cast<unsigned char>(p[at++]);
      v |= std::uint64_t{byte & 0x7Fu} << shift;
      if (!(byte & 0x80)) break;
    }
    sum += v;
  }
  return sum > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(sum);
}

std::string stored_block(std::string_view payload) {
  std::string b(kBlockMagic);
  b.append(20, '\0');
  put_u32_at(b, 4, static_cast<std::uint32_t>(payload.size()));
  put_u32_at(b, 8, static_cast<std::uint32_t>(payload.size()));
  put_u32_at(b, 12, payload_records(payload));
  b[16] = static_cast<char>(Codec::none);
  std::string crc_input = b.substr(0, 20);
  crc_input += payload;
  put_u32_at(b, 20, mwd::crc32(crc_input));
  b += payload;
  return b;
}

std::string make_file(std::uint8_t mode, std::string_view rest) {
  switch (mode) {
    case 1: {
      std::string file = encode_file_header("{}");
      const std::size_t at = file.size();
      file += rest;
      fix_block_crcs(file, at);
      return file;
    }
    case 2: {
      std::string file(rest);
      if (file.size() < kFileHeaderBytes) return file;
      const std::uint32_t json_bytes = get_u32_at(file, 12);
      if (json_bytes > file.size() - kFileHeaderBytes) return file;
      std::string crc_input = file.substr(8, 8);
      crc_input += file.substr(kFileHeaderBytes, json_bytes);
      put_u32_at(file, 16, mwd::crc32(crc_input));
      fix_block_crcs(file, kFileHeaderBytes + json_bytes);
      return file;
    }
    case 3: return encode_file_header("{}") + stored_block(rest);
    default: return std::string(rest);
  }
}

bool names_file_and_offset(const std::string& message, const std::string& name) {
  return message.rfind(name + ": offset ", 0) == 0;
}

// The records of one block encode again, and that block decodes to records
// that encode to the very same bytes.
void check_reencodes(const std::vector<Record>& records, int level) {
  std::string block, error;
  if (!encode_block(records, level, block, error)) __builtin_trap();
  std::vector<Record> again;
  std::size_t at = 0;
  while (at < block.size()) {  // one block, or several for a very large one
    BlockHeader h;
    const std::string_view rest = std::string_view(block).substr(at);
    if (parse_block_header(rest, h, error) != BlockStatus::ok) __builtin_trap();
    if (rest.size() < kBlockHeaderBytes + h.stored_bytes) __builtin_trap();
    if (!decode_block(rest, h, again, error)) __builtin_trap();
    at += kBlockHeaderBytes + h.stored_bytes;
  }
  if (again.size() != records.size()) __builtin_trap();
  std::string block2;
  if (!encode_block(again, level, block2, error)) __builtin_trap();
  if (block2 != block) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto mode = static_cast<std::uint8_t>(data[0] & 3);
  const int level = (data[0] & 4) ? 1 : 0;
  const std::string file = make_file(mode, std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  const std::string name = "fuzz.mwdrec";

  RecordingReader reader;
  std::string error;
  if (!reader.open_bytes(file, name, error)) {
    if (!names_file_and_offset(error, name)) __builtin_trap();
    return 0;
  }
  // Each step consumes at least one byte (damage) or a block header (a
  // block), and the end is one more: more steps than that is a reader stuck.
  const std::size_t max_steps = file.size() + 2;
  std::vector<Record> records;
  std::uint64_t blocks = 0;
  std::size_t steps = 0;
  while (true) {
    if (++steps > max_steps) __builtin_trap();
    const std::size_t before = records.size();
    const RecordingReader::Step s = reader.next(records);
    if (s == RecordingReader::Step::end) {
      if (records.size() != before) __builtin_trap();
      if (!reader.problem().empty() && !names_file_and_offset(reader.problem(), name)) __builtin_trap();
      break;
    }
    if (s == RecordingReader::Step::damaged) {
      if (records.size() != before) __builtin_trap();  // nothing of a damaged block
      if (!names_file_and_offset(reader.problem(), name)) __builtin_trap();
      if (reader.problem_offset() >= file.size()) __builtin_trap();
      continue;
    }
    ++blocks;
    check_reencodes(std::vector<Record>(records.begin() + static_cast<std::ptrdiff_t>(before), records.end()), level);
  }
  if (reader.blocks() != blocks) __builtin_trap();
  if (reader.damaged_bytes() > file.size()) __builtin_trap();
  // At the end it stays at the end.
  std::vector<Record> more;
  if (reader.next(more) != RecordingReader::Step::end || !more.empty()) __builtin_trap();
  return 0;
}
