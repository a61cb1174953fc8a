#include "drivers/can/can_codec.hpp"

#include <gtest/gtest.h>

namespace mwd::drivers::can {
namespace {

CanLinkConfig node5() {
  CanLinkConfig c;
  c.interface = "vcan0";
  c.node_id = 5;
  return c;
}

TEST(CanCodec, DefaultIdentifiersFollowCanopenPredefinedSet) {
  const CanCodec codec(node5());
  EXPECT_EQ(codec.sync().id, 0x080u);
  EXPECT_EQ(codec.sync().len, 0);
  EXPECT_EQ(codec.tpdo1({}, 0).id, 0x185u);
  EXPECT_EQ(codec.tpdo2({}, 0).id, 0x285u);
  EXPECT_EQ(codec.heartbeat(NmtState::operational).id, 0x705u);
  EXPECT_EQ(codec.emcy(0, 0).id, 0x085u);
  const CanFrame nmt = codec.nmt(NmtCommand::start, 5);
  EXPECT_EQ(nmt.id, 0x000u);
  ASSERT_EQ(nmt.len, 2);
  EXPECT_EQ(nmt.data[0], 0x01);
  EXPECT_EQ(nmt.data[1], 0x05);
}

TEST(CanCodec, Tpdo1IsThreeLittleEndianInt16AndCounter) {
  const CanCodec codec(node5());
  const CanFrame f = codec.tpdo1({1000, -1000, 16384}, 42);
  ASSERT_EQ(f.len, 7);
  const std::uint8_t expect[7] = {0xE8, 0x03, 0x18, 0xFC, 0x00, 0x40, 42};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(f.data[i], expect[i]) << "byte " << i;
  const DecodedMessage m = codec.decode_from_tool(f);
  ASSERT_EQ(m.status, DecodeStatus::ok);
  EXPECT_EQ(m.kind, MessageKind::gravity_half);
  EXPECT_EQ(m.g, (std::array<std::int16_t, 3>{1000, -1000, 16384}));
  EXPECT_EQ(m.counter, 42);
}

// can.temperature: 8-byte TPDOs, the 8th byte of TPDO1 the temperature's low
// byte and of TPDO2 its high byte; without it the 7-byte TPDOs of today, and
// each length is refused where the other is configured.
TEST(CanCodec, TheTemperatureRidesInTheTpdosEighthBytes) {
  CanLinkConfig c = node5();
  c.temperature = true;
  const CanCodec codec(c);
  const std::int16_t t = 8725;  // 87.25 degC = 0x2215
  const CanFrame f1 = codec.tpdo1({1000, -1000, 16384}, 42, t), f2 = codec.tpdo2({1, 2, 3}, 42, t);
  ASSERT_EQ(f1.len, 8);
  ASSERT_EQ(f2.len, 8);
  EXPECT_EQ(f1.data[6], 42);
  EXPECT_EQ(f1.data[7], 0x15);
  EXPECT_EQ(f2.data[7], 0x22);
  const DecodedMessage m1 = codec.decode_from_tool(f1), m2 = codec.decode_from_tool(f2);
  ASSERT_EQ(m1.status, DecodeStatus::ok);
  EXPECT_EQ(m1.temperature_byte, 0x15);
  EXPECT_EQ(m2.temperature_byte, 0x22);
  EXPECT_EQ(m1.g, (std::array<std::int16_t, 3>{1000, -1000, 16384}));
  const CanCodec without(node5());
  EXPECT_EQ(without.tpdo1({}, 0, t).len, 7) << "off: today's 7-byte TPDOs, the temperature not sent";
  EXPECT_EQ(without.decode_from_tool(f1).status, DecodeStatus::wrong_length);
  EXPECT_EQ(codec.decode_from_tool(without.tpdo1({}, 0)).status, DecodeStatus::wrong_length);
  // CAN FD: bytes 13 and 14 of the one frame, little-endian.
  c.fd = true;
  const CanCodec fd(c);
  const CanFrame f = fd.fd_sample({1, 2, 3}, {4, 5, 6}, 9, -1234);
  EXPECT_EQ(f.data[13], 0x2E);
  EXPECT_EQ(f.data[14], 0xFB);
  EXPECT_EQ(fd.decode_from_tool(f).temperature, -1234);
}

TEST(CanCodec, Tpdo2RoundTripsExtremes) {
  const CanCodec codec(node5());
  const std::array<std::int16_t, 3> h{-32768, 32767, 0};
  const DecodedMessage m = codec.decode_from_tool(codec.tpdo2(h, 255));
  ASSERT_EQ(m.status, DecodeStatus::ok);
  EXPECT_EQ(m.kind, MessageKind::field_half);
  EXPECT_EQ(m.h, h);
  EXPECT_EQ(m.counter, 255);
}

TEST(CanCodec, WrongLengthRemoteExtendedAndUnknownAreRejected) {
  const CanCodec codec(node5());
  CanFrame f = codec.tpdo1({1, 2, 3}, 1);
  f.len = 6;
  EXPECT_EQ(codec.decode_from_tool(f).status, DecodeStatus::wrong_length);
  f.len = 8;
  EXPECT_EQ(codec.decode_from_tool(f).status, DecodeStatus::wrong_length);
  f.len = 7;
  f.remote = true;
  EXPECT_EQ(codec.decode_from_tool(f).status, DecodeStatus::remote_frame);
  f.remote = false;
  f.extended = true;
  EXPECT_EQ(codec.decode_from_tool(f).status, DecodeStatus::extended_id);
  f.extended = false;
  f.id = 0x186;
  EXPECT_EQ(codec.decode_from_tool(f).status, DecodeStatus::unknown_id);
  f.id = 0x185;
  f.fd = true;
  EXPECT_EQ(codec.decode_from_tool(f).status, DecodeStatus::wrong_format);
}

TEST(CanCodec, HeartbeatStatesAndBadStateByte) {
  const CanCodec codec(node5());
  for (NmtState s : {NmtState::boot_up, NmtState::stopped, NmtState::operational, NmtState::pre_operational}) {
    const DecodedMessage m = codec.decode_from_tool(codec.heartbeat(s));
    ASSERT_EQ(m.status, DecodeStatus::ok);
    EXPECT_EQ(m.kind, MessageKind::heartbeat);
    EXPECT_EQ(m.nmt_state, s);
  }
  CanFrame f = codec.heartbeat(NmtState::operational);
  f.data[0] = 0x06;
  EXPECT_EQ(codec.decode_from_tool(f).status, DecodeStatus::bad_value);
  f.len = 2;
  EXPECT_EQ(codec.decode_from_tool(f).status, DecodeStatus::wrong_length);
}

TEST(CanCodec, EmcyCodeAndRegister) {
  const CanCodec codec(node5());
  const DecodedMessage m = codec.decode_from_tool(codec.emcy(0x8130, 0x11));
  ASSERT_EQ(m.status, DecodeStatus::ok);
  EXPECT_EQ(m.kind, MessageKind::emcy);
  EXPECT_EQ(m.emcy_code, 0x8130);
  EXPECT_EQ(m.emcy_register, 0x11);
}

TEST(CanCodec, ConfiguredIdentifiersReplaceTheDefaults) {
  CanLinkConfig c = node5();
  c.tpdo1_id = 0x1A0;
  c.tpdo2_id = 0x2A0;
  c.sync_id = 0x081;
  const CanCodec codec(c);
  EXPECT_EQ(codec.tpdo1({}, 0).id, 0x1A0u);
  EXPECT_EQ(codec.sync().id, 0x081u);
  CanFrame old = CanCodec(node5()).tpdo1({}, 0);
  EXPECT_EQ(codec.decode_from_tool(old).status, DecodeStatus::unknown_id);
  EXPECT_EQ(codec.decode_from_tool(codec.tpdo2({}, 0)).kind, MessageKind::field_half);
}

TEST(CanCodec, ScaleMultipliesAndSaturates) {
  CanLinkConfig c = node5();
  c.g_scale = 2.0;
  const CanCodec codec(c);
  const DecodedMessage m = codec.decode_from_tool(codec.tpdo1({100, -20000, 20000}, 0));
  EXPECT_EQ(m.g, (std::array<std::int16_t, 3>{200, -32768, 32767}));
}

TEST(CanCodec, FdSampleCarriesAllSix) {
  CanLinkConfig c = node5();
  c.fd = true;
  const CanCodec codec(c);
  const CanFrame f = codec.fd_sample({1, -2, 3}, {-4, 5, -6}, 9);
  EXPECT_TRUE(f.fd);
  EXPECT_EQ(f.id, 0x185u);
  EXPECT_EQ(f.len, 16);
  const DecodedMessage m = codec.decode_from_tool(f);
  ASSERT_EQ(m.status, DecodeStatus::ok);
  EXPECT_EQ(m.kind, MessageKind::full_sample);
  EXPECT_EQ(m.g, (std::array<std::int16_t, 3>{1, -2, 3}));
  EXPECT_EQ(m.h, (std::array<std::int16_t, 3>{-4, 5, -6}));
  EXPECT_EQ(m.counter, 9);
  CanFrame classic = f;
  classic.fd = false;
  EXPECT_EQ(codec.decode_from_tool(classic).status, DecodeStatus::wrong_format);
}

TEST(CanCodec, MasterSideDecodesSyncAndNmt) {
  const CanCodec codec(node5());
  EXPECT_EQ(codec.decode_from_master(codec.sync()).kind, MessageKind::sync);
  const DecodedMessage m = codec.decode_from_master(codec.nmt(NmtCommand::reset_node, 0));
  ASSERT_EQ(m.status, DecodeStatus::ok);
  EXPECT_EQ(m.nmt_command, NmtCommand::reset_node);
  EXPECT_EQ(m.nmt_node, 0);
  CanFrame bad = codec.nmt(NmtCommand::start, 5);
  bad.data[0] = 0x03;
  EXPECT_EQ(codec.decode_from_master(bad).status, DecodeStatus::bad_value);
}

}  // namespace
}  // namespace mwd::drivers::can
