#include "web/page_command.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "web/utf8_text.hpp"

namespace mwd::web {

namespace {

using nlohmann::json;

constexpr std::int64_t kMaxId = (std::int64_t{1} << 53);  // exact in a JavaScript number

std::string number_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

}  // namespace

bool token_equal(std::string_view given, std::string_view expected) noexcept {
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  const std::size_t n = given.size() < expected.size() ? given.size() : expected.size();
  for (std::size_t i = 0; i < n; ++i)
    diff = static_cast<unsigned char>(diff |
                                      (static_cast<unsigned char>(given[i]) ^ static_cast<unsigned char>(expected[i])));
  return diff == 0 && !expected.empty();
}

PageCommand parse_page_command(std::string_view text, bool commands_enabled, std::string_view token) noexcept {
  PageCommand out;
  try {
    const json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object()) {
      out.error = "not a JSON object";
      return out;
    }
    const auto cmd = j.find("cmd");
    if (cmd == j.end() || !cmd->is_string()) {
      out.error = "a command needs \"cmd\" (\"survey\" or \"calibrate\")";
      return out;
    }
    out.cmd = cmd->get<std::string>();
    if (out.cmd != "survey" && out.cmd != "calibrate") {
      out.error = "unknown command (a page may send \"survey\" or \"calibrate\")";
      out.cmd.clear();
      return out;
    }
    if (const auto id = j.find("id"); id != j.end()) {
      if (!id->is_number_integer() || id->get<std::int64_t>() < -kMaxId || id->get<std::int64_t>() > kMaxId) {
        out.error = "\"id\" must be an integer";
        return out;
      }
      out.id = id->get<std::int64_t>();
    }
    std::string md_text = "none", force_text = "false", azimuth_text;
    std::string line = "{\"cmd\":\"" + out.cmd + "\"";
    for (const auto& [key, value] : j.items()) {
      if (key == "cmd" || key == "id") continue;
      if (key == "token") {
        if (!value.is_string()) {
          out.error = "\"token\" must be a string";
          return out;
        }
      } else if (out.cmd == "survey" && key == "md_m") {
        if (value.is_null()) continue;
        if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0.0 ||
            value.get<double>() > 20000.0) {
          out.error = "\"md_m\" must be a depth in metres, 0 to 20000";
          return out;
        }
        md_text = number_text(value.get<double>());
        line += ",\"md_m\":" + md_text;
      } else if (out.cmd == "survey" && key == "force") {
        if (!value.is_boolean()) {
          out.error = "\"force\" must be true or false";
          return out;
        }
        force_text = value.get<bool>() ? "true" : "false";
        line += ",\"force\":" + force_text;
      } else if (out.cmd == "calibrate" && key == "reference_azimuth_deg") {
        if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0.0 ||
            value.get<double>() >= 360.0) {
          out.error = "\"reference_azimuth_deg\" must be an azimuth, 0 to 360";
          return out;
        }
        azimuth_text = number_text(value.get<double>());
        line += ",\"reference_azimuth_deg\":" + azimuth_text;
      } else {
        const std::string_view shown = utf8_prefix(key, 40);
        out.error =
            "unknown member \"" + std::string(shown) + (shown.size() < key.size() ? "..." : "") + "\" in " + out.cmd;
        return out;
      }
    }
    if (out.cmd == "calibrate" && azimuth_text.empty()) {
      out.error = "calibrate needs \"reference_azimuth_deg\"";
      return out;
    }
    line += "}\n";
    out.summary = out.cmd == "survey" ? "survey md_m=" + md_text + " force=" + force_text
                                      : "calibrate reference_azimuth_deg=" + azimuth_text;
    out.outcome = PageCommand::Outcome::refused;
    if (!commands_enabled) {
      out.error = "commands are off in mwd-web's configuration ([commands] enabled)";
      return out;
    }
    const auto tok = j.find("token");
    if (tok == j.end() || tok->get<std::string>().empty()) {
      out.error = "a command needs the token (enter it on the page)";
      return out;
    }
    if (!token_equal(tok->get<std::string>(), token)) {
      out.error = "wrong token";
      return out;
    }
    out.outcome = PageCommand::Outcome::forward;
    out.line = std::move(line);
    out.error.clear();
    return out;
  } catch (const std::exception&) {
    PageCommand bad;
    bad.error = "not a valid command";
    return bad;
  }
}

}  // namespace mwd::web
