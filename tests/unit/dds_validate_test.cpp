// Sample validation of every hil.idl type: NaN, infinity, out of range and unknown enum values
// are reported with the first bad field. No DDS entity here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "interfaces/dds/validate.hpp"
#include "tests/interop/samples.hpp"

namespace hil::dds {
namespace {

// Stores a raw value in an enum field without forming an out-of-range enum value in C++.
template <typename E>
void SetRaw(E& e, std::int32_t v) {
  static_assert(sizeof(E) == sizeof v);
  std::memcpy(&e, &v, sizeof v);
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <typename T, typename F>
void ExpectRejected(F mutate, const char* field, int index = -1) {
  T s = interop::Make<T>();
  ASSERT_TRUE(Validate(s).ok()) << Validate(s).ToString();
  mutate(s);
  const Validation v = Validate(s);
  ASSERT_FALSE(v.ok()) << "expected " << field << " to be rejected";
  EXPECT_STREQ(v.field, field) << v.ToString();
  EXPECT_EQ(v.index, index) << v.ToString();
}

TEST(Validate, EveryReferenceSampleIsValid) {
  EXPECT_TRUE(Validate(interop::MakeSensorReadings()).ok());
  EXPECT_TRUE(Validate(interop::MakeGroundTruth()).ok());
  EXPECT_TRUE(Validate(interop::MakeWinchSpeedInstructions()).ok());
  EXPECT_TRUE(Validate(interop::MakeWinchStates()).ok());
  EXPECT_TRUE(Validate(interop::MakeMissionCommand()).ok());
  EXPECT_TRUE(Validate(interop::MakeMissionAck()).ok());
  EXPECT_TRUE(Validate(interop::MakeMissionStatus()).ok());
  EXPECT_TRUE(Validate(interop::MakeAlarm()).ok());
  EXPECT_TRUE(Validate(interop::MakeNodeHealth()).ok());
  EXPECT_TRUE(Validate(interop::MakeCanBusLoad()).ok()) << Validate(interop::MakeCanBusLoad()).ToString();
}

TEST(Validate, SensorReadings) {
  using T = hil_SensorReadings;
  ExpectRejected<T>([](T& s) { s.depth_m[3] = kNaN; }, "depth_m", 3);
  ExpectRejected<T>([](T& s) { s.depth_m[1] = kInf; }, "depth_m", 1);
  ExpectRejected<T>([](T& s) { s.depth_m[0] = -0.5; }, "depth_m", 0);
  ExpectRejected<T>([](T& s) { s.heel_rad = -kInf; }, "heel_rad");
  ExpectRejected<T>([](T& s) { s.trim_rad = 0.2; }, "trim_rad");  // > 10 deg
  ExpectRejected<T>([](T& s) { s.out_of_range_flags = 64; }, "out_of_range_flags");
  ExpectRejected<T>([](T& s) { s.sample_time_ns = -1; }, "sample_time_ns");
}

TEST(Validate, GroundTruth) {
  using T = hil_GroundTruth;
  ExpectRejected<T>([](T& s) { s.depth_m = kNaN; }, "depth_m");
  ExpectRejected<T>([](T& s) { s.heel_rate_rad_per_s = kInf; }, "heel_rate_rad_per_s");
  ExpectRejected<T>([](T& s) { s.cable_tension_n[5] = -1.0; }, "cable_tension_n", 5);
  ExpectRejected<T>([](T& s) { s.cable_length_m[7] = kNaN; }, "cable_length_m", 7);
  ExpectRejected<T>([](T& s) { s.load_pressure_pa[2] = 6e7; }, "load_pressure_pa", 2);
  ExpectRejected<T>([](T& s) { s.trim_rad = 2.0; }, "trim_rad");
}

TEST(Validate, WinchSpeedInstructions) {
  using T = hil_WinchSpeedInstructions;
  ExpectRejected<T>([](T& s) { s.speed_m_per_min[4] = kNaN; }, "speed_m_per_min", 4);
  ExpectRejected<T>([](T& s) { s.speed_m_per_min[0] = 11.0; }, "speed_m_per_min", 0);
  ExpectRejected<T>([](T& s) { s.ideal_speed_m_per_min = kInf; }, "ideal_speed_m_per_min");
  ExpectRejected<T>([](T& s) { SetRaw(s.phase, 5); }, "phase");
  ExpectRejected<T>([](T& s) { SetRaw(s.phase, -1); }, "phase");
}

// A join report may say "paced by my SYNCs" (next_step -2, node::kPacedBySync); nothing else
// may ask for a step at or before the one it reports.
TEST(Validate, LockstepDoneNextStep) {
  hil_LockstepDone d{};
  std::strncpy(d.node_name, "hil-speed-controller", sizeof d.node_name - 1);
  d.step = -1;
  d.next_step = 0;
  EXPECT_TRUE(Validate(d).ok()) << Validate(d).ToString();
  d.next_step = -2;
  EXPECT_TRUE(Validate(d).ok()) << Validate(d).ToString();
  d.next_step = -1;
  EXPECT_FALSE(Validate(d).ok());
  d.step = 3;
  d.next_step = -2;
  EXPECT_FALSE(Validate(d).ok()) << "only a join may be paced by SYNC";
  EXPECT_STREQ(Validate(d).field, "next_step");
  d.next_step = 3;
  EXPECT_FALSE(Validate(d).ok());
  d.next_step = 4;
  EXPECT_TRUE(Validate(d).ok());
}

TEST(Validate, WinchStates) {
  using T = hil_WinchStates;
  ExpectRejected<T>([](T& s) { s.speed_rad_per_s[6] = kNaN; }, "speed_rad_per_s", 6);
  ExpectRejected<T>([](T& s) { s.valve_v[1] = 12.0; }, "valve_v", 1);
  ExpectRejected<T>([](T& s) { s.load_pressure_pa[0] = -kInf; }, "load_pressure_pa", 0);
  ExpectRejected<T>([](T& s) { SetRaw(s.drive_state[3], 4); }, "drive_state", 3);
  ExpectRejected<T>([](T& s) { s.fault_flags[2] = 0x200; }, "fault_flags", 2);  // bits 0..8 only
}

TEST(Validate, MissionCommand) {
  using T = hil_MissionCommand;
  ExpectRejected<T>([](T& s) { SetRaw(s.kind, 5); }, "kind");
  ExpectRejected<T>([](T& s) { s.target_depth_m = kNaN; }, "target_depth_m");
  ExpectRejected<T>([](T& s) { s.target_depth_m = 120.0; }, "target_depth_m");  // START: 0..100
  ExpectRejected<T>([](T& s) { s.speed_m_per_min = 4.0; }, "speed_m_per_min");
  ExpectRejected<T>([](T& s) { s.speed_m_per_min = -kInf; }, "speed_m_per_min");
  ExpectRejected<T>([](T& s) { s.issuer[0] = '\0'; }, "issuer");
}

TEST(Validate, MissionAckAndAlarmStrings) {
  ExpectRejected<hil_MissionAck>([](hil_MissionAck& s) { s.publish_time_ns = -5; }, "publish_time_ns");
  ExpectRejected<hil_Alarm>([](hil_Alarm& s) { SetRaw(s.severity, 4); }, "severity");
  ExpectRejected<hil_Alarm>([](hil_Alarm& s) { s.source[0] = '\0'; }, "source");
}

TEST(Validate, MissionStatus) {
  using T = hil_MissionStatus;
  ExpectRejected<T>([](T& s) { SetRaw(s.state, 7); }, "state");
  ExpectRejected<T>([](T& s) { s.depth_m = kNaN; }, "depth_m");
  ExpectRejected<T>([](T& s) { s.planned_depth_m = kInf; }, "planned_depth_m");
  ExpectRejected<T>([](T& s) { s.speed_m_per_min = -1.0; }, "speed_m_per_min");
}

TEST(Validate, NodeHealth) {
  using T = hil_NodeHealth;
  ExpectRejected<T>([](T& s) { SetRaw(s.role, 6); }, "role");
  ExpectRejected<T>([](T& s) { SetRaw(s.state, 5); }, "state");
  ExpectRejected<T>([](T& s) { s.node_name[0] = '\0'; }, "node_name");
  ExpectRejected<T>([](T& s) { s.loop_period_ns = -1; }, "loop_period_ns");
  ExpectRejected<T>([](T& s) { s.jitter_max_ns = s.jitter_min_ns - 1; }, "jitter_max_ns");
}

TEST(Validate, CanBusLoad) {
  using T = hil_CanBusLoad;
  ExpectRejected<T>([](T& s) { s.sample_time_ns = -1; }, "sample_time_ns");
  ExpectRejected<T>([](T& s) { s.node_name[0] = '\0'; }, "node_name");
  ExpectRejected<T>([](T& s) { s.bus[0] = '\0'; }, "bus");
  ExpectRejected<T>([](T& s) { std::memset(s.bus, 'u', sizeof s.bus); }, "bus");  // no terminator
  ExpectRejected<T>([](T& s) { s.window_ns = 0; }, "window_ns");
  ExpectRejected<T>([](T& s) { s.window_ns = -1'000'000'000; }, "window_ns");
  ExpectRejected<T>([](T& s) { s.bitrate_bps = 0.0; }, "bitrate_bps");
  ExpectRejected<T>([](T& s) { s.bitrate_bps = 2e6; }, "bitrate_bps");  // not classic CAN
  ExpectRejected<T>([](T& s) { s.bitrate_bps = kNaN; }, "bitrate_bps");
  ExpectRejected<T>([](T& s) { s.load_pct = kNaN; }, "load_pct");
  ExpectRejected<T>([](T& s) { s.load_pct = kInf; }, "load_pct");
  ExpectRejected<T>([](T& s) { s.load_pct = -0.5; }, "load_pct");
  // A fraction instead of a percentage, or a load of another window or bit rate.
  ExpectRejected<T>([](T& s) { s.load_pct /= 100.0; }, "load_pct");
  ExpectRejected<T>([](T& s) { s.window_ns /= 2; }, "load_pct");
  ExpectRejected<T>([](T& s) { s.bits += 1000; }, "load_pct");
}

TEST(Validate, CanBusLoadAcceptsAnIdleBusAndAnOverloadedEmulatedOne) {
  hil_CanBusLoad s = interop::MakeCanBusLoad();
  s.frames = s.bits = 0;
  s.load_pct = 0.0;
  EXPECT_TRUE(Validate(s).ok()) << Validate(s).ToString();
  // UDP and virtual buses have no physical limit: more than 100 % is a measurement, not an error.
  s.frames = 20'000;
  s.bits = 2'700'000;
  s.load_pct = 270.0;
  EXPECT_TRUE(Validate(s).ok()) << Validate(s).ToString();
  s.bitrate_bps = 125'000.0;
  s.load_pct = 2160.0;
  EXPECT_TRUE(Validate(s).ok()) << Validate(s).ToString();
  s.load_pct = 216.0;
  EXPECT_EQ(Validate(s).ToString(), "load_pct = 216: expected bits / (bitrate_bps * window_ns * 1e-9) * 100");
}

// Found by tests/fuzz (dds_validate): step * step_period_ns overflowed int64 (undefined
// behaviour; with wrap-around a forged tick of step 2^62, period 4 and time 0 passed).
TEST(Validate, LockstepTickWhoseStepTimeOverflowsIsRefused) {
  hil_LockstepTick t{};
  t.step = std::int64_t{1} << 62;
  t.step_period_ns = 4;
  t.sample_time_ns = 0;
  const Validation v = Validate(t);
  EXPECT_FALSE(v.ok());
  EXPECT_STREQ(v.field, "sample_time_ns");
  t.step = 7;
  t.step_period_ns = 5'000'000;
  t.sample_time_ns = 35'000'000;
  EXPECT_TRUE(Validate(t).ok()) << Validate(t).ToString();
}

TEST(Validate, MessageNamesFieldValueAndExpected) {
  hil_SensorReadings s = interop::MakeSensorReadings();
  s.depth_m[2] = 150.0;
  EXPECT_EQ(Validate(s).ToString(), "depth_m[2] = 150: expected finite, 0..100 m");
  EXPECT_EQ(Validate(interop::MakeSensorReadings()).ToString(), "ok");
}

}  // namespace
}  // namespace hil::dds
