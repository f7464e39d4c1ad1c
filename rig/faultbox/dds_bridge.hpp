// hil-faultbox's DDS bridge (docs/operating.md, "The fault box"): with the plant (hil-simulator) on
// a DDS domain of its own, it carries the topics between the plant's domain and the cabinet's
// (hil-master, hil-speed-controller, hil-monitor, hil-rig), sample for sample as written (seq and
// stamps kept, priming samples too), and acts out the scenario's DDS faults on the plant's sensor
// readings (dds_fault_stage.hpp).
//
// From the plant: hil/sensor_readings (through the faults), hil/lockstep_tick (in lockstep a tick
// whose sensor sample is lost says so: sensors_published false), hil/ground_truth,
// hil/fault_event (in real time they switch the DDS faults on and off), hil/node_health,
// hil/alarm, hil/can_bus_load. To the plant: hil/lockstep_done. One thread per direction, each
// waiting on its domain's readers. The priming samples (docs/icd.md, "Priming") cross like any
// other, when they come: the bridge primes nothing of its own.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "config/fault_plan.hpp"
#include "interfaces/dds/config.hpp"
#include "interfaces/time/clock.hpp"
#include "rig/faultbox/dds_fault_stage.hpp"

namespace hil::faultbox {

/// What the bridge carried, summed over its topics.
struct BridgeCounters {
  std::uint64_t in = 0;                     ///< samples taken from either domain
  std::uint64_t forwarded = 0;              ///< samples written to the other
  std::uint64_t ticks_without_sensors = 0;  ///< lockstep ticks told that their sensor sample is lost
};

class DdsBridge {
 public:
  /// Called on the bridge's thread with each lockstep tick's time (the plan's) as it passes.
  using TickTime = std::function<void(std::int64_t)>;
  /// Joins both domains and starts both threads. `sample_period_ns`: hil/sensor_readings' period.
  /// Throws dds::DdsError when a domain cannot be joined.
  DdsBridge(const dds::DdsConfig& cabinet, const dds::DdsConfig& plant, const std::vector<config::FaultSpec>& plan,
            std::uint64_t seed, bool lockstep, std::int64_t sample_period_ns, time::Clock& mono, TickTime on_tick = {});
  /// Stops both threads, then leaves the domains.
  ~DdsBridge();
  DdsBridge(const DdsBridge&) = delete;
  DdsBridge& operator=(const DdsBridge&) = delete;

  /// A snapshot of the counters (from any thread).
  BridgeCounters counters() const;
  /// The fault stage's counters (from any thread; a snapshot).
  DdsStageCounters stage_counters() const;

 private:
  struct Sides;  // the participants, readers and writers of both directions
  void FromPlant(std::stop_token stop);
  void ToPlant(std::stop_token stop);

  std::unique_ptr<Sides> sides_;
  DdsFaultStage stage_;
  bool lockstep_;
  time::Clock& mono_;
  std::atomic<std::uint64_t> in_{0}, forwarded_{0}, ticks_without_{0};
  std::atomic<std::uint64_t> lost_{0}, delayed_{0}, replayed_{0}, altered_{0}, overflow_{0};
  std::vector<config::FaultSpec> plan_;
  TickTime on_tick_;
  std::jthread from_plant_, to_plant_;  ///< last: stopped and joined first
};

}  // namespace hil::faultbox
