#include "daemon/plc/plc_config.hpp"

#include <gtest/gtest.h>

#include "daemon/base/config_reader.hpp"

namespace mwd::daemon::plc {
namespace {

PlcConfig read(const std::string& text) {
  ConfigReader r = ConfigReader::from_string(text, "test.toml");
  PlcConfig c;
  read_plc_config(r, c);
  r.finish();
  return c;
}

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PlcConfig, Defaults) {
  const PlcConfig c = read("");
  EXPECT_TRUE(c.tcp.enabled);
  EXPECT_EQ(c.tcp.bind, "127.0.0.1");
  EXPECT_EQ(c.tcp.port, 1502);
  EXPECT_EQ(c.tcp.max_clients, 16u);
  EXPECT_EQ(c.tcp.max_per_source, 2u);
  EXPECT_DOUBLE_EQ(c.tcp.first_request_timeout_s, 5.0);
  EXPECT_DOUBLE_EQ(c.tcp.request_timeout_s, 2.0);
  EXPECT_TRUE(c.tcp.allow.empty());
  EXPECT_EQ(c.map.word_order, WordOrder::big);
  EXPECT_FALSE(c.rtu.enabled);
}

TEST(PlcConfig, AllKeys) {
  const PlcConfig c = read(R"([plc]
enabled = true
bind = "0.0.0.0"
port = 5020
max_clients = 3
word_order = "little"
data_valid_ms = 500
idle_timeout_s = 2.5
max_pending_reply_bytes = 1024
max_per_source = 3
first_request_timeout_s = 1.5
request_timeout_s = 0.5
allow = ["10.20.0.0/16", "192.168.7.12", "fe80::/10"]
[plc_rtu]
enabled = true
device = "/dev/ttyUSB0"
baud = 9600
parity = "N"
data_bits = 8
stop_bits = 2
slave_id = 17
rs485 = true
)");
  EXPECT_EQ(c.tcp.bind, "0.0.0.0");
  EXPECT_EQ(c.tcp.port, 5020);
  EXPECT_EQ(c.tcp.max_clients, 3u);
  EXPECT_EQ(c.map.word_order, WordOrder::little);
  EXPECT_EQ(c.map.data_valid_ms, 500);
  EXPECT_DOUBLE_EQ(c.tcp.idle_timeout_s, 2.5);
  EXPECT_EQ(c.tcp.max_pending_reply_bytes, 1024u);
  EXPECT_EQ(c.tcp.max_per_source, 3u);
  EXPECT_DOUBLE_EQ(c.tcp.first_request_timeout_s, 1.5);
  EXPECT_DOUBLE_EQ(c.tcp.request_timeout_s, 0.5);
  ASSERT_EQ(c.tcp.allow.size(), 3u);
  EXPECT_EQ(c.tcp.allow[0].prefix, 16);
  EXPECT_EQ(c.tcp.allow[1].prefix, 32);
  EXPECT_EQ(c.tcp.allow[2].prefix, 10);
  EXPECT_EQ(c.tcp.allow_text[1], "192.168.7.12");
  EXPECT_TRUE(c.rtu.enabled);
  EXPECT_EQ(c.rtu.device, "/dev/ttyUSB0");
  EXPECT_EQ(c.rtu.baud, 9600);
  EXPECT_EQ(c.rtu.parity, 'N');
  EXPECT_EQ(c.rtu.stop_bits, 2);
  EXPECT_EQ(c.rtu.slave_id, 17);
  EXPECT_TRUE(c.rtu.rs485);
}

TEST(PlcConfig, ErrorsNameFileLineKeyAndReason) {
  EXPECT_EQ(error_of("[plc]\nword_order = \"middle\"\n").rfind("test.toml:2: plc.word_order: must be \"big\"", 0), 0u);
  EXPECT_NE(error_of("[plc]\nport = 70000\n").find("test.toml:2: plc.port: must be between 0 and 65535"),
            std::string::npos);
  EXPECT_NE(error_of("[plc]\nbind = \"localhost\"\n").find("plc.bind: must be a numeric"), std::string::npos);
  EXPECT_NE(error_of("[plc]\nmax_clients = 0\n").find("plc.max_clients"), std::string::npos);
  EXPECT_NE(error_of("[plc_rtu]\nenabled = true\n").find("plc_rtu.device: is required"), std::string::npos);
  EXPECT_NE(error_of("[plc_rtu]\nparity = \"X\"\n").find("plc_rtu.parity"), std::string::npos);
  EXPECT_NE(error_of("[plc_rtu]\nslave_id = 248\n").find("plc_rtu.slave_id"), std::string::npos);
  EXPECT_NE(error_of("[plc]\nmax_clients = 4\nmax_per_source = 5\n").find("plc.max_per_source: must not exceed"),
            std::string::npos);
  EXPECT_NE(error_of("[plc]\nrequest_timeout_s = 0\n").find("plc.request_timeout_s"), std::string::npos);
  EXPECT_NE(error_of("[plc]\nallow = []\n").find("test.toml:2: plc.allow: is empty"), std::string::npos);
  EXPECT_NE(error_of("[plc]\nallow = \"10.0.0.0/8\"\n").find("plc.allow: must be an array of strings"),
            std::string::npos);
  EXPECT_NE(error_of("[plc]\nallow = [\"rig-plc\"]\n").find("plc.allow: \"rig-plc\" is not a numeric"),
            std::string::npos);
  EXPECT_NE(error_of("[plc]\nallow = [\"10.0.0.0/33\"]\n").find("prefix length must be 0..32"), std::string::npos);
  EXPECT_NE(error_of("[plc]\nallow = [\"10.1.2.7/24\"]\n").find("the network is 10.1.2.0/24"), std::string::npos);
  EXPECT_NE(error_of("[plc]\nportt = 1\n").find("plc.portt: unknown key"), std::string::npos);
}

}  // namespace
}  // namespace mwd::daemon::plc
