#include "daemon/display_command.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace mwd::daemon {

namespace {
ParsedCommand refuse(std::string why) {
  ParsedCommand p;
  p.error = std::move(why);
  return p;
}
}  // namespace

ParsedCommand parse_display_command(std::string_view line) noexcept {
  try {
    const auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) return refuse("not valid JSON");
    if (!j.is_object()) return refuse("a command must be a JSON object");
    const auto cmd = j.find("cmd");
    if (cmd == j.end() || !cmd->is_string()) return refuse("missing \"cmd\" string");
    const auto& name = cmd->get_ref<const std::string&>();
    ParsedCommand p;
    p.ok = true;
    if (name == "status") {
      p.command.kind = DisplayCommand::Kind::status;
    } else if (name == "watch") {
      p.command.kind = DisplayCommand::Kind::watch;
      const auto r = j.find("rate_hz");
      if (r != j.end()) {
        if (!r->is_number()) return refuse("watch: \"rate_hz\" must be a number");
        const double v = r->get<double>();
        if (!std::isfinite(v) || v < 0.0 || v > 1e6) return refuse("watch: \"rate_hz\" must be between 0 and 1e6");
        p.command.rate_hz = v;
      }
    } else if (name == "calibrate") {
      p.command.kind = DisplayCommand::Kind::calibrate;
      const auto r = j.find("reference_azimuth_deg");
      if (r == j.end() || !r->is_number()) return refuse("calibrate: \"reference_azimuth_deg\" (a number) is required");
      const double v = r->get<double>();
      if (!std::isfinite(v) || v < -360.0 || v > 720.0)
        return refuse("calibrate: \"reference_azimuth_deg\" must be an azimuth in degrees");
      p.command.reference_azimuth_deg = v;
    } else if (name == "survey") {
      // A station survey now, averaged over the last few frames; the depth is optional.
      p.command.kind = DisplayCommand::Kind::survey;
      const auto r = j.find("md_m");
      if (r != j.end() && !r->is_null()) {
        if (!r->is_number()) return refuse("survey: \"md_m\" must be a number (measured depth in metres)");
        const double v = r->get<double>();
        if (!std::isfinite(v) || v < 0.0 || v > 50000.0)
          return refuse("survey: \"md_m\" must be a measured depth between 0 and 50000 m");
        p.command.md_m = v;
      }
      const auto f = j.find("force");
      if (f != j.end()) {
        if (!f->is_boolean()) return refuse("survey: \"force\" must be true or false");
        p.command.force = f->get<bool>();
      }
    } else if (name == "state") {
      p.command.kind = DisplayCommand::Kind::state;
    } else if (name == "surveys") {
      p.command.kind = DisplayCommand::Kind::surveys;
      const auto s = j.find("since");
      if (s != j.end()) {
        if (!s->is_number_unsigned() && !(s->is_number_integer() && s->get<std::int64_t>() >= 0))
          return refuse("surveys: \"since\" must be a survey id (a whole number, 0 for all)");
        p.command.since = s->get<std::uint64_t>();
      }
      const auto l = j.find("limit");
      if (l != j.end()) {
        if (!l->is_number_integer() || l->get<std::int64_t>() < 1 ||
            l->get<std::int64_t>() > static_cast<std::int64_t>(DisplayCommand::kMaxSurveyLimit))
          return refuse("surveys: \"limit\" must be a whole number from 1 to " +
                        std::to_string(DisplayCommand::kMaxSurveyLimit));
        p.command.limit = l->get<std::uint64_t>();
      }
    } else if (name == "average") {
      p.command.kind = DisplayCommand::Kind::average;
      const auto s = j.find("seconds");
      if (s == j.end() || !s->is_number()) return refuse("average: \"seconds\" (a number) is required");
      const double v = s->get<double>();
      if (!std::isfinite(v) || v < 0.1 || v > DisplayCommand::kMaxAverageSeconds)
        return refuse("average: \"seconds\" must be between 0.1 and 600");
      p.command.seconds = v;
      if (const auto id = j.find("id"); id != j.end()) {
        if (!id->is_number_unsigned()) return refuse("average: \"id\" must be a whole number >= 0");
        p.command.request_id = id->get<std::uint64_t>();
      }
    } else {
      return refuse("unknown command \"" + name.substr(0, 64) + "\"");
    }
    return p;
  } catch (const std::exception& e) {
    return refuse(std::string("command rejected: ") + e.what());
  }
}

}  // namespace mwd::daemon
