// mwd-uplink: mwdd's surveys, fits, QC and live values to an MQTT broker,
// with store-and-forward (docs/uplink.md).
#include <netdb.h>
#include <signal.h>
#include <sys/socket.h>

#include <set>

#include <csignal>
#include <exception>
#include <iostream>
#include <string>

#include "daemon/base/log.hpp"
#include "uplink/uplink_config.hpp"
#include "uplink/uplink_service.hpp"
#include "uplink/worker_supervisor.hpp"

namespace {

constexpr const char* kUsage =
    "usage: mwd-uplink [--config FILE] [--check-config] [--ip-allow] [--version]\n"
    "  publishes mwdd's surveys to an MQTT broker (default configuration /etc/mwd-uplink/mwd-uplink.toml;\n"
    "  docs/uplink.md). --check-config: validate the file, the TLS files and the password file, and exit\n"
    "  (0 good, 1 not). --ip-allow: print the systemd drop-in that lets the service reach [broker] host\n"
    "  (IPAddressAllow= with its addresses; mwd-uplink.service allows only localhost).\n";

// The broker's addresses as IPAddressAllow= takes them (resolved now: a
// broker that moves needs the drop-in made again).
int print_ip_allow(const mwd::uplink::UplinkConfig& c) {
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const int rc = ::getaddrinfo(c.host.c_str(), nullptr, &hints, &res);
  if (rc != 0) {
    std::cerr << "mwd-uplink: cannot resolve [broker] host " << c.host << ": " << ::gai_strerror(rc) << '\n';
    return 1;
  }
  std::set<std::string> addrs;
  for (addrinfo* a = res; a; a = a->ai_next) {
    char host[NI_MAXHOST];
    if (::getnameinfo(a->ai_addr, a->ai_addrlen, host, sizeof host, nullptr, 0, NI_NUMERICHOST) == 0)
      addrs.insert(host);
  }
  ::freeaddrinfo(res);
  std::cout << "# mwd-uplink.service may reach the MQTT broker " << c.host << " (from " << c.source << ")\n"
            << "[Service]\nIPAddressAllow=";
  bool first = true;
  for (const auto& a : addrs) {
    std::cout << (first ? "" : " ") << a;
    first = false;
  }
  std::cout << '\n';
  return 0;
}

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

}  // namespace

int main(int argc, char** argv) {
  std::string path = mwd::uplink::kDefaultConfigPath;
  bool check = false;
  bool ip_allow = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc)
      path = argv[++i];
    else if (a == "--check-config")
      check = true;
    else if (a == "--ip-allow")
      ip_allow = true;
    else if (a == "--version") {
      std::cout << "mwd-uplink " MWD_RELEASE "\n";
      return 0;
    } else if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      return 0;
    } else {
      std::cerr << "mwd-uplink: unknown argument '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  try {
    const mwd::uplink::UplinkConfig config = mwd::uplink::load_uplink_config_file(path);
    mwd::daemon::log::set_min_level(config.log_level);
    if (ip_allow) return print_ip_allow(config);
    if (check) {
      std::cout << path << ": ok\n";
      return 0;
    }
    signal(SIGPIPE, SIG_IGN);
    // The work runs in a child that is started again if the MQTT library
    // aborts on a hostile broker's packet (uplink/worker_supervisor.hpp).
    return mwd::uplink::run_supervised(
        [&config] {
          struct sigaction sa {};
          sa.sa_handler = on_signal;
          sigemptyset(&sa.sa_mask);
          sigaction(SIGTERM, &sa, nullptr);
          sigaction(SIGINT, &sa, nullptr);
          try {
            mwd::uplink::UplinkService service(config);
            return service.run(g_stop);
          } catch (const std::exception& e) {
            std::cerr << "mwd-uplink: " << e.what() << '\n';
            return 1;
          }
        },
        config.reconnect_min_s, config.reconnect_max_s);
  } catch (const std::exception& e) {
    std::cerr << "mwd-uplink: " << e.what() << '\n';
    return 1;
  }
}
