// Unit tests of interfaces/dds/json.hpp: the IDL types as JSON and their JSON Schemas, as the
// recordings (rig/record/topic_recorder.hpp) write them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "interfaces/dds/json.hpp"
#include "tests/unit/alloc_counter.hpp"

namespace {

using nlohmann::json;

TEST(DdsJson, GroundTruthKeepsEveryFieldAndArray) {
  hil_GroundTruth g{};
  g.seq = 7;
  g.sample_time_ns = 1'500'000'000;
  g.publish_time_ns = 42;
  g.depth_m = 12.5;
  for (int i = 0; i < 8; ++i) g.cable_tension_n[i] = 1000.0 * (i + 1);
  const json j = g;
  EXPECT_EQ(j.at("seq"), 7u);
  EXPECT_EQ(j.at("sample_time_ns"), 1'500'000'000);
  EXPECT_EQ(j.at("publish_time_ns"), 42);
  EXPECT_DOUBLE_EQ(j.at("depth_m").get<double>(), 12.5);
  ASSERT_EQ(j.at("cable_tension_n").size(), 8u);
  EXPECT_DOUBLE_EQ(j.at("cable_tension_n")[7].get<double>(), 8000.0);
  EXPECT_EQ(j.at("winch_speed_m_per_min").size(), 8u);
  EXPECT_EQ(j.size(), 13u) << j.dump();  // the IDL struct's 13 members
}

TEST(DdsJson, BoundedStringsStopAtTheirTerminatorOrTheirBound) {
  hil_Alarm a{};
  std::strcpy(a.source, "hil-master");
  std::memset(a.text, 'x', sizeof a.text);  // no terminator at all: a malformed sample
  a.severity = hil_SEVERITY_CRITICAL;
  const json j = a;
  EXPECT_EQ(j.at("source"), "hil-master");
  EXPECT_EQ(j.at("text").get<std::string>().size(), sizeof a.text);
  EXPECT_EQ(j.at("severity"), 3);  // the IDL's declaration order
}

TEST(DdsJson, NonFiniteNumbersBecomeNull) {
  hil_SensorReadings s{};
  s.heel_rad = std::numeric_limits<double>::quiet_NaN();
  const std::string text = json(s).dump();  // what the recording holds
  EXPECT_NE(text.find("\"heel_rad\":null"), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_TRUE(json::parse(text).at("heel_rad").is_null());
}

TEST(DdsJson, VerdictListsOnlyItsValidCriteria) {
  hil_Verdict v{};
  v.criteria_count = 2;
  std::strcpy(v.criteria[0].name, "final_depth_error_m");
  std::strcpy(v.criteria[1].name, "critical_alarms");
  v.criteria[1].passed = true;
  const json j = v;
  ASSERT_EQ(j.at("criteria").size(), 2u);
  EXPECT_EQ(j.at("criteria")[1].at("name"), "critical_alarms");
  EXPECT_TRUE(j.at("criteria")[1].at("passed").get<bool>());
  v.criteria_count = 1000;  // out of range: at most the array's 48
  EXPECT_EQ(json(v).at("criteria").size(), std::size(v.criteria));
  EXPECT_EQ(std::size(v.criteria), 48u);
}

TEST(DdsJson, SchemaDescribesTheSampleTypes) {
  const json s = hil::dds::SchemaOf<hil_WinchStates>("hil::WinchStates");
  EXPECT_EQ(s.at("title"), "hil::WinchStates");
  EXPECT_EQ(s.at("type"), "object");
  const json& p = s.at("properties");
  EXPECT_EQ(p.at("seq").at("type"), "integer");
  EXPECT_EQ(p.at("valve_v").at("type"), "array");
  EXPECT_EQ(p.at("valve_v").at("items").at("type"), "number");
  EXPECT_EQ(p.at("drive_state").at("items").at("type"), "integer");
  const json a = hil::dds::SchemaOf<hil_MissionAck>("hil::MissionAck");
  EXPECT_EQ(a.at("properties").at("accepted").at("type"), "boolean");
  EXPECT_EQ(a.at("properties").at("reason").at("type"), "string");
  // Every property of a sample is in the schema.
  const json ack = hil_MissionAck{};
  for (const auto& [k, v] : ack.items()) EXPECT_TRUE(a.at("properties").contains(k)) << k;
}

TEST(DdsJson, CanBusLoadHasEveryIdlFieldAndItsSchema) {
  hil_CanBusLoad l{};
  std::strcpy(l.node_name, "hil-simulator");
  std::strcpy(l.bus, "udp://20000@127.0.0.1:20001");
  l.window_ns = 1'000'000'000;
  l.frames = 3490;
  l.bits = 418'850;
  l.bitrate_bps = 1e6;
  l.load_pct = 41.885;
  l.errors = 2;
  const json j = l;
  EXPECT_EQ(j.size(), 11u) << j.dump();  // the IDL struct's 11 members
  EXPECT_EQ(j.at("node_name"), "hil-simulator");
  EXPECT_EQ(j.at("bus"), "udp://20000@127.0.0.1:20001");
  EXPECT_EQ(j.at("window_ns"), 1'000'000'000);
  EXPECT_EQ(j.at("frames"), 3490u);
  EXPECT_EQ(j.at("bits"), 418'850u);
  EXPECT_DOUBLE_EQ(j.at("bitrate_bps").get<double>(), 1e6);
  EXPECT_DOUBLE_EQ(j.at("load_pct").get<double>(), 41.885);
  EXPECT_EQ(j.at("errors"), 2u);
  const json s = hil::dds::SchemaOf<hil_CanBusLoad>("hil::CanBusLoad");
  EXPECT_EQ(s.at("title"), "hil::CanBusLoad");
  const json& p = s.at("properties");
  EXPECT_EQ(p.size(), 11u);
  EXPECT_EQ(p.at("node_name").at("type"), "string");
  EXPECT_EQ(p.at("bus").at("type"), "string");
  for (const char* k : {"seq", "sample_time_ns", "publish_time_ns", "window_ns", "frames", "bits", "errors"})
    EXPECT_EQ(p.at(k).at("type"), "integer") << k;
  EXPECT_EQ(p.at("bitrate_bps").at("type"), "number");
  EXPECT_EQ(p.at("load_pct").at("type"), "number");
}

// --- from_json: the inverse of to_json (hil-rig replay) ----------------------------------------

// Every field of each type set to a value unlike its zero (doubles that need all 17 digits).
double D(int k) { return k / 3.0 + 0.1; }
template <std::size_t N>
void Fill(char (&s)[N], const char* text) {
  std::memset(s, 0, N);
  std::strncpy(s, text, N - 1);
}
void Fill(hil_SensorReadings& s) {
  s.seq = 1;
  s.sample_time_ns = 2;
  s.publish_time_ns = 3;
  for (int i = 0; i < 4; ++i) s.depth_m[i] = D(i + 10);
  s.heel_rad = -D(1);
  s.trim_rad = D(2);
  s.out_of_range_flags = 0x11;
}
void Fill(hil_GroundTruth& s) {
  s.seq = 0xFFFFFFFFFFFFFFFFull;
  s.sample_time_ns = std::numeric_limits<std::int64_t>::max();
  s.publish_time_ns = -5;
  s.depth_m = D(1);
  s.heel_rad = D(2);
  s.trim_rad = D(3);
  s.depth_rate_m_per_s = D(4);
  s.heel_rate_rad_per_s = D(5);
  s.trim_rate_rad_per_s = -D(6);
  for (int i = 0; i < 8; ++i) {
    s.cable_tension_n[i] = 1e5 * D(i);
    s.cable_length_m[i] = D(i + 20);
    s.winch_speed_m_per_min[i] = -D(i + 30);
    s.load_pressure_pa[i] = 1e7 * D(i + 40);
  }
}
void Fill(hil_WinchSpeedInstructions& s) {
  s.seq = 4;
  s.sample_time_ns = 5;
  s.publish_time_ns = 6;
  for (int i = 0; i < 8; ++i) s.speed_m_per_min[i] = D(i);
  s.ideal_speed_m_per_min = D(9);
  s.mooring_ideal_speed_m_per_min = D(10);
  s.planned_depth_m = D(11);
  s.phase = hil_DIVE_PHASE_ARRIVED;
  s.adjusting_attitude = true;
}
void Fill(hil_WinchStates& s) {
  s.seq = 7;
  s.sample_time_ns = 8;
  s.publish_time_ns = 9;
  for (int i = 0; i < 8; ++i) {
    s.speed_rad_per_s[i] = D(i);
    s.speed_m_per_min[i] = D(i + 8);
    s.load_pressure_pa[i] = 1e6 * D(i + 16);
    s.valve_v[i] = -D(i + 24);
    s.drive_state[i] = static_cast<hil_DriveState>(1 + i % 3);
    s.fault_flags[i] = static_cast<std::uint32_t>(i + 1);
  }
}
void Fill(hil_MissionCommand& s) {
  s.seq = 10;
  s.sample_time_ns = 11;
  s.publish_time_ns = 12;
  s.command_id = 13;
  Fill(s.issuer, "hil-rig");
  s.kind = hil_COMMAND_EMERGENCY_STOP;
  s.target_depth_m = D(1);
  s.speed_m_per_min = D(2);
}
void Fill(hil_MissionAck& s) {
  s.seq = 14;
  s.sample_time_ns = 15;
  s.publish_time_ns = 16;
  s.command_id = 17;
  Fill(s.issuer, "hil-monitor");
  s.accepted = true;
  Fill(s.reason, "ok: accepted \"quoted\" and \xc3\xa9");
}
void Fill(hil_MissionStatus& s) {
  s.seq = 18;
  s.sample_time_ns = 19;
  s.publish_time_ns = 20;
  s.state = hil_MISSION_EMERGENCY_STOP;
  s.depth_m = D(1);
  s.planned_depth_m = D(2);
  s.target_depth_m = D(3);
  s.speed_m_per_min = D(4);
  s.active_command_id = 21;
  s.phase = hil_DIVE_PHASE_CRUISING;
}
void Fill(hil_Alarm& s) {
  s.seq = 22;
  s.sample_time_ns = 23;
  s.publish_time_ns = 24;
  s.severity = hil_SEVERITY_CRITICAL;
  Fill(s.source, "hil-simulator");
  s.code = 99;
  std::memset(s.text, 'y', sizeof s.text - 1);  // a string at its bound
}
void Fill(hil_NodeHealth& s) {
  s.seq = 25;
  s.sample_time_ns = 26;
  s.publish_time_ns = 27;
  Fill(s.node_name, "hil-speed-controller");
  s.role = hil_ROLE_OTHER;
  s.state = hil_NODE_FAILED;
  s.loop_period_ns = 5'000'000;
  s.jitter_min_ns = -1;
  s.jitter_mean_ns = 2;
  s.jitter_p99_ns = 3;
  s.jitter_max_ns = 4;
  for (int i = 0; i < 24; ++i) s.jitter_histogram[i] = 100u + static_cast<unsigned>(i);
  s.overruns = 5;
  s.messages_sent = 6;
  s.messages_received = 7;
  s.rejected_samples = 8;
  s.deadline_misses = 9;
  s.errors = 10;
  s.input_port_count = 2;
  Fill(s.input_ports[0].port, "can udp://20001@127.0.0.1:20000");
  Fill(s.input_ports[1].port, "hil/winch_speed_instructions");
  for (std::uint32_t i = 0; i < 2; ++i) {
    s.input_ports[i].foreign = 11 + i;
    s.input_ports[i].malformed = 13 + i;
    s.input_ports[i].extra = 15 + i;
    s.input_ports[i].lost = 17 + i;
  }
}
void Fill(hil_CanBusLoad& s) {
  s.seq = 33;
  s.sample_time_ns = 34;
  s.publish_time_ns = 35;
  Fill(s.node_name, "hil-simulator");
  Fill(s.bus, "socketcan://vcan0");
  s.window_ns = 1'000'000'000;
  s.frames = 3490;
  s.bits = 418'850;
  s.bitrate_bps = 1e6;
  s.load_pct = D(41);
  s.errors = 36;
}
void Fill(hil_Verdict& s) {
  s.seq = 28;
  s.sample_time_ns = 29;
  s.publish_time_ns = 30;
  Fill(s.scenario, "short-dive");
  s.passed = true;
  s.samples = 31;
  s.start_depth_m = D(1);
  s.target_depth_m = D(2);
  s.speed_m_per_min = D(3);
  hil_AbsStats* st[] = {&s.depth_error_m, &s.speed_error_m_per_min, &s.speed_error_pct, &s.heel_rad, &s.trim_rad};
  for (int i = 0; i < 5; ++i) *st[i] = {D(10 * i + 1), D(10 * i + 2), D(10 * i + 3), static_cast<std::uint64_t>(i + 1)};
  s.final_depth_error_m = D(4);
  s.critical_alarms = 32;
  s.criteria_count = 5;
  const char* names[] = {"final_depth_error_m", "speed_error_avg_pct", "heel_max_deg", "trim_max_deg",
                         "critical_alarms"};
  for (int i = 0; i < 5; ++i) {
    Fill(s.criteria[i].name, names[i]);
    s.criteria[i].value = D(i + 50);
    s.criteria[i].limit = D(i + 60);
    s.criteria[i].upper_bound = s.criteria[i].evaluated = s.criteria[i].passed = true;
    s.criteria[i].at_s = D(i + 70);
  }
}

// Every leaf of to_json's output differs from the zero sample's, so Fill missed no field.
void ExpectNoZeroLeaf(const json& j, const std::string& at) {
  if (j.is_object() || j.is_array()) {
    for (const auto& [k, v] : j.items()) ExpectNoZeroLeaf(v, at + "." + k);
  } else if (j.is_boolean()) {
    EXPECT_TRUE(j.get<bool>()) << at;
  } else if (j.is_string()) {
    EXPECT_FALSE(j.get<std::string>().empty()) << at;
  } else {
    EXPECT_NE(j.get<double>(), 0.0) << at;
  }
}

template <typename T>
void ExpectRoundTrip(const char* name) {
  SCOPED_TRACE(name);
  T a, b;
  std::memset(&a, 0, sizeof a);  // padding too: the comparison is of every byte
  std::memset(&b, 0, sizeof b);
  Fill(a);
  const json j = a;
  ExpectNoZeroLeaf(j, name);
  from_json(json::parse(j.dump()), b);  // through the text, as in a recording
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << json(b).dump();
  EXPECT_EQ(json(b), j);
}

TEST(DdsJson, FromJsonRoundTripsEveryRecordedTypeByteForByte) {
  ExpectRoundTrip<hil_SensorReadings>("SensorReadings");
  ExpectRoundTrip<hil_GroundTruth>("GroundTruth");
  ExpectRoundTrip<hil_WinchSpeedInstructions>("WinchSpeedInstructions");
  ExpectRoundTrip<hil_WinchStates>("WinchStates");
  ExpectRoundTrip<hil_MissionCommand>("MissionCommand");
  ExpectRoundTrip<hil_MissionAck>("MissionAck");
  ExpectRoundTrip<hil_MissionStatus>("MissionStatus");
  ExpectRoundTrip<hil_Alarm>("Alarm");
  ExpectRoundTrip<hil_NodeHealth>("NodeHealth");
  ExpectRoundTrip<hil_CanBusLoad>("CanBusLoad");
  ExpectRoundTrip<hil_Verdict>("Verdict");
}

// to_json into a document that holds the previous sample of the type (TopicRecorder's way) gives
// the text a fresh document gives: for a filled sample after a zero one and back, strings that
// grow and shrink, and a verdict whose criteria come and go.
template <typename T>
void ExpectInPlaceLikeFresh(const char* name) {
  SCOPED_TRACE(name);
  T zero{}, filled{}, other{};
  Fill(filled);
  Fill(other);
  other.seq = 77;
  json doc;  // null at first, as in `json j = sample`
  for (const T* s : {&zero, &filled, &zero, &other, &filled}) {
    to_json(doc, *s);
    EXPECT_EQ(doc.dump(), json(*s).dump());
  }
}

TEST(DdsJson, ToJsonInPlaceGivesTheTextOfAFreshDocument) {
  ExpectInPlaceLikeFresh<hil_SensorReadings>("SensorReadings");
  ExpectInPlaceLikeFresh<hil_GroundTruth>("GroundTruth");
  ExpectInPlaceLikeFresh<hil_WinchSpeedInstructions>("WinchSpeedInstructions");
  ExpectInPlaceLikeFresh<hil_WinchStates>("WinchStates");
  ExpectInPlaceLikeFresh<hil_MissionCommand>("MissionCommand");
  ExpectInPlaceLikeFresh<hil_MissionAck>("MissionAck");
  ExpectInPlaceLikeFresh<hil_MissionStatus>("MissionStatus");
  ExpectInPlaceLikeFresh<hil_Alarm>("Alarm");
  ExpectInPlaceLikeFresh<hil_NodeHealth>("NodeHealth");
  ExpectInPlaceLikeFresh<hil_CanBusLoad>("CanBusLoad");
  ExpectInPlaceLikeFresh<hil_Verdict>("Verdict");
  // Strings that change length, and criteria that change number.
  hil_Alarm a{};
  Fill(a);
  json doc = a;
  Fill(a.text, "a much longer text than the one before, to make the string grow");
  to_json(doc, a);
  EXPECT_EQ(doc.dump(), json(a).dump());
  Fill(a.text, "x");
  to_json(doc, a);
  EXPECT_EQ(doc.dump(), json(a).dump());
  hil_Verdict v{};
  Fill(v);
  json vdoc = v;
  for (unsigned n : {3u, 0u, 5u, 1u}) {
    v.criteria_count = n;
    to_json(vdoc, v);
    EXPECT_EQ(vdoc.dump(), json(v).dump()) << n << " criteria";
  }
}

// Why in place: a stream of samples of one type converts without heap allocation (the
// recording of every 200 Hz topic in hil-monitor), where a fresh document allocates per member.
TEST(DdsJson, ToJsonInPlaceMakesNoAllocationWhereAFreshDocumentDoes) {
  hil_WinchStates s{};
  Fill(s);
  hil_GroundTruth g{};
  Fill(g);
  json states = s, truth = g;
  std::uint64_t in_place = 0, fresh = 0;
  {
    hil::test::AllocationCounter c;
    for (int i = 0; i < 100; ++i) {
      s.seq = static_cast<std::uint64_t>(i);
      s.valve_v[i % 8] = D(i);
      g.depth_m = D(i);
      to_json(states, s);
      to_json(truth, g);
    }
    in_place = c.Stop();
  }
  {
    hil::test::AllocationCounter c;
    for (int i = 0; i < 100; ++i) {
      const json a = s, b = g;
      EXPECT_TRUE(a.is_object() && b.is_object());
    }
    fresh = c.Stop();
  }
  EXPECT_EQ(in_place, 0u);
  EXPECT_GT(fresh, 100u * 20u);  // dozens of allocations per fresh document
  EXPECT_EQ(states.dump(), json(s).dump());
}

TEST(DdsJson, FromJsonOfAVerdictWithoutCriteria) {
  hil_Verdict a, b;
  std::memset(&a, 0, sizeof a);
  std::memset(&b, 0x5A, sizeof b);
  Fill(a.scenario, "x");
  from_json(json(a), b);  // to_json wrote one empty placeholder criterion
  EXPECT_EQ(b.criteria_count, 0u);
  EXPECT_EQ(std::memcmp(&a.criteria, &b.criteria, sizeof a.criteria), 0);
  EXPECT_STREQ(b.scenario, "x");
}

// The message of the std::invalid_argument that from_json(j) throws ("" if none).
template <typename T>
std::string FromJsonError(const json& j) {
  T s{};
  try {
    from_json(j, s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// A recording made before the input accounting has no input_ports: it reads back with none;
// ports that are there are checked like any field.
TEST(DdsJson, NodeHealthWithoutInputPortsReadsBackWithNone) {
  hil_NodeHealth with{};
  Fill(with);
  json j = with;
  j.erase("input_ports");
  hil_NodeHealth back{};
  back.input_port_count = 3;
  ASSERT_NO_THROW(from_json(j, back));
  EXPECT_EQ(back.input_port_count, 0u);
  EXPECT_EQ(back.input_ports[0].foreign, 0u);
  j["input_ports"] = json::array({{{"port", "p"}, {"foreign", -1}, {"malformed", 0}, {"extra", 0}, {"lost", 0}}});
  EXPECT_NE(FromJsonError<hil_NodeHealth>(j).find("input_ports[0].foreign"), std::string::npos);
  j["input_ports"] = json::array();
  for (int i = 0; i < 7; ++i)
    j["input_ports"].push_back({{"port", "p"}, {"foreign", 0}, {"malformed", 0}, {"extra", 0}, {"lost", 0}});
  EXPECT_NE(FromJsonError<hil_NodeHealth>(j).find("expected an array of 0..6 ports"), std::string::npos);
}

TEST(DdsJson, FromJsonRejectsAnArrayOfTheWrongLength) {
  hil_GroundTruth g{};
  json j = g;
  j["cable_tension_n"].erase(0);
  EXPECT_EQ(FromJsonError<hil_GroundTruth>(j),
            "hil::GroundTruth.cable_tension_n: expected an array of 8 numbers, got 7 items");
  j["cable_tension_n"] = json::array({1, 2, 3, 4, 5, 6, 7, 8, 9});
  EXPECT_NE(FromJsonError<hil_GroundTruth>(j).find("got 9 items"), std::string::npos);
  j["cable_tension_n"] = 5.0;
  EXPECT_NE(FromJsonError<hil_GroundTruth>(j).find("cable_tension_n: expected an array of 8 numbers"),
            std::string::npos);
  json h = hil_NodeHealth{};
  h["jitter_histogram"].push_back(1);
  EXPECT_NE(FromJsonError<hil_NodeHealth>(h).find("hil::NodeHealth.jitter_histogram: expected an array of 24"),
            std::string::npos);
  json v = hil_Verdict{};
  for (int i = 0; i < 48; ++i) v["criteria"].push_back(v["criteria"][0]);  // 49 criteria
  EXPECT_NE(FromJsonError<hil_Verdict>(v).find("hil::Verdict.criteria: expected an array of 0..48"), std::string::npos);
}

TEST(DdsJson, FromJsonRejectsAnEnumOutOfTheIdlRange) {
  json i = hil_WinchSpeedInstructions{};
  i["phase"] = 5;  // DivePhase has 5 values: 0..4
  EXPECT_EQ(FromJsonError<hil_WinchSpeedInstructions>(i),
            "hil::WinchSpeedInstructions.phase: value 5 is out of range: expected a DivePhase 0..4");
  i["phase"] = 4;
  EXPECT_EQ(FromJsonError<hil_WinchSpeedInstructions>(i), "");
  json w = hil_WinchStates{};
  w["drive_state"][3] = -1;
  EXPECT_EQ(FromJsonError<hil_WinchStates>(w),
            "hil::WinchStates.drive_state[3]: value -1 is out of range: expected a DriveState 0..3");
  json h = hil_NodeHealth{};
  h["role"] = 6;
  EXPECT_NE(FromJsonError<hil_NodeHealth>(h).find("hil::NodeHealth.role: value 6"), std::string::npos);
  h["role"] = 1.5;
  EXPECT_NE(FromJsonError<hil_NodeHealth>(h).find("hil::NodeHealth.role: expected a NodeRole"), std::string::npos);
  json a = hil_Alarm{};
  a["severity"] = 4;
  EXPECT_NE(FromJsonError<hil_Alarm>(a).find("hil::Alarm.severity: value 4"), std::string::npos);
}

TEST(DdsJson, FromJsonRejectsAMissingField) {
  json g = hil_GroundTruth{};
  g.erase("trim_rad");
  EXPECT_EQ(FromJsonError<hil_GroundTruth>(g), "hil::GroundTruth.trim_rad: missing");
  json v = hil_Verdict{};
  v["depth_error_m"].erase("count");
  EXPECT_EQ(FromJsonError<hil_Verdict>(v), "hil::Verdict.depth_error_m.count: missing");
  json c = hil_Verdict{};
  c["criteria"][0].erase("evaluated");
  EXPECT_EQ(FromJsonError<hil_Verdict>(c), "hil::Verdict.criteria[0].evaluated: missing");
  EXPECT_NE(FromJsonError<hil_Alarm>(json::array()).find("hil::Alarm: expected an object"), std::string::npos);
}

TEST(DdsJson, FromJsonChecksTypesAndIntegerRanges) {
  json s = hil_SensorReadings{};
  s["seq"] = -1;  // uint64
  EXPECT_NE(FromJsonError<hil_SensorReadings>(s).find("hil::SensorReadings.seq: value -1 is out of range"),
            std::string::npos);
  s["seq"] = 1.5;
  EXPECT_NE(FromJsonError<hil_SensorReadings>(s).find("hil::SensorReadings.seq: expected an integer"),
            std::string::npos);
  s["seq"] = 1;
  s["out_of_range_flags"] = 4294967296ull;  // uint32 + 1
  EXPECT_NE(FromJsonError<hil_SensorReadings>(s).find("out_of_range_flags: value 4294967296 is out of range"),
            std::string::npos);
  s["out_of_range_flags"] = 0;
  s["heel_rad"] = "0.1";
  EXPECT_NE(FromJsonError<hil_SensorReadings>(s).find("hil::SensorReadings.heel_rad: expected a number, got a string"),
            std::string::npos);
  s["heel_rad"] = nullptr;  // to_json's non-finite value
  hil_SensorReadings r{};
  from_json(s, r);
  EXPECT_TRUE(std::isnan(r.heel_rad));
  json a = hil_MissionAck{};
  a["accepted"] = 1;
  EXPECT_NE(FromJsonError<hil_MissionAck>(a).find("hil::MissionAck.accepted: expected a boolean"), std::string::npos);
  // Errors are std::invalid_argument (what hil-rig replay reports as bad input).
  EXPECT_THROW(json(a).get<hil_MissionAck>(), std::invalid_argument);
}

TEST(DdsJson, FromJsonRejectsAMalformedCanBusLoad) {
  const json good = hil_CanBusLoad{};
  EXPECT_EQ(FromJsonError<hil_CanBusLoad>(good), "");
  json j = good;
  j.erase("load_pct");
  EXPECT_EQ(FromJsonError<hil_CanBusLoad>(j), "hil::CanBusLoad.load_pct: missing");
  j = good;
  j["frames"] = -1;  // uint64
  EXPECT_NE(FromJsonError<hil_CanBusLoad>(j).find("hil::CanBusLoad.frames: value -1 is out of range"),
            std::string::npos);
  j = good;
  j["bits"] = 1.5;
  EXPECT_NE(FromJsonError<hil_CanBusLoad>(j).find("hil::CanBusLoad.bits: expected an integer"), std::string::npos);
  j = good;
  j["load_pct"] = "41.9 %";
  EXPECT_NE(FromJsonError<hil_CanBusLoad>(j).find("hil::CanBusLoad.load_pct: expected a number, got a string"),
            std::string::npos);
  j = good;
  j["bus"] = 5;
  EXPECT_NE(FromJsonError<hil_CanBusLoad>(j).find("hil::CanBusLoad.bus: expected a string"), std::string::npos);
  j = good;
  j["window_ns"] = 9223372036854775808ull;  // int64 + 1
  EXPECT_NE(
      FromJsonError<hil_CanBusLoad>(j).find("hil::CanBusLoad.window_ns: value 9223372036854775808 is out of range"),
      std::string::npos);
  EXPECT_NE(FromJsonError<hil_CanBusLoad>(json::array()).find("hil::CanBusLoad: expected an object"),
            std::string::npos);
}

TEST(DdsJson, FromJsonCutsLongStringsAtTheirBoundAndTerminatesThem) {
  json c = hil_MissionCommand{};
  c["issuer"] = std::string(200, 'i');
  hil_MissionCommand m;
  std::memset(&m, 0x7F, sizeof m);
  from_json(c, m);
  EXPECT_EQ(std::strlen(m.issuer), sizeof m.issuer - 1);  // 64 chars and the terminator
  c["issuer"] = "ab";
  std::memset(&m, 0x7F, sizeof m);
  from_json(c, m);
  EXPECT_STREQ(m.issuer, "ab");
  for (std::size_t i = 2; i < sizeof m.issuer; ++i) EXPECT_EQ(m.issuer[i], '\0') << i;
}

}  // namespace
