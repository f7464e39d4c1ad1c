// The feedback-to-command latency of the drive network in real time: from the drives' TPDO1s
// (their feedback, sent at the controller's SYNC) to drive 1's next RPDO1 (the controller's
// command computed from it). Each cycle gives two figures: from after the TPDO1s' send to when
// the receive thread took the RPDO1 (monotonic time), and from just before the send to the
// RPDO1's kernel receive stamp (CLOCK_REALTIME, the clock of the frames' stamps). Reads no
// clock: the caller hands in both times around each frame it handles; the records are
// allocated up front. Thread-safe (the receive thread records, the main thread reads).
#pragma once

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "interfaces/can/codec.hpp"

namespace hil::sim {

/// Records one latency pair per SYNC-to-RPDO1 cycle, up to a capacity.
class LatencyProbe {
 public:
  /// Room for `capacity` cycles, allocated now; 0: the probe is off.
  void Enable(std::size_t capacity);
  /// True once enabled with a capacity > 0.
  bool enabled() const { return enabled_.load(std::memory_order_acquire); }
  /// A frame the drives have just handled: `wall_before` is CLOCK_REALTIME read before they
  /// answered it, `mono_after` the monotonic time after their answer was sent. A SYNC starts a
  /// cycle; drive 1's RPDO1 ends it (recorded while there is room).
  void OnFrame(const can::CanFrame& f, std::chrono::nanoseconds wall_before, std::chrono::nanoseconds mono_after);
  /// From after the TPDO1s' send to when the receive thread took the RPDO1, ns, per cycle.
  std::vector<std::int64_t> Latencies() const;
  /// From just before the TPDO1s' send to the RPDO1's kernel receive stamp, ns, per cycle.
  std::vector<std::int64_t> Arrivals() const;

 private:
  mutable std::mutex m_;
  std::atomic<bool> enabled_{false};  ///< read by the receive thread without the lock
  std::size_t capacity_ = 0;
  std::vector<std::int64_t> latencies_, arrivals_;
  std::chrono::nanoseconds tpdo_sent_{0};
  std::int64_t tpdo_left_wall_ns_ = 0;
};

/// One distribution for the latency report: count, p50, p90, p99, p999, min and max (0 for an
/// empty one), in the unit of `v`. Sorts `v`.
nlohmann::json Distribution(std::vector<std::int64_t>& v);

}  // namespace hil::sim
