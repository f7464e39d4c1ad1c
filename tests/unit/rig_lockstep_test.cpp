// Unit tests of interfaces/node/lockstep over DDS on loopback, in process: a coordinator (the
// simulator's side) with participants "a" and "b", each on its own dds::Participant as the nodes
// would be. Delivery is asynchronous: every expectation about what the coordinator has seen is
// a condition waited for with a deadline, the waits being WaitSet waits of a few ms (no sleep).
//
// Domain ids: each test runs in a domain of its own, leased (tests/unit/test_domain.hpp), so
// that ctest -j and other build trees run beside it without seeing each other.
#include "interfaces/node/lockstep.hpp"
#include "interfaces/time/deadline.hpp"
#include "tests/unit/test_domain.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

namespace hil::node {
namespace {

using namespace std::chrono_literals;

hil::time::MonotonicClock g_clock;

constexpr auto kPeriod = std::chrono::nanoseconds(10'000'000);  // 10 ms steps
constexpr auto kDeadline = 5s;
constexpr dds_attach_t kCoordToken = 1, kAToken = 2, kBToken = 3;

dds::DdsConfig Loopback() { return dds::DdsConfig{hil::testing::TestDomain(), "loopback"}; }

// Waits until `cond` holds, waking on `ws` (data for an attached reader) or every few ms.
bool WaitUntil(dds::WaitSet& ws, const std::function<bool()>& cond) {
  const time::Deadline end(g_clock, kDeadline);
  for (;;) {
    if (cond()) return true;
    const time::Nanoseconds left = end.Left();
    if (left.count() == 0) return false;
    ws.Wait(std::min<std::chrono::nanoseconds>(left, 5ms));
  }
}

// Waits until the reader attached to `ws` has data (a tick has arrived); true if it did.
bool WaitForData(dds::WaitSet& ws) {
  const time::Deadline end(g_clock, kDeadline);
  while (!end.Expired())
    if (!ws.WaitUntil(end).empty()) return true;
  return false;
}

// The simulator and the two participants, each with its own DDS participant and waitset.
struct Rig {
  Rig()
      : cfg(Loopback()),
        sim(cfg),
        pa(cfg),
        pb(cfg),
        ws_sim(sim),
        ws_a(pa),
        ws_b(pb),
        coord(std::in_place, sim, ws_sim, kCoordToken, std::vector<std::string>{"a", "b"}, kPeriod),
        a(pa, ws_a, kAToken, "a"),
        b(pb, ws_b, kBToken, "b") {}

  LockstepCoordinator& c() { return *coord; }
  bool Until(const std::function<bool()>& cond) { return WaitUntil(ws_sim, cond); }
  void JoinBoth() {
    a.Join(g_clock.Now());
    b.Join(g_clock.Now());
    ASSERT_TRUE(Until([&] { return c().AllJoined(); })) << c().Waiting(0, 0);
  }
  // Coordinator-side: both done with `step` (and due again at `step + 1`), frames given.
  static std::int64_t T(std::int64_t step) { return step * kPeriod.count(); }

  dds::DdsConfig cfg;
  dds::Participant sim, pa, pb;
  dds::WaitSet ws_sim, ws_a, ws_b;
  std::optional<LockstepCoordinator> coord;
  LockstepParticipant a, b;
};

TEST(Lockstep, AllJoinedOnlyOnceBothHaveJoined) {
  Rig r;
  EXPECT_FALSE(r.c().AllJoined());
  EXPECT_EQ(r.c().Waiting(0, 0), "a (never joined), b (never joined)");
  r.a.Join(g_clock.Now());
  ASSERT_TRUE(r.Until([&] {
    r.c().AllJoined();
    return r.c().Waiting(0, 0) == "a (done with step -1), b (never joined)";
  })) << r.c().Waiting(0, 0);
  EXPECT_FALSE(r.c().AllJoined());
  // a has joined (done with step -1, due at 0); b has not joined at all.
  EXPECT_EQ(r.c().Waiting(0, 0), "a (done with step -1), b (never joined)");
  EXPECT_FALSE(r.c().StepComplete(0, 0));
  r.b.Join(g_clock.Now());
  ASSERT_TRUE(r.Until([&] { return r.c().AllJoined(); })) << r.c().Waiting(0, 0);
  EXPECT_EQ(r.c().Waiting(0, 0), "a (done with step -1), b (done with step -1)");
  EXPECT_EQ(r.c().participants(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(r.c().step_period(), kPeriod);
}

TEST(Lockstep, StepZeroCompletesOnlyWhenBothAreDone) {
  Rig r;
  r.JoinBoth();
  EXPECT_FALSE(r.c().StepComplete(0, 0));
  r.c().PublishTick(0, g_clock.Now());

  hil_LockstepTick ta{}, tb{};
  ASSERT_TRUE(WaitUntil(r.ws_a, [&] { return r.a.PollTick(ta); }));
  EXPECT_EQ(ta.step, 0);
  EXPECT_EQ(ta.sample_time_ns, 0);
  EXPECT_EQ(ta.step_period_ns, kPeriod.count());
  r.a.Done(ta, 1, 0, g_clock.Now());
  EXPECT_EQ(r.a.next_step(), 1);
  ASSERT_TRUE(r.Until([&] { return !r.c().StepComplete(0, 0) && r.c().Waiting(0, 0) == "b (done with step -1)"; }))
      << r.c().Waiting(0, 0);
  EXPECT_FALSE(r.c().StepComplete(0, 0));

  ASSERT_TRUE(WaitUntil(r.ws_b, [&] { return r.b.PollTick(tb); }));
  EXPECT_EQ(tb.step, 0);
  r.b.Done(tb, 1, 0, g_clock.Now());
  ASSERT_TRUE(r.Until([&] { return r.c().StepComplete(0, 0); })) << r.c().Waiting(0, 0);
  EXPECT_EQ(r.c().Waiting(0, 0), "");
  // Step 1 is not done by anybody yet.
  EXPECT_FALSE(r.c().StepComplete(1, 0));
  EXPECT_EQ(r.c().Waiting(1, 0), "a (done with step 0), b (done with step 0)");
  EXPECT_EQ(r.a.rejected(), 0u);
  EXPECT_EQ(r.b.rejected(), 0u);
}

TEST(Lockstep, AParticipantDueAtStepThreeIsWaitedForOnlyThere) {
  Rig r;
  r.JoinBoth();
  r.a.DoneAt(0, Rig::T(0), 3, 0, g_clock.Now());
  r.b.DoneAt(0, Rig::T(0), 1, 0, g_clock.Now());
  ASSERT_TRUE(r.Until([&] { return r.c().StepComplete(0, 0); })) << r.c().Waiting(0, 0);

  // Step 1 waits for b only.
  EXPECT_FALSE(r.c().StepComplete(1, 0));
  EXPECT_EQ(r.c().Waiting(1, 0), "b (done with step 0)");
  r.b.DoneAt(1, Rig::T(1), 2, 0, g_clock.Now());
  ASSERT_TRUE(r.Until([&] { return r.c().StepComplete(1, 0); })) << r.c().Waiting(1, 0);
  EXPECT_EQ(r.c().Waiting(1, 0), "");

  // Step 2 too.
  EXPECT_FALSE(r.c().StepComplete(2, 0));
  EXPECT_EQ(r.c().Waiting(2, 0), "b (done with step 1)");
  r.b.DoneAt(2, Rig::T(2), 3, 0, g_clock.Now());
  ASSERT_TRUE(r.Until([&] { return r.c().StepComplete(2, 0); })) << r.c().Waiting(2, 0);

  // At step 3 a is due again: b alone does not complete it.
  r.b.DoneAt(3, Rig::T(3), 4, 0, g_clock.Now());
  ASSERT_TRUE(r.Until([&] { return !r.c().StepComplete(3, 0) && r.c().Waiting(3, 0) == "a (done with step 0)"; }))
      << r.c().Waiting(3, 0);
  EXPECT_FALSE(r.c().StepComplete(3, 0));
  r.a.DoneAt(3, Rig::T(3), 4, 0, g_clock.Now());
  ASSERT_TRUE(r.Until([&] { return r.c().StepComplete(3, 0); })) << r.c().Waiting(3, 0);
  EXPECT_EQ(r.c().Waiting(3, 0), "");
}

TEST(Lockstep, StepWaitsForEveryCanFrameSent) {
  Rig r;
  r.JoinBoth();
  r.a.DoneAt(0, Rig::T(0), 1, 5, g_clock.Now());
  r.b.DoneAt(0, Rig::T(0), 1, 3, g_clock.Now());
  ASSERT_TRUE(r.Until([&] {
    return !r.c().StepComplete(0, 0) && r.c().Waiting(0, 0) == "CAN frames (0 of 8 received)";
  })) << r.c().Waiting(0, 0);
  EXPECT_FALSE(r.c().StepComplete(0, 7));
  EXPECT_EQ(r.c().Waiting(0, 7), "CAN frames (7 of 8 received)");
  EXPECT_TRUE(r.c().StepComplete(0, 8));
  EXPECT_EQ(r.c().Waiting(0, 8), "");
  EXPECT_TRUE(r.c().StepComplete(0, 9));

  // The counts are totals since start: a sends 4 more in step 1.
  r.a.DoneAt(1, Rig::T(1), 2, 9, g_clock.Now());
  r.b.DoneAt(1, Rig::T(1), 2, 3, g_clock.Now());
  ASSERT_TRUE(r.Until([&] {
    return !r.c().StepComplete(1, 8) && r.c().Waiting(1, 8) == "CAN frames (8 of 12 received)";
  })) << r.c().Waiting(1, 8);
  EXPECT_FALSE(r.c().StepComplete(1, 11));
  EXPECT_TRUE(r.c().StepComplete(1, 12));
}

TEST(Lockstep, WaitingNamesParticipantsBeforeFrames) {
  Rig r;
  r.JoinBoth();
  r.a.DoneAt(0, Rig::T(0), 1, 5, g_clock.Now());
  ASSERT_TRUE(r.Until([&] {
    r.c().StepComplete(0, 0);
    return r.c().Waiting(0, 0) == "b (done with step -1)";
  })) << r.c().Waiting(0, 0);
  // Frames are missing too, but the missing participant is what is reported.
  EXPECT_FALSE(r.c().StepComplete(0, 100));
  EXPECT_EQ(r.c().Waiting(0, 100), "b (done with step -1)");
}

// The speed controller's way (docs/icd.md, "Lockstep"): it joins paced by its SYNCs and sends
// no done reports; step k is done for it once the drives have received its SYNC of step k+1
// (by the SYNC's counter: the simulator passes the latest step whose SYNC came in; the SYNC of
// step 0 is sent on joining), and the frames it sent on joining count as before.
TEST(Lockstep, AParticipantPacedBySyncIsDoneWithStepKAtItsSyncOfStepKPlus1) {
  Rig r;
  r.a.Join(g_clock.Now());
  r.b.JoinPacedBySync(g_clock.Now(), 3);  // NMT start, heartbeat, SYNC of step 0
  ASSERT_TRUE(r.Until([&] { return r.c().AllJoined() && !r.c().StepComplete(-1, 2, 0); })) << r.c().Waiting(-1, 2, 0);
  EXPECT_EQ(r.c().Waiting(-1, 2, 0), "CAN frames (2 of 3 received)");
  EXPECT_FALSE(r.c().StepComplete(-1, 3, -1)) << "joined, but its SYNC of step 0 is not in";
  EXPECT_EQ(r.c().Waiting(-1, 3, -1), "b (its SYNC of step 0, counter 1; the latest received: step -1)");
  EXPECT_TRUE(r.c().StepComplete(-1, 3, 0));

  r.a.DoneAt(0, Rig::T(0), 1, 0, g_clock.Now());
  ASSERT_TRUE(r.Until([&] {
    r.c().StepComplete(0, 3, 0);
    return r.c().Waiting(0, 3, 0) == "b (its SYNC of step 1, counter 2; the latest received: step 0)";
  })) << r.c().Waiting(0, 3, 0);
  EXPECT_FALSE(r.c().StepComplete(0, 3, 0));
  EXPECT_TRUE(r.c().WaitsOnBus(0, 3, 0)) << "a is done: what is missing comes over CAN";
  EXPECT_TRUE(r.c().StepComplete(0, 12, 1));
  EXPECT_FALSE(r.c().WaitsOnBus(0, 12, 1));
  // Step 1: a's report is missing, so step 1 waits on DDS whatever the SYNCs say.
  EXPECT_FALSE(r.c().StepComplete(1, 30, 2));
  EXPECT_FALSE(r.c().WaitsOnBus(1, 30, 2));
  EXPECT_EQ(r.c().Waiting(1, 30, 2), "a (done with step 0)");
}

// A done report from a node that is not a participant (outside the rig, or a typo in a rig
// file) changes nothing and is counted; one that goes back in a participant's steps too.
TEST(Lockstep, DoneReportsOfOthersChangeNothingAndAreCounted) {
  Rig r;
  dds::Participant p(r.cfg);
  LockstepParticipant stranger(p, "intruder");
  r.a.Join(g_clock.Now());
  r.b.Join(g_clock.Now());
  stranger.DoneAt(5, Rig::T(5), 6, 0, g_clock.Now());
  ASSERT_TRUE(r.Until([&] {
    r.c().AllJoined();
    return r.c().foreign_reports() > 0;
  }));
  EXPECT_FALSE(r.c().StepComplete(0, 0));
  EXPECT_EQ(r.c().Waiting(0, 0), "a (done with step -1), b (done with step -1)");
  EXPECT_EQ(r.c().foreign_reports(), 1u);
}

TEST(Lockstep, ParticipantTakesOnlyTicksFromItsNextStep) {
  Rig r;
  r.a.Join(g_clock.Now(), 2);
  EXPECT_EQ(r.a.next_step(), 2);
  hil_LockstepTick t{};

  r.c().PublishTick(1, g_clock.Now());
  ASSERT_TRUE(WaitForData(r.ws_a)) << "tick 1 never arrived";
  EXPECT_FALSE(r.a.PollTick(t)) << "took tick " << t.step;
  EXPECT_FALSE(r.a.PollTick(t));

  r.c().PublishTick(2, g_clock.Now());
  ASSERT_TRUE(WaitUntil(r.ws_a, [&] { return r.a.PollTick(t); }));
  EXPECT_EQ(t.step, 2);
  EXPECT_EQ(t.sample_time_ns, 2 * kPeriod.count());
  EXPECT_EQ(t.step_period_ns, kPeriod.count());
  EXPECT_FALSE(r.a.PollTick(t)) << "tick 2 taken twice";

  r.a.Done(t, 5, 0, g_clock.Now());
  EXPECT_EQ(r.a.next_step(), 5);
  for (const std::int64_t k : {3, 4}) {
    r.c().PublishTick(k, g_clock.Now());
    ASSERT_TRUE(WaitForData(r.ws_a)) << "tick " << k << " never arrived";
    EXPECT_FALSE(r.a.PollTick(t)) << "took tick " << t.step << " before step 5";
  }
  r.c().PublishTick(5, g_clock.Now());
  ASSERT_TRUE(WaitUntil(r.ws_a, [&] { return r.a.PollTick(t); }));
  EXPECT_EQ(t.step, 5);
  EXPECT_EQ(r.a.rejected(), 0u);
}

TEST(Lockstep, ALateParticipantStillGetsTheLastTick) {
  const dds::DdsConfig cfg = Loopback();
  dds::Participant sim(cfg);
  dds::WaitSet ws_sim(sim);
  LockstepCoordinator coord(sim, ws_sim, kCoordToken, {"late"}, kPeriod);
  coord.PublishTick(4, g_clock.Now());
  dds::Participant pl(cfg);
  dds::WaitSet ws(pl);
  LockstepParticipant late(pl, ws, kAToken, "late");
  hil_LockstepTick t{};
  ASSERT_TRUE(WaitUntil(ws, [&] { return late.PollTick(t); }));
  EXPECT_EQ(t.step, 4);
  EXPECT_EQ(t.sample_time_ns, 4 * kPeriod.count());
}

TEST(Lockstep, ALateCoordinatorStillSeesTheJoins) {
  Rig r;
  r.coord.reset();
  r.a.Join(g_clock.Now());
  r.b.DoneAt(6, Rig::T(6), 7, 2, g_clock.Now());
  r.coord.emplace(r.sim, r.ws_sim, kCoordToken, std::vector<std::string>{"a", "b"}, kPeriod);
  ASSERT_TRUE(r.Until([&] { return r.c().AllJoined(); })) << r.c().Waiting(0, 0);
  ASSERT_TRUE(r.Until([&] { return r.c().Waiting(7, 2) == "a (done with step -1), b (done with step 6)"; }))
      << r.c().Waiting(7, 2);
}

TEST(Lockstep, NoTickReaderMeansNoTicks) {
  Rig r;
  LockstepParticipant monitor(r.pa, "monitor");
  r.c().PublishTick(0, g_clock.Now());
  hil_LockstepTick t{};
  ASSERT_TRUE(WaitUntil(r.ws_a, [&] { return r.a.PollTick(t); }));  // the tick is out
  EXPECT_FALSE(monitor.PollTick(t));
  EXPECT_EQ(monitor.rejected(), 0u);
}

TEST(Lockstep, DoneNeverAsksForAnEarlierStep) {
  Rig r;
  r.a.DoneAt(4, Rig::T(4), 2, 0, g_clock.Now());
  EXPECT_EQ(r.a.next_step(), 5);
  r.a.DoneAt(5, Rig::T(5), 5, 0, g_clock.Now());
  EXPECT_EQ(r.a.next_step(), 6);
  r.a.Join(g_clock.Now(), -3);
  EXPECT_EQ(r.a.next_step(), 0);
  // What the coordinator gets is a valid report (its reader rejects next_step <= step): b is
  // done with 5 and due again at 6.
  r.b.DoneAt(5, Rig::T(5), 5, 0, g_clock.Now());
  ASSERT_TRUE(r.Until([&] {
    r.c().StepComplete(5, 0);
    return r.c().Waiting(6, 0).find("b (done with step 5)") != std::string::npos;
  })) << r.c().Waiting(6, 0);
  EXPECT_EQ(r.c().Waiting(5, 0).find("b"), std::string::npos) << r.c().Waiting(5, 0);
}

TEST(Lockstep, BadNamesAndPeriodsAreRejected) {
  const dds::DdsConfig cfg = Loopback();
  dds::Participant p(cfg);
  dds::WaitSet ws(p);
  EXPECT_THROW(LockstepParticipant(p, ""), std::invalid_argument);
  EXPECT_THROW(LockstepParticipant(p, std::string(65, 'n')), std::invalid_argument);
  EXPECT_NO_THROW(LockstepParticipant(p, std::string(63, 'n')));
  EXPECT_THROW(LockstepParticipant(p, ws, kAToken, ""), std::invalid_argument);
  try {
    LockstepParticipant bad(p, std::string(70, 'x'));
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(std::string(70, 'x')), std::string::npos) << e.what();
  }
  EXPECT_THROW(LockstepCoordinator(p, ws, kCoordToken, {"a"}, std::chrono::nanoseconds(0)), std::invalid_argument);
  EXPECT_THROW(LockstepCoordinator(p, ws, kCoordToken, {"a"}, std::chrono::nanoseconds(-10)), std::invalid_argument);
}

// node_name is string<64>: 64 characters fit, 65 do not, and the message says so.
TEST(Lockstep, NameLimitIsTheIdlBound) {
  const dds::DdsConfig cfg = Loopback();
  dds::Participant p(cfg);
  EXPECT_NO_THROW(LockstepParticipant(p, std::string(64, 'n')));
  try {
    LockstepParticipant(p, std::string(65, 'n'));
    ADD_FAILURE() << "a 65-character name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1..64 characters"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::node
