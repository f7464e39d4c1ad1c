// Reads off the control loop, the counterpart of writer_thread.hpp. Cyclone DDS 0.10's dds_take
// into caller-owned storage allocates nothing in most cycles, but now and then it makes one
// allocation inside its reader history cache (hil-master, twice in 290 s: docs/operating.md,
// Performance), and it takes the reader's lock, which Cyclone's receive thread holds while it
// stores a sample. A real-time loop therefore reads its samples from a QueuedReader's fixed
// ring, which the node's ReaderThread fills: the thread waits on the readers' conditions, takes
// what arrived and copies it into the rings; the loop copies a sample out and sets an atomic.
// Judging a sample (priming sample, Validate(), the counters) stays with the loop, so that the
// Reader's counters have one thread. Without a ReaderThread a QueuedReader takes in the caller's
// thread (lockstep, where a step waits for its inputs on a WaitSet and a hand-off per sample
// would cost a thread wake-up).
//
// Threads: one producer per QueuedReader (the ReaderThread), one consumer (the loop). Samples of
// one QueuedReader come out in the order they were taken.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "interfaces/dds/dds.hpp"
#include "interfaces/dds/policy_thread.hpp"

namespace hil::dds {

class ReaderThread;

/// One reader a ReaderThread fills from (implemented by QueuedReader<T>).
class ReaderLane {
 public:
  virtual ~ReaderLane() = default;
  /// The read condition the thread waits on (any sample state).
  virtual dds_entity_t condition() const noexcept = 0;
  /// Takes every sample the reader holds into the lane's ring; returns the number of takes that
  /// failed (counted, never thrown: this runs on the reader thread).
  virtual std::uint64_t Fill() noexcept = 0;
  /// Samples dropped so far because the lane's ring was full.
  virtual std::uint64_t dropped() const noexcept = 0;
};

/// The thread that takes a node's incoming samples. Attach every lane, then Start(); Stop() (or
/// the destructor) joins. Declare it after the QueuedReaders it fills, so that it is destroyed
/// (joined) before them.
class ReaderThread {
 public:
  /// The thread's wait set belongs to `participant`.
  explicit ReaderThread(const Participant& participant) : ws_(participant) {}
  ~ReaderThread() { Stop(); }
  ReaderThread(const ReaderThread&) = delete;
  ReaderThread& operator=(const ReaderThread&) = delete;

  /// Adds a lane; only before Start(). Throws std::logic_error once started.
  void Attach(ReaderLane& lane);
  /// Starts the thread (named "dds-reader"). With fifo_priority > 0 it runs SCHED_FIFO at that
  /// priority (the nodes give their loop's priority minus one), else SCHED_OTHER whatever the
  /// creating thread's policy. A refused policy is reported by sched_error() and the thread
  /// runs anyway.
  void Start(int fifo_priority = 0);
  /// Stops the thread and joins it; idempotent. Samples still in the readers stay there.
  void Stop() noexcept;

  bool running() const noexcept { return thread_.running(); }
  /// Takes that failed (dds_take returned an error), over all lanes.
  std::uint64_t errors() const noexcept { return errors_.load(std::memory_order_relaxed); }
  /// Samples dropped by full rings, over all lanes.
  std::uint64_t dropped() const noexcept;
  /// The errno text of a refused scheduling policy; empty if it was applied.
  const std::string& sched_error() const noexcept { return thread_.sched_error(); }

 private:
  void Run() noexcept;

  WaitSet ws_;
  std::vector<ReaderLane*> lanes_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> errors_{0};
  PolicyThread thread_;
};

/// A Reader<T> with a fixed ring of `capacity` samples that a ReaderThread fills. TakeOne()
/// takes from the ring (after OffloadTo) or from the reader itself (before); either way it hands
/// over only samples the Reader accepts (Reader::Admit: no priming sample, none that fails
/// Validate()). A full ring drops the newest sample and counts it.
template <HilTopic T>
class QueuedReader final : public ReaderLane {
 public:
  /// A reader with the given QoS and a ring of `capacity` (>= 1) samples.
  QueuedReader(const Participant& p, const Topic<T>& t, const Qos& qos, std::size_t capacity = 32, ReaderOptions o = {})
      : reader_(p, t, qos, o), ring_(capacity < 1 ? 1 : capacity) {}
  /// The topic kind's QoS (see Reader).
  QueuedReader(const Participant& p, const Topic<T>& t, std::size_t capacity = 32, ReaderOptions o = {})
      : QueuedReader(p, t, Qos(TopicTraits<T>::kKind), capacity, o) {}

  /// From now on the samples come through `thread` (attaches this lane to it; before its
  /// Start()). The reader then belongs to that thread: wait on it (WaitSet::Attach) or take
  /// from it only through this class.
  void OffloadTo(ReaderThread& thread) {
    thread.Attach(*this);
    thread_ = &thread;
  }

  /// Takes the next accepted sample into `out`; false if none is waiting. Offloaded, it copies
  /// out of preallocated storage: no allocation, no lock, no system call.
  bool TakeOne(T& out) {
    if (thread_ == nullptr) return reader_.TakeOne(out);
    for (;;) {
      const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
      if (tail == head_.load(std::memory_order_acquire)) return false;
      out = ring_[tail % ring_.size()];
      tail_.store(tail + 1, std::memory_order_release);  // the slot is free once copied
      if (reader_.Admit(out)) return true;
    }
  }

  dds_entity_t condition() const noexcept override { return reader_.condition(); }

  std::uint64_t Fill() noexcept override {
    try {
      for (;;) {
        const std::size_t n = reader_.TakeUnjudged(std::span<T>(batch_));
        for (std::size_t i = 0; i < n; ++i) {
          const std::uint64_t head = head_.load(std::memory_order_relaxed);
          if (head - tail_.load(std::memory_order_acquire) >= ring_.size()) {
            dropped_.fetch_add(1, std::memory_order_relaxed);
            continue;
          }
          ring_[head % ring_.size()] = batch_[i];
          head_.store(head + 1, std::memory_order_release);
        }
        if (n < batch_.size()) return 0;
      }
    } catch (...) {  // DdsError: counted by the thread, which goes on
      return 1;
    }
  }

  /// The underlying reader: its counters (rejected(), primes(), ...) are the consumer's, and
  /// WaitForPrime/WaitSet::Attach are for the reader not offloaded.
  Reader<T>& reader() noexcept { return reader_; }
  const Reader<T>& reader() const noexcept { return reader_; }
  /// Samples dropped because the ring was full.
  std::uint64_t dropped() const noexcept override { return dropped_.load(std::memory_order_relaxed); }
  /// Samples in the ring, not yet taken.
  std::size_t queued() const noexcept {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire));
  }
  std::size_t capacity() const noexcept { return ring_.size(); }

 private:
  Reader<T> reader_;
  std::vector<T> ring_;
  std::array<T, 8> batch_{};  ///< the reader thread's take buffer
  ReaderThread* thread_ = nullptr;
  std::atomic<std::uint64_t> head_{0};  ///< next slot the reader thread fills
  std::atomic<std::uint64_t> tail_{0};  ///< next slot the consumer takes
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace hil::dds
