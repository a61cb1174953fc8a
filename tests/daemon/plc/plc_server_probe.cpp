// Runs the PLC server alone on an EventLoop, fed by a fake processing thread
// that publishes a new Snapshot every millisecond through a SnapshotCell,
// for the integration tests (until the daemon serves the map itself, and
// afterwards as a fast, deterministic source).
//
// Fake frame k (k = 1, 2, ...): azimuth (compensated, magnetic) = (k mod 36000)/100 deg,
// raw azimuth = that - 1.5, toolface = 6k mod 36000 /100 deg, inclination 90,
// dip 60, |g| 1, |b| 50000. Prints "PORT <n>" when listening; counters as
// JSON on SIGTERM.
#include <signal.h>
#include <sys/epoll.h>
#include <sys/signalfd.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "daemon/base/config_reader.hpp"
#include "daemon/base/event_loop.hpp"
#include "daemon/base/log.hpp"
#include "daemon/base/snapshot.hpp"
#include "daemon/plc/plc_server.hpp"

namespace {

using namespace mwd::daemon;

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

Snapshot fake_frame(std::uint64_t k) {
  Snapshot s;
  s.seq = k;
  s.frames = k;
  s.mono_ns = mono_ns();
  s.valid = true;
  s.azimuth_defined = true;
  s.inclination_deg = 90.0;
  s.azimuth_deg = static_cast<double>(k % 36000) / 100.0;
  s.azimuth_true_deg = s.azimuth_deg;
  s.azimuth_grid_deg = s.azimuth_deg;
  s.azimuth_raw_deg = s.azimuth_deg - 1.5;
  s.azimuth_raw_true_deg = s.azimuth_raw_deg;
  s.azimuth_raw_grid_deg = s.azimuth_raw_deg;
  s.toolface_deg = static_cast<double>((6 * k) % 36000) / 100.0;
  s.gravity_toolface_deg = s.toolface_deg;
  s.magnetic_toolface_deg = s.toolface_deg;
  s.total_gravity = 1.0;
  s.total_field = 50000.0;
  s.dip_deg = 60.0;
  s.has_fit = true;
  s.fit_id = 7;
  s.fit_residual_rms_deg = 0.05;
  s.sectors = 12;
  s.sectors_filled = 9;
  return s;
}

int usage() {
  std::fprintf(stderr, "usage: plc_server_probe --config FILE [--first-frame-after-ms N] [--stop-frames-after-ms N]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path;
  long first_after_ms = 0, stop_after_ms = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc)
      config_path = argv[++i];
    else if (a == "--first-frame-after-ms" && i + 1 < argc)
      first_after_ms = std::stol(argv[++i]);
    else if (a == "--stop-frames-after-ms" && i + 1 < argc)
      stop_after_ms = std::stol(argv[++i]);
    else
      return usage();
  }
  if (config_path.empty()) return usage();

  plc::PlcConfig config;
  try {
    ConfigReader r = ConfigReader::from_file(config_path);
    plc::read_plc_config(r, config);
    r.finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 3;
  }

  sigset_t mask;
  sigemptyset(&mask);
  sigaddset(&mask, SIGTERM);
  sigaddset(&mask, SIGINT);
  pthread_sigmask(SIG_BLOCK, &mask, nullptr);
  ::signal(SIGPIPE, SIG_IGN);

  SnapshotCell cell;
  std::atomic<bool> running{true};
  std::thread publisher([&] {
    const auto start = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(first_after_ms));
    for (std::uint64_t k = 1; running.load(std::memory_order_relaxed); ++k) {
      if (stop_after_ms >= 0 && std::chrono::steady_clock::now() - start > std::chrono::milliseconds(stop_after_ms))
        break;
      cell.publish(fake_frame(k));
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });

  int rc = 0;
  try {
    EventLoop loop;
    plc::PlcServer server(loop, config,
                          {[&cell] { return cell.read(); }, [] { return true; }, [] { return mono_ns(); }});
    server.open();
    const int sigfd = ::signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
    loop.add(sigfd, EPOLLIN, [&loop](std::uint32_t) { loop.stop(); });
    std::printf("PORT %u\n", static_cast<unsigned>(server.tcp_port()));
    std::fflush(stdout);
    log::notice("PLC server probe: " + server.description());
    loop.run();
    const plc::PlcCounters& c = server.counters();
    std::printf(
        "{\"accepted\":%llu,\"refused\":%llu,\"slow_readers_dropped\":%llu,\"idle_closed\":%llu,"
        "\"bad_frames\":%llu,\"requests\":%llu,\"exceptions\":%llu,\"rtu_crc_errors\":%llu,"
        "\"evicted\":%llu,\"deadline_closed\":%llu,\"replaced\":%llu,\"rtu_discarded\":%llu}\n",
        static_cast<unsigned long long>(c.accepted), static_cast<unsigned long long>(c.refused),
        static_cast<unsigned long long>(c.slow_readers_dropped), static_cast<unsigned long long>(c.idle_closed),
        static_cast<unsigned long long>(c.bad_frames), static_cast<unsigned long long>(c.requests),
        static_cast<unsigned long long>(c.exceptions), static_cast<unsigned long long>(c.rtu_crc_errors),
        static_cast<unsigned long long>(c.evicted), static_cast<unsigned long long>(c.deadline_closed),
        static_cast<unsigned long long>(c.replaced), static_cast<unsigned long long>(c.rtu_discarded));
    std::fflush(stdout);
    server.close();
    ::close(sigfd);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plc_server_probe: %s\n", e.what());
    rc = 1;
  }
  running = false;
  publisher.join();
  return rc;
}
