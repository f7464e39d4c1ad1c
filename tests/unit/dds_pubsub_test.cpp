// DDS unit tests on loopback, in process: every type round trip, transient-local late joiners,
// keyed health instances, waitset deadlines, validation on the reader side, moves.
//
// Domain ids: each test runs in a domain of its own, leased (tests/unit/test_domain.hpp), so that
// ctest -j and other build trees run beside it.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>
#include <type_traits>

#include "interfaces/dds/dds.hpp"
#include "interfaces/time/clock.hpp"
#include "interfaces/time/deadline.hpp"
#include "tests/interop/samples.hpp"
#include "tests/unit/test_domain.hpp"

namespace hil::dds {
namespace {

// The tests' clock for publish stamps (the layer reads none of its own).
hil::time::MonotonicClock g_clock;

// Stores a raw value in an enum field without forming an out-of-range enum value in C++.
template <typename E>
void SetRaw(E& e, std::int32_t v) {
  static_assert(sizeof(E) == sizeof v);
  std::memcpy(&e, &v, sizeof v);
}

using namespace std::chrono_literals;

DdsConfig Loopback() { return DdsConfig{hil::testing::TestDomain(), "loopback"}; }

template <typename T>
class RoundTrip : public ::testing::Test {};
using AllTypes = ::testing::Types<hil_SensorReadings, hil_GroundTruth, hil_WinchSpeedInstructions, hil_WinchStates,
                                  hil_MissionCommand, hil_MissionAck, hil_MissionStatus, hil_Alarm, hil_NodeHealth>;
TYPED_TEST_SUITE(RoundTrip, AllTypes);

TYPED_TEST(RoundTrip, EveryFieldArrivesIntact) {
  using T = TypeParam;
  Participant p(Loopback());
  Topic<T> topic(p);
  Reader<T> reader(p, topic);
  Writer<T> writer(p, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  T sent = interop::Make<T>();
  ASSERT_TRUE(Validate(sent).ok()) << Validate(sent).ToString();
  writer.Write(sent);
  ASSERT_TRUE(reader.WaitForData(5s));
  T got{};
  ASSERT_TRUE(reader.TakeOne(got));
  EXPECT_EQ(0, std::memcmp(&sent, &got, sizeof(T))) << TopicTraits<T>::kName;
  EXPECT_EQ(reader.rejected(), 0u);
  EXPECT_FALSE(reader.TakeOne(got));
}

TYPED_TEST(RoundTrip, PublishStampsSeqAndPublishTime) {
  using T = TypeParam;
  Participant p(Loopback());
  Topic<T> topic(p);
  Reader<T> reader(p, topic);
  Writer<T> writer(p, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  T s = interop::Make<T>();
  const std::int64_t before = g_clock.Now().count();
  writer.Publish(s, g_clock.Now());
  ASSERT_TRUE(reader.WaitForData(5s));
  T got{};
  ASSERT_TRUE(reader.TakeOne(got));
  EXPECT_EQ(got.seq, 1u);
  EXPECT_GE(got.publish_time_ns, before);
  EXPECT_LE(got.publish_time_ns, g_clock.Now().count());
}

TEST(Durability, LateJoinerGetsTheLastStatus) {
  Participant p(Loopback());
  Topic<hil_MissionStatus> topic(p);
  Writer<hil_MissionStatus> writer(p, topic);
  hil_MissionStatus s = interop::MakeMissionStatus();
  for (int i = 1; i <= 3; ++i) {
    s.active_command_id = static_cast<std::uint64_t>(i);
    writer.Publish(s, g_clock.Now());
  }
  // A second participant joins afterwards (as a late hil-monitor would).
  Participant late(Loopback());
  Topic<hil_MissionStatus> late_topic(late);
  Reader<hil_MissionStatus> reader(late, late_topic);
  ASSERT_TRUE(reader.WaitForData(5s));
  std::array<hil_MissionStatus, 8> got{};
  const std::size_t n = reader.Take(got);
  ASSERT_EQ(n, 1u);
  EXPECT_EQ(got[0].active_command_id, 3u);
  EXPECT_EQ(got[0].seq, 3u);
}

TEST(Durability, LateJoinerGetsTheLastHealthOfEveryNode) {
  Participant p(Loopback());
  Topic<hil_NodeHealth> topic(p);
  Writer<hil_NodeHealth> writer(p, topic);
  for (const char* name : {"hil-simulator", "hil-master", "hil-speed-controller"})
    for (int k = 1; k <= 2; ++k) {
      hil_NodeHealth h = interop::MakeNodeHealth();
      interop::Copy(h.node_name, name);
      h.overruns = static_cast<std::uint64_t>(k);
      writer.Publish(h, g_clock.Now());
    }
  Reader<hil_NodeHealth> reader(p, topic);
  ASSERT_TRUE(reader.WaitForData(5s));
  std::array<hil_NodeHealth, 8> got{};
  std::array<dds_sample_info_t, 8> infos{};
  std::size_t n = 0;
  const hil::time::Deadline deadline(5s);
  while (n < 3 && !deadline.Expired()) {
    n += reader.Take(std::span(got).subspan(n), std::span(infos).subspan(n));
    if (n < 3) reader.WaitForData(100ms);
  }
  ASSERT_EQ(n, 3u);
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(got[i].overruns, 2u) << got[i].node_name;
  EXPECT_NE(infos[0].instance_handle, infos[1].instance_handle);
  EXPECT_NE(infos[1].instance_handle, infos[2].instance_handle);
  EXPECT_NE(infos[0].instance_handle, infos[2].instance_handle);
}

TEST(Keys, DisposeOfOneNodeLeavesTheOthers) {
  Participant p(Loopback());
  Topic<hil_NodeHealth> topic(p);
  Reader<hil_NodeHealth> reader(p, topic);
  Writer<hil_NodeHealth> writer(p, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  hil_NodeHealth a = interop::MakeNodeHealth();
  hil_NodeHealth b = a;
  interop::Copy(b.node_name, "hil-monitor");
  writer.Publish(a, g_clock.Now());
  writer.Publish(b, g_clock.Now());
  writer.Dispose(a);
  ASSERT_TRUE(reader.WaitForData(5s));
  std::array<hil_NodeHealth, 8> got{};
  std::array<dds_sample_info_t, 8> infos{};
  std::size_t n = 0;
  const hil::time::Deadline deadline(5s);
  while (n < 2 && !deadline.Expired()) {
    n += reader.Take(std::span(got).subspan(n), std::span(infos).subspan(n));
    if (n < 2) reader.WaitForData(100ms);
  }
  // Both instances' last data; a's is marked disposed, b's alive.
  ASSERT_EQ(n, 2u);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::strcmp(got[i].node_name, a.node_name) == 0) EXPECT_EQ(infos[i].instance_state, DDS_IST_NOT_ALIVE_DISPOSED);
    else EXPECT_EQ(infos[i].instance_state, DDS_IST_ALIVE) << got[i].node_name;
  }
}

TEST(Keys, CycloneRefusesToWriteAnUnknownEnumValue) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "Cyclone 0.10.2 leaks 256 bytes (the serdata) of a refused dds_write: LSan "
                  "would fail this test for a bug that is not ours";
#endif
  Participant p(Loopback());
  Topic<hil_Alarm> topic(p);
  Writer<hil_Alarm> writer(p, topic);
  hil_Alarm a = interop::MakeAlarm();
  SetRaw(a.severity, 42);
  try {
    writer.Write(a);
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_STREQ(e.call(), "dds_write");
    EXPECT_EQ(e.retcode(), DDS_RETCODE_BAD_PARAMETER);
  }
}

TEST(WaitSetTest, ReturnsAtTheDeadlineWhenNothingArrives) {
  Participant p(Loopback());
  Topic<hil_SensorReadings> topic(p);
  Reader<hil_SensorReadings> reader(p, topic);
  WaitSet ws(p);
  ws.Attach(reader, 7);
  const hil::time::Stopwatch t0(hil::time::Monotonic());
  const auto triggered = ws.Wait(100ms);
  const auto dt = t0.Elapsed();
  EXPECT_TRUE(triggered.empty());
  EXPECT_GE(dt, 95ms);
  EXPECT_LT(dt, 1s);
  // A deadline already passed returns at once.
  const hil::time::Stopwatch t1(hil::time::Monotonic());
  EXPECT_TRUE(ws.WaitUntil(hil::time::Deadline(-1s)).empty());
  EXPECT_LT(t1.Elapsed(), 500ms);
}

TEST(WaitSetTest, ReturnsTheTokenOfTheReaderWithData) {
  Participant p(Loopback());
  Topic<hil_SensorReadings> ts(p);
  Topic<hil_WinchStates> tw(p);
  Reader<hil_SensorReadings> rs(p, ts);
  Reader<hil_WinchStates> rw(p, tw);
  Writer<hil_WinchStates> w(p, tw);
  WaitSet ws(p);
  ws.Attach(rs, 1);
  ws.Attach(rw, 2);
  ASSERT_TRUE(w.WaitForReaders(1, 5s));
  hil_WinchStates s = interop::MakeWinchStates();
  w.Publish(s, g_clock.Now());
  const auto triggered = ws.Wait(5s);
  ASSERT_EQ(triggered.size(), 1u);
  EXPECT_EQ(triggered[0], 2);
}

TEST(WaitSetTest, WakeFromAnotherThreadEndsTheWait) {
  Participant p(Loopback());
  WaitSet ws(p);
  std::thread t([&] { ws.Wake(); });
  const auto triggered = ws.Wait(10s);
  t.join();
  ASSERT_EQ(triggered.size(), 1u);
  EXPECT_EQ(triggered[0], WaitSet::kWakeToken);
  EXPECT_TRUE(ws.Wait(1ms).empty());  // the wake was consumed
}

TEST(Validation, ReaderRejectsAndCountsBadSamplesAndNeverHandsThemOver) {
  Participant p(Loopback());
  Topic<hil_SensorReadings> topic(p);
  Qos qos(TopicKind::kStream);
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
  Reader<hil_SensorReadings> reader(p, topic, qos);
  Writer<hil_SensorReadings> writer(p, topic, qos);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  hil_SensorReadings bad_nan = interop::MakeSensorReadings();
  bad_nan.depth_m[2] = std::numeric_limits<double>::quiet_NaN();
  hil_SensorReadings bad_inf = interop::MakeSensorReadings();
  bad_inf.heel_rad = std::numeric_limits<double>::infinity();
  hil_SensorReadings bad_range = interop::MakeSensorReadings();
  bad_range.depth_m[0] = 100.5;
  hil_SensorReadings good = interop::MakeSensorReadings();
  writer.Publish(bad_nan, g_clock.Now());
  writer.Publish(bad_inf, g_clock.Now());
  writer.Publish(bad_range, g_clock.Now());
  writer.Publish(good, g_clock.Now());
  std::array<hil_SensorReadings, 8> got{};
  std::size_t n = 0;
  const hil::time::Deadline deadline(5s);
  while (reader.rejected() + n < 4 && !deadline.Expired()) {
    reader.WaitForData(100ms);
    n += reader.Take(std::span(got).subspan(n));
  }
  ASSERT_EQ(n, 1u);
  EXPECT_EQ(got[0].seq, 4u);
  EXPECT_EQ(reader.rejected(), 3u);
  EXPECT_STREQ(reader.last_rejection().field, "depth_m");
  EXPECT_EQ(reader.last_rejection().index, 0);
}

TEST(Validation, LoanedTakeMarksBadSamplesUnusable) {
  Participant p(Loopback());
  Topic<hil_MissionCommand> topic(p);
  Reader<hil_MissionCommand> reader(p, topic);
  Writer<hil_MissionCommand> writer(p, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  hil_MissionCommand bad = interop::MakeMissionCommand();
  bad.speed_m_per_min = std::numeric_limits<double>::quiet_NaN();
  hil_MissionCommand good = interop::MakeMissionCommand();
  writer.Publish(bad, g_clock.Now());
  writer.Publish(good, g_clock.Now());
  int usable = 0, total = 0;
  const hil::time::Deadline deadline(5s);
  while (total < 2 && !deadline.Expired()) {
    reader.WaitForData(100ms);
    Loan<hil_MissionCommand> loan = reader.TakeLoaned();
    for (int i = 0; i < loan.size(); ++i) {
      ++total;
      if (loan.usable(i)) {
        ++usable;
        EXPECT_EQ(loan[i].command_id, interop::kCmdId);
        EXPECT_EQ(loan[i].seq, 2u);
      }
    }
  }  // each loan is returned here
  EXPECT_EQ(total, 2);
  EXPECT_EQ(usable, 1);
  EXPECT_EQ(reader.rejected(), 1u);
  EXPECT_STREQ(reader.last_rejection().field, "speed_m_per_min");
}

TEST(Validation, CanBeTurnedOff) {
  Participant p(Loopback());
  Topic<hil_Alarm> topic(p);
  Reader<hil_Alarm> reader(p, topic, ReaderOptions{.validate = false});
  Writer<hil_Alarm> writer(p, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  hil_Alarm a = interop::MakeAlarm();
  a.source[0] = '\0';  // invalid: no source
  writer.Publish(a, g_clock.Now());
  ASSERT_TRUE(reader.WaitForData(5s));
  hil_Alarm got{};
  ASSERT_TRUE(reader.TakeOne(got));
  EXPECT_STREQ(got.source, "");
  EXPECT_EQ(reader.rejected(), 0u);
}

TEST(Entities, MoveButNeverCopy) {
  static_assert(!std::is_copy_constructible_v<Participant>);
  static_assert(!std::is_copy_assignable_v<Participant>);
  static_assert(!std::is_copy_constructible_v<Writer<hil_Alarm>>);
  static_assert(!std::is_copy_constructible_v<Reader<hil_Alarm>>);
  static_assert(!std::is_copy_constructible_v<Topic<hil_Alarm>>);
  static_assert(!std::is_copy_constructible_v<Loan<hil_Alarm>>);
  static_assert(!std::is_copy_constructible_v<WaitSet>);
  static_assert(std::is_nothrow_move_constructible_v<Participant>);
  static_assert(std::is_nothrow_move_constructible_v<Loan<hil_Alarm>>);
  Participant a(Loopback());
  Participant b(std::move(a));
  EXPECT_EQ(a.get(), 0);
  EXPECT_GT(b.get(), 0);
  Topic<hil_Alarm> t(b);
  Topic<hil_Alarm> t2(std::move(t));
  Writer<hil_Alarm> w(b, t2);
  Writer<hil_Alarm> w2(std::move(w));
  EXPECT_EQ(w.get(), 0);
  hil_Alarm al = interop::MakeAlarm();
  w2.Publish(al, g_clock.Now());
  EXPECT_EQ(w2.seq(), 1u);
}

TEST(Entities, ErrorsNameTheCallAndCycloneText) {
  Participant p(Loopback());
  Topic<hil_Alarm> t(p);
  Qos qos(TopicKind::kEvent);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, -5);  // inconsistent
  try {
    Writer<hil_Alarm> w(p, t, qos);
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_STREQ(e.call(), "dds_create_writer");
    EXPECT_NE(std::string(e.what()).find("dds_create_writer failed: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(dds_strretcode(e.retcode())), std::string::npos) << e.what();
  }
}

// Lockstep start (docs/icd.md, "Priming"): the priming sample tells the reader that the reliable
// session with its writer works; it is never handed over as data.
TEST(Priming, TheReaderDropsThePrimeAndTakesWhatFollows) {
  Participant p(Loopback());
  Topic<hil_WinchStates> topic(p);
  Reader<hil_WinchStates> reader(p, topic, dds::WithHistory(TopicKind::kStreamReliable, 16));
  Writer<hil_WinchStates> writer(p, topic);
  writer.WritePrime();  // before the match: it reaches the reader from the transient-local history
  ASSERT_TRUE(reader.WaitForPrime(5s));
  hil_WinchStates s = interop::Make<hil_WinchStates>();
  writer.Publish(s, g_clock.Now());
  ASSERT_TRUE(reader.WaitForData(5s));
  hil_WinchStates got{};
  ASSERT_TRUE(reader.TakeOne(got));
  EXPECT_EQ(got.seq, 1u) << "the prime is not data: the first sample taken is seq 1";
  EXPECT_FALSE(reader.TakeOne(got));
  EXPECT_EQ(reader.primes(), 1u);
  EXPECT_EQ(reader.rejected(), 0u) << "a prime is not a rejected sample";
}

TEST(Priming, WaitForPrimeLeavesTheSamplesAndTimesOutWithoutOne) {
  Participant p(Loopback());
  Topic<hil_WinchStates> topic(p);
  Reader<hil_WinchStates> reader(p, topic, dds::WithHistory(TopicKind::kStreamReliable, 16));
  Writer<hil_WinchStates> writer(p, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  hil_WinchStates s = interop::Make<hil_WinchStates>();
  writer.Publish(s, g_clock.Now());  // data, but no prime
  ASSERT_TRUE(reader.WaitForData(5s));
  const hil::time::Stopwatch start(hil::time::Monotonic());
  EXPECT_FALSE(reader.WaitForPrime(200ms));
  EXPECT_GE(start.Elapsed(), 200ms);
  hil_WinchStates got{};
  ASSERT_TRUE(reader.TakeOne(got)) << "looking for the prime must not take the data";
  EXPECT_EQ(got.seq, 1u);
  EXPECT_EQ(reader.primes(), 0u);
}

}  // namespace
}  // namespace hil::dds
