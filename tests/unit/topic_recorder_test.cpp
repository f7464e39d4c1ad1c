// TopicRecorder (rig/record/topic_recorder.hpp): one MCAP channel per topic, each message the
// CDR of its sample with idl/hil.idl as its schema, log and publish times from the sample, and a
// steady stream recorded without allocation.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <span>
#include <string>

#include "hil_idl_text.hpp"
#include "rig/record/mcap_reader.hpp"
#include "rig/record/topic_recorder.hpp"
#include "tests/unit/alloc_counter.hpp"

namespace hil::record {
namespace {

namespace fs = std::filesystem;

fs::path TempFile(const char* name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() /
                       (std::string("hil_topic_recorder_") + info->name() + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir / name;
}

hil_WinchStates States(std::uint64_t seq) {
  hil_WinchStates s{};
  s.seq = seq;
  s.sample_time_ns = static_cast<std::int64_t>(seq) * 5'000'000;
  s.publish_time_ns = 1'000 + static_cast<std::int64_t>(seq);
  for (int i = 0; i < 8; ++i) {
    s.speed_m_per_min[i] = 0.1 * static_cast<double>(seq) + i;
    s.valve_v[i] = -0.01 * static_cast<double>(seq * (i + 1));
  }
  return s;
}

hil_Alarm Alarm(std::uint64_t seq, const char* text) {
  hil_Alarm a{};
  a.seq = seq;
  a.sample_time_ns = static_cast<std::int64_t>(seq) * 5'000'000;  // log times must not go back
  a.severity = hil_SEVERITY_WARNING;
  std::strncpy(a.source, "hil-master", sizeof a.source - 1);
  std::strncpy(a.text, text, sizeof a.text - 1);
  return a;
}

TEST(TopicRecorder, EachSampleIsItsTopicsCdrWithItsTimesAndTheIdlAsSchema) {
  const fs::path path = TempFile("r.mcap");
  std::vector<hil_WinchStates> states;
  std::vector<hil_Alarm> alarms;
  {
    TopicRecorder rec;
    ASSERT_TRUE(rec.Open(path.string()).ok());
    for (std::uint64_t k = 1; k <= 3; ++k) {
      states.push_back(States(k));
      ASSERT_TRUE(rec.Record(states.back()).ok());
      alarms.push_back(Alarm(k, k == 2 ? "a longer alarm text than the others" : "short"));
      ASSERT_TRUE(rec.Record(alarms.back()).ok());
    }
    const auto counts = rec.Counts();
    EXPECT_EQ(counts.at("hil/winch_states"), 3u);
    EXPECT_EQ(counts.at("hil/alarm"), 3u);
    ASSERT_TRUE(rec.Close().ok());
  }
  McapReader r;
  ASSERT_TRUE(r.Open(path.string()).ok());
  McapMessage m;
  std::size_t n_states = 0, n_alarms = 0;
  while (r.Next(m)) {
    const McapChannel& ch = r.channels().at(m.channel_id);
    EXPECT_EQ(ch.message_encoding, "cdr");
    const McapSchema& schema = r.schemas().at(ch.schema_id);
    EXPECT_EQ(schema.encoding, "omgidl");
    EXPECT_EQ(schema.data, kHilIdlText);
    const auto bytes = std::as_bytes(std::span<const char>(m.data.data(), m.data.size()));
    if (ch.topic == "hil/winch_states") {
      EXPECT_EQ(schema.name, "hil::WinchStates");
      hil_WinchStates got{};
      ASSERT_TRUE(dds::ReadCdr(bytes, got));
      ASSERT_LT(n_states, states.size());
      EXPECT_EQ(0, std::memcmp(&got, &states[n_states], sizeof got)) << n_states;
      EXPECT_EQ(m.sequence, got.seq);
      EXPECT_EQ(m.log_time_ns, static_cast<std::uint64_t>(got.sample_time_ns));
      EXPECT_EQ(m.publish_time_ns, static_cast<std::uint64_t>(got.publish_time_ns));
      ++n_states;
    } else {
      EXPECT_EQ(ch.topic, "hil/alarm");
      hil_Alarm got{};
      ASSERT_TRUE(dds::ReadCdr(bytes, got));
      ASSERT_LT(n_alarms, alarms.size());
      EXPECT_STREQ(got.text, alarms[n_alarms].text);
      EXPECT_EQ(got.severity, alarms[n_alarms].severity);
      ++n_alarms;
    }
  }
  EXPECT_TRUE(r.status().ok()) << r.status().message();
  EXPECT_EQ(n_states, 3u);
  EXPECT_EQ(n_alarms, 3u);
  EXPECT_EQ(r.chunks(), 1u) << "three samples: one chunk, written at Close";
}

// hil-monitor records every 200 Hz topic: after the first samples (buffers grow once) a sample
// costs no allocation: its CDR and the chunk reuse their buffers.
TEST(TopicRecorder, ASteadyStreamRecordsWithoutAllocating) {
  const fs::path path = TempFile("steady.mcap");
  TopicRecorder rec;
  ASSERT_TRUE(rec.Open(path.string()).ok());
  // Warm-up: more than a chunk's worth of log time (1 s at 5 ms), so every buffer has grown.
  for (std::uint64_t k = 1; k <= 400; ++k) ASSERT_TRUE(rec.Record(States(k)).ok());
  constexpr std::uint64_t kSamples = 2000;  // 10 s of log time: ten chunks
  std::uint64_t allocations = 0;
  {
    hil::test::AllocationCounter c;
    for (std::uint64_t k = 401; k < 401 + kSamples; ++k)
      if (!rec.Record(States(k)).ok()) break;
    allocations = c.Stop();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(rec.Counts().at("hil/winch_states"), 400 + kSamples);
  EXPECT_GE(rec.writer().ChunkCount(), 10u);
  ASSERT_TRUE(rec.Close().ok());
}

}  // namespace
}  // namespace hil::record
