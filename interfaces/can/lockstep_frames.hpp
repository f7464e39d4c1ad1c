// The CAN half of a lockstep step (docs/icd.md, "Lockstep"), as pure logic: which frames belong
// to which step. Over CAN nothing carries a step number but the SYNC counter (the master's
// SYNC of step k has counter k mod 240 + 1) and, in lockstep, the simulator's TIME (the step's
// simulated time), so each side takes the frames of a step up to the frame that closes it:
//
//   controllers -> drives: RPDO1s, the master's heartbeat, NMT ... closed by the SYNC of the
//                          next step (SyncGroups, on the simulator's side);
//   drives -> controllers: TPDO1s, heartbeats, EMCYs ... closed by TIME of the step
//                          (StepFrames, on the speed controller's side).
//
// A frame of an id the other side never sends is from outside the rig: counted, dropped. A
// copy of a closing frame already taken is a resend (the sender did not get the answer: a
// flood made the kernel drop it): the frames before it are dropped, and a copy of the SYNC of
// the step under way asks the simulator for its step's frames again. Nothing here reads a
// clock, allocates or throws.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "interfaces/can/codec.hpp"

namespace hil::can {

/// The SYNC counter (1..240) of the SYNC that begins step k (k >= 0).
inline constexpr std::uint8_t SyncCounterOfStep(std::int64_t k) { return static_cast<std::uint8_t>(k % 240 + 1); }

/// What the drives take from the controllers: NMT, SYNC, their RPDO1s, the master's heartbeat.
bool TakenByDrives(const CanFrame& f);
/// What the controllers' master takes from the drives: TPDO1, EMCY and heartbeat of a drive,
/// and (lockstep) TIME.
bool TakenByMaster(const CanFrame& f);

/// At most this many frames in one step of either side (the rig sends about 20).
inline constexpr std::size_t kMaxStepFrames = 64;

/// Counts of what a collector took in and did not use.
struct StepFrameCounts {
  std::uint64_t foreign = 0;    ///< ids the other side never sends
  std::uint64_t malformed = 0;  ///< a closing frame that does not decode
  std::uint64_t extra = 0;      ///< frames of a step already taken (a resend), closing frames of no step, overflow
};

/// The simulator's side: the controllers' frames of each step, closed by the SYNC of the next.
class SyncGroups {
 public:
  enum class Result : std::uint8_t {
    kPending,      ///< kept for the step under way
    kStepClosed,   ///< the SYNC of the next step: TakeClosed() has the step's frames, SYNC last
    kResendAsked,  ///< a copy of the SYNC that began the step under way: send this step's frames again
    kDropped,      ///< not kept (counted)
  };
  /// One frame, in arrival order.
  Result Add(const CanFrame& f);
  /// The frames of the step just closed (valid until the next Add).
  std::span<const CanFrame> TakeClosed() const { return {closed_.data(), closed_n_}; }
  /// The latest step whose SYNC has come (-1: none yet; the SYNC of step 0 comes on joining).
  std::int64_t synced_step() const { return synced_step_; }
  const StepFrameCounts& counts() const { return counts_; }

 private:
  std::array<CanFrame, kMaxStepFrames> open_{}, closed_{};
  std::size_t open_n_ = 0, closed_n_ = 0;
  std::int64_t synced_step_ = -1;
  StepFrameCounts counts_;
};

/// The speed controller's side: the drives' frames of one step, closed by TIME of its time.
class StepFrames {
 public:
  enum class Result : std::uint8_t {
    kPending,   ///< kept for the step awaited
    kComplete,  ///< TIME of the step awaited: frames() are the step's
    kDropped,   ///< not kept (counted)
  };
  /// Awaits the step at `step_time_ns` (forgets what was kept).
  void Await(std::int64_t step_time_ns);
  /// One frame, in arrival order.
  Result Add(const CanFrame& f);
  /// The step's frames once complete (TIME not among them).
  std::span<const CanFrame> frames() const { return {frames_.data(), n_}; }
  const StepFrameCounts& counts() const { return counts_; }

 private:
  std::array<CanFrame, kMaxStepFrames> frames_{};
  std::size_t n_ = 0;
  std::int64_t awaited_ns_ = 0;
  StepFrameCounts counts_;
};

}  // namespace hil::can
