// Unit tests of hil-faultbox's CAN fault logic (rig/faultbox/can_fault_stage.*): what each CAN
// fault does to the frames, lockstep's step clock (TIME, SYNC) never touched, and the same
// frames out for the same seed.
#include <gtest/gtest.h>

#include <vector>

#include "config/scenario.hpp"
#include "interfaces/can/codec.hpp"
#include "rig/faultbox/can_fault_stage.hpp"

namespace hil::faultbox {
namespace {

using config::FaultBusTarget;
using config::FaultKind;
using config::FaultSpec;

constexpr std::int64_t kStep = 5'000'000;
constexpr std::int64_t kS = 1'000'000'000;

FaultSpec Bus(FaultKind k, FaultBusTarget t, double start_s, double end_s, int index = -1) {
  FaultSpec f;
  f.kind = k;
  f.bus = t;
  f.index = index;
  f.start_s = start_s;
  f.end_s = end_s;
  return f;
}

can::CanFrame Frame(std::uint32_t id, std::uint8_t b0 = 0) {
  can::CanFrame f;
  f.id = id;
  f.dlc = 8;
  f.data[0] = b0;
  return f;
}

can::CanFrame TimeFrame(std::int64_t ns) {
  can::CanFrame f;
  EXPECT_EQ(can::Encode(can::TimeOfNs(ns), f), can::Status::kOk);
  return f;
}

// Real time: frames of one side at `now`, what came out.
std::vector<Forward> Feed(CanFaultStage& s, Side to, const std::vector<can::CanFrame>& in, std::int64_t now) {
  std::vector<Forward> got;
  ForwardOut out;
  for (const can::CanFrame& f : in) {
    out.Clear();
    s.OnFrame(to, f, now, out);
    got.insert(got.end(), out.begin(), out.end());
  }
  return got;
}

TEST(CanFaultStage, WithoutFaultsEveryFrameGoesThroughAsItCame) {
  CanFaultStage s({}, 1, false, kStep, 1e6);
  EXPECT_FALSE(s.HasFaults());
  const auto got = Feed(s, Side::kToCabinet, {Frame(0x181, 1), Frame(0x701, 2)}, kS);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].frame.id, 0x181u);
  EXPECT_EQ(got[0].to, Side::kToCabinet);
  EXPECT_EQ(got[1].frame.data[0], 2);
}

TEST(CanFaultStage, EveryNthLossDropsExactlyThoseOfItsSideWhileItActs) {
  FaultSpec f = Bus(FaultKind::kCanLoss, FaultBusTarget::kFromPlant, 1.0, 2.0);
  f.every_nth = 4;
  CanFaultStage s({f}, 1, false, kStep, 1e6);
  std::vector<can::CanFrame> in(12, Frame(0x182));
  EXPECT_EQ(Feed(s, Side::kToCabinet, in, kS / 2).size(), 12u) << "before it begins";
  EXPECT_EQ(Feed(s, Side::kToCabinet, in, kS + 1).size(), 9u) << "every 4th of 12";
  EXPECT_EQ(Feed(s, Side::kToPlant, in, kS + 1).size(), 12u) << "the other side untouched";
  EXPECT_EQ(Feed(s, Side::kToCabinet, in, 2 * kS).size(), 12u) << "after it ends";
  EXPECT_EQ(s.counters().lost, 3u);
}

TEST(CanFaultStage, ANodeTargetTakesOnlyThatDrivesFramesBothWays) {
  CanFaultStage s({Bus(FaultKind::kCanBusOff, FaultBusTarget::kNode, 1.0, 2.0, 2)}, 1, false, kStep, 1e6);
  // T3 is node 3: its TPDO1, heartbeat, EMCY and RPDO1 are gone; node 2's and SYNC are not.
  EXPECT_EQ(Feed(s, Side::kToCabinet, {Frame(0x183), Frame(0x703), Frame(0x083), Frame(0x182)}, kS).size(), 1u);
  EXPECT_EQ(Feed(s, Side::kToPlant, {Frame(0x203), Frame(0x080), Frame(0x202)}, kS).size(), 2u);
}

TEST(CanFaultStage, AHoldReleasesItsFramesInOrderWhenItEnds) {
  CanFaultStage s({Bus(FaultKind::kCanHold, FaultBusTarget::kNode, 1.0, 2.0, 0)}, 1, false, kStep, 1e6);
  EXPECT_TRUE(Feed(s, Side::kToCabinet, {Frame(0x181, 1), Frame(0x181, 2), Frame(0x181, 3)}, kS).empty());
  ForwardOut out;
  s.Tick(kS + kS / 2, out);
  EXPECT_EQ(out.size(), 0u);
  s.Tick(2 * kS, out);
  ASSERT_EQ(out.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(out[i].frame.data[0], i + 1);
}

TEST(CanFaultStage, ADelayHoldsEachFrameForItsTime) {
  FaultSpec f = Bus(FaultKind::kCanDelay, FaultBusTarget::kFromCabinet, 1.0, 5.0);
  f.delay_s = 0.010;
  CanFaultStage s({f}, 1, false, kStep, 1e6);
  EXPECT_TRUE(Feed(s, Side::kToPlant, {Frame(0x201)}, kS).empty());
  ForwardOut out;
  s.Tick(kS + 9'000'000, out);
  EXPECT_EQ(out.size(), 0u);
  s.Tick(kS + 10'000'000, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].to, Side::kToPlant);
}

TEST(CanFaultStage, DuplicateReorderAndCorruptActOnTheirShare) {
  FaultSpec dup = Bus(FaultKind::kCanDuplicate, FaultBusTarget::kFromCabinet, 1.0, 2.0);
  CanFaultStage d({dup}, 1, false, kStep, 1e6);
  EXPECT_EQ(Feed(d, Side::kToPlant, {Frame(0x201), Frame(0x202)}, kS).size(), 4u);

  FaultSpec re = Bus(FaultKind::kCanReorder, FaultBusTarget::kBus, 1.0, 2.0);
  CanFaultStage r({re}, 1, false, kStep, 1e6);
  const auto got = Feed(r, Side::kToPlant, {Frame(0x201, 1), Frame(0x202, 2)}, kS);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].frame.data[0], 2) << "the first waits behind the second";
  EXPECT_EQ(got[1].frame.data[0], 1);

  FaultSpec co = Bus(FaultKind::kCanCorrupt, FaultBusTarget::kFromPlant, 1.0, 2.0);
  CanFaultStage c({co}, 1, false, kStep, 1e6);
  const auto bad = Feed(c, Side::kToCabinet, {Frame(0x181, 0)}, kS);
  ASSERT_EQ(bad.size(), 1u);
  int flipped = 0;
  for (int b = 0; b < 8; ++b) flipped += __builtin_popcount(bad[0].frame.data[b]);
  EXPECT_EQ(flipped, 1) << "exactly one bit";
}

TEST(CanFaultStage, InjectionsComeAtTheirRateToTheirSide) {
  FaultSpec inj = Bus(FaultKind::kCanInject, FaultBusTarget::kToPlant, 1.0, 2.0);
  inj.can_id = 0x201;
  inj.dlc = 6;
  inj.rate_hz = 50.0;
  FaultSpec load = Bus(FaultKind::kCanBusLoad, FaultBusTarget::kToCabinet, 1.0, 2.0);
  load.value = 50.0;
  CanFaultStage s({inj, load}, 1, false, kStep, 1e6);
  std::size_t to_plant = 0, to_cabinet = 0;
  for (std::int64_t t = 0; t <= 3 * kS; t += 1'000'000) {
    ForwardOut out;
    s.Tick(t, out);
    for (const Forward& x : out) {
      if (x.to == Side::kToPlant) {
        ++to_plant;
        EXPECT_EQ(x.frame.id, 0x201u);
        EXPECT_EQ(x.frame.dlc, 6);
      } else {
        ++to_cabinet;
        EXPECT_TRUE(x.frame.id & can::kEffFlag);
      }
    }
  }
  EXPECT_EQ(to_plant, 50u);
  // 50 % of 1 Mbit/s in 160-bit frames (8 bytes, extended id, worst-case stuffing).
  EXPECT_EQ(to_cabinet, 3125u);
}

// Lockstep: the plan's time comes from TIME frames, SYNC and TIME are never touched, a delay is
// released before the closing frame of the step it falls in.
TEST(CanFaultStage, LockstepKeepsTheStepClockAndDelaysByWholeSteps) {
  FaultSpec loss = Bus(FaultKind::kCanLoss, FaultBusTarget::kBus, 1.0, 10.0);
  loss.share = 1.0;
  FaultSpec delay = Bus(FaultKind::kCanDelay, FaultBusTarget::kFromCabinet, 0.5, 0.9);
  delay.delay_s = 0.007;  // two steps, rounded up
  CanFaultStage s({delay, loss}, 1, true, kStep, 1e6);
  ForwardOut out;
  s.OnFrame(Side::kToCabinet, TimeFrame(kS / 2), 0, out);  // the plant's step at 0.5 s closes
  EXPECT_EQ(s.now_ns(), kS / 2);
  out.Clear();
  s.OnFrame(Side::kToPlant, Frame(0x201, 7), 0, out);  // the cabinet's frame of that step
  EXPECT_EQ(out.size(), 0u);
  for (int k = 1; k <= 2; ++k) {
    out.Clear();
    s.OnFrame(Side::kToCabinet, TimeFrame(kS / 2 + k * kStep), 0, out);
    out.Clear();
    s.OnFrame(Side::kToPlant, Frame(can::kCobSync), 0, out);
    ASSERT_GE(out.size(), 1u);
    EXPECT_EQ(out[out.size() - 1].frame.id, can::kCobSync) << "the SYNC closes the step, last";
    if (k == 1) EXPECT_EQ(out.size(), 1u) << "not yet";
    else {
      ASSERT_EQ(out.size(), 2u);
      EXPECT_EQ(out[0].frame.data[0], 7) << "released before the SYNC of its step";
    }
  }
  // Everything lost from 1 s, but the step clock passes.
  out.Clear();
  s.OnFrame(Side::kToCabinet, TimeFrame(2 * kS), 0, out);
  ASSERT_EQ(out.size(), 1u);
  out.Clear();
  s.OnFrame(Side::kToCabinet, Frame(0x181), 0, out);
  s.OnFrame(Side::kToPlant, Frame(0x201), 0, out);
  EXPECT_EQ(out.size(), 0u);
  s.OnFrame(Side::kToPlant, Frame(can::kCobSync), 0, out);
  EXPECT_EQ(out.size(), 1u);
}

TEST(CanFaultStage, TheSameSeedGivesTheSameFrames) {
  FaultSpec loss = Bus(FaultKind::kCanLoss, FaultBusTarget::kBus, 0.0, 10.0);
  loss.share = 0.3;
  FaultSpec co = Bus(FaultKind::kCanCorrupt, FaultBusTarget::kBus, 0.0, 10.0);
  co.share = 0.3;
  const auto run = [&](std::uint64_t seed) {
    CanFaultStage s({loss, co}, seed, false, kStep, 1e6);
    std::vector<can::CanFrame> in;
    for (int i = 0; i < 200; ++i) in.push_back(Frame(0x181 + i % 8, static_cast<std::uint8_t>(i)));
    std::vector<std::uint8_t> bytes;
    for (const Forward& x : Feed(s, Side::kToCabinet, in, kS))
      bytes.insert(bytes.end(), x.frame.data, x.frame.data + 8);
    return bytes;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

}  // namespace
}  // namespace hil::faultbox
