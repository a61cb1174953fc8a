#include "record/block_codec.hpp"

#include <zstd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>

#include "core/crc32.hpp"
#include "record/little_endian.hpp"

namespace mwd::record {

namespace {

std::uint64_t zigzag(std::int64_t v) noexcept {
  return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63);
}
std::int64_t unzigzag(std::uint64_t v) noexcept {
  return static_cast<std::int64_t>(v >> 1) ^ -static_cast<std::int64_t>(v & 1);
}
// Differences taken in unsigned arithmetic: defined for any two int64.
std::int64_t diff(std::int64_t a, std::int64_t b) noexcept {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) - static_cast<std::uint64_t>(b));
}
std::int64_t add(std::int64_t a, std::int64_t d) noexcept {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) + static_cast<std::uint64_t>(d));
}

void put_varint(std::string& out, std::uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7F) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
}
void put_svarint(std::string& out, std::int64_t v) { put_varint(out, zigzag(v)); }
void put_f64(std::string& out, double v) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xFF));
}

// A bounds-checked cursor over a decoded payload.
class Cursor {
 public:
  explicit Cursor(std::string_view b) : b_(b) {}
  bool varint(std::uint64_t& v) noexcept {
    v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (at_ >= b_.size()) return false;
      const auto byte = static_cast<unsigned char>(b_[at_++]);
      v |= static_cast<std::uint64_t>(byte & 0x7F) << shift;
      if (!(byte & 0x80)) return true;
    }
    return false;  // more than 10 bytes
  }
  bool svarint(std::int64_t& v) noexcept {
    std::uint64_t u = 0;
    if (!varint(u)) return false;
    v = unzigzag(u);
    return true;
  }
  bool u8(std::uint8_t& v) noexcept {
    if (at_ >= b_.size()) return false;
    v = static_cast<std::uint8_t>(b_[at_++]);
    return true;
  }
  bool f64(double& v) noexcept {
    if (b_.size() - at_ < 8) return false;
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i)
      bits |= static_cast<std::uint64_t>(static_cast<unsigned char>(b_[at_ + static_cast<std::size_t>(i)])) << (8 * i);
    at_ += 8;
    v = std::bit_cast<double>(bits);
    return true;
  }
  bool done() const noexcept { return at_ == b_.size(); }
  std::size_t offset() const noexcept { return at_; }

 private:
  std::string_view b_;
  std::size_t at_ = 0;
};

void encode_payload(std::span<const Record> records, std::string& raw) {
  std::vector<const drivers::RawFrame*> frames;
  frames.reserve(records.size());
  std::size_t events = 0;
  for (const Record& r : records) {
    if (r.kind == RecordKind::frame)
      frames.push_back(&r.frame);
    else
      ++events;
  }
  put_varint(raw, frames.size());
  put_varint(raw, events);
  // Each column is the delta to the previous frame's value (the first to 0).
  auto column = [&](auto get) {
    std::int64_t prev = 0;
    for (const drivers::RawFrame* f : frames) {
      const std::int64_t v = get(*f);
      put_svarint(raw, diff(v, prev));
      prev = v;
    }
  };
  column([](const drivers::RawFrame& f) { return static_cast<std::int64_t>(f.seq); });
  column([](const drivers::RawFrame& f) { return f.mono_ns; });
  column([](const drivers::RawFrame& f) { return diff(f.utc_ns, f.mono_ns); });
  for (std::size_t a = 0; a < 3; ++a) column([a](const drivers::RawFrame& f) { return std::int64_t{f.g[a]}; });
  for (std::size_t a = 0; a < 3; ++a) column([a](const drivers::RawFrame& f) { return std::int64_t{f.h[a]}; });
  column([](const drivers::RawFrame& f) { return std::int64_t{f.counter}; });
  column([](const drivers::RawFrame& f) { return std::int64_t{f.status}; });
  column([](const drivers::RawFrame& f) { return std::int64_t{f.temperature}; });  // since version 2
  std::uint64_t before = 0;
  for (const Record& r : records) {
    if (r.kind == RecordKind::frame) {
      ++before;
      continue;
    }
    put_varint(raw, before);
    raw.push_back(static_cast<char>(r.kind));
    switch (r.kind) {
      case RecordKind::calibrate:
        put_f64(raw, r.value);
        put_varint(raw, r.effective_seq);
        break;
      case RecordKind::survey:
        put_f64(raw, r.value);
        raw.push_back(r.force ? 1 : 0);
        put_varint(raw, r.effective_seq);
        break;
      case RecordKind::link_state:
        raw.push_back(static_cast<char>(r.link_state));
        put_varint(raw, r.after_seq);
        break;
      case RecordKind::lost: put_varint(raw, r.count); break;
      case RecordKind::frame: break;
    }
  }
}

bool decode_payload(std::string_view raw, std::uint32_t expected_records, std::vector<Record>& out, std::string& error,
                    std::uint16_t format_version) {
  Cursor c(raw);
  std::uint64_t nframes = 0, nevents = 0;
  if (!c.varint(nframes) || !c.varint(nevents) || nframes + nevents != expected_records || nframes > kMaxBlockRecords ||
      nevents > kMaxBlockRecords) {
    error = "block record counts do not match its header";
    return false;
  }
  std::vector<drivers::RawFrame> frames(nframes);
  out.reserve(out.size() + nframes + nevents);
  bool ok = true;
  auto column = [&](auto set) {
    std::int64_t prev = 0;
    for (drivers::RawFrame& f : frames) {
      std::int64_t d = 0;
      if (!ok || !c.svarint(d)) {
        ok = false;
        return;
      }
      prev = add(prev, d);
      set(f, prev);
    }
  };
  auto in_range = [&](std::int64_t v, std::int64_t lo, std::int64_t hi) {
    if (v < lo || v > hi) ok = false;
    return v;
  };
  column([](drivers::RawFrame& f, std::int64_t v) { f.seq = static_cast<std::uint64_t>(v); });
  column([](drivers::RawFrame& f, std::int64_t v) { f.mono_ns = v; });
  column([](drivers::RawFrame& f, std::int64_t v) { f.utc_ns = add(f.mono_ns, v); });
  for (std::size_t a = 0; a < 3; ++a)
    column([&, a](drivers::RawFrame& f, std::int64_t v) {
      f.g[a] = static_cast<std::int16_t>(in_range(v, -32768, 32767));
    });
  for (std::size_t a = 0; a < 3; ++a)
    column([&, a](drivers::RawFrame& f, std::int64_t v) {
      f.h[a] = static_cast<std::int16_t>(in_range(v, -32768, 32767));
    });
  column([&](drivers::RawFrame& f, std::int64_t v) { f.counter = static_cast<std::uint8_t>(in_range(v, 0, 255)); });
  column([&](drivers::RawFrame& f, std::int64_t v) { f.status = static_cast<std::uint16_t>(in_range(v, 0, 65535)); });
  if (format_version >= 2)
    column([&](drivers::RawFrame& f, std::int64_t v) {
      f.temperature = static_cast<std::int16_t>(in_range(v, -32768, 32767));
    });
  if (!ok) {
    error = "frame columns are damaged";
    return false;
  }
  std::size_t next_frame = 0;
  for (std::uint64_t e = 0; e < nevents; ++e) {
    std::uint64_t before = 0;
    std::uint8_t kind = 0;
    if (!c.varint(before) || !c.u8(kind) || before < next_frame || before > nframes) {
      error = "event " + std::to_string(e) + " is damaged";
      return false;
    }
    while (next_frame < before) out.push_back(Record::of_frame(frames[next_frame++]));
    Record r;
    r.kind = static_cast<RecordKind>(kind);
    std::uint8_t b = 0;
    bool good = false;
    switch (r.kind) {
      case RecordKind::calibrate: good = c.f64(r.value) && std::isfinite(r.value) && c.varint(r.effective_seq); break;
      case RecordKind::survey:
        good = c.f64(r.value) && c.u8(b) && b <= 1 && c.varint(r.effective_seq);
        r.force = b == 1;
        break;
      case RecordKind::link_state:
        good = c.u8(b) && b <= static_cast<std::uint8_t>(drivers::LinkState::down) && c.varint(r.after_seq);
        r.link_state = static_cast<drivers::LinkState>(b);
        break;
      case RecordKind::lost: good = c.varint(r.count); break;
      case RecordKind::frame: break;
    }
    if (!good) {
      error = "event " + std::to_string(e) + " (kind " + std::to_string(kind) + ") is damaged";
      return false;
    }
    out.push_back(r);
  }
  while (next_frame < nframes) out.push_back(Record::of_frame(frames[next_frame++]));
  if (!c.done()) {
    error = "block has " + std::to_string(raw.size() - c.offset()) + " bytes after its last record";
    return false;
  }
  return true;
}

}  // namespace

const char* to_string(RecordKind k) noexcept {
  switch (k) {
    case RecordKind::frame: return "frame";
    case RecordKind::calibrate: return "calibrate";
    case RecordKind::survey: return "survey";
    case RecordKind::link_state: return "link_state";
    case RecordKind::lost: return "lost";
  }
  return "?";
}

namespace {

// The most records one block is given. The reader refuses blocks of more
// than kMaxBlockRecords records or kMaxBlockRawBytes bytes, and a record
// takes at most 110 bytes of payload (a frame: 11 varints of 10 bytes), so
// 2^19 records stay within both limits, zstd's worst-case growth included.
constexpr std::size_t kRecordsPerBlock = std::size_t{1} << 19;
static_assert(kRecordsPerBlock <= kMaxBlockRecords);
static_assert(kRecordsPerBlock * 110 + 64 + (kRecordsPerBlock * 110) / 128 <= kMaxBlockRawBytes);

bool encode_one_block(std::span<const Record> records, int zstd_level, std::string& out, std::string& error) {
  std::string raw;
  raw.reserve(records.size() * 24 + 16);
  encode_payload(records, raw);
  std::string stored;
  Codec codec = Codec::none;
  if (zstd_level > 0) {
    stored.resize(ZSTD_compressBound(raw.size()));
    const std::size_t n = ZSTD_compress(stored.data(), stored.size(), raw.data(), raw.size(), zstd_level);
    if (ZSTD_isError(n)) {
      error = std::string("zstd: ") + ZSTD_getErrorName(n);
      return false;
    }
    stored.resize(n);
    codec = Codec::zstd;
  } else {
    stored = raw;
  }
  const std::size_t start = out.size();
  out.append(kBlockMagic);
  put_u32(out, static_cast<std::uint32_t>(stored.size()));
  put_u32(out, static_cast<std::uint32_t>(raw.size()));
  put_u32(out, static_cast<std::uint32_t>(records.size()));
  out.push_back(static_cast<char>(codec));
  out.append(3, '\0');
  put_u32(out, crc32(std::string_view(out).substr(start, 20), stored));
  out += stored;
  return true;
}

}  // namespace

bool encode_block(std::span<const Record> records, int zstd_level, std::string& out, std::string& error) {
  // More records than one block may hold become several blocks in a row
  // (a reader sees them as any other blocks), not one it would refuse.
  const std::size_t start = out.size();
  do {
    const std::size_t n = std::min(records.size(), kRecordsPerBlock);
    if (!encode_one_block(records.first(n), zstd_level, out, error)) {
      out.resize(start);
      return false;
    }
    records = records.subspan(n);
  } while (!records.empty());
  return true;
}

BlockStatus parse_block_header(std::string_view b, BlockHeader& h, std::string& error) noexcept {
  if (b.size() < kBlockHeaderBytes) return BlockStatus::need_more;
  if (b.substr(0, 4) != kBlockMagic) {
    error = "not a block (bad block magic)";
    return BlockStatus::bad;
  }
  h.stored_bytes = get_u32(b, 4);
  h.raw_bytes = get_u32(b, 8);
  h.records = get_u32(b, 12);
  const auto codec = static_cast<unsigned char>(b[16]);
  h.crc = get_u32(b, 20);
  if (codec > 1 || b[17] || b[18] || b[19]) {
    error = "unknown block codec " + std::to_string(codec);
    return BlockStatus::bad;
  }
  h.codec = static_cast<Codec>(codec);
  if (h.raw_bytes > kMaxBlockRawBytes || h.stored_bytes > kMaxBlockRawBytes || h.records > kMaxBlockRecords ||
      (h.codec == Codec::none && h.stored_bytes != h.raw_bytes)) {
    error = "impossible block lengths";
    return BlockStatus::bad;
  }
  return BlockStatus::ok;
}

bool decode_block(std::string_view b, const BlockHeader& h, std::vector<Record>& out, std::string& error,
                  std::uint16_t format_version) {
  const std::string_view stored = b.substr(kBlockHeaderBytes, h.stored_bytes);
  if (crc32(b.substr(0, 20), stored) != h.crc) {
    error = "block checksum mismatch";
    return false;
  }
  std::string raw;
  std::string_view payload = stored;
  if (h.codec == Codec::zstd) {
    raw.resize(h.raw_bytes);
    const std::size_t n = ZSTD_decompress(raw.data(), raw.size(), stored.data(), stored.size());
    if (ZSTD_isError(n) || n != h.raw_bytes) {
      error = std::string("block does not decompress: ") + (ZSTD_isError(n) ? ZSTD_getErrorName(n) : "wrong length");
      return false;
    }
    payload = raw;
  }
  const std::size_t before = out.size();
  if (!decode_payload(payload, h.records, out, error, format_version)) {
    out.resize(before);
    return false;
  }
  return true;
}

}  // namespace mwd::record
