// Unit tests of the CAN codec (interfaces/can/codec.*) and the candump log format, including
// the bad-input cases: wrong DLC, unknown id, out-of-range and NaN values, error frames, a
// babbling node.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "interfaces/can/candump_log.hpp"
#include "interfaces/can/codec.hpp"

namespace hil::can {
namespace {

TEST(CanCodec, RoundTripsEveryMessage) {
  CanFrame f;
  Message m;
  ASSERT_EQ(Encode(NmtCommand{NmtCommandSpecifier::kStart, 0}, f), Status::kOk);
  EXPECT_EQ(f.id, 0x000u);
  EXPECT_EQ(f.dlc, 2);
  ASSERT_TRUE(Decode(f, m).ok());
  EXPECT_EQ(m.kind, MessageKind::kNmt);
  EXPECT_EQ(m.nmt.command, NmtCommandSpecifier::kStart);

  ASSERT_EQ(Encode(Sync{true, 17}, f), Status::kOk);
  EXPECT_EQ(f.id, 0x080u);
  ASSERT_TRUE(Decode(f, m).ok());
  EXPECT_EQ(m.sync.counter, 17);
  ASSERT_EQ(Encode(Sync{false, 0}, f), Status::kOk);
  EXPECT_EQ(f.dlc, 0);
  ASSERT_TRUE(Decode(f, m).ok());
  EXPECT_FALSE(m.sync.has_counter);

  for (std::uint8_t n = 1; n <= kNumDrives; ++n) {
    ASSERT_EQ(Encode(Rpdo1{n, -0.07312, 1}, f), Status::kOk);
    EXPECT_EQ(f.id, 0x200u + n);
    ASSERT_TRUE(Decode(f, m).ok());
    EXPECT_NEAR(m.rpdo1.valve_v, -0.07312, 0.5e-5);
    EXPECT_EQ(m.rpdo1.node_id, n);

    ASSERT_EQ(Encode(Tpdo1{n, 31.4159, -12.3456e6, 0x0003}, f), Status::kOk);
    EXPECT_EQ(f.id, 0x180u + n);
    ASSERT_TRUE(Decode(f, m).ok());
    EXPECT_NEAR(m.tpdo1.speed_rad_s, 31.4159, 0.001);
    EXPECT_NEAR(m.tpdo1.pressure_pa, -12.3456e6, 0.5);
    EXPECT_EQ(m.tpdo1.status_word, 3);

    ASSERT_EQ(Encode(Emcy{n, 0x8130, 0x11, 2, 0xDEADBEEF}, f), Status::kOk);
    EXPECT_EQ(f.id, 0x080u + n);
    ASSERT_TRUE(Decode(f, m).ok());
    EXPECT_EQ(m.emcy.error_code, 0x8130);
    EXPECT_EQ(m.emcy.vendor_data, 0xDEADBEEFu);

    ASSERT_EQ(Encode(Heartbeat{n, NmtState::kOperational}, f), Status::kOk);
    EXPECT_EQ(f.id, 0x700u + n);
    ASSERT_TRUE(Decode(f, m).ok());
    EXPECT_EQ(m.heartbeat.state, NmtState::kOperational);
  }
}

TEST(CanCodec, ValveResolutionIsTenMicrovolts) {
  CanFrame f;
  Message m;
  for (double v : {1e-5, -1e-5, 0.01234, -0.09999, 9.99999}) {
    ASSERT_EQ(Encode(Rpdo1{1, v, 0}, f), Status::kOk);
    ASSERT_TRUE(Decode(f, m).ok());
    EXPECT_NEAR(m.rpdo1.valve_v, v, 0.5e-5 + 1e-12) << v;
  }
}

TEST(CanCodec, RejectsNaNAndOutOfRangeOnEncode) {
  CanFrame f;
  f.id = 0x555;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Encode(Rpdo1{1, nan, 0}, f), Status::kNaN);
  EXPECT_EQ(Encode(Rpdo1{1, 10.0001, 0}, f), Status::kOutOfRange);
  EXPECT_EQ(Encode(Rpdo1{1, -inf, 0}, f), Status::kOutOfRange);
  EXPECT_EQ(Encode(Tpdo1{1, 50.01, 0, 0}, f), Status::kOutOfRange);
  EXPECT_EQ(Encode(Tpdo1{1, 0, -20.000001e6, 0}, f), Status::kOutOfRange);
  EXPECT_EQ(Encode(Tpdo1{1, nan, 0, 0}, f), Status::kNaN);
  EXPECT_EQ(Encode(Tpdo1{1, 0, nan, 0}, f), Status::kNaN);
  EXPECT_EQ(Encode(Rpdo1{0, 0, 0}, f), Status::kBadNodeId);
  EXPECT_EQ(Encode(Rpdo1{9, 0, 0}, f), Status::kBadNodeId);
  EXPECT_EQ(Encode(Sync{true, 0}, f), Status::kOutOfRange);
  EXPECT_EQ(Encode(Sync{true, 241}, f), Status::kOutOfRange);
  EXPECT_EQ(Encode(NmtCommand{static_cast<NmtCommandSpecifier>(3), 0}, f), Status::kBadEnum);
  EXPECT_EQ(Encode(NmtCommand{NmtCommandSpecifier::kStart, 128}, f), Status::kBadNodeId);
  EXPECT_EQ(Encode(Heartbeat{1, static_cast<NmtState>(1)}, f), Status::kBadEnum);
  EXPECT_EQ(f.id, 0x555u) << "a rejected encode leaves the frame alone";
  // The limits themselves are accepted.
  EXPECT_EQ(Encode(Rpdo1{8, -10.0, 0}, f), Status::kOk);
  EXPECT_EQ(Encode(Tpdo1{8, -50.0, 20e6, 0}, f), Status::kOk);
}

TEST(CanCodec, WrongDlcIsRejectedWithReasonAndCounted) {
  Decoder dec;
  Message m;
  CanFrame f;
  ASSERT_EQ(Encode(Tpdo1{3, 1.0, 1e6, 0}, f), Status::kOk);
  for (std::uint8_t dlc : {0, 2, 7}) {
    CanFrame g = f;
    g.dlc = dlc;
    const DecodeResult r = dec.Decode(g, m);
    EXPECT_EQ(r.status, Status::kWrongDlc);
    EXPECT_STREQ(r.reason, "TPDO1: DLC must be 8");
    EXPECT_EQ(m.kind, MessageKind::kNone);
  }
  CanFrame g = f;
  g.dlc = 9;
  EXPECT_EQ(dec.Decode(g, m).status, Status::kWrongDlc);
  ASSERT_EQ(Encode(Rpdo1{3, 0.0, 0}, f), Status::kOk);
  f.dlc = 8;
  EXPECT_STREQ(dec.Decode(f, m).reason, "RPDO1: DLC must be 6");
  EXPECT_EQ(dec.counters().wrong_dlc, 5u);
  EXPECT_EQ(dec.counters().decoded, 0u);
}

TEST(CanCodec, UnknownIdIsRejectedAndCounted) {
  Decoder dec;
  Message m;
  for (std::uint32_t id : {0x123u, 0x189u, 0x209u, 0x280u + 1, 0x70Fu, 0x7FFu, 0x600u + 1}) {
    CanFrame f;
    f.id = id;
    f.dlc = 8;
    const DecodeResult r = dec.Decode(f, m);
    EXPECT_EQ(r.status, Status::kUnknownId) << std::hex << id;
    EXPECT_STREQ(r.reason, "identifier not in hil.dbc");
  }
  CanFrame eff;
  eff.id = kEffFlag | 0x181;
  eff.dlc = 8;
  EXPECT_EQ(dec.Decode(eff, m).status, Status::kExtendedId);
  CanFrame rtr;
  rtr.id = kRtrFlag | 0x701;
  EXPECT_EQ(dec.Decode(rtr, m).status, Status::kRemoteFrame);
  EXPECT_EQ(dec.counters().unknown_id, 7u);
  EXPECT_EQ(dec.counters().other, 2u);
  EXPECT_EQ(dec.counters().rejected(), 9u);
}

TEST(CanCodec, OutOfRangeRawValuesAreRejectedNeverNaN) {
  Decoder dec;
  Message m;
  CanFrame f;
  ASSERT_EQ(Encode(Rpdo1{2, 0.0, 0}, f), Status::kOk);
  f.data[0] = 0xFF;
  f.data[1] = 0xFF;
  f.data[2] = 0xFF;
  f.data[3] = 0x7F;  // +21474.8 V
  EXPECT_EQ(dec.Decode(f, m).status, Status::kOutOfRange);
  ASSERT_EQ(Encode(Tpdo1{2, 0.0, 0.0, 0}, f), Status::kOk);
  f.data[0] = 0x00;
  f.data[1] = 0x80;  // -65.5 rad/s
  EXPECT_STREQ(dec.Decode(f, m).reason, "TPDO1: motor speed outside -50..50 rad/s");
  ASSERT_EQ(Encode(Tpdo1{2, 0.0, 0.0, 0}, f), Status::kOk);
  f.data[5] = 0x7F;  // 2.1e9 Pa
  EXPECT_EQ(dec.Decode(f, m).status, Status::kOutOfRange);
  ASSERT_EQ(Encode(Sync{true, 1}, f), Status::kOk);
  f.data[0] = 0;
  EXPECT_EQ(dec.Decode(f, m).status, Status::kOutOfRange);
  EXPECT_EQ(dec.counters().out_of_range, 4u);
  // Every 16-bit speed pattern decodes to a finite value or a rejection.
  for (int raw = 0; raw < 65536; ++raw) {
    ASSERT_EQ(Encode(Tpdo1{4, 0.0, 0.0, 0}, f), Status::kOk);
    f.data[0] = static_cast<std::uint8_t>(raw);
    f.data[1] = static_cast<std::uint8_t>(raw >> 8);
    if (dec.Decode(f, m).ok()) {
      ASSERT_TRUE(std::isfinite(m.tpdo1.speed_rad_s));
      ASSERT_LE(std::abs(m.tpdo1.speed_rad_s), kSpeedMax);
    }
  }
}

TEST(CanCodec, ErrorFramesAreRejectedAndDescribed) {
  Decoder dec;
  Message m;
  CanFrame e;
  e.error = true;
  e.id = kErrBusOff | kErrCrtl | kErrRestarted;
  e.dlc = 8;
  e.data[1] = kErrCrtlTxPassive;
  e.data[6] = 130;
  e.data[7] = 7;
  const DecodeResult r = dec.Decode(e, m);
  EXPECT_EQ(r.status, Status::kErrorFrame);
  EXPECT_EQ(dec.counters().error_frames, 1u);
  const ErrorFrameInfo info = DecodeErrorFrame(e);
  EXPECT_TRUE(info.bus_off);
  EXPECT_TRUE(info.restarted);
  EXPECT_TRUE(info.controller_problem);
  EXPECT_TRUE(info.error_passive);
  EXPECT_FALSE(info.no_ack);
  EXPECT_EQ(info.tx_errors, 130);
  EXPECT_EQ(info.rx_errors, 7);
  char buf[128];
  const std::string text = DescribeErrorFrame(e, buf, sizeof buf);
  EXPECT_NE(text.find("bus-off"), std::string::npos) << text;
  EXPECT_NE(text.find("controller restarted"), std::string::npos) << text;
  EXPECT_NE(text.find("error passive"), std::string::npos) << text;
  char tiny[8];
  DescribeErrorFrame(e, tiny, sizeof tiny);
  EXPECT_LT(std::strlen(tiny), sizeof tiny);
}

TEST(CanCodec, RateLimiterRefusesABabblingNode) {
  RateLimiter lim(kSyncPeriodNs, 4);
  int admitted = 0;
  // A babbling node sends 0x181 1000 times within one 5 ms window.
  for (int i = 0; i < 1000; ++i) admitted += lim.Admit(0x181, i * 1000) ? 1 : 0;
  EXPECT_EQ(admitted, 4);
  EXPECT_EQ(lim.refused(), 996u);
  EXPECT_EQ(lim.last_refused_id(), 0x181u);
  EXPECT_TRUE(lim.Admit(0x182, 2000)) << "other ids are not affected";
  EXPECT_TRUE(lim.Admit(0x181, kSyncPeriodNs + 1)) << "the next window admits it again";
}

TEST(CanCandump, FormatsAndParsesLines) {
  CanFrame f;
  f.id = 0x123;
  f.dlc = 4;
  f.data[0] = 0xDE;
  f.data[1] = 0xAD;
  f.data[2] = 0xBE;
  f.data[3] = 0xEF;
  f.stamp_ns = 1700000000123456789;
  char buf[128];
  ASSERT_GT(FormatCandumpLine(f, "vcan0", buf, sizeof buf), 0u);
  EXPECT_STREQ(buf, "(1700000000.123456) vcan0 123#DEADBEEF\n");
  CanFrame g;
  std::string iface;
  ASSERT_TRUE(ParseCandumpLine(buf, g, &iface));
  EXPECT_EQ(iface, "vcan0");
  EXPECT_EQ(g.id, 0x123u);
  EXPECT_EQ(g.dlc, 4);
  EXPECT_EQ(std::memcmp(g.data, f.data, 4), 0);
  EXPECT_EQ(g.stamp_ns, 1700000000123456000);

  CanFrame e;
  e.error = true;
  e.id = kErrBusOff;
  e.dlc = 8;
  FormatCandumpLine(e, "can0", buf, sizeof buf);
  EXPECT_STREQ(buf, "(0000000000.000000) can0 20000040#0000000000000000\n");
  ASSERT_TRUE(ParseCandumpLine(buf, g));
  EXPECT_TRUE(g.error);
  EXPECT_EQ(g.id, kErrBusOff);

  CanFrame x;
  x.id = kEffFlag | 0x1ABCDEF0;
  x.dlc = 0;
  FormatCandumpLine(x, "vcan0", buf, sizeof buf);
  EXPECT_STREQ(buf, "(0000000000.000000) vcan0 1ABCDEF0#\n");
  ASSERT_TRUE(ParseCandumpLine(buf, g));
  EXPECT_EQ(g.id, x.id);

  EXPECT_FALSE(ParseCandumpLine("garbage", g));
  EXPECT_FALSE(ParseCandumpLine("(1.0) vcan0 12#00", g));
  EXPECT_FALSE(ParseCandumpLine("(1.0) vcan0 123#0", g));
  EXPECT_FALSE(ParseCandumpLine("(1.0) vcan0 123#001122334455667788", g));
  EXPECT_EQ(FormatCandumpLine(f, "vcan0", buf, 10), 0u);
}

// Found by tests/fuzz (candump): seconds beyond what int64 ns hold overflowed the stamp (UB,
// aborts under UBSan); a time the stamp cannot hold is refused, the largest one it can is read.
TEST(CanCandump, RefusesATimeBeyondTheStampsRange) {
  CanFrame g;
  EXPECT_FALSE(ParseCandumpLine("(17000000000816.000000) vcan0 123#00", g));
  EXPECT_FALSE(ParseCandumpLine("(99999999999999999999999.0) vcan0 123#00", g));
  EXPECT_FALSE(ParseCandumpLine("(9223372037.000000) vcan0 123#00", g));
  ASSERT_TRUE(ParseCandumpLine("(9223372035.999999) vcan0 123#00", g));
  EXPECT_EQ(g.stamp_ns, 9223372035999999000);
}

}  // namespace
}  // namespace hil::can
