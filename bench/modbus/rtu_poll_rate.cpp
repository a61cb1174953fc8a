// rtu_poll_rate: polls per second over a pty against mwd-sim, with the
// Modbus-RTU link (free-running) beside a bare libmodbus read loop on the
// same slave, and the line's theoretical maxima from the timing formula.
// A pty has no baud rate, so the measured figures are the software's limit;
// a real line is bound by the theoretical ones.
//   usage: rtu_poll_rate [SECONDS] [MWD_SIM_PATH]
#include <fcntl.h>
#include <modbus/modbus.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "drivers/modbus/rtu_link.hpp"
#include "drivers/modbus/rtu_timing.hpp"

extern char** environ;

namespace {

double now_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// mwd-sim rtu on a pty at `link`, stopped with SIGTERM on destruction.
class SimProcess {
 public:
  SimProcess(const std::string& sim, const std::string& link) {
    std::vector<std::string> args{sim, "rtu", "--pty", link, "--baud", "115200"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    if (posix_spawn(&pid_, sim.c_str(), &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    struct stat st {};
    for (int i = 0; i < 500 && pid_ > 0 && stat(link.c_str(), &st) != 0; ++i) usleep(10000);
  }
  ~SimProcess() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  bool running() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
};

double driver_rate(const std::string& link, double seconds, std::uint64_t& errors) {
  mwd::drivers::rtu::RtuLinkConfig cfg;
  cfg.device = link;
  cfg.serial.baud = 115200;
  cfg.poll_rate_hz = 0.0;  // back to back: the pty sets the pace
  auto lnk = mwd::drivers::rtu::make_rtu_link(cfg);
  std::string error;
  if (!lnk->open(error)) {
    std::fprintf(stderr, "driver: %s\n", error.c_str());
    return 0.0;
  }
  std::array<mwd::drivers::RawFrame, 4> out{};
  const double start = now_s();
  while (now_s() - start < seconds) lnk->poll(out, 100);
  const double elapsed = now_s() - start;
  const auto c = lnk->counters();
  errors = c.timeouts + c.crc_errors + c.exceptions + c.bad_frames;
  return static_cast<double>(c.frames) / elapsed;
}

double bare_libmodbus_rate(const std::string& link, double seconds, std::uint64_t& errors) {
  modbus_t* ctx = modbus_new_rtu(link.c_str(), 115200, 'E', 8, 1);
  if (ctx == nullptr || modbus_connect(ctx) == -1) {
    std::fprintf(stderr, "libmodbus: %s\n", modbus_strerror(errno));
    if (ctx != nullptr) modbus_free(ctx);
    return 0.0;
  }
  modbus_set_slave(ctx, 1);
  std::array<std::uint16_t, 8> regs{};
  std::uint64_t reads = 0;
  errors = 0;
  const double start = now_s();
  while (now_s() - start < seconds) {
    if (modbus_read_input_registers(ctx, 0, 8, regs.data()) == 8)
      ++reads;
    else
      ++errors;
  }
  const double elapsed = now_s() - start;
  modbus_close(ctx);
  modbus_free(ctx);
  return static_cast<double>(reads) / elapsed;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  const std::string sim = argc > 2 ? argv[2] : MWD_SIM_PATH;
  const std::string link = "/tmp/mwd-rtu-bench-" + std::to_string(getpid());
  namespace rtu = mwd::drivers::rtu;

  std::printf("Modbus-RTU poll rate, FC04 read of 8 input registers (8 bytes out, 21 back)\n\n");
  std::printf("theoretical line maxima (request + response + two inter-frame silences):\n");
  for (const rtu::SerialFormat f : {rtu::SerialFormat{19200, 'E', 8, 1}, rtu::SerialFormat{115200, 'E', 8, 1},
                                    rtu::SerialFormat{19200, 'N', 8, 1}, rtu::SerialFormat{115200, 'N', 8, 1}}) {
    std::printf("  %7d baud 8%c1 (%2d-bit chars): %6.3f ms per poll, %6.1f polls/s\n", f.baud, f.parity,
                rtu::bits_per_character(f), rtu::poll_transaction_s(f, 8) * 1e3, rtu::max_poll_rate_hz(f, 8));
  }

  SimProcess slave(sim, link);
  if (!slave.running()) {
    std::fprintf(stderr, "cannot start %s\n", sim.c_str());
    return 1;
  }
  std::printf("\nmeasured over a pty against mwd-sim (%.1f s each; a pty has no baud limit):\n", seconds);
  std::uint64_t driver_errors = 0, bare_errors = 0;
  const double driver = driver_rate(link, seconds, driver_errors);
  const double bare = bare_libmodbus_rate(link, seconds, bare_errors);
  std::printf("  mwdd Modbus-RTU link (poll_rate_hz = 0):  %8.0f polls/s  (%llu errors)\n", driver,
              static_cast<unsigned long long>(driver_errors));
  std::printf("  bare libmodbus read loop:                 %8.0f polls/s  (%llu errors)\n", bare,
              static_cast<unsigned long long>(bare_errors));
  return driver > 0.0 && bare > 0.0 ? 0 : 1;
}
