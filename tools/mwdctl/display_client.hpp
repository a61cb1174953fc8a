// A client of mwdd's display socket: connects and yields one parsed JSON
// object per line. Used by `mwdctl watch` and `mwdctl status`.
#pragma once

#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

namespace mwd::tools {

inline constexpr const char* kDefaultDisplaySocket = "/run/mwdd/display.sock";

class DisplayClientError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DisplayClient {
 public:
  explicit DisplayClient(const std::string& socket_path);  // throws DisplayClientError
  ~DisplayClient();
  DisplayClient(const DisplayClient&) = delete;
  DisplayClient& operator=(const DisplayClient&) = delete;

  void send_line(const std::string& json);  // appends '\n'
  // The next object, or nullopt on timeout. Throws DisplayClientError when
  // the daemon closes the connection. Lines that are not JSON objects are skipped.
  std::optional<nlohmann::json> next(std::chrono::milliseconds timeout);

 private:
  int fd_ = -1;
  std::string buf_;
};

}  // namespace mwd::tools
