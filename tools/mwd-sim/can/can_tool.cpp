// `mwd-sim can`: a simulated CANopen-style MWD tool on a SocketCAN
// interface. It boots (boot-up heartbeat), stays pre-operational until NMT
// Start, then answers every SYNC with TPDO1 (gravity) and TPDO2 (field)
// from the ToolModel. It follows NMT stop / pre-operational / reset, and
// keeps running when the interface goes away, reopening it when it is back.
#include <time.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "drivers/can/can_codec.hpp"
#include "drivers/can/can_socket.hpp"
#include "drivers/clock.hpp"
#include "tools/mwd-sim/can/can_tool_options.hpp"
#include "tools/mwd-sim/sim_options.hpp"
#include "tools/mwd-sim/stand_pose.hpp"

namespace mwd::sim {
namespace {

using namespace mwd::drivers::can;

constexpr std::int64_t kMs = 1'000'000;
constexpr int kTxRetryBudgetMs = 20;
constexpr int kReopenIntervalMs = 200;

class SimulatedCanNode {
 public:
  SimulatedCanNode(const SimOptions& sim, CanToolOptions options)
      : options_(std::move(options)), codec_(options_.link), model_(sim.model), duration_s_(sim.duration_s) {
    if (!sim.stand_file.empty()) stand_.emplace(sim.stand_file);
    socket_options_.receive_ids = {options_.link.sync_id, options_.link.nmt_id};
    socket_options_.fd = options_.link.fd;
    if (!sim.truth_log.empty()) {
      truth_ = std::make_unique<std::ofstream>(sim.truth_log);
      if (!*truth_) throw std::runtime_error("cannot write the truth log " + sim.truth_log);
      *truth_
          << "t_s,counter,gx,gy,gz,hx,hy,hz,inclination_deg,azimuth_deg,toolface_deg,station,saturated,tpdo2_sent\n";
    }
  }

  int run() {
    start_ns_ = monotonic_ns();
    if (!reopen()) return 0;  // stopped while waiting for the interface
    boot();
    next_heartbeat_ns_ = monotonic_ns() + options_.heartbeat_ms * kMs;
    while (!stopping()) {
      const std::int64_t now = monotonic_ns();
      if (options_.heartbeat_ms > 0 && now >= next_heartbeat_ns_) {
        send(codec_.heartbeat(state_));
        next_heartbeat_ns_ += options_.heartbeat_ms * kMs;
        if (next_heartbeat_ns_ <= now) next_heartbeat_ns_ = now + options_.heartbeat_ms * kMs;
      }
      // Short waits, so SIGTERM and the duration are honoured promptly.
      std::int64_t wake = now + 100 * kMs;
      if (options_.heartbeat_ms > 0 && next_heartbeat_ns_ < wake) wake = next_heartbeat_ns_;
      const int wait = static_cast<int>((wake - now + kMs - 1) / kMs);
      ReceivedFrame rx;
      const IoStatus s = socket_.receive(rx, wait > 0 ? wait : 0);
      if (s == IoStatus::ok)
        handle(rx.frame);
      else if (s == IoStatus::down) {
        if (!reopen()) break;
      } else if (s == IoStatus::error) {
        log("receive: " + socket_.last_error());
      }
    }
    if (options_.verbose)
      std::cerr << "mwd-sim can: stopped after " << samples_ << " samples, " << reopens_ << " reopens\n";
    return 0;
  }

 private:
  bool stopping() const {
    if (g_stop.load()) return true;
    return duration_s_ > 0.0 && seconds_since_start() >= duration_s_;
  }
  double seconds_since_start() const { return static_cast<double>(monotonic_ns() - start_ns_) * 1e-9; }

  void log(const std::string& what) const {
    if (options_.verbose) std::cerr << "mwd-sim can: " << what << '\n';
  }

  // Opens the interface, retrying until it exists and is up (or we stop).
  bool reopen() {
    bool first = !socket_.is_open() && reopens_ == 0 && samples_ == 0;
    socket_.close();
    for (;;) {
      const IoStatus s = socket_.open(options_.link.interface, socket_options_);
      if (s == IoStatus::ok) {
        if (!first) {
          ++reopens_;
          log("interface " + options_.link.interface + " is back");
        }
        return true;
      }
      // A missing or down interface is waited for; anything else at the first
      // open (no CAN in the kernel, an interface without FD) will not heal.
      if (s == IoStatus::error && samples_ == 0 && reopens_ == 0)
        throw std::runtime_error("cannot open " + options_.link.interface + ": " + socket_.last_error());
      log("waiting for " + options_.link.interface + ": " + socket_.last_error());
      first = false;
      for (int i = 0; i < kReopenIntervalMs / 20; ++i) {
        if (stopping()) return false;
        timespec pause{0, 20 * kMs};
        nanosleep(&pause, nullptr);
      }
    }
  }

  void send(const CanFrame& f) {
    const IoStatus s = socket_.send(f, kTxRetryBudgetMs, tx_);
    if (s == IoStatus::down)
      reopen();
    else if (s != IoStatus::ok)
      log("send: " + socket_.last_error());
  }

  void set_state(NmtState s) {
    if (s == state_) return;
    state_ = s;
    log(std::string("NMT state ") + to_string(s));
    if (options_.heartbeat_ms > 0) send(codec_.heartbeat(s));  // announce the change at once
  }

  void boot() {
    counter_ = 0;
    state_ = NmtState::boot_up;
    if (options_.heartbeat_ms > 0) send(codec_.heartbeat(NmtState::boot_up));
    set_state(options_.start_operational ? NmtState::operational : NmtState::pre_operational);
  }

  void handle(const CanFrame& f) {
    const DecodedMessage m = codec_.decode_from_master(f);
    if (m.status != DecodeStatus::ok) return;  // a real node ignores what it does not understand
    if (m.kind == MessageKind::nmt) {
      if (m.nmt_node != 0 && m.nmt_node != codec_.node()) return;
      switch (m.nmt_command) {
        case NmtCommand::start: set_state(NmtState::operational); break;
        case NmtCommand::stop: set_state(NmtState::stopped); break;
        case NmtCommand::enter_pre_operational: set_state(NmtState::pre_operational); break;
        case NmtCommand::reset_node:
        case NmtCommand::reset_communication: boot(); break;
      }
      return;
    }
    if (m.kind == MessageKind::sync && state_ == NmtState::operational) answer_sync();
  }

  void answer_sync() {
    const double t = seconds_since_start();
    if (stand_) stand_->update(model_);
    const SimSample s = model_.sample(t);
    ++samples_;
    bool tpdo2 = options_.send_tpdo2;
    if (options_.drop_tpdo2_every > 0 && samples_ % static_cast<std::uint64_t>(options_.drop_tpdo2_every) == 0)
      tpdo2 = false;
    const std::int16_t temperature = drivers::temperature_to_wire(s.temperature_c);
    if (options_.link.fd) {
      send(codec_.fd_sample(s.g, s.h, counter_, temperature));
    } else {
      send(codec_.tpdo1(s.g, counter_, temperature));
      if (tpdo2) send(codec_.tpdo2(s.h, counter_, temperature));
    }
    if (truth_) {
      char line[256];
      std::snprintf(line, sizeof line, "%.6f,%u,%d,%d,%d,%d,%d,%d,%.6f,%.6f,%.6f,%zu,%d,%d\n", t, counter_, s.g[0],
                    s.g[1], s.g[2], s.h[0], s.h[1], s.h[2], s.truth.inclination_deg, s.truth.azimuth_deg,
                    s.truth.toolface_deg, s.station, s.saturated ? 1 : 0, (tpdo2 || options_.link.fd) ? 1 : 0);
      *truth_ << line;
      truth_->flush();  // the tests read it while we run
    }
    counter_ = static_cast<std::uint8_t>(counter_ + 1);
  }

  CanToolOptions options_;
  CanCodec codec_;
  ToolModel model_;
  std::optional<StandPose> stand_;
  double duration_s_;
  CanSocketOptions socket_options_;
  CanSocket socket_;
  TxStats tx_;
  std::unique_ptr<std::ofstream> truth_;
  NmtState state_ = NmtState::boot_up;
  std::uint8_t counter_ = 0;
  std::uint64_t samples_ = 0;
  std::uint64_t reopens_ = 0;
  std::int64_t start_ns_ = 0;
  std::int64_t next_heartbeat_ns_ = 0;
};

}  // namespace

int run_can_tool(const SimOptions& options, const std::vector<std::string>& link_args) {
  SimulatedCanNode node(options, parse_can_tool_options(link_args));
  return node.run();
}

}  // namespace mwd::sim
