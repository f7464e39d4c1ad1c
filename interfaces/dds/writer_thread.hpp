// Writes off the control loop. Cyclone DDS 0.10's dds_write allocates on the C heap for a
// sample whose serialized form exceeds its 256-byte pool entries (hil_WinchStates,
// hil_GroundTruth, hil_NodeHealth) and for a topic keyed by a string (node health, bus load),
// and takes locks and a sendmsg on the way. A real-time loop therefore hands its samples to a
// QueuedWriter, whose fixed ring the node's WriterThread drains: the loop copies a sample and
// sets an atomic, and the allocation happens on the writer thread (docs/operating.md,
// Performance). Without a WriterThread a QueuedWriter writes in the caller's thread (lockstep,
// where each step's outputs must be on the wire before its LockstepDone, and where a thread
// hand-off per step would cost more than the write).
//
// Threads: one producer per QueuedWriter (the loop), one consumer (the WriterThread). Samples of
// one QueuedWriter are written in the order they were queued; samples of different writers are
// not ordered against each other.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "interfaces/dds/dds.hpp"
#include "interfaces/dds/policy_thread.hpp"
#include "interfaces/time/clock.hpp"

namespace hil::dds {

class WriterThread;

/// One queue a WriterThread drains (implemented by QueuedWriter<T>).
class WriterLane {
 public:
  virtual ~WriterLane() = default;
  /// Writes every queued sample, stamping each with clock.Now() as its publish time; returns
  /// the number of writes that failed (counted, never thrown: this runs on the writer thread).
  virtual std::uint64_t Drain(const time::Clock& clock) noexcept = 0;
  /// Samples dropped so far because the lane's ring was full.
  virtual std::uint64_t dropped() const noexcept = 0;
};

/// The thread that writes a node's queued samples. Attach every lane, then Start(); Stop() (or
/// the destructor) writes what is still queued and joins. Declare it after the QueuedWriters
/// it drains, so that it is destroyed (joined) before them.
class WriterThread {
 public:
  /// `clock` stamps each write's publish time (CLOCK_MONOTONIC in the nodes).
  explicit WriterThread(const time::Clock& clock) : clock_(clock) {}
  ~WriterThread() { Stop(); }
  WriterThread(const WriterThread&) = delete;
  WriterThread& operator=(const WriterThread&) = delete;

  /// Adds a lane; only before Start(). Throws std::logic_error once started.
  void Attach(WriterLane& lane);
  /// Starts the thread (named "dds-writer"). With fifo_priority > 0 it runs SCHED_FIFO at that
  /// priority (the nodes give their loop's priority minus one, so that the loop preempts a
  /// write), else SCHED_OTHER whatever the creating thread's policy. A refused policy is
  /// reported by sched_error() and the thread runs anyway.
  void Start(int fifo_priority = 0);
  /// Writes what is queued, stops the thread and joins it; idempotent.
  void Stop() noexcept;
  /// Wakes the thread: called by QueuedWriter::Publish after it queued a sample. Makes a system
  /// call only when the thread sleeps.
  void Notify() noexcept;

  bool running() const noexcept { return thread_.running(); }
  /// Writes that failed (dds_write returned an error), over all lanes.
  std::uint64_t errors() const noexcept { return errors_.load(std::memory_order_relaxed); }
  /// Samples dropped by full rings, over all lanes.
  std::uint64_t dropped() const noexcept;
  /// The errno text of a refused scheduling policy; empty if it was applied.
  const std::string& sched_error() const noexcept { return thread_.sched_error(); }

 private:
  void Run() noexcept;

  const time::Clock& clock_;
  std::vector<WriterLane*> lanes_;
  std::atomic<std::uint32_t> wake_{0};  ///< bumped per Notify; the thread waits on a change
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> errors_{0};
  PolicyThread thread_;
};

/// A Writer<T> with a fixed ring of `capacity` samples for a WriterThread. Publish() queues
/// (after OffloadTo) or writes at once (before); a full ring drops the new sample and counts it.
template <HilTopic T>
class QueuedWriter final : public WriterLane {
 public:
  /// A writer of the topic kind's QoS (see Writer) and a ring of `capacity` (>= 1) samples.
  QueuedWriter(const Participant& p, const Topic<T>& t, std::size_t capacity = 16)
      : writer_(p, t), ring_(capacity < 1 ? 1 : capacity) {}
  QueuedWriter(const Participant& p, const Topic<T>& t, const Qos& qos, std::size_t capacity = 16)
      : writer_(p, t, qos), ring_(capacity < 1 ? 1 : capacity) {}

  /// From now on Publish() queues for `thread` (attaches this lane to it; before its Start()).
  void OffloadTo(WriterThread& thread) {
    thread.Attach(*this);
    thread_ = &thread;
  }

  /// Writes `s` stamped with seq and `publish_time` (no WriterThread), or queues a copy that the
  /// writer thread stamps when it writes it. False if the ring was full (the sample is dropped).
  /// Queuing copies into preallocated storage: no allocation, no lock, no system call unless
  /// the writer thread sleeps. Without a WriterThread a failed write throws DdsError.
  bool Publish(T& s, time::Nanoseconds publish_time) {
    if (thread_ == nullptr) {
      writer_.Publish(s, publish_time);
      published_.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= ring_.size()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    ring_[head % ring_.size()] = s;
    head_.store(head + 1, std::memory_order_release);
    thread_->Notify();
    return true;
  }

  /// Writes the priming sample (Writer::WritePrime) in place; lockstep only (no WriterThread).
  void WritePrime() { writer_.WritePrime(); }

  std::uint64_t Drain(const time::Clock& clock) noexcept override {
    std::uint64_t failed = 0;
    std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    for (; tail != head; ++tail) {
      scratch_ = ring_[tail % ring_.size()];
      tail_.store(tail + 1, std::memory_order_release);  // the slot is free once copied
      try {
        writer_.Publish(scratch_, clock.Now());
        published_.fetch_add(1, std::memory_order_relaxed);
      } catch (...) {  // DdsError: counted by the thread, the loop goes on
        ++failed;
      }
    }
    return failed;
  }

  /// The underlying writer (matched readers, dispose). Its seq() is the writer thread's while
  /// that runs: read published() instead.
  Writer<T>& writer() noexcept { return writer_; }
  /// Samples written so far.
  std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }
  /// Samples dropped because the ring was full.
  std::uint64_t dropped() const noexcept override { return dropped_.load(std::memory_order_relaxed); }
  /// Samples queued and not yet written.
  std::size_t queued() const noexcept {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire));
  }
  std::size_t capacity() const noexcept { return ring_.size(); }

 private:
  Writer<T> writer_;
  std::vector<T> ring_;
  T scratch_{};  ///< the writer thread's copy of the sample it writes
  WriterThread* thread_ = nullptr;
  std::atomic<std::uint64_t> head_{0};  ///< next slot the producer fills
  std::atomic<std::uint64_t> tail_{0};  ///< next slot the writer thread writes
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace hil::dds
