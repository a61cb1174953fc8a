#include "web/upstream_link.hpp"

#include <boost/asio/read_until.hpp>
#include <boost/asio/write.hpp>
#include <chrono>

namespace mwd::web {

namespace asio = boost::asio;
using boost::system::error_code;

namespace {
// mwdd's lines are at most a few KiB (a STATE line is the longest); far more
// is not mwdd speaking.
constexpr std::size_t kMaxLineBytes = 1u << 20;
}  // namespace

UpstreamLink::UpstreamLink(asio::io_context& io, std::string socket_path, Callbacks callbacks)
    : io_(io), path_(std::move(socket_path)), cb_(std::move(callbacks)), socket_(io), retry_(io) {}

void UpstreamLink::start() { connect(); }

void UpstreamLink::stop() {
  stopped_ = true;
  retry_.cancel();
  error_code ec;
  socket_.close(ec);
}

void UpstreamLink::connect() {
  if (stopped_) return;
  error_code ec;
  socket_.close(ec);
  socket_ = asio::local::stream_protocol::socket(io_);
  const unsigned gen = ++generation_;
  socket_.async_connect(asio::local::stream_protocol::endpoint(path_), [this, gen](const error_code& e) {
    if (gen != generation_ || stopped_) return;
    if (e) {
      error_ = "cannot connect to " + path_ + ": " + e.message();
      retry_later();
      return;
    }
    connected_ = true;
    delay_s_ = 0.5;
    error_.clear();
    in_.clear();
    out_.clear();
    writing_ = false;
    if (cb_.connected) cb_.connected();
    read();
  });
}

void UpstreamLink::retry_later() {
  if (stopped_) return;
  retry_.expires_after(std::chrono::milliseconds(static_cast<int>(delay_s_ * 1000)));
  delay_s_ = delay_s_ * 2 > 5.0 ? 5.0 : delay_s_ * 2;
  retry_.async_wait([this](const error_code& e) {
    if (!e) connect();
  });
}

void UpstreamLink::drop(const std::string& why) {
  if (!connected_) return;
  connected_ = false;
  error_ = why;
  ++generation_;
  error_code ec;
  socket_.close(ec);
  if (cb_.disconnected) cb_.disconnected(why);
  retry_later();
}

void UpstreamLink::read() {
  const unsigned gen = generation_;
  asio::async_read_until(
      socket_, asio::dynamic_buffer(in_, kMaxLineBytes), '\n', [this, gen](const error_code& e, std::size_t n) {
        if (gen != generation_ || stopped_) return;
        if (e) {
          drop(e == asio::error::eof ? "mwdd closed the display socket" : "display socket: " + e.message());
          return;
        }
        const std::string_view line(in_.data(), n - 1);
        if (cb_.line) cb_.line(line);
        if (gen != generation_) return;  // the callback dropped the link
        in_.erase(0, n);
        read();
      });
}

bool UpstreamLink::send(std::string line) {
  if (!connected_) return false;
  out_.push_back(std::move(line));
  if (!writing_) write();
  return true;
}

void UpstreamLink::write() {
  if (out_.empty()) {
    writing_ = false;
    return;
  }
  writing_ = true;
  const unsigned gen = generation_;
  asio::async_write(socket_, asio::buffer(out_.front()), [this, gen](const error_code& e, std::size_t) {
    if (gen != generation_ || stopped_) return;
    if (e) {
      drop("display socket: " + e.message());
      return;
    }
    out_.pop_front();
    write();
  });
}

}  // namespace mwd::web
