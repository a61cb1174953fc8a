#include "tools/mwdctl/stand_capture_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <istream>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "text/json_writer.hpp"
#include "tools/cli/cli_args.hpp"
#include "tools/mwdctl/csv_table.hpp"
#include "tools/mwdctl/display_client.hpp"

namespace mwd::tools {

namespace {

constexpr const char* kUsage =
    "usage: mwdctl stand-capture -o STAND.csv [--positions POSITIONS.csv] [--seconds S] [--settle S]\n"
    "                            [--max-spread F] [--socket PATH]\n"
    "  Records a calibration-stand run through a running mwdd, for `mwdctl calibrate-tool`.\n"
    "  For each stand position it asks you to set the stand and press Enter, waits --settle\n"
    "  seconds (default 2), has mwdd average the tool's raw counts over --seconds (default 5),\n"
    "  and appends one row to STAND.csv: inc_deg,azi_deg,tf_deg,temp_c,gx,gy,gz,hx,hy,hz,\n"
    "  frames,g_spread,h_spread. The attitude is the stand's (the rotation of docs/frames.md,\n"
    "  toolface the gravity toolface, azimuth magnetic unless calibrate-tool gets --declination).\n"
    "  --positions  a CSV with inc_deg,azi_deg,tf_deg (and temp_c, used when the tool sends no\n"
    "               temperature); without it you type each position as INC AZI TF [TEMP_C],\n"
    "               and an empty line ends the run\n"
    "  --max-spread the largest standard deviation of a triad's counts over the average, as a\n"
    "               fraction of its magnitude (default 0.002): a position where the tool moved\n"
    "               or was bumped is measured again (answer r) or skipped (s)\n"
    "  Rows are appended as they are measured: an interrupted run keeps what it has.\n"
    "  exit: 0 done, 1 mwdd refused or stopped answering, 2 usage, 3 a bad positions file\n";

struct Position {
  double inc = 0, azi = 0, tf = 0;
  std::optional<double> temp_c;
  std::size_t line = 0;  // in the positions CSV (0: typed in)
};

struct Options {
  std::string socket = kDefaultDisplaySocket;
  std::string output;
  std::string positions;
  double seconds = 5.0;
  double settle = 2.0;
  double max_spread = 0.002;
};

std::optional<Position> parse_typed(const std::string& line, std::string& why) {
  std::istringstream in(line);
  Position p;
  double t = 0;
  if (!(in >> p.inc >> p.azi >> p.tf)) {
    why = "type INC AZI TF [TEMP_C], e.g. 90 30 120";
    return std::nullopt;
  }
  if (in >> t) p.temp_c = t;
  std::string rest;
  if (in >> rest) {
    why = "more than four numbers";
    return std::nullopt;
  }
  if (!(p.inc >= 0.0 && p.inc <= 180.0) || !std::isfinite(p.azi) || !std::isfinite(p.tf)) {
    why = "the inclination must be 0..180 deg and the angles finite";
    return std::nullopt;
  }
  return p;
}

double norm3(const nlohmann::json& v) {
  double s = 0;
  for (const auto& x : v) s += x.get<double>() * x.get<double>();
  return std::sqrt(s);
}

double largest(const nlohmann::json& v) {
  double m = 0;
  for (const auto& x : v) m = std::max(m, x.get<double>());
  return m;
}

// One average from mwdd, or nothing (err says why).
// AVERAGE lines go to every client: ours is the one with our request's id
// (this process's id and a counter, unique among the clients of one mwdd).
std::optional<nlohmann::json> average(DisplayClient& c, double seconds, std::ostream& err) {
  static std::uint64_t next = 0;
  const std::uint64_t id = (static_cast<std::uint64_t>(::getpid()) << 24) + ++next;
  std::string cmd;
  text::JsonWriter w(cmd);
  w.begin().field("cmd", "average").field("seconds", seconds, 3).field("id", id).end().finish();
  c.send_line(cmd);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds + 15.0);
  bool started = false;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto msg = c.next(std::chrono::milliseconds(200));
    if (!msg) continue;
    const std::string cls = msg->value("class", "");
    if (cls == "ERROR") {
      err << "mwdctl stand-capture: mwdd: " << msg->value("message", "") << '\n';
      return std::nullopt;
    }
    const auto mine = [&] { return msg->value("id", std::uint64_t{0}) == id; };
    if (cls == "AVERAGING" && mine()) started = true;
    if (cls == "AVERAGE" && started && mine()) return msg;
  }
  err << "mwdctl stand-capture: no average from mwdd within " << seconds + 15.0 << " s (is the tool link up?)\n";
  return std::nullopt;
}

std::string row_text(const Position& p, double temp_c, const nlohmann::json& a, double g_spread, double h_spread) {
  char buf[512];
  const auto& g = a["g"];
  const auto& h = a["h"];
  std::snprintf(buf, sizeof buf, "%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%llu,%.6f,%.6f\n", p.inc, p.azi,
                p.tf, temp_c, g[0].get<double>(), g[1].get<double>(), g[2].get<double>(), h[0].get<double>(),
                h[1].get<double>(), h[2].get<double>(), static_cast<unsigned long long>(a.value("frames", 0ULL)),
                g_spread, h_spread);
  return buf;
}

}  // namespace

int stand_capture_main(int argc, char** argv, std::istream& in, std::ostream& out, std::ostream& err) {
  Options opt;
  try {
    ArgCursor a(argc, argv);
    while (!a.done()) {
      const std::string_view o = a.next();
      if (o == "-o" || o == "--output")
        opt.output = a.value(o);
      else if (o == "--positions")
        opt.positions = a.value(o);
      else if (o == "--seconds")
        opt.seconds = a.number(o);
      else if (o == "--settle")
        opt.settle = a.number(o);
      else if (o == "--max-spread")
        opt.max_spread = a.number(o);
      else if (o == "--socket")
        opt.socket = a.value(o);
      else if (o == "-h" || o == "--help") {
        out << kUsage;
        return 0;
      } else
        throw UsageError("unknown option '" + std::string(o) + "'");
    }
    if (opt.output.empty()) throw UsageError("-o STAND.csv is required");
    if (!(opt.seconds >= 0.1 && opt.seconds <= 600.0)) throw UsageError("--seconds must be in [0.1, 600]");
    if (!(opt.settle >= 0.0 && opt.settle <= 600.0)) throw UsageError("--settle must be in [0, 600]");
    if (!(opt.max_spread > 0.0 && opt.max_spread <= 1.0)) throw UsageError("--max-spread must be in (0, 1]");
  } catch (const UsageError& e) {
    err << "mwdctl stand-capture: " << e.what() << '\n' << kUsage;
    return 2;
  }

  std::vector<Position> planned;
  if (!opt.positions.empty()) {
    try {
      const CsvTable t = CsvTable::read_file(opt.positions);
      for (std::size_t r = 0; r < t.rows(); ++r) {
        Position p;
        p.inc = t.number(r, "inc_deg");
        p.azi = t.number(r, "azi_deg");
        p.tf = t.number(r, "tf_deg");
        if (t.has_column("temp_c")) p.temp_c = t.number(r, "temp_c");
        p.line = t.line_of(r);
        if (!(p.inc >= 0.0 && p.inc <= 180.0)) {
          err << "mwdctl stand-capture: " << opt.positions << ":" << p.line << ": inc_deg must be 0..180\n";
          return 3;
        }
        planned.push_back(p);
      }
    } catch (const CsvError& e) {
      err << "mwdctl stand-capture: " << e.what() << '\n';
      return 3;
    }
    if (planned.empty()) {
      err << "mwdctl stand-capture: " << opt.positions << ": no positions\n";
      return 3;
    }
  }

  std::ofstream file(opt.output, std::ios::app);
  if (!file) {
    err << "mwdctl stand-capture: cannot write " << opt.output << '\n';
    return 1;
  }
  file.seekp(0, std::ios::end);
  if (file.tellp() == 0)
    file << "inc_deg,azi_deg,tf_deg,temp_c,gx,gy,gz,hx,hy,hz,frames,g_spread,h_spread\n" << std::flush;

  try {
    DisplayClient c(opt.socket);
    std::size_t done = 0;
    for (std::size_t k = 0;; ++k) {
      Position p;
      std::string line;
      if (!planned.empty()) {
        if (k == planned.size()) break;
        p = planned[k];
        out << "position " << k + 1 << "/" << planned.size() << ": inc " << p.inc << " azi " << p.azi << " tf " << p.tf
            << " — set the stand, then press Enter (q: stop) " << std::flush;
        if (!std::getline(in, line) || line == "q") break;
      } else {
        out << "position " << k + 1 << ": INC AZI TF [TEMP_C] (empty: done) > " << std::flush;
        if (!std::getline(in, line) || line.find_first_not_of(" \t\r") == std::string::npos) break;
        std::string why;
        const auto typed = parse_typed(line, why);
        if (!typed) {
          err << "mwdctl stand-capture: " << why << '\n';
          --k;
          continue;
        }
        p = *typed;
      }
      while (true) {
        if (opt.settle > 0) std::this_thread::sleep_for(std::chrono::duration<double>(opt.settle));
        const auto a = average(c, opt.seconds, err);
        if (!a) return 1;
        const double g_spread = largest((*a)["g_sd"]) / std::max(norm3((*a)["g"]), 1e-9);
        const double h_spread = largest((*a)["h_sd"]) / std::max(norm3((*a)["h"]), 1e-9);
        std::string problem;
        if (a->value("saturated_frames", 0ULL) > 0)
          problem = "the tool reported saturated readings";
        else if (g_spread > opt.max_spread || h_spread > opt.max_spread)
          problem = "the readings spread by " + std::to_string(std::max(g_spread, h_spread)) +
                    " of their magnitude (limit " + std::to_string(opt.max_spread) + "): the tool moved";
        std::optional<double> temp_c = p.temp_c;
        if ((*a)["temp_c"].is_number()) temp_c = (*a)["temp_c"].get<double>();
        if (problem.empty() && !temp_c)
          problem = "the tool sends no temperature: give temp_c in the positions file or type it";
        if (problem.empty()) {
          file << row_text(p, *temp_c, *a, g_spread, h_spread) << std::flush;
          ++done;
          out << "  " << a->value("frames", 0ULL) << " frames over " << (*a)["seconds"].get<double>() << " s at "
              << *temp_c << " degC: recorded\n";
          break;
        }
        out << "  " << problem << ": r to measure again, s to skip > " << std::flush;
        std::string answer;
        if (!std::getline(in, answer) || answer == "s") break;
      }
    }
    out << "stand-capture: " << done << " positions in " << opt.output << '\n';
    return 0;
  } catch (const DisplayClientError& e) {
    err << "mwdctl stand-capture: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace mwd::tools
