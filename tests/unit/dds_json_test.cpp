// Unit tests of interfaces/dds/json.hpp: the IDL types as JSON and their JSON Schemas, as the
// recordings (rig/record/topic_recorder.hpp) write them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "interfaces/dds/json.hpp"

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
  v.criteria_count = 1000;  // out of range: at most the array's 8
  EXPECT_EQ(json(v).at("criteria").size(), 8u);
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

}  // namespace
