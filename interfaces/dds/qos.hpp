// The QoS of every topic kind, in one place (docs/icd.md (part 1, DDS), "QoS profiles").
#pragma once

#include <dds/dds.h>

#include <chrono>

namespace hil::dds {

enum class TopicKind {
  kStream,          ///< sensor readings, winch states, ground truth: best effort, keep last 1,
                    ///< deadline kStreamDeadline, volatile
  kInstruction,     ///< winch speed instructions: reliable, keep last 1, deadline, transient local
  kCommand,         ///< mission command and ack: reliable, keep last kCommandDepth, volatile
  kStatus,          ///< mission status, node health, CAN bus load: reliable, keep last 1 per
                    ///< instance, transient local, automatic liveliness with kLease
  kEvent,           ///< alarms: reliable, keep last kEventDepth, transient local, liveliness
  kStreamReliable,  ///< a stream writer (any reader matches), or a stream reader in lockstep
                    ///< (no sample may be lost): as kStream but reliable and transient local
  kLockstep,        ///< lockstep tick and done: reliable, keep last 1 per instance, transient
                    ///< local, liveliness with kLockstepLease, no deadline
};

inline constexpr std::chrono::milliseconds kStreamDeadline{100};  // 20 periods at 200 Hz
inline constexpr std::chrono::milliseconds kInstructionDeadline{100};
inline constexpr std::chrono::milliseconds kReliableBlocking{100};  // max_blocking_time
inline constexpr std::chrono::milliseconds kLease{3000};            // 3 health periods
inline constexpr std::chrono::milliseconds kLockstepLease{1000};    // a participant lost
inline constexpr int kCommandDepth = 32;
inline constexpr int kEventDepth = 64;

/// An owned dds_qos_t.
class Qos {
 public:
  Qos() : q_(dds_create_qos()) {}
  explicit Qos(TopicKind kind);
  ~Qos() {
    if (q_) dds_delete_qos(q_);
  }
  Qos(Qos&& o) noexcept : q_(o.q_) { o.q_ = nullptr; }
  Qos& operator=(Qos&& o) noexcept {
    if (this != &o) {
      if (q_) dds_delete_qos(q_);
      q_ = o.q_;
      o.q_ = nullptr;
    }
    return *this;
  }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  dds_qos_t* get() const noexcept { return q_; }

 private:
  dds_qos_t* q_;
};

/// Samples a stream or instruction writer keeps for a reader that matches late (transient
/// local). Discovery is asynchronous on both sides: a lockstep participant joins once its own
/// readers have matched, but the writer may learn of the reader later, while the run is already
/// stepping. With 4, hil-monitor once missed the winch state of t = 0 (the writer matched it
/// more than four 5 ms steps, about a millisecond of wall time, into the run); 256 steps are
/// 1.28 s of simulated time, some 40 ms of wall time at 30x, and as deep as hil-monitor's readers.
inline constexpr int kLateJoinerDepth = 256;

/// The kind's QoS with a deeper reader history (keep last `depth`): for a lockstep reader that
/// must pick one sample by its time while the next one may already have arrived.

inline Qos WithHistory(TopicKind kind, int depth) {
  Qos q(kind);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

inline dds_duration_t ToDuration(std::chrono::nanoseconds d) { return static_cast<dds_duration_t>(d.count()); }

}  // namespace hil::dds
