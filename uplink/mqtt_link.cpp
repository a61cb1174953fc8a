#include "uplink/mqtt_link.hpp"

#include <mosquitto.h>
#include <mqtt_protocol.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "daemon/base/log.hpp"
#include "text/errno_text.hpp"

namespace mwd::uplink {

namespace log = daemon::log;

namespace {

constexpr double kStableConnectionS = 10.0;  // a connection this long starts the delay again from the minimum

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, s < 10 ? "%.1f s" : "%.0f s", s);
  return buf;
}

// Why a CONNACK refused us, with what to check for the usual causes.
std::string refusal_text(int rc) {
  std::string s = mosquitto_reason_string(rc);
  if (rc == MQTT_RC_BAD_USERNAME_OR_PASSWORD) s += " (check [auth] username and the password file)";
  // Mosquitto answers a wrong password with "not authorized" too.
  else if (rc == MQTT_RC_NOT_AUTHORIZED)
    s += " (check [auth] username and the password file; or the broker does not let this user or client id connect)";
  else if (rc == MQTT_RC_CLIENTID_NOT_VALID)
    s += " (check [broker] client_id)";
  else if (rc == MQTT_RC_UNSUPPORTED_PROTOCOL_VERSION)
    s += " (the broker does not speak MQTT 5)";
  return s;
}

}  // namespace

MqttLink::MqttLink(const UplinkConfig& config, std::string will_topic, Callbacks callbacks)
    : config_(config), will_topic_(std::move(will_topic)), cb_(std::move(callbacks)), delay_s_(config.reconnect_min_s) {
  mosquitto_lib_init();
}

MqttLink::~MqttLink() {
  teardown();
  mosquitto_lib_cleanup();
}

std::string MqttLink::broker() const {
  return config_.host + ":" + std::to_string(config_.port) + (config_.tls ? " (TLS)" : "");
}

void MqttLink::on_connect(mosquitto*, void* self, int rc, int, const mosquitto_property* props) {
  auto* l = static_cast<MqttLink*>(self);
  if (rc == 0) {
    std::uint16_t receive_max = 0;
    l->receive_maximum_ = mosquitto_property_read_int16(props, MQTT_PROP_RECEIVE_MAXIMUM, &receive_max, false)
                              ? std::max<int>(1, receive_max)
                              : 65535;
    l->state_ = State::connected;
    l->connected_at_ = l->attempt_started_;
    log::notice("connected to the MQTT broker " + l->broker() + " as '" + l->config_.client_id + "'");
    if (l->cb_.connected) l->cb_.connected();
    return;
  }
  l->lost_ = true;
  l->lost_why_ = "the broker refused the connection: " + refusal_text(rc);
}

void MqttLink::on_disconnect(mosquitto*, void* self, int rc, const mosquitto_property*) {
  auto* l = static_cast<MqttLink*>(self);
  if (l->lost_) return;
  l->lost_ = true;
  if (rc == 0)
    l->lost_why_ = "disconnected";
  else if (rc == MOSQ_ERR_KEEPALIVE)
    l->lost_why_ =
        l->state_ == State::connected
            ? "the broker stopped answering (keep-alive timed out)"
            : "the broker stopped answering (keep-alive timed out; nothing answered at all: a firewall that "
              "drops the traffic, or the service's IPAddressAllow= without the broker: `mwd-uplink --ip-allow`)";
  else if (rc == MOSQ_ERR_ERRNO && errno == 0)
    l->lost_why_ = "the broker closed the connection";
  else if (rc > 0 && rc < 128)
    l->lost_why_ = std::string("connection lost: ") + mosquitto_strerror(rc);
  else
    l->lost_why_ = std::string("the broker closed the session: ") + mosquitto_reason_string(rc);
}

void MqttLink::on_publish(mosquitto*, void* self, int mid, int reason, const mosquitto_property*) {
  auto* l = static_cast<MqttLink*>(self);
  // The library calls this also when it has written a QoS 0 message, with an
  // id from the same 16-bit counter: only a PUBACK, read from the socket,
  // may settle a QoS 1 message.
  if (!l->in_read_) return;
  if (l->qos1_mids_.erase(mid) == 0) return;
  // MQTT 5: a reason code of 0x80 or above means the broker did not take the message.
  if (l->cb_.acknowledged) l->cb_.acknowledged(mid, reason < 0x80, reason);
}

void MqttLink::on_log(mosquitto* m, void* self, int level, const char* text) {
  auto* l = static_cast<MqttLink*>(self);
  if (!(level & (MOSQ_LOG_ERR | MOSQ_LOG_WARNING)) || !text) return;
  // The handshake's certificate check: read while the TLS session still exists
  // (the library frees it right after this line).
  if (void* ssl = mosquitto_ssl_get(m)) {
    const long v = SSL_get_verify_result(static_cast<SSL*>(ssl));
    if (v != X509_V_OK) l->verify_result_ = static_cast<int>(v);
  }
  // Kept whole for the attempt: the first line often says more than the last.
  if (l->library_error_.size() < 2048) l->library_error_ += (l->library_error_.empty() ? "" : "; ") + std::string(text);
  log::write(log::Level::debug, std::string("libmosquitto: ") + text);
}

std::string MqttLink::tls_detail() const {
  std::string s;
  if (verify_result_ != 0) s = X509_verify_cert_error_string(verify_result_);
  if (library_error_.find("host name verification failed") != std::string::npos)
    s = "the certificate does not name '" + config_.host + "' ([broker] host must be a name or address in it)";
  if (s.empty()) s = library_error_;
  if (s.rfind("certificate has expired", 0) == 0)
    s += " (the broker's certificate is out of date)";
  else if (s.rfind("unable to get local issuer", 0) == 0 || s.rfind("self-signed", 0) == 0 ||
           s.rfind("self signed", 0) == 0)
    s += " (the broker's certificate is not signed by [tls] ca_file)";
  return s;
}

void MqttLink::attempt(double now) {
  teardown();
  lost_ = false;
  lost_why_.clear();
  library_error_.clear();
  verify_result_ = 0;
  attempt_started_ = now;
  // A clean session: the uplink keeps its own state (the cursor) and
  // publishes again what was not acknowledged; it subscribes to nothing.
  mosq_ = mosquitto_new(config_.client_id.c_str(), true, this);
  if (!mosq_) return fail_attempt("cannot create an MQTT client: " + std::string(text::errno_text(errno)), now);
  mosquitto_int_option(mosq_, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V5);
  mosquitto_int_option(mosq_, MOSQ_OPT_SEND_MAXIMUM, config_.max_inflight);
  mosquitto_int_option(mosq_, MOSQ_OPT_TCP_NODELAY, 1);
  mosquitto_connect_v5_callback_set(mosq_, &MqttLink::on_connect);
  mosquitto_disconnect_v5_callback_set(mosq_, &MqttLink::on_disconnect);
  mosquitto_publish_v5_callback_set(mosq_, &MqttLink::on_publish);
  mosquitto_log_callback_set(mosq_, &MqttLink::on_log);
  int rc = mosquitto_will_set_v5(mosq_, will_topic_.c_str(), 5, "false", 1, true, nullptr);
  if (rc != MOSQ_ERR_SUCCESS)
    return fail_attempt(std::string("cannot set the last will: ") + mosquitto_strerror(rc), now);
  if (!config_.username.empty()) {
    rc = mosquitto_username_pw_set(mosq_, config_.username.c_str(), config_.password.c_str());
    if (rc != MOSQ_ERR_SUCCESS)
      return fail_attempt(std::string("cannot set the user name: ") + mosquitto_strerror(rc), now);
  }
  if (config_.tls) {
    rc = mosquitto_tls_set(mosq_, config_.ca_file.c_str(), nullptr,
                           config_.certificate.empty() ? nullptr : config_.certificate.c_str(),
                           config_.key.empty() ? nullptr : config_.key.c_str(), nullptr);
    if (rc == MOSQ_ERR_SUCCESS) rc = mosquitto_tls_opts_set(mosq_, 1 /* SSL_VERIFY_PEER */, "tlsv1.2", nullptr);
    if (rc == MOSQ_ERR_SUCCESS) rc = mosquitto_tls_insecure_set(mosq_, false);  // the host name is checked
    if (rc != MOSQ_ERR_SUCCESS)
      return fail_attempt(std::string("cannot set up TLS: ") + mosquitto_strerror(rc) +
                              (library_error_.empty() ? "" : " (" + library_error_ + ")"),
                          now);
  }
  state_ = State::connecting;
  rc = mosquitto_connect_async(mosq_, config_.host.c_str(), config_.port, config_.keepalive_s);
  if (rc != MOSQ_ERR_SUCCESS) {
    std::string why = rc == MOSQ_ERR_ERRNO ? std::string(text::errno_text(errno)) : mosquitto_strerror(rc);
    if (rc == MOSQ_ERR_ERRNO && errno == EPERM)
      why +=
          " (the service's IP address allow list does not include the broker: see docs/uplink.md, \"IPAddressAllow\")";
    if (rc == MOSQ_ERR_TLS) why = "TLS failed: " + tls_detail();
    return fail_attempt(why, now);
  }
}

void MqttLink::fail_attempt(const std::string& why, double now) {
  const bool was_connected = state_ == State::connected;
  if (was_connected && now - connected_at_ >= kStableConnectionS) delay_s_ = config_.reconnect_min_s;
  teardown();
  next_attempt_ = now + delay_s_;
  // One line per attempt: with the growing delay that is never a flood.
  if (was_connected) {
    log::warning("MQTT broker " + broker() + ": " + why + "; reconnecting in " + seconds_text(delay_s_));
    if (cb_.disconnected) cb_.disconnected(why);
  } else {
    log::warning("cannot connect to the MQTT broker " + broker() + ": " + why + "; next attempt in " +
                 seconds_text(delay_s_));
  }
  delay_s_ = std::min(config_.reconnect_max_s, delay_s_ * 2.0);
}

bool MqttLink::can_publish_qos1() const noexcept {
  return state_ == State::connected &&
         static_cast<int>(qos1_mids_.size()) < std::min(config_.max_inflight, receive_maximum_);
}

void MqttLink::teardown() {
  qos1_mids_.clear();
  receive_maximum_ = 65535;
  if (mosq_) {
    mosquitto_destroy(mosq_);
    mosq_ = nullptr;
  }
  state_ = State::waiting;
}

int MqttLink::fd() const { return mosq_ ? mosquitto_socket(mosq_) : -1; }

bool MqttLink::wants_write() const { return mosq_ && mosquitto_want_write(mosq_); }

void MqttLink::service(bool readable, bool writable, double now) {
  if (!mosq_) {
    if (now >= next_attempt_) attempt(now);
    return;
  }
  int rc = MOSQ_ERR_SUCCESS;
  const bool handshake = state_ == State::connecting;
  if (handshake) {
    // Until CONNACK, the library's own loop (with a zero timeout: it only
    // looks at the socket): it alone resumes a TLS handshake that a
    // non-blocking TCP connect left half done, whichever way it waits.
    if (!lost_) rc = mosquitto_loop(mosq_, 0, 1);
  } else {
    in_read_ = true;  // PUBACKs arrive here; QoS 0 completions do not
    if (readable) rc = mosquitto_loop_read(mosq_, 1);
    in_read_ = false;
    if (rc == MOSQ_ERR_SUCCESS && mosq_ && !lost_ && (writable || mosquitto_want_write(mosq_)))
      rc = mosquitto_loop_write(mosq_, 1);
    if (rc == MOSQ_ERR_SUCCESS && mosq_ && !lost_) rc = mosquitto_loop_misc(mosq_);
  }
  if (!lost_ && rc != MOSQ_ERR_SUCCESS) {
    lost_ = true;
    if (rc == MOSQ_ERR_TLS || rc == MOSQ_ERR_TLS_HANDSHAKE)
      lost_why_ = "TLS failed: " + tls_detail();
    else if (rc == MOSQ_ERR_ERRNO)
      lost_why_ = errno == 0 ? "the broker closed the connection" : text::errno_text(errno);
    else
      lost_why_ = mosquitto_strerror(rc);
  }
  if (!lost_ && handshake && fd() < 0) {
    lost_ = true;
    lost_why_ = library_error_.empty() ? "connection closed" : library_error_;
  }
  // A broker that accepts TCP but never answers CONNECT.
  if (!lost_ && handshake && now - attempt_started_ > std::max(10.0, 1.5 * config_.keepalive_s)) {
    lost_ = true;
    lost_why_ = "no CONNACK from the broker within " + seconds_text(now - attempt_started_) +
                " (nothing answers: a firewall that drops the traffic, or the service's IPAddressAllow= without the "
                "broker: `mwd-uplink --ip-allow`)";
  }
  if (lost_) {
    if (handshake && (lost_why_ == "connection closed" || lost_why_.find("lost") != std::string::npos) &&
        verify_result_ != 0)
      lost_why_ = "TLS failed: " + tls_detail();
    fail_attempt(lost_why_, now);
  }
}

double MqttLink::timeout(double now) const {
  if (!mosq_) return std::max(0.0, next_attempt_ - now);
  return 0.1;  // keep-alive and the CONNACK limit are checked at this grain
}

int MqttLink::publish(std::string_view topic, std::string_view payload, int qos, bool retain) {
  if (state_ != State::connected || !mosq_) return -1;
  int mid = 0;
  const std::string t(topic);
  const int rc = mosquitto_publish_v5(mosq_, &mid, t.c_str(), static_cast<int>(payload.size()), payload.data(), qos,
                                      retain, nullptr);
  if (rc != MOSQ_ERR_SUCCESS) {
    lost_ = true;
    lost_why_ = std::string("publish refused by the client library: ") + mosquitto_strerror(rc);
    return -1;
  }
  // Ids come round after 65535 messages. One still awaiting its PUBACK must
  // never share an id with a new one, or the new one's PUBACK would settle it.
  if (qos == 1 && qos1_mids_.count(mid) != 0) {
    lost_ = true;
    lost_why_ = "message id " + std::to_string(mid) + " came round while still awaiting its PUBACK";
    return -1;
  }
  if (qos == 1) qos1_mids_.insert(mid);
  return mid;
}

void MqttLink::drop(const std::string& why) {
  if (!mosq_ || lost_) return;
  lost_ = true;
  lost_why_ = why;
}

void MqttLink::disconnect() {
  if (mosq_ && state_ == State::connected) {
    mosquitto_disconnect_v5(mosq_, 0, nullptr);
    for (int i = 0; i < 10 && mosq_ && mosquitto_want_write(mosq_); ++i) mosquitto_loop_write(mosq_, 1);
  }
  teardown();
}

std::string MqttLink::state_text() const {
  switch (state_) {
    case State::connected: return "connected";
    case State::connecting: return "connecting";
    case State::waiting: break;
  }
  return "waiting";
}

}  // namespace mwd::uplink
