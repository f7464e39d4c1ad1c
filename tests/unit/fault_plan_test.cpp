// Unit tests of a scenario's fault plan and reactions (config/scenario.cpp, config/fault_plan):
// every kind with its parameters, and every bad plan (unknown kind, a time past the end, a
// winch or signal that does not exist, two faults on one signal at once, a reaction that names
// no alarm or no fault) refused with the file, key, value and what was expected.
#include <gtest/gtest.h>

#include <vector>

#include <cmath>
#include <string>

#include "config/params_loader.hpp"
#include "config/scenario.hpp"
#include "hil.h"
#include "hil_alarm_names.hpp"

namespace hil::config {
namespace {

constexpr const char* kFile = "f.yaml";

std::string With(const std::string& faults, const std::string& reactions = "") {
  return "name: f\nduration_s: 300\ninitial: {depth_m: 20}\n"
         "mission:\n  - {at_s: 0, command: start, target_depth_m: 25, speed_m_per_min: 1.5}\n"
         "faults:\n" +
         faults + (reactions.empty() ? "" : "reactions:\n" + reactions);
}

Scenario Parse(const std::string& text) { return ParseScenario(text, kFile, DefaultCriteria(DefaultParams())); }

ConfigError ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return ConfigError("", "", "", "no error", "");
}

TEST(FaultPlan, EveryKindParsesWithItsParameters) {
  const Scenario s =
      Parse(With("  - {kind: sensor_bias, target: depth2, at_s: 10, duration_s: 20, value: 0.2}\n"
                 "  - {kind: sensor_drift, target: heel, at_s: 10, rate: 0.01}\n"
                 "  - {kind: sensor_gain, target: speed_T3, at_s: 10, factor: 0.9}\n"
                 "  - {kind: sensor_noise, target: pressure_M1, at_s: 10, std: 1e5}\n"
                 "  - {kind: sensor_stuck, target: depth1, at_s: 10, value: 21}\n"
                 "  - {kind: sensor_frozen, target: depth3, at_s: 10}\n"
                 "  - {kind: sensor_spikes, target: trim, at_s: 10, amplitude: 2, rate_hz: 0.5}\n"
                 "  - {kind: sensor_dropout, target: sensor_readings, at_s: 100, duration_s: 5}\n"
                 "  - {kind: valve_stuck, target: T1, at_s: 10}\n"
                 "  - {kind: valve_inverted, target: T2, at_s: 10}\n"
                 "  - {kind: valve_gain, target: T3, at_s: 10, factor: 0.5}\n"
                 "  - {kind: leakage, target: T4, at_s: 10, factor: 3}\n"
                 "  - {kind: supply_pressure, target: M1, at_s: 10, factor: 0.8}\n"
                 "  - {kind: brake_stuck_on, target: M2, at_s: 10}\n"
                 "  - {kind: brake_fails, target: M3, at_s: 10}\n"
                 "  - {kind: drive_emcy, target: T1, at_s: 10}\n"
                 "  - {kind: drive_heartbeat_stop, target: T2, at_s: 10}\n"
                 "  - {kind: drive_reboot, target: T3, at_s: 10, duration_s: 0.1}\n"
                 "  - {kind: cable_snap, target: M4, at_s: 200}\n"
                 "  - {kind: anchor_drag, target: M1, at_s: 100, duration_s: 60, rate: 0.5}\n"
                 "  - {kind: buoyancy_change, at_s: 50, value: -5}\n"
                 "  - {kind: current_gust, at_s: 50, duration_s: 30, value: 0.5, direction_deg: 90}\n"
                 "  - {kind: can_loss, target: from_plant, at_s: 10, every_nth: 20}\n"
                 "  - {kind: can_delay, target: from_cabinet, at_s: 10, delay_s: 0.005, jitter_s: 0.002}\n"
                 "  - {kind: can_duplicate, target: bus, at_s: 10, share: 0.1}\n"
                 "  - {kind: can_reorder, target: T1, at_s: 10}\n"
                 "  - {kind: can_corrupt, target: speed_controller, at_s: 10, share: 0.001}\n"
                 "  - {kind: can_hold, target: T3, at_s: 10, duration_s: 1}\n"
                 "  - {kind: can_bus_off, target: M4, at_s: 20, duration_s: 1}\n"
                 "  - {kind: can_inject, target: to_plant, at_s: 10, can_id: 0x201, data: [0, 1, 255], rate_hz: 50}\n"
                 "  - {kind: can_babble, at_s: 10, can_id: 1, rate_hz: 5000}\n"
                 "  - {kind: can_bus_load, at_s: 10, percent: 60}\n"
                 "  - {kind: can_error_frames, target: to_cabinet, at_s: 10, rate_hz: 100}\n"
                 "  - {kind: dds_loss, target: hil/sensor_readings, at_s: 10, duration_s: 5, share: 0.5}\n"
                 "  - {kind: dds_out_of_range, target: hil/sensor_readings, at_s: 20, field: heel, value: 20}\n"));
  // Every kind but the node faults and the DDS delays and replays, which need real time (below).
  std::vector<FaultKind> lockstep_kinds;
  for (FaultKind k : AllFaultKinds())
    if (!IsNodeFault(k) && k != FaultKind::kDdsDelay && k != FaultKind::kDdsStale) lockstep_kinds.push_back(k);
  ASSERT_EQ(s.faults.size(), lockstep_kinds.size());
  for (std::size_t i = 0; i < s.faults.size(); ++i) EXPECT_EQ(s.faults[i].kind, lockstep_kinds[i]) << i;
  const FaultSpec& bias = s.faults[0];
  EXPECT_EQ(bias.signal, FaultSignal::kDepth);
  EXPECT_EQ(bias.index, 1);
  EXPECT_EQ(bias.start_s, 10.0);
  EXPECT_EQ(bias.end_s, 30.0);
  EXPECT_EQ(bias.value, 0.2);
  EXPECT_TRUE(std::isinf(s.faults[1].end_s));  // no duration: until the end
  EXPECT_EQ(s.faults[2].signal, FaultSignal::kSpeed);
  EXPECT_EQ(s.faults[2].index, 2);
  EXPECT_EQ(s.faults[3].signal, FaultSignal::kPressure);
  EXPECT_EQ(s.faults[3].index, 4);
  EXPECT_EQ(s.faults[7].signal, FaultSignal::kSensorReadings);
  EXPECT_FALSE(s.faults[8].has_value);
  EXPECT_EQ(s.faults[15].index, 0);
  EXPECT_DOUBLE_EQ(s.faults[17].end_s, 10.1);
  EXPECT_EQ(s.faults[18].index, 7);
  EXPECT_EQ(s.faults[19].index, 4);
  EXPECT_EQ(s.faults[19].rate, 0.5);
  EXPECT_EQ(s.faults[20].target, "platform");
  EXPECT_EQ(s.faults[21].target, "lake");
  EXPECT_EQ(s.faults[21].direction_deg, 90.0);
  EXPECT_EQ(s.faults[22].bus, FaultBusTarget::kFromPlant);
  EXPECT_EQ(s.faults[22].every_nth, 20u);
  EXPECT_EQ(s.faults[23].delay_s, 0.005);
  EXPECT_EQ(s.faults[25].bus, FaultBusTarget::kNode);
  EXPECT_EQ(s.faults[25].index, 0);
  EXPECT_EQ(s.faults[26].index, 8) << "the speed controller";
  EXPECT_EQ(s.faults[29].can_id, 0x201u);
  EXPECT_EQ(s.faults[29].dlc, 3);
  EXPECT_EQ(s.faults[29].data[2], 255);
  EXPECT_EQ(s.faults[30].bus, FaultBusTarget::kBus) << "injections go to both sides by default";
  EXPECT_EQ(s.faults[31].value, 60.0);
  EXPECT_EQ(s.faults[32].bus, FaultBusTarget::kToCabinet);
  EXPECT_EQ(s.faults[32].rate_hz, 100.0);
  EXPECT_TRUE(IsBusFault(s.faults[32].kind));
  EXPECT_EQ(s.faults[33].share, 0.5);
  EXPECT_TRUE(IsDdsFault(s.faults[33].kind));
  EXPECT_EQ(s.faults[34].signal, FaultSignal::kHeel);
  EXPECT_EQ(s.faults[34].value, 20.0);
  for (FaultKind k : AllFaultKinds()) EXPECT_NE(FaultKindName(k), "?");
}

TEST(FaultPlan, NodeFaultsNeedRealTimeAndTheirDurations) {
  const std::string rt = "name: f\nmode: realtime\nduration_s: 60\ninitial: {depth_m: 20}\nmission: []\nfaults:\n";
  const Scenario s = Parse(rt +
                           "  - {kind: node_kill, target: speed_controller, at_s: 10}\n"
                           "  - {kind: node_stop, target: master, at_s: 20, duration_s: 1}\n"
                           "  - {kind: node_restart, target: master, at_s: 30, duration_s: 2}\n");
  ASSERT_EQ(s.faults.size(), 3u);
  EXPECT_EQ(s.faults[0].kind, FaultKind::kNodeKill);
  EXPECT_TRUE(std::isinf(s.faults[0].end_s));
  EXPECT_EQ(s.faults[1].target, "master");
  EXPECT_DOUBLE_EQ(s.faults[2].end_s, 32.0);
  EXPECT_EQ(ErrorOf(With("  - {kind: node_kill, target: speed_controller, at_s: 10}\n")).key(), "faults[0].kind")
      << "lockstep refuses node faults";
  EXPECT_EQ(ErrorOf(rt + "  - {kind: node_stop, target: master, at_s: 10}\n").key(), "faults[0].duration_s");
  EXPECT_EQ(ErrorOf(rt + "  - {kind: node_kill, target: master, at_s: 10, duration_s: 3}\n").key(),
            "faults[0].duration_s");
  EXPECT_EQ(ErrorOf(rt + "  - {kind: node_kill, target: simulator, at_s: 10}\n").key(), "faults[0].target");
  EXPECT_EQ(ErrorOf(rt + "  - {kind: node_stop, target: master, at_s: 10, duration_s: 5}\n"
                         "  - {kind: node_restart, target: master, at_s: 12, duration_s: 1}\n")
                .key(),
            "faults[1]")
      << "one fault on a node's process at a time";
}

TEST(FaultPlan, DdsDelaysAndReplaysNeedRealTime) {
  const std::string rt = "name: f\nmode: realtime\nduration_s: 60\ninitial: {depth_m: 20}\nmission: []\nfaults:\n";
  const Scenario s = Parse(rt +
                           "  - {kind: dds_delay, target: hil/sensor_readings, at_s: 10, duration_s: 3, delay_s: 0.5}\n"
                           "  - {kind: dds_stale, target: hil/sensor_readings, at_s: 20, duration_s: 3, age_s: 2}\n");
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_EQ(s.faults[0].delay_s, 0.5);
  EXPECT_EQ(s.faults[1].age_s, 2.0);
  EXPECT_EQ(ErrorOf(With("  - {kind: dds_delay, target: hil/sensor_readings, at_s: 10, delay_s: 0.5}\n")).key(),
            "faults[0].kind")
      << "lockstep refuses a delay";
  EXPECT_EQ(ErrorOf(With("  - {kind: dds_stale, target: hil/sensor_readings, at_s: 10, age_s: 1}\n")).key(),
            "faults[0].kind");
}

TEST(FaultPlan, BadDdsFaultsAreRefusedWithTheKey) {
  EXPECT_EQ(ErrorOf(With("  - {kind: dds_loss, target: hil/ground_truth, at_s: 10, share: 0.5}\n")).key(),
            "faults[0].target")
      << "only the plant's sensor readings cross the bridge";
  EXPECT_EQ(ErrorOf(With("  - {kind: dds_loss, target: hil/sensor_readings, at_s: 10}\n")).key(), "faults[0]");
  EXPECT_EQ(ErrorOf(With("  - {kind: dds_loss, target: hil/sensor_readings, at_s: 0, share: 1}\n")).key(),
            "faults[0].at_s");
  EXPECT_EQ(ErrorOf(With("  - {kind: dds_out_of_range, target: hil/sensor_readings, at_s: 10, value: 1}\n")).key(),
            "faults[0].field");
  EXPECT_EQ(ErrorOf(With("  - {kind: dds_out_of_range, target: hil/sensor_readings, at_s: 10, field: speed_T1, "
                         "value: 1}\n"))
                .key(),
            "faults[0].field")
      << "a winch's speed is on CAN, not in the sensor readings";
  EXPECT_EQ(ErrorOf(With("  - {kind: dds_loss, target: hil/sensor_readings, at_s: 10, duration_s: 5, share: 1}\n"
                         "  - {kind: dds_out_of_range, target: hil/sensor_readings, at_s: 12, field: depth1, "
                         "value: 150}\n"))
                .key(),
            "faults[1]")
      << "one bridge fault on a topic at a time";
  EXPECT_EQ(ErrorOf(With("  - {kind: can_error_frames, target: T1, at_s: 10, rate_hz: 10}\n")).key(),
            "faults[0].target")
      << "error frames go to a side, not from a node";
}

TEST(FaultPlan, BadCanFaultsAreRefusedWithTheKey) {
  EXPECT_EQ(ErrorOf(With("  - {kind: can_loss, target: from_plant, at_s: 10}\n")).key(), "faults[0]")
      << "neither share nor every_nth";
  EXPECT_EQ(ErrorOf(With("  - {kind: can_loss, target: from_plant, at_s: 10, share: 0.1, every_nth: 3}\n")).key(),
            "faults[0]");
  EXPECT_EQ(ErrorOf(With("  - {kind: can_loss, target: to_plant, at_s: 10, share: 0.1}\n")).key(), "faults[0].target");
  EXPECT_EQ(ErrorOf(With("  - {kind: can_bus_off, target: from_plant, at_s: 10}\n")).key(), "faults[0].target")
      << "bus-off is of a node";
  EXPECT_EQ(ErrorOf(With("  - {kind: can_inject, target: T1, at_s: 10, can_id: 1, rate_hz: 1}\n")).key(),
            "faults[0].target");
  EXPECT_EQ(ErrorOf(With("  - {kind: can_inject, at_s: 10, can_id: 0x800, rate_hz: 1}\n")).key(), "faults[0].can_id");
  EXPECT_EQ(ErrorOf(With("  - {kind: can_inject, at_s: 10, can_id: 1, rate_hz: 1, data: [1, 256]}\n")).key(),
            "faults[0].data[1]");
  EXPECT_EQ(ErrorOf(With("  - {kind: can_inject, at_s: 10, can_id: 1, rate_hz: 1, data: [0,0,0,0,0,0,0,0,0]}\n")).key(),
            "faults[0].data");
  EXPECT_EQ(ErrorOf(With("  - {kind: can_delay, target: bus, at_s: 10, delay_s: 0}\n")).key(), "faults[0].delay_s");
  EXPECT_EQ(ErrorOf(With("  - {kind: can_hold, target: T1, at_s: 0}\n")).key(), "faults[0].at_s")
      << "the frames of joining pass";
  EXPECT_EQ(ErrorOf(With("  - {kind: can_loss, target: bus, at_s: 10, every_nth: 2.5}\n")).key(),
            "faults[0].every_nth");
  EXPECT_EQ(ErrorOf(With("  - {kind: can_hold, target: T1, at_s: 10, duration_s: 5}\n"
                         "  - {kind: can_hold, target: T1, at_s: 12}\n"))
                .key(),
            "faults[1]")
      << "two holds of one node at once";
}

TEST(FaultPlan, ReactionsParseAndNameTheirCriteria) {
  const Scenario s = Parse(With("  - {kind: sensor_bias, target: depth2, at_s: 60, value: 0.2}\n",
                                "  - {alarm: depth_meter_disagree, within_s: 2}\n"
                                "  - {no_alarm: depth_lost}\n"
                                "  - {mission_state: emergency_stop, within_s: 1, fault: 0}\n"
                                "  - {no_critical_before: true}\n"));
  ASSERT_EQ(s.reactions.size(), 4u);
  EXPECT_EQ(s.reactions[0].kind, ReactionKind::kAlarm);
  EXPECT_EQ(s.reactions[0].alarm, static_cast<std::uint32_t>(hil_ALARM_DEPTH_METER_DISAGREE));
  EXPECT_EQ(s.reactions[0].Name(0), "reaction[0] alarm depth_meter_disagree within 2 s");
  EXPECT_EQ(s.reactions[1].alarm, static_cast<std::uint32_t>(hil_ALARM_DEPTH_LOST));
  EXPECT_EQ(s.reactions[2].state, static_cast<std::uint8_t>(hil_MISSION_EMERGENCY_STOP));
  EXPECT_EQ(s.reactions[3].Name(3), "reaction[3] no critical alarm before fault 0");
  // Every name fits the verdict's criterion name.
  for (std::size_t i = 0; i < s.reactions.size(); ++i)
    EXPECT_LT(s.reactions[i].Name(i).size(), sizeof(hil_Criterion{}.name)) << i;
}

// The alarm names are generated from idl/hil.idl: spot checks against the generated C.
TEST(FaultPlan, AlarmNamesAreTheContractsCodes) {
  const auto code = [](const std::string& name) -> long {
    for (const AlarmName& a : kAlarmNames)
      if (name == a.name) return a.code;
    return -1;
  };
  EXPECT_EQ(code("emergency_stop"), hil_ALARM_EMERGENCY_STOP);
  EXPECT_EQ(code("depth_meter_disagree"), hil_ALARM_DEPTH_METER_DISAGREE);
  EXPECT_EQ(code("drive8_lost"), hil_ALARM_DRIVE8_LOST);
  EXPECT_EQ(code("instructions_lost"), hil_ALARM_INSTRUCTIONS_LOST);
  EXPECT_EQ(code("plant_diverged"), hil_ALARM_PLANT_DIVERGED);
  EXPECT_EQ(code("no_such_alarm"), -1);
}

struct BadPlan {
  const char* name;
  std::string text;
  const char* key;
  const char* value;
  const char* problem;
};

class FaultPlanErrors : public ::testing::TestWithParam<BadPlan> {};

TEST_P(FaultPlanErrors, NameTheKeyValueAndProblem) {
  const BadPlan& b = GetParam();
  const ConfigError e = ErrorOf(b.text);
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.key(), b.key) << e.what();
  EXPECT_EQ(e.value(), b.value) << e.what();
  EXPECT_EQ(e.problem(), b.problem) << e.what();
  EXPECT_FALSE(e.expected().empty()) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Bad, FaultPlanErrors,
    ::testing::Values(
        BadPlan{"unknown_kind", With("  - {kind: gremlin, target: T1, at_s: 10}\n"), "faults[0].kind", "gremlin",
                "is not a fault kind"},
        BadPlan{"past_the_end", With("  - {kind: valve_inverted, target: T1, at_s: 300}\n"), "faults[0].at_s", "300",
                "is past the scenario's end"},
        BadPlan{"ends_past_the_end", With("  - {kind: valve_inverted, target: T1, at_s: 200, duration_s: 101}\n"),
                "faults[0].duration_s", "101", "ends past the scenario's end"},
        BadPlan{"no_such_winch", With("  - {kind: valve_inverted, target: T5, at_s: 10}\n"), "faults[0].target", "T5",
                "is not a winch"},
        BadPlan{"no_such_meter", With("  - {kind: sensor_bias, target: depth5, at_s: 10, value: 1}\n"),
                "faults[0].target", "depth5", "is not a signal sensor_bias acts on"},
        BadPlan{"dropout_of_one_meter", With("  - {kind: sensor_dropout, target: depth1, at_s: 10}\n"),
                "faults[0].target", "depth1", "is not a signal sensor_dropout acts on"},
        BadPlan{"bias_out_of_range", With("  - {kind: sensor_bias, target: heel, at_s: 10, value: 20}\n"),
                "faults[0].value", "20", "is out of range"},
        BadPlan{"missing_parameter", With("  - {kind: valve_gain, target: T1, at_s: 10}\n"), "faults[0].factor",
                "<missing>", "is missing"},
        BadPlan{"unknown_parameter", With("  - {kind: valve_inverted, target: T1, at_s: 10, value: 1}\n"),
                "faults[0].value", "1", "is an unknown key"},
        BadPlan{"snap_with_duration", With("  - {kind: cable_snap, target: T1, at_s: 10, duration_s: 5}\n"),
                "faults[0].duration_s", "5", "is given for cable_snap"},
        BadPlan{"two_on_one_signal",
                With("  - {kind: sensor_bias, target: depth2, at_s: 10, duration_s: 50, value: 0.2}\n"
                     "  - {kind: sensor_frozen, target: depth2, at_s: 40}\n"),
                "faults[1]", "sensor_frozen on depth2 from 40 s",
                "overlaps faults[0] (sensor_bias from 10 s) on signal depth2"},
        BadPlan{"stuck_and_inverted_valve",
                With("  - {kind: valve_stuck, target: T3, at_s: 10}\n"
                     "  - {kind: valve_inverted, target: T3, at_s: 100}\n"),
                "faults[1]", "valve_inverted on T3 from 100 s",
                "overlaps faults[0] (valve_stuck from 10 s) on the valve of T3"},
        BadPlan{"brake_on_and_failing",
                With("  - {kind: brake_stuck_on, target: M1, at_s: 10, duration_s: 20}\n"
                     "  - {kind: brake_fails, target: M1, at_s: 29}\n"),
                "faults[1]", "brake_fails on M1 from 29 s",
                "overlaps faults[0] (brake_stuck_on from 10 s) on the brake of M1"},
        BadPlan{"unknown_alarm",
                With("  - {kind: sensor_bias, target: depth2, at_s: 10, value: 0.2}\n",
                     "  - {alarm: gremlins, within_s: 2}\n"),
                "reactions[0].alarm", "gremlins", "is not an alarm"},
        BadPlan{"no_such_fault",
                With("  - {kind: sensor_bias, target: depth2, at_s: 10, value: 0.2}\n",
                     "  - {alarm: depth_lost, within_s: 2, fault: 1}\n"),
                "reactions[0].fault", "1", "is out of range"},
        BadPlan{"two_reactions_in_one",
                With("  - {kind: sensor_bias, target: depth2, at_s: 10, value: 0.2}\n",
                     "  - {alarm: depth_lost, no_alarm: depth_lost, within_s: 2}\n"),
                "reactions[0]", "{alarm: depth_lost, no_alarm: depth_lost, within_s: 2}",
                "names more than one reaction"},
        BadPlan{"unknown_state",
                With("  - {kind: sensor_bias, target: depth2, at_s: 10, value: 0.2}\n",
                     "  - {mission_state: panic, within_s: 2}\n"),
                "reactions[0].mission_state", "panic", "is not a mission state"},
        BadPlan{"timed_reaction_without_time",
                With("  - {kind: sensor_bias, target: depth2, at_s: 10, value: 0.2}\n", "  - {alarm: depth_lost}\n"),
                "reactions[0].within_s", "<missing>", "is missing"}),
    [](const ::testing::TestParamInfo<BadPlan>& i) { return std::string(i.param.name); });

TEST(FaultPlan, AReactionWithoutAFaultIsRefused) {
  const ConfigError e = ErrorOf(
      "name: f\nduration_s: 300\ninitial: {depth_m: 20}\nmission: []\n"
      "reactions:\n  - {alarm: depth_lost, within_s: 2}\n");
  EXPECT_EQ(e.key(), "reactions[0]");
  EXPECT_EQ(e.problem(), "refers to a fault, but the plan has none");
}

TEST(FaultPlan, ConsecutiveFaultsOnOneSignalAreAccepted) {
  const Scenario s =
      Parse(With("  - {kind: sensor_bias, target: depth2, at_s: 10, duration_s: 30, value: 0.2}\n"
                 "  - {kind: sensor_frozen, target: depth2, at_s: 40}\n"));
  EXPECT_EQ(s.faults.size(), 2u);
}

TEST(FaultPlan, TheWholeMessageIsOneLine) {
  const ConfigError e = ErrorOf(With("  - {kind: valve_inverted, target: T5, at_s: 10}\n"));
  EXPECT_STREQ(e.what(),
               "f.yaml: key 'faults[0].target': value 'T5' is not a winch; expected one of T1, T2, T3, T4, M1, M2, M3, "
               "M4");
}

}  // namespace
}  // namespace hil::config
