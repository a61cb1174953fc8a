#include "web/display_hub.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "daemon/base/log.hpp"
#include "text/json_writer.hpp"
#include "web/page_command.hpp"
#include "web/utf8_text.hpp"

namespace mwd::web {

namespace log = mwd::daemon::log;
using nlohmann::json;

namespace {

// mwdd's lines begin {"class":"NAME" (daemon/display_protocol.cpp).
std::string_view line_class(std::string_view line) {
  constexpr std::string_view prefix = "{\"class\":\"";
  if (line.substr(0, prefix.size()) != prefix) return {};
  const std::size_t end = line.find('"', prefix.size());
  return end == std::string_view::npos ? std::string_view{} : line.substr(prefix.size(), end - prefix.size());
}

Message message_of(std::string text) { return std::make_shared<const std::string>(std::move(text)); }

// Text a page will see, with any byte that is not UTF-8 shown as '?' (a
// browser closes a WebSocket on one).
std::string valid_utf8(std::string s) {
  repair_utf8(s);
  return s;
}

Message error_message(const std::string& message) {
  std::string m;
  text::JsonWriter w(m);
  w.begin().field("class", "ERROR").field("message", valid_utf8(message)).end();
  w.finish();
  return message_of(std::move(m));
}

bool is_reply_class(std::string_view cls) {
  return cls == "WATCH" || cls == "STATE" || cls == "SURVEYS" || cls == "SURVEY_REQUEST" || cls == "CALIBRATE" ||
         cls == "ERROR";
}

}  // namespace

DisplayHub::DisplayHub(boost::asio::io_context& io, const WebConfig& config)
    : config_(config),
      upstream_(
          io, config.display_socket,
          UpstreamLink::Callbacks{[this] { on_connected(); }, [this](const std::string& why) { on_disconnected(why); },
                                  [this](std::string_view line) { on_line(line); }}),
      table_(config.wellpath, config.table_rows),
      stall_limit_(std::chrono::milliseconds(static_cast<long long>(config.write_stall_s * 1000))) {}

void DisplayHub::start() { upstream_.start(); }
void DisplayHub::stop() { upstream_.stop(); }

void DisplayHub::on_connected() {
  ++counters_.upstream_connects;
  log::notice("connected to mwdd at " + config_.display_socket);
  pending_.clear();
  surveys_synced_ = false;
  // mwdd throttles SURVEY for this connection to the browsers' rate, so
  // neither side handles frames no page will show.
  std::string watch;
  text::JsonWriter w(watch);
  w.begin().field("cmd", "watch").exact_field("rate_hz", config_.survey_rate_hz).end().finish_line();
  send_upstream(std::move(watch), {Pending::Kind::watch, {}, {}});
  send_upstream("{\"cmd\":\"state\"}\n", {Pending::Kind::state, {}, {}});
  request_surveys(table_.last_id());
  broadcast(web_message());
}

void DisplayHub::on_disconnected(const std::string& why) {
  log::warning("lost mwdd's display socket (" + why + "); reconnecting");
  // Nobody will answer what was asked on that connection.
  for (const Pending& p : pending_)
    if (p.kind == Pending::Kind::page)
      if (auto b = p.browser.lock()) send_result(b, p.id, false, {}, "mwdd disconnected before answering");
  pending_.clear();
  broadcast(web_message());
}

void DisplayHub::request_surveys(std::uint64_t since) {
  std::string cmd;
  text::JsonWriter w(cmd);
  w.begin().field("cmd", "surveys").field("since", since).field("limit", 500).end().finish_line();
  send_upstream(std::move(cmd), {Pending::Kind::surveys, {}, {}});
}

void DisplayHub::send_upstream(std::string line, Pending pending) {
  if (upstream_.send(std::move(line))) pending_.push_back(std::move(pending));
}

void DisplayHub::on_line(std::string_view raw) {
  ++counters_.upstream_lines;
  // A browser closes its WebSocket on text that is not UTF-8: repair what
  // mwdd passes through unchecked (a device name, an error text).
  std::string text(raw);
  if (repair_utf8(text) > 0)
    log::limited(log::Level::warning, "upstream-utf8", "a line from mwdd was not UTF-8; bad bytes shown as '?'");
  try {
    handle_line(text);
  } catch (const std::exception& e) {
    // One bad line never stops the service.
    log::limited(log::Level::warning, "upstream-line", std::string("a line from mwdd was not handled: ") + e.what());
  }
}

void DisplayHub::handle_line(std::string_view line) {
  const std::string_view cls = line_class(line);
  if (cls == "SURVEY_RECORD") {  // part of a "surveys" reply
    if (table_.add(survey_member(line)) == SurveyTable::Add::bad)
      log::limited(log::Level::warning, "bad-record", "a survey record from mwdd failed its check; skipped");
    return;
  }
  if (is_reply_class(cls) && !pending_.empty()) {
    Pending p = std::move(pending_.front());
    pending_.pop_front();
    on_reply(p, cls, line);
    return;
  }
  if (cls == "SURVEY") {
    last_survey_ = message_of(std::string(line));
    broadcast(last_survey_, true);
    return;
  }
  if (cls == "SWEEP")
    last_sweep_ = message_of(std::string(line));
  else if (cls == "FIT")
    fit_ = std::string(line);
  else if (cls == "VECTOR")
    vector_ = std::string(line);
  else if (cls == "STATUS")
    status_ = std::string(line);
  else if (cls == "VERSION")
    log::info("mwdd: " + std::string(line));
  broadcast(message_of(std::string(line)));
  if (cls == "STATION" && surveys_synced_ && line.find("\"logged\":true") != std::string_view::npos) {
    // A logged survey: the table grows by it. Before the surveys reply is in,
    // that reply brings it (adding it first would make the earlier ones look
    // like repeats).
    if (table_.add(survey_member(line)) == SurveyTable::Add::added) broadcast(message_of(table_.message()));
  }
}

void DisplayHub::on_reply(const Pending& p, std::string_view cls, std::string_view line) {
  switch (p.kind) {
    case Pending::Kind::watch:
      if (cls == "ERROR") log::warning("mwdd refused the watch command: " + std::string(line));
      return;
    case Pending::Kind::state:
      if (cls == "STATE")
        on_state_reply(line);
      else
        log::warning("mwdd refused the state command: " + std::string(line));
      return;
    case Pending::Kind::surveys: {
      if (cls != "SURVEYS") {
        log::warning("mwdd refused the surveys command: " + std::string(line));
        return;
      }
      const json j = json::parse(line, nullptr, false);
      auto member = [&](const char* key) -> const json* {
        if (j.is_discarded() || !j.is_object()) return nullptr;
        const auto it = j.find(key);
        return it == j.end() ? nullptr : &*it;
      };
      const json* more_j = member("more");
      const json* next_j = member("next_id");
      const json* last_j = member("last_id");
      const bool more = more_j && more_j->is_boolean() && more_j->get<bool>();
      const std::uint64_t next_id = next_j && next_j->is_number_unsigned() ? next_j->get<std::uint64_t>() : 0;
      const std::uint64_t last_id = last_j && last_j->is_number_unsigned() ? last_j->get<std::uint64_t>() : 0;
      const json* log_j = member("log_id");
      const std::string log_id = log_j && log_j->is_string() ? log_j->get<std::string>() : std::string();
      if (!log_id.empty() && log_id != table_log_id_) {
        // A survey is (log_id, id): another log's ids are not ours. Start again from its first.
        const bool had = !table_log_id_.empty() || table_.size() > 0;
        table_log_id_ = log_id;
        if (had) {
          log::notice("mwdd's survey log is another one (log id " + log_id + "); reloading the table");
          table_.clear();
          request_surveys(0);
          return;
        }
      }
      if (next_id != 0 && next_id <= table_.last_id()) {
        // mwdd numbers from below what we hold: a new survey log. Start again.
        log::notice("mwdd's survey log restarted (next id " + std::to_string(next_id) + "); reloading the table");
        table_.clear();
        request_surveys(0);
        return;
      }
      if (more) {
        // On from what mwdd sent, not from what the table kept: a page of
        // damaged records must not be asked for again and again.
        request_surveys(std::max(last_id, table_.last_id()));
        return;
      }
      surveys_synced_ = true;
      broadcast(message_of(table_.message()));
      return;
    }
    case Pending::Kind::page: {
      auto b = p.browser.lock();
      if (!b) return;
      const bool ok = cls != "ERROR";
      send_result(b, p.id, ok, line, ok ? std::string() : "mwdd refused it");
      return;
    }
  }
}

void DisplayHub::on_state_reply(std::string_view line) {
  const json j = json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    log::warning("mwdd's STATE line is not JSON; ignored");
    return;
  }
  auto member = [&](const char* key) {
    return j.contains(key) ? j[key].dump(-1, ' ', false, json::error_handler_t::replace) : std::string("null");
  };
  fit_ = member("fit");
  const auto log_id = j.find("log_id");
  log_id_ = log_id != j.end() && log_id->is_string() ? log_id->dump(-1, ' ', false, json::error_handler_t::replace)
                                                     : std::string("\"\"");
  vector_ = member("vector");
  status_ = member("status");
  settings_ = member("settings");
  broadcast(state_message());
}

// The members in the order pages have always seen them (alphabetical: they
// were a std::map's once).
Message DisplayHub::web_message() const {
  std::string m;
  text::JsonWriter w(m);
  w.begin().field("class", "WEB").field("commands", config_.commands_enabled);
  w.field("north", config_.wellpath.north == survey_log::NorthReference::grid_north ? "grid" : "true");
  w.field("release", MWD_RELEASE).exact_field("survey_rate_hz", config_.survey_rate_hz);
  w.field("toolface_history", config_.toolface_history);
  w.field("units", config_.wellpath.units == survey_log::LengthUnit::foot ? "ft" : "m");
  w.field("upstream", upstream_.connected() ? "connected" : "connecting");
  w.field("upstream_error", upstream_.connected() ? std::string() : valid_utf8(upstream_.error())).end();
  w.finish();
  return message_of(std::move(m));
}

Message DisplayHub::state_message() const {
  std::string m;
  text::JsonWriter w(m);
  w.begin().field("class", "STATE").raw_field("fit", fit_).raw_field("vector", vector_).raw_field("status", status_);
  w.raw_field("settings", settings_).raw_field("log_id", log_id_).end();
  w.finish();
  return message_of(std::move(m));
}

void DisplayHub::attach(const std::shared_ptr<BrowserSink>& b) {
  ++counters_.browsers_total;
  browsers_.push_back(b);
  b->send(web_message(), false);
  if (upstream_.connected() || status_ != "null") b->send(state_message(), false);
  if (last_sweep_) b->send(last_sweep_, false);
  if (last_survey_) b->send(last_survey_, false);
  b->send(message_of(table_.message()), false);
}

void DisplayHub::detach(const BrowserSink* b) {
  std::erase_if(browsers_, [b](const std::weak_ptr<BrowserSink>& w) {
    auto s = w.lock();
    return !s || s.get() == b;
  });
}

void DisplayHub::browser_dropped(const BrowserSink& b, const std::string& why) {
  ++counters_.browsers_dropped;
  log::limited(log::Level::warning, "browser-dropped", "dropped browser " + b.peer() + ": " + why);
  detach(&b);
}

void DisplayHub::broadcast(const Message& m, bool is_survey) {
  // A send can drop a browser (and detach it): iterate over a copy.
  const auto targets = browsers_;
  for (const auto& w : targets)
    if (auto b = w.lock()) b->send(m, is_survey);
}

void DisplayHub::tick(std::chrono::steady_clock::time_point now) {
  const auto targets = browsers_;
  for (const auto& w : targets)
    if (auto b = w.lock()) b->check_stall(now - stall_limit_);
  std::erase_if(browsers_, [](const std::weak_ptr<BrowserSink>& w) { return w.expired(); });
}

void DisplayHub::send_result(const std::shared_ptr<BrowserSink>& to, const std::optional<std::int64_t>& id, bool ok,
                             std::string_view reply_line, const std::string& error) {
  std::string m;
  text::JsonWriter w(m);
  w.begin().field("class", "COMMAND_RESULT");
  if (id)
    w.field("id", *id);
  else
    w.null_field("id");
  w.field("ok", ok);
  if (reply_line.empty())
    w.null_field("reply");
  else
    w.raw_field("reply", reply_line);
  w.field("error", valid_utf8(error)).end();
  w.finish();
  to->send(message_of(std::move(m)), false);
}

void DisplayHub::page_message(const std::shared_ptr<BrowserSink>& from, std::string_view text) {
  try {
    handle_page_message(from, text);
  } catch (const std::exception& e) {
    // Whatever a page sends never stops the service.
    ++counters_.bad_messages;
    log::limited(log::Level::warning, "page-message",
                 "a message from " + from->peer() + " was not handled: " + e.what());
  }
}

void DisplayHub::handle_page_message(const std::shared_ptr<BrowserSink>& from, std::string_view text) {
  const PageCommand c = parse_page_command(text, config_.commands_enabled, config_.token);
  switch (c.outcome) {
    case PageCommand::Outcome::invalid:
      ++counters_.bad_messages;
      log::limited(log::Level::warning, "bad-page-message", "refused a message from " + from->peer() + ": " + c.error);
      from->send(error_message(c.error), false);
      return;
    case PageCommand::Outcome::refused:
      ++counters_.commands_refused;
      log::limited(log::Level::warning, "refused-command",
                   "refused " + c.summary + " from " + from->peer() + ": " + c.error);
      send_result(from, c.id, false, {}, c.error);
      return;
    case PageCommand::Outcome::forward:
      if (!upstream_.connected()) {
        ++counters_.commands_refused;
        send_result(from, c.id, false, {}, "mwdd is not connected: " + upstream_.error());
        return;
      }
      ++counters_.commands;
      log::notice("command " + c.summary + " from " + from->peer());
      send_upstream(c.line, {Pending::Kind::page, from, c.id});
      return;
  }
}

// Alphabetical, as web_message().
std::string DisplayHub::health() const {
  std::string h;
  text::JsonWriter w(h);  // no newline: the body of /healthz
  w.begin().field("bad_messages", counters_.bad_messages).field("bad_records", table_.bad_records());
  w.field("browsers", browsers_.size()).field("browsers_dropped", counters_.browsers_dropped);
  w.field("browsers_total", counters_.browsers_total).field("commands", counters_.commands);
  w.field("commands_refused", counters_.commands_refused).field("surveys", table_.size());
  w.field("upstream", upstream_.connected() ? "connected" : "connecting");
  w.field("upstream_connects", counters_.upstream_connects);
  w.field("upstream_error", upstream_.connected() ? std::string() : valid_utf8(upstream_.error())).end();
  w.finish();
  return h;
}

}  // namespace mwd::web
