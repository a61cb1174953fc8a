#include "web/web_server.hpp"

#include <systemd/sd-daemon.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/ssl/context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/ssl.hpp>
#include <csignal>
#include <memory>
#include <optional>
#include <stdexcept>

#include "daemon/base/log.hpp"
#include "web/display_hub.hpp"
#include "web/http_session.hpp"
#include "web/request_origin.hpp"

namespace mwd::web {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace log = mwd::daemon::log;
using asio::ip::tcp;
using boost::system::error_code;

namespace {

// A browser that stops reading fills this and then stalls our writes, which
// is how it is noticed: a small fixed buffer makes that prompt and bounded.
constexpr int kBrowserSendBuffer = 128 * 1024;

std::string peer_text(const tcp::socket& s) {
  error_code ec;
  const tcp::endpoint e = s.remote_endpoint(ec);
  if (ec) return "?";
  return e.address().is_v6() ? "[" + e.address().to_string() + "]:" + std::to_string(e.port())
                             : e.address().to_string() + ":" + std::to_string(e.port());
}

class Server {
 public:
  Server(asio::io_context& io, const WebConfig& config)
      : io_(io), config_(config), hub_(io, config), acceptor_(io), tick_(io), signals_(io, SIGINT, SIGTERM) {
    policy_.tls = config.tls();
    policy_.host_names = config.host_names;
    if (config.tls()) {
      tls_.emplace(asio::ssl::context::tls_server);
      tls_->set_options(asio::ssl::context::default_workarounds | asio::ssl::context::no_sslv2 |
                        asio::ssl::context::no_sslv3 | asio::ssl::context::no_tlsv1 | asio::ssl::context::no_tlsv1_1);
      error_code ec;
      tls_->use_certificate_chain_file(config.tls_certificate, ec);
      if (ec) throw std::runtime_error("[web] tls_certificate " + config.tls_certificate + ": " + ec.message());
      tls_->use_private_key_file(config.tls_key, asio::ssl::context::pem, ec);
      if (ec) throw std::runtime_error("[web] tls_key " + config.tls_key + ": " + ec.message());
    }
    const tcp::endpoint at(asio::ip::make_address(config.bind), config.port);
    error_code ec;
    acceptor_.open(at.protocol(), ec);
    if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
    if (!ec) acceptor_.bind(at, ec);
    if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
    if (ec)
      throw std::runtime_error("cannot listen on " + config.bind + ":" + std::to_string(config.port) + ": " +
                               ec.message());
    policy_.port = acceptor_.local_endpoint().port();
  }

  void start() {
    const std::string scheme = config_.tls() ? "https" : "http";
    const std::string host = config_.bind.find(':') != std::string::npos ? "[" + config_.bind + "]" : config_.bind;
    log::notice("mwd-web " MWD_RELEASE " serving " + scheme + "://" + host + ":" + std::to_string(policy_.port) +
                "/ for mwdd at " + config_.display_socket +
                (config_.commands_enabled ? "; commands on" : "; commands off"));
    if (!config_.tls() && !config_.loopback_bind())
      log::warning("serving plain HTTP on " + config_.bind +
                   ": anyone on that network can read the display's traffic (set [web] tls_certificate and tls_key)");
    if (!config_.loopback_bind())
      log::notice(
          "the screens' network must also be allowed by the unit (a drop-in with IPAddressAllow=, "
          "see rig-technician.md), or their connections time out");
    hub_.start();
    accept();
    tick();
    signals_.async_wait([this](const error_code& ec, int sig) {
      if (ec) return;
      log::notice(std::string("stopping (") + (sig == SIGTERM ? "SIGTERM" : "SIGINT") + ")");
      sd_notify(0, "STOPPING=1");
      error_code e;
      acceptor_.close(e);
      tick_.cancel();
      hub_.stop();
      io_.stop();
    });
    sd_notify(0, "READY=1\nSTATUS=serving");
  }

 private:
  void accept() {
    acceptor_.async_accept([this](const error_code& ec, tcp::socket socket) {
      if (ec == asio::error::operation_aborted) return;
      if (!ec && *connections_ >= max_connections_) {
        // Idle connections must not use up the descriptors mwdd's socket needs.
        log::limited(log::Level::warning, "connections",
                     "refused a connection from " + peer_text(socket) + ": " + std::to_string(*connections_) +
                         " connections are open (max_browsers + 64)");
        error_code e;
        socket.close(e);
      } else if (!ec) {
        error_code e;
        socket.set_option(asio::socket_base::send_buffer_size(kBrowserSendBuffer), e);
        socket.set_option(tcp::no_delay(true), e);
        std::string peer = peer_text(socket);
        ConnectionSlot slot(connections_);
        if (tls_) {
          std::make_shared<HttpSession<beast::ssl_stream<beast::tcp_stream>>>(
              beast::ssl_stream<beast::tcp_stream>(beast::tcp_stream(std::move(socket)), *tls_), hub_, config_, policy_,
              std::move(peer), std::move(slot))
              ->run();
        } else {
          std::make_shared<HttpSession<beast::tcp_stream>>(beast::tcp_stream(std::move(socket)), hub_, config_, policy_,
                                                           std::move(peer), std::move(slot))
              ->run();
        }
      } else {
        // Out of descriptors (EMFILE) and the like: retrying at once would
        // spin. Wait a little; the connections that end meanwhile free some.
        log::limited(log::Level::warning, "accept", "accept: " + ec.message());
        accept_retry_.expires_after(std::chrono::milliseconds(100));
        accept_retry_.async_wait([this](const error_code& e) {
          if (!e) accept();
        });
        return;
      }
      accept();
    });
  }

  void tick() {
    tick_.expires_after(std::chrono::seconds(1));
    tick_.async_wait([this](const error_code& ec) {
      if (ec) return;
      hub_.tick(std::chrono::steady_clock::now());
      if (watchdog_) sd_notify(0, "WATCHDOG=1");
      tick();
    });
  }

  asio::io_context& io_;
  const WebConfig& config_;
  DisplayHub hub_;
  OriginPolicy policy_;
  std::optional<asio::ssl::context> tls_;
  tcp::acceptor acceptor_;
  asio::steady_timer accept_retry_{io_};
  asio::steady_timer tick_;
  std::shared_ptr<std::size_t> connections_ = std::make_shared<std::size_t>(0);
  std::size_t max_connections_ = config_.max_browsers + 64;
  asio::signal_set signals_;
  bool watchdog_ = sd_watchdog_enabled(0, nullptr) > 0;
};

}  // namespace

int run_web_server(const WebConfig& config) {
  // A browser that vanishes mid-write must not kill the service.
  std::signal(SIGPIPE, SIG_IGN);
  asio::io_context io(1);
  Server server(io, config);
  server.start();
  io.run();
  return 0;
}

}  // namespace mwd::web
