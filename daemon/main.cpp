// mwdd: the MWD survey service. Parses the command line and hands over.
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "daemon/base/config_reader.hpp"
#include "daemon/daemon.hpp"

namespace {
constexpr const char* kUsage =
    "usage: mwdd [--config FILE] [--check-config] [--version]\n"
    "  --config FILE    configuration (default /etc/mwdd/mwdd.toml)\n"
    "  --check-config   validate the configuration and exit (0 = valid)\n"
    "  --version        print the version and exit\n";
}

int main(int argc, char** argv) {
  std::string path = "/etc/mwdd/mwdd.toml";
  bool check_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc)
      path = argv[++i];
    else if (a == "--check-config")
      check_only = true;
    else if (a == "--version") {
      std::cout << "mwdd " << mwd::daemon::kRelease << '\n';
      return 0;
    } else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else {
      std::cerr << "mwdd: unknown argument '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  try {
    const mwd::daemon::DaemonConfig config = mwd::daemon::load_config_file(path);
    if (check_only) {
      std::cout << path << ": configuration is valid\n";
      if (!config.field.summary.empty()) std::cout << "  " << config.field.summary << '\n';
      if (!config.field.warning.empty()) std::cout << "  warning: reference field: " << config.field.warning << '\n';
      return 0;
    }
    return mwd::daemon::run_daemon(path, config);
  } catch (const mwd::daemon::ConfigError& e) {
    std::cerr << "mwdd: configuration error: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "<3>mwdd: cannot start: " << e.what() << '\n';
    return 1;
  }
}
