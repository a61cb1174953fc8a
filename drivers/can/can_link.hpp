// The SocketCAN tool link: sends SYNC at the poll rate, starts a
// pre-operational tool with NMT Start, pairs TPDO1 (gravity) and TPDO2
// (field) by the tool's counter, watches the heartbeat, reports controller
// errors, and rides out the interface going down or disappearing by
// reopening with backoff. See docs/wire-can.md for the wire format.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "drivers/can/can_codec.hpp"
#include "drivers/can/can_config.hpp"
#include "drivers/can/can_socket.hpp"
#include "drivers/can/sample_pairer.hpp"
#include "drivers/tool_link.hpp"

namespace mwd::drivers::can {

class SocketCanLink final : public ToolLink {
 public:
  explicit SocketCanLink(CanLinkConfig config);  // validates: throws std::invalid_argument

  bool open(std::string& error) override;
  std::size_t poll(std::span<RawFrame> out, int max_wait_ms) noexcept override;
  void close() noexcept override;
  LinkState state() const noexcept override { return state_; }
  LinkCounters counters() const noexcept override { return counters_; }
  std::string describe() const override;
  std::string last_error() const override { return last_error_; }

  // CAN specifics beyond the common counters.
  std::uint64_t emcy_count() const noexcept { return emcy_count_; }
  std::optional<NmtState> tool_nmt_state() const noexcept { return tool_state_; }
  const CanLinkConfig& config() const noexcept { return config_; }

 private:
  void handle(const ReceivedFrame& rx, std::span<RawFrame> out, std::size_t& n, std::int64_t now) noexcept;
  void handle_error_frame(const ReceivedFrame& rx) noexcept;
  void send(const CanFrame& f, std::int64_t now) noexcept;
  void go_down(std::int64_t now) noexcept;
  bool try_reopen(std::int64_t now) noexcept;
  void update_state(std::int64_t now) noexcept;
  void set_error(std::string text) noexcept;

  CanLinkConfig config_;
  CanCodec codec_;
  CanSocketOptions socket_options_;
  CanSocket socket_;
  SamplePairer pairer_;
  std::int64_t period_ns_;
  std::int64_t heartbeat_timeout_ns_;

  bool opened_ = false;   // between open() and close()
  bool bus_off_ = false;  // controller reported bus-off, not yet restarted
  LinkState state_ = LinkState::closed;
  LinkCounters counters_;
  TxStats tx_;
  std::string last_error_;
  std::optional<NmtState> tool_state_;
  std::uint64_t emcy_count_ = 0;
  std::uint32_t last_drop_total_ = 0;  // SO_RXQ_OVFL total of the current socket
  std::int64_t next_sync_ns_ = 0;
  std::int64_t last_heartbeat_ns_ = 0;  // or the time the socket came up, before any heartbeat
  std::int64_t last_frame_ns_ = 0;
  bool any_frame_ = false;
  std::int64_t next_retry_ns_ = 0;
  std::int64_t backoff_ns_ = 0;
};

// The factory the daemon uses; validates (throws std::invalid_argument naming the key).
std::unique_ptr<ToolLink> make_can_link(const CanLinkConfig& config);

}  // namespace mwd::drivers::can
