// hil-faultbox's CAN half as pure logic (docs/scenarios.md, "CAN faults"): the frames between the
// controller cabinet and the plant pass through it, and a scenario's CAN faults (config::FaultSpec,
// kinds can_loss .. can_bus_load) drop, delay, duplicate, reorder, corrupt or hold them, take a
// node off the bus, or add foreign, babbling or filler frames.
//
// Time is an argument. In lockstep it is the plan's simulated time as the frames carry it: the
// simulator's TIME frame closes each step of the plant's side (its time t_k) and the cabinet's
// SYNC of step k+1 closes the cabinet's frames of step k (sent at t_k), so a frame of the plant
// is stamped t_{last TIME} + one step and one of the cabinet t_{last TIME}; a delay is released
// just before the closing frame of the step it falls in, and injections of a step go out just
// before its closing frame. The closing frames themselves (SYNC, TIME) are never touched in
// lockstep: they are the steps' clock. In real time the time is the caller's (the time since
// the drives' first frame, which the simulator sends at its t = 0) and the closing frames are
// frames like any other. Same plan, seed and frames in: the same frames out. Nothing here reads
// a clock, does I/O or allocates after construction.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "config/fault_plan.hpp"
#include "interfaces/can/codec.hpp"

namespace hil::faultbox {

/// Which way a frame goes.
enum class Side : std::uint8_t {
  kToPlant,    ///< from the cabinet (the speed controller) to the drives
  kToCabinet,  ///< from the drives (and, in lockstep, the simulator's TIME) to the cabinet
};

/// One frame to send, and where.
struct Forward {
  Side to = Side::kToPlant;
  can::CanFrame frame;
};

/// The frames to send after one call, in order (fixed capacity; what does not fit is counted
/// as lost in CanFaultStage::counters()).
class ForwardOut {
 public:
  static constexpr std::size_t kCapacity = 512;
  bool Push(Side to, const can::CanFrame& f) {
    if (n_ >= kCapacity) return false;
    items_[n_++] = {to, f};
    return true;
  }
  std::size_t size() const { return n_; }
  const Forward& operator[](std::size_t i) const { return items_[i]; }
  const Forward* begin() const { return items_.data(); }
  const Forward* end() const { return items_.data() + n_; }
  void Clear() { n_ = 0; }

 private:
  std::array<Forward, kCapacity> items_{};
  std::size_t n_ = 0;
};

/// What the stage did to the frames.
struct StageCounters {
  std::uint64_t in = 0;          ///< frames taken in
  std::uint64_t forwarded = 0;   ///< frames sent on (copies and injections included)
  std::uint64_t lost = 0;        ///< dropped by can_loss or can_bus_off
  std::uint64_t delayed = 0;     ///< held by can_delay
  std::uint64_t duplicated = 0;  ///< copies sent by can_duplicate
  std::uint64_t reordered = 0;   ///< held back behind the next frame by can_reorder
  std::uint64_t corrupted = 0;   ///< bits flipped by can_corrupt
  std::uint64_t held = 0;        ///< held by can_hold
  std::uint64_t injected = 0;    ///< can_inject, can_babble and can_bus_load frames
  std::uint64_t overflow = 0;    ///< frames lost because a queue or the output was full
};

class CanFaultStage {
 public:
  /// `plan`: a scenario's faults (the kinds other than CAN are ignored). `step_ns`: the
  /// lockstep step (the SYNC period). `bitrate_bps`: for can_bus_load's filler rate.
  CanFaultStage(const std::vector<config::FaultSpec>& plan, std::uint64_t seed, bool lockstep, std::int64_t step_ns,
                double bitrate_bps);

  /// A frame that arrived going `to`, at `now_ns` (real time: the plan's time; lockstep:
  /// ignored, the frames carry it). What to send now goes into `out`.
  void OnFrame(Side to, const can::CanFrame& f, std::int64_t now_ns, ForwardOut& out);
  /// Real time only: the plan's time is `now_ns`: delayed frames due, injections due and held
  /// frames whose hold ended go into `out`. Call it at least every millisecond.
  void Tick(std::int64_t now_ns, ForwardOut& out);

  /// The plan's time as the stage last saw it, ns.
  std::int64_t now_ns() const { return now_ns_; }
  const StageCounters& counters() const { return counters_; }
  /// True if the plan has a CAN fault (a rig without one needs no fault box).
  bool HasFaults() const { return !faults_.empty(); }

  /// The largest number of frames the delay, hold and reorder queues keep.
  static constexpr std::size_t kQueueCapacity = 8192;

 private:
  struct Fault {
    config::FaultSpec spec;
    std::int64_t start_ns = 0, end_ns = 0;
    std::uint64_t seen = 0;                   ///< frames it matched (every_nth)
    std::array<std::uint64_t, 2> injected{};  ///< injections made, per side
  };
  /// A delayed or held frame (a hold releases at its fault's end).
  struct Queued {
    std::int64_t release_ns = 0;
    std::uint64_t seq = 0;
    Side to = Side::kToPlant;
    can::CanFrame frame;
  };

  bool Closes(Side to, const can::CanFrame& f) const;
  static bool Matches(const config::FaultSpec& s, Side to, const can::CanFrame& f);
  void Pass(Side to, can::CanFrame f, std::int64_t t, ForwardOut& out);
  void Emit(Side to, const can::CanFrame& f, ForwardOut& out);
  void Enqueue(const Queued& q);
  void Release(std::int64_t t, Side only, bool any_side, ForwardOut& out);
  void Inject(std::int64_t t, Side only, bool any_side, ForwardOut& out);
  void FlushReorder(Side to, ForwardOut& out);

  std::vector<Fault> faults_;
  bool lockstep_;
  std::int64_t step_ns_;
  double bitrate_bps_;
  std::int64_t now_ns_ = 0;        ///< the plan's time
  std::int64_t last_time_ns_ = 0;  ///< lockstep: the last TIME frame's
  std::vector<Queued> queue_;      ///< delayed and held frames (capacity kQueueCapacity)
  std::uint64_t seq_ = 0;
  std::array<bool, 2> reorder_pending_{};
  std::array<can::CanFrame, 2> reorder_frame_{};
  can::Decoder decoder_;  ///< lockstep: TIME frames
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  StageCounters counters_;
};

}  // namespace hil::faultbox
