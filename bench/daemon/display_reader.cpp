// A fast display client for pipeline_bench.py: connects to mwdd's display
// socket, reads everything with large receives, and prints what it read as
// one JSON object: bytes, lines, SURVEY lines, SURVEY seq gaps, whether the
// daemon closed the connection (a dropped client sees EOF), and optionally
// the frame-receive-to-read latency of each SURVEY line.
//
// usage: display_reader SOCKET [--warmup S] [--seconds S] [--latency] [--send LINE]
//   --warmup   read but do not count for S seconds first (default 1)
//   --seconds  count for S seconds (default 10)
//   --latency  parse each SURVEY "time" and record now - time (CLOCK_REALTIME)
//   --send     a command line to send after connecting (e.g. '{"cmd":"watch","rate_hz":0}')
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace {

std::int64_t now_ns(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// Days since 1970-01-01 of a civil date (Howard Hinnant's algorithm).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3u : 9u)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

std::int64_t digits(const char* p, int n) {
  std::int64_t v = 0;
  for (int i = 0; i < n; ++i) v = v * 10 + (p[i] - '0');
  return v;
}

// "YYYY-MM-DDTHH:MM:SS.uuuuuuZ" -> ns since the epoch, or -1.
std::int64_t parse_utc(std::string_view s) {
  if (s.size() < 27 || s[4] != '-' || s[10] != 'T' || s[19] != '.') return -1;
  const char* p = s.data();
  const std::int64_t days =
      days_from_civil(digits(p, 4), static_cast<unsigned>(digits(p + 5, 2)), static_cast<unsigned>(digits(p + 8, 2)));
  const std::int64_t sec = days * 86400 + digits(p + 11, 2) * 3600 + digits(p + 14, 2) * 60 + digits(p + 17, 2);
  return sec * 1'000'000'000 + digits(p + 20, 6) * 1000;
}

struct Counts {
  std::uint64_t bytes = 0, lines = 0, survey = 0, other = 0, seq_gaps = 0, seq_missing = 0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: display_reader SOCKET [--warmup S] [--seconds S] [--latency] [--send LINE]\n");
    return 2;
  }
  const char* path = argv[1];
  double warmup_s = 1.0, seconds = 10.0;
  bool latency = false;
  std::string send_line;
  for (int i = 2; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--warmup" && i + 1 < argc)
      warmup_s = std::atof(argv[++i]);
    else if (a == "--seconds" && i + 1 < argc)
      seconds = std::atof(argv[++i]);
    else if (a == "--latency")
      latency = true;
    else if (a == "--send" && i + 1 < argc)
      send_line = std::string(argv[++i]) + "\n";
    else {
      std::fprintf(stderr, "display_reader: unknown argument %s\n", argv[i]);
      return 2;
    }
  }

  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int rcvbuf = 8 << 20;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path, sizeof addr.sun_path - 1);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    std::perror("display_reader: connect");
    return 1;
  }
  if (!send_line.empty() && ::send(fd, send_line.data(), send_line.size(), MSG_NOSIGNAL) < 0) {
    std::perror("display_reader: send");
    return 1;
  }
  // A receive timeout keeps the time checks going when the daemon is quiet.
  timeval tv{0, 100'000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);

  std::vector<char> buf(4 << 20);
  std::size_t have = 0;  // bytes of an incomplete line kept at the front
  Counts c;
  std::vector<std::int64_t> lat_ns;
  if (latency) lat_ns.reserve(1 << 20);
  std::uint64_t last_seq = 0;
  bool have_seq = false, eof = false, counting = false;
  const std::int64_t t_start = now_ns(CLOCK_MONOTONIC);
  const std::int64_t t_count = t_start + static_cast<std::int64_t>(warmup_s * 1e9);
  const std::int64_t t_end = t_count + static_cast<std::int64_t>(seconds * 1e9);
  std::int64_t t_counted_from = t_count;

  while (true) {
    const std::int64_t now = now_ns(CLOCK_MONOTONIC);
    if (now >= t_end) break;
    if (!counting && now >= t_count) {
      counting = true;
      t_counted_from = now;
    }
    if (have == buf.size()) buf.resize(buf.size() * 2);  // a line longer than the buffer (never in practice)
    const ssize_t n = ::recv(fd, buf.data() + have, buf.size() - have, 0);
    if (n == 0) {
      eof = true;
      break;
    }
    if (n < 0) continue;  // timeout or EINTR
    const std::int64_t read_utc = latency ? now_ns(CLOCK_REALTIME) : 0;
    const std::size_t end = have + static_cast<std::size_t>(n);
    if (counting) c.bytes += static_cast<std::uint64_t>(n);
    std::size_t pos = 0;
    while (pos < end) {
      const void* nl = std::memchr(buf.data() + pos, '\n', end - pos);
      if (!nl) break;
      const std::size_t stop = static_cast<std::size_t>(static_cast<const char*>(nl) - buf.data());
      const std::string_view line(buf.data() + pos, stop - pos);
      pos = stop + 1;
      static constexpr std::string_view kSurvey = R"({"class":"SURVEY")";
      const bool survey = line.substr(0, kSurvey.size()) == kSurvey;
      if (survey) {
        // "seq" follows "time" near the start of the line.
        const std::size_t s = line.find(R"("seq":)");
        if (s != std::string_view::npos) {
          std::uint64_t seq = 0;
          for (std::size_t i = s + 6; i < line.size() && line[i] >= '0' && line[i] <= '9'; ++i)
            seq = seq * 10 + static_cast<std::uint64_t>(line[i] - '0');
          if (counting && have_seq && seq != last_seq + 1) {
            ++c.seq_gaps;
            if (seq > last_seq) c.seq_missing += seq - last_seq - 1;
          }
          last_seq = seq;
          have_seq = true;
        }
        if (latency && counting) {
          const std::size_t t = line.find(R"("time":")");
          if (t != std::string_view::npos) {
            const std::int64_t stamp = parse_utc(line.substr(t + 8));
            if (stamp > 0) lat_ns.push_back(read_utc - stamp);
          }
        }
      }
      if (counting) {
        ++c.lines;
        survey ? ++c.survey : ++c.other;
      }
    }
    have = end - pos;
    if (have) std::memmove(buf.data(), buf.data() + pos, have);
  }
  const double elapsed = static_cast<double>(now_ns(CLOCK_MONOTONIC) - t_counted_from) * 1e-9;
  ::close(fd);

  std::printf(
      "{\"seconds\":%.3f,\"bytes\":%llu,\"lines\":%llu,\"survey\":%llu,\"other\":%llu,\"seq_gaps\":%llu,"
      "\"seq_missing\":%llu,\"eof\":%s,\"mb_per_s\":%.2f,\"lines_per_s\":%.0f",
      elapsed, static_cast<unsigned long long>(c.bytes), static_cast<unsigned long long>(c.lines),
      static_cast<unsigned long long>(c.survey), static_cast<unsigned long long>(c.other),
      static_cast<unsigned long long>(c.seq_gaps), static_cast<unsigned long long>(c.seq_missing),
      eof ? "true" : "false", elapsed > 0 ? static_cast<double>(c.bytes) / elapsed / 1e6 : 0.0,
      elapsed > 0 ? static_cast<double>(c.lines) / elapsed : 0.0);
  if (latency && !lat_ns.empty()) {
    std::sort(lat_ns.begin(), lat_ns.end());
    const auto at = [&](double q) {
      return static_cast<double>(lat_ns[std::min(lat_ns.size() - 1,
                                                 static_cast<std::size_t>(q * static_cast<double>(lat_ns.size())))]) *
             1e-6;
    };
    std::printf(",\"latency_n\":%zu,\"p50_ms\":%.3f,\"p99_ms\":%.3f,\"max_ms\":%.3f", lat_ns.size(), at(0.5), at(0.99),
                static_cast<double>(lat_ns.back()) * 1e-6);
  }
  std::printf("}\n");
  return 0;
}
