#include "daemon/plc/peer_policy.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>
#include <cstring>

namespace mwd::daemon::plc {

namespace {

PeerAddress from_v6(const std::uint8_t* b) noexcept {
  PeerAddress a;
  static constexpr std::uint8_t kMapped[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xFF, 0xFF};
  if (std::memcmp(b, kMapped, 12) == 0) {
    a.v4 = true;
    std::memcpy(a.bytes.data(), b + 12, 4);
  } else {
    a.v4 = false;
    std::memcpy(a.bytes.data(), b, 16);
  }
  return a;
}

}  // namespace

PeerAddress peer_address(const sockaddr_storage& addr) noexcept {
  PeerAddress a;
  if (addr.ss_family == AF_INET) {
    std::memcpy(a.bytes.data(), &reinterpret_cast<const sockaddr_in&>(addr).sin_addr, 4);
  } else if (addr.ss_family == AF_INET6) {
    a = from_v6(reinterpret_cast<const sockaddr_in6&>(addr).sin6_addr.s6_addr);
  }
  return a;
}

std::optional<PeerAddress> parse_address(const std::string& text) noexcept {
  PeerAddress a;
  if (::inet_pton(AF_INET, text.c_str(), a.bytes.data()) == 1) return a;
  std::uint8_t b[16];
  if (::inet_pton(AF_INET6, text.c_str(), b) == 1) return from_v6(b);
  return std::nullopt;
}

std::string to_string(const PeerAddress& a) {
  char buf[INET6_ADDRSTRLEN] = {};
  ::inet_ntop(a.v4 ? AF_INET : AF_INET6, a.bytes.data(), buf, sizeof buf);
  return buf;
}

bool AddressRange::contains(const PeerAddress& a) const noexcept {
  if (a.v4 != base.v4) return false;
  const int full = prefix / 8, rest = prefix % 8;
  if (std::memcmp(a.bytes.data(), base.bytes.data(), static_cast<std::size_t>(full)) != 0) return false;
  if (rest == 0) return true;
  const auto mask = static_cast<std::uint8_t>(0xFF << (8 - rest));
  return (a.bytes[static_cast<std::size_t>(full)] & mask) == (base.bytes[static_cast<std::size_t>(full)] & mask);
}

std::optional<AddressRange> parse_range(const std::string& text, std::string& why) {
  why.clear();
  const auto slash = text.find('/');
  const auto addr = parse_address(text.substr(0, slash));
  if (!addr) {
    why = "\"" + text + "\" is not a numeric IPv4 or IPv6 address or CIDR range (e.g. \"10.20.0.0/16\")";
    return std::nullopt;
  }
  AddressRange r{*addr, addr->v4 ? 32 : 128};
  // A mapped address written as IPv6 is an IPv4 address: its prefix counts the IPv4 bits.
  const bool mapped_v6 = addr->v4 && text.find(':') != std::string::npos;
  if (slash != std::string::npos) {
    const std::string bits = text.substr(slash + 1);
    const int max = mapped_v6 ? 128 : r.prefix;
    int n = -1;
    if (!bits.empty() && bits.size() <= 3 && bits.find_first_not_of("0123456789") == std::string::npos)
      n = std::stoi(bits);
    if (n < 0 || n > max || (mapped_v6 && n < 96)) {
      why = "\"" + text + "\": the prefix length must be 0.." + std::to_string(max);
      return std::nullopt;
    }
    r.prefix = mapped_v6 ? n - 96 : n;
  }
  // Host bits set ("10.1.2.7/24") are a typing error more often than not: refuse them.
  const PeerAddress base = r.base;
  AddressRange masked = r;
  for (std::size_t i = 0; i < 16; ++i) {
    const int keep = std::clamp(r.prefix - static_cast<int>(i) * 8, 0, 8);
    masked.base.bytes[i] = static_cast<std::uint8_t>(base.bytes[i] & (0xFF00 >> keep));
  }
  if (!(masked.base == base)) {
    why = "\"" + text + "\" has bits set beyond its prefix (the network is " + to_string(masked.base) + "/" +
          std::to_string(r.prefix) + ")";
    return std::nullopt;
  }
  return r;
}

bool AllowList::allows(const PeerAddress& a) const noexcept {
  if (ranges_.empty()) return true;
  return std::any_of(ranges_.begin(), ranges_.end(), [&](const AddressRange& r) { return r.contains(a); });
}

namespace {

// Among `candidates` (indices), the oldest never-requested one, if any.
template <class Pred>
std::optional<std::size_t> oldest_silent(std::span<const ConnectionView> c, Pred in_scope) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!in_scope(i) || c[i].last_request_ns != 0) continue;
    if (!best || c[i].connected_ns < c[*best].connected_ns) best = i;
  }
  return best;
}

template <class Pred>
std::size_t idle_longest(std::span<const ConnectionView> c, Pred in_scope) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!in_scope(i)) continue;
    if (!best || c[i].last_request_ns < c[*best].last_request_ns) best = i;
  }
  return best.value_or(0);
}

}  // namespace

Eviction choose_eviction(std::span<const ConnectionView> c, const PeerAddress& newcomer) noexcept {
  if (const auto i = oldest_silent(c, [](std::size_t) { return true; })) return {*i, EvictReason::never_requested};
  // Connections per address (max_clients is at most 256: counting by scanning is cheap).
  std::vector<std::size_t> count(c.size(), 0);
  std::size_t most = 0;
  std::size_t newcomer_count = 1;
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (std::size_t j = 0; j < c.size(); ++j) count[i] += c[j].peer == c[i].peer;
    if (c[i].peer == newcomer) count[i] += 1;  // the new connection counts for its address
    most = std::max(most, count[i]);
    if (c[i].peer == newcomer) newcomer_count = count[i];
  }
  most = std::max(most, newcomer_count);
  return {idle_longest(c, [&](std::size_t i) { return count[i] == most; }), EvictReason::idle_longest};
}

Eviction choose_replacement(std::span<const ConnectionView> c, std::span<const std::size_t> same) noexcept {
  const auto in_same = [&](std::size_t i) { return std::find(same.begin(), same.end(), i) != same.end(); };
  if (const auto i = oldest_silent(c, in_same)) return {*i, EvictReason::never_requested};
  return {idle_longest(c, in_same), EvictReason::idle_longest};
}

}  // namespace mwd::daemon::plc
