// mwdctl: the MWD engineer's command-line tool for mwdd.
#include <cstring>
#include <iostream>

#include "tools/mwdctl/calibrate_tool_command.hpp"
#include "tools/mwdctl/field_command.hpp"
#include "tools/mwdctl/fit_command.hpp"
#include "tools/mwdctl/record_import_command.hpp"
#include "tools/mwdctl/replay_command.hpp"
#include "tools/mwdctl/stand_capture_command.hpp"
#include "tools/mwdctl/survey_request_command.hpp"
#include "tools/mwdctl/surveys_command.hpp"
#include "tools/mwdctl/uplink_watch_command.hpp"
#include "tools/mwdctl/vector_command.hpp"
#include "tools/mwdctl/watch_command.hpp"

namespace {
constexpr const char* kUsage =
    "usage: mwdctl COMMAND [ARGS]   (mwdctl COMMAND --help for its options; mwdctl --version)\n"
    "commands:\n"
    "  fit FILE.csv   fit the error polynomial to a rotation sweep (mwdctl fit --help)\n"
    "  watch          live view of mwdd: surveys, sweep progress, refits, staleness\n"
    "  status         one status report from mwdd\n"
    "  vector FILE.csv  fit a tool-fixed magnetic bias to rotation sweeps (mwdctl vector --help)\n"
    "  field          WMM2025 reference field and grid convergence at a site (mwdctl field --help)\n"
    "  surveys        the station surveys in mwdd's survey log, as a table or CSV (mwdctl surveys --help)\n"
    "  survey         take a station survey now, optionally with its depth (mwdctl survey --help)\n"
    "  replay FILE... run a recording through mwdd's processing again (mwdctl replay --help)\n"
    "  record-import  a recording from a candump -L log or a CSV of raw samples (mwdctl record-import --help)\n"
    "  uplink-watch   every rig on an MQTT broker fed by mwd-uplink, one row each (mwdctl uplink-watch --help)\n"
    "  calibrate-tool STAND.csv  a tool's sensor calibration from a stand run; apply CAL RAW.csv checks one\n"
    "                 (mwdctl calibrate-tool --help)\n"
    "  stand-capture  record a calibration-stand run through mwdd, position by position\n"
    "                 (mwdctl stand-capture --help)\n";
}

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help")) {
    (argc < 2 ? std::cerr : std::cout) << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string_view command = argv[1];
  if (command == "--version") {
    std::cout << "mwdctl " << MWD_RELEASE << '\n';
    return 0;
  }
  if (command == "fit") return mwd::tools::fit_main(argc - 2, argv + 2, std::cout, std::cerr);
  if (command == "watch") return mwd::tools::watch_main(argc - 2, argv + 2, std::cout, std::cerr);
  if (command == "vector") return mwd::tools::vector_main(argc - 2, argv + 2, std::cout, std::cerr);
  if (command == "field") return mwd::tools::field_main(argc - 2, argv + 2, std::cout, std::cerr);
  if (command == "surveys") return mwd::tools::surveys_main(argc - 2, argv + 2, std::cout, std::cerr);
  if (command == "survey") return mwd::tools::survey_request_main(argc - 2, argv + 2, std::cout, std::cerr);
  if (command == "replay") return mwd::tools::replay_main(argc - 2, argv + 2, std::cout, std::cerr);
  if (command == "record-import") return mwd::tools::record_import_main(argc - 2, argv + 2, std::cout, std::cerr);
  if (command == "uplink-watch") return mwd::tools::uplink_watch_main(argc - 2, argv + 2, std::cout, std::cerr);
  if (command == "stand-capture")
    return mwd::tools::stand_capture_main(argc - 2, argv + 2, std::cin, std::cout, std::cerr);
  if (command == "calibrate-tool") return mwd::tools::calibrate_tool_main(argc - 2, argv + 2, std::cout, std::cerr);
  if (command == "status") return mwd::tools::status_main(argc - 2, argv + 2, std::cout, std::cerr);
  std::cerr << "mwdctl: unknown command '" << command << "'\n" << kUsage;
  return 2;
}
