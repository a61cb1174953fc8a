// mwd-sim rtu's own options: where to serve (a pty it creates, or a serial
// device), the line settings, and the faults to inject for the tests.
#pragma once

#include <string>
#include <vector>

namespace mwd::sim {

struct SilenceWindow {
  double start_s = 0.0;     // seconds since start
  double duration_s = 0.0;  // requests in [start, start + duration) get no reply
};

struct RtuFaults {
  int corrupt_crc_every = 0;  // every Nth data reply goes out with a wrong CRC (0 = never)
  int noise_every = 0;        // every Nth data reply is preceded by random bytes (0 = never)
  int noise_bytes = 3;
  int exception_every = 0;              // every Nth request is answered with an exception (0 = never)
  int exception_code = 6;               // 6 = slave device busy
  std::vector<SilenceWindow> silences;  // the tool stops answering for a while
  std::vector<double> reopen_at_s;      // close the port, then open it again (a new pty)
  double reopen_gap_s = 0.5;            // how long the port stays closed
};

struct RtuSimOptions {
  std::string pty_link;  // --pty LINK: create a pty, keep LINK -> /dev/pts/N
  std::string device;    // --device DEV: serve on an existing serial device
  int baud = 19200;
  char parity = 'E';
  int stop_bits = 1;
  int slave_id = 1;
  int register_address = 0;  // where the 8-register map starts
  RtuFaults faults;
};

// Throws std::invalid_argument on an unknown option or a bad value.
RtuSimOptions parse_rtu_sim_options(const std::vector<std::string>& args);

constexpr const char* kRtuSimUsage =
    "mwd-sim rtu (--pty LINK | --device DEV) [--baud B] [--parity N|E|O] [--stop-bits 1|2]\n"
    "            [--slave ID] [--address A]\n"
    "  faults: --corrupt-crc-every N  --noise-every N [--noise-bytes K]\n"
    "          --exception-every N [--exception-code C]  --silence START:SECONDS (repeatable)\n"
    "          --reopen AT_SECONDS (repeatable) [--reopen-gap SECONDS]\n";

}  // namespace mwd::sim
