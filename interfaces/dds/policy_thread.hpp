// The helper threads of a node's DDS layer (WriterThread, ReaderThread) start the same way: a
// thread inherits its creator's scheduling policy, so a helper started from a SCHED_FIFO node
// would run at the loop's own priority and delay the loop's wake-up. PolicyThread sets its own
// name and policy first, then runs its body; Start() returns once the policy is settled.
#pragma once

#include <atomic>
#include <string>
#include <thread>
#include <utility>

namespace hil::dds {

/// A std::thread that names itself and sets its scheduling policy before it runs its body.
class PolicyThread {
 public:
  PolicyThread() = default;
  /// Joins (the body must have been told to end).
  ~PolicyThread() { Join(); }
  PolicyThread(const PolicyThread&) = delete;
  PolicyThread& operator=(const PolicyThread&) = delete;

  /// Starts `body` on a thread named `name` (at most 15 characters) at SCHED_FIFO
  /// `fifo_priority` (> 0) or SCHED_OTHER (0). A refused policy is reported by sched_error()
  /// and the body runs anyway. Returns once the policy is set; does nothing if running.
  template <typename Body>
  void Start(const char* name, int fifo_priority, Body body) {
    if (running()) return;
    ready_.store(false, std::memory_order_relaxed);
    sched_error_.clear();
    thread_ = std::thread([this, name, fifo_priority, body = std::move(body)]() mutable {
      sched_error_ = NameAndPolicy(name, fifo_priority);
      ready_.store(true, std::memory_order_release);
      ready_.notify_all();
      body();
    });
    while (!ready_.load(std::memory_order_acquire)) ready_.wait(false, std::memory_order_acquire);
  }
  /// Waits for the body to return; idempotent.
  void Join() noexcept {
    if (thread_.joinable()) thread_.join();
  }

  bool running() const noexcept { return thread_.joinable(); }
  /// The errno text of a refused scheduling policy; empty if it was applied.
  const std::string& sched_error() const noexcept { return sched_error_; }

 private:
  /// Names the calling thread and sets its policy; returns the error text, empty on success.
  static std::string NameAndPolicy(const char* name, int fifo_priority) noexcept;

  std::atomic<bool> ready_{false};
  std::string sched_error_;
  std::thread thread_;
};

}  // namespace hil::dds
