// The PLC port's admission policy: addresses, the allow list, and which
// connection a new one evicts (daemon/plc/peer_policy.hpp).
#include "daemon/plc/peer_policy.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <gtest/gtest.h>

#include <cstring>

namespace mwd::daemon::plc {
namespace {

PeerAddress addr(const char* text) {
  const auto a = parse_address(text);
  EXPECT_TRUE(a.has_value()) << text;
  return a.value_or(PeerAddress{});
}

AddressRange range(const char* text) {
  std::string why;
  const auto r = parse_range(text, why);
  EXPECT_TRUE(r.has_value()) << text << ": " << why;
  return r.value_or(AddressRange{});
}

TEST(PeerPolicy, AddressesFromSockets) {
  sockaddr_storage ss{};
  auto& v4 = reinterpret_cast<sockaddr_in&>(ss);
  v4.sin_family = AF_INET;
  ::inet_pton(AF_INET, "10.1.2.3", &v4.sin_addr);
  EXPECT_EQ(to_string(peer_address(ss)), "10.1.2.3");

  sockaddr_storage s6{};
  auto& v6 = reinterpret_cast<sockaddr_in6&>(s6);
  v6.sin6_family = AF_INET6;
  ::inet_pton(AF_INET6, "::ffff:10.1.2.3", &v6.sin6_addr);
  EXPECT_EQ(peer_address(s6), peer_address(ss)) << "a dual-stack socket's IPv4 peer is the IPv4 address";
  ::inet_pton(AF_INET6, "fe80::1", &v6.sin6_addr);
  EXPECT_FALSE(peer_address(s6).v4);
  EXPECT_EQ(to_string(peer_address(s6)), "fe80::1");
}

TEST(PeerPolicy, Ranges) {
  EXPECT_TRUE(range("127.0.0.1/32").contains(addr("127.0.0.1")));
  EXPECT_FALSE(range("127.0.0.1/32").contains(addr("127.0.0.2")));
  EXPECT_TRUE(range("10.20.0.0/16").contains(addr("10.20.255.1")));
  EXPECT_FALSE(range("10.20.0.0/16").contains(addr("10.21.0.1")));
  EXPECT_TRUE(range("10.20.128.0/17").contains(addr("10.20.200.1")));
  EXPECT_FALSE(range("10.20.128.0/17").contains(addr("10.20.100.1")));
  EXPECT_TRUE(range("0.0.0.0/0").contains(addr("203.0.113.9")));
  EXPECT_FALSE(range("0.0.0.0/0").contains(addr("::1"))) << "an IPv4 range holds no IPv6 address";
  EXPECT_TRUE(range("192.168.7.12").contains(addr("192.168.7.12")));
  EXPECT_EQ(range("192.168.7.12").prefix, 32);
  EXPECT_TRUE(range("fe80::/10").contains(addr("fe80::abcd")));
  EXPECT_FALSE(range("fe80::/10").contains(addr("fec0::1")));
  EXPECT_EQ(range("::1").prefix, 128);
  EXPECT_TRUE(range("::ffff:10.0.0.0/104").contains(addr("10.9.9.9")));
  EXPECT_EQ(range("::ffff:10.0.0.0/104").prefix, 8);

  std::string why;
  EXPECT_FALSE(parse_range("plc.rig", why));
  EXPECT_NE(why.find("not a numeric"), std::string::npos);
  EXPECT_FALSE(parse_range("10.0.0.0/", why));
  EXPECT_FALSE(parse_range("10.0.0.0/-1", why));
  EXPECT_FALSE(parse_range("10.0.0.0/33", why));
  EXPECT_FALSE(parse_range("::/129", why));
  EXPECT_FALSE(parse_range("10.0.0.1/8", why));
  EXPECT_NE(why.find("10.0.0.0/8"), std::string::npos) << why;
}

TEST(PeerPolicy, AllowList) {
  EXPECT_TRUE(AllowList().allows(addr("198.51.100.1"))) << "no list: every address";
  const AllowList l({range("127.0.0.1/32"), range("10.0.0.0/8")});
  EXPECT_TRUE(l.allows(addr("127.0.0.1")));
  EXPECT_TRUE(l.allows(addr("10.200.1.1")));
  EXPECT_FALSE(l.allows(addr("127.0.0.2")));
  EXPECT_FALSE(l.allows(addr("::1")));
}

constexpr std::int64_t s = 1'000'000'000;

TEST(PeerPolicy, EvictsTheOldestSilentConnectionFirst) {
  const ConnectionView c[] = {
      {addr("127.0.0.1"), 1 * s, 99 * s},  // the PLC, idle longest of the active ones
      {addr("127.0.0.2"), 5 * s, 0},       // silent since 5 s
      {addr("127.0.0.3"), 3 * s, 0},       // silent since 3 s: the oldest silent
      {addr("127.0.0.4"), 2 * s, 100 * s},
  };
  const Eviction e = choose_eviction(c, addr("127.0.0.5"));
  EXPECT_EQ(e.index, 2u);
  EXPECT_EQ(e.reason, EvictReason::never_requested);
}

TEST(PeerPolicy, AFastPollerCannotEvictASlowPlcOnItsOwnAddress) {
  // The PLC (one connection) polled 150 ms ago; two fast pollers hold two
  // connections each and polled just now: the PLC is idle longest, but its
  // address holds the fewest connections.
  const ConnectionView c[] = {
      {addr("127.0.0.1"), 1 * s, 100 * s - 150'000'000}, {addr("127.0.0.2"), 2 * s, 100 * s - 10'000'000},
      {addr("127.0.0.2"), 2 * s, 100 * s - 20'000'000},  {addr("127.0.0.3"), 2 * s, 100 * s - 30'000'000},
      {addr("127.0.0.3"), 2 * s, 100 * s - 40'000'000},
  };
  Eviction e = choose_eviction(c, addr("127.0.0.4"));
  EXPECT_EQ(e.index, 4u) << "the idle-longest of the addresses holding two";
  EXPECT_EQ(e.reason, EvictReason::idle_longest);
  // A newcomer from an address holding one already counts as two.
  const ConnectionView d[] = {
      {addr("127.0.0.1"), 1 * s, 100 * s - 150'000'000},
      {addr("127.0.0.2"), 2 * s, 100 * s - 10'000'000},
      {addr("127.0.0.3"), 2 * s, 100 * s - 40'000'000},
  };
  e = choose_eviction(d, addr("127.0.0.2"));
  EXPECT_EQ(e.index, 1u) << "its own address's connection, not the PLC's";
  // Only when every address holds one is it the idle-longest overall.
  e = choose_eviction(d, addr("127.0.0.9"));
  EXPECT_EQ(e.index, 0u);
}

TEST(PeerPolicy, ReplacementWithinOneAddress) {
  const ConnectionView c[] = {
      {addr("127.0.0.2"), 1 * s, 50 * s},
      {addr("127.0.0.1"), 1 * s, 10 * s},
      {addr("127.0.0.2"), 2 * s, 40 * s},
  };
  const std::size_t same[] = {0, 2};
  Eviction e = choose_replacement(c, same);
  EXPECT_EQ(e.index, 2u) << "idle longest of that address; the other address is never touched";
  const ConnectionView d[] = {
      {addr("127.0.0.2"), 1 * s, 50 * s},
      {addr("127.0.0.2"), 2 * s, 0},
  };
  const std::size_t both[] = {0, 1};
  e = choose_replacement(d, both);
  EXPECT_EQ(e.index, 1u);
  EXPECT_EQ(e.reason, EvictReason::never_requested);
}

}  // namespace
}  // namespace mwd::daemon::plc
