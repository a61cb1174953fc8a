#include "tools/mwdctl/replay_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <toml++/toml.h>

#include "daemon/base/config_reader.hpp"
#include "daemon/config_diff.hpp"
#include "daemon/daemon_config.hpp"
#include "daemon/fit_state.hpp"
#include "daemon/plc/register_map.hpp"
#include "daemon/replay_runner.hpp"
#include "geo/site_input.hpp"
#include "record/recording_file.hpp"
#include "record/recording_header.hpp"
#include "survey_log/survey_listing.hpp"
#include "text/json_writer.hpp"
#include "text/utc_time.hpp"
#include "tools/cli/cli_args.hpp"
#include "tools/mwdctl/surveys_command.hpp"

namespace mwd::tools {

namespace {

constexpr const char* kUsage =
    "usage: mwdctl replay RECORDING... [--config FILE] [--from T] [--to T]\n"
    "                     [--output lines|surveys|summary|frames] [--classes LIST] [--survey-every N]\n"
    "                     [--plc-registers]\n"
    "  Runs a recording's frames through mwdd's own processing, in the recording's\n"
    "  time, with the survey and calibrate commands where they were given live.\n"
    "  RECORDING: .mwdrec files of one or more runs, in time order (a directory\n"
    "  stands for its .mwdrec files). A new run starts from its own configuration\n"
    "  and saved state, as mwdd did when it restarted.\n"
    "  --config FILE    replay with this mwdd configuration instead of the recorded\n"
    "                   one (calibration, [field], [reference], [qc], ...); what\n"
    "                   differs is reported. With no [field] date, the WMM2025 is\n"
    "                   evaluated for the recording's date, not today's.\n"
    "  --set TABLE.KEY=VALUE  change one setting (a TOML value: --set qc.dip_tolerance_deg=0.2,\n"
    "                   --set reference.mode='\"sweep-mean\"'); repeatable, on top of --config\n"
    "  --from T, --to T print only frames in this UTC window (T: 2026-12-16T02:13:00Z,\n"
    "                   or +SECONDS from the first frame). Frames before --from are\n"
    "                   still processed, so the state at --from is the live one.\n"
    "  --output lines   the display protocol's lines (default): SURVEY, SWEEP, FIT,\n"
    "                   VECTOR, STATION, and a STATUS line at the end of each run\n"
    "  --output surveys the station surveys as CSV (the columns of mwdctl surveys --csv,\n"
    "                   its wellpath from the default tie-in, in metres, true north)\n"
    "  --output summary frames, gaps, link events, fits, surveys, QC failures and the\n"
    "                   azimuth spread of each station\n"
    "  --output frames  the recorded frames as CSV, raw as the link delivered them:\n"
    "                   seq,time,temp_c,gx,gy,gz,hx,hy,hz,counter,status (temp_c empty when\n"
    "                   the link carried none); `mwdctl calibrate-tool apply CAL` reads it\n"
    "  --output A,B     several in one pass (lines, then summary, then surveys, each after\n"
    "                   a \"# summary\" or \"# surveys\" heading line; frames alone)\n"
    "  --classes LIST   lines: only these classes (e.g. fit,vector,station)\n"
    "  --survey-every N lines: one SURVEY line in N (default 1: all)\n"
    "  --plc-registers  lines: the PLC register image after each run (a PLC line)\n"
    "exit status: 0 replayed; 1 a recording is damaged (what came before the damage\n"
    "was replayed, and the error names the file and offset); 2 usage or configuration.\n";

enum class OutputKind { lines, surveys, summary, frames };

struct Options {
  std::vector<std::string> recordings;
  std::optional<std::string> config;
  std::optional<std::string> from, to;
  std::set<OutputKind> outputs{OutputKind::lines};
  bool has(OutputKind k) const { return outputs.count(k) != 0; }
  std::set<std::string> classes;  // empty: all
  std::uint64_t survey_every = 1;
  bool plc_registers = false;
  std::vector<std::pair<std::string, std::string>> sets;  // --set table.key=VALUE
};

// The configuration text with each --set applied (VALUE is a TOML value).
std::string apply_sets(const std::string& toml_text, const std::vector<std::pair<std::string, std::string>>& sets) {
  toml::table root = toml::parse(toml_text);
  for (const auto& [key, value] : sets) {
    const auto dot = key.find('.');
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error& e) {
      throw daemon::ConfigError("--set " + key + "=" + value + ": not a TOML value (strings need quotes)");
    }
    const std::string table = key.substr(0, dot), name = key.substr(dot + 1);
    if (!root.contains(table)) root.insert(table, toml::table{});
    toml::table* t = root[table].as_table();
    if (!t) throw daemon::ConfigError("--set " + key + ": " + table + " is not a table");
    t->insert_or_assign(name, *parsed.get("v"));
  }
  std::ostringstream out;
  out << root << '\n';
  return out.str();
}

const char* class_name(daemon::LineClass c) {
  switch (c) {
    case daemon::LineClass::version: return "version";
    case daemon::LineClass::survey: return "survey";
    case daemon::LineClass::fit: return "fit";
    case daemon::LineClass::sweep: return "sweep";
    case daemon::LineClass::status: return "status";
    case daemon::LineClass::error: return "error";
    case daemon::LineClass::vector: return "vector";
    case daemon::LineClass::station: return "station";
    case daemon::LineClass::average: return "average";
  }
  return "?";
}

// "2026-12-16T02:13:00Z" (seconds may have a fraction) to ns since the epoch.
std::optional<std::int64_t> parse_utc(std::string_view t) { return text::parse_utc_time(t); }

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

std::vector<std::string> expand(const std::vector<std::string>& args, std::ostream& err, bool& ok);

// One run's replay: its configuration, its runner, and what it prints.
class RunReplay {
 public:
  RunReplay(const Options& opt, const record::RecordingHeader& h, const std::string& file, std::ostream& out,
            std::ostream& err)
      : opt_(opt), header_(h), out_(out) {
    // The recorded calibration file's text stands in for the file itself,
    // which may be gone or changed since the run.
    const std::string* recorded_calibration = h.calibration ? &*h.calibration : nullptr;
    const daemon::DaemonConfig recorded = daemon::load_config_string(h.config_toml, file + " (recorded configuration)",
                                                                     std::nullopt, recorded_calibration);
    if (opt.config || !opt.sets.empty()) {
      config_ = opt.config ? daemon::load_config_file(*opt.config, decimal_year_of(h.created_utc_ns)) : recorded;
      if (!opt.sets.empty()) {
        const std::string set_toml = apply_sets(config_.resolved_toml, opt.sets);
        // The recorded file's text stands in only while the file named is the
        // recorded one: --set calibration.file=... reads the new file.
        bool same_file = !opt.config;
        for (const auto& d : daemon::config_differences(recorded.resolved_toml, set_toml))
          if (d.key == "calibration.file") same_file = false;
        config_ =
            daemon::load_config_string(set_toml, opt.config ? *opt.config + " with --set" : file + " with --set",
                                       decimal_year_of(h.created_utc_ns), same_file ? recorded_calibration : nullptr);
      }
      changes_ = daemon::config_differences(recorded.resolved_toml, config_.resolved_toml);
      // The same file name may hold another calibration now: the id says.
      if (recorded.pipeline.calibration.id != config_.pipeline.calibration.id)
        changes_.push_back({"calibration (id)", recorded.pipeline.calibration.id, config_.pipeline.calibration.id});
      // Where the daemon's own files and sockets are does not change a replay.
      std::erase_if(changes_, [](const daemon::ConfigDifference& d) {
        for (const char* t : {"link.", "can.", "rtu.", "sim.", "display.", "state.", "plc.", "plc_rtu.", "wits.",
                              "log.", "record.", "pipeline."})
          if (d.key.rfind(t, 0) == 0) return true;
        return false;
      });
      err << "mwdctl replay: " << file << ": replayed with " << describe_config() << "; "
          << (changes_.empty() ? "it changes no processing setting of the recording"
                               : "it differs from the recording in:")
          << '\n';
      for (const auto& d : changes_) err << "  " << d.key << ": recorded " << d.recorded << ", now " << d.now << '\n';
    } else {
      config_ = recorded;
    }
    daemon::ReplayStart start;
    start.next_survey_id = h.next_survey_id;
    if (!h.fit_state.empty()) {
      daemon::FitStateLoad loaded = daemon::parse_fit_state(h.fit_state);
      const std::string why =
          loaded.state ? daemon::calibration_mismatch(*loaded.state, config_.pipeline.calibration) : std::string();
      if (loaded.state && why.empty())
        start.fit = std::move(loaded.state);
      else if (loaded.state)
        err << "mwdctl replay: " << file << ": the recorded start fit is dropped: " << why
            << " (the replay fits again at its first sweep)\n";
      else
        err << "mwdctl replay: " << file << ": the recorded start fit is unusable (" << loaded.error
            << "); starting without it\n";
    }
    if (!h.start_exact)
      err << "mwdctl replay: " << file << ": file " << h.file_index << " of run " << h.run
          << " does not start the run: it starts from the last fit before it, so the output differs from the live "
             "run until the next refit (give the run's first file too)\n";
    daemon::ReplayRunner::Window window;
    window.from_utc_ns = from_ns_;
    window.to_utc_ns = to_ns_;
    daemon::ReplayRunner::Output output;
    if (opt.has(OutputKind::lines))
      output.line = [this](daemon::LineClass c, std::string_view text) { print_line(c, text); };
    if (opt.has(OutputKind::surveys)) output.station = [this](const StationSurvey& s) { surveys_.push_back(s); };
    const bool live_lines = opt.has(OutputKind::lines) &&
                            (opt.classes.empty() || opt.classes.count("survey") || opt.classes.count("sweep"));
    runner_.emplace(config_, start, window, live_lines, std::move(output));
    if (opt.has(OutputKind::lines) && (opt.classes.empty() || opt.classes.count("replay"))) {
      std::string l;
      text::JsonWriter w(l);
      w.begin().field("class", "REPLAY").field("run", h.run).field("source", h.source);
      w.field("config", opt.config ? "given" : (opt.sets.empty() ? "recorded" : "recorded with --set"));
      w.array("config_changes");
      for (const auto& change : changes_) w.begin().field("key", change.key).end();
      w.end_array().end().finish_line();
      out_ << l;
    }
  }

  std::string describe_config() const {
    std::string d = opt_.config ? *opt_.config : std::string("the recorded configuration");
    for (const auto& [k, v] : opt_.sets) d += " --set " + k + "=" + v;
    return d;
  }

  void set_window(std::optional<std::int64_t> from, std::optional<std::int64_t> to) {
    from_ns_ = from;
    to_ns_ = to;
    runner_->set_window({from, to});
  }
  bool feed(const record::Record& r) {
    if (opt_.has(OutputKind::frames) && r.kind == record::RecordKind::frame && in_window(r.frame.utc_ns))
      print_frame(r.frame);
    return runner_->feed(r);
  }
  daemon::ReplayRunner& runner() { return *runner_; }

  void finish(std::vector<StationSurvey>& all_surveys, std::vector<std::string>& summaries) {
    runner_->finish();
    if (opt_.has(OutputKind::lines) && opt_.plc_registers) {
      daemon::plc::RegisterImage img{};
      const daemon::plc::PlcCounters counters{};
      const daemon::Snapshot snap = runner_->last_snapshot();
      daemon::plc::build_register_image(
          {snap, runner_->status("").link_state == drivers::LinkState::up, snap.mono_ns, counters}, config_.plc.map,
          img);
      std::string l;
      text::JsonWriter w(l);
      w.begin().field("class", "PLC").array("registers");
      for (const std::uint16_t r : img) w.element(std::int64_t{r});
      w.end_array().end().finish_line();
      out_ << l;
    }
    all_surveys.insert(all_surveys.end(), surveys_.begin(), surveys_.end());
    summaries.push_back(summary_text());
  }

 private:
  bool in_window(std::int64_t utc_ns) const {
    return (!from_ns_ || utc_ns >= *from_ns_) && (!to_ns_ || utc_ns <= *to_ns_);
  }
  void print_frame(const drivers::RawFrame& f) {
    char utc[text::kUtcTextMax];
    const std::size_t n = text::format_utc_time(f.utc_ns, text::UtcForm::iso_micro, utc);
    char temp[16] = "";
    if (f.temperature != drivers::kNoTemperature) std::snprintf(temp, sizeof temp, "%.2f", f.temperature / 100.0);
    char buf[192];
    std::snprintf(buf, sizeof buf, "%llu,%.*s,%s,%d,%d,%d,%d,%d,%d,%u,%u\n", static_cast<unsigned long long>(f.seq),
                  static_cast<int>(n), utc, temp, f.g[0], f.g[1], f.g[2], f.h[0], f.h[1], f.h[2],
                  static_cast<unsigned>(f.counter), static_cast<unsigned>(f.status));
    out_ << buf;
  }

  void print_line(daemon::LineClass c, std::string_view text) {
    if (!opt_.classes.empty() && !opt_.classes.count(class_name(c))) return;
    if (c == daemon::LineClass::survey && opt_.survey_every > 1 && (survey_lines_++ % opt_.survey_every) != 0) return;
    out_ << text;
  }

  std::string summary_text() const {
    const daemon::ReplaySummary& s = runner_->summary();
    std::ostringstream o;
    char buf[256];
    o << "run " << header_.run << " (" << header_.source << ", mwdd " << header_.release << "), link: " << header_.link
      << "\n";
    if (s.frames) {
      std::snprintf(buf, sizeof buf, "  span: %s to %s (%.1f s)\n",
                    text::utc_time_text(s.first_utc_ns, text::UtcForm::iso_micro).c_str(),
                    text::utc_time_text(s.last_utc_ns, text::UtcForm::iso_micro).c_str(),
                    static_cast<double>(s.last_utc_ns - s.first_utc_ns) * 1e-9);
      o << buf;
    }
    o << "  frames: " << s.frames << ", rejected " << s.bad_frames << ", gaps " << s.gaps << " (" << s.frames_missing
      << " frames missing), records lost before the file " << s.lost_records << "\n";
    auto counts = [&](const char* what, const std::map<std::string, std::uint64_t>& m) {
      o << "  " << what << ":";
      if (m.empty()) o << " none";
      bool first = true;
      for (const auto& [k, v] : m) {
        o << (first ? " " : ", ") << k << " " << v;
        first = false;
      }
      o << "\n";
    };
    counts("link events", s.link_events);
    o << "  commands: survey " << s.commands_survey << ", calibrate " << s.commands_calibrate << "\n";
    counts("fits", s.fits);
    counts("vector solutions", s.vectors);
    o << "  station surveys: " << s.surveys << ", QC failures " << s.qc_failures << "\n";
    o << "  stations: " << s.stations.size() << "\n";
    std::size_t worst_raw = 0, worst_corr = 0;
    for (std::size_t i = 0; i < s.stations.size(); ++i) {
      const daemon::ReplayStation& st = s.stations[i];
      std::snprintf(
          buf, sizeof buf,
          "    station %zu: from %s, inc %.2f, %llu sweeps, azimuth spread raw %.2f deg, corrected %.2f deg (%s)\n",
          i + 1, text::utc_time_text(st.first_utc_ns, text::UtcForm::iso_micro).c_str(), st.inclination_deg,
          static_cast<unsigned long long>(st.sweeps), st.raw_spread_deg, st.corrected_spread_deg, to_string(st.model));
      o << buf;
      if (st.raw_spread_deg > s.stations[worst_raw].raw_spread_deg) worst_raw = i;
      if (std::isnan(s.stations[worst_corr].corrected_spread_deg) ||
          st.corrected_spread_deg > s.stations[worst_corr].corrected_spread_deg)
        worst_corr = i;
    }
    if (!s.stations.empty()) {
      std::snprintf(buf, sizeof buf,
                    "  worst azimuth spread: raw %.2f deg (station %zu), corrected %.2f deg (station %zu)\n",
                    s.stations[worst_raw].raw_spread_deg, worst_raw + 1, s.stations[worst_corr].corrected_spread_deg,
                    worst_corr + 1);
      o << buf;
    }
    if (!changes_.empty()) {
      o << "  replayed with " << describe_config() << ", which differs from the recording in:\n";
      for (const auto& d : changes_) o << "    " << d.key << ": recorded " << d.recorded << ", now " << d.now << "\n";
    }
    return o.str();
  }

  const Options& opt_;
  record::RecordingHeader header_;
  std::ostream& out_;
  daemon::DaemonConfig config_;
  std::vector<daemon::ConfigDifference> changes_;
  std::optional<std::int64_t> from_ns_, to_ns_;
  std::optional<daemon::ReplayRunner> runner_;
  std::vector<StationSurvey> surveys_;
  std::uint64_t survey_lines_ = 0;
};

}  // namespace

int replay_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  Options opt;
  try {
    ArgCursor args(argc, argv);
    while (!args.done()) {
      const std::string_view a = args.next();
      if (a == "--help" || a == "-h") {
        out << kUsage;
        return 0;
      }
      if (a == "--config")
        opt.config = std::string(args.value(a));
      else if (a == "--from")
        opt.from = std::string(args.value(a));
      else if (a == "--to")
        opt.to = std::string(args.value(a));
      else if (a == "--output") {
        // One, or several comma-separated: one pass prints each in turn.
        std::stringstream list{std::string(args.value(a))};
        std::string v;
        opt.outputs.clear();
        while (std::getline(list, v, ',')) {
          if (v == "lines")
            opt.outputs.insert(OutputKind::lines);
          else if (v == "surveys")
            opt.outputs.insert(OutputKind::surveys);
          else if (v == "summary")
            opt.outputs.insert(OutputKind::summary);
          else if (v == "frames")
            opt.outputs.insert(OutputKind::frames);
          else
            throw UsageError("--output must be lines, surveys, summary or frames (or several, comma-separated), got '" +
                             v + "'");
        }
        if (opt.outputs.empty()) throw UsageError("--output needs lines, surveys, summary or frames");
        if (opt.outputs.count(OutputKind::frames) && opt.outputs.size() > 1)
          throw UsageError("--output frames is a CSV of its own: give it alone");
      } else if (a == "--classes") {
        std::stringstream list{std::string(args.value(a))};
        std::string c;
        while (std::getline(list, c, ',')) {
          static const std::set<std::string> known{"survey", "sweep", "fit", "vector", "station", "status", "replay"};
          if (!known.count(c)) throw UsageError("--classes: unknown class '" + c + "'");
          opt.classes.insert(c);
        }
      } else if (a == "--survey-every")
        opt.survey_every = static_cast<std::uint64_t>(args.integer(a, 1, 1000000));
      else if (a == "--plc-registers")
        opt.plc_registers = true;
      else if (a == "--set") {
        const std::string v(args.value(a));
        const auto eq = v.find('='), dot = v.find('.');
        if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
          throw UsageError("--set needs TABLE.KEY=VALUE, got '" + v + "'");
        opt.sets.emplace_back(v.substr(0, eq), v.substr(eq + 1));
      } else if (!a.empty() && a[0] == '-')
        throw UsageError("unknown option '" + std::string(a) + "'");
      else
        opt.recordings.emplace_back(a);
    }
    if (opt.recordings.empty()) throw UsageError("give at least one recording");
  } catch (const UsageError& e) {
    err << "mwdctl replay: " << e.what() << "\n" << kUsage;
    return 2;
  }
  bool ok = true;
  const std::vector<std::string> files = expand(opt.recordings, err, ok);
  if (!ok) return 2;

  std::optional<std::int64_t> from_abs, to_abs;
  std::optional<double> from_rel, to_rel;
  for (auto [text, abs, rel] : {std::tuple{&opt.from, &from_abs, &from_rel}, std::tuple{&opt.to, &to_abs, &to_rel}}) {
    if (!*text) continue;
    if ((*text)->front() == '+') {
      try {
        *rel = std::stod((*text)->substr(1));
      } catch (...) {
        err << "mwdctl replay: '" << **text << "' is not +SECONDS\n";
        return 2;
      }
    } else if (!(*abs = parse_utc(**text))) {
      err << "mwdctl replay: '" << **text << "' is not a UTC time such as 2026-12-16T02:13:00Z\n";
      return 2;
    }
  }

  int status = 0;
  std::unique_ptr<RunReplay> run;
  if (opt.has(OutputKind::frames)) out << "seq,time,temp_c,gx,gy,gz,hx,hy,hz,counter,status\n";
  std::string run_id, last_file;
  std::uint32_t next_index = 0;
  std::vector<StationSurvey> surveys;
  std::vector<std::string> summaries;
  bool past_end = false;
  std::optional<std::int64_t> first_utc;
  std::vector<record::Record> records;
  try {
    for (const std::string& file : files) {
      if (past_end) break;
      record::RecordingReader reader;
      std::string error;
      if (!reader.open(file, error)) {
        err << "mwdctl replay: " << error << "\n";
        status = 1;
        continue;
      }
      record::RecordingHeader h;
      if (!record::header_from_json(reader.header_json(), h, error)) {
        err << "mwdctl replay: " << file << ": " << error << "\n";
        status = 1;
        continue;
      }
      const bool continues = run && h.run == run_id && h.file_index == next_index;
      if (!continues) {
        if (run) run->finish(surveys, summaries);
        if (run && h.run == run_id)
          err << "mwdctl replay: " << file << ": file " << h.file_index << " of run " << h.run << " follows file "
              << next_index - 1 << " (" << last_file << "): files are missing between them\n";
        try {
          run = std::make_unique<RunReplay>(opt, h, file, out, err);
        } catch (const daemon::ConfigError& e) {
          err << "mwdctl replay: " << e.what() << "\n";
          return 2;
        }
        run_id = h.run;
      }
      next_index = h.file_index + 1;
      last_file = file;
      while (!past_end) {
        records.clear();
        const auto step = reader.next(records);
        if (step == record::RecordingReader::Step::end) break;
        if (step == record::RecordingReader::Step::damaged) {
          err << "mwdctl replay: " << reader.problem() << "; skipping to the next intact block\n";
          status = 1;
          continue;
        }
        for (const record::Record& r : records) {
          if (!first_utc && r.kind == record::RecordKind::frame) {
            first_utc = r.frame.utc_ns;
            if (from_rel) from_abs = *first_utc + static_cast<std::int64_t>(*from_rel * 1e9);
            if (to_rel) to_abs = *first_utc + static_cast<std::int64_t>(*to_rel * 1e9);
          }
          run->set_window(from_abs, to_abs);
          if (!run->feed(r)) {
            past_end = true;
            break;
          }
        }
      }
      if (!reader.problem().empty() && !past_end) {
        if (reader.problem_offset() != 0 || reader.blocks() == 0) {
          err << "mwdctl replay: " << reader.problem() << "\n";
          status = 1;
        }
      }
    }
    if (run) run->finish(surveys, summaries);
  } catch (const std::exception& e) {
    err << "mwdctl replay: " << e.what() << "\n";
    return 2;
  }
  // With several outputs, each after the one before, under a heading line.
  const bool several = opt.outputs.size() > 1;
  if (opt.has(OutputKind::summary)) {
    if (several) out << "# summary\n";
    for (const std::string& s : summaries) out << s;
  }
  if (opt.has(OutputKind::surveys)) {
    if (several) out << "# surveys\n";
    survey_log::write_surveys_csv(out, surveys, survey_log::WellpathSettings{});
  }
  return status;
}

namespace {
std::vector<std::string> expand(const std::vector<std::string>& args, std::ostream& err, bool& ok) {
  std::vector<std::string> files;
  for (const std::string& a : args) {
    std::error_code ec;
    if (std::filesystem::is_directory(a, ec)) {
      std::vector<std::string> inside;
      for (const auto& e : std::filesystem::directory_iterator(a, ec))
        if (e.path().extension() == record::kFileSuffix) inside.push_back(e.path().string());
      std::sort(inside.begin(), inside.end());
      if (inside.empty()) {
        err << "mwdctl replay: " << a << ": no " << record::kFileSuffix << " files in this directory\n";
        ok = false;
      }
      files.insert(files.end(), inside.begin(), inside.end());
    } else {
      files.push_back(a);
    }
  }
  return files;
}
}  // namespace

}  // namespace mwd::tools
