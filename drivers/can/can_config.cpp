#include "drivers/can/can_config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mwd::drivers::can {
namespace {

constexpr std::uint32_t kMaxStandardId = 0x7FF;
constexpr std::size_t kMaxInterfaceName = 15;  // IFNAMSIZ - 1

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

std::string hex(std::uint32_t v) {
  constexpr char digits[] = "0123456789abcdef";
  std::string s;
  do {
    s.insert(s.begin(), digits[v & 0xFu]);
    v >>= 4;
  } while (v != 0);
  return "0x" + s;
}

void check_id(const char* key, std::uint32_t id) {
  if (id > kMaxStandardId) fail(std::string(key) + " must be an 11-bit identifier (0x000..0x7ff), got " + hex(id));
}

}  // namespace

void CanLinkConfig::validate() const {
  if (interface.empty() || interface.size() > kMaxInterfaceName)
    fail("can.interface must be 1 to 15 characters, got '" + interface + "'");
  for (char c : interface)
    if (c == '/' || c == ' ' || c == ':') fail("can.interface contains an invalid character: '" + interface + "'");
  if (node_id < 1 || node_id > 127) fail("can.node_id must be 1..127, got " + std::to_string(node_id));
  check_id("can.sync_id", sync_id);
  check_id("can.nmt_id", nmt_id);
  check_id("can.tpdo1_id", tpdo1());
  check_id("can.tpdo2_id", tpdo2());
  check_id("can.heartbeat_id", heartbeat());
  check_id("can.emcy_id", emcy());
  // The receive identifiers must differ from each other and from what we send,
  // or one message would be decoded as another.
  const std::pair<const char*, std::uint32_t> ids[] = {
      {"can.sync_id", sync_id},          {"can.nmt_id", nmt_id},
      {"can.tpdo1_id", tpdo1()},         {"can.tpdo2_id", fd ? 0xFFFFFFFFu : tpdo2()},
      {"can.heartbeat_id", heartbeat()}, {"can.emcy_id", emcy()}};
  for (std::size_t i = 0; i < std::size(ids); ++i)
    for (std::size_t j = i + 1; j < std::size(ids); ++j)
      if (ids[i].second == ids[j].second && ids[i].second != 0xFFFFFFFFu)
        fail(std::string(ids[j].first) + " (" + hex(ids[j].second) + ") is the same as " + ids[i].first);
  if (!(poll_rate_hz > 0.0 && poll_rate_hz <= 10000.0))
    fail("can.poll_rate_hz must be in (0, 10000], got " + std::to_string(poll_rate_hz));
  if (pair_timeout_ms < 1 || pair_timeout_ms > 10000)
    fail("can.pair_timeout_ms must be 1..10000, got " + std::to_string(pair_timeout_ms));
  if (heartbeat_timeout_ms < 10 || heartbeat_timeout_ms > 600000)
    fail("can.heartbeat_timeout_ms must be 10..600000, got " + std::to_string(heartbeat_timeout_ms));
  for (auto [key, s] : {std::pair{"can.g_scale", g_scale}, std::pair{"can.h_scale", h_scale}})
    if (!std::isfinite(s) || s == 0.0 || std::abs(s) > 1000.0)
      fail(std::string(key) + " must be a non-zero number with |scale| <= 1000, got " + std::to_string(s));
}

}  // namespace mwd::drivers::can
