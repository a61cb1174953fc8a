#include "tools/mwd-sim/rtu/rtu_sim_options.hpp"

#include <stdexcept>

#include "tools/cli/cli_args.hpp"

namespace mwd::sim {

namespace {

SilenceWindow parse_silence(mwd::tools::ArgCursor& a, std::string_view option) {
  const std::string v(a.value(option));
  const std::size_t colon = v.find(':');
  if (colon == std::string::npos) throw mwd::tools::UsageError("--silence needs START:SECONDS, got '" + v + "'");
  // Reuse the cursor's strict number parsing on the two halves.
  std::string start = v.substr(0, colon), length = v.substr(colon + 1);
  char* parts[] = {start.data(), length.data()};
  mwd::tools::ArgCursor halves(2, parts);
  SilenceWindow w{halves.number(option), halves.number(option)};
  if (w.start_s < 0.0 || w.duration_s <= 0.0)
    throw mwd::tools::UsageError("--silence: START must be >= 0 and SECONDS > 0");
  return w;
}

}  // namespace

RtuSimOptions parse_rtu_sim_options(const std::vector<std::string>& args) {
  RtuSimOptions o;
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  argv.reserve(copy.size());
  for (std::string& s : copy) argv.push_back(s.data());
  try {
    mwd::tools::ArgCursor a(static_cast<int>(argv.size()), argv.data());
    while (!a.done()) {
      const std::string_view opt = a.next();
      if (opt == "--pty")
        o.pty_link = a.value(opt);
      else if (opt == "--device")
        o.device = a.value(opt);
      else if (opt == "--baud")
        o.baud = a.integer(opt, 1200, 4000000);
      else if (opt == "--parity") {
        const std::string_view p = a.value(opt);
        if (p != "N" && p != "E" && p != "O") throw mwd::tools::UsageError("--parity must be N, E or O");
        o.parity = p[0];
      } else if (opt == "--stop-bits")
        o.stop_bits = a.integer(opt, 1, 2);
      else if (opt == "--slave")
        o.slave_id = a.integer(opt, 1, 247);
      else if (opt == "--address")
        o.register_address = a.integer(opt, 0, 65536 - 8);
      else if (opt == "--corrupt-crc-every")
        o.faults.corrupt_crc_every = a.integer(opt, 0, 1000000);
      else if (opt == "--noise-every")
        o.faults.noise_every = a.integer(opt, 0, 1000000);
      else if (opt == "--noise-bytes")
        o.faults.noise_bytes = a.integer(opt, 1, 64);
      else if (opt == "--exception-every")
        o.faults.exception_every = a.integer(opt, 0, 1000000);
      else if (opt == "--exception-code")
        o.faults.exception_code = a.integer(opt, 1, 11);
      else if (opt == "--silence")
        o.faults.silences.push_back(parse_silence(a, opt));
      else if (opt == "--reopen") {
        const double t = a.number(opt);
        if (t < 0.0) throw mwd::tools::UsageError("--reopen must be >= 0");
        o.faults.reopen_at_s.push_back(t);
      } else if (opt == "--reopen-gap") {
        o.faults.reopen_gap_s = a.number(opt);
        if (o.faults.reopen_gap_s < 0.0) throw mwd::tools::UsageError("--reopen-gap must be >= 0");
      } else {
        throw mwd::tools::UsageError("unknown option '" + std::string(opt) + "'\n" + kRtuSimUsage);
      }
    }
  } catch (const mwd::tools::UsageError& e) {
    throw std::invalid_argument(e.what());
  }
  if (o.pty_link.empty() == o.device.empty())
    throw std::invalid_argument(std::string("give one of --pty LINK or --device DEV\n") + kRtuSimUsage);
  return o;
}

}  // namespace mwd::sim
