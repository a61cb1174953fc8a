// mwd-uplink's work: surveys from mwdd's log to the broker, at least once and
// in id order, with the cursor (survey_cursor.hpp) moved only by PUBACKs;
// the latest FIT, VECTOR, QC, link state and live values as retained
// messages; birth and last will on `online`. One thread and one poll loop
// over the display socket and the broker's socket (docs/uplink.md).
#pragma once

#include <csignal>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uplink/ack_window.hpp"
#include "uplink/display_link.hpp"
#include "uplink/mqtt_link.hpp"
#include "uplink/survey_cursor.hpp"
#include "uplink/topics.hpp"
#include "uplink/uplink_config.hpp"

namespace mwd::uplink {

class UplinkService {
 public:
  explicit UplinkService(const UplinkConfig& config);

  // Runs until `stop` is set (by a signal); returns the exit status.
  int run(volatile std::sig_atomic_t& stop);

 private:
  struct Record {
    std::uint64_t id;
    std::string text;
  };
  // The latest message of one retained topic, published on every
  // (re)connect and whenever it changes; only the latest is kept offline.
  struct Retained {
    std::string topic;
    int qos = 1;
    std::string payload;
    bool dirty = false;
  };

  // Display socket.
  void on_display_connected();
  void on_display_lost();
  void on_line(std::string_view line);
  void on_other_line(std::string_view line);  // every class but a well-formed SURVEY_RECORD
  void on_state(const std::string& log_id, std::string_view fit, std::string_view vector);
  void on_surveys_end(const std::string& log_id, bool more, std::uint64_t next_id);
  void adopt_log(const std::string& log_id);
  void request_surveys(double now);

  // Broker.
  void on_broker_connected();
  void on_broker_lost();
  void on_ack(int mid, bool accepted, int reason);
  void publish_pending(double now);
  void set_retained(Retained& slot, std::string payload);
  void publish_qc();
  void update_link(bool force, double now);
  void save_cursor(double now, bool force);
  void shutdown(volatile std::sig_atomic_t& stop);
  void notify_status(double now);

  const UplinkConfig& config_;
  Topics topics_;
  Payloads payloads_;
  CursorFile cursor_file_;
  SurveyCursor cursor_;
  AckWindow window_;
  MqttLink mqtt_;
  DisplayLink display_;

  // Surveys fetched from mwdd above the cursor, in id order; those before
  // next_to_publish_ are published and await their PUBACK.
  std::deque<Record> records_;
  std::size_t next_to_publish_ = 0;
  std::uint64_t last_fetched_ = 0;
  std::vector<Record> reply_;  // the records of the reply being read, until its SURVEYS line
  bool awaiting_reply_ = false;
  bool discard_reply_ = false;   // the reply in flight was asked for another log
  bool reply_poisoned_ = false;  // a record of this reply could not be read: keep none after it
  bool want_fetch_ = false;
  bool log_known_ = false;     // mwdd named its log (STATE)
  std::uint64_t next_id_ = 0;  // the id mwdd's next survey gets
  double last_state_request_ = -1e9;
  double last_fetch_ = -1e9;

  // Acknowledgement progress: in-flight surveys with no PUBACK for this long drop the connection.
  double ack_wait_since_ = 0.0;
  double cursor_saved_at_ = -1e9;
  bool cursor_dirty_ = false;
  bool cursor_save_failing_ = false;
  std::string latest_acked_payload_;
  double survey_latest_at_ = -1e9;

  Retained fit_, vector_, qc_, link_, live_, survey_latest_;
  std::string qc_live_ = "null", qc_station_ = "null";
  std::string tool_state_;
  double link_published_at_ = -1e9;
  std::uint64_t link_cursor_ = 0;
  double live_at_ = -1e9;
  int online_mid_ = -1;
  bool online_acked_ = false;
  double status_at_ = -1e9;
};

}  // namespace mwd::uplink
