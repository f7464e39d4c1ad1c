// Unit tests of interfaces/can/lockstep_frames: which CAN frames belong to which lockstep step.
// A step's frames are taken up to the frame that closes it (the SYNC of the next step towards the
// drives, TIME of the step towards the controllers); frames from outside the rig, copies sent
// again and closing frames of no step are counted and never taken.
#include "interfaces/can/lockstep_frames.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace hil::can {
namespace {

CanFrame Of(std::uint32_t id, std::vector<std::uint8_t> data) {
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) f.data[i] = data[i];
  return f;
}
CanFrame SyncOf(std::int64_t step) { return Of(kCobSync, {SyncCounterOfStep(step)}); }
CanFrame Rpdo(std::uint8_t node, std::uint8_t tag) { return Of(kCobRpdo1 + node, {tag, 0, 0, 0, 1, 0}); }
CanFrame Tpdo(std::uint8_t node, std::uint8_t tag) { return Of(kCobTpdo1 + node, {tag, 0, 0, 0, 0, 0, 3, 0}); }
CanFrame TimeAt(std::int64_t ns) {
  CanFrame f;
  EXPECT_EQ(Encode(TimeOfNs(ns), f), Status::kOk);
  return f;
}
constexpr std::int64_t kStepNs = 5'000'000;

using G = SyncGroups::Result;
using S = StepFrames::Result;

TEST(SyncGroups, AStepIsTheControllersFramesUpToTheSyncOfTheNextStep) {
  SyncGroups g;
  EXPECT_EQ(g.synced_step(), -1);
  // Joining: NMT start, the master's heartbeat, the SYNC of step 0.
  EXPECT_EQ(g.Add(Of(kCobNmt, {1, 0})), G::kPending);
  EXPECT_EQ(g.Add(Of(kCobHeartbeat + kMasterNodeId, {5})), G::kPending);
  ASSERT_EQ(g.Add(SyncOf(0)), G::kStepClosed);
  EXPECT_EQ(g.synced_step(), 0);
  EXPECT_EQ(g.TakeClosed().size(), 3u);
  EXPECT_EQ(g.TakeClosed().back().id, kCobSync);
  // Step 0: the eight RPDO1s, then the SYNC of step 1.
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) EXPECT_EQ(g.Add(Rpdo(n, 1)), G::kPending);
  ASSERT_EQ(g.Add(SyncOf(1)), G::kStepClosed);
  EXPECT_EQ(g.TakeClosed().size(), 9u);
  EXPECT_EQ(g.synced_step(), 1);
  EXPECT_EQ(g.counts().foreign + g.counts().extra + g.counts().malformed, 0u);
}

TEST(SyncGroups, FramesFromOutsideAreCountedAndNeverTaken) {
  SyncGroups g;
  ASSERT_EQ(g.Add(SyncOf(0)), G::kStepClosed);
  CanFrame error = Of(0x040, {0, 0, 0, 0, 0, 0, 0, 0});
  error.error = true;
  CanFrame extended = Rpdo(1, 9);
  extended.id |= kEffFlag;
  for (const CanFrame& f : {Of(0x300, {1}), Tpdo(1, 2), TimeAt(kStepNs), Of(kCobRpdo1 + 9, {0, 0, 0, 0, 0, 0}),
                            Of(kCobHeartbeat + 3, {5}), error, extended})
    EXPECT_EQ(g.Add(f), G::kDropped) << std::hex << f.id;
  EXPECT_EQ(g.counts().foreign, 7u);
  EXPECT_EQ(g.Add(Rpdo(2, 1)), G::kPending);
  ASSERT_EQ(g.Add(SyncOf(1)), G::kStepClosed);
  EXPECT_EQ(g.TakeClosed().size(), 2u) << "only the RPDO1 and the SYNC";
}

TEST(SyncGroups, ASyncOfNoStepIsExtraAndTheStepWaitsForItsOwn) {
  SyncGroups g;
  ASSERT_EQ(g.Add(SyncOf(0)), G::kStepClosed);
  EXPECT_EQ(g.Add(Rpdo(1, 1)), G::kPending);
  EXPECT_EQ(g.Add(Of(kCobSync, {77})), G::kDropped);  // not step 1's counter
  EXPECT_EQ(g.Add(Of(kCobSync, {})), G::kDropped);    // no counter at all
  EXPECT_EQ(g.counts().extra, 2u);
  EXPECT_EQ(g.synced_step(), 0);
  EXPECT_EQ(g.Add(Rpdo(2, 1)), G::kPending);
  ASSERT_EQ(g.Add(SyncOf(1)), G::kStepClosed);
  EXPECT_EQ(g.TakeClosed().size(), 3u) << "both RPDO1s of step 0 and its SYNC";
}

// The controller sends its last step again when the simulator's answer does not come (a flood
// made the kernel drop it): the copy is not taken, and the simulator is asked for its answer.
TEST(SyncGroups, ACopyOfTheLastStepAsksForTheAnswerAgain) {
  SyncGroups g;
  ASSERT_EQ(g.Add(SyncOf(0)), G::kStepClosed);
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) g.Add(Rpdo(n, 1));
  ASSERT_EQ(g.Add(SyncOf(1)), G::kStepClosed);
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) g.Add(Rpdo(n, 1));  // the same batch again
  EXPECT_EQ(g.Add(SyncOf(1)), G::kResendAsked);
  EXPECT_EQ(g.synced_step(), 1);
  EXPECT_EQ(g.counts().extra, 9u);
  // The next step is not held up by it.
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) g.Add(Rpdo(n, 2));
  ASSERT_EQ(g.Add(SyncOf(2)), G::kStepClosed);
  EXPECT_EQ(g.TakeClosed().size(), 9u);
  EXPECT_EQ(g.TakeClosed()[0].data[0], 2) << "the copy's frames were dropped";
}

// A lost SYNC of step k+1 and its resend: the resend is the one taken.
TEST(SyncGroups, ALostStepIsTakenWhenItIsSentAgain) {
  SyncGroups g;
  ASSERT_EQ(g.Add(SyncOf(0)), G::kStepClosed);
  // The datagram [RPDO1s, SYNC of step 1] never arrives; the controller sends it again.
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) g.Add(Rpdo(n, 1));
  ASSERT_EQ(g.Add(SyncOf(1)), G::kStepClosed);
  EXPECT_EQ(g.counts().extra, 0u);
}

TEST(SyncGroups, TheCounterWrapsAfter240Steps) {
  SyncGroups g;
  for (std::int64_t k = 0; k < 500; ++k) ASSERT_EQ(g.Add(SyncOf(k)), G::kStepClosed) << k;
  EXPECT_EQ(g.synced_step(), 499);
  EXPECT_EQ(SyncCounterOfStep(239), 240);
  EXPECT_EQ(SyncCounterOfStep(240), 1);
}

TEST(SyncGroups, MoreThanAStepOfFramesWithoutASyncIsExtra) {
  SyncGroups g;
  ASSERT_EQ(g.Add(SyncOf(0)), G::kStepClosed);
  for (std::size_t i = 0; i < kMaxStepFrames + 10; ++i) g.Add(Rpdo(1, 1));
  EXPECT_EQ(g.counts().extra, 10u);
  ASSERT_EQ(g.Add(SyncOf(1)), G::kStepClosed);
  EXPECT_LE(g.TakeClosed().size(), kMaxStepFrames);
  EXPECT_EQ(g.TakeClosed().back().id, kCobSync);
}

TEST(StepFrames, AStepIsTheDrivesFramesUpToItsTime) {
  StepFrames s;
  s.Await(kStepNs);
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) EXPECT_EQ(s.Add(Tpdo(n, 1)), S::kPending);
  EXPECT_EQ(s.Add(Of(kCobHeartbeat + 4, {5})), S::kPending);
  ASSERT_EQ(s.Add(TimeAt(kStepNs)), S::kComplete);
  EXPECT_EQ(s.frames().size(), 9u);
}

// A drive that did not answer the SYNC (stopped by someone else, faulted) holds no step up.
TEST(StepFrames, AMissingDriveDoesNotHoldTheStepUp) {
  StepFrames s;
  s.Await(2 * kStepNs);
  for (std::uint8_t n = 1; n <= kNumDrives - 1; ++n) s.Add(Tpdo(n, 1));
  ASSERT_EQ(s.Add(TimeAt(2 * kStepNs)), S::kComplete);
  EXPECT_EQ(s.frames().size(), 7u);
}

TEST(StepFrames, AnEarlierStepSentAgainIsDroppedAndTheAwaitedOneTaken) {
  StepFrames s;
  s.Await(3 * kStepNs);
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) s.Add(Tpdo(n, 2));
  EXPECT_EQ(s.Add(TimeAt(2 * kStepNs)), S::kDropped);  // the simulator answering a resend
  EXPECT_EQ(s.counts().extra, 9u);
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) s.Add(Tpdo(n, 3));
  ASSERT_EQ(s.Add(TimeAt(3 * kStepNs)), S::kComplete);
  ASSERT_EQ(s.frames().size(), 8u);
  EXPECT_EQ(s.frames()[0].data[0], 3);
}

TEST(StepFrames, FramesFromOutsideAndBadTimesAreCounted) {
  StepFrames s;
  s.Await(kStepNs);
  for (const CanFrame& f :
       {Rpdo(1, 1), SyncOf(1), Of(kCobNmt, {2, 0}), Of(0x300, {1}), Of(kCobHeartbeat + kMasterNodeId, {5})})
    EXPECT_EQ(s.Add(f), S::kDropped);
  EXPECT_EQ(s.counts().foreign, 5u);
  CanFrame reserved = TimeAt(kStepNs);
  reserved.data[3] |= 0xF0;  // reserved bits of TIME_OF_DAY
  EXPECT_EQ(s.Add(reserved), S::kDropped);
  CanFrame short_time = TimeAt(kStepNs);
  short_time.dlc = 4;
  EXPECT_EQ(s.Add(short_time), S::kDropped);
  EXPECT_EQ(s.counts().malformed, 2u);
  EXPECT_EQ(s.Add(TimeAt(kStepNs)), S::kComplete);
}

TEST(LockstepTime, TimeOfDayCarriesTheStepTimeToTheMillisecond) {
  for (std::int64_t ns : {0LL, 5'000'000LL, 1'380'000'000'000LL, 86'400'000'000'000LL, 90'000'005'000'000LL}) {
    CanFrame f;
    ASSERT_EQ(Encode(TimeOfNs(ns), f), Status::kOk);
    EXPECT_EQ(f.id, kCobTime);
    EXPECT_EQ(f.dlc, 6);
    Message m;
    ASSERT_TRUE(Decode(f, m).ok());
    EXPECT_EQ(NsOfTime(m.time), ns);
  }
  CanFrame past_midnight;
  EXPECT_EQ(Encode(Time{kMsPerDay, 0}, past_midnight), Status::kOutOfRange);
}

}  // namespace
}  // namespace hil::can
