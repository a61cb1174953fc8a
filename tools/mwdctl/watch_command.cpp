#include "tools/mwdctl/watch_command.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <ostream>
#include <string>

#include "text/json_writer.hpp"
#include "tools/cli/cli_args.hpp"
#include "tools/mwdctl/display_client.hpp"

namespace mwd::tools {

namespace {

using nlohmann::json;
std::atomic<bool> g_interrupted{false};

double num(const json& j, const char* key, double fallback = 0.0) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}
std::string str(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}
bool flag(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_boolean() && it->get<bool>();
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// "QC ok", "QC FAIL: B -803 nT, dip -0.49 deg", or "QC: G only (no reference field)".
std::string qc_text(const json& survey) {
  const auto q = survey.find("qc");
  if (q == survey.end() || !q->is_object()) return "";
  const json flags = survey.value("flags", json::object());
  const auto err = [&](const char* key) { return num(*q, key); };
  std::string failed;
  const auto add = [&failed](const std::string& t) { failed += (failed.empty() ? "" : ", ") + t; };
  if (flag(flags, "qc_gravity")) add("G " + fmt("%+.4f g", err("g_err")));
  if (flag(flags, "qc_field")) add("B " + fmt("%+.0f nT", err("b_err")));
  if (flag(flags, "qc_dip")) add("dip " + fmt("%+.2f deg", err("dip_err")));
  if (!failed.empty()) return "QC FAIL: " + failed;
  const auto b = q->find("b_err");
  return b != q->end() && b->is_number() ? "QC ok" : "QC ok (G only: no reference field)";
}

std::string vector_event_text(const json& v) {
  const json solve = v.value("solve", json::object());
  const std::string bias = "(" + fmt("%.0f", num(solve, "bias_x")) + ", " + fmt("%.0f", num(solve, "bias_y")) + ", " +
                           fmt("%.0f", num(solve, "bias_z")) + ") nT";
  if (!flag(v, "accepted")) return "*** vector model NOT used: " + str(v, "reason") + " ***";
  return "*** VECTOR model: bias " + bias + " +-(" + fmt("%.0f", num(solve, "sigma_x")) + ", " +
         fmt("%.0f", num(solve, "sigma_y")) + ", " + fmt("%.0f", num(solve, "sigma_z")) + "), " +
         std::to_string(solve.value("stations", 0ULL)) + " station(s), this station's azimuth " +
         fmt("%.2f", num(solve, "azi")) + " +- " + fmt("%.2f", num(solve, "azi_sigma")) + " deg ***";
}

std::string station_event_text(const json& st) {
  const json s = st.value("survey", json::object());
  const std::string id = std::to_string(s.value("id", 0ULL));
  if (!flag(st, "logged")) return "*** SURVEY NOT LOGGED: " + str(st, "error") + " ***";
  std::string depth = s.contains("md_m") && s["md_m"].is_number() ? ", MD " + fmt("%.2f m", num(s, "md_m")) : "";
  const json qc = s.value("qc", json::object());
  return "*** SURVEY #" + id + " logged (" + str(s, "trigger") + depth + "): Inc " +
         fmt("%.2f", num(s, "inclination_deg")) + "  Azi " + fmt("%.2f", num(s, "azimuth_true_deg")) + " true (" +
         str(s, "model") + ")  QC " + (flag(qc, "pass") ? "ok" : "FAILED") + " ***";
}

std::string progress_bar(int filled, int sectors) {
  std::string bar = "[";
  for (int i = 0; i < sectors; ++i) bar += i < filled ? '#' : '.';
  return bar + "] " + std::to_string(filled) + "/" + std::to_string(sectors) + " sectors";
}

std::string status_text(const json& s) {
  const json link = s.value("link", json::object());
  // A replay must never pass for live data, on the rig display least of all.
  std::string t = s.value("mode", "live") == "replay" ? "REPLAY, NOT LIVE DATA - " : "";
  t += "link " + str(link, "state") + " (" + str(link, "device") + ")";
  if (!str(link, "error").empty()) t += " error: " + str(link, "error");
  t += ", frames " + std::to_string(s.value("frames", 0ULL)) + ", ring drops " +
       std::to_string(s.value("ring_drops", 0ULL)) + ", timeouts " + std::to_string(link.value("timeouts", 0ULL)) +
       ", CRC errors " + std::to_string(link.value("crc_errors", 0ULL)) + ", bus errors " +
       std::to_string(link.value("bus_errors", 0ULL)) + ", clients " + std::to_string(s.value("clients", 0ULL)) +
       " (dropped " + std::to_string(s.value("clients_dropped", 0ULL)) + ")";
  const json state = s.value("state", json::object());
  if (!state.value("writable", true))
    t += "; STATE DIRECTORY NOT WRITABLE: fit not saved, " + std::to_string(state.value("surveys_refused", 0ULL)) +
         " surveys refused (see the journal)";
  return t;
}

// The calibration in force (STATUS "calibration"): which, and where the
// temperature comes from.
std::string calibration_text(const json& s) {
  const auto c = s.find("calibration");
  if (c == s.end() || !c->is_object()) return "";
  std::string t = "calibration " + str(*c, "id");
  if (str(*c, "source") == "file")
    t += " (tool " + str(*c, "serial") + ", " + fmt("%.0f", num(*c, "min_c")) + ".." + fmt("%.0f", num(*c, "max_c")) +
         " degC, valid until " + str(*c, "valid_until") + ")";
  else
    t += " (mwdd.toml's offset, scale and axes: the same at every temperature)";
  const std::string source = str(*c, "temperature_source");
  if (source == "tool")
    t += ", tool at " + fmt("%.2f", num(*c, "temperature_c")) + " degC";
  else if (source == "reference" && str(*c, "source") == "file")
    t += ", no temperature from the tool: " + fmt("%.1f", num(*c, "reference_c")) + " degC assumed";
  if (flag(*c, "out_of_range")) t += " - OUTSIDE THE CALIBRATED RANGE";
  if (flag(*c, "expired")) t += " - EXPIRED";
  return t;
}

// The SURVEY's calibration flags as a line that cannot be missed, or "".
std::string calibration_alarm(const json& survey, const json& status) {
  const json flags = survey.value("flags", json::object());
  const json cal = status.is_object() ? status.value("calibration", json::object()) : json::object();
  std::string t;
  if (flag(flags, "calibration_temperature")) {
    const auto temp = survey.find("temp_c");
    t += "tool at " +
         (temp != survey.end() && temp->is_number() ? fmt("%.1f", temp->get<double>()) : std::string("?")) +
         " degC, outside the calibrated range";
    if (cal.contains("min_c"))
      t += " " + fmt("%.0f", num(cal, "min_c")) + ".." + fmt("%.0f", num(cal, "max_c")) + " degC";
  }
  if (flag(flags, "calibration_expired"))
    t += std::string(t.empty() ? "" : "; ") + "calibration EXPIRED" +
         (cal.contains("valid_until") ? " (valid until " + str(cal, "valid_until") + ")" : std::string());
  return t.empty() ? "" : "*** CALIBRATION: " + t + " ***";
}

struct View {
  json survey, sweep, fit, status;
  std::string release;
  bool tty = false;
  int drawn = 0;

  std::string correction_line() const {
    if (survey.is_null()) return "Correction: waiting for data";
    const json flags = survey.value("flags", json::object());
    if (str(survey, "model") == "vector")
      return "Correction: VECTOR model only (the polynomial is " +
             std::string(flag(flags, "no_fit") ? "not fitted yet" : "stale here") +
             "); rotate through a full turn to add it at this station";
    if (flag(flags, "no_fit")) return "Correction: NONE yet - rotate the tool through a full turn at this station";
    std::string ref;
    if (!fit.is_null()) {
      const json r = fit.value("reference", json::object());
      ref = ", reference " + str(r, "mode") + " " + fmt("%.2f deg", num(r, "azimuth"));
      if (str(r, "mode") == "sweep-mean")
        ref += " (sweep mean: the constant part of the error is NOT removed; give a known azimuth to remove it)";
    }
    const std::string id = survey.contains("fit_id") && survey["fit_id"].is_number()
                               ? "#" + std::to_string(survey["fit_id"].get<std::uint64_t>())
                               : "";
    if (flag(flags, "fit_stale"))
      return "Correction: fit " + id + " STALE - the tool has left the fit's station; rotate to refit" + ref;
    return "Correction: fit " + id + " ACTIVE" + ref;
  }

  std::vector<std::string> lines() const {
    std::vector<std::string> l;
    l.push_back("mwdd " + release + " - " +
                (status.is_null() ? std::string("waiting for status") : status_text(status)));
    if (!survey.is_null() && flag(survey, "valid")) {
      const json raw = survey.value("azi_raw", json::object());
      const json cmp = survey.value("azi", json::object());
      const json flags = survey.value("flags", json::object());
      std::string az = flag(flags, "azimuth_undefined")
                           ? std::string("Azimuth undefined (near vertical)")
                           : "Azimuth raw " + fmt("%7.2f", num(raw, "mag")) + "  compensated " +
                                 fmt("%7.2f", num(cmp, "mag")) + "  (true " + fmt("%.2f", num(cmp, "true")) +
                                 ", grid " + fmt("%.2f", num(cmp, "grid")) + ")";
      l.push_back("Inc " + fmt("%6.2f", num(survey, "inc")) + "   " + az + "   Toolface " +
                  fmt("%6.1f", num(survey, "toolface")) + " " + str(survey, "toolface_kind"));
      const auto vec = survey.find("azi_vec");
      // QC goes beside the vector-corrected field where that line is shown, else on the raw one.
      const bool vector_shown = vec != survey.end() && vec->is_object() && !flag(flags, "azimuth_undefined");
      if (vector_shown)
        l.push_back("Vector-corrected azimuth " + fmt("%7.2f", num(*vec, "mag")) + " (true " +
                    fmt("%.2f", num(*vec, "true")) + ")   B " + fmt("%.6g", num(survey, "b_vec")) + "   Dip " +
                    fmt("%.2f", num(survey, "dip_vec")) + "   " + qc_text(survey) +
                    "   correction: " + str(survey, "model"));
      l.push_back("G " + fmt("%.5f", num(survey, "g")) + "   B raw " + fmt("%.1f", num(survey, "b")) + "   Dip raw " +
                  fmt("%.2f", num(survey, "dip")) + (vector_shown ? "" : "   " + qc_text(survey)) + "   seq " +
                  std::to_string(survey.value("seq", 0ULL)));
    } else if (!survey.is_null()) {
      l.push_back("Frame rejected: " + str(survey, "reason"));
      l.push_back("");
    } else {
      l.push_back("waiting for frames");
      l.push_back("");
    }
    l.push_back("Sweep " + (sweep.is_null() ? std::string("(no progress yet)")
                                            : progress_bar(sweep.value("filled", 0), sweep.value("sectors", 12))));
    l.push_back(correction_line());
    if (const std::string a = survey.is_null() ? std::string() : calibration_alarm(survey, status); !a.empty())
      l.push_back(a);
    return l;
  }

  void draw(std::ostream& out) {
    const auto l = lines();
    if (tty) {
      if (drawn) out << "\033[" << drawn << "F";
      for (const auto& s : l) out << "\033[K" << s << '\n';
      drawn = static_cast<int>(l.size());
    } else {
      out << "---\n";
      for (const auto& s : l) out << s << '\n';
    }
    out.flush();
  }

  void event(std::ostream& out, const std::string& text) {
    if (tty && drawn) {
      out << "\033[" << drawn << "F\033[J";
      drawn = 0;
    }
    out << text << '\n';
  }
};

std::string fit_event_text(const json& f) {
  if (!flag(f, "accepted")) return "*** refit REFUSED: " + str(f, "reason") + " (the previous correction stays) ***";
  const json before = f.value("residual_before", json::object());
  const json after = f.value("residual_after", json::object());
  const json r = f.value("reference", json::object());
  // In vector mode the polynomial is fitted on top of the vector-corrected azimuth: its "before" is what
  // the vector model left, not the raw error.
  const std::string of = str(r, "mode") == "vector" ? " left by the vector model" : "";
  return "*** REFIT #" + std::to_string(f.value("fit_id", 0ULL)) + ": error" + of + " max " +
         fmt("%.2f", num(before, "max")) + " -> " + fmt("%.2f", num(after, "max")) + " deg (rms " +
         fmt("%.3f", num(after, "rms")) + "), reference " + str(r, "mode") + " " + fmt("%.2f", num(r, "azimuth")) +
         " deg, station I " + fmt("%.1f", num(f.value("station", json::object()), "inc")) + " A " +
         fmt("%.1f", num(f.value("station", json::object()), "azi")) + " ***";
}

}  // namespace

int watch_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  static constexpr const char* kUsage = "usage: mwdctl watch [--socket PATH] [--rate HZ] [--duration S] [--plain]\n";
  std::string socket = kDefaultDisplaySocket;
  double rate = 5.0, duration = 0.0;
  bool plain = false;
  try {
    ArgCursor a(argc, argv);
    while (!a.done()) {
      const std::string_view o = a.next();
      if (o == "--socket")
        socket = a.value(o);
      else if (o == "--rate")
        rate = a.number(o);
      else if (o == "--duration")
        duration = a.number(o);
      else if (o == "--plain")
        plain = true;
      else if (o == "-h" || o == "--help") {
        out << kUsage;
        return 0;
      } else
        throw UsageError("unknown option '" + std::string(o) + "'");
    }
    if (rate <= 0 || rate > 1000) throw UsageError("--rate must be in (0, 1000]");
  } catch (const UsageError& e) {
    err << "mwdctl watch: " << e.what() << '\n' << kUsage;
    return 2;
  }
  std::signal(SIGINT, [](int) { g_interrupted = true; });
  std::signal(SIGTERM, [](int) { g_interrupted = true; });
  try {
    DisplayClient c(socket);
    std::string watch;
    text::JsonWriter w(watch);
    w.begin().field("cmd", "watch").exact_field("rate_hz", rate).end().finish();
    c.send_line(watch);
    View v;
    v.tty = !plain && ::isatty(STDOUT_FILENO);
    const auto start = std::chrono::steady_clock::now();
    auto last_draw = start - std::chrono::seconds(10);
    const auto draw_gap = v.tty ? std::chrono::milliseconds(100) : std::chrono::milliseconds(1000);
    while (!g_interrupted) {
      if (duration > 0 && std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(duration)) break;
      const auto msg = c.next(std::chrono::milliseconds(200));
      if (!msg) continue;
      const std::string cls = str(*msg, "class");
      if (cls == "VERSION")
        v.release = str(*msg, "release");
      else if (cls == "SURVEY")
        v.survey = *msg;
      else if (cls == "SWEEP") {
        v.sweep = *msg;
        const std::string ev = str(*msg, "event");
        if (ev.rfind("restarted", 0) == 0) v.event(out, "sweep " + ev);
      } else if (cls == "STATUS")
        v.status = *msg;
      else if (cls == "FIT") {
        if (flag(*msg, "accepted")) v.fit = *msg;
        v.event(out, fit_event_text(*msg));
      } else if (cls == "VECTOR")
        v.event(out, vector_event_text(*msg));
      else if (cls == "STATION")
        v.event(out, station_event_text(*msg));
      else if (cls == "ERROR")
        v.event(out, "mwdd error: " + str(*msg, "message") + " " + str(*msg, "detail"));
      if (std::chrono::steady_clock::now() - last_draw >= draw_gap) {
        v.draw(out);
        last_draw = std::chrono::steady_clock::now();
      }
    }
    v.draw(out);
    return 0;
  } catch (const DisplayClientError& e) {
    err << "mwdctl watch: " << e.what() << '\n';
    return 1;
  }
}

int status_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  static constexpr const char* kUsage = "usage: mwdctl status [--socket PATH] [--json]\n";
  std::string socket = kDefaultDisplaySocket;
  bool as_json = false;
  try {
    ArgCursor a(argc, argv);
    while (!a.done()) {
      const std::string_view o = a.next();
      if (o == "--socket")
        socket = a.value(o);
      else if (o == "--json")
        as_json = true;
      else if (o == "-h" || o == "--help") {
        out << kUsage;
        return 0;
      } else
        throw UsageError("unknown option '" + std::string(o) + "'");
    }
  } catch (const UsageError& e) {
    err << "mwdctl status: " << e.what() << '\n' << kUsage;
    return 2;
  }
  try {
    DisplayClient c(socket);
    c.send_line("{\"cmd\":\"status\"}");
    std::string release;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (std::chrono::steady_clock::now() < deadline) {
      const auto msg = c.next(std::chrono::milliseconds(500));
      if (!msg) continue;
      const std::string cls = str(*msg, "class");
      if (cls == "VERSION") release = str(*msg, "release");
      if (cls != "STATUS") continue;
      if (as_json) {
        out << msg->dump() << '\n';
        return 0;
      }
      out << "mwdd " << release << ", up " << fmt("%.0f", num(*msg, "uptime_s")) << " s\n"
          << status_text(*msg) << '\n'
          << "fits " << msg->value("fits", 0ULL) << " (refused " << msg->value("fits_refused", 0ULL) << "), "
          << (flag(*msg, "has_fit") ? (flag(*msg, "fit_stale") ? "correction STALE" : "correction active")
                                    : "no correction yet")
          << ", sweep " << progress_bar(msg->value("sectors_filled", 0), msg->value("sectors", 12)) << '\n';
      if (const std::string cal_line = calibration_text(*msg); !cal_line.empty()) out << cal_line << '\n';
      return 0;
    }
    err << "mwdctl status: no STATUS from mwdd within 5 s\n";
    return 1;
  } catch (const DisplayClientError& e) {
    err << "mwdctl status: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace mwd::tools
