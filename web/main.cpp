// mwd-web: the rig-floor display, a web page fed from mwdd's display socket.
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "daemon/base/config_reader.hpp"
#include "daemon/base/log.hpp"
#include "web/web_config.hpp"
#include "web/web_server.hpp"

namespace {
constexpr const char* kUsage =
    "usage: mwd-web [--config FILE] [--check-config] [--version]\n"
    "  serves the rig-floor display page for mwdd (default configuration /etc/mwd-web/mwd-web.toml;\n"
    "  docs/mwd-web.md). --check-config: validate the file and exit (0 good, 1 not).\n";
}

int main(int argc, char** argv) {
  std::string path = mwd::web::kDefaultConfigPath;
  bool check = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc)
      path = argv[++i];
    else if (a == "--check-config")
      check = true;
    else if (a == "--version") {
      std::cout << "mwd-web " MWD_RELEASE "\n";
      return 0;
    } else if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      return 0;
    } else {
      std::cerr << "mwd-web: unknown argument '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  try {
    const mwd::web::WebConfig config = mwd::web::load_web_config_file(path);
    mwd::daemon::log::set_min_level(config.log_level);
    if (check) {
      std::cout << path << ": ok\n";
      return 0;
    }
    return mwd::web::run_web_server(config);
  } catch (const std::exception& e) {
    std::cerr << "mwd-web: " << e.what() << '\n';
    return 1;
  }
}
