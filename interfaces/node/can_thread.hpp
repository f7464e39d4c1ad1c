// A CAN bus's receive side on its own thread: frames are handed to a handler on that thread as
// they arrive (Boost.Asio's io_context runs the bus's asynchronous receive). RAII: the
// destructor stops the bus and joins the thread.
#pragma once

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>

#include <array>
#include <cstdint>
#include <mutex>
#include <thread>

#include "interfaces/can/bus.hpp"

namespace hil::node {

/// Runs `bus.StartReceive` on a thread of its own.
class CanReceiveThread {
 public:
  CanReceiveThread(can::CanBus& bus, can::CanBus::Handler handler);
  ~CanReceiveThread();
  CanReceiveThread(const CanReceiveThread&) = delete;
  CanReceiveThread& operator=(const CanReceiveThread&) = delete;

 private:
  can::CanBus& bus_;
  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  std::thread thread_;
};

/// A fixed-capacity frame queue between the receive thread and a node's loop (no allocation).
class FrameQueue {
 public:
  static constexpr int kCapacity = 256;
  /// False (and counted) when full.
  bool Push(const can::CanFrame& f);
  /// Moves every queued frame into `out` (up to its capacity); returns how many.
  int PopAll(std::array<can::CanFrame, kCapacity>& out);
  std::uint64_t dropped() const;

 private:
  mutable std::mutex m_;
  std::array<can::CanFrame, kCapacity> ring_{};
  int head_ = 0, size_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace hil::node
