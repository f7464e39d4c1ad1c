#include "simulator/node/simulator_node.hpp"
#include "config/units.hpp"
#include "interfaces/time/step_clock.hpp"

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace hil::sim {
namespace {

using std::chrono::nanoseconds;

enum Token : dds_attach_t { kDone = 1 };

// What the CAN log adds to the plant's time (docs/icd.md, "CAN log"): the wall-clock time of
// rig time 0, as --can-log-start gives it (hil-rig passes its own reading, so that it can take
// the offset off again); without it, read once here: in lockstep the node's start (simulated
// time starts at 0), in real time the wall clock less the monotonic one.
std::int64_t CanLogOffsetNs(const SimulatorOptions& o, const time::Clock& mono, const time::Clock& wall) {
  if (o.can_log_start_ns >= 0) return o.can_log_start_ns;
  if (o.mode == node::Mode::kLockstep) return time::ToWire(wall.Now());
  const std::int64_t w = time::ToWire(wall.Now());
  return w - time::ToWire(mono.Now());
}

}  // namespace

SimulatorNode::SimulatorNode(const SimulatorOptions& o, const config::Params& p, const config::Scenario& sc,
                             std::unique_ptr<can::CanBus> bus, time::Clock& wall)
    : o_(o),
      p_(p),
      mono_(wall),
      plant_(p, sc),
      bus_(std::move(bus)),
      part_(o.dds),
      ws_(part_),
      t_sensors_(part_),
      t_truth_(part_),
      t_load_(part_),
      t_fault_(part_),
      w_sensors_(part_, t_sensors_, dds::Qos(dds::TopicKind::kStreamReliable)),
      w_truth_(part_, t_truth_, dds::Qos(dds::TopicKind::kStreamReliable)),
      alarms_(part_, o.name, wall),
      w_load_(part_, t_load_),  // status QoS, like hil/node_health
      w_fault_(part_, t_fault_),
      health_(part_, o.name, hil_ROLE_SIMULATOR, time::FromSeconds(p.rates.plant_step_s)),
      drives_(*bus_, o.mode == node::Mode::kLockstep, p.can.bitrate_bps),
      dt_(time::FromSeconds(p.rates.plant_step_s)),
      sync_period_(time::FromSeconds(p.rates.speed_period_s)) {
  port_can_ = counters_.inputs.AddPort("can " + bus_->uri());
  if (o.mode == node::Mode::kLockstep) port_done_ = counters_.inputs.AddPort("hil/lockstep_done");
  std::strncpy(load_.node_name, o.name.c_str(), sizeof(load_.node_name) - 1);
  std::strncpy(load_.bus, bus_->uri().c_str(), sizeof(load_.bus) - 1);  // a longer URI is cut
  load_.bitrate_bps = p.can.bitrate_bps;
  load_errors_ = TransportErrors();
  if (o.mode == node::Mode::kLockstep) {
    coordinator_.emplace(part_, ws_, kDone, o.participants, sync_period_);
    // The readers of the plant's outputs join once these have reached them (docs/icd.md).
    w_sensors_.WritePrime();
    w_truth_.WritePrime();
  }
  // Real time: frames are handled on a receive thread as they arrive (a SYNC is answered at
  // once). Lockstep: the plant loop reads the bus itself while it waits (no thread hand-off).
  if (!o.can_log.empty()) {
    const std::int64_t offset = CanLogOffsetNs(o, mono_, wall_);
    drives_.EnableLog(o.can_log, offset);
    spdlog::info("CAN log {}: stamped with the plant's time plus {} ns", o.can_log, offset);
  }
  if (o.mode == node::Mode::kRealTime) {
    rx_.emplace(*bus_, [this](const can::CanFrame& f) {
      if (!probe_.enabled()) return drives_.OnFrame(f);
      const nanoseconds wall_before = wall_.Now();
      drives_.OnFrame(f);
      probe_.OnFrame(f, wall_before, mono_.Now());
    });
    // The plant loop queues its samples; Cyclone's write (which allocates for the ground
    // truth, the health and the bus load) runs on the writer thread.
    w_sensors_.OffloadTo(writer_thread_);
    w_truth_.OffloadTo(writer_thread_);
    alarms_.OffloadTo(writer_thread_);
    w_load_.OffloadTo(writer_thread_);
    w_fault_.OffloadTo(writer_thread_);
    health_.OffloadTo(writer_thread_);
  }
  spdlog::info("plant at rest at {:.2f} m, heel {:.3f} deg, trim {:.3f} deg; {} uncertain winches; CAN {}",
               sc.initial_depth_m, sc.initial_heel_deg, sc.initial_trim_deg, sc.uncertainties.size(), bus_->uri());
}

// One plant step of dt from `t` with the drives' outputs; false (alarmed) if it diverged.
bool SimulatorNode::StepPlant(nanoseconds t) {
  const std::optional<AlarmEvent> alarm = plant_.Step(drives_.Outputs(), t, dt_);
  if (!alarm) return true;
  Alarm(*alarm);
  return false;
}

// The plan's faults at plant time `t`: each that began or ended is published on
// hil/fault_event stamped `stamp` (lockstep: t; real time: the node's clock) and logged.
void SimulatorNode::AdvanceFaults(nanoseconds t, nanoseconds stamp) {
  const std::size_t n = plant_.AdvanceFaults(t);
  for (std::size_t k = 0; k < n; ++k) {
    const FaultTransition& tr = plant_.Transitions()[k];
    const config::FaultSpec& f = plant_.FaultPlan()[tr.fault];
    hil_FaultEvent e{};
    e.seq = ++fault_seq_;
    e.sample_time_ns = stamp.count();
    std::strncpy(e.source, o_.name.c_str(), sizeof(e.source) - 1);
    e.fault_index = static_cast<std::uint32_t>(tr.fault);
    const std::string_view kind = config::FaultKindName(f.kind);
    std::strncpy(e.kind, std::string(kind).c_str(), sizeof(e.kind) - 1);
    std::strncpy(e.target, f.target.c_str(), sizeof(e.target) - 1);
    e.active = tr.active;
    if (f.index >= 0) drives_.SetDriveFault(static_cast<std::size_t>(f.index), f.kind, tr.active);  // drive kinds only
    w_fault_.Publish(e, mono_.Now());
    ++counters_.messages_sent;
    spdlog::info("fault {} ({} on {}) {} at t = {:.3f} s", tr.fault, kind, f.target, tr.active ? "begins" : "ends",
                 time::ToSeconds(t));
  }
}

bool SimulatorNode::PublishSensors(nanoseconds sample_time) {
  if (plant_.SensorsDropped()) return false;  // a dropout fault: no sample
  hil_SensorReadings s = plant_.SensorMessage(sample_time);
  w_sensors_.Publish(s, mono_.Now());
  ++counters_.messages_sent;
  return true;
}

void SimulatorNode::PublishTruth(nanoseconds sample_time) {
  hil_GroundTruth g = plant_.TruthMessage(sample_time);
  w_truth_.Publish(g, mono_.Now());
  ++counters_.messages_sent;
}

void SimulatorNode::Alarm(const AlarmEvent& e) {
  alarms_.Raise(e.severity, e.code, e.sample_time, "%s", e.text.c_str());
}

// The CAN log could not be written (a full disk): a critical alarm once (the run fails), and
// the node exits with kExitOutputError.
void SimulatorNode::CheckLog(nanoseconds t, const std::string& error) {
  if (error.empty()) return;
  output_failed_ = true;
  if (log_alarmed_) return;
  log_alarmed_ = true;
  Alarm({hil_SEVERITY_CRITICAL, hil_ALARM_CAN_LOG_FILE, t, error});
}

// What the ports took in and did not use (docs/icd.md, "Input accounting").
void SimulatorNode::CountInputs() {
  const can::BusCounters b = bus_->counters();
  node::PortInputCounts& can = counters_.inputs[port_can_];
  can.foreign = b.foreign + drives_.foreign_ids();
  can.malformed = b.malformed;
  can.extra = drives_.extra_frames();
  can.lost = b.kernel_dropped + b.dropped + drives_.dropped();
  if (coordinator_) {
    node::PortInputCounts& done = counters_.inputs[port_done_];
    done.foreign = coordinator_->foreign_reports();
    done.extra = coordinator_->stale_reports();
  }
}

// Datagrams the UDP link dropped for not coming from its peer (an RPDO from anywhere else would
// command the drives): an error alarm for each health period in which more came.
void SimulatorNode::WatchCanSources(nanoseconds t) {
  const std::uint64_t foreign = bus_->counters().foreign;
  if (foreign > alarmed_foreign_source_)
    Alarm({hil_SEVERITY_ERROR, hil_ALARM_CAN_FOREIGN_SOURCE, t,
           std::to_string(foreign - alarmed_foreign_source_) +
               " CAN datagrams from another sender than the link's peer, dropped (" + std::to_string(foreign) +
               " in all)"});
  alarmed_foreign_source_ = foreign;
}

void SimulatorNode::PublishHealth(nanoseconds t) {
  WatchCanSources(t);
  CheckLog(t, drives_.LogError());
  CountInputs();
  counters_.errors = TransportErrors() + writer_thread_.errors() + writer_thread_.dropped();
  counters_.messages_received = drives_.processed();
  health_.Publish(hil_NODE_RUNNING, stats_, overruns_, counters_, t, mono_.Now());
  PublishBusLoad(t);
}

// Errors of the bus (error frames, failed sends, malformed datagrams) and frames the lockstep
// queue dropped, since the start.
std::uint64_t SimulatorNode::TransportErrors() const { return bus_->counters().errors + drives_.dropped(); }

// hil/can_bus_load: the window from the last sample (or the start of the rig's time base) to
// `t`. A window shorter than one SYNC period holds no whole cycle of the traffic (the first
// health sample, at power-on; a repeated t = 0 in lockstep): it is not published, and its
// frames count in the next one.
void SimulatorNode::PublishBusLoad(nanoseconds t) {
  const std::int64_t window = t.count() - load_start_ns_;
  if (window < sync_period_.count()) return;
  const can::BusLoad l = drives_.TakeLoad(nanoseconds(window));
  const std::uint64_t errors = TransportErrors();
  load_.sample_time_ns = t.count();
  load_.window_ns = l.window_ns;
  load_.frames = l.frames;
  load_.bits = l.bits;
  load_.load_pct = l.load_pct;
  load_.errors = errors - load_errors_;
  w_load_.Publish(load_, mono_.Now());
  ++counters_.messages_sent;
  load_start_ns_ = t.count();
  load_errors_ = errors;
}

// A clean stop or the watchdog: the monitor sees the node's instances leave, not die.
void SimulatorNode::Leave() {
  CheckLog(nanoseconds(0), drives_.CloseLog());
  writer_thread_.Stop();  // real time: what is queued goes out before the instances leave
  health_.Leave();
  w_load_.writer().Dispose(load_);
}

int SimulatorNode::RunLockstep() {
  const std::int64_t sub = sync_period_ / dt_;
  const PublicationSchedule due(o_.sensor_period_s, o_.truth_period_s, sync_period_);
  node::HealthCadence health_due(time::FromSeconds(o_.health_period_s));
  health_due.Start(mono_.Now());
  PublishHealth(nanoseconds(0));
  spdlog::info("lockstep time master: step {} ms, waiting for {}", sync_period_.count() / 1e6,
               fmt::join(o_.participants, ", "));
  // Everyone joins first (a node that never comes is named by the watchdog).
  nanoseconds wait_start = mono_.Now();
  // ... and what they sent on joining (the speed controller's NMT start and first SYNC) is in.
  for (;;) {
    DrainCan();
    if (coordinator_->AllJoined() && coordinator_->StepComplete(-1, drives_.processed(), drives_.synced_step())) break;
    if (node::StopRequested()) return Stop();
    if (mono_.Now() - wait_start > time::FromSeconds(o_.watchdog_s * 6)) return Stuck(-1);
    WaitForDoneOrFrames(-1);
  }
  // The drives power on (boot-up messages) only now that every participant has joined, so the
  // speed controller's socket is open and it always sees them (the CANopen master answers a
  // boot-up with an NMT start of that node, so can.log depends on it).
  drives_.PowerOn(nanoseconds(0));
  spdlog::info("every participant joined: stepping");
  for (std::int64_t k = 0;; ++k) {
    const nanoseconds t = time::StepTime(k, sync_period_);
    AdvanceFaults(t, t);
    const model::SensorReadings& sample = plant_.SampleSensors(t);
    drives_.Advance(t, sample.speed_rad_s, sample.load_pressure_pa);
    const bool sensors = due.SensorsDue(k) && PublishSensors(t);
    if (due.TruthDue(k)) PublishTruth(t);
    if (health_due.DueAtStep(k, sync_period_, mono_.Now())) PublishHealth(t);
    coordinator_->PublishTick(k, mono_.Now(), sensors);
    wait_start = mono_.Now();
    for (;;) {
      DrainCan();
      if (coordinator_->StepComplete(k, drives_.processed(), drives_.synced_step())) break;
      if (node::StopRequested()) {
        spdlog::info("stopped at step {} (t = {:.3f} s)", k, time::ToSeconds(t));
        return Stop();
      }
      if (mono_.Now() - wait_start > time::FromSeconds(o_.watchdog_s)) return Stuck(k);
      WaitForDoneOrFrames(k);
    }
    for (std::int64_t j = 0; j < sub; ++j)
      if (!StepPlant(t + j * dt_)) return 1;
    if (k % 12000 == 0)
      spdlog::debug("t = {:.0f} s: depth {:.3f} m, heel {:.3f} deg, trim {:.3f} deg", time::ToSeconds(t),
                    plant_.state().pose.depth_m, plant_.state().pose.heel_rad * kDegPerRad,
                    plant_.state().pose.trim_rad * kDegPerRad);
  }
}

// Lockstep: every frame now readable goes to the drives' queue (delivered at the next step); a
// controller that asked again for this step's frames gets them.
void SimulatorNode::DrainCan() {
  can::CanFrame f;
  while (bus_->Receive(f, nanoseconds(0))) drives_.OnFrame(f);
  drives_.ResendIfAsked();
}

// Blocks on what step k still lacks: a done report (DDS), or, when every participant that
// reports is done, frames (the CAN socket): those they sent before their report, normally in by
// the time it arrives, and the SYNC of a participant paced by it (the speed controller).
void SimulatorNode::WaitForDoneOrFrames(std::int64_t k) {
  if (coordinator_->WaitsOnBus(k, drives_.processed(), drives_.synced_step())) {
    can::CanFrame f;
    if (bus_->Receive(f, std::chrono::milliseconds(50))) drives_.OnFrame(f);
    drives_.ResendIfAsked();
  } else {
    ws_.Wait(std::chrono::milliseconds(50));
  }
}

int SimulatorNode::Stuck(std::int64_t k) {
  const std::string who = coordinator_->Waiting(k, drives_.processed(), drives_.synced_step());
  spdlog::error("lockstep watchdog: step {} waited more than {} s for: {}", k, o_.watchdog_s, who);
  char text[sizeof(hil_Alarm{}.text)];
  std::snprintf(text, sizeof(text), "lockstep: step %lld stuck, waiting for %s", static_cast<long long>(k),
                who.c_str());
  Alarm({hil_SEVERITY_CRITICAL, hil_ALARM_LOCKSTEP_STUCK, time::StepTime(std::max<std::int64_t>(0, k), sync_period_),
         text});
  Leave();
  return 3;
}

int SimulatorNode::Stop() {
  Leave();
  spdlog::info("stopped");
  return output_failed_ ? node::kExitOutputError : node::kExitOk;
}

int SimulatorNode::RunRealTime() {
  const time::RealTimeResult rt = node::RealTimeStatus();
  // Health: every health period of the monotonic clock (node::HealthCadence below).
  const PublicationSchedule due(o_.sensor_period_s, o_.truth_period_s, dt_);
  // Raw latencies for the benchmark: room for --run-for, or 10 minutes, allocated up front.
  const double record_s = o_.run_for_s > 0 ? o_.run_for_s : 600.0;
  const std::size_t cap = static_cast<std::size_t>(record_s / p_.rates.plant_step_s) + 16;
  std::vector<std::int64_t> wakeups, work;
  if (!o_.latency_out.empty()) {
    wakeups.reserve(cap);
    work.reserve(cap);
    probe_.Enable(cap / 5 + 16);
  }
  node::StartRealTimeLoop(o_, writer_thread_, nullptr);
  load_start_ns_ = mono_.Now().count();  // the bus-load window starts with the drives' boot-up
  drives_.PowerOn(nanoseconds(load_start_ns_));
  time::PeriodicSchedule sched(mono_, dt_);
  const nanoseconds start = sched.NextDeadline();
  node::HealthCadence health_due(time::FromSeconds(o_.health_period_s));
  spdlog::info("running in real time: plant step {} ms", dt_.count() / 1e6);
  std::int64_t k = 0;
  for (; !node::StopRequested(); ++k) {
    const nanoseconds late = sched.WaitNext();
    stats_.Record(late);
    total_.Record(late);
    if (wakeups.size() < wakeups.capacity()) wakeups.push_back(late.count());
    if (k > 0 && work.size() < work.capacity()) work.push_back(sched.LastWork().count());
    overruns_ = sched.Overruns();
    const nanoseconds now = mono_.Now();
    AdvanceFaults(time::StepTime(k, dt_), now);
    if (!StepPlant(time::StepTime(k, dt_))) return 1;
    const model::SensorReadings& sample = plant_.SampleSensors(time::StepTime(k + 1, dt_));
    drives_.Advance(now, sample.speed_rad_s, sample.load_pressure_pa);
    if (due.SensorsDue(k)) PublishSensors(now);
    if (due.TruthDue(k)) PublishTruth(now);
    if (health_due.Due(now)) PublishHealth(now);
    if (o_.run_for_s > 0 && now - start >= time::FromSeconds(o_.run_for_s)) break;
  }
  spdlog::info("stopped after {} steps: wake-up latency mean {} us, p99 <= {} us, max {} us, {} overruns", k,
               total_.Mean().count() / 1e3, total_.Quantile(0.99).count() / 1e3, total_.Max().count() / 1e3,
               sched.Overruns());
  if (!o_.latency_out.empty()) WriteLatencies(wakeups, work, sched, rt);
  return Stop();
}

void SimulatorNode::WriteLatencies(std::vector<std::int64_t> wake, std::vector<std::int64_t> work,
                                   const time::PeriodicSchedule& sched, const time::RealTimeResult& rt) {
  {  // in time order (before the quantiles sort them), one wake-up per line, ns
    std::ofstream raw(o_.latency_out + ".wakeups.txt");
    for (std::int64_t v : wake) raw << v << "\n";
  }
  std::vector<std::int64_t> fb = probe_.Latencies();
  std::vector<std::int64_t> arr = probe_.Arrivals();
  {  // the same for the feedback-to-command latencies, one cycle per line, ns
    std::ofstream raw(o_.latency_out + ".feedback.txt");
    for (std::int64_t v : fb) raw << v << "\n";
    std::ofstream raw_arrival(o_.latency_out + ".feedback_arrival.txt");
    for (std::int64_t v : arr) raw_arrival << v << "\n";
  }
  nlohmann::json j;
  j["wakeup_ns"] = Distribution(wake);
  j["feedback_to_command_ns"] = Distribution(fb);
  // Negative: a command that reached this host before the feedback left (sent on older feedback).
  j["feedback_to_command_arrival_ns"] = Distribution(arr);
  // Each cycle's own work (wake-up to the next wait): the share of the overruns the loop made.
  j["work_ns"] = Distribution(work);
  j["overruns"] = sched.Overruns();
  j["work_overruns"] = sched.WorkOverruns();
  j["sched_fifo"] = rt.fifo;
  j["mlockall"] = rt.locked;
  j["resident_bytes"] = node::ResidentBytes();
  std::ofstream f(o_.latency_out);
  f << j.dump(2) << "\n";
  spdlog::info("latencies written to {}", o_.latency_out);
}

}  // namespace hil::sim
