// One browser's WebSocket (Boost.Beast), over TCP or TLS: an outbound queue
// the hub fills and one write at a time empties, and a read loop that hands
// each text message to the hub. A browser that stops reading is dropped
// when its queue passes [web] browser_buffer_bytes or a write has waited
// [web] write_stall_s, so that it never holds up the others.
#pragma once

#include <algorithm>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <memory>
#include <string>

#include "web/browser_sink.hpp"
#include "web/connection_slot.hpp"
#include "web/display_hub.hpp"
#include "web/web_config.hpp"

namespace mwd::web {

template <class Stream>
class BrowserSession : public BrowserSink, public std::enable_shared_from_this<BrowserSession<Stream>> {
 public:
  using Clock = std::chrono::steady_clock;

  BrowserSession(Stream&& stream, DisplayHub& hub, const WebConfig& config, std::string peer, ConnectionSlot slot)
      : ws_(std::move(stream)),
        hub_(hub),
        buffer_limit_(config.browser_buffer_bytes),
        survey_period_(
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / config.survey_rate_hz))),
        peer_(std::move(peer)),
        slot_(std::move(slot)) {
    ws_.read_message_max(config.max_message_bytes);
  }

  // No detach here: at shutdown the hub may already be gone when the
  // io_context destroys the last handler holding this session; the hub's
  // weak pointers expire by themselves.

  void accept(boost::beast::http::request<boost::beast::http::string_body> request) {
    namespace websocket = boost::beast::websocket;
    boost::beast::get_lowest_layer(ws_).expires_never();
    websocket::stream_base::timeout t = websocket::stream_base::timeout::suggested(boost::beast::role_type::server);
    t.handshake_timeout = std::chrono::seconds(10);
    t.idle_timeout = std::chrono::seconds(30);  // pinged at half of it; a dead peer goes
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& r) { r.set(boost::beast::http::field::server, "mwd-web"); }));
    request_ = std::move(request);  // kept until the handshake completes
    ws_.async_accept(request_, [self = this->shared_from_this()](boost::beast::error_code ec) {
      self->hub_.handshake_ended();
      if (ec) return;  // not a WebSocket after all: nothing was attached
      self->open_ = true;
      self->hub_.attach(self);
      self->read();
    });
  }

  void send(const Message& m, bool is_survey) override {
    if (!open_) return;
    const Clock::time_point now = Clock::now();
    if (is_survey) {
      // A schedule, not a minimum gap: mwdd's own 10 Hz arrives with jitter,
      // and a gap rule would drop a line that comes a few ms early. A line
      // may come up to a quarter period before its slot; each one sent moves
      // the slot a whole period on, so the average stays at the rate.
      if (now < next_survey_ - survey_period_ / 4) return;
      next_survey_ = std::max(next_survey_, now) + survey_period_;
    }
    if (queued_bytes_ > buffer_limit_) {
      drop("more than " + std::to_string(buffer_limit_) + " bytes unsent: it stopped reading");
      return;
    }
    queue_.push_back(m);
    queued_bytes_ += m->size();
    if (!writing_) write();
  }

  void check_stall(Clock::time_point limit) override {
    if (open_ && writing_ && write_started_ < limit) drop("a write waited more than write_stall_s: it stopped reading");
  }

  const std::string& peer() const override { return peer_; }

 private:
  void drop(const std::string& why) {
    if (!open_) return;
    open_ = false;
    hub_.browser_dropped(*this, why);
    queue_.clear();
    queued_bytes_ = 0;
    boost::beast::error_code ec;
    boost::beast::get_lowest_layer(ws_).socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ec);
    boost::beast::get_lowest_layer(ws_).socket().close(ec);
  }

  void read() {
    ws_.async_read(in_, [self = this->shared_from_this()](boost::beast::error_code ec, std::size_t) {
      if (ec) {
        self->closed(ec);
        return;
      }
      if (!self->ws_.got_text()) {
        // The page sends JSON text; anything else is not a page.
        self->in_.consume(self->in_.size());
        self->close_with(boost::beast::websocket::close_code::unknown_data, "text messages only");
        return;
      }
      const auto data = self->in_.cdata();
      const std::string text(static_cast<const char*>(data.data()), data.size());
      self->in_.consume(self->in_.size());
      if (self->open_) self->hub_.page_message(self, text);
      self->read();
    });
  }

  void closed(const boost::beast::error_code& ec) {
    if (!open_) return;
    open_ = false;
    namespace websocket = boost::beast::websocket;
    if (ec == websocket::error::message_too_big) hub_.browser_dropped(*this, "a message larger than max_message_bytes");
    hub_.detach(this);
    queue_.clear();
    queued_bytes_ = 0;
  }

  void close_with(boost::beast::websocket::close_code code, const char* reason) {
    if (!open_) return;
    open_ = false;
    hub_.browser_dropped(*this, reason);
    queue_.clear();
    queued_bytes_ = 0;
    ws_.async_close(boost::beast::websocket::close_reason(code, reason),
                    [self = this->shared_from_this()](boost::beast::error_code) {});
  }

  void write() {
    if (queue_.empty() || !open_) {
      writing_ = false;
      return;
    }
    writing_ = true;
    write_started_ = Clock::now();
    // The message being written lives here until the write completes, even
    // if the queue is cleared meanwhile (a drop).
    in_flight_ = std::move(queue_.front());
    queue_.pop_front();
    ws_.text(true);
    ws_.async_write(boost::asio::buffer(*in_flight_),
                    [self = this->shared_from_this()](boost::beast::error_code ec, std::size_t) {
                      self->writing_ = false;
                      if (self->open_) self->queued_bytes_ -= self->in_flight_->size();
                      self->in_flight_.reset();
                      if (ec) {
                        self->closed(ec);
                        return;
                      }
                      self->write();
                    });
  }

  boost::beast::websocket::stream<Stream> ws_;
  boost::beast::http::request<boost::beast::http::string_body> request_;
  DisplayHub& hub_;
  std::size_t buffer_limit_;
  Clock::duration survey_period_;
  std::string peer_;
  ConnectionSlot slot_;
  boost::beast::flat_buffer in_;
  std::deque<Message> queue_;
  Message in_flight_;
  std::size_t queued_bytes_ = 0;
  bool open_ = false;
  bool writing_ = false;
  Clock::time_point next_survey_{};  // the next SURVEY's slot
  Clock::time_point write_started_{};
};

}  // namespace mwd::web
