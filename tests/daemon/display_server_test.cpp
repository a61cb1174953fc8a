// The display server tells the daemon how promptly its clients need lines:
// the client count and the highest SURVEY rate any client takes, after
// every connect, disconnect and watch command. The pipeline batches frames
// on it (none / throttled clients only / one taking every frame).
#include "daemon/display_server.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>

#include "daemon/base/event_loop.hpp"
#include "daemon/pipeline.hpp"

namespace mwd::daemon {
namespace {

constexpr double kUnthrottled = std::numeric_limits<double>::infinity();

class DisplayServerDemand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("mwdd-display-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    DisplayConfig cfg;
    cfg.path = (dir_ / "display.sock").string();
    cfg.mode = 0600;
    server_ = std::make_unique<DisplayServer>(
        loop_, cfg, [](const DisplayCommand&) { return std::string(); }, [] { return std::string("{}\n"); });
    server_->on_demand([this](std::size_t clients, double max_rate_hz) {
      clients_ = clients;
      max_rate_ = max_rate_hz;
      ++reports_;
    });
    server_->open();
    loop_.add_timer(0.002, [this] {
      if (until_() || std::chrono::steady_clock::now() > deadline_) loop_.stop();
    });
  }
  void TearDown() override {
    server_->close();
    std::filesystem::remove_all(dir_);
  }

  // Runs the loop until the condition holds (or 5 s); returns whether it held.
  bool run_until(std::function<bool()> cond) {
    until_ = std::move(cond);
    deadline_ = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    if (!until_()) loop_.run();
    return until_();
  }

  int connect_client() {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    const std::string path = (dir_ / "display.sock").string();
    std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
    EXPECT_EQ(::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0) << std::strerror(errno);
    return fd;
  }
  static void send_line(int fd, const std::string& line) {
    const std::string l = line + "\n";
    ASSERT_EQ(::write(fd, l.data(), l.size()), static_cast<ssize_t>(l.size()));
  }
  bool demand_is(std::size_t clients, double max_rate) {
    return run_until([=, this] { return clients_ == clients && max_rate_ == max_rate; });
  }

  std::filesystem::path dir_;
  EventLoop loop_;
  std::unique_ptr<DisplayServer> server_;
  std::function<bool()> until_ = [] { return true; };
  std::chrono::steady_clock::time_point deadline_;
  std::size_t clients_ = 99;
  double max_rate_ = -1.0;
  int reports_ = 0;
};

TEST_F(DisplayServerDemand, FollowsClientsAndTheirWatchRates) {
  const int a = connect_client();
  EXPECT_TRUE(demand_is(1, kUnthrottled)) << "a new client takes every frame until it throttles";
  send_line(a, R"({"cmd":"watch","rate_hz":5})");
  EXPECT_TRUE(demand_is(1, 5.0)) << clients_ << " clients, " << max_rate_ << " Hz";

  const int b = connect_client();
  EXPECT_TRUE(demand_is(2, kUnthrottled));
  send_line(b, R"({"cmd":"watch","rate_hz":20})");
  EXPECT_TRUE(demand_is(2, 20.0));
  send_line(b, R"({"cmd":"watch","rate_hz":0})");  // 0: every frame again
  EXPECT_TRUE(demand_is(2, kUnthrottled));

  ::close(b);
  EXPECT_TRUE(demand_is(1, 5.0)) << "the remaining client's rate";
  ::close(a);
  EXPECT_TRUE(demand_is(0, 0.0));
}

TEST_F(DisplayServerDemand, ABadWatchCommandLeavesTheRate) {
  const int a = connect_client();
  send_line(a, R"({"cmd":"watch","rate_hz":2})");
  ASSERT_TRUE(demand_is(1, 2.0));
  const int before = reports_;
  send_line(a, R"({"cmd":"watch","rate_hz":"fast"})");
  send_line(a, R"({"cmd":"status"})");
  const auto settle = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  run_until([settle] { return std::chrono::steady_clock::now() > settle; });
  EXPECT_EQ(server_->bad_commands(), 1u) << "the bad command was read and refused";
  EXPECT_EQ(max_rate_, 2.0);
  EXPECT_EQ(reports_, before);
  ::close(a);
}

TEST(OutputPlan, FollowsTheFastestClient) {
  using W = Pipeline::OutputWakeups;
  constexpr std::int64_t ms = 1'000'000;
  const auto none = Pipeline::output_plan_for(0, 0.0);
  EXPECT_EQ(none.wakeups, W::none) << "no client: batches, the I/O loop on its timer";
  EXPECT_EQ(none.batch_ns, 100 * ms);
  const auto watch = Pipeline::output_plan_for(1, 5.0);  // mwdctl watch at its default 5 Hz
  EXPECT_EQ(watch.wakeups, W::per_batch);
  EXPECT_EQ(watch.batch_ns, 100 * ms) << "half of a 5 Hz client's period";
  const auto ten = Pipeline::output_plan_for(3, 10.0);
  EXPECT_EQ(ten.wakeups, W::per_batch);
  EXPECT_EQ(ten.batch_ns, 50 * ms) << "10 Hz: half its period";
  EXPECT_EQ(Pipeline::output_plan_for(1, 1.0).batch_ns, 100 * ms) << "never longer than 100 ms";
  EXPECT_EQ(Pipeline::output_plan_for(1, 10.5).wakeups, W::per_frame);
  EXPECT_EQ(Pipeline::output_plan_for(2, kUnthrottled).wakeups, W::per_frame) << "a client taking every frame";
}

}  // namespace
}  // namespace mwd::daemon
