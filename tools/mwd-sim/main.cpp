// mwd-sim: a simulated downhole MWD tool on CAN or Modbus-RTU, for demos
// and tests that have no hardware.
#include <signal.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/cli/cli_args.hpp"
#include "tools/mwd-sim/sim_options.hpp"

namespace mwd::sim {
std::atomic<bool> g_stop{false};
}

namespace {

constexpr const char* kUsage =
    "usage: mwd-sim can --interface IF [--node N] [--fd] ...\n"
    "       mwd-sim rtu (--pty LINK | --device DEV) [--baud B] [--slave ID] ...\n"
    "tool model (all links):\n"
    "  --scenario NAME        demo (default), paper-exp2, multi-station, well\n"
    "                         (well: the multi-station stations, each rotated 20 s then still 15 s)\n"
    "  --inclination DEG      true inclination (single station; replaces the scenario's stations)\n"
    "  --azimuth DEG          true magnetic azimuth (single station)\n"
    "  --rpm R                rotation speed; 0 = stepped toolface\n"
    "  --step-deg D --step-dwell S   stepped toolface increment and time per step\n"
    "  --field-nt B --dip DEG Earth field\n"
    "  --bias BX,BY,BZ        tool-fixed magnetic bias, nT, tool frame\n"
    "  --noise-g S --noise-nt S      per-axis sensor noise (sigma)\n"
    "  --counts-per-g C --counts-per-nt C   integer scale of the counts sent\n"
    "  --seed N               noise seed\n"
    "  --temperature C[,RAMP,END]  the tool's temperature: C degC, rising RAMP degC a minute\n"
    "                         up to END (sent as Modbus register 8 / the TPDOs' 8th bytes)\n"
    "  --sensor-errors NAME   none (default) or typical: the sensors' own bias, scale,\n"
    "                         misalignment and temperature drift (docs/calibration.md)\n"
    "  --station-seconds S    time at each station of a multi-station scenario\n"
    "  --still-seconds S      the last S seconds at each station are still (no rotation,\n"
    "                         toolface frozen, noise kept), as for a station survey; 0 = none.\n"
    "                         A station held forever has no end, so no still period\n"
    "  --duration S           stop after S seconds (default: run until SIGINT/SIGTERM)\n"
    "  --truth-log FILE       write every sample sent, with its truth, as CSV\n"
    "  --stand FILE           stand mode: hold the tool still at the position FILE gives,\n"
    "                         one line INC AZI TF TEMP_C, re-read whenever it changes\n"
    "                         (a calibration stand; docs/calibration.md)\n";

void on_signal(int) { mwd::sim::g_stop = true; }

Eigen::Vector3d parse_vector(std::string_view option, std::string_view v) {
  Eigen::Vector3d out;
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = v.find(',', start);
    if ((i < 2) != (comma != std::string_view::npos))
      throw mwd::tools::UsageError(std::string(option) + " needs three comma-separated numbers");
    const std::string part(v.substr(start, comma == std::string_view::npos ? v.npos : comma - start));
    char* end = nullptr;
    out[i] = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0') throw mwd::tools::UsageError(std::string(option) + ": bad number '" + part + "'");
    start = comma + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd::sim;
  using mwd::tools::UsageError;
  if (argc < 2 || std::string_view(argv[1]) == "--help" || std::string_view(argv[1]) == "-h") {
    (argc < 2 ? std::cerr : std::cout) << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string link = argv[1];
  SimOptions opt;
  std::vector<std::string> link_args;
  try {
    // The scenario is the base; other options refine it, in any order.
    std::string scenario_name = "demo";
    for (int i = 2; i + 1 < argc; ++i)
      if (std::string_view(argv[i]) == "--scenario") scenario_name = argv[i + 1];
    opt.model = scenario(scenario_name);
    bool single_station = false;
    std::optional<std::string> sensor_errors;
    double station_seconds = 0.0;
    std::optional<double> still_seconds;
    SimStation station = opt.model.stations.front();
    mwd::tools::ArgCursor a(argc - 2, argv + 2);
    while (!a.done()) {
      const std::string_view o = a.next();
      if (o == "--scenario")
        a.value(o);
      else if (o == "--inclination") {
        station.inclination_deg = a.number(o);
        single_station = true;
      } else if (o == "--azimuth") {
        station.azimuth_deg = a.number(o);
        single_station = true;
      } else if (o == "--rpm")
        opt.model.rpm = a.number(o);
      else if (o == "--step-deg")
        opt.model.step_deg = a.number(o);
      else if (o == "--step-dwell")
        opt.model.step_dwell_s = a.number(o);
      else if (o == "--field-nt")
        opt.model.field.total = a.number(o);
      else if (o == "--dip")
        opt.model.field.dip_deg = a.number(o);
      else if (o == "--bias")
        opt.model.interference.bias = parse_vector(o, a.value(o));
      else if (o == "--noise-g")
        opt.model.gravity_noise_g = a.number(o);
      else if (o == "--noise-nt")
        opt.model.field_noise_nt = a.number(o);
      else if (o == "--counts-per-g")
        opt.model.counts_per_g = a.number(o);
      else if (o == "--counts-per-nt")
        opt.model.counts_per_nt = a.number(o);
      else if (o == "--temperature") {
        const std::string v(a.value(o));
        if (v.find(',') == std::string::npos) {
          char* end = nullptr;
          const double c = std::strtod(v.c_str(), &end);
          if (v.empty() || *end != '\0') throw UsageError("--temperature: bad number '" + v + "'");
          opt.model.temperature = SimTemperature{c, 0.0, c};
        } else {
          const Eigen::Vector3d t = parse_vector(o, v);
          opt.model.temperature = SimTemperature{t[0], t[1], t[2]};
        }
      } else if (o == "--sensor-errors") {
        sensor_errors = std::string(a.value(o));  // applied last: the errors are in counts of the final scale
      } else if (o == "--seed")
        opt.model.seed = static_cast<std::uint32_t>(a.integer(o, 0, 2147483647));
      else if (o == "--duration")
        opt.duration_s = a.number(o);
      else if (o == "--station-seconds")
        station_seconds = a.number(o);
      else if (o == "--still-seconds")
        still_seconds = a.number(o);
      else if (o == "--truth-log")
        opt.truth_log = a.value(o);
      else if (o == "--stand")
        opt.stand_file = a.value(o);
      else
        link_args.emplace_back(o);  // the link runner parses the rest
    }
    if (sensor_errors) {
      try {
        apply_sensor_errors(*sensor_errors, opt.model);
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      }
    }
    if (single_station) {
      station.duration_s = 0.0;
      opt.model.stations = {station};
    }
    // Every station gets the time; the last one only if it has an end at all
    // (multi-station holds its last station forever, well ends it and then stays still).
    if (station_seconds > 0.0)
      for (std::size_t i = 0; i < opt.model.stations.size(); ++i)
        if (i + 1 < opt.model.stations.size() || opt.model.stations[i].duration_s > 0.0)
          opt.model.stations[i].duration_s = station_seconds;
    if (still_seconds) {
      if (!(*still_seconds >= 0.0)) throw UsageError("--still-seconds must be >= 0");
      bool any_ends = false;
      for (SimStation& s : opt.model.stations) {
        s.still_s = *still_seconds;
        if (s.duration_s > 0.0) {
          any_ends = true;
          if (s.still_s > s.duration_s) throw UsageError("--still-seconds must not exceed the time at each station");
        }
      }
      if (*still_seconds > 0.0 && !any_ends)
        throw UsageError(
            "--still-seconds: no station has an end to be still at "
            "(use --station-seconds, or the multi-station or well scenario)");
    }
    opt.model.validate();
    if (opt.duration_s < 0.0) throw UsageError("--duration must be >= 0");
  } catch (const std::exception& e) {
    std::cerr << "mwd-sim: " << e.what() << '\n';
    return 2;
  }

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  try {
    if (link == "can") return run_can_tool(opt, link_args);
    if (link == "rtu") return run_rtu_tool(opt, link_args);
    std::cerr << "mwd-sim: unknown link '" << link << "' (can or rtu)\n" << kUsage;
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "mwd-sim " << link << ": " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mwd-sim " << link << ": " << e.what() << '\n';
    return 1;
  }
}
