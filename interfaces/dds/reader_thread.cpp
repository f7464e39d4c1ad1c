#include "interfaces/dds/reader_thread.hpp"

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <cstring>
#include <stdexcept>

namespace hil::dds {

void ReaderThread::Attach(ReaderLane& lane) {
  if (running()) throw std::logic_error("ReaderThread::Attach after Start");
  ws_.AttachCondition(lane.condition(), static_cast<dds_attach_t>(lanes_.size()));
  lanes_.push_back(&lane);
}

void ReaderThread::Start(int fifo_priority) {
  if (running()) return;
  stop_.store(false, std::memory_order_relaxed);
  sched_done_.store(false, std::memory_order_relaxed);
  sched_error_.clear();
  thread_ = std::thread([this, fifo_priority] { Run(fifo_priority); });
  // The policy is set by the thread itself; wait for it so that sched_error() is settled.
  while (!sched_done_.load(std::memory_order_acquire)) sched_done_.wait(false, std::memory_order_acquire);
}

void ReaderThread::Stop() noexcept {
  if (!running()) return;
  stop_.store(true, std::memory_order_release);
  try {
    ws_.Wake();
  } catch (...) {  // the guard condition is gone: the wait's timeout ends the thread instead
  }
  thread_.join();
}

std::uint64_t ReaderThread::dropped() const noexcept {
  std::uint64_t n = 0;
  for (const ReaderLane* lane : lanes_) n += lane->dropped();
  return n;
}

void ReaderThread::Run(int fifo_priority) noexcept {
  pthread_setname_np(pthread_self(), "dds-reader");
  // A thread inherits its creator's policy (see WriterThread::Run).
  sched_param sp{};
  sp.sched_priority = fifo_priority > 0 ? fifo_priority : 0;
  const int rc = pthread_setschedparam(pthread_self(), fifo_priority > 0 ? SCHED_FIFO : SCHED_OTHER, &sp);
  if (rc != 0) sched_error_ = std::strerror(rc);
  sched_done_.store(true, std::memory_order_release);
  sched_done_.notify_all();

  // A stop is seen within one wait at worst (Wake() makes it immediate).
  constexpr std::chrono::milliseconds kWaitSlice{100};
  while (!stop_.load(std::memory_order_acquire)) {
    try {
      for (const dds_attach_t token : ws_.Wait(kWaitSlice))
        if (token >= 0 && static_cast<std::size_t>(token) < lanes_.size())  // not WaitSet::kWakeToken
          errors_.fetch_add(lanes_[static_cast<std::size_t>(token)]->Fill(), std::memory_order_relaxed);
    } catch (...) {  // DdsError from the wait: counted; the next wait tries again
      errors_.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

}  // namespace hil::dds
