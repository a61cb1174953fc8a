// mwd-uplink's connection to the MQTT broker, through libmosquitto (MQTT 5),
// driven from the uplink's own poll loop: no thread of the library's. One
// libmosquitto client per connection attempt, destroyed when the connection
// ends, so nothing survives in the library's memory-only queue: what was not
// acknowledged is published again from the cursor (survey_cursor.hpp).
// Attempts are spaced by a delay that doubles from reconnect_min_s to
// reconnect_max_s and starts again from the minimum only after a connection
// that lasted 10 s or more: a broker that accepts and then misbehaves at once
// gets the growing delay too, not a reconnect (and a log line) every 0.1 s.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <unordered_set>

#include "uplink/uplink_config.hpp"

struct mosquitto;
struct mqtt5__property;

namespace mwd::uplink {

class MqttLink {
 public:
  struct Callbacks {
    std::function<void()> connected;                                       // CONNACK accepted
    std::function<void(const std::string& why)> disconnected;              // after connected()
    std::function<void(int mid, bool accepted, int reason)> acknowledged;  // a QoS 1 PUBACK
  };

  MqttLink(const UplinkConfig& config, std::string will_topic, Callbacks callbacks);
  ~MqttLink();
  MqttLink(const MqttLink&) = delete;
  MqttLink& operator=(const MqttLink&) = delete;

  // Poll set: the socket (-1 when there is none) and whether to wait for POLLOUT.
  int fd() const;
  bool wants_write() const;
  // After poll: the socket's readiness (either may be false), and the
  // library's keep-alive; starts an attempt when one is due. `now` is
  // CLOCK_MONOTONIC seconds.
  void service(bool readable, bool writable, double now);
  // Seconds until service() must run again at the latest.
  double timeout(double now) const;

  bool connected() const noexcept { return state_ == State::connected; }
  // Whether one more QoS 1 message may be published now: fewer are awaiting
  // their PUBACK than both [broker] max_inflight and the broker's Receive
  // Maximum (CONNACK; Mosquitto's max_inflight_messages, 20 by default)
  // allow. Past that the library would queue in memory, which is never needed.
  bool can_publish_qos1() const noexcept;
  // Hands one message to the library. The message id, or -1 (not connected,
  // or the library refused it: then the connection is dropped, so that what
  // follows is never published past a hole).
  int publish(std::string_view topic, std::string_view payload, int qos, bool retain);
  // Drops the connection now (e.g. no PUBACK in time); the next attempt
  // follows the usual delay.
  void drop(const std::string& why);
  // A clean DISCONNECT (the last will is not sent): on shutdown, after the
  // caller published its own "offline".
  void disconnect();

  std::string state_text() const;

 private:
  enum class State { waiting, connecting, connected };
  static void on_connect(mosquitto*, void* self, int rc, int flags, const ::mqtt5__property* props);
  static void on_disconnect(mosquitto*, void* self, int rc, const ::mqtt5__property* props);
  static void on_publish(mosquitto*, void* self, int mid, int reason, const ::mqtt5__property* props);
  static void on_log(mosquitto*, void* self, int level, const char* text);

  void attempt(double now);
  void fail_attempt(const std::string& why, double now);
  void teardown();
  std::string tls_detail() const;
  std::string broker() const;

  const UplinkConfig& config_;
  std::string will_topic_;
  Callbacks cb_;
  mosquitto* mosq_ = nullptr;
  State state_ = State::waiting;
  double next_attempt_ = 0.0;
  double delay_s_;
  double attempt_started_ = 0.0;
  double connected_at_ = 0.0;
  bool lost_ = false;     // set in a callback; acted on after the library returns
  bool in_read_ = false;  // inside mosquitto_loop_read (where PUBACKs are handled)
  std::string lost_why_;
  std::string library_error_;  // the library's error lines during this attempt
  int verify_result_ = 0;
  int receive_maximum_ = 65535;        // the broker's, from CONNACK
  std::unordered_set<int> qos1_mids_;  // published at QoS 1, no PUBACK yet
};

}  // namespace mwd::uplink
