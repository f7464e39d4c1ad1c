// hil-simulator's node: wires the plant (SimulatedPlant) and the eight CANopen drives
// (DriveBank) to DDS, the CAN bus and a clock, and runs them in real time or, as the time
// master, in lockstep (interfaces/node/lockstep.hpp). It publishes what the controllers may see
// (hil/sensor_readings), what only monitoring may see (hil/ground_truth), its health and
// alarms, and, since it sees every frame on the bus (the drives' and the controller's), the bus
// load (hil/can_bus_load, once per health period).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/params.hpp"
#include "config/scenario.hpp"
#include "interfaces/can/bus.hpp"
#include "interfaces/dds/dds.hpp"
#include "interfaces/node/alarm.hpp"
#include "interfaces/node/can_thread.hpp"
#include "interfaces/node/health.hpp"
#include "interfaces/node/lockstep.hpp"
#include "interfaces/node/node.hpp"
#include "interfaces/time/loop_stats.hpp"
#include "simulator/node/alarm_event.hpp"
#include "simulator/node/drive_bank.hpp"
#include "simulator/node/latency_probe.hpp"
#include "simulator/node/publication_schedule.hpp"
#include "simulator/node/simulated_plant.hpp"

namespace hil::sim {

/// hil-simulator's options beyond the common ones.
struct SimulatorOptions : node::NodeOptions {
  std::string scenario_path;  ///< "": the built-in scenario
  std::vector<std::string> participants{"hil-master", "hil-speed-controller", "hil-monitor", "hil-rig"};
  double sensor_period_s = 0.1;  ///< layer 1's period: the depth meters and inclinometer feed only layer 1
  double truth_period_s = 0.1;   ///< hil/ground_truth's period
  double run_for_s = 0.0;        ///< real time: stop after this long (0: until a stop is requested)
  std::string latency_out;       ///< real time: the latency report's path ("": none)
  std::string can_log;           ///< candump -l log of every frame the drives receive and send ("": none)
  /// Lockstep: the wall-clock time (ns since 1970) of simulated time 0 in the CAN log, the run's
  /// start (hil-rig passes its own); negative: the wall clock read once at the node's start.
  std::int64_t can_log_start_ns = -1;
};

/// The simulator node; Run() returns the process's exit code.
class SimulatorNode {
 public:
  /// The plant of `p` as the scenario `sc` has it (its deviation from `p`, its uncertainties),
  /// its drives on `bus`; `wall` is the node's wall time (publish stamps, real-time deadlines,
  /// watchdogs).
  SimulatorNode(const SimulatorOptions& o, const config::Params& p, const config::Scenario& sc,
                std::unique_ptr<can::CanBus> bus, time::Clock& wall);
  /// Runs until a stop is requested, --run-for is over, the plant diverged or (lockstep) the
  /// watchdog fired: node::kExitOk, node::kExitOutputError (the CAN log failed), 1 (diverged)
  /// or 3 (stuck).
  int Run() { return o_.mode == node::Mode::kLockstep ? RunLockstep() : RunRealTime(); }

 private:
  bool StepPlant(std::chrono::nanoseconds t);
  bool PublishSensors(std::chrono::nanoseconds sample_time);  ///< false: none published (a dropout fault)
  void PublishTruth(std::chrono::nanoseconds sample_time);
  void AdvanceFaults(std::chrono::nanoseconds t, std::chrono::nanoseconds stamp);
  void Alarm(const AlarmEvent& e);
  void CheckLog(std::chrono::nanoseconds t, const std::string& error);
  void CountInputs();
  void WatchCanSources(std::chrono::nanoseconds t);
  void PublishHealth(std::chrono::nanoseconds t);
  std::uint64_t TransportErrors() const;
  void PublishBusLoad(std::chrono::nanoseconds t);
  void Leave();
  int RunLockstep();
  void DrainCan();
  void WaitForDoneOrFrames(std::int64_t k);
  int Stuck(std::int64_t k);
  int Stop();
  int RunRealTime();
  void WriteLatencies(std::vector<std::int64_t> wake, std::vector<std::int64_t> work,
                      const time::PeriodicSchedule& sched, const time::RealTimeResult& rt);

  SimulatorOptions o_;
  config::Params p_;
  time::Clock& mono_;     ///< wall time, handed in
  time::WallClock wall_;  ///< the latency probe's: frames are stamped in CLOCK_REALTIME
  SimulatedPlant plant_;
  std::unique_ptr<can::CanBus> bus_;
  dds::Participant part_;
  dds::WaitSet ws_;
  dds::Topic<hil_SensorReadings> t_sensors_;
  dds::Topic<hil_GroundTruth> t_truth_;
  dds::Topic<hil_CanBusLoad> t_load_;
  dds::Topic<hil_FaultEvent> t_fault_;
  dds::QueuedWriter<hil_SensorReadings> w_sensors_;
  dds::QueuedWriter<hil_GroundTruth> w_truth_;
  node::AlarmPublisher alarms_;
  dds::QueuedWriter<hil_CanBusLoad> w_load_;
  dds::QueuedWriter<hil_FaultEvent> w_fault_;
  std::uint64_t fault_seq_ = 0;
  hil_CanBusLoad load_{};           ///< the node's instance; the counts of each window
  std::int64_t load_start_ns_ = 0;  ///< start of the bus-load window (lockstep: simulated 0)
  std::uint64_t load_errors_ = 0;   ///< TransportErrors() at that start
  node::HealthPublisher health_;
  DriveBank drives_;
  LatencyProbe probe_;
  std::optional<node::LockstepCoordinator> coordinator_;
  /// Real time: writes the queued samples off the loop. Declared after the writers it drains.
  dds::WriterThread writer_thread_{mono_};
  std::chrono::nanoseconds dt_, sync_period_;
  time::LoopStats stats_, total_;
  std::uint64_t overruns_ = 0;
  node::HealthCounters counters_;
  bool output_failed_ = false, log_alarmed_ = false;  ///< the CAN log could not be written
  std::uint64_t alarmed_foreign_source_ = 0;          ///< the foreign-datagram count of the last alarm
  std::size_t port_can_ = 0, port_done_ = 0;          ///< counters_.inputs' ports
  std::optional<node::CanReceiveThread> rx_;          // last: stopped first
};

}  // namespace hil::sim
