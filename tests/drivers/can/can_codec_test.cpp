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
