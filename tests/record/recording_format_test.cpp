// The recording format (record/): blocks and files written and read back
// field by field, the JSON header, and what the reader makes of files that
// are truncated at any byte, damaged, of another version or not recordings.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/crc32.hpp"
#include "record/block_codec.hpp"
#include "record/recording_file.hpp"
#include "record/recording_format.hpp"
#include "record/recording_header.hpp"

namespace mwd::record {
namespace {

using drivers::LinkState;
using drivers::RawFrame;
using Step = RecordingReader::Step;

constexpr std::int64_t kI64Min = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kI64Max = std::numeric_limits<std::int64_t>::max();
constexpr std::uint64_t kU64Max = std::numeric_limits<std::uint64_t>::max();
constexpr std::uint64_t kTwo63 = std::uint64_t{1} << 63;

// ---------------------------------------------------------------- records

RawFrame make_frame(std::uint64_t seq, std::int64_t mono, std::int64_t utc, std::array<std::int16_t, 3> g,
                    std::array<std::int16_t, 3> h, std::uint8_t counter, std::uint16_t status) {
  RawFrame f;
  f.seq = seq;
  f.mono_ns = mono;
  f.utc_ns = utc;
  f.g = g;
  f.h = h;
  f.counter = counter;
  f.status = status;
  return f;
}

Record frame_record(std::uint64_t seq, std::int64_t mono, std::int64_t utc, std::array<std::int16_t, 3> g,
                    std::array<std::int16_t, 3> h, std::uint8_t counter, std::uint16_t status) {
  return Record::of_frame(make_frame(seq, mono, utc, g, h, counter, status));
}

Record calibrate(double azimuth, std::uint64_t effective_seq) {
  Record r;
  r.kind = RecordKind::calibrate;
  r.value = azimuth;
  r.effective_seq = effective_seq;
  return r;
}

Record survey(double md_m, bool force, std::uint64_t effective_seq) {
  Record r;
  r.kind = RecordKind::survey;
  r.value = md_m;
  r.force = force;
  r.effective_seq = effective_seq;
  return r;
}

Record link_event(LinkState s, std::uint64_t after_seq) {
  Record r;
  r.kind = RecordKind::link_state;
  r.link_state = s;
  r.after_seq = after_seq;
  return r;
}

Record lost(std::uint64_t count) {
  Record r;
  r.kind = RecordKind::lost;
  r.count = count;
  return r;
}

constexpr std::array<std::int16_t, 3> kLow{-32768, -32768, -32768};
constexpr std::array<std::int16_t, 3> kHigh{32767, 32767, 32767};

// Every kind of record, the extremes of every frame field (so that the
// deltas between neighbours overflow both ways), events before the first
// frame, between frames, several in a row and after the last frame.
std::vector<Record> every_kind_records() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {
      link_event(LinkState::connecting, 0),
      link_event(LinkState::up, 0),
      frame_record(0, kI64Min, kI64Max, kLow, kHigh, 0, 0),
      calibrate(123.456789, 1),
      survey(nan, false, 1),
      frame_record(kTwo63 - 1, kI64Max, kI64Min, kHigh, kLow, 255, 65535),
      frame_record(kTwo63, -1, 1'700'000'000'123'456'789, {-32768, 32767, 0}, {32767, -32768, -1}, 0, 65535),
      survey(1234.5, true, kU64Max),
      calibrate(-0.0, kTwo63 + 1),
      frame_record(kU64Max, 0, 0, {0, -1, 1}, {-32768, 0, 32767}, 255, 0),
      frame_record(5, -5'000'000'000'000'000'000, 5'000'000'000'000'000'000, kHigh, kHigh, 0, 65535),
      link_event(LinkState::tool_offline, 5),
      link_event(LinkState::down, 5),
      lost(1),
      frame_record(kTwo63 + 7, kI64Max - 1, -1'000'000'000, kLow, kLow, 1, 1),
      frame_record(kTwo63 + 6, kI64Min + 1, kI64Max, {1, 2, 3}, {-3, -2, -1}, 254, 65534),
      lost(kU64Max),
      survey(std::numeric_limits<double>::infinity(), true, 0),
      link_event(LinkState::closed, kU64Max),
  };
}

// Many ordinary-looking frames (small steps) with wild jumps now and then and
// events sprinkled in: multi-byte varints and a payload zstd really compresses.
std::vector<Record> many_records(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Record> out;
  out.reserve(n);
  RawFrame f =
      make_frame(1000, 5'000'000'000, 1'700'000'000'000'000'000, {100, -200, 16000}, {-3000, 2000, 9000}, 0, 3);
  auto axis = [&](std::int16_t v) {
    const int step = static_cast<int>(rng() % 41) - 20;
    const int next = std::clamp(int{v} + step, -32768, 32767);
    return static_cast<std::int16_t>(next);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t roll = rng() % 100;
    if (roll < 3) {
      out.push_back(calibrate(static_cast<double>(rng() % 36000) / 100.0, f.seq + 1));
      continue;
    }
    if (roll < 5) {
      out.push_back(survey(static_cast<double>(rng() % 500000) / 10.0, (rng() & 1) != 0, f.seq + 1));
      continue;
    }
    if (roll < 6) {
      out.push_back(link_event(static_cast<LinkState>(rng() % 5), f.seq));
      continue;
    }
    if (roll < 7) {
      out.push_back(lost(rng() % 100000));
      continue;
    }
    if (roll < 9) {  // a wild frame
      f = make_frame(
          rng(), static_cast<std::int64_t>(rng()), static_cast<std::int64_t>(rng()),
          {static_cast<std::int16_t>(rng()), static_cast<std::int16_t>(rng()), static_cast<std::int16_t>(rng())},
          {static_cast<std::int16_t>(rng()), static_cast<std::int16_t>(rng()), static_cast<std::int16_t>(rng())},
          static_cast<std::uint8_t>(rng()), static_cast<std::uint16_t>(rng()));
      f.temperature = static_cast<std::int16_t>(f.seq);  // anything int16 holds, 0x8000 included
    } else {
      ++f.seq;
      f.mono_ns += 10'000'000 + static_cast<std::int64_t>(rng() % 1000);
      f.utc_ns = f.mono_ns + 1'700'000'000'000'000'000 + static_cast<std::int64_t>(rng() % 100);
      for (auto& v : f.g) v = axis(v);
      for (auto& v : f.h) v = axis(v);
      ++f.counter;  // wraps 255 -> 0
      f.status = static_cast<std::uint16_t>(rng() % 4);
      f.temperature = f.seq % 97 == 0 ? drivers::kNoTemperature : static_cast<std::int16_t>(2500 + f.seq % 12000);
    }
    out.push_back(Record::of_frame(f));
  }
  return out;
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Only the members each kind stores; doubles compared bit for bit (NaN, -0).
void expect_same_record(const Record& want, const Record& got, std::size_t index) {
  SCOPED_TRACE("record " + std::to_string(index) + " (" + to_string(want.kind) + ")");
  ASSERT_STREQ(to_string(want.kind), to_string(got.kind));
  switch (want.kind) {
    case RecordKind::frame:
      EXPECT_EQ(want.frame.seq, got.frame.seq);
      EXPECT_EQ(want.frame.mono_ns, got.frame.mono_ns);
      EXPECT_EQ(want.frame.utc_ns, got.frame.utc_ns);
      EXPECT_EQ(want.frame.g, got.frame.g);
      EXPECT_EQ(want.frame.h, got.frame.h);
      EXPECT_EQ(int{want.frame.counter}, int{got.frame.counter});
      EXPECT_EQ(want.frame.status, got.frame.status);
      EXPECT_EQ(want.frame.temperature, got.frame.temperature);
      break;
    case RecordKind::calibrate:
      EXPECT_EQ(bits(want.value), bits(got.value)) << want.value << " vs " << got.value;
      EXPECT_EQ(want.effective_seq, got.effective_seq);
      break;
    case RecordKind::survey:
      EXPECT_EQ(bits(want.value), bits(got.value)) << want.value << " vs " << got.value;
      EXPECT_EQ(want.force, got.force);
      EXPECT_EQ(want.effective_seq, got.effective_seq);
      break;
    case RecordKind::link_state:
      EXPECT_STREQ(drivers::to_string(want.link_state), drivers::to_string(got.link_state));
      EXPECT_EQ(want.after_seq, got.after_seq);
      break;
    case RecordKind::lost: EXPECT_EQ(want.count, got.count); break;
  }
}

void expect_same_records(const std::vector<Record>& want, const std::vector<Record>& got) {
  ASSERT_EQ(want.size(), got.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    expect_same_record(want[i], got[i], i);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

std::vector<Record> concat(std::initializer_list<const std::vector<Record>*> parts) {
  std::vector<Record> out;
  for (const auto* p : parts) out.insert(out.end(), p->begin(), p->end());
  return out;
}

std::string encode(const std::vector<Record>& records, int level) {
  std::string out, error;
  EXPECT_TRUE(encode_block(records, level, out, error)) << error;
  return out;
}

// ---------------------------------------------------------------- files

RecordingHeader sample_header() {
  RecordingHeader h;
  h.release = "0.9.0";
  h.run = "20240501T120000Z-ab12";
  h.created_utc_ns = 1'714'564'800'000'000'000;
  h.link = "can vcan0 node 5";
  h.config_file = "/etc/mwdd/mwdd.toml";
  h.config_toml = "[link]\ntype = \"can\"\n";
  return h;
}

// A recording in memory, and where each of its blocks starts and ends.
struct SampleFile {
  std::string bytes;
  std::size_t header_end = 0;
  std::vector<std::size_t> block_start, block_end;
  std::vector<std::vector<Record>> blocks;
};

SampleFile sample_file(const std::vector<std::vector<Record>>& blocks, int level) {
  SampleFile s;
  s.bytes = encode_file_header(header_to_json(sample_header()));
  s.header_end = s.bytes.size();
  for (const auto& b : blocks) {
    s.block_start.push_back(s.bytes.size());
    s.bytes += encode(b, level);
    s.block_end.push_back(s.bytes.size());
  }
  s.blocks = blocks;
  return s;
}

// A small file of three blocks, each with frames and events.
SampleFile three_block_file(int level) {
  const std::vector<Record> b1{link_event(LinkState::up, 0), frame_record(1, 100, 200, {1, 2, 3}, {4, 5, 6}, 1, 0),
                               calibrate(90.0, 2), frame_record(2, 110, 210, {2, 3, 4}, {5, 6, 7}, 2, 0)};
  const std::vector<Record> b2{frame_record(3, 120, 220, {-1, -2, -3}, {-4, -5, -6}, 3, 1), survey(1500.25, false, 4),
                               frame_record(4, 130, 230, kHigh, kLow, 4, 1),
                               frame_record(5, 140, 240, kLow, kHigh, 5, 1)};
  const std::vector<Record> b3{lost(7), frame_record(13, 220, 320, {0, 0, 0}, {0, 0, 0}, 13, 2),
                               link_event(LinkState::down, 13)};
  return sample_file({b1, b2, b3}, level);
}

const char* step_name(Step s) {
  switch (s) {
    case Step::block: return "block";
    case Step::damaged: return "damaged";
    case Step::end: return "end";
  }
  return "?";
}

// Everything a reader gives until end: the steps ("block damaged end"), the
// records, and the problem reported at each damaged step and at the end.
struct ReadAll {
  std::string steps;
  std::vector<Record> records;
  std::vector<std::string> problems;
  std::vector<std::uint64_t> problem_offsets;
  std::string end_problem;
};

ReadAll read_all(RecordingReader& reader, std::size_t max_steps = 10000) {
  ReadAll r;
  for (std::size_t i = 0; i < max_steps; ++i) {
    const Step s = reader.next(r.records);
    if (!r.steps.empty()) r.steps += ' ';
    r.steps += step_name(s);
    if (s == Step::damaged) {
      r.problems.push_back(reader.problem());
      r.problem_offsets.push_back(reader.problem_offset());
    }
    if (s == Step::end) {
      r.end_problem = reader.problem();
      return r;
    }
  }
  ADD_FAILURE() << "the reader did not reach the end in " << max_steps << " steps";
  return r;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// "NAME: offset N: " at the front of a message.
std::string at_offset(const std::string& name, std::uint64_t offset) {
  return name + ": offset " + std::to_string(offset) + ": ";
}

bool starts_with_name_and_offset(const std::string& message, const std::string& name) {
  const std::string front = name + ": offset ";
  if (message.rfind(front, 0) != 0) return false;
  std::size_t i = front.size();
  const std::size_t digits = i;
  while (i < message.size() && message[i] >= '0' && message[i] <= '9') ++i;
  return i > digits && message.compare(i, 2, ": ") == 0;
}

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// A fresh directory, removed with everything in it at the end of the test.
class ScratchDir {
 public:
  ScratchDir() {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/recording_format_test.XXXXXX";
    if (!::mkdtemp(tmpl.data())) ADD_FAILURE() << "mkdtemp " << tmpl << ": " << std::strerror(errno);
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// ---------------------------------------------------------------- round trips

class RecordRoundTrip : public ::testing::TestWithParam<int> {};  // the zstd level (0: stored)

// One block, decoded directly: the header describes it and every record
// comes back as it went in, in the same order.
TEST_P(RecordRoundTrip, BlockOfEveryKindDecodesFieldByField) {
  const int level = GetParam();
  const std::vector<Record> records = every_kind_records();
  const std::string block = encode(records, level);
  ASSERT_GE(block.size(), kBlockHeaderBytes);
  EXPECT_EQ(block.substr(0, 4), kBlockMagic);
  BlockHeader h;
  std::string error;
  ASSERT_EQ(parse_block_header(block, h, error), BlockStatus::ok) << error;
  EXPECT_EQ(h.records, records.size());
  EXPECT_EQ(std::size_t{h.stored_bytes}, block.size() - kBlockHeaderBytes);
  EXPECT_EQ(static_cast<int>(h.codec), level == 0 ? static_cast<int>(Codec::none) : static_cast<int>(Codec::zstd));
  if (level == 0) {
    EXPECT_EQ(h.raw_bytes, h.stored_bytes);
  }
  std::vector<Record> got;
  ASSERT_TRUE(decode_block(block, h, got, error)) << error;
  expect_same_records(records, got);
}

// Blocks written with RecordingFileWriter, read back with RecordingReader:
// the header JSON, then every block's records in order, then a clean end.
TEST_P(RecordRoundTrip, FileOfSeveralBlocksReadsBackInOrder) {
  const int level = GetParam();
  ScratchDir dir;
  const std::string path = dir.file("run-0000.mwdrec");
  const std::string header_json = header_to_json(sample_header());
  const std::vector<std::vector<Record>> blocks{
      every_kind_records(),
      {lost(3), link_event(LinkState::down, 9), link_event(LinkState::connecting, 9)},  // events only
      {},                                                                               // no records
      many_records(5000, 42),
      {frame_record(kU64Max, kI64Max, kI64Min, kHigh, kLow, 255, 65535)},  // frames only
      every_kind_records(),
  };
  RecordingFileWriter writer;
  std::string error;
  ASSERT_TRUE(writer.create(path, header_json, error)) << error;
  EXPECT_TRUE(writer.is_open());
  EXPECT_EQ(writer.path(), path);
  for (const auto& b : blocks) ASSERT_TRUE(writer.append(encode(b, level), error)) << error;
  ASSERT_TRUE(writer.sync(error)) << error;
  const std::uint64_t written = writer.bytes();
  writer.close();
  EXPECT_FALSE(writer.is_open());
  EXPECT_EQ(std::filesystem::file_size(path), written);

  RecordingReader reader;
  ASSERT_TRUE(reader.open(path, error)) << error;
  EXPECT_EQ(reader.version(), kFormatVersion);
  EXPECT_EQ(reader.header_json(), header_json);
  EXPECT_EQ(reader.name(), path);
  ReadAll r = read_all(reader);
  EXPECT_EQ(r.steps, "block block block block block block end");
  EXPECT_EQ(r.end_problem, "");
  EXPECT_EQ(reader.blocks(), blocks.size());
  EXPECT_EQ(reader.damaged_bytes(), 0u);
  std::vector<Record> want;
  for (const auto& b : blocks) want.insert(want.end(), b.begin(), b.end());
  expect_same_records(want, r.records);
  // At the end it stays at the end.
  std::vector<Record> more;
  EXPECT_EQ(reader.next(more), Step::end);
  EXPECT_TRUE(more.empty());
}

// A block's records are appended after what the caller's vector holds.
TEST_P(RecordRoundTrip, DecodeAppendsToWhatIsThere) {
  const std::vector<Record> records = every_kind_records();
  const std::string block = encode(records, GetParam());
  BlockHeader h;
  std::string error;
  ASSERT_EQ(parse_block_header(block, h, error), BlockStatus::ok) << error;
  std::vector<Record> got{lost(99)};
  ASSERT_TRUE(decode_block(block, h, got, error)) << error;
  std::vector<Record> want{lost(99)};
  want.insert(want.end(), records.begin(), records.end());
  expect_same_records(want, got);
}

INSTANTIATE_TEST_SUITE_P(Levels, RecordRoundTrip, ::testing::Values(3, 0), [](const ::testing::TestParamInfo<int>& i) {
  return i.param == 0 ? std::string("stored") : "zstd" + std::to_string(i.param);
});

// More records than one block may hold (the reader refuses blocks of more
// than kMaxBlockRecords): what encode_block writes must still read back.
TEST(RecordLimits, BatchLargerThanABlockReadsBack) {
  std::vector<Record> records;
  const std::size_t n = std::size_t{kMaxBlockRecords} + 5;
  records.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto s = static_cast<std::int16_t>(i % 30000);
    records.push_back(frame_record(i, static_cast<std::int64_t>(i) * 10'000'000, 0, {s, s, s}, {s, s, s},
                                   static_cast<std::uint8_t>(i), 0));
  }
  records[n / 2] = calibrate(45.0, n / 2);
  std::string file = encode_file_header(header_to_json(sample_header()));
  std::string error;
  ASSERT_TRUE(encode_block(records, 1, file, error)) << error;
  RecordingReader reader;
  ASSERT_TRUE(reader.open_bytes(std::move(file), "big.mwdrec", error)) << error;
  std::vector<Record> got;
  got.reserve(n);
  Step s{};
  std::size_t steps = 0;
  while ((s = reader.next(got)) == Step::block) ++steps;
  EXPECT_EQ(s, Step::end) << reader.problem();
  EXPECT_EQ(reader.problem(), "");
  EXPECT_GE(steps, 1u);
  ASSERT_EQ(got.size(), n);
  for (std::size_t i = 0; i < n; i += 4099) expect_same_record(records[i], got[i], i);
  expect_same_record(records[n / 2], got[n / 2], n / 2);
  expect_same_record(records[n - 1], got[n - 1], n - 1);
}

// ---------------------------------------------------------------- the header

TEST(RecordHeader, EveryMemberRoundTrips) {
  RecordingHeader h;
  h.source = "import";
  h.release = "1.2.3-4";
  h.run = "20240501T120000Z-ab12";
  h.file_index = 4'000'000'000u;
  h.created_utc_ns = -1'234'567'890'123'456'789;
  h.link = "modbus /dev/ttyUSB0 19200 8E1 unit 7";
  h.config_file = "/etc/mwdd/mwdd.toml";
  h.config_toml = "[record]\nenabled = true\n# \"quoted\" \\ back\\slash, tab\t, \xc3\xbc\n";
  h.note = "imported from run7.csv";
  h.start_exact = false;
  h.next_survey_id = kU64Max;
  h.fit_state = "mwd-fit 1\ncoefficients 1 2 3\n";
  const std::string json = header_to_json(h);
  EXPECT_TRUE(contains(json, "\"format\":\"mwdd-recording\"")) << json;
  RecordingHeader back;
  back.source = back.release = back.run = back.link = back.config_file = back.config_toml = back.note = back.fit_state =
      "stale";
  back.start_exact = true;
  std::string error;
  ASSERT_TRUE(header_from_json(json, back, error)) << error;
  EXPECT_EQ(back.source, h.source);
  EXPECT_EQ(back.release, h.release);
  EXPECT_EQ(back.run, h.run);
  EXPECT_EQ(back.file_index, h.file_index);
  EXPECT_EQ(back.created_utc_ns, h.created_utc_ns);
  EXPECT_EQ(back.link, h.link);
  EXPECT_EQ(back.config_file, h.config_file);
  EXPECT_EQ(back.config_toml, h.config_toml);
  EXPECT_EQ(back.note, h.note);
  EXPECT_EQ(back.start_exact, h.start_exact);
  EXPECT_EQ(back.next_survey_id, h.next_survey_id);
  EXPECT_EQ(back.fit_state, h.fit_state);
}

// The defaults: a first file (exact start), no note, no fit.
TEST(RecordHeader, DefaultsRoundTrip) {
  const RecordingHeader h;
  RecordingHeader back;
  back.note = back.fit_state = "stale";
  back.start_exact = false;
  back.next_survey_id = 77;
  std::string error;
  ASSERT_TRUE(header_from_json(header_to_json(h), back, error)) << error;
  EXPECT_EQ(back.source, "mwdd");
  EXPECT_EQ(back.file_index, 0u);
  EXPECT_EQ(back.note, "");
  EXPECT_TRUE(back.start_exact);
  EXPECT_EQ(back.next_survey_id, 1u);
  EXPECT_EQ(back.fit_state, "");
}

TEST(RecordHeader, WithoutConfigIsRefused) {
  std::string json = header_to_json(sample_header());
  const std::string member = "\"config\":";
  const std::size_t at = json.find(member);
  ASSERT_NE(at, std::string::npos) << json;
  json.replace(at, member.size(), "\"konfig\":");
  RecordingHeader h;
  std::string error;
  EXPECT_FALSE(header_from_json(json, h, error));
  EXPECT_TRUE(contains(error, "config")) << error;
}

TEST(RecordHeader, NotARecordingHeaderIsRefused) {
  RecordingHeader h;
  std::string error;
  EXPECT_FALSE(header_from_json("not json", h, error));
  EXPECT_FALSE(error.empty());
  error.clear();
  EXPECT_FALSE(header_from_json("[1,2]", h, error));
  EXPECT_FALSE(error.empty());
  error.clear();
  std::string json = header_to_json(sample_header());
  json.replace(json.find("mwdd-recording"), 14, "something-else");
  EXPECT_FALSE(header_from_json(json, h, error));
  EXPECT_TRUE(contains(error, "mwdd recording")) << error;
}

// ---------------------------------------------------------------- truncation

class RecordTruncation : public ::testing::TestWithParam<int> {};

// A file cut at every byte offset: inside the file header open fails naming
// the file and an offset; after it the reader gives exactly the whole blocks
// before the cut, nothing of the cut block, and names the cut block's offset.
TEST_P(RecordTruncation, AtEveryByteOffset) {
  const SampleFile s = three_block_file(GetParam());
  const std::string name = "cut.mwdrec";
  for (std::size_t cut = 0; cut <= s.bytes.size(); ++cut) {
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(s.bytes.size()));
    RecordingReader reader;
    std::string error;
    const bool opened = reader.open_bytes(s.bytes.substr(0, cut), name, error);
    if (cut < s.header_end) {
      ASSERT_FALSE(opened);
      EXPECT_TRUE(starts_with_name_and_offset(error, name)) << error;
      if (cut < kFileMagic.size()) {
        EXPECT_TRUE(contains(error, at_offset(name, 0))) << error;
      } else {
        EXPECT_TRUE(contains(error, at_offset(name, cut))) << error;
        EXPECT_TRUE(contains(error, "truncated")) << error;
      }
      continue;
    }
    ASSERT_TRUE(opened) << error;
    std::size_t whole = 0;
    while (whole < s.block_end.size() && s.block_end[whole] <= cut) ++whole;
    const ReadAll r = read_all(reader);
    std::string want_steps;
    for (std::size_t i = 0; i < whole; ++i) want_steps += "block ";
    want_steps += "end";
    EXPECT_EQ(r.steps, want_steps);
    std::vector<Record> want;
    for (std::size_t i = 0; i < whole; ++i) want.insert(want.end(), s.blocks[i].begin(), s.blocks[i].end());
    expect_same_records(want, r.records);
    const bool at_boundary = cut == s.header_end || (whole > 0 && s.block_end[whole - 1] == cut);
    if (at_boundary) {
      EXPECT_EQ(r.end_problem, "");
    } else {
      ASSERT_LT(whole, s.block_start.size());
      EXPECT_EQ(reader.problem_offset(), s.block_start[whole]);
      EXPECT_TRUE(contains(r.end_problem, at_offset(name, s.block_start[whole]))) << r.end_problem;
      EXPECT_TRUE(contains(r.end_problem, "truncated")) << r.end_problem;
    }
    EXPECT_EQ(reader.blocks(), whole);
    if (HasFatalFailure()) return;
  }
}

INSTANTIATE_TEST_SUITE_P(Levels, RecordTruncation, ::testing::Values(3, 0), [](const ::testing::TestParamInfo<int>& i) {
  return i.param == 0 ? std::string("stored") : "zstd" + std::to_string(i.param);
});

// ---------------------------------------------------------------- damage

class RecordDamage : public ::testing::TestWithParam<int> {};

// One flipped byte in the middle block's payload: that block is reported
// damaged (its offset, "checksum"), the first and third come through.
TEST_P(RecordDamage, FlippedPayloadByteLosesOnlyThatBlock) {
  SampleFile s = three_block_file(GetParam());
  const std::size_t payload = s.block_start[1] + kBlockHeaderBytes;
  const std::size_t at = payload + (s.block_end[1] - payload) / 2;
  s.bytes[at] = static_cast<char>(s.bytes[at] ^ 0x10);
  const std::string name = "flipped.mwdrec";
  RecordingReader reader;
  std::string error;
  ASSERT_TRUE(reader.open_bytes(s.bytes, name, error)) << error;
  std::vector<Record> got;
  ASSERT_EQ(reader.next(got), Step::block);
  expect_same_records(s.blocks[0], got);
  got.clear();
  ASSERT_EQ(reader.next(got), Step::damaged);
  EXPECT_TRUE(got.empty()) << "records of the damaged block came through";
  EXPECT_EQ(reader.problem_offset(), s.block_start[1]);
  EXPECT_TRUE(contains(reader.problem(), at_offset(name, s.block_start[1]))) << reader.problem();
  EXPECT_TRUE(contains(reader.problem(), "checksum")) << reader.problem();
  ASSERT_EQ(reader.next(got), Step::block);
  expect_same_records(s.blocks[2], got);
  got.clear();
  EXPECT_EQ(reader.next(got), Step::end);
  EXPECT_TRUE(got.empty());
  EXPECT_EQ(reader.blocks(), 2u);
  EXPECT_EQ(reader.damaged_bytes(), s.block_end[1] - s.block_start[1]);
}

// Any one byte of the middle block flipped, its header included (magic,
// lengths, codec, reserved bytes, checksum): the middle block is damaged at
// its offset, the blocks on either side come through unharmed.
TEST_P(RecordDamage, AnyFlippedByteOfTheMiddleBlock) {
  const SampleFile clean = three_block_file(GetParam());
  const std::string name = "flipped.mwdrec";
  const std::vector<Record> want = concat({&clean.blocks[0], &clean.blocks[2]});
  for (std::size_t at = clean.block_start[1]; at < clean.block_end[1]; ++at) {
    for (const unsigned mask : {0x01u, 0x80u, 0xFFu}) {
      SCOPED_TRACE("byte " + std::to_string(at - clean.block_start[1]) + " of the block ^ " + std::to_string(mask));
      std::string bytes = clean.bytes;
      bytes[at] = static_cast<char>(static_cast<unsigned char>(bytes[at]) ^ mask);
      RecordingReader reader;
      std::string error;
      ASSERT_TRUE(reader.open_bytes(bytes, name, error)) << error;
      const ReadAll r = read_all(reader);
      EXPECT_EQ(r.steps, "block damaged block end");
      expect_same_records(want, r.records);
      ASSERT_EQ(r.problem_offsets.size(), 1u);
      EXPECT_EQ(r.problem_offsets[0], clean.block_start[1]);
      EXPECT_TRUE(contains(r.problems[0], at_offset(name, clean.block_start[1]))) << r.problems[0];
      if (HasFailure()) return;
    }
  }
}

// Garbage between two blocks: reported once, at its offset, and skipped.
TEST_P(RecordDamage, GarbageBetweenBlocksIsSkipped) {
  const SampleFile s = three_block_file(GetParam());
  const std::string garbage = "MWDB this is not a block at all MWDB";
  std::string bytes = s.bytes;
  bytes.insert(s.block_start[1], garbage);
  RecordingReader reader;
  std::string error;
  ASSERT_TRUE(reader.open_bytes(bytes, "g.mwdrec", error)) << error;
  const ReadAll r = read_all(reader);
  EXPECT_EQ(r.steps, "block damaged block block end");
  expect_same_records(concat({&s.blocks[0], &s.blocks[1], &s.blocks[2]}), r.records);
  ASSERT_EQ(r.problem_offsets.size(), 1u);
  EXPECT_EQ(r.problem_offsets[0], s.block_start[1]);
  EXPECT_EQ(reader.damaged_bytes(), garbage.size());
  EXPECT_EQ(r.end_problem, r.problems[0]);  // no truncation on top
}

INSTANTIATE_TEST_SUITE_P(Levels, RecordDamage, ::testing::Values(3, 0), [](const ::testing::TestParamInfo<int>& i) {
  return i.param == 0 ? std::string("stored") : "zstd" + std::to_string(i.param);
});

// ---------------------------------------------------------------- the layout

// The format written out by hand, independently of the codec.
void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void put_varint(std::string& out, std::uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7F) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
}
void put_svarint(std::string& out, std::int64_t v) {
  put_varint(out, (static_cast<std::uint64_t>(v) << 1) ^ (v < 0 ? kU64Max : 0));
}
void put_f64(std::string& out, double v) {
  const std::uint64_t b = bits(v);
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((b >> (8 * i)) & 0xFF));
}

// A stored (codec none) block around any payload, with a checksum that fits.
std::string forge_block(const std::string& payload, std::uint32_t records) {
  std::string b(kBlockMagic);
  put_u32(b, static_cast<std::uint32_t>(payload.size()));
  put_u32(b, static_cast<std::uint32_t>(payload.size()));
  put_u32(b, records);
  b.push_back(static_cast<char>(Codec::none));
  b.append(3, '\0');
  put_u32(b, crc32(b.substr(0, 20) + payload));
  return b + payload;
}

TEST(RecordLayout, FileHeaderIsAsDocumented) {
  const std::string json = "{\"format\":\"mwdd-recording\"}";
  const std::string h = encode_file_header(json);
  std::string want("MWDREC\r\n", 8);
  want += std::string("\x02\x00\x00\x00", 4);  // version 2, reserved 0
  put_u32(want, static_cast<std::uint32_t>(json.size()));
  put_u32(want, crc32(want.substr(8, 8) + json));
  want += json;
  EXPECT_EQ(h, want);
  EXPECT_EQ(h.size(), kFileHeaderBytes + json.size());
}

// Two frames and a calibration between them, stored: columns of zigzag
// varint deltas (seq, mono, utc - mono, gx gy gz, hx hy hz, counter, status,
// temperature), then each event with the number of frames before it.
TEST(RecordLayout, StoredBlockIsAsDocumented) {
  std::vector<Record> records{frame_record(10, 100, 1100, {1, -1, 300}, {0, 0, -300}, 255, 7), calibrate(45.0, 11),
                              frame_record(11, 90, 1095, {2, -1, 300}, {0, 0, -300}, 0, 7)};
  records[2].frame.temperature = 8725;  // 87.25 degC; the first frame has none
  std::string payload;
  put_varint(payload, 2);                                      // frames
  put_varint(payload, 1);                                      // events
  for (std::int64_t d : {10, 1}) put_svarint(payload, d);      // seq
  for (std::int64_t d : {100, -10}) put_svarint(payload, d);   // mono
  for (std::int64_t d : {1000, 5}) put_svarint(payload, d);    // utc - mono
  for (std::int64_t d : {1, 1}) put_svarint(payload, d);       // gx
  for (std::int64_t d : {-1, 0}) put_svarint(payload, d);      // gy
  for (std::int64_t d : {300, 0}) put_svarint(payload, d);     // gz
  for (std::int64_t d : {0, 0}) put_svarint(payload, d);       // hx
  for (std::int64_t d : {0, 0}) put_svarint(payload, d);       // hy
  for (std::int64_t d : {-300, 0}) put_svarint(payload, d);    // hz
  for (std::int64_t d : {255, -255}) put_svarint(payload, d);  // counter
  for (std::int64_t d : {7, 0}) put_svarint(payload, d);       // status
  const std::string before_temperature = payload;
  for (std::int64_t d : {-32768, 8725 + 32768}) put_svarint(payload, d);  // temperature (since version 2)
  std::string events;
  put_varint(events, 1);  // one frame before the calibration
  events.push_back(static_cast<char>(RecordKind::calibrate));
  put_f64(events, 45.0);
  put_varint(events, 11);
  payload += events;
  EXPECT_EQ(encode(records, 0), forge_block(payload, 3));
  // And a block made by hand reads as those records.
  const std::string block = forge_block(payload, 3);
  BlockHeader h;
  std::string error;
  ASSERT_EQ(parse_block_header(block, h, error), BlockStatus::ok) << error;
  std::vector<Record> got;
  ASSERT_TRUE(decode_block(block, h, got, error)) << error;
  expect_same_records(records, got);
  EXPECT_EQ(got[2].frame.temperature, 8725);
  // A version-1 block has no temperature column: its frames have none.
  const std::string v1 = forge_block(before_temperature + events, 3);
  ASSERT_EQ(parse_block_header(v1, h, error), BlockStatus::ok) << error;
  got.clear();
  ASSERT_TRUE(decode_block(v1, h, got, error, 1)) << error;
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[2].frame.temperature, drivers::kNoTemperature);
  EXPECT_EQ(got[2].frame.status, 7);
  EXPECT_EQ(got[1].kind, RecordKind::calibrate);
}

// Blocks whose checksum is right but whose payload is not a valid list of
// records (a writer bug, or damage the CRC cannot see): damage at the
// block's offset, no records from it, the next block read.
TEST(RecordDamage, ChecksummedButInvalidPayloadsAreDamage) {
  const std::string zero_frame(12, '\0');  // one frame: every column delta 0
  auto head = [](std::uint64_t frames, std::uint64_t events) {
    std::string p;
    put_varint(p, frames);
    put_varint(p, events);
    return p;
  };
  auto event = [](std::uint64_t before, std::uint8_t kind) {
    std::string p;
    put_varint(p, before);
    p.push_back(static_cast<char>(kind));
    return p;
  };
  std::string nan_calibrate = head(0, 1) + event(0, 1);
  put_f64(nan_calibrate, std::numeric_limits<double>::quiet_NaN());
  put_varint(nan_calibrate, 0);
  std::string inf_calibrate = head(0, 1) + event(0, 1);
  put_f64(inf_calibrate, std::numeric_limits<double>::infinity());
  put_varint(inf_calibrate, 0);
  std::string survey_force_2 = head(0, 1) + event(0, 2);
  put_f64(survey_force_2, 10.0);
  survey_force_2 += std::string("\x02\x00", 2);
  std::string g_out_of_range = head(1, 0);
  put_svarint(g_out_of_range, 0);      // seq
  put_svarint(g_out_of_range, 0);      // mono
  put_svarint(g_out_of_range, 0);      // utc
  put_svarint(g_out_of_range, 32768);  // gx
  g_out_of_range += std::string(7, '\0');
  std::string counter_256 = head(1, 0) + std::string(9, '\0');
  put_svarint(counter_256, 256);
  counter_256 += '\0';
  std::string status_negative = head(1, 0) + std::string(10, '\0');
  put_svarint(status_negative, -1);

  struct Case {
    const char* what;
    std::string payload;
    std::uint32_t records;
  };
  const std::vector<Case> cases{
      {"more records in the header than in the payload", head(1, 0) + zero_frame, 2},
      {"fewer records in the header than in the payload", head(1, 1) + zero_frame + event(1, 4) + '\0', 1},
      {"a byte after the last record", head(1, 0) + zero_frame + '\0', 1},
      {"an empty payload", "", 0},
      {"frame columns cut short", head(1, 0) + std::string(5, '\0'), 1},
      {"a varint longer than 10 bytes", head(1, 0) + std::string(11, '\x80') + '\0' + std::string(10, '\0'), 1},
      {"events out of order", head(1, 2) + zero_frame + event(1, 4) + '\0' + event(0, 4) + '\0', 3},
      {"an event after more frames than there are", head(1, 1) + zero_frame + event(2, 4) + '\0', 2},
      {"an event of kind frame", head(0, 1) + event(0, 0), 1},
      {"an event of an unknown kind", head(0, 1) + event(0, 9) + '\0', 1},
      {"a calibration of NaN", nan_calibrate, 1},
      {"a calibration of infinity", inf_calibrate, 1},
      {"a survey with force 2", survey_force_2, 1},
      {"an unknown link state", head(0, 1) + event(0, 3) + '\x05' + '\0', 1},
      {"a lost count cut short", head(0, 1) + event(0, 4) + '\x80', 1},
      {"gx of 32768", g_out_of_range, 1},
      {"a counter of 256", counter_256, 1},
      {"a status of -1", status_negative, 1},
  };
  const std::vector<Record> before{frame_record(1, 1, 1, kLow, kHigh, 1, 1)};
  const std::vector<Record> after{lost(5), frame_record(2, 2, 2, kHigh, kLow, 2, 2)};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string block = forge_block(c.payload, c.records);
    BlockHeader h;
    std::string error;
    ASSERT_EQ(parse_block_header(block, h, error), BlockStatus::ok) << error;
    std::vector<Record> got{lost(1)};
    EXPECT_FALSE(decode_block(block, h, got, error));
    EXPECT_FALSE(error.empty());
    EXPECT_EQ(got.size(), 1u) << "decode_block left records of a bad block";

    std::string file = encode_file_header(header_to_json(sample_header()));
    file += encode(before, 3);
    const std::size_t bad_at = file.size();
    file += block;
    file += encode(after, 3);
    RecordingReader reader;
    ASSERT_TRUE(reader.open_bytes(file, "forged.mwdrec", error)) << error;
    const ReadAll r = read_all(reader);
    EXPECT_EQ(r.steps, "block damaged block end");
    expect_same_records(concat({&before, &after}), r.records);
    ASSERT_EQ(r.problem_offsets.size(), 1u);
    EXPECT_EQ(r.problem_offsets[0], bad_at);
    EXPECT_TRUE(contains(r.problems[0], at_offset("forged.mwdrec", bad_at))) << r.problems[0];
  }
}

// ---------------------------------------------------------------- other files

TEST(RecordOpen, UnknownVersionIsRefusedAtOffset8) {
  SampleFile s = three_block_file(3);
  s.bytes[8] = 3;
  s.bytes[9] = 0;
  RecordingReader reader;
  std::string error;
  EXPECT_FALSE(reader.open_bytes(s.bytes, "v3.mwdrec", error));
  EXPECT_TRUE(contains(error, at_offset("v3.mwdrec", 8))) << error;
  EXPECT_TRUE(contains(error, "version")) << error;
}

TEST(RecordOpen, NotARecordingIsRefused) {
  ScratchDir dir;
  const std::string hello = dir.file("hello.txt"), empty = dir.file("empty.mwdrec");
  write_bytes(hello, "hello world");
  write_bytes(empty, "");
  for (const std::string& path : {hello, empty}) {
    SCOPED_TRACE(path);
    RecordingReader reader;
    std::string error;
    EXPECT_FALSE(reader.open(path, error));
    EXPECT_TRUE(starts_with_name_and_offset(error, path)) << error;
    EXPECT_TRUE(contains(error, "not an mwdd recording")) << error;
  }
  RecordingReader reader;
  std::string error;
  EXPECT_FALSE(reader.open(dir.file("missing.mwdrec"), error));
  EXPECT_TRUE(contains(error, dir.file("missing.mwdrec"))) << error;
}

TEST(RecordOpen, DamagedHeaderIsRefusedWithItsOffset) {
  const SampleFile s = three_block_file(3);
  std::string bytes = s.bytes;
  bytes[kFileHeaderBytes + 3] = static_cast<char>(bytes[kFileHeaderBytes + 3] ^ 0x20);  // in the JSON
  RecordingReader reader;
  std::string error;
  EXPECT_FALSE(reader.open_bytes(bytes, "h.mwdrec", error));
  EXPECT_TRUE(contains(error, at_offset("h.mwdrec", 16))) << error;
  EXPECT_TRUE(contains(error, "checksum")) << error;
  // A JSON length beyond any real header.
  bytes = s.bytes;
  bytes[15] = 0x7F;
  error.clear();
  EXPECT_FALSE(reader.open_bytes(bytes, "h.mwdrec", error));
  EXPECT_TRUE(contains(error, at_offset("h.mwdrec", 12))) << error;
  // A header that is intact but is not a JSON object.
  error.clear();
  EXPECT_FALSE(reader.open_bytes(encode_file_header("[1,2,3]"), "h.mwdrec", error));
  EXPECT_TRUE(contains(error, at_offset("h.mwdrec", kFileHeaderBytes))) << error;
}

// A reader opened again starts afresh: nothing left over from the last file.
TEST(RecordOpen, ReopenForgetsTheLastFile) {
  SampleFile damaged = three_block_file(0);
  damaged.bytes[damaged.block_start[1] + kBlockHeaderBytes] =
      static_cast<char>(damaged.bytes[damaged.block_start[1] + kBlockHeaderBytes] ^ 0x01);
  RecordingReader reader;
  std::string error;
  ASSERT_TRUE(reader.open_bytes(damaged.bytes, "a.mwdrec", error)) << error;
  const ReadAll first = read_all(reader);
  EXPECT_EQ(first.steps, "block damaged block end");
  const SampleFile clean = three_block_file(0);
  ASSERT_TRUE(reader.open_bytes(clean.bytes, "b.mwdrec", error)) << error;
  EXPECT_EQ(reader.problem(), "");
  EXPECT_EQ(reader.problem_offset(), 0u);
  EXPECT_EQ(reader.blocks(), 0u);
  EXPECT_EQ(reader.damaged_bytes(), 0u);
  EXPECT_EQ(reader.name(), "b.mwdrec");
  const ReadAll second = read_all(reader);
  EXPECT_EQ(second.steps, "block block block end");
  EXPECT_EQ(second.end_problem, "");
  // A failed open leaves no header of the last file behind.
  EXPECT_FALSE(reader.open_bytes("hello world", "c.txt", error));
  EXPECT_EQ(reader.header_json(), "");
}

// ---------------------------------------------------------------- the writer

TEST(RecordWriter, CreateRefusesAnExistingPath) {
  ScratchDir dir;
  const std::string path = dir.file("taken.mwdrec");
  write_bytes(path, "precious");
  RecordingFileWriter writer;
  std::string error;
  EXPECT_FALSE(writer.create(path, header_to_json(sample_header()), error));
  EXPECT_FALSE(writer.is_open());
  EXPECT_TRUE(contains(error, path)) << error;
  EXPECT_TRUE(contains(error, std::strerror(EEXIST))) << error;
  EXPECT_EQ(read_bytes(path), "precious");
  error.clear();
  EXPECT_FALSE(writer.create(dir.file("no/such/dir.mwdrec"), "{}", error));
  EXPECT_TRUE(contains(error, dir.file("no/such/dir.mwdrec"))) << error;
}

TEST(RecordWriter, AppendAfterCloseFailsAndTheFileStaysReadable) {
  ScratchDir dir;
  const std::string path = dir.file("closed.mwdrec");
  const std::vector<Record> records = every_kind_records();
  RecordingFileWriter writer;
  std::string error;
  ASSERT_TRUE(writer.create(path, header_to_json(sample_header()), error)) << error;
  ASSERT_TRUE(writer.append(encode(records, 3), error)) << error;
  writer.close();
  error.clear();
  EXPECT_FALSE(writer.append(encode(records, 3), error));
  EXPECT_FALSE(error.empty());
  RecordingReader reader;
  ASSERT_TRUE(reader.open(path, error)) << error;
  const ReadAll r = read_all(reader);
  EXPECT_EQ(r.steps, "block end");
  EXPECT_EQ(r.end_problem, "");
  expect_same_records(records, r.records);
}

// A write that fails half-way (here: the file size limit, EFBIG) leaves only
// whole blocks in the file, and the writer can go on after it.
TEST(RecordWriter, FailedWriteCutsThePartialBlockOff) {
  ScratchDir dir;
  const std::string path = dir.file("full.mwdrec");
  const std::vector<Record> first = every_kind_records();
  const std::vector<Record> big = many_records(4000, 7);
  const std::vector<Record> last{lost(4000)};
  RecordingFileWriter writer;
  std::string error;
  ASSERT_TRUE(writer.create(path, header_to_json(sample_header()), error)) << error;
  ASSERT_TRUE(writer.append(encode(first, 0), error)) << error;
  const std::uint64_t good = writer.bytes();
  const std::string big_block = encode(big, 0);
  ASSERT_GT(big_block.size(), 1000u);

  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const rlim_t limit = static_cast<rlim_t>(good + big_block.size() / 2);
  if (saved.rlim_max != RLIM_INFINITY && saved.rlim_max < limit) GTEST_SKIP() << "hard RLIMIT_FSIZE too low";
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit low = saved;
  low.rlim_cur = limit;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &low), 0);
  error.clear();
  const bool appended = writer.append(big_block, error);
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_FALSE(appended);
  EXPECT_TRUE(contains(error, path)) << error;
  EXPECT_TRUE(contains(error, std::strerror(EFBIG))) << error;
  EXPECT_EQ(writer.bytes(), good);
  EXPECT_EQ(std::filesystem::file_size(path), good);
  {
    RecordingReader reader;
    ASSERT_TRUE(reader.open(path, error)) << error;
    const ReadAll r = read_all(reader);
    EXPECT_EQ(r.steps, "block end");
    EXPECT_EQ(r.end_problem, "");
    expect_same_records(first, r.records);
  }
  // The limit lifted, the next block goes after the last whole one.
  ASSERT_TRUE(writer.append(encode(last, 3), error)) << error;
  writer.close();
  RecordingReader reader;
  ASSERT_TRUE(reader.open(path, error)) << error;
  const ReadAll r = read_all(reader);
  EXPECT_EQ(r.steps, "block block end");
  EXPECT_EQ(r.end_problem, "");
  expect_same_records(concat({&first, &last}), r.records);
}

}  // namespace
}  // namespace mwd::record
