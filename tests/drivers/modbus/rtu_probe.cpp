// mwd-rtu-probe: opens the Modbus-RTU link, polls it for a while and prints
// what it got — the frames (CSV, optional), every state change, and the
// counters as key=value lines. The integration tests script it.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "drivers/modbus/rtu_link.hpp"
#include "tools/cli/cli_args.hpp"

namespace {

constexpr const char* kUsage =
    "usage: mwd-rtu-probe --device DEV [--baud B] [--parity N|E|O] [--stop-bits 1|2] [--slave ID]\n"
    "         [--fc 3|4] [--address A] [--count N] [--rate HZ] [--seconds S] [--until-frames N]\n"
    "         [--max-wait-ms MS] [--response-timeout-ms MS] [--byte-timeout-ms MS]\n"
    "         [--offline-after N] [--reconnect-min-ms MS] [--reconnect-max-ms MS] [--rs485]\n"
    "         [--no-pipeline]\n"
    "         [--frames FILE.csv] [--trace]\n";

double now_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

void write_frames(std::FILE* out, const std::vector<mwd::drivers::RawFrame>& buf, std::size_t n) {
  for (std::size_t i = 0; i < n && out != nullptr; ++i) {
    const auto& f = buf[i];
    std::fprintf(out, "%llu,%lld,%u,%u,%d,%d,%d,%d,%d,%d\n", static_cast<unsigned long long>(f.seq),
                 static_cast<long long>(f.mono_ns), f.counter, f.status, f.g[0], f.g[1], f.g[2], f.h[0], f.h[1],
                 f.h[2]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  namespace rtu = mwd::drivers::rtu;
  using mwd::drivers::LinkState;
  rtu::RtuLinkConfig cfg;
  double seconds = 2.0;
  long until_frames = 0;
  int max_wait_ms = 100;
  std::string frames_path;
  bool trace = false;
  std::unique_ptr<mwd::drivers::ToolLink> link;
  try {
    mwd::tools::ArgCursor a(argc - 1, argv + 1);
    while (!a.done()) {
      const std::string_view o = a.next();
      if (o == "--device")
        cfg.device = a.value(o);
      else if (o == "--baud")
        cfg.serial.baud = a.integer(o, 1, 100000000);
      else if (o == "--parity")
        cfg.serial.parity = a.value(o).front();
      else if (o == "--stop-bits")
        cfg.serial.stop_bits = a.integer(o, 1, 2);
      else if (o == "--slave")
        cfg.slave_id = a.integer(o, 0, 255);
      else if (o == "--fc")
        cfg.function = static_cast<rtu::ReadFunction>(a.integer(o, 0, 255));
      else if (o == "--address")
        cfg.register_address = a.integer(o, 0, 65535);
      else if (o == "--count")
        cfg.register_count = a.integer(o, 0, 125);
      else if (o == "--rate")
        cfg.poll_rate_hz = a.number(o);
      else if (o == "--seconds")
        seconds = a.number(o);
      else if (o == "--until-frames")
        until_frames = a.integer(o, 1, 100000000);
      else if (o == "--max-wait-ms")
        max_wait_ms = a.integer(o, 0, 60000);
      else if (o == "--response-timeout-ms")
        cfg.response_timeout_ms = a.integer(o, 0, 100000);
      else if (o == "--byte-timeout-ms")
        cfg.byte_timeout_ms = a.integer(o, 0, 100000);
      else if (o == "--offline-after")
        cfg.offline_after_timeouts = a.integer(o, 0, 100000);
      else if (o == "--reconnect-min-ms")
        cfg.reconnect_min_ms = a.integer(o, 0, 1000000);
      else if (o == "--reconnect-max-ms")
        cfg.reconnect_max_ms = a.integer(o, 0, 1000000);
      else if (o == "--rs485")
        cfg.rs485 = true;
      else if (o == "--no-pipeline")
        cfg.pipeline = false;
      else if (o == "--frames")
        frames_path = a.value(o);
      else if (o == "--trace")
        trace = true;
      else
        throw mwd::tools::UsageError("unknown option '" + std::string(o) + "'");
    }
    link = rtu::make_rtu_link(cfg);
  } catch (const std::exception& e) {
    std::cerr << "mwd-rtu-probe: " << e.what() << '\n' << kUsage;
    return 2;
  }

  std::FILE* frames = nullptr;
  if (!frames_path.empty()) {
    frames = std::fopen(frames_path.c_str(), "w");
    if (frames == nullptr) {
      std::perror(frames_path.c_str());
      return 3;
    }
    std::fputs("seq,mono_ns,counter,status,gx,gy,gz,hx,hy,hz\n", frames);
  }

  const double start = now_s();
  std::string error;
  if (!link->open(error)) std::printf("open_failed=%s\n", error.c_str());
  LinkState last = link->state();
  if (trace) std::printf("state %.3f %s\n", 0.0, to_string(last));
  std::vector<mwd::drivers::RawFrame> buf(4);
  double longest_call_ms = 0.0;
  std::uint64_t calls = 0;
  std::uint64_t slow_calls = 0;  // poll() calls that overran max_wait by more than 20 ms
  std::vector<double> delivery_ms;
  while (now_s() - start < seconds) {
    const double t0 = now_s();
    const std::size_t n = link->poll(buf, max_wait_ms);
    const double call_ms = (now_s() - t0) * 1e3;
    // From the sample's time to its delivery: about a reply's time on the line
    // when each reply is waited for, about one period when pipelined.
    const double now_ns = now_s() * 1e9;
    for (std::size_t i = 0; i < n; ++i) delivery_ms.push_back((now_ns - static_cast<double>(buf[i].mono_ns)) / 1e6);
    longest_call_ms = std::max(longest_call_ms, call_ms);
    if (call_ms > max_wait_ms + 20.0) ++slow_calls;
    ++calls;
    write_frames(frames, buf, n);
    if (trace && link->state() != last) {
      last = link->state();
      std::printf("state %.3f %s %s\n", now_s() - start, to_string(last), link->last_error().c_str());
    }
    if (until_frames > 0 && link->counters().frames >= static_cast<std::uint64_t>(until_frames)) break;
  }
  // As mwdd does at a stop: the reply to a pipelined request is still taken.
  write_frames(frames, buf, link->finish_in_flight(buf, max_wait_ms));
  const double elapsed = now_s() - start;
  const auto c = link->counters();
  std::printf("describe=%s\n", link->describe().c_str());
  std::printf("state=%s\n", to_string(link->state()));
  std::printf("last_error=%s\n", link->last_error().c_str());
  std::printf(
      "frames=%llu\npolls=%llu\ntimeouts=%llu\ncrc_errors=%llu\nexceptions=%llu\nbad_frames=%llu\nreconnects=%llu\n",
      static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.polls),
      static_cast<unsigned long long>(c.timeouts), static_cast<unsigned long long>(c.crc_errors),
      static_cast<unsigned long long>(c.exceptions), static_cast<unsigned long long>(c.bad_frames),
      static_cast<unsigned long long>(c.reconnects));
  double median_delivery_ms = -1.0;
  if (!delivery_ms.empty()) {
    std::nth_element(delivery_ms.begin(), delivery_ms.begin() + static_cast<std::ptrdiff_t>(delivery_ms.size() / 2),
                     delivery_ms.end());
    median_delivery_ms = delivery_ms[delivery_ms.size() / 2];
  }
  std::printf("median_delivery_ms=%.3f\n", median_delivery_ms);
  std::printf("elapsed_s=%.3f\npoll_calls=%llu\nslow_poll_calls=%llu\nlongest_poll_call_ms=%.3f\nframes_per_s=%.1f\n",
              elapsed, static_cast<unsigned long long>(calls), static_cast<unsigned long long>(slow_calls),
              longest_call_ms, static_cast<double>(c.frames) / elapsed);
  link->close();
  if (frames != nullptr) std::fclose(frames);
  return 0;
}
