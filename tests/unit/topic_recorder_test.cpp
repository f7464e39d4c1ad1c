// TopicRecorder (rig/record/topic_recorder.hpp): one MCAP channel per topic, each message the
// JSON of its sample (the same text as nlohmann's dump of a fresh document), log and publish
// times from the sample, and a steady stream recorded without per-member allocation.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

#include "rig/record/mcap_reader.hpp"
#include "rig/record/topic_recorder.hpp"
#include "tests/unit/alloc_counter.hpp"

namespace hil::record {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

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

TEST(TopicRecorder, EachSampleIsItsTopicsJsonWithItsTimes) {
  const fs::path path = TempFile("r.mcap");
  std::vector<std::pair<std::string, std::string>> expected;  // topic, text
  {
    TopicRecorder rec;
    ASSERT_TRUE(rec.Open(path.string()).ok());
    for (std::uint64_t k = 1; k <= 3; ++k) {
      const hil_WinchStates s = States(k);
      ASSERT_TRUE(rec.Record(s).ok());
      expected.emplace_back("hil/winch_states", json(s).dump());
      const hil_Alarm a = Alarm(k, k == 2 ? "a longer alarm text than the others" : "short");
      ASSERT_TRUE(rec.Record(a).ok());
      expected.emplace_back("hil/alarm", json(a).dump());
    }
    const auto counts = rec.Counts();
    EXPECT_EQ(counts.at("hil/winch_states"), 3u);
    EXPECT_EQ(counts.at("hil/alarm"), 3u);
    ASSERT_TRUE(rec.Close().ok());
  }
  McapReader r;
  ASSERT_TRUE(r.Open(path.string()).ok());
  McapMessage m;
  std::size_t i = 0;
  while (r.Next(m)) {
    ASSERT_LT(i, expected.size());
    EXPECT_EQ(r.channels().at(m.channel_id).topic, expected[i].first) << i;
    EXPECT_EQ(m.data, expected[i].second) << i;
    const json j = json::parse(m.data);
    EXPECT_EQ(m.sequence, j["seq"].get<std::uint32_t>());
    EXPECT_EQ(m.log_time_ns, j["sample_time_ns"].get<std::uint64_t>());
    EXPECT_EQ(m.publish_time_ns, j["publish_time_ns"].get<std::uint64_t>());
    ++i;
  }
  EXPECT_TRUE(r.status().ok()) << r.status().message();
  EXPECT_EQ(i, expected.size());
}

// hil-monitor records every 200 Hz topic: after the first sample of a topic, a sample costs the
// two allocations nlohmann's stream output makes per document (its output adapter and its
// indentation string), where a fresh document and dump() make dozens.
TEST(TopicRecorder, ASteadyStreamRecordsWithTwoAllocationsPerSampleWhereDumpingMakesDozens) {
  const fs::path path = TempFile("steady.mcap");
  TopicRecorder rec;
  ASSERT_TRUE(rec.Open(path.string()).ok());
  for (std::uint64_t k = 1; k <= 20; ++k) ASSERT_TRUE(rec.Record(States(k)).ok());  // warm-up
  constexpr std::uint64_t kSamples = 2000;
  std::uint64_t allocations = 0;
  {
    hil::test::AllocationCounter c;
    for (std::uint64_t k = 21; k < 21 + kSamples; ++k)
      if (!rec.Record(States(k)).ok()) break;
    allocations = c.Stop();
  }
  std::uint64_t fresh = 0;
  {
    hil::test::AllocationCounter c;
    for (std::uint64_t k = 21; k < 21 + kSamples; ++k) {
      const std::string text = json(States(k)).dump();  // the encoding before in-place documents
      if (text.empty()) ADD_FAILURE();
    }
    fresh = c.Stop();
  }
  EXPECT_LE(allocations, 2 * kSamples + 8);  // and now and then the writer's buffer
  EXPECT_GT(fresh, 20 * kSamples) << "recorded: " << allocations;
  std::printf("allocations per sample: recorded %.2f, fresh document and dump %.2f\n", double(allocations) / kSamples,
              double(fresh) / kSamples);
  EXPECT_EQ(rec.Counts().at("hil/winch_states"), 20 + kSamples);
  ASSERT_TRUE(rec.Close().ok());
}

}  // namespace
}  // namespace hil::record
