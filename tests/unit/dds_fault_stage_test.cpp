// Unit tests of hil-faultbox's DDS fault logic (rig/faultbox/dds_fault_stage.hpp): each DDS
// fault kind on hil/sensor_readings, in lockstep (by the samples' own time, the same answer for
// the tick as for the sample) and in real time (switched by the fault events, times passed in).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "rig/faultbox/dds_fault_stage.hpp"

namespace hil::faultbox {
namespace {

using config::FaultKind;
using config::FaultSignal;
using config::FaultSpec;

constexpr std::int64_t kPeriod = 100'000'000;  // 10 Hz

hil_SensorReadings Sample(std::int64_t k) {
  hil_SensorReadings s{};
  s.seq = static_cast<std::uint64_t>(k) + 1;
  s.sample_time_ns = k * kPeriod;
  for (double& d : s.depth_m) d = 20.0;
  return s;
}

FaultSpec Spec(FaultKind kind, double start_s, double end_s) {
  FaultSpec f;
  f.kind = kind;
  f.target = "hil/sensor_readings";
  f.start_s = start_s;
  f.end_s = end_s;
  return f;
}

TEST(DdsFaultStage, LockstepLossOfEveryNthByTheSamplesTime) {
  FaultSpec f = Spec(FaultKind::kDdsLoss, 1.0, 2.0);
  f.every_nth = 2;
  DdsFaultStage st({f}, 7, true, kPeriod);
  SampleOut out;
  std::vector<std::int64_t> lost;
  for (std::int64_t k = 0; k < 30; ++k) {
    out.Clear();
    const bool told = st.Loses(k * kPeriod);
    st.OnSample(Sample(k), 0, out);
    EXPECT_EQ(told, out.size() == 0) << "the tick hears what the sample gets, k = " << k;
    if (out.size() == 0) lost.push_back(k);
  }
  EXPECT_EQ(lost, (std::vector<std::int64_t>{11, 13, 15, 17, 19}));
  EXPECT_EQ(st.counters().lost, 5u);
  EXPECT_EQ(st.counters().forwarded, 25u);
}

TEST(DdsFaultStage, RandomLossIsSeededAndAtItsShare) {
  FaultSpec f = Spec(FaultKind::kDdsLoss, 0.05, config::kUntilTheEnd);
  f.share = 0.3;
  const auto run = [&](std::uint64_t seed) {
    DdsFaultStage st({f}, seed, true, kPeriod);
    std::vector<bool> kept;
    SampleOut out;
    for (std::int64_t k = 1; k <= 2000; ++k) {
      out.Clear();
      EXPECT_EQ(st.Loses(k * kPeriod), [&] {
        st.OnSample(Sample(k), 0, out);
        return out.size() == 0;
      }());
      kept.push_back(out.size() == 1);
    }
    return std::pair(kept, st.counters().lost);
  };
  const auto [a, lost_a] = run(1);
  const auto [b, lost_b] = run(1);
  const auto [c, lost_c] = run(2);
  EXPECT_EQ(a, b) << "same seed, same losses";
  EXPECT_NE(a, c) << "another seed, other losses";
  EXPECT_NEAR(static_cast<double>(lost_a) / 2000.0, 0.3, 0.04);
  (void)lost_b;
  (void)lost_c;
}

TEST(DdsFaultStage, OutOfRangeSetsTheFieldInItsUnit) {
  FaultSpec depth = Spec(FaultKind::kDdsOutOfRange, 1.0, 1.3);
  depth.signal = FaultSignal::kDepth;
  depth.index = 1;
  depth.value = 150.0;
  DdsFaultStage st({depth}, 1, true, kPeriod);
  SampleOut out;
  st.OnSample(Sample(10), 0, out);
  st.OnSample(Sample(13), 0, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].depth_m[1], 150.0);
  EXPECT_EQ(out[0].depth_m[0], 20.0) << "only its field";
  EXPECT_EQ(out[1].depth_m[1], 20.0) << "the fault has ended";
  EXPECT_EQ(st.counters().altered, 1u);

  FaultSpec heel = Spec(FaultKind::kDdsOutOfRange, 0.0, config::kUntilTheEnd);
  heel.signal = FaultSignal::kHeel;
  heel.value = 20.0;
  DdsFaultStage h({heel}, 1, true, kPeriod);
  out.Clear();
  h.OnSample(Sample(1), 0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].heel_rad, 20.0 * std::numbers::pi / 180.0, 1e-12) << "the plan's degrees, radians on the wire";
}

TEST(DdsFaultStage, PrimingSamplesPassEvenWhileEverythingIsLost) {
  FaultSpec f = Spec(FaultKind::kDdsLoss, 0.0, config::kUntilTheEnd);
  f.share = 1.0;
  DdsFaultStage st({f}, 1, true, kPeriod);
  SampleOut out;
  hil_SensorReadings prime{};
  st.OnSample(prime, 0, out);
  st.OnSample(Sample(3), 0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].seq, 0u);
  EXPECT_EQ(st.counters().in, 1u) << "a prime is not data";
}

TEST(DdsFaultStage, RealTimeDelayReleasesOnTimeAndInOrder) {
  FaultSpec f = Spec(FaultKind::kDdsDelay, 10.0, 13.0);
  f.delay_s = 0.5;
  DdsFaultStage st({f}, 1, false, kPeriod);
  SampleOut out;
  const std::int64_t t0 = 1'000'000'000'000;  // the bridge's clock
  st.OnSample(Sample(1), t0, out);
  ASSERT_EQ(out.size(), 1u) << "not active before its fault event";
  st.SetActive(0, true);
  out.Clear();
  st.OnSample(Sample(2), t0 + kPeriod, out);
  st.OnSample(Sample(3), t0 + 2 * kPeriod, out);
  EXPECT_EQ(out.size(), 0u);
  EXPECT_TRUE(st.Pending());
  st.Tick(t0 + kPeriod + 499'000'000, out);
  EXPECT_EQ(out.size(), 0u) << "not before its time";
  st.Tick(t0 + kPeriod + 500'000'000, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].seq, 3u) << "Sample(2)";
  st.SetActive(0, false);
  out.Clear();
  st.OnSample(Sample(4), t0 + 3 * kPeriod, out);
  ASSERT_EQ(out.size(), 2u) << "what the delay still held goes first";
  EXPECT_EQ(out[0].seq, 4u);
  EXPECT_EQ(out[1].seq, 5u);
  EXPECT_FALSE(st.Pending());
  EXPECT_EQ(st.counters().delayed, 2u);
}

TEST(DdsFaultStage, RealTimeStaleReplaysTheSampleOfItsAge) {
  FaultSpec f = Spec(FaultKind::kDdsStale, 10.0, 13.0);
  f.age_s = 2.0;
  DdsFaultStage st({f}, 1, false, kPeriod);
  SampleOut out;
  st.SetActive(0, true);
  st.OnSample(Sample(0), 0, out);
  EXPECT_EQ(out.size(), 0u) << "nothing that old yet: withheld";
  st.SetActive(0, false);
  for (std::int64_t k = 1; k <= 30; ++k) st.OnSample(Sample(k), k * kPeriod, out);
  st.SetActive(0, true);
  out.Clear();
  st.OnSample(Sample(31), 31 * kPeriod, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].sample_time_ns, 11 * kPeriod) << "the newest sample that came 2 s or more before, as it was";
  EXPECT_EQ(st.counters().replayed, 1u);
}

TEST(DdsFaultStage, OtherKindsAndOtherFaultEventsAreIgnored) {
  FaultSpec can = Spec(FaultKind::kCanLoss, 0.0, config::kUntilTheEnd);
  FaultSpec loss = Spec(FaultKind::kDdsLoss, 0.0, config::kUntilTheEnd);
  loss.share = 1.0;
  DdsFaultStage st({can, loss}, 1, false, kPeriod);
  EXPECT_TRUE(st.HasFaults());
  SampleOut out;
  st.SetActive(0, true);  // the CAN fault's event
  st.OnSample(Sample(1), 0, out);
  EXPECT_EQ(out.size(), 1u);
  st.SetActive(1, true);
  st.OnSample(Sample(2), 0, out);
  EXPECT_EQ(out.size(), 1u) << "lost";
  EXPECT_FALSE(DdsFaultStage({can}, 1, false, kPeriod).HasFaults());
}

}  // namespace
}  // namespace hil::faultbox
