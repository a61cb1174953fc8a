#include "tools/mwdctl/record_import_command.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "daemon/base/config_reader.hpp"
#include "daemon/daemon_config.hpp"
#include "drivers/can/can_codec.hpp"
#include "drivers/can/can_frame.hpp"
#include "drivers/can/sample_pairer.hpp"
#include "record/block_codec.hpp"
#include "record/recording_file.hpp"
#include "record/recording_header.hpp"
#include "text/errno_text.hpp"
#include "text/utc_time.hpp"
#include "tools/cli/cli_args.hpp"

#ifndef MWD_RELEASE
#define MWD_RELEASE "unknown"
#endif

namespace mwd::tools {

namespace {

constexpr const char* kUsage =
    "usage: mwdctl record-import (--candump LOG | --csv FILE) --output OUT.mwdrec [--config mwdd.toml]\n"
    "                            [--interface IF] [--rate-hz R] [--start UTC] [--scale-g COUNTS_PER_G]\n"
    "                            [--scale-h COUNTS_PER_NT] [--columns KEY=NAME,...]\n"
    "  Makes an mwdd recording (source \"import\", one file, the run's start) from frames\n"
    "  captured elsewhere, for mwdctl replay. The recording keeps the configuration,\n"
    "  every setting resolved: --config FILE, or mwdd's defaults. Its [calibration]\n"
    "  turns the counts into g and nT when the recording is replayed.\n"
    "  --candump LOG    a `candump -L` log: lines \"(SECONDS.FRACTION) IFACE ID#DATA\"\n"
    "                   (also ID##F<data> for CAN FD, ID#R for remote frames). mwdd's own\n"
    "                   CAN codec and TPDO1/TPDO2 pairing decode it, as the live link\n"
    "                   does, with the configuration's [can]: node_id (or tpdo1_id,\n"
    "                   tpdo2_id), fd, g_scale, h_scale, pair_timeout_ms. A frame's time\n"
    "                   is the log time of its first half, as UTC and as the monotonic\n"
    "                   time (a log has no monotonic clock). Other identifiers (SYNC, NMT,\n"
    "                   heartbeats, other nodes) are skipped; a line that is no frame is\n"
    "                   reported as LOG:LINE and counted. Lines starting with '#' are comments.\n"
    "  --interface IF   candump: only the frames of interface IF (default: all)\n"
    "  --csv FILE       a CSV of raw six-axis samples in sensor axes: a header row, then one\n"
    "                   sample a row; blank lines and lines starting with '#' are comments.\n"
    "                   Columns by name, in any case: gx gy gz hx hy hz, and optionally the\n"
    "                   time: t_s or time_s (seconds after --start) or utc (ISO 8601 ending\n"
    "                   in Z, e.g. 2025-01-01T00:00:00.25Z). A bad row (a field that is no\n"
    "                   number, a value outside int16, a time going back) is reported as\n"
    "                   FILE:LINE, skipped and counted.\n"
    "  --columns LIST   csv: the columns under other names, KEY=NAME comma-separated, KEY\n"
    "                   one of gx gy gz hx hy hz t_s utc (--columns gx=ax,gy=ay,gz=az)\n"
    "  --rate-hz R      csv without a time column (required then): data row i (skipped rows\n"
    "                   counted) is at START + i/R\n"
    "  --start UTC      csv: START, the time of t_s = 0 or of the first row without a time\n"
    "                   column (default 2025-01-01T00:00:00Z)\n"
    "  --scale-g C      csv: the g columns are in g; counts = round(value * C)\n"
    "  --scale-h C      csv: the h columns are in nT; counts = round(value * C)\n"
    "                   Without them the columns are counts (decimals are rounded).\n"
    "  --output OUT     the recording to write (written in blocks of 1000 records); an\n"
    "                   existing file is refused.\n"
    "  At most 50 problems of each kind are shown; all are counted in the summary line.\n"
    "exit status: 0 written (at least one frame); 1 no frame in the input (no file is\n"
    "written); 2 usage, configuration, input or output error.\n";

constexpr const char* kPrefix = "mwdctl record-import: ";
constexpr std::size_t kBlockRecords = 1000;
constexpr int kZstdLevel = 3;
constexpr std::uint64_t kMaxReports = 50;
constexpr std::int64_t kNsPerS = 1'000'000'000;
constexpr const char* kDefaultStart = "2025-01-01T00:00:00Z";

// A failure that ends the import (exit status 2).
class ImportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class InputKind { candump, csv };

struct Options {
  std::optional<InputKind> kind;
  std::string input;
  std::string output;
  std::optional<std::string> config;
  std::optional<std::string> interface;
  std::optional<double> rate_hz;
  std::optional<std::string> start;
  std::optional<double> scale_g, scale_h;
  std::vector<std::pair<std::string, std::string>> columns;  // key, column name
};

// ---------------------------------------------------------------- text helpers

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

std::vector<std::string_view> split_csv(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::optional<double> parse_number(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc{} || p != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// "2025-01-01T00:00:00Z", seconds optionally with up to 9 decimals, to ns since the epoch.
std::optional<std::int64_t> parse_utc(std::string_view t) { return text::parse_utc_time(t); }

std::string hex_id(std::uint32_t id) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%03x", id);
  return buf;
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string plural(std::uint64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// The date the WMM2025 is evaluated for, from a UTC time (as mwdctl replay does).
double decimal_year_of(std::int64_t utc_ns) {
  const auto tp = std::chrono::sys_time<std::chrono::nanoseconds>(std::chrono::nanoseconds(utc_ns));
  const auto day = std::chrono::floor<std::chrono::days>(tp);
  const std::chrono::year_month_day ymd{day};
  const auto start =
      std::chrono::sys_days(std::chrono::year_month_day{ymd.year(), std::chrono::January, std::chrono::day{1}});
  const auto next = std::chrono::sys_days(
      std::chrono::year_month_day{ymd.year() + std::chrono::years{1}, std::chrono::January, std::chrono::day{1}});
  const double frac =
      std::chrono::duration<double>(tp - start).count() / std::chrono::duration<double>(next - start).count();
  return static_cast<int>(ymd.year()) + frac;
}

std::string random_run_id() {
  std::random_device rd;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%08x%08x", rd(), rd());
  return buf;
}

// Prints the first kMaxReports problems of one kind, counts all of them.
class Reporter {
 public:
  Reporter(std::ostream& err, std::string what) : err_(err), what_(std::move(what)) {}
  void report(const std::string& where, const std::string& reason) {
    ++count_;
    if (count_ <= kMaxReports)
      err_ << kPrefix << where << ": " << reason << '\n';
    else if (count_ == kMaxReports + 1)
      err_ << kPrefix << "further " << what_ << " are counted, not shown\n";
  }
  std::uint64_t count() const noexcept { return count_; }

 private:
  std::ostream& err_;
  std::string what_;
  std::uint64_t count_ = 0;
};

// ---------------------------------------------------------------- the output

// Collects frames into blocks of kBlockRecords and writes them. The file is
// created with the first block, when the first frame's time is known (the
// header's date); an input without frames leaves no file. Until finish()
// succeeds the destructor removes what was written, so a failed import
// leaves no partial recording behind.
class RecordingSink {
 public:
  using HeaderFor = std::function<std::string(std::int64_t first_utc_ns)>;

  RecordingSink(std::string path, HeaderFor header) : path_(std::move(path)), header_(std::move(header)) {
    batch_.reserve(kBlockRecords);
  }
  ~RecordingSink() {
    if (!finished_) abandon();
  }
  RecordingSink(const RecordingSink&) = delete;
  RecordingSink& operator=(const RecordingSink&) = delete;

  void add(const drivers::RawFrame& f) {
    if (frames_ == 0) first_utc_ns_ = f.utc_ns;
    batch_.push_back(record::Record::of_frame(f));
    ++frames_;
    if (batch_.size() == kBlockRecords) flush();
  }

  // Writes the last block and closes the file; false when there was no frame.
  bool finish() {
    if (frames_ == 0) return false;
    flush();
    std::string error;
    if (!writer_.sync(error)) throw ImportError(error);
    writer_.close();
    finished_ = true;
    return true;
  }

  void abandon() noexcept {
    writer_.close();
    if (created_) ::unlink(path_.c_str());
    created_ = false;
  }

  std::uint64_t frames() const noexcept { return frames_; }
  std::uint64_t blocks() const noexcept { return blocks_; }

 private:
  void flush() {
    if (batch_.empty()) return;
    std::string error;
    if (!created_) {
      const std::string json = header_(first_utc_ns_);
      if (!writer_.create(path_, json, error)) throw ImportError(error);
      created_ = true;
    }
    block_.clear();
    if (!record::encode_block(batch_, kZstdLevel, block_, error)) throw ImportError(path_ + ": " + error);
    if (!writer_.append(block_, error)) throw ImportError(error);
    ++blocks_;
    batch_.clear();
  }

  std::string path_;
  HeaderFor header_;
  record::RecordingFileWriter writer_;
  std::vector<record::Record> batch_;
  std::string block_;
  std::uint64_t frames_ = 0, blocks_ = 0;
  std::int64_t first_utc_ns_ = 0;
  bool created_ = false, finished_ = false;
};

// ---------------------------------------------------------------- candump -L

struct CandumpLine {
  std::int64_t time_ns = 0;
  std::string_view interface;
  drivers::can::CanFrame frame;
  bool error_frame = false;  // a SocketCAN error frame (CAN_ERR_FLAG)
};

bool valid_fd_length(std::size_t n) noexcept {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

// Parses one line of `candump -L` (can-utils' log format). Empty result: ok;
// otherwise why the line is no frame.
std::string parse_candump_line(std::string_view line, CandumpLine& out) {
  std::size_t i = 0;
  const auto skip_space = [&] {
    const std::size_t from = i;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    return i > from;
  };
  const auto token = [&] {
    const std::size_t from = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    return line.substr(from, i - from);
  };
  skip_space();
  if (i >= line.size() || line[i] != '(')
    return "not a candump -L line: it must start with the time in parentheses, (SECONDS.FRACTION)";
  ++i;
  std::int64_t seconds = 0;
  std::size_t digits = 0;
  for (; i < line.size() && is_digit(line[i]); ++i, ++digits) {
    if (digits == 11) return "the time has too many digits";
    seconds = seconds * 10 + (line[i] - '0');
  }
  if (digits == 0 || i >= line.size() || line[i] != '.') return "the time must be (SECONDS.FRACTION)";
  ++i;
  std::int64_t frac = 0;
  digits = 0;
  for (; i < line.size() && is_digit(line[i]); ++i, ++digits)
    if (digits < 9) frac = frac * 10 + (line[i] - '0');
  if (digits == 0 || i >= line.size() || line[i] != ')') return "the time must be (SECONDS.FRACTION)";
  for (std::size_t d = digits; d < 9; ++d) frac *= 10;
  ++i;
  if (seconds > 9'000'000'000) return "the time is out of range";
  out.time_ns = seconds * kNsPerS + frac;
  if (!skip_space()) return "no interface after the time";
  out.interface = token();
  if (out.interface.empty()) return "no interface after the time";
  if (!skip_space()) return "no frame after the interface";
  const std::string_view text = token();
  skip_space();
  const std::string_view rest = line.substr(i);
  // Newer candump versions may add the direction (R or T) after the frame.
  if (!(trim(rest).empty() || trim(rest) == "R" || trim(rest) == "T"))
    return "unexpected text after the frame: '" + std::string(trim(rest)) + "'";

  const std::size_t hash = text.find('#');
  if (hash == std::string_view::npos) return "the frame '" + std::string(text) + "' has no '#'";
  const std::string_view id_text = text.substr(0, hash);
  if (id_text.size() != 3 && id_text.size() != 8)
    return "identifier '" + std::string(id_text) + "' must be 3 (standard) or 8 (extended) hex digits";
  std::uint32_t id = 0;
  for (char c : id_text) {
    const int v = hex_value(c);
    if (v < 0) return "identifier '" + std::string(id_text) + "' is not hexadecimal";
    id = id * 16 + static_cast<std::uint32_t>(v);
  }
  drivers::can::CanFrame& f = out.frame;
  f = drivers::can::CanFrame{};
  out.error_frame = false;
  if (id_text.size() == 3) {
    if (id > 0x7FF) return "standard identifier " + hex_id(id) + " is above 0x7ff";
  } else {
    if (id & 0xC0000000u) return "extended identifier 0x" + std::string(id_text) + " is above 29 bits";
    out.error_frame = (id & 0x20000000u) != 0;  // CAN_ERR_FLAG
    f.extended = !out.error_frame;
    id &= 0x1FFFFFFFu;
  }
  f.id = id;

  std::string_view data = text.substr(hash + 1);
  std::size_t max_len = 8;
  if (!data.empty() && data.front() == '#') {  // CAN FD: ##<flags nibble><data>
    data.remove_prefix(1);
    if (data.empty() || hex_value(data.front()) < 0) return "CAN FD frame without its flags digit after '##'";
    data.remove_prefix(1);
    f.fd = true;
    max_len = f.data.size();
  } else if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {  // remote: #R, #R<len>, #R<len>_<dlc>
    data.remove_prefix(1);
    f.remote = true;
    if (!data.empty()) {
      if (!is_digit(data.front()) || data.front() > '8') return "remote frame length must be 0..8";
      f.len = static_cast<std::uint8_t>(data.front() - '0');
      data.remove_prefix(1);
      if (data.size() == 2 && data.front() == '_' && hex_value(data[1]) >= 0) data = {};
      if (!data.empty()) return "unexpected text after the remote frame's length";
    }
    return {};
  } else if (data.size() >= 2 && data[data.size() - 2] == '_' && hex_value(data.back()) >= 0) {
    data.remove_suffix(2);  // classic frame's _<len8_dlc> (a DLC above 8 for 8 bytes)
  }
  std::size_t n = 0;
  for (std::size_t k = 0; k < data.size();) {
    if (data[k] == '.') {
      ++k;
      continue;
    }
    if (k + 1 >= data.size() || data[k + 1] == '.')
      return "the data '" + std::string(data) + "' has an odd number of hex digits";
    const int hi = hex_value(data[k]), lo = hex_value(data[k + 1]);
    if (hi < 0 || lo < 0) return "the data '" + std::string(data) + "' is not hexadecimal";
    if (n == max_len)
      return f.fd ? "a CAN FD frame carries at most 64 data bytes" : "a classic frame carries at most 8 data bytes";
    f.data[n++] = static_cast<std::uint8_t>(hi * 16 + lo);
    k += 2;
  }
  if (f.fd && !valid_fd_length(n)) return std::to_string(n) + " bytes is no CAN FD length";
  f.len = static_cast<std::uint8_t>(n);
  return {};
}

struct CandumpStats {
  std::uint64_t lines = 0;
  std::uint64_t other_frames = 0;  // identifiers the link does not use, other interfaces, heartbeats, EMCY
  std::uint64_t error_frames = 0;
  std::uint64_t unpaired = 0;
};

void import_candump(const Options& o, const drivers::can::CanLinkConfig& can, std::istream& in, RecordingSink& sink,
                    std::ostream& err, Reporter& unparsed, Reporter& bad_frames, CandumpStats& st) {
  namespace c = drivers::can;
  const c::CanCodec codec(can);
  c::SamplePairer pairer(static_cast<std::int64_t>(can.pair_timeout_ms) * 1'000'000, can.temperature);
  std::uint64_t seq = 0;
  std::string line;
  CandumpLine p;
  std::optional<std::string> first_interface;
  bool warned_interfaces = false;
  while (std::getline(in, line)) {
    ++st.lines;
    const std::string_view body = trim(line);
    if (body.empty() || body.front() == '#') continue;
    const std::string where = o.input + ":" + std::to_string(st.lines);
    const std::string why = parse_candump_line(body, p);
    if (!why.empty()) {
      unparsed.report(where, why);
      continue;
    }
    if (o.interface && p.interface != *o.interface) {
      ++st.other_frames;
      continue;
    }
    if (!first_interface) {
      first_interface = std::string(p.interface);
    } else if (!o.interface && !warned_interfaces && p.interface != *first_interface) {
      warned_interfaces = true;
      err << kPrefix << where << ": the log has frames of " << *first_interface << " and "
          << p.interface << "; all are imported as one tool (choose one with --interface)\n";
    }
    if (p.error_frame) {
      ++st.error_frames;
      continue;
    }
    const c::DecodedMessage m = codec.decode_from_tool(p.frame);
    if (m.status == c::DecodeStatus::unknown_id || m.status == c::DecodeStatus::extended_id) {
      ++st.other_frames;  // SYNC, NMT, other nodes: not the tool's
      continue;
    }
    if (m.status != c::DecodeStatus::ok) {
      bad_frames.report(where, "bad frame " + hex_id(p.frame.id) + " (" + std::to_string(p.frame.len) + " bytes" +
                                   (p.frame.fd ? ", FD" : "") + "): " + c::to_string(m.status));
      continue;
    }
    const c::ReceiveTime at{p.time_ns, p.time_ns};
    drivers::RawFrame f;
    switch (m.kind) {
      case c::MessageKind::gravity_half:
      case c::MessageKind::field_half: {
        // As the live link: halves older than the pairing timeout are dropped
        // as time goes on, then the half is offered.
        st.unpaired += pairer.expire(p.time_ns);
        const bool g = m.kind == c::MessageKind::gravity_half;
        const c::OfferResult r =
            pairer.offer(g ? c::Half::gravity : c::Half::field, g ? m.g : m.h, m.counter, m.temperature_byte, at, f);
        st.unpaired += r.dropped;
        if (!r.complete) continue;
        break;
      }
      case c::MessageKind::full_sample:
        f.mono_ns = at.mono_ns;
        f.utc_ns = at.utc_ns;
        f.g = m.g;
        f.h = m.h;
        f.counter = m.counter;
        f.temperature = m.temperature;
        break;
      default:
        ++st.other_frames;  // heartbeat, EMCY
        continue;
    }
    f.seq = ++seq;
    sink.add(f);
  }
  if (in.bad()) throw ImportError(o.input + ": read error after line " + std::to_string(st.lines));
  st.unpaired += pairer.pending();  // halves whose partner the log does not have
}

// ---------------------------------------------------------------- CSV

constexpr std::array<const char*, 6> kAxisKeys{"gx", "gy", "gz", "hx", "hy", "hz"};

struct CsvLayout {
  std::array<std::size_t, 6> axis{};
  std::array<std::string, 6> axis_name;
  std::optional<std::size_t> t_s, utc;
  std::string time_name;
  std::size_t fields = 0;
};

CsvLayout csv_layout(const Options& o, const std::vector<std::string_view>& header, std::size_t line_no) {
  const std::string where = o.input + ":" + std::to_string(line_no);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < header.size(); ++i) {
    names.push_back(lower(header[i]));
    if (names.back().empty()) throw ImportError(where + ": empty column name in the header row");
    for (std::size_t j = 0; j < i; ++j)
      if (names[j] == names[i]) throw ImportError(where + ": column '" + std::string(header[i]) + "' appears twice");
  }
  std::string all;
  for (std::size_t i = 0; i < header.size(); ++i) all += (i ? ", " : "") + std::string(header[i]);
  const auto find = [&](const std::string& name) -> std::optional<std::size_t> {
    const std::string l = lower(name);
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == l) return i;
    return std::nullopt;
  };
  const auto mapped = [&](std::string_view key) -> std::optional<std::string> {
    for (const auto& [k, v] : o.columns)
      if (k == key) return v;
    return std::nullopt;
  };
  CsvLayout l;
  l.fields = header.size();
  for (std::size_t k = 0; k < kAxisKeys.size(); ++k) {
    const std::optional<std::string> m = mapped(kAxisKeys[k]);
    const std::string name = m ? *m : kAxisKeys[k];
    const auto i = find(name);
    if (!i)
      throw ImportError(where + ": no column '" + name + "'" +
                        (m ? " (--columns " + std::string(kAxisKeys[k]) + "=" + name + ")" : "") +
                        "; the header has: " + all +
                        (m ? "" : " (map other names with --columns " + std::string(kAxisKeys[k]) + "=NAME)"));
    l.axis[k] = *i;
    l.axis_name[k] = std::string(header[*i]);
  }
  const std::optional<std::string> mt = mapped("t_s"), mu = mapped("utc");
  if (mt || mu) {
    const std::string name = mt ? *mt : *mu;
    const auto i = find(name);
    if (!i)
      throw ImportError(where + ": no column '" + name + "' (--columns " + (mt ? "t_s" : "utc") + "=" + name +
                        "); the header has: " + all);
    (mt ? l.t_s : l.utc) = *i;
    l.time_name = std::string(header[*i]);
  } else {
    std::optional<std::size_t> t = find("t_s");
    if (!t) t = find("time_s");
    const std::optional<std::size_t> u = find("utc");
    if (t && u)
      throw ImportError(where + ": both '" + std::string(header[*t]) + "' and '" + std::string(header[*u]) +
                        "' are time columns; choose one with --columns t_s=NAME or --columns utc=NAME");
    l.t_s = t;
    l.utc = u;
    if (t || u) l.time_name = std::string(header[t ? *t : *u]);
  }
  for (std::size_t k = 0; k < 6; ++k)
    if ((l.t_s && *l.t_s == l.axis[k]) || (l.utc && *l.utc == l.axis[k]))
      throw ImportError(where + ": column '" + l.axis_name[k] + "' cannot be both " + kAxisKeys[k] + " and the time");
  return l;
}

struct CsvStats {
  std::uint64_t lines = 0;
  std::uint64_t rows = 0;  // data rows, bad ones included
};

void import_csv(const Options& o, std::int64_t start_ns, std::istream& in, RecordingSink& sink, Reporter& bad_rows,
                CsvStats& st, std::string& layout_text) {
  std::optional<CsvLayout> layout;
  std::string line;
  std::uint64_t seq = 0;
  std::optional<std::int64_t> last_ns;
  while (std::getline(in, line)) {
    ++st.lines;
    std::string_view body = trim(line);
    if (st.lines == 1 && body.substr(0, 3) == "\xEF\xBB\xBF") body = trim(body.substr(3));  // a UTF-8 byte order mark
    if (body.empty() || body.front() == '#') continue;
    const std::vector<std::string_view> fields = split_csv(body);
    if (!layout) {
      layout = csv_layout(o, fields, st.lines);
      const bool timed = layout->t_s || layout->utc;
      if (!timed && !o.rate_hz)
        throw ImportError(o.input + ": no time column (t_s, time_s or utc): give the sample rate with --rate-hz R");
      if (timed && o.rate_hz)
        throw ImportError(o.input + ": column '" + layout->time_name +
                          "' gives the times; --rate-hz is for a CSV without a time column");
      if (layout->utc && o.start)
        throw ImportError(o.input + ": column '" + layout->time_name +
                          "' gives UTC times; --start is for t_s or --rate-hz");
      for (std::size_t k = 0; k < 6; ++k)
        layout_text += std::string(k ? "," : "") + kAxisKeys[k] + "=" + layout->axis_name[k];
      continue;
    }
    const std::uint64_t row = st.rows++;
    const std::string where = o.input + ":" + std::to_string(st.lines);
    if (fields.size() != layout->fields) {
      bad_rows.report(where,
                      "expected " + std::to_string(layout->fields) + " fields, found " + std::to_string(fields.size()));
      continue;
    }
    drivers::RawFrame f;
    std::string why;
    for (std::size_t k = 0; k < 6 && why.empty(); ++k) {
      const std::string_view text = fields[layout->axis[k]];
      const std::optional<double> v = parse_number(text);
      if (!v) {
        why = "column '" + layout->axis_name[k] + "': '" + std::string(text) + "' is not a number";
        break;
      }
      const std::optional<double> scale = k < 3 ? o.scale_g : o.scale_h;
      const double counts = std::round(scale ? *v * *scale : *v);
      if (!(counts >= std::numeric_limits<std::int16_t>::min() && counts <= std::numeric_limits<std::int16_t>::max())) {
        why = "column '" + layout->axis_name[k] + "': " + std::string(text) +
              (scale ? " x " + number_text(*scale) + " = " + number_text(counts) + " counts" : std::string(" counts")) +
              " does not fit int16 (-32768..32767)";
        break;
      }
      (k < 3 ? f.g : f.h)[k % 3] = static_cast<std::int16_t>(counts);
    }
    if (!why.empty()) {
      bad_rows.report(where, why);
      continue;
    }
    std::int64_t t_ns = 0;
    if (layout->t_s) {
      const std::string_view text = fields[*layout->t_s];
      const std::optional<double> v = parse_number(text);
      if (!v || std::abs(*v) > 4e9) {
        bad_rows.report(where,
                        "column '" + layout->time_name + "': '" + std::string(text) + "' is not a time in seconds");
        continue;
      }
      t_ns = start_ns + static_cast<std::int64_t>(std::llround(*v * 1e9));
    } else if (layout->utc) {
      const std::string_view text = fields[*layout->utc];
      const std::optional<std::int64_t> v = parse_utc(text);
      if (!v) {
        bad_rows.report(where, "column '" + layout->time_name + "': '" + std::string(text) +
                                   "' is not a UTC time such as 2025-01-01T00:00:00Z");
        continue;
      }
      t_ns = *v;
    } else {
      t_ns = start_ns + static_cast<std::int64_t>(std::llround(static_cast<double>(row) * 1e9 / *o.rate_hz));
    }
    if (last_ns && t_ns < *last_ns) {
      bad_rows.report(where, "time " + text::utc_time_text(t_ns, text::UtcForm::iso_micro) +
                                 " goes back from the previous row's " +
                                 text::utc_time_text(*last_ns, text::UtcForm::iso_micro));
      continue;
    }
    last_ns = t_ns;
    f.utc_ns = t_ns;
    f.mono_ns = t_ns;
    f.counter = static_cast<std::uint8_t>(row & 0xFFu);
    f.seq = ++seq;
    sink.add(f);
  }
  if (in.bad()) throw ImportError(o.input + ": read error after line " + std::to_string(st.lines));
  if (!layout) throw ImportError(o.input + ": no header row (gx,gy,gz,hx,hy,hz)");
}

// ---------------------------------------------------------------- options

Options parse_options(int argc, char** argv, std::ostream& out, bool& help) {
  Options o;
  ArgCursor args(argc, argv);
  const auto input = [&](InputKind k, std::string_view a) {
    if (o.kind) throw UsageError("give one input: --candump LOG or --csv FILE");
    o.kind = k;
    o.input = std::string(args.value(a));
    if (o.input.empty()) throw UsageError(std::string(a) + " needs a file name");
  };
  const auto positive = [&](std::string_view a) {
    const double v = args.number(a);
    if (!(v > 0.0)) throw UsageError(std::string(a) + " must be greater than 0, got " + number_text(v));
    return v;
  };
  while (!args.done()) {
    const std::string_view a = args.next();
    if (a == "--help" || a == "-h") {
      out << kUsage;
      help = true;
      return o;
    }
    if (a == "--candump")
      input(InputKind::candump, a);
    else if (a == "--csv")
      input(InputKind::csv, a);
    else if (a == "--output" || a == "-o")
      o.output = std::string(args.value(a));
    else if (a == "--config")
      o.config = std::string(args.value(a));
    else if (a == "--interface")
      o.interface = std::string(args.value(a));
    else if (a == "--rate-hz")
      o.rate_hz = positive(a);
    else if (a == "--start")
      o.start = std::string(args.value(a));
    else if (a == "--scale-g")
      o.scale_g = positive(a);
    else if (a == "--scale-h")
      o.scale_h = positive(a);
    else if (a == "--columns") {
      const std::string_view list = args.value(a);
      std::size_t at = 0;
      while (at <= list.size()) {
        const std::size_t comma = list.find(',', at);
        const std::string_view item = trim(list.substr(at, comma == list.npos ? list.npos : comma - at));
        at = comma == list.npos ? list.size() + 1 : comma + 1;
        const std::size_t eq = item.find('=');
        if (eq == item.npos || eq == 0 || eq + 1 == item.size())
          throw UsageError("--columns: '" + std::string(item) + "' is not KEY=NAME");
        std::string key = lower(trim(item.substr(0, eq)));
        if (key == "time_s") key = "t_s";
        const std::string name(trim(item.substr(eq + 1)));
        bool known = key == "t_s" || key == "utc";
        for (const char* k : kAxisKeys) known = known || key == k;
        if (!known) throw UsageError("--columns: unknown key '" + key + "' (gx gy gz hx hy hz t_s utc)");
        for (const auto& [k, v] : o.columns)
          if (k == key) throw UsageError("--columns: " + key + " is given twice");
        o.columns.emplace_back(key, name);
      }
      bool t = false, u = false;
      for (const auto& [k, v] : o.columns) {
        t = t || k == "t_s";
        u = u || k == "utc";
      }
      if (t && u) throw UsageError("--columns: give t_s or utc, not both");
    } else
      throw UsageError("unknown option '" + std::string(a) + "'");
  }
  if (!o.kind) throw UsageError("give the input: --candump LOG or --csv FILE");
  if (o.output.empty()) throw UsageError("give the recording to write: --output OUT.mwdrec");
  if (*o.kind == InputKind::candump) {
    for (const auto& [given, name] :
         {std::pair{o.rate_hz.has_value(), "--rate-hz"}, std::pair{o.start.has_value(), "--start"},
          std::pair{o.scale_g.has_value(), "--scale-g"}, std::pair{o.scale_h.has_value(), "--scale-h"},
          std::pair{!o.columns.empty(), "--columns"}})
      if (given)
        throw UsageError(std::string(name) +
                         " is for --csv; a candump log's times and scales come from the log and [can]");
  } else if (o.interface) {
    throw UsageError("--interface is for --candump");
  }
  return o;
}

std::string describe_can(const drivers::can::CanLinkConfig& can) {
  std::string s = "node " + std::to_string(can.node_id) + ": ";
  if (can.fd)
    s += "CAN FD samples on " + hex_id(can.tpdo1());
  else
    s += "TPDO1 " + hex_id(can.tpdo1()) + ", TPDO2 " + hex_id(can.tpdo2()) + ", pair timeout " +
         std::to_string(can.pair_timeout_ms) + " ms";
  if (can.g_scale != 1.0 || can.h_scale != 1.0)
    s += ", g_scale " + number_text(can.g_scale) + ", h_scale " + number_text(can.h_scale);
  return s;
}

int run_import(const Options& o, std::ostream& err) {
  // The configuration first: it is checked before anything is read.
  const daemon::DaemonConfig config =
      o.config ? daemon::load_config_file(*o.config) : daemon::load_config_string("", "defaults");

  std::int64_t start_ns = 0;
  if (o.kind == InputKind::csv) {
    const std::optional<std::int64_t> s = parse_utc(o.start ? *o.start : kDefaultStart);
    if (!s) throw UsageError("--start: '" + *o.start + "' is not a UTC time such as 2025-01-01T00:00:00Z");
    start_ns = *s;
  }

  std::error_code ec;
  if (std::filesystem::is_directory(o.input, ec)) throw ImportError(o.input + ": is a directory, not a file");
  std::ifstream in(o.input, std::ios::binary);
  if (!in) throw ImportError(o.input + ": cannot open: " + text::errno_text(errno));

  struct stat st_out {};
  if (::lstat(o.output.c_str(), &st_out) == 0)
    throw ImportError(o.output + ": exists; record-import does not overwrite a file (remove it or choose another)");
  // The file itself is created with the first block; a directory it cannot
  // be made in is reported now, before the input is read.
  {
    const std::filesystem::path parent = std::filesystem::path(o.output).parent_path();
    const std::string dir = parent.empty() ? std::string(".") : parent.string();
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
      throw ImportError(o.output + ": cannot create it in " + dir + ": " + text::errno_text(errno));
  }

  const bool candump = o.kind == InputKind::candump;
  std::string layout_text;  // csv: filled in once the header row is read
  const std::string kind_text = candump ? "candump log" : "CSV of raw samples";
  const auto header_for = [&](std::int64_t first_utc_ns) {
    // Resolved for the data's date, as mwdd resolves it at start-up (the
    // WMM2025 date when [field] gives none).
    const double year = decimal_year_of(first_utc_ns);
    const daemon::DaemonConfig dated =
        o.config ? daemon::load_config_file(*o.config, year) : daemon::load_config_string("", "defaults", year);
    record::RecordingHeader h;
    h.source = "import";
    h.release = MWD_RELEASE;
    h.run = random_run_id();
    h.file_index = 0;
    h.created_utc_ns = first_utc_ns;
    h.config_file = o.config ? *o.config : "";
    h.config_toml = dated.resolved_toml;
    if (!dated.calibration_file_text.empty()) h.calibration = dated.calibration_file_text;  // as mwdd's own recordings
    h.start_exact = true;
    h.next_survey_id = 1;
    std::string note, link;
    if (candump) {
      link = "candump log " + o.input + (o.interface ? " (interface " + *o.interface + ")" : "") + ", can " +
             describe_can(config.can);
      note = "mwdctl record-import of the candump log " + o.input +
             (o.interface ? ", interface " + *o.interface : std::string()) +
             ", decoded and paired with mwdd's CAN code (" + describe_can(config.can) +
             "). Times: the log's timestamps, used as UTC and as the monotonic time (a log has no monotonic "
             "clock); a frame's time is that of its first half. created_utc_ns is the first frame's time.";
    } else {
      std::string times;
      if (o.rate_hz)
        times = "data row i at " + text::utc_time_text(start_ns, text::UtcForm::iso_micro) + " + i / " +
                number_text(*o.rate_hz) + " Hz";
      else
        times = "from the CSV's time column";
      link = "csv " + o.input;
      note = "mwdctl record-import of the " + kind_text + " " + o.input + " (columns " + layout_text + "; g " +
             (o.scale_g ? "in g x " + number_text(*o.scale_g) + " counts/g" : std::string("in counts")) + ", h " +
             (o.scale_h ? "in nT x " + number_text(*o.scale_h) + " counts/nT" : std::string("in counts")) +
             "). Times: " + times +
             ", used as UTC and as the monotonic time (a CSV has no monotonic clock). "
             "created_utc_ns is the first frame's time.";
    }
    h.link = link;
    h.note = note;
    return record::header_to_json(h);
  };

  RecordingSink sink(o.output, header_for);
  std::string summary;
  if (candump) {
    Reporter unparsed(err, "unparsed lines"), bad(err, "bad frames");
    CandumpStats st;
    import_candump(o, config.can, in, sink, err, unparsed, bad, st);
    const bool written = sink.finish();
    summary =
        o.input + ": " + plural(st.lines, "line", "lines") + ", " + plural(sink.frames(), "frame", "frames") +
        (written ? " written to " + o.output + " (" + plural(sink.blocks(), "block", "blocks") + ")" : " written") +
        ", " + plural(unparsed.count(), "unparsed line", "unparsed lines") + ", " +
        plural(st.unpaired, "unpaired half", "unpaired halves");
    if (bad.count()) summary += ", " + plural(bad.count(), "bad frame", "bad frames");
    if (st.other_frames) summary += ", " + plural(st.other_frames, "other frame", "other frames") + " skipped";
    if (st.error_frames) summary += ", " + plural(st.error_frames, "error frame", "error frames") + " skipped";
  } else {
    Reporter bad_rows(err, "bad rows");
    CsvStats st;
    import_csv(o, start_ns, in, sink, bad_rows, st, layout_text);
    const bool written = sink.finish();
    summary =
        o.input + ": " + plural(st.lines, "line", "lines") + ", " + plural(st.rows, "data row", "data rows") + ", " +
        plural(sink.frames(), "frame", "frames") +
        (written ? " written to " + o.output + " (" + plural(sink.blocks(), "block", "blocks") + ")" : " written") +
        ", " + plural(bad_rows.count(), "bad row", "bad rows") + " skipped";
  }
  err << kPrefix << summary << '\n';
  if (sink.frames() == 0) {
    err << kPrefix << o.input << ": no frame in the " << kind_text << "; " << o.output << " was not written\n";
    return 1;
  }
  return 0;
}

}  // namespace

int record_import_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  Options o;
  try {
    bool help = false;
    o = parse_options(argc, argv, out, help);
    if (help) return 0;
  } catch (const UsageError& e) {
    err << kPrefix << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    return run_import(o, err);
  } catch (const UsageError& e) {
    err << kPrefix << e.what() << "\n";
  } catch (const daemon::ConfigError& e) {
    err << kPrefix << e.what() << "\n";
  } catch (const std::exception& e) {
    err << kPrefix << e.what() << "\n";
  }
  return 2;
}

}  // namespace mwd::tools
