#include "tools/mwdctl/survey_request_command.hpp"

#include <chrono>
#include <cmath>
#include <ostream>
#include <string>

#include "survey_log/survey_record.hpp"
#include "text/json_writer.hpp"
#include "tools/cli/cli_args.hpp"
#include "tools/mwdctl/display_client.hpp"
#include "tools/mwdctl/surveys_command.hpp"

namespace mwd::tools {

namespace {
constexpr const char* kUsage =
    "usage: mwdctl survey [--md METRES] [--force] [--socket PATH] [--json] [--timeout S]\n"
    "  Takes a station survey now (mwdd averages the last few frames), waits until mwdd has\n"
    "  written it to the survey log, and prints it. mwdd refuses while the tool is moving\n"
    "  (rotating, or G not steady); --force surveys anyway, and QC then says what is wrong.\n"
    "  --md       measured depth of the survey, metres (sent to the data recorder as WITS 0708)\n"
    "  --json     print mwdd's STATION line as it came\n"
    "  exit: 0 logged, 1 refused, not logged or no answer, 2 usage\n";
}  // namespace

int survey_request_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  std::string socket = kDefaultDisplaySocket;
  double md = std::nan("");
  double timeout_s = 15.0;
  bool force = false, as_json = false;
  try {
    ArgCursor a(argc, argv);
    while (!a.done()) {
      const std::string_view o = a.next();
      if (o == "--md")
        md = a.number(o);
      else if (o == "--force")
        force = true;
      else if (o == "--socket")
        socket = a.value(o);
      else if (o == "--json")
        as_json = true;
      else if (o == "--timeout")
        timeout_s = a.number(o);
      else if (o == "-h" || o == "--help") {
        out << kUsage;
        return 0;
      } else
        throw UsageError("unknown option '" + std::string(o) + "'");
    }
    if (!std::isnan(md) && !(md >= 0.0 && md <= 50000.0)) throw UsageError("--md must be between 0 and 50000 m");
    if (!(timeout_s > 0.0 && timeout_s <= 600.0)) throw UsageError("--timeout must be in (0, 600] s");
  } catch (const UsageError& e) {
    err << "mwdctl survey: " << e.what() << '\n' << kUsage;
    return 2;
  }
  try {
    DisplayClient c(socket);
    std::string cmd;
    text::JsonWriter w(cmd);
    w.begin().field("cmd", "survey");
    if (!std::isnan(md)) w.field("md_m", md, 3);
    if (force) w.field("force", true);
    w.end().finish();
    c.send_line(cmd);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    bool requested = false;
    while (std::chrono::steady_clock::now() < deadline) {
      const auto msg = c.next(std::chrono::milliseconds(200));
      if (!msg) continue;
      const std::string cls = msg->value("class", "");
      if (cls == "ERROR") {
        err << "mwdctl survey: mwdd: " << msg->value("message", "") << '\n';
        return 1;
      }
      if (cls == "SURVEY_REQUEST") requested = true;
      // A still survey may be logged meanwhile; ours is the next command survey.
      if (cls != "STATION" || !requested) continue;
      const auto& s = (*msg)["survey"];
      if (s.value("trigger", "") != "command") continue;
      if (as_json) {
        out << msg->dump() << '\n';
      } else {
        // The object as received: its bytes are no longer the log's, so no CRC to check.
        const auto parsed = survey_log::parse_survey_object(s);
        if (parsed.survey)
          print_surveys_table(out, {*parsed.survey});
        else
          out << s.dump() << '\n';
      }
      if (!msg->value("logged", false)) {
        err << "mwdctl survey: the survey was NOT logged: " << msg->value("error", "") << '\n';
        return 1;
      }
      return 0;
    }
    err << "mwdctl survey: no survey from mwdd within " << timeout_s << " s (is the tool link up?)\n";
    return 1;
  } catch (const DisplayClientError& e) {
    err << "mwdctl survey: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace mwd::tools
