#include "interfaces/dds/writer_thread.hpp"

#include <stdexcept>

namespace hil::dds {

void WriterThread::Attach(WriterLane& lane) {
  if (running()) throw std::logic_error("WriterThread::Attach after Start");
  lanes_.push_back(&lane);
}

void WriterThread::Start(int fifo_priority) {
  if (running()) return;
  stop_.store(false, std::memory_order_relaxed);
  thread_.Start("dds-writer", fifo_priority, [this] { Run(); });
}

void WriterThread::Stop() noexcept {
  if (!running()) return;
  stop_.store(true, std::memory_order_release);
  Notify();
  thread_.Join();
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

void WriterThread::Run() noexcept {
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
