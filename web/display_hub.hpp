// The heart of mwd-web: the one display-socket connection to mwdd, the state
// a newly connected page needs (WEB, STATE, the survey table), and the
// fan-out of mwdd's lines to every browser. It routes each page command to
// mwdd and mwdd's answer back to that page (mwdd answers a connection's
// commands in order, so a FIFO of who asked is enough). Single-threaded.
#pragma once

#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "web/browser_sink.hpp"
#include "web/survey_table.hpp"
#include "web/upstream_link.hpp"
#include "web/web_config.hpp"

namespace mwd::web {

struct HubCounters {
  std::uint64_t browsers_total = 0;
  std::uint64_t browsers_dropped = 0;  // stopped reading
  std::uint64_t commands = 0;          // forwarded to mwdd
  std::uint64_t commands_refused = 0;
  std::uint64_t bad_messages = 0;
  std::uint64_t upstream_lines = 0;
  std::uint64_t upstream_connects = 0;
};

class DisplayHub {
 public:
  DisplayHub(boost::asio::io_context& io, const WebConfig& config);
  void start();
  void stop();

  // A browser's WebSocket is open: it gets WEB, STATE, the latest SWEEP and
  // SURVEY and the survey table at once, then the live lines.
  void attach(const std::shared_ptr<BrowserSink>& browser);
  void detach(const BrowserSink* browser);
  std::size_t browsers() const noexcept { return browsers_.size(); }
  // WebSocket handshakes under way count against max_browsers too.
  std::size_t handshakes() const noexcept { return handshakes_; }
  void handshake_started() noexcept { ++handshakes_; }
  void handshake_ended() noexcept { --handshakes_; }
  void browser_dropped(const BrowserSink& browser, const std::string& why);

  // A text message from a page.
  void page_message(const std::shared_ptr<BrowserSink>& from, std::string_view text);

  // Once a second: browsers whose writes have stalled are dropped.
  void tick(std::chrono::steady_clock::time_point now);

  std::string surveys_csv() const { return table_.csv(); }
  std::string health() const;
  const HubCounters& counters() const noexcept { return counters_; }

 private:
  struct Pending {
    enum class Kind { watch, state, surveys, page } kind;
    std::weak_ptr<BrowserSink> browser;
    std::optional<std::int64_t> id;
  };

  void on_connected();
  void on_disconnected(const std::string& why);
  void on_line(std::string_view line);
  void handle_line(std::string_view line);
  void handle_page_message(const std::shared_ptr<BrowserSink>& from, std::string_view text);
  void on_reply(const Pending& pending, std::string_view cls, std::string_view line);
  void on_state_reply(std::string_view line);
  void request_surveys(std::uint64_t since);
  void send_upstream(std::string line, Pending pending);

  Message web_message() const;
  Message state_message() const;
  void broadcast(const Message& m, bool is_survey = false);
  void send_result(const std::shared_ptr<BrowserSink>& to, const std::optional<std::int64_t>& id, bool ok,
                   std::string_view reply_line, const std::string& error);

  const WebConfig& config_;
  UpstreamLink upstream_;
  SurveyTable table_;
  std::vector<std::weak_ptr<BrowserSink>> browsers_;
  std::deque<Pending> pending_;
  bool surveys_synced_ = false;
  std::size_t handshakes_ = 0;
  // The latest of each, as JSON text ("null" before the first).
  std::string fit_ = "null", vector_ = "null", status_ = "null", settings_ = "null", log_id_ = "\"\"";
  std::string table_log_id_;  // the survey log the table's records are of (docs/display-protocol.md)
  Message last_sweep_, last_survey_;
  std::chrono::steady_clock::duration stall_limit_;
  HubCounters counters_;
};

}  // namespace mwd::web
