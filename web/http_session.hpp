// One HTTP connection (Boost.Beast), over TCP or TLS: requests answered from
// http_routes until the browser asks for the WebSocket on /ws, which is
// handed to a BrowserSession once its Host and Origin are checked.
#pragma once

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>

#include "daemon/base/log.hpp"
#include "web/browser_session.hpp"
#include "web/connection_slot.hpp"
#include "web/display_hub.hpp"
#include "web/http_routes.hpp"
#include "web/request_origin.hpp"
#include "web/web_config.hpp"

namespace mwd::web {

// Boost 1.74's Beast speaks boost::string_view.
inline std::string_view std_view(boost::beast::string_view v) { return {v.data(), v.size()}; }
inline boost::beast::string_view beast_view(std::string_view v) { return {v.data(), v.size()}; }

template <class Stream>
inline constexpr bool kIsTls = !std::is_same_v<Stream, boost::beast::tcp_stream>;

template <class Stream>
class HttpSession : public std::enable_shared_from_this<HttpSession<Stream>> {
 public:
  HttpSession(Stream&& stream, DisplayHub& hub, const WebConfig& config, const OriginPolicy& policy, std::string peer,
              ConnectionSlot slot)
      : stream_(std::move(stream)),
        hub_(hub),
        config_(config),
        policy_(policy),
        peer_(std::move(peer)),
        slot_(std::move(slot)) {}

  void run() {
    boost::beast::get_lowest_layer(stream_).expires_after(std::chrono::seconds(30));
    if constexpr (kIsTls<Stream>) {
      stream_.async_handshake(boost::asio::ssl::stream_base::server,
                              [self = this->shared_from_this()](boost::beast::error_code ec) {
                                if (!ec) self->read();
                              });
    } else {
      read();
    }
  }

 private:
  using Request = boost::beast::http::request<boost::beast::http::string_body>;
  using Response = boost::beast::http::response<boost::beast::http::string_body>;

  void read() {
    parser_.emplace();
    parser_->header_limit(8 * 1024);
    parser_->body_limit(4 * 1024);  // the page sends no bodies
    boost::beast::get_lowest_layer(stream_).expires_after(std::chrono::seconds(30));
    boost::beast::http::async_read(stream_, buffer_, *parser_,
                                   [self = this->shared_from_this()](boost::beast::error_code ec, std::size_t) {
                                     if (ec) {
                                       if (ec != boost::beast::http::error::end_of_stream) return;
                                       self->shutdown();
                                       return;
                                     }
                                     self->on_request();
                                   });
  }

  void on_request() {
    namespace http = boost::beast::http;
    Request req = parser_->release();
    const std::string host(req[http::field::host]);
    if (boost::beast::websocket::is_upgrade(req)) {
      const std::string origin(req[http::field::origin]);
      const std::string_view target = std_view(req.target());
      if (target != "/ws") return refuse(req, 404, "the WebSocket is at /ws");
      if (!host_allowed(host, policy_)) {
        daemon::log::limited(daemon::log::Level::warning, "bad-host",
                             "refused a WebSocket from " + peer_ + ": Host '" + host.substr(0, 80) + "'");
        return refuse(req, 403, "Host not allowed (add the name to [web] host_names)");
      }
      if (!origin_allowed(origin, host, policy_)) {
        daemon::log::limited(daemon::log::Level::warning, "bad-origin",
                             "refused a WebSocket from " + peer_ + ": Origin '" + origin.substr(0, 80) + "'");
        return refuse(req, 403, "Origin not allowed: the WebSocket serves this server's own page only");
      }
      if (hub_.browsers() + hub_.handshakes() >= config_.max_browsers)
        return refuse(req, 503, "too many browsers ([web] max_browsers)");
      hub_.handshake_started();  // ended by the session when its handshake completes or fails
      std::make_shared<BrowserSession<Stream>>(std::move(stream_), hub_, config_, peer_, std::move(slot_))
          ->accept(std::move(req));
      return;
    }
    if (!host_allowed(host, policy_)) return refuse(req, 403, "Host not allowed (add the name to [web] host_names)\n");
    const HttpAnswer a = answer_request(std_view(req.method_string()), std_view(req.target()), hub_);
    auto res = std::make_shared<Response>(static_cast<http::status>(a.status), req.version());
    headers(*res, a.content_type);
    if (!a.content_disposition.empty()) res->set(http::field::content_disposition, a.content_disposition);
    if (a.allow_get_head_only) res->set(http::field::allow, "GET, HEAD");
    res->keep_alive(req.keep_alive());
    if (req.method() == http::verb::head) {
      res->content_length(a.body.size());
    } else {
      res->body() = a.body;
      res->prepare_payload();
    }
    write(std::move(res));
  }

  void refuse(const Request& req, unsigned status, const char* why) {
    namespace http = boost::beast::http;
    auto res = std::make_shared<Response>(static_cast<http::status>(status), req.version());
    headers(*res, "text/plain; charset=utf-8");
    res->keep_alive(false);
    res->body() = std::string(why) + "\n";
    res->prepare_payload();
    write(std::move(res));
  }

  static void headers(Response& res, std::string_view content_type) {
    namespace http = boost::beast::http;
    res.set(http::field::server, "mwd-web");
    res.set(http::field::content_type, beast_view(content_type));
    res.set(http::field::cache_control, "no-store");
    res.set("Content-Security-Policy", beast_view(kContentSecurityPolicy));
    res.set("X-Content-Type-Options", "nosniff");
    res.set("Referrer-Policy", "no-referrer");
    res.set("X-Frame-Options", "DENY");
  }

  void write(const std::shared_ptr<Response>& res) {
    boost::beast::http::async_write(stream_, *res,
                                    [self = this->shared_from_this(), res](boost::beast::error_code ec, std::size_t) {
                                      if (ec) return;
                                      if (!res->keep_alive()) {
                                        self->shutdown();
                                        return;
                                      }
                                      self->read();
                                    });
  }

  void shutdown() {
    boost::beast::error_code ec;
    if constexpr (kIsTls<Stream>) {
      boost::beast::get_lowest_layer(stream_).expires_after(std::chrono::seconds(5));
      stream_.async_shutdown([self = this->shared_from_this()](boost::beast::error_code) {});
    } else {
      stream_.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_send, ec);
    }
  }

  Stream stream_;
  DisplayHub& hub_;
  const WebConfig& config_;
  const OriginPolicy& policy_;
  std::string peer_;
  ConnectionSlot slot_;
  boost::beast::flat_buffer buffer_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
};

}  // namespace mwd::web
