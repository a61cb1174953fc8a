#include "daemon/base/outbound_buffer.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <string>

namespace mwd::daemon {
namespace {

// A connected pair of non-blocking Unix stream sockets with a small send buffer.
struct SocketPair {
  int writer = -1;
  int reader = -1;
  SocketPair() {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, fds) != 0) {
      ADD_FAILURE() << "socketpair: " << errno;
      return;
    }
    writer = fds[0];
    reader = fds[1];
    const int small = 4096;
    ::setsockopt(writer, SOL_SOCKET, SO_SNDBUF, &small, sizeof small);
  }
  ~SocketPair() {
    if (writer >= 0) ::close(writer);
    if (reader >= 0) ::close(reader);
  }
  SocketPair(const SocketPair&) = delete;
  SocketPair& operator=(const SocketPair&) = delete;

  // Everything that is readable now.
  std::string drain() const {
    std::string got;
    char buf[65536];
    while (true) {
      const ssize_t n = ::recv(reader, buf, sizeof buf, MSG_DONTWAIT);
      if (n <= 0) break;
      got.append(buf, static_cast<std::size_t>(n));
    }
    return got;
  }
};

std::string pattern(std::size_t n, std::size_t seed) {
  std::string s(n, '\0');
  for (std::size_t i = 0; i < n; ++i) s[i] = static_cast<char>('a' + (seed + i * 7) % 26);
  return s;
}

TEST(OutboundBuffer, QueuesUpToItsLimitAndRefusesWholeChunksPastIt) {
  OutboundBuffer out(10);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(out.enqueue("123456"), EnqueueStatus::queued);
  EXPECT_TRUE(out.has_room_for(4));
  EXPECT_FALSE(out.has_room_for(5));
  EXPECT_EQ(out.enqueue("abcde"), EnqueueStatus::over_limit);
  EXPECT_EQ(out.pending_bytes(), 6u);  // nothing of the refused chunk
  EXPECT_EQ(out.enqueue("abcd"), EnqueueStatus::queued);
  EXPECT_EQ(out.pending_bytes(), 10u);
  EXPECT_EQ(out.enqueue("x"), EnqueueStatus::over_limit);
  EXPECT_EQ(out.enqueue(""), EnqueueStatus::queued);
}

TEST(OutboundBuffer, SendsEverythingInOrderAndEmpties) {
  SocketPair p;
  OutboundBuffer out(1024);
  ASSERT_EQ(out.enqueue("hello "), EnqueueStatus::queued);
  ASSERT_EQ(out.enqueue("world\n"), EnqueueStatus::queued);
  const SendOutcome r = out.send_queued(p.writer);
  EXPECT_EQ(r.status, SendStatus::sent_all);
  EXPECT_FALSE(r.interest_changed);  // it never waited
  EXPECT_FALSE(out.wants_writable());
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(out.pending_bytes(), 0u);
  EXPECT_EQ(p.drain(), "hello world\n");
  // An empty queue sends nothing and succeeds.
  EXPECT_EQ(out.send_queued(p.writer).status, SendStatus::sent_all);
}

TEST(OutboundBuffer, AFullSocketAsksForWritableOnceAndReleasesItWhenDrained) {
  SocketPair p;
  const std::string data = pattern(1 << 20, 3);
  OutboundBuffer out(data.size());
  ASSERT_EQ(out.enqueue(data), EnqueueStatus::queued);

  SendOutcome r = out.send_queued(p.writer);
  ASSERT_EQ(r.status, SendStatus::would_block);
  EXPECT_TRUE(r.interest_changed);
  EXPECT_TRUE(out.wants_writable());
  const std::size_t left = out.pending_bytes();
  EXPECT_GT(left, 0u);
  EXPECT_LT(left, data.size());
  // The limit counts only what is still unsent.
  EXPECT_TRUE(out.has_room_for(data.size() - left));
  EXPECT_FALSE(out.has_room_for(data.size() - left + 1));

  r = out.send_queued(p.writer);  // still full: no change of interest
  EXPECT_EQ(r.status, SendStatus::would_block);
  EXPECT_FALSE(r.interest_changed);

  std::string got;
  for (int i = 0; i < 10000 && !out.empty(); ++i) {
    got += p.drain();
    r = out.send_queued(p.writer);
    ASSERT_NE(r.status, SendStatus::peer_gone);
  }
  ASSERT_TRUE(out.empty());
  EXPECT_EQ(r.status, SendStatus::sent_all);
  EXPECT_TRUE(r.interest_changed);
  EXPECT_FALSE(out.wants_writable());
  got += p.drain();
  EXPECT_EQ(got, data);
}

TEST(OutboundBuffer, AClosedPeerIsReportedWithItsErrorAndNoSignal) {
  SocketPair p;
  OutboundBuffer out(64);
  ASSERT_EQ(out.enqueue("lost"), EnqueueStatus::queued);
  ::close(p.reader);
  p.reader = -1;
  const SendOutcome r = out.send_queued(p.writer);  // SIGPIPE would end the test
  EXPECT_EQ(r.status, SendStatus::peer_gone);
  EXPECT_EQ(r.error, EPIPE);
  EXPECT_FALSE(r.interest_changed);
}

TEST(OutboundBuffer, AnInvalidDescriptorIsABrokenPeer) {
  OutboundBuffer out(64);
  ASSERT_EQ(out.enqueue("x"), EnqueueStatus::queued);
  const SendOutcome r = out.send_queued(-1);
  EXPECT_EQ(r.status, SendStatus::peer_gone);
  EXPECT_EQ(r.error, EBADF);
}

// Queueing while earlier bytes are half written (the compaction path): a
// long stream through a small limit arrives whole and in order.
TEST(OutboundBuffer, InterleavedQueueingAndPartialSendsKeepTheStreamIntact) {
  SocketPair p;
  OutboundBuffer out(16384);
  std::string sent, got;
  std::size_t refused = 0;
  for (std::size_t i = 0; i < 20000; ++i) {
    const std::string chunk = pattern(1 + (i * 131) % 700, i);
    switch (out.enqueue(chunk)) {
      case EnqueueStatus::queued: sent += chunk; break;
      case EnqueueStatus::over_limit: ++refused; break;
      case EnqueueStatus::no_memory: FAIL() << "no memory";
    }
    ASSERT_LE(out.pending_bytes(), out.limit());
    ASSERT_NE(out.send_queued(p.writer).status, SendStatus::peer_gone);
    if (i % 64 == 0) got += p.drain();  // the reader lags well behind
  }
  for (int i = 0; i < 10000 && !out.empty(); ++i) {
    got += p.drain();
    ASSERT_NE(out.send_queued(p.writer).status, SendStatus::peer_gone);
  }
  got += p.drain();
  EXPECT_GT(refused, 0u);  // the limit was reached on the way
  EXPECT_EQ(got.size(), sent.size());
  EXPECT_EQ(got, sent);
}

TEST(OutboundBuffer, DiscardForgetsTheBytesAndTheWritableInterest) {
  SocketPair p;
  const std::string data = pattern(1 << 20, 5);
  OutboundBuffer out(data.size());
  ASSERT_EQ(out.enqueue(data), EnqueueStatus::queued);
  ASSERT_EQ(out.send_queued(p.writer).status, SendStatus::would_block);
  ASSERT_TRUE(out.wants_writable());
  out.discard_queued();
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(out.wants_writable());
  EXPECT_TRUE(out.has_room_for(data.size()));
  EXPECT_TRUE(out.reserve_bytes(4096));
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace mwd::daemon
