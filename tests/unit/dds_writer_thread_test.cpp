// QueuedWriter and WriterThread (interfaces/dds/writer_thread.hpp): the order and stamps of
// queued writes, a full ring, a failed write, Stop() with samples queued, and the point of it
// all: the publishing thread makes no C heap allocation when it queues, while the same write
// made in place does (Cyclone's serialized sample). Each test's domain is leased (tests/unit/test_domain.hpp).
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <span>
#include <stdexcept>
#include <thread>
#include <vector>

#include "interfaces/dds/writer_thread.hpp"
#include "interfaces/time/deadline.hpp"
#include "tests/interop/samples.hpp"
#include "tests/unit/malloc_counter.hpp"
#include "tests/unit/test_domain.hpp"

namespace hil::dds {
namespace {

using namespace std::chrono_literals;

DdsConfig Loopback() { return DdsConfig{hil::testing::TestDomain(), "loopback"}; }

/// Takes until `n` samples arrived or 5 s passed (a condition with a deadline, not a sleep).
template <HilTopic T>
std::vector<T> TakeN(Participant& p, Reader<T>& reader, std::size_t n) {
  WaitSet ws(p);
  ws.Attach(reader, 1);
  std::vector<T> got;
  std::array<T, 16> buf{};
  const time::Deadline deadline(5s);
  while (got.size() < n && !deadline.Expired()) {
    ws.Wait(100ms);
    const std::size_t k = reader.Take(std::span(buf));
    for (std::size_t i = 0; i < k; ++i) got.push_back(buf[i]);
  }
  return got;
}

/// True once the writer thread has written everything queued on `w` (within 5 s).
template <HilTopic T>
bool Drained(const QueuedWriter<T>& w) {
  const time::Deadline deadline(5s);
  while (w.queued() > 0)
    if (deadline.Expired()) return false;
    else std::this_thread::yield();
  return true;
}

hil_WinchStates States(std::int64_t sample_time_ns) {
  hil_WinchStates s = interop::Make<hil_WinchStates>();
  s.sample_time_ns = sample_time_ns;
  return s;
}

TEST(QueuedWriter, WithoutAThreadWritesAtOnceWithTheCallersStamp) {
  Participant p(Loopback());
  Topic<hil_WinchStates> topic(p);
  Reader<hil_WinchStates> reader(p, topic, Qos(TopicKind::kStreamReliable));
  QueuedWriter<hil_WinchStates> w(p, topic, 4);
  ASSERT_TRUE(w.writer().WaitForReaders(1, 5s));
  hil_WinchStates s = States(5'000'000);
  EXPECT_TRUE(w.Publish(s, time::Nanoseconds(123)));
  EXPECT_EQ(s.seq, 1u);  // stamped in place, like Writer::Publish
  EXPECT_EQ(w.published(), 1u);
  EXPECT_EQ(w.queued(), 0u);
  const auto got = TakeN(p, reader, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].publish_time_ns, 123);
  EXPECT_EQ(got[0].sample_time_ns, 5'000'000);
}

TEST(QueuedWriter, TheThreadWritesInOrderStampedWithItsClock) {
  Participant p(Loopback());
  Topic<hil_WinchStates> topic(p);
  Reader<hil_WinchStates> reader(p, topic, WithHistory(TopicKind::kStreamReliable, 64));
  QueuedWriter<hil_WinchStates> w(p, topic, 64);
  time::SimulatedClock clock(time::Nanoseconds(777'000));
  WriterThread thread(clock);
  w.OffloadTo(thread);
  ASSERT_TRUE(w.writer().WaitForReaders(1, 5s));
  thread.Start();
  EXPECT_TRUE(thread.running());
  EXPECT_TRUE(thread.sched_error().empty()) << thread.sched_error();
  for (int i = 0; i < 40; ++i) {
    hil_WinchStates s = States(i * 5'000'000LL);
    ASSERT_TRUE(w.Publish(s, time::Nanoseconds(1)));  // the caller's stamp is not used
  }
  const auto got = TakeN(p, reader, 40);
  ASSERT_EQ(got.size(), 40u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].sample_time_ns, static_cast<std::int64_t>(i) * 5'000'000LL) << i;
    EXPECT_EQ(got[i].seq, i + 1) << i;
    EXPECT_EQ(got[i].publish_time_ns, 777'000) << i;
  }
  thread.Stop();
  EXPECT_FALSE(thread.running());
  EXPECT_EQ(w.published(), 40u);
  EXPECT_EQ(w.dropped(), 0u);
  EXPECT_EQ(thread.errors(), 0u);
}

TEST(QueuedWriter, AFullRingDropsTheNewSampleAndCountsIt) {
  Participant p(Loopback());
  Topic<hil_WinchStates> topic(p);
  Reader<hil_WinchStates> reader(p, topic, WithHistory(TopicKind::kStreamReliable, 16));
  QueuedWriter<hil_WinchStates> w(p, topic, 3);
  time::SimulatedClock clock;
  WriterThread thread(clock);
  w.OffloadTo(thread);  // not started: nothing drains the ring
  ASSERT_TRUE(w.writer().WaitForReaders(1, 5s));
  for (int i = 0; i < 3; ++i) {
    hil_WinchStates s = States(i);
    EXPECT_TRUE(w.Publish(s, {}));
  }
  hil_WinchStates extra = States(99);
  EXPECT_FALSE(w.Publish(extra, {}));
  EXPECT_EQ(w.dropped(), 1u);
  EXPECT_EQ(thread.dropped(), 1u);
  EXPECT_EQ(w.queued(), 3u);
  thread.Start();  // what was queued before the start goes out
  const auto got = TakeN(p, reader, 3);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[2].sample_time_ns, 2);
}

TEST(QueuedWriter, StopWritesWhatIsStillQueued) {
  Participant p(Loopback());
  Topic<hil_WinchStates> topic(p);
  Reader<hil_WinchStates> reader(p, topic, WithHistory(TopicKind::kStreamReliable, 64));
  QueuedWriter<hil_WinchStates> w(p, topic, 64);
  time::SimulatedClock clock;
  {
    WriterThread thread(clock);
    w.OffloadTo(thread);
    ASSERT_TRUE(w.writer().WaitForReaders(1, 5s));
    thread.Start();
    for (int i = 0; i < 50; ++i) {
      hil_WinchStates s = States(i);
      ASSERT_TRUE(w.Publish(s, {}));
    }
  }  // the destructor stops: every queued sample is written before the join
  EXPECT_EQ(w.queued(), 0u);
  EXPECT_EQ(w.published(), 50u);
  EXPECT_EQ(TakeN(p, reader, 50).size(), 50u);
}

TEST(WriterThread, AttachAfterStartIsRefused) {
  Participant p(Loopback());
  Topic<hil_Alarm> topic(p);
  QueuedWriter<hil_Alarm> w(p, topic);
  time::SimulatedClock clock;
  WriterThread thread(clock);
  thread.Start();
  EXPECT_THROW(w.OffloadTo(thread), std::logic_error);
}

TEST(WriterThread, AFailedWriteIsCountedAndTheNextOneGoesOut) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "Cyclone 0.10.2 leaks the serdata of a refused dds_write (see "
                  "Keys.CycloneRefusesToWriteAnUnknownEnumValue): LSan would fail this test";
#endif
  Participant p(Loopback());
  Topic<hil_Alarm> topic(p);
  Reader<hil_Alarm> reader(p, topic);
  QueuedWriter<hil_Alarm> w(p, topic);
  time::SimulatedClock clock;
  WriterThread thread(clock);
  w.OffloadTo(thread);
  ASSERT_TRUE(w.writer().WaitForReaders(1, 5s));
  thread.Start();
  hil_Alarm bad = interop::MakeAlarm();
  const int unknown = 42;  // not a Severity: Cyclone refuses to serialize it
  std::memcpy(&bad.severity, &unknown, sizeof unknown);
  hil_Alarm good = interop::MakeAlarm();
  good.code = 7;
  ASSERT_TRUE(w.Publish(bad, {}));
  ASSERT_TRUE(w.Publish(good, {}));
  const auto got = TakeN(p, reader, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].code, 7u);
  thread.Stop();
  EXPECT_EQ(thread.errors(), 1u);
  EXPECT_EQ(w.published(), 1u);
}

// The reason for the writer thread: hil_WinchStates serializes to more than Cyclone's 256-byte
// pool entries, so each dds_write mallocs. Queued, the publishing thread makes no allocation.
TEST(WriterThread, QueuingMakesNoHeapAllocationWhereWritingDoes) {
  if (!test::ThreadMallocCounter::Available()) GTEST_SKIP() << "malloc counting is off under sanitizers";
  Participant p(Loopback());
  Topic<hil_WinchStates> topic(p);
  Reader<hil_WinchStates> reader(p, topic, WithHistory(TopicKind::kStreamReliable, 256));
  QueuedWriter<hil_WinchStates> inline_writer(p, topic, 8);
  QueuedWriter<hil_WinchStates> queued_writer(p, topic, 8);
  time::SimulatedClock clock;
  WriterThread thread(clock);
  queued_writer.OffloadTo(thread);
  ASSERT_TRUE(inline_writer.writer().WaitForReaders(1, 5s));
  ASSERT_TRUE(queued_writer.writer().WaitForReaders(1, 5s));
  thread.Start();
  std::array<hil_WinchStates, 16> buf{};
  hil_WinchStates s = States(0);
  // Warm up both paths (Cyclone's pools, the reader's history).
  for (int i = 0; i < 50; ++i) {
    inline_writer.Publish(s, {});
    queued_writer.Publish(s, {});
    ASSERT_TRUE(Drained(queued_writer));
    (void)reader.Take(std::span(buf));
  }
  std::uint64_t inline_allocations = 0, queued_allocations = 0;
  int queued_ok = 0;
  for (int i = 0; i < 200; ++i) {
    {
      test::ThreadMallocCounter c;
      inline_writer.Publish(s, {});
      inline_allocations += c.count();
    }
    {
      test::ThreadMallocCounter c;
      queued_ok += queued_writer.Publish(s, {}) ? 1 : 0;
      queued_allocations += c.count();
    }
    ASSERT_TRUE(Drained(queued_writer));
    (void)reader.Take(std::span(buf));
  }
  EXPECT_EQ(queued_ok, 200);
  EXPECT_EQ(queued_allocations, 0u);
  EXPECT_GE(inline_allocations, 200u) << "the counter should see Cyclone's malloc per write";
}

}  // namespace
}  // namespace hil::dds
