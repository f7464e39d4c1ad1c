// simulator/node/latency_probe: the feedback-to-command latency from handed-in times.
#include "simulator/node/latency_probe.hpp"

#include <gtest/gtest.h>

namespace hil::sim {
namespace {

using std::chrono::nanoseconds;

can::CanFrame Frame(std::uint32_t id, std::int64_t stamp_ns = 0) {
  can::CanFrame f;
  f.id = id;
  f.stamp_ns = stamp_ns;
  return f;
}

TEST(LatencyProbe, OffRecordsNothing) {
  LatencyProbe p;
  EXPECT_FALSE(p.enabled());
  p.OnFrame(Frame(can::kCobSync), nanoseconds(100), nanoseconds(1000));
  p.OnFrame(Frame(can::kCobRpdo1 + 1, 150), nanoseconds(0), nanoseconds(1300));
  EXPECT_TRUE(p.Latencies().empty());
  EXPECT_TRUE(p.Arrivals().empty());
}

TEST(LatencyProbe, ASyncToDriveOnesRpdo1IsOneCycle) {
  LatencyProbe p;
  p.Enable(4);
  ASSERT_TRUE(p.enabled());
  p.OnFrame(Frame(can::kCobSync), nanoseconds(100), nanoseconds(1000));
  p.OnFrame(Frame(can::kCobRpdo1 + 2, 120), nanoseconds(0), nanoseconds(1200));  // drive 2: not the probe's
  p.OnFrame(Frame(can::kCobRpdo1 + 1, 150), nanoseconds(0), nanoseconds(1300));
  p.OnFrame(Frame(can::kCobRpdo1 + 1, 170), nanoseconds(0), nanoseconds(1400));  // no SYNC since: not a cycle
  EXPECT_EQ(p.Latencies(), (std::vector<std::int64_t>{300}));
  EXPECT_EQ(p.Arrivals(), (std::vector<std::int64_t>{50}));
}

TEST(LatencyProbe, StopsAtItsCapacity) {
  LatencyProbe p;
  p.Enable(2);
  for (int i = 0; i < 5; ++i) {
    p.OnFrame(Frame(can::kCobSync), nanoseconds(10 * i), nanoseconds(1000 * (i + 1)));
    p.OnFrame(Frame(can::kCobRpdo1 + 1, 10 * i + 5), nanoseconds(0), nanoseconds(1000 * (i + 1) + 7));
  }
  EXPECT_EQ(p.Latencies(), (std::vector<std::int64_t>{7, 7}));
  EXPECT_EQ(p.Arrivals(), (std::vector<std::int64_t>{5, 5}));
}

TEST(LatencyDistribution, QuantilesAndExtremesOfTheSortedValues) {
  std::vector<std::int64_t> v{5, 1, 3, 2, 4};
  const nlohmann::json j = Distribution(v);
  EXPECT_EQ(v, (std::vector<std::int64_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(j["count"], 5);
  EXPECT_EQ(j["p50"], 3.0);
  EXPECT_EQ(j["p90"], 5.0);
  EXPECT_EQ(j["min"], 1.0);
  EXPECT_EQ(j["max"], 5.0);
}

TEST(LatencyDistribution, AnEmptyOneIsAllZero) {
  std::vector<std::int64_t> v;
  const nlohmann::json j = Distribution(v);
  EXPECT_EQ(j["count"], 0);
  for (const char* k : {"p50", "p90", "p99", "p999", "min", "max"}) EXPECT_EQ(j[k], 0.0) << k;
}

}  // namespace
}  // namespace hil::sim
