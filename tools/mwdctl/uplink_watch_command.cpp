#include "tools/mwdctl/uplink_watch_command.hpp"

#include <mosquitto.h>
#include <mqtt_protocol.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <ostream>

#include "text/errno_text.hpp"
#include "text/utc_time.hpp"
#include "tools/cli/cli_args.hpp"

namespace mwd::tools {

namespace uplink_watch {

using nlohmann::json;
using ojson = nlohmann::ordered_json;

namespace {

constexpr std::string_view kRoot = "mwd/v1/";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const json* member(const json& j, const char* key) {
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

std::optional<double> number_of(const json& j, const char* key) {
  const json* m = member(j, key);
  if (m && m->is_number()) return m->get<double>();
  return std::nullopt;
}

std::optional<std::uint64_t> id_of(const json& j, const char* key) {
  const json* m = member(j, key);
  if (m && m->is_number_unsigned()) return m->get<std::uint64_t>();
  return std::nullopt;
}

std::optional<bool> bool_of(const json& j, const char* key) {
  const json* m = member(j, key);
  if (m && m->is_boolean()) return m->get<bool>();
  return std::nullopt;
}

std::string string_of(const json& j, const char* key) {
  const json* m = member(j, key);
  return m && m->is_string() ? m->get<std::string>() : std::string();
}

// The payload's own time ("time", or "utc" of a survey record), else when it came.
double time_of(const json& j, const char* key, double received) {
  const json* m = member(j, key);
  if (m && m->is_string())
    if (const auto t = parse_utc(m->get_ref<const std::string&>())) return *t;
  return received;
}

std::string fixed(double v, int decimals) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string left(std::string s, std::size_t w) {
  if (s.size() > w) s = s.substr(0, w - 1) + "~";
  s.resize(w, ' ');
  return s;
}

std::string right(std::string s, std::size_t w) {
  if (s.size() >= w) return s;
  return std::string(w - s.size(), ' ') + s;
}

ojson age_json(double at, double now) {
  if (std::isnan(at)) return nullptr;
  return std::round(std::max(0.0, now - at) * 10.0) / 10.0;
}

template <class T>
ojson opt_json(const std::optional<T>& v) {
  return v ? ojson(*v) : ojson(nullptr);
}

std::string live_qc_text(const QcInfo& q) {
  if (!q.live_known) return "n/a";
  std::string failed;
  if (q.gravity) failed += 'G';
  if (q.field) failed += 'B';
  if (q.dip) failed += 'D';
  if (!failed.empty()) return "FAIL " + failed;
  if (!q.live_pass) return "-";
  return *q.live_pass ? "ok" : "FAIL";
}

std::string fit_text(const RigRow& r) {
  const auto id = r.fit_in_force();
  std::string t = id ? "#" + std::to_string(*id) : std::string();
  if (r.fit && !r.fit->accepted) return t.empty() ? "REFUSED" : "REFUSED " + t;
  if (r.fit) return t + " ok";
  if (id) return t;
  return r.live_seen ? "none" : "-";
}

}  // namespace

std::optional<std::uint64_t> RigRow::fit_in_force() const {
  if (fit && fit->fit_id) return fit->fit_id;  // a refused FIT carries the id of the fit before it
  if (live_seen) return live_fit_id;
  return std::nullopt;
}

std::optional<double> parse_utc(std::string_view s) {
  const std::optional<std::int64_t> ns = text::parse_utc_time(s);
  if (!ns) return std::nullopt;
  // Whole seconds and the fraction apart: whole seconds stay exact (the
  // division is meant to be an integer one).
  const std::int64_t whole_s = *ns / 1'000'000'000;
  return static_cast<double>(whole_s) + static_cast<double>(*ns % 1'000'000'000) / 1e9;
}

std::string age_text(double age_s) {
  if (std::isnan(age_s)) return "-";
  const double a = std::max(0.0, age_s);
  if (a < 60) return std::to_string(static_cast<long long>(a)) + "s";
  if (a < 3600) return std::to_string(static_cast<long long>(a / 60)) + "m";
  if (a < 48 * 3600) return std::to_string(static_cast<long long>(a / 3600)) + "h";
  return std::to_string(static_cast<long long>(a / 86400)) + "d";
}

bool is_name(std::string_view s) {
  if (s.empty() || s.size() > 64) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
           c == '-';
  });
}

FoldResult Table::fold(std::string_view topic, std::string_view payload, bool retained, double received) {
  ++messages_;
  std::string why;
  FoldResult r = FoldResult::malformed;
  try {
    r = fold_unchecked(topic, payload, retained, received, why);
  } catch (const std::exception& e) {  // a safety net: the checks below should leave nothing to throw
    why = std::string("unexpected content: ") + e.what();
    r = FoldResult::malformed;
  }
  if (r == FoldResult::malformed) {
    ++malformed_;
    last_malformed_ = std::string(topic.substr(0, 200)) + ": " + why;
  } else if (r == FoldResult::ignored) {
    ++ignored_;
  }
  return r;
}

FoldResult Table::fold_unchecked(std::string_view topic, std::string_view payload, bool retained, double received,
                                 std::string& why) {
  if (topic.substr(0, kRoot.size()) != kRoot) return FoldResult::ignored;  // not ours (a wider subscription)
  const std::string_view rest = topic.substr(kRoot.size());
  const std::size_t s1 = rest.find('/');
  const std::size_t s2 = s1 == std::string_view::npos ? s1 : rest.find('/', s1 + 1);
  if (s2 == std::string_view::npos) {
    why = "not a topic mwd/v1/<rig>/<well>/...";
    return FoldResult::malformed;
  }
  const std::string_view rig = rest.substr(0, s1), well = rest.substr(s1 + 1, s2 - s1 - 1);
  const std::string_view what = rest.substr(s2 + 1);
  if (!is_name(rig) || !is_name(well)) {
    why = "the rig or well name is not 1 to 64 of A-Z a-z 0-9 . _ -";
    return FoldResult::malformed;
  }
  static constexpr std::string_view kKnown[] = {"survey", "survey/latest", "fit",         "vector",
                                                "qc",     "link",          "live/latest", "online"};
  if (std::find(std::begin(kKnown), std::end(kKnown), what) == std::end(kKnown)) return FoldResult::ignored;
  // An empty retained message clears the topic on the broker: nothing to show.
  if (payload.empty()) return FoldResult::ignored;

  const auto key = std::make_pair(std::string(rig), std::string(well));
  auto it = rows_.find(key);
  const bool created = it == rows_.end();
  if (created) {
    it = rows_.emplace(key, RigRow{}).first;
    it->second.rig = key.first;
    it->second.well = key.second;
  }
  RigRow& row = it->second;
  ++row.messages;
  const auto bad = [&](std::string text) {
    why = std::move(text);
    ++row.malformed;
    return FoldResult::malformed;
  };

  if (what == "online") {
    if (payload != "true" && payload != "false") return bad("online is neither true nor false");
    row.online = payload == "true";
    row.online_at = retained ? kNaN : received;
    return FoldResult::folded;
  }
  const json j = json::parse(payload, nullptr, false);
  if (j.is_discarded()) return bad("not JSON");
  if (!j.is_object()) return bad("not a JSON object");
  if (string_of(j, "rig") != rig || string_of(j, "well") != well) return bad("rig and well differ from the topic's");

  if (what == "survey" || what == "survey/latest") {
    const std::string log_id = string_of(j, "log_id");
    const json* s = member(j, "survey");
    if (log_id.empty() || !s || !s->is_object()) return bad("a survey without log_id or survey");
    const auto id = id_of(*s, "id");
    if (!id || *id == 0) return bad("a survey without a valid id");
    SurveyInfo si;
    si.log_id = log_id;
    si.id = *id;
    si.md_m = number_of(*s, "md_m");
    si.inclination_deg = number_of(*s, "inclination_deg");
    si.azimuth_true_deg = number_of(*s, "azimuth_true_deg");
    if (const json* q = member(*s, "qc"); q && q->is_object()) si.qc_pass = bool_of(*q, "pass");
    si.utc = string_of(*s, "utc");
    si.at = time_of(*s, "utc", received);
    // The latest survey: of one log the highest id (survey/latest and the
    // stream may overlap); of another log the one taken last.
    if (!row.survey || (row.survey->log_id == si.log_id ? si.id >= row.survey->id : si.at >= row.survey->at))
      row.survey = std::move(si);
    return FoldResult::folded;
  }
  const std::string cls = string_of(j, "class");
  if (what == "fit") {
    if (cls != "FIT") return bad("class is not FIT");
    const auto accepted = bool_of(j, "accepted");
    if (!accepted) return bad("a FIT without accepted");
    FitInfo f;
    f.accepted = *accepted;
    f.fit_id = id_of(j, "fit_id");
    if (f.accepted && !f.fit_id) return bad("an accepted FIT without fit_id");
    f.reason = string_of(j, "reason");
    f.at = time_of(j, "time", received);
    // A refused refit leaves the previous fit in force: keep its id.
    if (!f.accepted && row.fit && row.fit->accepted) f.fit_id = row.fit->fit_id;
    row.fit = std::move(f);
    return FoldResult::folded;
  }
  if (what == "vector") {
    if (cls != "VECTOR") return bad("class is not VECTOR");
    VectorInfo v;
    v.event = string_of(j, "event");
    v.accepted = bool_of(j, "accepted").value_or(false);
    if (const json* f = member(j, "in_force"); f && f->is_object()) v.in_force_id = id_of(*f, "id");
    v.at = time_of(j, "time", received);
    row.vector = std::move(v);
    return FoldResult::folded;
  }
  if (what == "qc") {
    if (cls != "QC") return bad("class is not QC");
    const json* live = member(j, "live");
    const json* station = member(j, "station");
    if (!live || !(live->is_null() || live->is_object()) || !station || !(station->is_null() || station->is_object()))
      return bad("a QC without live and station");
    QcInfo q;
    if (live->is_object()) {
      q.live_known = true;
      q.live_pass = bool_of(*live, "pass");
      q.gravity = bool_of(*live, "gravity").value_or(false);
      q.field = bool_of(*live, "field").value_or(false);
      q.dip = bool_of(*live, "dip").value_or(false);
    }
    if (station->is_object()) {
      q.station_id = id_of(*station, "id");
      q.station_pass = bool_of(*station, "pass");
    }
    q.at = time_of(j, "time", received);
    row.qc = std::move(q);
    return FoldResult::folded;
  }
  if (what == "link") {
    if (cls != "LINK") return bad("class is not LINK");
    LinkInfo l;
    l.mwdd = string_of(j, "mwdd");
    if (l.mwdd.empty()) return bad("a LINK without mwdd");
    l.tool = string_of(j, "tool");
    l.log_id = string_of(j, "log_id");
    l.acked_id = id_of(j, "acked_id");
    l.backlog = id_of(j, "backlog");
    l.at = time_of(j, "time", received);
    row.link = std::move(l);
    return FoldResult::folded;
  }
  // live/latest: mwdd's SURVEY line.
  if (cls != "SURVEY") return bad("class is not SURVEY");
  row.live_seen = true;
  row.live_fit_id = id_of(j, "fit_id");
  row.live_at = time_of(j, "time", received);
  return FoldResult::folded;
}

// Columns (widths): RIG/WELL 20, UPLINK 7, LINK 12, BKLOG 5, SURVEY 6, MD 7,
// INC 6, AZI 6, QC 4, AGE 4, LIVE QC 8, AGE 4, FIT 11, AGE 4: 117 with spaces.
std::vector<std::string> table_lines(const Table& t, double now) {
  std::vector<std::string> l;
  l.push_back(left("RIG/WELL", 20) + " " + left("UPLINK", 7) + " " + left("LINK", 12) + " " + right("BKLOG", 5) + " " +
              right("SURVEY", 6) + " " + right("MD m", 7) + " " + right("INC", 6) + " " + right("AZI T", 6) + " " +
              left("QC", 4) + " " + right("AGE", 4) + " " + left("LIVE QC", 8) + " " + right("AGE", 4) + " " +
              left("FIT", 11) + " " + right("AGE", 4));
  for (const auto& [key, row] : t.rows()) l.push_back(row_line(row, now));
  return l;
}

std::string row_line(const RigRow& r, double now) {
  std::string uplink = !r.online ? "?" : *r.online ? "online" : "OFFLINE";
  std::string link = "-", backlog = "-";
  if (r.link) {
    if (r.link->mwdd != "connected")
      link = "NO MWDD";
    else
      link = r.link->tool.empty() ? "no status" : r.link->tool;
    if (r.link->backlog) backlog = std::to_string(*r.link->backlog);
    // An uplink that is offline publishes nothing more: its link is only the last known.
    if (r.online && !*r.online) link = "(" + link + ")";
  }
  std::string id = "-", md = "-", inc = "-", azi = "-", qc = "-", sage = "-";
  if (r.survey) {
    const SurveyInfo& s = *r.survey;
    id = "#" + std::to_string(s.id);
    if (s.md_m) md = fixed(*s.md_m, 1);
    if (s.inclination_deg) inc = fixed(*s.inclination_deg, 2);
    if (s.azimuth_true_deg) azi = fixed(*s.azimuth_true_deg, 2);
    if (s.qc_pass) qc = *s.qc_pass ? "pass" : "FAIL";
    sage = age_text(now - s.at);
  }
  const std::string live = r.qc ? live_qc_text(*r.qc) : "-";
  const std::string qage = r.qc ? age_text(now - r.qc->at) : "-";
  const std::string fage = r.fit ? age_text(now - r.fit->at) : r.live_seen ? age_text(now - r.live_at) : "-";
  return left(r.rig + "/" + r.well, 20) + " " + left(uplink, 7) + " " + left(link, 12) + " " + right(backlog, 5) + " " +
         right(id, 6) + " " + right(md, 7) + " " + right(inc, 6) + " " + right(azi, 6) + " " + left(qc, 4) + " " +
         right(sage, 4) + " " + left(live, 8) + " " + right(qage, 4) + " " + left(fit_text(r), 11) + " " +
         right(fage, 4);
}

ojson row_json(const RigRow& r, double now) {
  ojson o = {{"rig", r.rig},
             {"well", r.well},
             {"online", opt_json(r.online)},
             {"online_age_s", r.online ? age_json(r.online_at, now) : ojson(nullptr)}};
  if (r.link)
    o["link"] = {{"mwdd", r.link->mwdd},
                 {"tool", r.link->tool.empty() ? ojson(nullptr) : ojson(r.link->tool)},
                 {"log_id", r.link->log_id},
                 {"acked_id", opt_json(r.link->acked_id)},
                 {"backlog", opt_json(r.link->backlog)},
                 {"age_s", age_json(r.link->at, now)}};
  else
    o["link"] = nullptr;
  if (r.survey)
    o["survey"] = {{"log_id", r.survey->log_id},
                   {"id", r.survey->id},
                   {"utc", r.survey->utc},
                   {"md_m", opt_json(r.survey->md_m)},
                   {"inclination_deg", opt_json(r.survey->inclination_deg)},
                   {"azimuth_true_deg", opt_json(r.survey->azimuth_true_deg)},
                   {"qc_pass", opt_json(r.survey->qc_pass)},
                   {"age_s", age_json(r.survey->at, now)}};
  else
    o["survey"] = nullptr;
  if (r.qc) {
    ojson live = nullptr;
    if (r.qc->live_known)
      live = {
          {"pass", opt_json(r.qc->live_pass)}, {"gravity", r.qc->gravity}, {"field", r.qc->field}, {"dip", r.qc->dip}};
    ojson station = nullptr;
    if (r.qc->station_id) station = {{"id", *r.qc->station_id}, {"pass", opt_json(r.qc->station_pass)}};
    o["qc"] = {{"live", live}, {"station", station}, {"age_s", age_json(r.qc->at, now)}};
  } else {
    o["qc"] = nullptr;
  }
  ojson fit = {
      {"in_force", opt_json(r.fit_in_force())}, {"accepted", nullptr}, {"reason", nullptr}, {"age_s", nullptr}};
  if (r.fit) {
    fit["accepted"] = r.fit->accepted;
    if (!r.fit->accepted) fit["reason"] = r.fit->reason;
    fit["age_s"] = age_json(r.fit->at, now);
  }
  o["fit"] = fit;
  if (r.vector)
    o["vector"] = {{"event", r.vector->event},
                   {"accepted", r.vector->accepted},
                   {"in_force", opt_json(r.vector->in_force_id)},
                   {"age_s", age_json(r.vector->at, now)}};
  else
    o["vector"] = nullptr;
  o["messages"] = r.messages;
  o["malformed"] = r.malformed;
  return o;
}

BrokerAddress parse_broker(std::string_view text, bool tls) {
  BrokerAddress b;
  b.port = tls ? 8883 : 1883;
  std::string_view host = text, port;
  if (!text.empty() && text.front() == '[') {
    const std::size_t close = text.find(']');
    if (close == std::string_view::npos) throw UsageError("--broker: '" + std::string(text) + "' lacks its ']'");
    host = text.substr(1, close - 1);
    const std::string_view after = text.substr(close + 1);
    if (!after.empty()) {
      if (after.front() != ':') throw UsageError("--broker: '" + std::string(text) + "' is not [ADDRESS]:PORT");
      port = after.substr(1);
      if (port.empty()) throw UsageError("--broker: '" + std::string(text) + "' has no port after ':'");
    }
  } else if (const std::size_t colon = text.rfind(':');
             colon != std::string_view::npos && text.find(':') == colon) {  // one ':' (more: a bare IPv6 address)
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (port.empty()) throw UsageError("--broker: '" + std::string(text) + "' has no port after ':'");
  }
  if (host.empty()) throw UsageError("--broker needs a host name or address");
  if (!port.empty()) {
    int p = 0;
    const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), p);
    if (ec != std::errc{} || end != port.data() + port.size() || p < 1 || p > 65535)
      throw UsageError("--broker: port '" + std::string(port) + "' is not 1 to 65535");
    b.port = p;
  }
  b.host = std::string(host);
  return b;
}

}  // namespace uplink_watch

// ---- the MQTT client and the command ----------------------------------------

namespace {

using namespace uplink_watch;
std::atomic<bool> g_interrupted{false};
constexpr const char* kTopicFilter = "mwd/v1/#";

double monotonic_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double utc_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// t in seconds since the epoch, shown to the second.
std::string utc_text(double t) {
  return text::utc_time_text(static_cast<std::int64_t>(t) * 1'000'000'000, text::UtcForm::spaced_seconds);
}

std::string seconds_text(double s) {
  char b[32];
  std::snprintf(b, sizeof b, s < 10 ? "%.1f s" : "%.0f s", s);
  return b;
}

struct Options {
  BrokerAddress broker;
  std::string ca_file, cert, key, username, password;
  bool tls = false;
  double once_s = 0.0;
  bool json_out = false;
};

struct LibMosquitto {
  LibMosquitto() { mosquitto_lib_init(); }
  ~LibMosquitto() { mosquitto_lib_cleanup(); }
  LibMosquitto(const LibMosquitto&) = delete;
  LibMosquitto& operator=(const LibMosquitto&) = delete;
};

// One subscriber connection: a clean session subscribed to mwd/v1/# at QoS 1,
// driven by poll() from the caller's loop (connect_async; no library thread).
class Subscription {
 public:
  enum class State { waiting, connecting, connected };
  using Handler = std::function<void(std::string_view topic, std::string_view payload, bool retained)>;

  Subscription(const Options& o, Handler h) : o_(o), handler_(std::move(h)) {}
  ~Subscription() { teardown(); }
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;

  State state() const { return state_; }
  bool subscribed() const { return subscribed_; }
  const std::string& last_error() const { return last_error_; }
  int attempts() const { return attempts_; }
  double next_attempt() const { return next_attempt_; }
  double connected_at() const { return connected_utc_; }
  std::string address() const {
    const bool v6 = o_.broker.host.find(':') != std::string::npos;
    return (v6 ? "[" + o_.broker.host + "]" : o_.broker.host) + ":" + std::to_string(o_.broker.port) +
           (o_.tls ? " (TLS)" : "");
  }
  // Counts failures since the last CONNACK: --once gives up on the first.
  int failures() const { return failures_; }

  // Waits up to `wait` seconds for the socket, then does what is due.
  void step(double wait) {
    const double now = monotonic_s();
    if (!mosq_) {
      if (now >= next_attempt_)
        attempt(now);
      else {
        ::usleep(static_cast<useconds_t>(std::min(wait, next_attempt_ - now) * 1e6));
        return;
      }
      if (!mosq_) return;
    }
    pollfd p{mosquitto_socket(mosq_), static_cast<short>(POLLIN | (mosquitto_want_write(mosq_) ? POLLOUT : 0)), 0};
    int rc = 0;
    if (p.fd >= 0)
      rc = ::poll(&p, 1, static_cast<int>(wait * 1000));
    else
      ::usleep(static_cast<useconds_t>(wait * 1e6));
    service(rc > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR)), rc > 0 && (p.revents & POLLOUT));
  }

  void disconnect() {
    if (mosq_ && state_ == State::connected) {
      mosquitto_disconnect_v5(mosq_, 0, nullptr);
      for (int i = 0; i < 10 && mosq_ && mosquitto_want_write(mosq_); ++i) mosquitto_loop_write(mosq_, 1);
    }
    teardown();
  }

 private:
  static void on_connect(mosquitto* m, void* self, int rc, int, const mosquitto_property*) {
    auto* s = static_cast<Subscription*>(self);
    if (rc != 0) {
      // A broker of MQTT 3.1.1 only: try that once before calling it a refusal.
      if ((rc == MQTT_RC_UNSUPPORTED_PROTOCOL_VERSION || rc == 1) && s->protocol_ == MQTT_PROTOCOL_V5) {
        s->protocol_ = MQTT_PROTOCOL_V311;
        s->lose("the broker does not speak MQTT 5; trying MQTT 3.1.1", true);
        return;
      }
      std::string why = "the broker refused the connection: ";
      why += s->protocol_ == MQTT_PROTOCOL_V5 ? mosquitto_reason_string(rc) : mosquitto_connack_string(rc);
      if (rc == MQTT_RC_BAD_USERNAME_OR_PASSWORD || (s->protocol_ != MQTT_PROTOCOL_V5 && rc == 4))
        why += " (check --username and --password-file)";
      else if (rc == MQTT_RC_NOT_AUTHORIZED || (s->protocol_ != MQTT_PROTOCOL_V5 && rc == 5))
        why += " (a wrong user name or password, or this user may not connect: check --username and --password-file)";
      s->lose(why);
      return;
    }
    s->state_ = State::connected;
    s->failures_ = 0;
    s->delay_s_ = kDelayMin;
    s->connected_utc_ = utc_now_s();
    s->last_error_.clear();
    const int src = mosquitto_subscribe_v5(m, nullptr, kTopicFilter, 1, 0, nullptr);
    if (src != MOSQ_ERR_SUCCESS) s->lose(std::string("cannot subscribe: ") + mosquitto_strerror(src));
  }

  static void on_subscribe(mosquitto*, void* self, int, int count, const int* granted, const mosquitto_property*) {
    auto* s = static_cast<Subscription*>(self);
    if (count < 1 || granted[0] >= 0x80) {
      s->lose(std::string("the broker refused the subscription to ") + kTopicFilter + " (" +
              (count < 1 ? std::string("no reason given") : std::string(mosquitto_reason_string(granted[0]))) +
              "; is this user allowed to read it?)");
      return;
    }
    s->subscribed_ = true;
  }

  static void on_message(mosquitto*, void* self, const mosquitto_message* m, const mosquitto_property*) {
    auto* s = static_cast<Subscription*>(self);
    if (!m || !m->topic) return;
    const std::string_view payload =
        m->payload && m->payloadlen > 0
            ? std::string_view(static_cast<const char*>(m->payload), static_cast<std::size_t>(m->payloadlen))
            : std::string_view();
    s->handler_(m->topic, payload, m->retain);
  }

  static void on_disconnect(mosquitto*, void* self, int rc, const mosquitto_property*) {
    auto* s = static_cast<Subscription*>(self);
    if (s->lost_) return;
    if (rc == 0)
      s->lose("disconnected");
    else if (rc == MOSQ_ERR_KEEPALIVE)
      s->lose("the broker stopped answering (keep-alive timed out)");
    else if (rc > 0 && rc < 128)
      s->lose(std::string("connection lost: ") + mosquitto_strerror(rc));
    else
      s->lose(std::string("the broker closed the session: ") + mosquitto_reason_string(rc));
  }

  static void on_log(mosquitto*, void* self, int level, const char* text) {
    if ((level & (MOSQ_LOG_ERR | MOSQ_LOG_WARNING)) && text) static_cast<Subscription*>(self)->library_error_ = text;
  }

  void lose(std::string why, bool at_once = false) {
    if (lost_) return;
    lost_ = true;
    lost_why_ = std::move(why);
    retry_at_once_ = at_once;
  }

  void attempt(double now) {
    teardown();
    ++attempts_;
    lost_ = false;
    retry_at_once_ = false;
    lost_why_.clear();
    library_error_.clear();
    subscribed_ = false;
    attempt_started_ = now;
    const std::string id = "mwdctl-watch-" + std::to_string(::getpid()) + "-" + std::to_string(attempts_);
    mosq_ = mosquitto_new(id.c_str(), true, this);  // clean session: retained values come again on each connect
    if (!mosq_) return fail(std::string("cannot create an MQTT client: ") + text::errno_text(errno), now);
    mosquitto_int_option(mosq_, MOSQ_OPT_PROTOCOL_VERSION, protocol_);
    mosquitto_connect_v5_callback_set(mosq_, &Subscription::on_connect);
    mosquitto_subscribe_v5_callback_set(mosq_, &Subscription::on_subscribe);
    mosquitto_message_v5_callback_set(mosq_, &Subscription::on_message);
    mosquitto_disconnect_v5_callback_set(mosq_, &Subscription::on_disconnect);
    mosquitto_log_callback_set(mosq_, &Subscription::on_log);
    int rc = MOSQ_ERR_SUCCESS;
    if (!o_.username.empty()) {
      rc = mosquitto_username_pw_set(mosq_, o_.username.c_str(), o_.password.empty() ? nullptr : o_.password.c_str());
      if (rc != MOSQ_ERR_SUCCESS) return fail(std::string("cannot set the user name: ") + mosquitto_strerror(rc), now);
    }
    if (o_.tls) {
      rc = mosquitto_tls_set(mosq_, o_.ca_file.c_str(), nullptr, o_.cert.empty() ? nullptr : o_.cert.c_str(),
                             o_.key.empty() ? nullptr : o_.key.c_str(), nullptr);
      if (rc == MOSQ_ERR_SUCCESS) rc = mosquitto_tls_opts_set(mosq_, 1 /* SSL_VERIFY_PEER */, "tlsv1.2", nullptr);
      if (rc == MOSQ_ERR_SUCCESS) rc = mosquitto_tls_insecure_set(mosq_, false);  // the host name is checked
      if (rc != MOSQ_ERR_SUCCESS)
        return fail(std::string("cannot set up TLS: ") + mosquitto_strerror(rc) +
                        (library_error_.empty() ? "" : " (" + library_error_ + ")"),
                    now);
    }
    state_ = State::connecting;
    rc = mosquitto_connect_async(mosq_, o_.broker.host.c_str(), o_.broker.port, kKeepaliveS);
    if (rc != MOSQ_ERR_SUCCESS) {
      std::string why = rc == MOSQ_ERR_ERRNO ? std::string(text::errno_text(errno)) : mosquitto_strerror(rc);
      if (rc == MOSQ_ERR_EAI) why = "cannot resolve " + o_.broker.host;
      if (rc == MOSQ_ERR_TLS && !library_error_.empty()) why = "TLS failed: " + library_error_;
      return fail(why, now);
    }
  }

  void service(bool readable, bool writable) {
    const double now = monotonic_s();
    if (!mosq_) return;
    int rc = MOSQ_ERR_SUCCESS;
    if (readable) rc = mosquitto_loop_read(mosq_, 1);
    if (rc == MOSQ_ERR_SUCCESS && !lost_ && (writable || mosquitto_want_write(mosq_)))
      rc = mosquitto_loop_write(mosq_, 1);
    if (rc == MOSQ_ERR_SUCCESS && !lost_) rc = mosquitto_loop_misc(mosq_);
    const bool handshake = state_ == State::connecting;
    if (!lost_ && rc != MOSQ_ERR_SUCCESS) {
      if (rc == MOSQ_ERR_TLS || rc == MOSQ_ERR_TLS_HANDSHAKE)
        lose("TLS failed: " + (library_error_.empty() ? std::string(mosquitto_strerror(rc)) : library_error_));
      else if (rc == MOSQ_ERR_ERRNO)
        lose(text::errno_text(errno));
      else if (rc == MOSQ_ERR_CONN_LOST)
        lose(handshake ? "the broker closed the connection" : "connection lost");
      else
        lose(mosquitto_strerror(rc));
    }
    if (!lost_ && handshake && mosquitto_socket(mosq_) < 0)
      lose(library_error_.empty() ? "the broker closed the connection" : library_error_);
    if (!lost_ && handshake && now - attempt_started_ > kHandshakeS)
      lose("no answer (CONNACK) from the broker within " + seconds_text(now - attempt_started_));
    if (lost_) fail(lost_why_, now);
  }

  void fail(const std::string& why, double now) {
    teardown();
    last_error_ = why;
    ++failures_;
    if (retry_at_once_) {
      next_attempt_ = now;
      --failures_;
      return;
    }
    next_attempt_ = now + delay_s_;
    delay_s_ = std::min(kDelayMax, delay_s_ * 2.0);
  }

  void teardown() {
    if (mosq_) {
      mosquitto_destroy(mosq_);
      mosq_ = nullptr;
    }
    state_ = State::waiting;
    subscribed_ = false;
  }

  static constexpr double kDelayMin = 0.5, kDelayMax = 5.0, kHandshakeS = 10.0;
  static constexpr int kKeepaliveS = 10;

  const Options& o_;
  Handler handler_;
  mosquitto* mosq_ = nullptr;
  int protocol_ = MQTT_PROTOCOL_V5;
  State state_ = State::waiting;
  bool subscribed_ = false, lost_ = false, retry_at_once_ = false;
  std::string lost_why_, last_error_, library_error_;
  int attempts_ = 0, failures_ = 0;
  double attempt_started_ = 0.0, next_attempt_ = 0.0, delay_s_ = kDelayMin, connected_utc_ = 0.0;
};

std::string broker_state_text(const Subscription& s) {
  switch (s.state()) {
    case Subscription::State::connected:
      return s.subscribed() ? "connected since " + utc_text(s.connected_at()) : "connected, subscribing";
    case Subscription::State::connecting:
      return "connecting (attempt " + std::to_string(s.attempts()) + ")" +
             (s.last_error().empty() ? "" : "; last error: " + s.last_error());
    case Subscription::State::waiting: break;
  }
  if (s.attempts() == 0) return "not connected yet";
  return "DISCONNECTED: " + s.last_error() + "; next attempt in " +
         seconds_text(std::max(0.0, s.next_attempt() - monotonic_s()));
}

std::string summary_text(const Table& t) {
  std::string s = std::to_string(t.rows().size()) + " rig/well(s), " + std::to_string(t.messages()) + " message(s), " +
                  std::to_string(t.malformed()) + " malformed";
  if (t.malformed() > 0) s += " (latest: " + t.last_malformed() + ")";
  return s;
}

void print_table(const Table& t, double now, std::ostream& out) {
  for (const auto& line : table_lines(t, now)) out << line << '\n';
  if (t.rows().empty()) out << "(no rig has published under mwd/v1/ yet)\n";
  const auto& rows = t.rows();
  if (std::any_of(rows.begin(), rows.end(), [](const auto& kv) { return kv.second.online == false; }))
    out << "LINK in parentheses: the last known state of an uplink that is OFFLINE\n";
}

std::string read_password(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read the password file " + path + ": " + text::errno_text(errno));
  std::string line;
  std::getline(f, line);
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
  if (line.empty()) throw std::runtime_error("the password file " + path + " is empty");
  return line;
}

constexpr const char* kUsage =
    "usage: mwdctl uplink-watch --broker HOST[:PORT] [--tls-ca FILE [--cert FILE --key FILE]]\n"
    "                           [--username U [--password-file FILE]] [--once SECONDS [--json]]\n"
    "  every rig and well that mwd-uplink publishes under mwd/v1/ on the broker, one row each:\n"
    "  uplink online, mwdd and tool link, backlog, latest survey, live QC, fit in force, and ages.\n"
    "  Redraws once a second until Ctrl-C, reconnecting by itself; --once: collect for SECONDS,\n"
    "  print the table and exit (1: the broker cannot be reached or refuses); --json: one JSON\n"
    "  object per rig and well instead. Port 1883 by default, 8883 with --tls-ca.\n";

}  // namespace

int uplink_watch_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  Options o;
  std::string broker_text, password_file;
  try {
    ArgCursor a(argc, argv);
    while (!a.done()) {
      const std::string_view opt = a.next();
      if (opt == "--broker")
        broker_text = a.value(opt);
      else if (opt == "--tls-ca")
        o.ca_file = a.value(opt);
      else if (opt == "--cert")
        o.cert = a.value(opt);
      else if (opt == "--key")
        o.key = a.value(opt);
      else if (opt == "--username")
        o.username = a.value(opt);
      else if (opt == "--password-file")
        password_file = a.value(opt);
      else if (opt == "--once") {
        o.once_s = a.number(opt);
        if (o.once_s <= 0 || o.once_s > 3600) throw UsageError("--once must be more than 0 and at most 3600 seconds");
      } else if (opt == "--json")
        o.json_out = true;
      else if (opt == "-h" || opt == "--help") {
        out << kUsage;
        return 0;
      } else
        throw UsageError("unknown option '" + std::string(opt) + "'");
    }
    if (broker_text.empty()) throw UsageError("--broker HOST[:PORT] is required");
    o.tls = !o.ca_file.empty();
    if ((!o.cert.empty()) != (!o.key.empty())) throw UsageError("--cert and --key go together");
    if (!o.cert.empty() && !o.tls) throw UsageError("--cert and --key need --tls-ca");
    if (!password_file.empty() && o.username.empty()) throw UsageError("--password-file needs --username");
    if (o.json_out && o.once_s <= 0) throw UsageError("--json goes with --once");
    o.broker = parse_broker(broker_text, o.tls);
  } catch (const UsageError& e) {
    err << "mwdctl uplink-watch: " << e.what() << '\n' << kUsage;
    return 2;
  }
  try {
    if (!password_file.empty()) o.password = read_password(password_file);
  } catch (const std::exception& e) {
    err << "mwdctl uplink-watch: " << e.what() << '\n';
    return 1;
  }

  LibMosquitto lib;
  Table table;
  Subscription sub(o, [&table](std::string_view topic, std::string_view payload, bool retained) {
    table.fold(topic, payload, retained, utc_now_s());
  });
  g_interrupted = false;
  std::signal(SIGINT, [](int) { g_interrupted = true; });
  std::signal(SIGTERM, [](int) { g_interrupted = true; });

  if (o.once_s > 0) {
    // Connect, subscribe, collect for --once seconds, print. The first failure is final.
    double collect_until = 0.0;
    const double give_up = monotonic_s() + 15.0 + o.once_s;
    while (!g_interrupted) {
      sub.step(0.05);
      if (sub.failures() > 0) {
        const bool had = collect_until > 0;
        err << "mwdctl uplink-watch: " << (had ? "lost the MQTT broker " : "cannot connect to the MQTT broker ")
            << sub.address() << ": " << sub.last_error() << '\n';
        return 1;
      }
      const double now = monotonic_s();
      if (collect_until == 0.0 && sub.subscribed()) collect_until = now + o.once_s;
      if (collect_until > 0 && now >= collect_until) break;
      if (collect_until == 0.0 && now > give_up) {
        err << "mwdctl uplink-watch: the MQTT broker " << sub.address() << " did not confirm the subscription to "
            << kTopicFilter << '\n';
        return 1;
      }
    }
    sub.disconnect();
    const double now = utc_now_s();
    if (o.json_out) {
      for (const auto& [key, row] : table.rows()) out << row_json(row, now).dump() << '\n';
      err << "mwdctl uplink-watch: " << summary_text(table) << '\n';
    } else {
      print_table(table, now, out);
      out << summary_text(table) << '\n';
    }
    out.flush();
    return g_interrupted ? 130 : 0;
  }

  // Live: redraw once a second until Ctrl-C.
  const bool tty = ::isatty(STDOUT_FILENO) != 0;
  double next_draw = 0.0;
  const auto draw = [&] {
    const double now = utc_now_s();
    if (tty)
      out << "\033[H\033[2J";
    else
      out << "---\n";
    out << "mwdctl uplink-watch  " << utc_text(now) << "  broker " << sub.address() << ": " << broker_state_text(sub)
        << '\n'
        << summary_text(table) << '\n'
        << '\n';
    print_table(table, now, out);
    if (tty) out << "\n(Ctrl-C to quit)\n";
    out.flush();
  };
  while (!g_interrupted) {
    const double now = monotonic_s();
    if (now >= next_draw) {
      draw();
      next_draw = now + 1.0;
    }
    sub.step(std::clamp(next_draw - monotonic_s(), 0.0, 0.1));
  }
  sub.disconnect();
  if (tty) out << '\n';
  return 0;
}

}  // namespace mwd::tools
