// hil-faultbox's DDS half as pure logic (docs/scenarios.md, "DDS faults"): the plant's sensor
// readings (hil/sensor_readings) cross from the plant's DDS domain to the cabinet's through it,
// and a scenario's DDS faults (config::FaultSpec, kinds dds_loss .. dds_out_of_range) lose them,
// deliver them late, replay old ones in their place or set a field out of its range.
//
// When a fault acts: in lockstep, by the sample's own time (the plan's time there), so that the
// same plan, seed and samples give the same samples out; in real time, from the simulator's fault
// events (SetActive), which mark the plan's time as the plant sees it. A loss is decided from the
// sample's time alone (Loses), so that the bridge can tell the lockstep tick of that time that its
// sample will not come. Nothing here reads a clock, does I/O or allocates after construction.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "config/fault_plan.hpp"
#include "hil.h"

namespace hil::faultbox {

/// The samples to send after one call, oldest first (fixed capacity; what does not fit is
/// counted as overflow in DdsFaultStage::counters()).
class SampleOut {
 public:
  static constexpr std::size_t kCapacity = 160;
  bool Push(const hil_SensorReadings& s) {
    if (n_ >= kCapacity) return false;
    items_[n_++] = s;
    return true;
  }
  std::size_t size() const { return n_; }
  const hil_SensorReadings& operator[](std::size_t i) const { return items_[i]; }
  const hil_SensorReadings* begin() const { return items_.data(); }
  const hil_SensorReadings* end() const { return items_.data() + n_; }
  void Clear() { n_ = 0; }

 private:
  std::array<hil_SensorReadings, kCapacity> items_{};
  std::size_t n_ = 0;
};

/// What the stage did to the samples.
struct DdsStageCounters {
  std::uint64_t in = 0;         ///< samples taken in
  std::uint64_t forwarded = 0;  ///< samples sent on (replays included)
  std::uint64_t lost = 0;       ///< dropped by dds_loss
  std::uint64_t delayed = 0;    ///< held by dds_delay
  std::uint64_t replayed = 0;   ///< old samples sent in place of new ones by dds_stale
  std::uint64_t altered = 0;    ///< a field set out of range by dds_out_of_range
  std::uint64_t overflow = 0;   ///< samples lost because the delay queue or the output was full
};

class DdsFaultStage {
 public:
  /// `plan`: a scenario's faults (the kinds other than DDS are ignored). `sample_period_ns`: the
  /// topic's period (layer 1's, rates.planner_period_s), for dds_loss's every_nth in lockstep.
  DdsFaultStage(const std::vector<config::FaultSpec>& plan, std::uint64_t seed, bool lockstep,
                std::int64_t sample_period_ns);

  /// True if the plan has a DDS fault.
  bool HasFaults() const { return !faults_.empty(); }
  /// Real time: the plan's fault `plan_index` began (true) or ended (false), as its fault event
  /// says. Indices of other kinds are ignored.
  void SetActive(std::size_t plan_index, bool active);

  /// True if the sample of `sample_time_ns` is lost (dds_loss acts on it). Lockstep: the same
  /// answer OnSample gives that sample, whenever it arrives.
  bool Loses(std::int64_t sample_time_ns) const;
  /// A sample that arrived at `now_ns` (real time: the bridge's clock; lockstep: ignored). What
  /// to send now goes into `out`. A priming sample (seq 0) passes untouched.
  void OnSample(const hil_SensorReadings& s, std::int64_t now_ns, SampleOut& out);
  /// Real time: delayed samples due by `now_ns` go into `out`. Call it at least every millisecond
  /// while Pending().
  void Tick(std::int64_t now_ns, SampleOut& out);
  /// True while delayed samples wait.
  bool Pending() const { return queue_n_ > 0; }

  const DdsStageCounters& counters() const { return counters_; }

  /// The samples dds_delay keeps (10 s of them at 10 Hz, and more).
  static constexpr std::size_t kQueueCapacity = 128;
  /// The samples dds_stale can go back to (12.8 s at 10 Hz).
  static constexpr std::size_t kHistory = 128;

 private:
  struct Fault {
    config::FaultSpec spec;
    std::size_t plan_index = 0;
    std::int64_t start_ns = 0, end_ns = 0;
    bool active = false;     ///< real time: as the fault events say
    std::uint64_t seen = 0;  ///< real time: samples it acted on (every_nth)
  };
  struct Timed {
    std::int64_t t_ns = 0;  ///< arrival (history) or release (delay queue)
    hil_SensorReadings s{};
  };

  bool Acts(const Fault& f, std::int64_t sample_time_ns) const;
  bool LosesIn(const Fault& f, std::int64_t sample_time_ns) const;
  void Emit(const hil_SensorReadings& s, SampleOut& out);
  void Release(std::int64_t now_ns, bool all, SampleOut& out);

  std::vector<Fault> faults_;
  bool lockstep_;
  std::int64_t period_ns_;
  std::uint64_t seed_;
  std::array<Timed, kQueueCapacity> queue_{};  ///< delayed samples, a ring in arrival order
  std::size_t queue_head_ = 0, queue_n_ = 0;
  std::array<Timed, kHistory> history_{};  ///< the last samples in, a ring
  std::size_t history_head_ = 0, history_n_ = 0;
  DdsStageCounters counters_;
};

}  // namespace hil::faultbox
