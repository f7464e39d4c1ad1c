#include "interfaces/dds/writer_thread.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <stdexcept>

namespace hil::dds {

void WriterThread::Attach(WriterLane& lane) {
  if (running()) throw std::logic_error("WriterThread::Attach after Start");
  lanes_.push_back(&lane);
}

void WriterThread::Start(int fifo_priority) {
  if (running()) return;
  stop_.store(false, std::memory_order_relaxed);
  sched_done_.store(false, std::memory_order_relaxed);
  sched_error_.clear();
  thread_ = std::thread([this, fifo_priority] { Run(fifo_priority); });
  // The policy is set by the thread itself; wait for it so that sched_error() is settled.
  while (!sched_done_.load(std::memory_order_acquire)) sched_done_.wait(false, std::memory_order_acquire);
}

void WriterThread::Stop() noexcept {
  if (!running()) return;
  stop_.store(true, std::memory_order_release);
  Notify();
  thread_.join();
}

std::uint64_t WriterThread::dropped() const noexcept {
  std::uint64_t n = 0;
  for (const WriterLane* lane : lanes_) n += lane->dropped();
  return n;
}

void WriterThread::Notify() noexcept {
  wake_.fetch_add(1, std::memory_order_release);
  wake_.notify_one();
}

void WriterThread::Run(int fifo_priority) noexcept {
  pthread_setname_np(pthread_self(), "dds-writer");
  // A thread inherits its creator's policy: a node under SCHED_FIFO would otherwise give its
  // writer the loop's own priority, and a write in progress would delay the loop's wake-up.
  sched_param sp{};
  sp.sched_priority = fifo_priority > 0 ? fifo_priority : 0;
  const int rc = pthread_setschedparam(pthread_self(), fifo_priority > 0 ? SCHED_FIFO : SCHED_OTHER, &sp);
  if (rc != 0) sched_error_ = std::strerror(rc);
  sched_done_.store(true, std::memory_order_release);
  sched_done_.notify_all();

  std::uint32_t seen = wake_.load(std::memory_order_acquire);
  for (;;) {
    // Read stop_ before draining: everything queued before Stop() is then written by this pass.
    const bool stopping = stop_.load(std::memory_order_acquire);
    for (WriterLane* lane : lanes_) errors_.fetch_add(lane->Drain(clock_), std::memory_order_relaxed);
    if (stopping) break;
    wake_.wait(seen, std::memory_order_acquire);
    seen = wake_.load(std::memory_order_acquire);
  }
}

}  // namespace hil::dds
