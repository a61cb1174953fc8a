// can_link_probe: opens the SocketCAN link, polls it for a while and prints
// what it sees as lines a shell test can check:
//   state T STATE error=TEXT          on every state change
//   frame T SEQ COUNTER GX GY GZ HX HY HZ
//   counters T state=S frames=N ...   every --status-ms, and "final ..." at the end
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/can/can_link.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using mwd::drivers::RawFrame;
using mwd::drivers::can::SocketCanLink;

void print_counters(const char* tag, double t, const SocketCanLink& link) {
  const mwd::drivers::LinkCounters c = link.counters();
  std::printf(
      "%s %.3f state=%s frames=%llu polls=%llu timeouts=%llu bus_errors=%llu kernel_drops=%llu unpaired=%llu "
      "bad=%llu tx_retries=%llu tx_errors=%llu reconnects=%llu heartbeats=%llu emcy=%llu\n",
      tag, t, mwd::drivers::to_string(link.state()), (unsigned long long)c.frames, (unsigned long long)c.polls,
      (unsigned long long)c.timeouts, (unsigned long long)c.bus_errors, (unsigned long long)c.kernel_drops,
      (unsigned long long)c.unpaired_dropped, (unsigned long long)c.bad_frames, (unsigned long long)c.tx_retries,
      (unsigned long long)c.tx_errors, (unsigned long long)c.reconnects, (unsigned long long)c.heartbeats,
      (unsigned long long)link.emcy_count());
  std::fflush(stdout);
}

int usage() {
  std::fprintf(
      stderr,
      "usage: can_link_probe --interface IF [--node N] [--seconds S] [--rate HZ] [--pair-timeout-ms MS]\n"
      "                      [--hb-timeout-ms MS] [--no-nmt] [--fd] [--bus-errors] [--quiet] [--status-ms MS]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  mwd::drivers::can::CanLinkConfig config;
  double seconds = 3.0;
  bool quiet = false;
  int status_ms = 250;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--interface")
        config.interface = value();
      else if (a == "--node")
        config.node_id = std::stoi(value());
      else if (a == "--seconds")
        seconds = std::stod(value());
      else if (a == "--rate")
        config.poll_rate_hz = std::stod(value());
      else if (a == "--pair-timeout-ms")
        config.pair_timeout_ms = std::stoi(value());
      else if (a == "--hb-timeout-ms")
        config.heartbeat_timeout_ms = std::stoi(value());
      else if (a == "--no-nmt")
        config.send_nmt_start = false;
      else if (a == "--fd")
        config.fd = true;
      else if (a == "--bus-errors")
        config.bus_error_frames = true;
      else if (a == "--quiet")
        quiet = true;
      else if (a == "--status-ms")
        status_ms = std::stoi(value());
      else
        return usage();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "can_link_probe: %s\n", e.what());
    return usage();
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  std::unique_ptr<SocketCanLink> link;
  try {
    link = std::make_unique<SocketCanLink>(config);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "can_link_probe: %s\n", e.what());
    return 2;
  }
  std::string error;
  if (link->open(error))
    std::printf("open ok %s\n", link->describe().c_str());
  else
    std::printf("open failed: %s\n", error.c_str());

  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto since = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
  auto last_state = mwd::drivers::LinkState::closed;
  double next_status = 0.0;
  std::vector<RawFrame> frames(64);
  while (!g_stop && since() < seconds) {
    const std::size_t n = link->poll(frames, 50);
    const double t = since();
    for (std::size_t i = 0; i < n && !quiet; ++i) {
      const RawFrame& f = frames[i];
      std::printf("frame %.3f %llu %u %d %d %d %d %d %d\n", t, (unsigned long long)f.seq, f.counter, f.g[0], f.g[1],
                  f.g[2], f.h[0], f.h[1], f.h[2]);
    }
    if (link->state() != last_state) {
      last_state = link->state();
      std::printf("state %.3f %s error=%s\n", t, mwd::drivers::to_string(last_state), link->last_error().c_str());
    }
    if (t >= next_status) {
      print_counters("counters", t, *link);
      next_status = t + status_ms / 1000.0;
    }
  }
  print_counters("final", since(), *link);
  std::printf("last_error %s\n", link->last_error().c_str());
  link->close();
  return 0;
}
