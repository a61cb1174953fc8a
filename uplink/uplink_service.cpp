#include "uplink/uplink_service.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <systemd/sd-daemon.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>

#include "daemon/base/log.hpp"
#include "drivers/clock.hpp"
#include "survey_log/log_id.hpp"
#include "text/json_writer.hpp"
#include "text/utc_time.hpp"

namespace mwd::uplink {

namespace log = daemon::log;
using nlohmann::json;

namespace {

constexpr std::size_t kQueueLowWater = 1000;  // fetch more surveys while fewer are queued
constexpr int kFetchLimit = 500;              // the protocol's largest "limit"
constexpr double kCursorSaveIntervalS = 1.0;  // the flash matters: at most once a second
constexpr double kRefetchIntervalS = 30.0;    // ask for surveys now and then even with no STATION line
constexpr double kLinkIntervalS = 10.0;       // the backlog in `link`, at most this often
constexpr double kLatestIntervalS = 1.0;      // survey/latest while a backlog drains

std::string utc_now() { return text::utc_time_text(realtime_ns(), text::UtcForm::iso_milli); }

std::string_view member_text(std::string_view line, std::string_view key);

}  // namespace

UplinkService::UplinkService(const UplinkConfig& config)
    : config_(config),
      topics_(config.rig, config.well),
      payloads_(config.rig, config.well),
      cursor_file_(config.state_directory),
      mqtt_(config, topics_.online,
            {[this] { on_broker_connected(); }, [this](const std::string&) { on_broker_lost(); },
             [this](int mid, bool ok, int reason) { on_ack(mid, ok, reason); }}),
      display_(config.display_socket,
               {[this] { on_display_connected(); }, [this](const std::string&) { on_display_lost(); },
                [this](std::string_view line) { on_line(line); }}) {
  fit_.topic = topics_.fit;
  vector_.topic = topics_.vector;
  qc_.topic = topics_.qc;
  link_.topic = topics_.link;
  live_.topic = topics_.live;
  live_.qos = 0;
  survey_latest_.topic = topics_.survey_latest;

  if (::mkdir(config_.state_directory.c_str(), 0750) != 0 && errno != EEXIST)
    log::error("cannot create the state directory " + config_.state_directory + ": " + std::strerror(errno) +
               " (the cursor cannot be kept: after a restart, surveys are published again from the first)");
  std::string error;
  cursor_ = cursor_file_.load(error);
  if (!error.empty()) log::error(error);
  window_.reset(cursor_.acked_id);
  last_fetched_ = cursor_.acked_id;
  if (!cursor_.log_id.empty())
    log::info("cursor: survey log " + cursor_.log_id + ", acknowledged up to survey " +
              std::to_string(cursor_.acked_id));
}

// ---- display socket -------------------------------------------------------

void UplinkService::on_display_connected() {
  // Live values at the configured rate (mwdd decimates); with live values off,
  // one a second still carries the QC flags.
  const double rate = config_.live_rate_hz > 0 ? config_.live_rate_hz : 1.0;
  std::string watch;
  text::JsonWriter w(watch);
  w.begin().field("cmd", "watch").exact_field("rate_hz", rate).end().finish_line();
  display_.send(watch);
  display_.send("{\"cmd\":\"state\"}\n");
  last_state_request_ = monotonic_s();
  log_known_ = false;
  awaiting_reply_ = false;
  discard_reply_ = false;
  reply_.clear();
  update_link(true, monotonic_s());
}

void UplinkService::on_display_lost() {
  awaiting_reply_ = false;
  discard_reply_ = false;
  reply_poisoned_ = false;
  reply_.clear();
  log_known_ = false;
  tool_state_.clear();
  update_link(true, monotonic_s());
}

void UplinkService::on_line(std::string_view line) {
  // The survey records come by the thousand while a backlog drains: they are
  // recognised by their fixed start and kept as bytes, never re-serialised.
  if (const std::string_view record = survey_record_of(line); !record.empty()) {
    if (discard_reply_) return;
    const auto id_text = member_text(record, "id");
    std::uint64_t id = 0;
    for (const char c : id_text) {
      if (c < '0' || c > '9') {
        id = 0;
        break;
      }
      id = id * 10 + static_cast<std::uint64_t>(c - '0');
    }
    if (id == 0 || reply_poisoned_) {
      // Never skip a survey: the records after it wait until it reads.
      if (!reply_poisoned_)
        log::limited(
            log::Level::error, "bad-record",
            "a SURVEY_RECORD from mwdd without a valid id: the surveys from it on are asked for again in 30 s");
      reply_poisoned_ = true;
      return;
    }
    reply_.push_back({id, std::string(record)});
    return;
  }
  try {
    on_other_line(line);
  } catch (const nlohmann::json::exception& e) {
    // A member of an unexpected type: the line is counted out, never the service.
    log::limited(log::Level::warning, "bad-member",
                 std::string("a line from mwdd with a member of the wrong type: ") + e.what());
  }
}

void UplinkService::on_other_line(std::string_view line) {
  const json j = json::parse(line, nullptr, false);
  if (!j.is_object() || !j.contains("class") || !j["class"].is_string()) {
    log::limited(log::Level::warning, "bad-line", "a line from mwdd that is not a JSON object with a class: ignored");
    return;
  }
  const std::string cls = j["class"].get<std::string>();
  const double now = monotonic_s();
  if (cls == "SURVEY_RECORD") {  // not in mwdd's exact form: as unreadable as a bad id
    if (!discard_reply_ && !reply_poisoned_)
      log::limited(
          log::Level::error, "bad-record",
          "a SURVEY_RECORD from mwdd not in its exact form: the surveys from it on are asked for again in 30 s");
    reply_poisoned_ = true;
  } else if (cls == "SURVEY") {
    if (j.value("valid", false)) {
      // {"dip":..,"field":..,"gravity":..,"pass":..}: alphabetical, as subscribers have always had it.
      bool gravity = false, field = false, dip = false;
      if (j.contains("flags") && j["flags"].is_object()) {
        const json& f = j["flags"];
        gravity = f.value("qc_gravity", false);
        field = f.value("qc_field", false);
        dip = f.value("qc_dip", false);
      }
      std::string live;
      text::JsonWriter w(live);
      w.begin().field("dip", dip).field("field", field).field("gravity", gravity);
      if (j.contains("qc") && j["qc"].is_object() && j["qc"].contains("pass"))
        w.raw_field("pass", j["qc"]["pass"].dump());
      else
        w.null_field("pass");
      w.end().finish();
      if (live != qc_live_) {
        qc_live_ = live;
        publish_qc();
      }
    }
    if (config_.live_rate_hz > 0 && now - live_at_ >= 0.999 / config_.live_rate_hz) {
      live_at_ = now;
      set_retained(live_, payloads_.line(line));
    }
  } else if (cls == "STATION") {
    if (j.value("logged", false)) {
      want_fetch_ = true;
      if (j.contains("survey") && j["survey"].is_object()) {
        const json& s = j["survey"];
        std::string station;
        text::JsonWriter w(station);
        w.begin().field("id", s.value("id", 0));
        if (s.contains("qc") && s["qc"].is_object() && s["qc"].contains("pass"))
          w.raw_field("pass", s["qc"]["pass"].dump());
        else
          w.null_field("pass");
        w.end().finish();
        if (station != qc_station_) {
          qc_station_ = station;
          publish_qc();
        }
      }
    }
  } else if (cls == "FIT") {
    set_retained(fit_, payloads_.line(line));
  } else if (cls == "VECTOR") {
    set_retained(vector_, payloads_.line(line));
  } else if (cls == "STATUS") {
    std::string state;
    if (j.contains("link") && j["link"].is_object()) state = j["link"].value("state", "");
    if (state != tool_state_) {
      tool_state_ = state;
      update_link(true, now);
    }
  } else if (cls == "STATE") {
    const std::string log_id = j.value("log_id", "");
    std::string fit, vec;
    if (j.contains("fit") && j["fit"].is_object()) fit = j["fit"].dump();
    if (j.contains("vector") && j["vector"].is_object()) vec = j["vector"].dump();
    if (j.contains("status") && j["status"].is_object() && j["status"].contains("link") &&
        j["status"]["link"].is_object())
      tool_state_ = j["status"]["link"].value("state", "");
    on_state(log_id, fit, vec);
  } else if (cls == "SURVEYS") {
    std::uint64_t next_id = 0;
    if (j.contains("next_id") && j["next_id"].is_number_unsigned()) next_id = j["next_id"].get<std::uint64_t>();
    on_surveys_end(j.value("log_id", ""), j.value("more", false), next_id);
  } else if (cls == "ERROR") {
    log::limited(log::Level::error, "mwdd-error", "mwdd refused a command: " + j.value("message", std::string("?")));
    if (awaiting_reply_) {
      awaiting_reply_ = false;
      discard_reply_ = false;
      reply_poisoned_ = false;
      reply_.clear();
      want_fetch_ = true;
    }
  }
}

// STATE's fit and vector are FIT and VECTOR lines as mwdd sent them.
void UplinkService::on_state(const std::string& log_id, std::string_view fit, std::string_view vector) {
  if (!fit.empty()) set_retained(fit_, payloads_.line(fit));
  if (!vector.empty()) set_retained(vector_, payloads_.line(vector));
  if (log_id.empty()) {
    log::limited(log::Level::warning, "no-log-id",
                 "mwdd has no survey log it can write (log id unknown): waiting; no survey is published meanwhile");
    return;
  }
  if (!survey_log::is_log_id(log_id)) {
    log::limited(log::Level::error, "bad-log-id", "mwdd named a log id that is not one: '" + log_id + "'");
    return;
  }
  adopt_log(log_id);
  log_known_ = true;
  want_fetch_ = true;
  update_link(true, monotonic_s());
}

void UplinkService::adopt_log(const std::string& log_id) {
  if (log_id == cursor_.log_id) return;
  if (!cursor_.log_id.empty()) {
    log::warning("mwdd's survey log is a new one (log id " + log_id + "; the cursor was at survey " +
                 std::to_string(cursor_.acked_id) + " of log " + cursor_.log_id +
                 "): publishing the new log from its first survey");
  } else {
    log::notice("publishing survey log " + log_id + " from its first survey");
  }
  cursor_ = {log_id, 0};
  window_.reset(0);
  records_.clear();
  next_to_publish_ = 0;
  last_fetched_ = 0;
  latest_acked_payload_.clear();
  if (awaiting_reply_) discard_reply_ = true;  // that reply was asked for the old log's ids
  reply_.clear();
  save_cursor(monotonic_s(), true);
}

void UplinkService::on_surveys_end(const std::string& log_id, bool more, std::uint64_t next_id) {
  awaiting_reply_ = false;
  if (discard_reply_) {
    discard_reply_ = false;
    reply_poisoned_ = false;
    reply_.clear();
    want_fetch_ = true;
    return;
  }
  if (log_id.empty() || log_id != cursor_.log_id) {
    // The log changed between STATE and this reply: its records were asked
    // for with the old log's cursor. Ask for the new state.
    reply_.clear();
    log_known_ = false;
    display_.send("{\"cmd\":\"state\"}\n");
    last_state_request_ = monotonic_s();
    return;
  }
  const bool poisoned = reply_poisoned_;
  reply_poisoned_ = false;
  for (auto& r : reply_) {
    if (r.id <= last_fetched_) continue;  // never twice, never backwards
    last_fetched_ = r.id;
    records_.push_back(std::move(r));
  }
  reply_.clear();
  if (next_id > 0) next_id_ = next_id;
  want_fetch_ = more && !poisoned;  // after a bad record, the periodic fetch asks again
}

void UplinkService::request_surveys(double now) {
  if (!display_.connected()) return;
  if (!log_known_) {
    if (now - last_state_request_ >= 5.0) {
      display_.send("{\"cmd\":\"state\"}\n");
      last_state_request_ = now;
    }
    return;
  }
  if (awaiting_reply_) return;
  if (!want_fetch_ && now - last_fetch_ < kRefetchIntervalS) return;
  if (records_.size() >= kQueueLowWater) return;
  std::string cmd;
  text::JsonWriter w(cmd);
  w.begin().field("cmd", "surveys").field("since", last_fetched_).field("limit", kFetchLimit).end().finish_line();
  display_.send(cmd);
  awaiting_reply_ = true;
  want_fetch_ = false;
  last_fetch_ = now;
}

// ---- broker ---------------------------------------------------------------

void UplinkService::on_broker_connected() {
  online_acked_ = false;
  online_mid_ = mqtt_.publish(topics_.online, "true", 1, true);
  for (Retained* r : {&fit_, &vector_, &qc_, &link_, &live_, &survey_latest_})
    if (!r->payload.empty()) r->dirty = true;
  update_link(true, monotonic_s());
  ack_wait_since_ = monotonic_s();
}

void UplinkService::on_broker_lost() {
  // What was published and not acknowledged goes again, from the cursor.
  window_.reset(cursor_.acked_id);
  next_to_publish_ = 0;
  online_mid_ = -1;
}

void UplinkService::on_ack(int mid, bool accepted, int reason) {
  if (mid == online_mid_) {
    online_acked_ = accepted;
    online_mid_ = -1;  // message ids come round again after 65535
    return;
  }
  if (!accepted) {
    // MQTT 5: the broker did not take it (e.g. not authorised for the topic).
    // The cursor must not pass it: drop the connection and publish it again
    // after the usual delay.
    mqtt_.drop("the broker refused a message (reason " + std::to_string(reason) +
               "; e.g. the user may not publish under " + std::string(kTopicRoot) + "/" + config_.rig + "/" +
               config_.well + "/#)");
    return;
  }
  if (!window_.acknowledged(mid)) return;
  const double now = monotonic_s();
  ack_wait_since_ = now;
  const std::uint64_t after = window_.cursor();
  cursor_.acked_id = after;
  cursor_dirty_ = true;
  // Drop what is now below the cursor; keep the latest for survey/latest.
  while (!records_.empty() && records_.front().id <= after) {
    if (records_.front().id == after) latest_acked_payload_ = payloads_.survey(cursor_.log_id, records_.front().text);
    records_.pop_front();
    if (next_to_publish_ > 0) --next_to_publish_;
  }
}

// The QC topic holds the live QC and the latest station survey's together.
void UplinkService::publish_qc() {
  set_retained(qc_, payloads_.object([this](text::JsonWriter& w) {
    w.field("class", "QC").field("time", utc_now()).raw_field("live", qc_live_).raw_field("station", qc_station_);
  }));
}

void UplinkService::set_retained(Retained& slot, std::string payload) {
  slot.payload = std::move(payload);
  slot.dirty = true;
}

void UplinkService::update_link(bool force, double now) {
  const std::uint64_t last_logged = next_id_ > 0 ? next_id_ - 1 : 0;
  const std::uint64_t backlog = last_logged > cursor_.acked_id ? last_logged - cursor_.acked_id : 0;
  if (!force && (cursor_.acked_id == link_cursor_ || now - link_published_at_ < kLinkIntervalS)) return;
  link_published_at_ = now;
  link_cursor_ = cursor_.acked_id;
  set_retained(link_, payloads_.object([&](text::JsonWriter& w) {
    w.field("class", "LINK")
        .field("time", utc_now())
        .field("mwdd", display_.connected() ? "connected" : "disconnected");
    if (tool_state_.empty())
      w.null_field("tool");
    else
      w.field("tool", tool_state_);
    w.field("log_id", cursor_.log_id).field("acked_id", cursor_.acked_id).field("backlog", backlog);
  }));
}

void UplinkService::publish_pending(double now) {
  if (!mqtt_.connected()) return;
  // The latest state first (a handful of messages, and what a new
  // subscriber sees), then the surveys in id order within the window.
  for (Retained* r : {&fit_, &vector_, &qc_, &link_, &live_, &survey_latest_}) {
    if (!r->dirty || (r->qos == 1 && !mqtt_.can_publish_qos1())) continue;
    if (mqtt_.publish(r->topic, r->payload, r->qos, true) < 0) return;  // the connection is being dropped
    r->dirty = false;
  }
  while (next_to_publish_ < records_.size() && mqtt_.can_publish_qos1()) {
    const Record& r = records_[next_to_publish_];
    if (window_.in_flight() == 0) ack_wait_since_ = now;
    const int mid = mqtt_.publish(topics_.survey, payloads_.survey(cursor_.log_id, r.text), 1, false);
    if (mid < 0) return;  // the connection is being dropped
    window_.published(mid, r.id);
    ++next_to_publish_;
  }
  if (!latest_acked_payload_.empty() &&
      (next_to_publish_ >= records_.size() || now - survey_latest_at_ >= kLatestIntervalS)) {
    set_retained(survey_latest_, std::move(latest_acked_payload_));
    latest_acked_payload_.clear();
    survey_latest_at_ = now;
  }
  if (window_.in_flight() > 0 && now - ack_wait_since_ > config_.ack_timeout_s)
    mqtt_.drop("no PUBACK for survey " + std::to_string(window_.cursor() + 1) + " within " +
               std::to_string(static_cast<int>(config_.ack_timeout_s)) + " s ([broker] ack_timeout_s)");
}

void UplinkService::save_cursor(double now, bool force) {
  if (!force && (!cursor_dirty_ || now - cursor_saved_at_ < kCursorSaveIntervalS)) return;
  std::string error;
  cursor_saved_at_ = now;
  if (cursor_file_.save(cursor_, error)) {
    cursor_dirty_ = false;
    if (cursor_save_failing_) log::notice("the cursor is saved again (" + cursor_file_.path() + ")");
    cursor_save_failing_ = false;
    return;
  }
  cursor_dirty_ = true;
  if (!cursor_save_failing_)
    log::error("cannot save the cursor: " + error +
               " (retrying every second; a restart meanwhile publishes again from the last saved cursor)");
  cursor_save_failing_ = true;
}

void UplinkService::notify_status(double now) {
  if (now - status_at_ < 5.0) return;
  status_at_ = now;
  const std::string s = "STATUS=broker " + mqtt_.state_text() + ", mwdd " +
                        (display_.connected() ? "connected" : "disconnected") + ", acknowledged up to survey " +
                        std::to_string(cursor_.acked_id) + ", " + std::to_string(window_.in_flight()) + " in flight";
  sd_notify(0, s.c_str());
}

void UplinkService::shutdown(volatile std::sig_atomic_t&) {
  log::notice("stopping: saving the cursor and going offline");
  if (mqtt_.connected()) {
    // A planned stop: say offline ourselves (the broker sends the will only
    // when a client vanishes), then wait briefly for the PUBACKs.
    online_acked_ = false;
    online_mid_ = mqtt_.publish(topics_.online, "false", 1, true);
    const double until = monotonic_s() + 2.0;
    while (mqtt_.connected() && monotonic_s() < until && (!online_acked_ || window_.in_flight() > 0)) {
      pollfd p{mqtt_.fd(), static_cast<short>(POLLIN | (mqtt_.wants_write() ? POLLOUT : 0)), 0};
      ::poll(&p, 1, 50);
      mqtt_.service(p.revents & (POLLIN | POLLHUP | POLLERR), p.revents & POLLOUT, monotonic_s());
    }
  }
  save_cursor(monotonic_s(), true);
  mqtt_.disconnect();
}

int UplinkService::run(volatile std::sig_atomic_t& stop) {
  sigset_t blocked, empty;
  sigemptyset(&blocked);
  sigaddset(&blocked, SIGTERM);
  sigaddset(&blocked, SIGINT);
  sigemptyset(&empty);
  ::sigprocmask(SIG_BLOCK, &blocked, nullptr);  // delivered only inside ppoll: no lost wake-up

  log::notice("mwd-uplink " MWD_RELEASE ": publishing " + std::string(kTopicRoot) + "/" + config_.rig + "/" +
              config_.well + "/# to " + config_.host + ":" + std::to_string(config_.port) +
              (config_.tls ? " over TLS" : "") + ", from mwdd's " + config_.display_socket);
  while (!stop) {
    double now = monotonic_s();
    request_surveys(now);
    publish_pending(now);
    update_link(false, now);
    save_cursor(now, false);
    notify_status(now);

    pollfd fds[2];
    nfds_t n = 0;
    int display_index = -1, mqtt_index = -1;
    if (display_.fd() >= 0) {
      display_index = static_cast<int>(n);
      fds[n++] = {display_.fd(), static_cast<short>(POLLIN | (display_.wants_write() ? POLLOUT : 0)), 0};
    }
    if (mqtt_.fd() >= 0) {
      mqtt_index = static_cast<int>(n);
      fds[n++] = {mqtt_.fd(), static_cast<short>(POLLIN | (mqtt_.wants_write() ? POLLOUT : 0)), 0};
    }
    double wait = std::min({mqtt_.timeout(now), display_.timeout(now), 1.0});
    if (cursor_dirty_) wait = std::min(wait, std::max(0.0, cursor_saved_at_ + kCursorSaveIntervalS - now));
    const timespec ts = timespec_of_seconds(wait);
    const int rc = ::ppoll(fds, n, &ts, &empty);
    if (rc < 0 && errno != EINTR) {
      log::error(std::string("poll: ") + std::strerror(errno));
      save_cursor(monotonic_s(), true);
      return 1;
    }
    now = monotonic_s();
    const auto ready = [&](int i, short what) { return i >= 0 && rc > 0 && (fds[i].revents & what) != 0; };
    display_.service(ready(display_index, POLLIN | POLLHUP | POLLERR), ready(display_index, POLLOUT), now);
    mqtt_.service(ready(mqtt_index, POLLIN | POLLHUP | POLLERR), ready(mqtt_index, POLLOUT), now);
  }
  shutdown(stop);
  return 0;
}

namespace {

// The text of a top-level number member of a JSON object ("id" of a survey
// record, which mwdd writes third, after "format" and "version").
std::string_view member_text(std::string_view object, std::string_view key) {
  const std::string pattern = "\"" + std::string(key) + "\":";
  const std::size_t at = object.find(pattern);
  if (at == std::string_view::npos) return {};
  std::size_t start = at + pattern.size(), end = start;
  while (end < object.size() && object[end] >= '0' && object[end] <= '9') ++end;
  return object.substr(start, end - start);
}

}  // namespace

}  // namespace mwd::uplink
