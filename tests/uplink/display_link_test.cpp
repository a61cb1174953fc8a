// mwd-uplink's link to mwdd's display socket, where it can be tested
// without mwdd (the rest is in the uplink's integration tests).
#include "uplink/display_link.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace mwd::uplink {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(DisplayLink, ASocketThatCannotBeMadeIsLoggedOnceAndRetried) {
  DisplayLink link("/nonexistent/mwdd-display.sock", {});
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &old), 0);
  ::testing::internal::CaptureStderr();  // opens its file before the limit
  rlimit none = old;
  none.rlim_cur = 0;  // no new descriptor at all: socket() fails with EMFILE
  ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &none), 0);
  link.service(false, false, 0.0);
  const double retry = link.timeout(0.0);
  link.service(false, false, 10.0);  // tried again, still failing: no second line
  ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &old), 0);
  link.service(false, false, 20.0);  // socket() works, connect() does not: the same outage
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_FALSE(link.connected());
  EXPECT_GT(retry, 0.0);
  EXPECT_LE(retry, 5.0);
  EXPECT_EQ(count(err, "cannot make a socket to reach mwdd's display socket"), 1u) << err;
  EXPECT_EQ(count(err, std::strerror(EMFILE)), 1u) << err;
  EXPECT_EQ(count(err, "cannot reach mwdd's display socket"), 0u) << err;
}

}  // namespace
}  // namespace mwd::uplink
