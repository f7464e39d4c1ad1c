#include "interfaces/dds/reader_thread.hpp"

#include <chrono>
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
  thread_.Start("dds-reader", fifo_priority, [this] { Run(); });
}

void ReaderThread::Stop() noexcept {
  if (!running()) return;
  stop_.store(true, std::memory_order_release);
  try {
    ws_.Wake();
  } catch (...) {  // the guard condition is gone: the wait's timeout ends the thread instead
  }
  thread_.Join();
}

std::uint64_t ReaderThread::dropped() const noexcept {
  std::uint64_t n = 0;
  for (const ReaderLane* lane : lanes_) n += lane->dropped();
  return n;
}

void ReaderThread::Run() noexcept {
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
