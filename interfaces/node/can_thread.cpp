#include "interfaces/node/can_thread.hpp"

#include "interfaces/node/node.hpp"

namespace hil::node {

CanReceiveThread::CanReceiveThread(can::CanBus& bus, can::CanBus::Handler handler)
    : bus_(bus), work_(boost::asio::make_work_guard(io_)) {
  bus_.StartReceive(io_, std::move(handler));
  thread_ = std::thread([this] {
    RaiseToLoopPriority();  // real time: the loop's own I/O (a SYNC is answered from here)
    io_.run();
  });
}

CanReceiveThread::~CanReceiveThread() {
  bus_.Stop();
  work_.reset();
  io_.stop();
  if (thread_.joinable()) thread_.join();
}

bool FrameQueue::Push(const can::CanFrame& f) {
  std::lock_guard<std::mutex> lock(m_);
  if (size_ == kCapacity) {
    ++dropped_;
    return false;
  }
  ring_[(head_ + size_) % kCapacity] = f;
  ++size_;
  return true;
}

int FrameQueue::PopAll(std::array<can::CanFrame, kCapacity>& out) {
  std::lock_guard<std::mutex> lock(m_);
  const int n = size_;
  for (int i = 0; i < n; ++i) out[i] = ring_[(head_ + i) % kCapacity];
  head_ = (head_ + n) % kCapacity;
  size_ = 0;
  return n;
}

std::uint64_t FrameQueue::dropped() const {
  std::lock_guard<std::mutex> lock(m_);
  return dropped_;
}

}  // namespace hil::node
