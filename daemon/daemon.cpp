#include "daemon/daemon.hpp"

#include <signal.h>
#include <sys/epoll.h>
#include <sys/signalfd.h>
#include <sys/stat.h>
#include <systemd/sd-daemon.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "daemon/base/config_reader.hpp"
#include "daemon/base/event_loop.hpp"
#include "daemon/base/log.hpp"
#include "daemon/fit_state.hpp"
#include "daemon/plc/plc_server.hpp"
#include "daemon/recorder.hpp"
#include "daemon/state_directory.hpp"
#include "daemon/station_survey_output.hpp"
#include "daemon/survey_store.hpp"
#include "drivers/can/can_link.hpp"
#include "drivers/clock.hpp"
#include "drivers/modbus/rtu_link.hpp"
#include "survey_log/survey_record.hpp"
#include "text/json_writer.hpp"

namespace mwd::daemon {

namespace {

constexpr std::size_t kMaxSurveysReplyBytes = 32 * 1024;

std::string format_error_line(std::string_view message) {
  char buf[512];
  return std::string(buf, format_error(message, "", buf, sizeof buf));
}

std::string reply_line(const char* cls, const char* key, double value, const char* note) {
  char buf[256];
  text::JsonWriter w(buf, sizeof buf);
  w.begin().field("class", cls).field(key, value, 3);
  if (note) w.field("note", note);
  w.end();
  const std::size_t n = w.finish_line();
  return std::string(buf, n);
}

// The reply to an average command: its time and id (the AVERAGE line follows).
std::string averaging_line(double seconds, std::uint64_t id) {
  char buf[256];
  text::JsonWriter w(buf, sizeof buf);
  w.begin().field("class", "AVERAGING").field("id", id).field("seconds", seconds, 3);
  w.field("note", "the raw counts of the next frames; an AVERAGE line with this id follows when the time is in");
  w.end();
  return std::string(buf, w.finish_line());
}

class Daemon {
 public:
  Daemon(std::string config_path, DaemonConfig config)
      : config_path_(std::move(config_path)),
        config_(std::move(config)),
        store_(config_.state_directory, config_.state),
        surveys_(config_.state_directory, config_.state.retry_interval_s),
        pipeline_(config_.pipeline, make_link(config_)),
        display_(
            loop_, config_.display, [this](const DisplayCommand& c) { return on_command(c); },
            [this] { return greeting(); }),
        wits_(loop_, config_.wits, [this] { return pipeline_.snapshot(); }),
        plc_(loop_, config_.plc,
             {[this] { return pipeline_.snapshot(); }, [this] { return pipeline_.link_up(); },
              [] { return monotonic_ns(); }}) {}

  int run() {
    log::set_min_level(config_.log_level);
    start_ns_ = clock_ns(CLOCK_MONOTONIC);
    // A state directory that cannot be created, written or kept does not stop
    // the service: the fit stays in memory, surveys are refused loudly.
    std::string dir_error;
    if (!ensure_directory(config_.state_directory, dir_error)) log::error(dir_error);
    if (!config_.field.summary.empty()) log::notice(config_.field.summary);
    if (!config_.field.warning.empty()) log::warning("reference field: " + config_.field.warning);
    surveys_.open(clock_ns(CLOCK_MONOTONIC));  // throws only when another mwdd holds the log
    // A replay starts from the recording's own start, never from what an
    // earlier replay left in its state directory.
    StateStore::Loaded loaded;
    if (config_.link != LinkKind::replay) {
      loaded = store_.load(clock_ns(CLOCK_REALTIME));
    } else if (!config_.replay_start_fit_state.empty()) {
      FitStateLoad recorded = parse_fit_state(config_.replay_start_fit_state);
      if (recorded.state)
        loaded.state = std::move(recorded.state);
      else
        loaded.warning = "the recording's start fit is unusable (" + recorded.error + "); starting without it";
    }
    if (!loaded.warning.empty()) log::warning(loaded.warning);
    if (loaded.state) {
      if (const std::string why = calibration_mismatch(*loaded.state, config_.pipeline.calibration); !why.empty()) {
        log::warning("saved fit " + std::to_string(loaded.state->fit.id) +
                     (loaded.state->vector ? " and vector model " + std::to_string(loaded.state->vector->id) : "") +
                     " dropped: " + why + " (the next sweep fits again)");
        loaded.state.reset();
      }
    }
    if (loaded.state) {
      const InstallResult r = pipeline_.restore(*loaded.state);
      last_fit_text_ = serialize_fit_state(*loaded.state);  // a replay restores it the same way
      if (r == InstallResult::installed)
        log::notice("restored fit " + std::to_string(loaded.state->fit.id) + " from " + store_.fit_path() +
                    (loaded.state->vector ? " with vector model " + std::to_string(loaded.state->vector->id) : ""));
      else
        log::warning("saved fit " + std::to_string(loaded.state->fit.id) + " not restored: " + to_string(r));
    }

    // Signals are handled by the loop, so every thread must have them blocked.
    sigset_t mask;
    sigemptyset(&mask);
    sigaddset(&mask, SIGTERM);
    sigaddset(&mask, SIGINT);
    sigaddset(&mask, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &mask, nullptr);
    ::signal(SIGPIPE, SIG_IGN);
    ::signal(SIGXFSZ, SIG_IGN);  // past RLIMIT_FSIZE a write fails with EFBIG instead of killing mwdd
    sigfd_ = ::signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
    if (sigfd_ < 0) throw std::runtime_error(std::string("signalfd: ") + std::strerror(errno));
    loop_.add(sigfd_, EPOLLIN, [this](std::uint32_t) { on_signal(); });

    display_.on_demand([this](std::size_t clients, double max_rate_hz) {
      pipeline_.set_output_plan(Pipeline::output_plan_for(clients, max_rate_hz));
    });
    pipeline_.set_output_plan(Pipeline::output_plan_for(0, 0.0));
    display_.open();
    wits_.open();
    plc_.open();
    loop_.add(pipeline_.output_eventfd(), EPOLLIN, [this](std::uint32_t) { drain_output(); });
    loop_.add_timer(config_.status_interval_s, [this] { publish_status(); });
    loop_.add_timer(1.0, [this] { persist_if_due(); });
    loop_.add_timer(0.25, [this] { drain_output(); });  // output not signalled per frame
    std::uint64_t watchdog_us = 0;
    if (sd_watchdog_enabled(0, &watchdog_us) > 0 && watchdog_us > 0)
      loop_.add_timer(static_cast<double>(watchdog_us) / 2e6, [this] { watchdog(); });

    if (config_.record.enabled) start_recorder();
    pipeline_.start();
    log::notice(std::string("mwdd ") + kRelease + " started: " + config_.source + ", display " + config_.display.path +
                ", PLC " + plc_.description() + ", state " + config_.state_directory);
    sd_notify(0, "READY=1\nSTATUS=running");
    loop_.run();

    sd_notify(0, "STOPPING=1");
    pipeline_.stop();
    if (recorder_) recorder_->stop();
    drain_output();
    std::string error;
    if (auto fit = pipeline_.take_new_fit()) store_.offer(*fit, clock_ns(CLOCK_MONOTONIC), error);
    if (!store_.flush(clock_ns(CLOCK_MONOTONIC), error))
      log::error("could not save the fit at shutdown: " + error + "; it is lost, the saved one stays");
    display_.close();
    wits_.close();
    plc_.close();
    ::close(sigfd_);
    log::notice("mwdd stopped");
    return 0;
  }

 private:
  std::string greeting() {
    char buf[kStatusLineCapacity];
    std::string out(buf, format_version(buf, sizeof buf, kRelease));
    StatusReport s = status();
    out.append(buf, format_status(s, buf, sizeof buf));
    return out;
  }

  StatusReport status() {
    StatusReport s;
    pipeline_.fill_status(s);
    s.utc_ns = clock_ns(CLOCK_REALTIME);
    s.uptime_s = static_cast<double>(clock_ns(CLOCK_MONOTONIC) - start_ns_) * 1e-9;
    s.clients = display_.clients();
    s.clients_dropped = display_.clients_dropped();
    s.bad_commands = display_.bad_commands();
    s.state_writable = !store_.failing() && !surveys_.failing();
    s.fit_save_errors = store_.write_errors();
    s.surveys_refused = surveys_.refused();
    if (recorder_) s.record = recorder_->status();
    s.replay = config_.link == LinkKind::replay;
    return s;
  }

  std::string on_command(const DisplayCommand& c) {
    switch (c.kind) {
      case DisplayCommand::Kind::status: {
        char buf[kStatusLineCapacity];
        const StatusReport s = status();
        return std::string(buf, format_status(s, buf, sizeof buf));
      }
      case DisplayCommand::Kind::watch:
        return reply_line("WATCH", "rate_hz", c.rate_hz, c.rate_hz > 0 ? nullptr : "every frame");
      case DisplayCommand::Kind::calibrate:
        pipeline_.calibrate(c.reference_azimuth_deg);
        log::notice("reference azimuth " + std::to_string(c.reference_azimuth_deg) +
                    " deg given by a display client for the next sweep");
        return reply_line("CALIBRATE", "reference_azimuth_deg", c.reference_azimuth_deg,
                          "applies to the next complete sweep at this station");
      case DisplayCommand::Kind::survey:
        if (!config_.pipeline.processor.station_surveys)
          return format_error_line("station surveys are off ([station_survey] enabled = false)");
        // A survey of a moving tool averages the motion (G and B read low, the
        // azimuth is wrong): refused unless the engineer insists.
        if (!c.force && pipeline_.snapshot().still_s < config_.pipeline.processor.still.command_window_s)
          return format_error_line(
              "survey refused: the tool is moving (rotating, or G not steady) - stop rotation and wait a few "
              "seconds, or send \"force\":true to survey anyway (QC will flag it)");
        if (!pipeline_.request_survey(c.md_m, c.force))
          return format_error_line("survey refused: 64 survey requests are already waiting for frames");
        return reply_line("SURVEY_REQUEST", "md_m", c.md_m, "the survey follows as a STATION line once logged");
      case DisplayCommand::Kind::average:
        if (!pipeline_.request_average(c.seconds, c.request_id))
          return format_error_line("average refused: 4 averages are already waiting for frames");
        return averaging_line(c.seconds, c.request_id);
      case DisplayCommand::Kind::state: return state_line();
      case DisplayCommand::Kind::surveys: return survey_records(c.since, static_cast<std::size_t>(c.limit));
    }
    return {};
  }

  // Protocol 1.2 "state": the latest FIT and VECTOR lines since start (null
  // before the first) and a STATUS, in one line, so that a display that
  // connects now shows the correction in force at once; and the survey log's
  // id (empty: unknown).
  std::string state_line() {
    // A FIT or VECTOR line as it was sent, without its newline; null before the first.
    const auto line_field = [](text::JsonWriter& w, std::string_view key, std::string_view line) {
      if (line.empty())
        w.null_field(key);
      else
        w.raw_field(key, line.substr(0, line.size() - 1));
    };
    char buf[kStatusLineCapacity];
    const StatusReport s = status();
    const std::size_t n = format_status(s, buf, sizeof buf);
    std::string out;
    text::JsonWriter w(out);
    w.begin().field("class", "STATE");
    line_field(w, "fit", last_fit_line_);
    line_field(w, "vector", last_vector_line_);
    line_field(w, "status", std::string_view(buf, n));
    w.object("settings");
    display_settings(w);
    w.end();
    w.field("log_id", surveys_.log_id()).end();
    w.finish_line();
    return out;
  }

  // The settings a display needs to draw what mwdd's lines mean (the
  // toolface switch, the QC limits and the reference field they are checked
  // against, when a value counts as old), so that it needs no mwdd.toml.
  void display_settings(text::JsonWriter& w) const {
    const ProcessorConfig& p = config_.pipeline.processor;
    w.field("toolface_switch_inc_deg", p.survey.gravity_toolface_min_inclination_deg, 4)
        .field("azimuth_min_inc_deg", p.survey.azimuth_min_inclination_deg, 4)
        .field("data_valid_ms", static_cast<std::int64_t>(config_.plc.map.data_valid_ms));
    w.object("qc")
        .field("g_reference", p.qc.gravity_reference_g, 6)
        .field("g_limit", p.qc.gravity_tolerance_g, 6)
        .field("b_limit_nt", p.qc.field_tolerance_nt, 2)
        .field("dip_limit_deg", p.qc.dip_tolerance_deg, 4)
        .end();
    w.field("declination_deg", p.north.declination_deg, 4)
        .field("grid_convergence_deg", p.north.grid_convergence_deg, 4);
    if (p.reference_field) {
      w.object("reference")
          .field("total_nt", p.reference_field->total, 2)
          .field("dip_deg", p.reference_field->dip_deg, 4)
          .end();
    } else {
      w.null_field("reference");
    }
  }

  // Protocol 1.2 "surveys": the survey log's records after an id, each
  // exactly as the log holds it, then a SURVEYS line that says where to go on
  // and which log they are of (a survey is (log_id, id)).
  std::string survey_records(std::uint64_t since, std::size_t limit) {
    bool more = false;
    const auto records = surveys_.records_after(since, limit, more);
    std::string out;
    std::uint64_t last = since;
    std::size_t count = 0;
    for (const StationSurvey* r : records) {
      // A reply stays within kMaxSurveysReplyBytes, so that it fits a client's buffer: the rest is "more".
      if (out.size() >= kMaxSurveysReplyBytes) {
        more = true;
        break;
      }
      const std::string record = survey_log::survey_to_json_line(*r);
      text::JsonWriter w(out);
      const std::string_view without_newline = std::string_view(record).substr(0, record.size() - 1);
      w.begin().field("class", "SURVEY_RECORD").raw_field("survey", without_newline).end().finish_line();
      last = r->id;
      ++count;
    }
    text::JsonWriter w(out);
    w.begin()
        .field("class", "SURVEYS")
        .field("since", since)
        .field("count", static_cast<std::uint64_t>(count))
        .field("last_id", last)
        .field("more", more)
        .field("next_id", surveys_.next_id())
        .field("log_id", surveys_.log_id())
        .end();
    w.finish_line();
    return out;
  }

  void drain_output() {
    std::uint64_t v;
    ssize_t unused = ::read(pipeline_.output_eventfd(), &v, sizeof v);
    (void)unused;
    bool fit_seen = false;
    std::size_t n = 0;
    while (const OutputLine* line = pipeline_.output().begin_read()) {
      display_.broadcast(*line);
      fit_seen = fit_seen || line->cls == LineClass::fit;
      // The latest of each, for "state" (rare lines: the copy is off the per-frame path).
      if (line->cls == LineClass::fit) last_fit_line_.assign(line->text, line->len);
      if (line->cls == LineClass::vector) last_vector_line_.assign(line->text, line->len);
      pipeline_.output().commit_read();
      if (++n % 256 == 0) display_.flush();  // keep client buffers short on a burst
    }
    display_.flush();
    log_station_surveys();
    if (fit_seen) {
      if (auto fit = pipeline_.take_new_fit()) {
        if (recorder_) {
          last_fit_text_ = serialize_fit_state(*fit);
          recorder_->set_start_state(last_fit_text_, surveys_.next_id(), false);
        }
        std::string error;
        note_fit_saved(store_.offer(*fit, clock_ns(CLOCK_MONOTONIC), error), error);
      }
    }
  }

  // Each station survey is appended to the log (fsync) before it is
  // announced: a STATION line with "logged":true means it is on disk.
  void log_station_surveys() {
    while (const StationSurvey* queued = pipeline_.station_surveys().begin_read()) {
      StationSurvey s = *queued;
      pipeline_.station_surveys().commit_read();
      std::string error;
      const bool logged = surveys_.append(s, clock_ns(CLOCK_MONOTONIC), error);
      if (logged)
        log::notice(station_survey_summary(s));
      else
        log::limited(log::Level::error, "survey-refused", "NOT LOGGED: " + station_survey_summary(s) + ": " + error);
      if (recorder_) recorder_->set_start_state(last_fit_text_, surveys_.next_id(), false);
      try {
        std::string station = format_station_line(s, logged, error);
        if (config_.link == LinkKind::replay) station.insert(station.size() - 2, ",\"replay\":true");
        display_.broadcast(station);
        display_.flush();
        const Snapshot snap = station_survey_snapshot(s);
        wits_.send_survey(snap, std::isfinite(s.md_m) ? std::optional<double>(s.md_m) : std::nullopt);
      } catch (const std::bad_alloc&) {
        log::limited(log::Level::error, "survey-out", "out of memory announcing a survey");
      }
    }
  }

  // Recording: under the state directory unless [record] directory says
  // otherwise. The run's first file starts from the state restored above.
  void start_recorder() {
    const std::string dir =
        config_.record.directory.empty() ? config_.state_directory + "/recordings" : config_.record.directory;
    RecordingRun run{kRelease, config_path_, config_.resolved_toml, pipeline_.link_description(),
                     config_.calibration_file_text};
    recorder_ = std::make_unique<Recorder>(config_.record, dir, std::move(run));
    recorder_->set_start_state(last_fit_text_, surveys_.next_id(), true);
    pipeline_.set_recorder(recorder_.get());
    recorder_->start();
  }

  void publish_status() {
    char buf[kStatusLineCapacity];
    const StatusReport s = status();
    const std::size_t n = format_status(s, buf, sizeof buf);
    display_.broadcast(std::string_view(buf, n));
    display_.flush();
    char st[224];
    std::snprintf(st, sizeof st, "STATUS=link %s, %llu frames, fit %s%s", drivers::to_string(s.link_state),
                  static_cast<unsigned long long>(s.frames_processed),
                  !s.has_fit ? "none" : (s.fit_stale ? "stale" : "active"),
                  s.state_writable ? "" : ", state directory NOT WRITABLE (see the journal)");
    sd_notify(0, st);
  }

  void persist_if_due() {
    const std::int64_t now = clock_ns(CLOCK_MONOTONIC);
    surveys_.check(now);
    if (!store_.due(now)) return;
    std::string error;
    note_fit_saved(store_.flush(now, error), error);
  }

  // Said once when saving the fit starts failing, and once when it works again.
  void note_fit_saved(bool ok, const std::string& error) {
    if (!ok && !fit_save_failing_)
      log::limited(log::Level::error, "state-write",
                   "cannot save the fit: " + error +
                       "; mwdd goes on surveying and serving with the fit in memory and saves it when the state "
                       "directory can be written again");
    else if (ok && fit_save_failing_ && !store_.failing())
      log::limited(log::Level::notice, "state-write", "the fit is saved again in " + store_.fit_path());
    fit_save_failing_ = store_.failing();
  }

  // Vouches for the daemon's own loops only: a tool link that is down is
  // reported in STATUS, never a reason to have the service killed.
  void watchdog() {
    const std::uint64_t a = pipeline_.acquisition_heartbeat(), p = pipeline_.processing_heartbeat();
    if (a != last_acq_beat_ && p != last_proc_beat_)
      sd_notify(0, "WATCHDOG=1");
    else
      log::limited(log::Level::error, "watchdog", "a pipeline thread has stopped making progress");
    last_acq_beat_ = a;
    last_proc_beat_ = p;
  }

  void on_signal() {
    signalfd_siginfo si;
    while (::read(sigfd_, &si, sizeof si) == sizeof si) {
      if (si.ssi_signo == SIGHUP)
        reload();
      else {
        log::notice(std::string("received ") + strsignal(static_cast<int>(si.ssi_signo)) + ", stopping");
        loop_.stop();
      }
    }
  }

  // SIGHUP: re-reads the file and applies [log] level, the one setting that
  // changes without restarting the pipeline. Everything else (the state-write
  // policy included) takes effect at the next restart; a bad file changes
  // nothing.
  void reload() {
    sd_notify(0, "RELOADING=1");
    try {
      const DaemonConfig next = load_config_file(config_path_);
      log::set_min_level(next.log_level);
      config_.log_level = next.log_level;
      log::notice("reloaded " + config_path_ +
                  ": log level applied; link, processing, display and state settings take effect at restart");
    } catch (const std::exception& e) {
      log::error(std::string("reload refused, keeping the running configuration: ") + e.what());
    }
    sd_notify(0, "READY=1");
  }

  std::string config_path_;
  DaemonConfig config_;
  EventLoop loop_;
  StateStore store_;
  SurveyStore surveys_;
  std::unique_ptr<Recorder> recorder_;            // before the pipeline: its threads push into it until they stop
  std::string last_fit_text_;                     // the fit in force, for the header of the next recording file
  std::string last_fit_line_, last_vector_line_;  // the latest FIT and VECTOR lines, for "state"
  Pipeline pipeline_;
  DisplayServer display_;
  WitsOutput wits_;
  plc::PlcServer plc_;
  bool fit_save_failing_ = false;
  int sigfd_ = -1;
  std::int64_t start_ns_ = 0;
  std::uint64_t last_acq_beat_ = 0, last_proc_beat_ = 0;
};

}  // namespace

std::unique_ptr<drivers::ToolLink> make_link(const DaemonConfig& c) {
  switch (c.link) {
    case LinkKind::can: return drivers::can::make_can_link(c.can);
    case LinkKind::rtu: return drivers::rtu::make_rtu_link(c.rtu);
    case LinkKind::sim: return std::make_unique<drivers::SimulatedLink>(c.sim);
    case LinkKind::replay: return std::make_unique<drivers::ReplayLink>(c.replay);
  }
  throw std::logic_error("unknown link kind");
}

int run_daemon(const std::string& config_path, const DaemonConfig& config) {
  Daemon d(config_path, config);
  return d.run();
}

}  // namespace mwd::daemon
