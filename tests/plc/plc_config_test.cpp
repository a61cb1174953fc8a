#include "daemon/plc/plc_config.hpp"

#include <gtest/gtest.h>

#include "daemon/config_reader.hpp"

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
  EXPECT_EQ(c.tcp.max_clients, 8u);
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
  EXPECT_NE(error_of("[plc]\nportt = 1\n").find("plc.portt: unknown key"), std::string::npos);
}

}  // namespace
}  // namespace mwd::daemon::plc
