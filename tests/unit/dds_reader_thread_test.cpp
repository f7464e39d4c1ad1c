// QueuedReader and ReaderThread (interfaces/dds/reader_thread.hpp): the order of the samples
// the thread hands over, priming and invalid samples judged (and counted) by the consumer, a
// full ring, Stop(), and the point of it all: taking from the ring makes no C heap allocation
// and no Cyclone call on the consumer's thread. Each test's domain is leased (tests/unit/test_domain.hpp).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include "interfaces/dds/reader_thread.hpp"
#include "interfaces/time/deadline.hpp"
#include "tests/interop/samples.hpp"
#include "tests/unit/malloc_counter.hpp"
#include "tests/unit/test_domain.hpp"

namespace hil::dds {
namespace {

using namespace std::chrono_literals;
using Instructions = hil_WinchSpeedInstructions;

DdsConfig Loopback() { return DdsConfig{hil::testing::TestDomain(), "loopback"}; }

Instructions At(std::int64_t sample_time_ns) {
  Instructions s = interop::Make<Instructions>();
  s.sample_time_ns = sample_time_ns;
  return s;
}

/// Waits (yielding, with a 5 s deadline) until `done()`; true if it happened.
template <typename Done>
bool Eventually(Done done) {
  const time::Deadline deadline(5s);
  while (!done())
    if (deadline.Expired()) return false;
    else std::this_thread::yield();
  return true;
}

/// A reliable reader with a history of 64, so that nothing is replaced before the thread takes.
Qos Deep() { return WithHistory(TopicKind::kStreamReliable, 64); }

/// A QueuedReader of `capacity` offloaded to a started ReaderThread, and a writer it matches.
struct Offloaded {
  explicit Offloaded(std::size_t capacity)
      : p(Loopback()),
        topic(p),
        r(p, topic, Deep(), capacity),
        thread(p),
        w(p, topic, Qos(TopicKind::kStreamReliable)) {
    r.OffloadTo(thread);
    EXPECT_TRUE(w.WaitForReaders(1, 5s));
    thread.Start();
  }
  /// Writes a sample stamped `sample_time_ns` (seq numbered by the writer).
  void Write(std::int64_t sample_time_ns) {
    Instructions s = At(sample_time_ns);
    w.Publish(s, time::Nanoseconds(1));
  }
  Participant p;
  Topic<Instructions> topic;
  QueuedReader<Instructions> r;
  ReaderThread thread;  // after the reader it fills
  Writer<Instructions> w;
};

TEST(QueuedReader, WithoutAThreadTakesFromTheReaderAndJudgesAsTheReaderDoes) {
  Participant p(Loopback());
  Topic<Instructions> topic(p);
  QueuedReader<Instructions> r(p, topic, Deep(), 8);
  Writer<Instructions> w(p, topic, Qos(TopicKind::kStreamReliable));
  ASSERT_TRUE(w.WaitForReaders(1, 5s));
  w.WritePrime();
  Instructions good = At(5'000'000);
  w.Publish(good, time::Nanoseconds(1));
  ASSERT_TRUE(r.reader().WaitForPrime(5s));
  Instructions got{};
  ASSERT_TRUE(Eventually([&] { return r.TakeOne(got); }));
  EXPECT_EQ(got.sample_time_ns, 5'000'000);
  EXPECT_EQ(r.reader().primes(), 1u);
  EXPECT_EQ(r.queued(), 0u);  // no ring in use
  EXPECT_FALSE(r.TakeOne(got));
}

TEST(QueuedReader, TheThreadHandsTheSamplesOverInOrder) {
  Offloaded o(64);
  auto& r = o.r;
  auto& thread = o.thread;
  EXPECT_TRUE(thread.running());
  EXPECT_TRUE(thread.sched_error().empty()) << thread.sched_error();
  for (int i = 0; i < 40; ++i) o.Write(i * 5'000'000LL);
  std::vector<Instructions> got;
  ASSERT_TRUE(Eventually([&] {
    Instructions s{};
    while (r.TakeOne(s)) got.push_back(s);
    return got.size() >= 40;
  }));
  ASSERT_EQ(got.size(), 40u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].sample_time_ns, static_cast<std::int64_t>(i) * 5'000'000LL) << i;
    EXPECT_EQ(got[i].seq, i + 1) << i;
  }
  EXPECT_EQ(r.reader().accepted(), 40u);
  thread.Stop();
  EXPECT_FALSE(thread.running());
  EXPECT_EQ(thread.errors(), 0u);
  EXPECT_EQ(thread.dropped(), 0u);
}

TEST(QueuedReader, TheConsumerDropsPrimesAndRejectsInvalidSamplesCountingBoth) {
  Offloaded o(8);
  auto& r = o.r;
  o.w.WritePrime();
  Instructions bad = At(1);
  bad.speed_m_per_min[3] = std::nan("");
  o.w.Publish(bad, time::Nanoseconds(1));
  o.Write(2);
  // All three reach the ring as they are: the reader thread does not judge.
  ASSERT_TRUE(Eventually([&] { return r.queued() == 3; }));
  EXPECT_EQ(r.reader().primes(), 0u);
  Instructions got{};
  ASSERT_TRUE(r.TakeOne(got));
  EXPECT_EQ(got.sample_time_ns, 2);
  EXPECT_FALSE(r.TakeOne(got));
  EXPECT_EQ(r.reader().primes(), 1u);
  EXPECT_EQ(r.reader().rejected(), 1u);
  EXPECT_EQ(r.reader().accepted(), 1u);
  EXPECT_STREQ(r.reader().last_rejection().field, "speed_m_per_min");
  EXPECT_EQ(r.reader().last_rejection().index, 3);
}

TEST(QueuedReader, AFullRingDropsTheNewestAndCountsIt) {
  Offloaded o(3);
  auto& r = o.r;
  for (int i = 0; i < 5; ++i) o.Write(i);
  ASSERT_TRUE(Eventually([&] { return r.dropped() == 2; }));
  EXPECT_EQ(o.thread.dropped(), 2u);
  EXPECT_EQ(r.queued(), 3u);
  Instructions got{};
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(r.TakeOne(got));
    EXPECT_EQ(got.sample_time_ns, i);  // the oldest stay, the newest were dropped
  }
  EXPECT_FALSE(r.TakeOne(got));
  // The ring has room again: the next sample comes through.
  o.Write(99);
  ASSERT_TRUE(Eventually([&] { return r.TakeOne(got); }));
  EXPECT_EQ(got.sample_time_ns, 99);
}

TEST(ReaderThread, AttachAfterStartIsRefusedAndStopIsIdempotent) {
  Participant p(Loopback());
  Topic<Instructions> topic(p);
  QueuedReader<Instructions> r(p, topic);
  ReaderThread thread(p);
  thread.Start();
  EXPECT_THROW(r.OffloadTo(thread), std::logic_error);
  const time::MonotonicClock mono;
  const time::Stopwatch stopping(mono);
  thread.Stop();
  // Stop wakes the thread's wait: it does not wait out the 100 ms slice (a generous bound).
  EXPECT_LT(stopping.Elapsed(), 90ms);
  EXPECT_FALSE(thread.running());
  thread.Stop();
  EXPECT_FALSE(thread.running());
}

// The reason for the reader thread: the consumer's take is a copy out of the ring, with no
// Cyclone call and no allocation, however many samples go through.
TEST(ReaderThread, TakingFromTheRingMakesNoHeapAllocation) {
  if (!test::ThreadMallocCounter::Available()) GTEST_SKIP() << "malloc counting is off under sanitizers";
  Offloaded o(64);
  auto& r = o.r;
  std::uint64_t taken = 0, allocations = 0;
  Instructions got{};
  for (int i = 0; i < 200; ++i) {
    o.Write(i);
    ASSERT_TRUE(Eventually([&] { return r.queued() > 0; })) << i;
    test::ThreadMallocCounter c;
    while (r.TakeOne(got)) ++taken;
    allocations += c.count();
  }
  EXPECT_EQ(taken, 200u);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace hil::dds
