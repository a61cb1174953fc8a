// Who may hold a Modbus-TCP connection, for a PLC port on a rig LAN that any
// device can reach (docs/plc-registers.md, "Robustness"): the peer's address
// as a key, the [plc] allow list of addresses and CIDR ranges, and the choice
// of the connection to close when a new one needs its slot. Pure functions,
// so the policy is tested without sockets.
#pragma once

#include <sys/socket.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace mwd::daemon::plc {

// An IPv4 or IPv6 address; an IPv4-mapped IPv6 address (::ffff:a.b.c.d, as a
// dual-stack socket reports IPv4 peers) is the IPv4 address.
struct PeerAddress {
  bool v4 = true;
  std::array<std::uint8_t, 16> bytes{};  // IPv4: the first 4
  bool operator==(const PeerAddress&) const = default;
};

PeerAddress peer_address(const sockaddr_storage& addr) noexcept;
std::optional<PeerAddress> parse_address(const std::string& text) noexcept;  // numeric only
std::string to_string(const PeerAddress& a);

// "10.1.2.0/24", "fe80::/10", or one address ("10.1.2.7" = /32, "::1" = /128).
struct AddressRange {
  PeerAddress base;
  int prefix = 32;
  bool contains(const PeerAddress& a) const noexcept;
};

// Empty `why` and a range, or the reason the text is not one.
std::optional<AddressRange> parse_range(const std::string& text, std::string& why);

// An empty list allows every address (no [plc] allow key).
class AllowList {
 public:
  AllowList() = default;
  explicit AllowList(std::vector<AddressRange> ranges) : ranges_(std::move(ranges)) {}
  bool allows(const PeerAddress& a) const noexcept;
  bool empty() const noexcept { return ranges_.empty(); }

 private:
  std::vector<AddressRange> ranges_;
};

// One open connection as the eviction policy sees it.
struct ConnectionView {
  PeerAddress peer;
  std::int64_t connected_ns = 0;
  std::int64_t last_request_ns = 0;  // 0: has never completed a request
};

enum class EvictReason { never_requested, idle_longest };

struct Eviction {
  std::size_t index = 0;  // into the connections given
  EvictReason reason = EvictReason::never_requested;
};

// The connection that a new one from `newcomer` replaces when every slot is
// taken (`connections` not empty):
//   1. the oldest connection that has never completed a request;
//   2. else, of the addresses holding the most connections (the newcomer
//      counted with its own address), the connection idle longest.
// So a peer with one connection loses it to an eviction only when every
// address in the table holds one, i.e. when max_clients distinct addresses
// compete; a peer polling fast from a few addresses cannot take the slot of
// a PLC polling slowly from its own address.
Eviction choose_eviction(std::span<const ConnectionView> connections, const PeerAddress& newcomer) noexcept;

// The connection that a new one from an address already holding
// max_per_source connections replaces: of that address's connections (the
// indices given), the oldest that never completed a request, else the one
// idle longest. The peer's newest connection is the one it uses (a PLC that
// lost power comes back on a new one while the old is half-open).
Eviction choose_replacement(std::span<const ConnectionView> connections,
                            std::span<const std::size_t> same_peer) noexcept;

}  // namespace mwd::daemon::plc
