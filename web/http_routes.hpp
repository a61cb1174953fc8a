// What mwd-web answers to a plain HTTP request: the page's embedded assets,
// the survey CSV and the health line. The WebSocket upgrade is handled by
// the session before this.
#pragma once

#include <string>
#include <string_view>

namespace mwd::web {

class DisplayHub;

struct HttpAnswer {
  unsigned status = 200;
  std::string_view content_type;
  std::string body;
  std::string content_disposition;   // for the CSV download
  bool allow_get_head_only = false;  // 405: Allow: GET, HEAD
};

HttpAnswer answer_request(std::string_view method, std::string_view target, DisplayHub& hub);

// The headers every answer carries: the page may load only from here.
inline constexpr std::string_view kContentSecurityPolicy =
    "default-src 'none'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; "
    "connect-src 'self'; font-src 'none'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

}  // namespace mwd::web
