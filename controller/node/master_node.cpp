#include "controller/node/master_node.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstring>
#include <deque>
#include <optional>

#include "config/units.hpp"
#include "controller/dive/diving_controller.hpp"
#include "controller/dive/sensor_voter.hpp"
#include "controller/mission/mission_manager.hpp"
#include "controller/node/contract_enums.hpp"
#include "interfaces/dds/dds.hpp"
#include "interfaces/node/alarm.hpp"
#include "interfaces/node/health.hpp"
#include "interfaces/node/lockstep.hpp"
#include "interfaces/node/node.hpp"
#include "interfaces/node/step_window.hpp"
#include "interfaces/time/loop_stats.hpp"

namespace hil::master {
namespace {

using namespace hil;
using std::chrono::nanoseconds;

enum Token : dds_attach_t { kTick = 1, kSensors, kStates, kCommands };

class MasterNode {
 public:
  MasterNode(const MasterOptions& o, const config::Params& p, time::Clock& wall)
      : o_(o),
        p_(p),
        mono_(wall),
        part_(o.dds),
        ws_(part_),
        diving_(p.planner, p.geometry, p.sync, p.winch),
        voter_(p.sensor_voting, p.geometry),
        voter_state_(voter_.InitialState()),
        mission_(diving_.planner(),
                 {1.0, p.sensors.depth_range_max_m, p.planner.min_speed_m_per_min, p.planner.max_speed_m_per_min}),
        t_sensors_(part_),
        t_states_(part_),
        t_cmd_(part_),
        t_instr_(part_),
        t_status_(part_),
        t_ack_(part_),
        r_sensors_(part_, t_sensors_, dds::Qos(Lockstep() ? dds::TopicKind::kStreamReliable : dds::TopicKind::kStream)),
        r_states_(
            part_, t_states_,
            Lockstep() ? dds::WithHistory(dds::TopicKind::kStreamReliable, 4) : dds::Qos(dds::TopicKind::kStream)),
        r_cmd_(part_, t_cmd_, 64),
        w_instr_(part_, t_instr_),
        w_status_(part_, t_status_),
        w_ack_(part_, t_ack_),
        alarms_(part_, o.name, mono_),
        health_(part_, o.name, hil_ROLE_MASTER, time::FromSeconds(p.rates.sync_period_s)),
        period_(time::FromSeconds(p.rates.sync_period_s)),
        planner_every_(std::llround(p.rates.planner_period_s / p.rates.sync_period_s)),
        status_every_(std::llround(0.1 / p.rates.sync_period_s)) {
    port_sensors_ = counters_.inputs.AddPort("hil/sensor_readings");
    port_states_ = counters_.inputs.AddPort("hil/winch_states");
    port_cmd_ = counters_.inputs.AddPort("hil/mission_command");
    if (Lockstep()) {
      ws_.Attach(r_sensors_.reader(), kSensors);
      ws_.Attach(r_states_.reader(), kStates);
      ws_.Attach(r_cmd_.reader(), kCommands);
      lockstep_.emplace(part_, ws_, kTick, o.name);
      // The readers of the step's outputs join once these have reached them (docs/icd.md).
      w_instr_.WritePrime();
      w_status_.WritePrime();
    } else {
      // Real time: the loop neither takes nor writes in Cyclone (which can allocate): the reader
      // thread fills its rings, the writer thread drains them (docs/operating.md, Performance).
      r_sensors_.OffloadTo(reader_thread_);
      r_states_.OffloadTo(reader_thread_);
      r_cmd_.OffloadTo(reader_thread_);
      w_instr_.OffloadTo(writer_thread_);
      w_status_.OffloadTo(writer_thread_);
      w_ack_.OffloadTo(writer_thread_);
      alarms_.OffloadTo(writer_thread_);
      health_.OffloadTo(writer_thread_);
    }
  }

  int Run() {
    if (Lockstep()) return RunLockstep();
    return RunRealTime();
  }

 private:
  bool Lockstep() const { return o_.mode == node::Mode::kLockstep; }

  // --- inputs -----------------------------------------------------------------------------
  // Real time: the latest sample of each is used. Lockstep: they are kept by their step
  // (StepWindow) and a step uses exactly its own, so that a sample from outside the rig, or a
  // copy, can neither stand in for it nor push it out; what is refused is counted.
  void TakeSensors() {
    hil_SensorReadings s;
    while (r_sensors_.TakeOne(s)) {
      ++counters_.messages_received;
      if (Lockstep()) {
        sensors_window_.Put(s);  // its step takes it, and notes the time (simulated)
      } else {
        const nanoseconds arrived = mono_.Now();
        if (Stale(s, arrived)) continue;
        UseSensors(s);
        last_sensors_ = arrived;
      }
    }
  }
  // Real time: a reading not newer than the last one used (an old sample replayed, or one out of
  // order) or older than planner.sensor_max_age_s when it arrives (late on its way) is stale: not
  // used, counted (extra), alarmed once until a fresh one comes. Its sample time is the plant's
  // CLOCK_MONOTONIC: on one host the same clock as this node's; across hosts it needs the clocks
  // synchronised (docs/controller.md, "Stale sensor readings").
  bool Stale(const hil_SensorReadings& s, nanoseconds arrived) {
    const bool replayed = have_sensors_ && s.sample_time_ns <= sensors_.sample_time_ns;
    const double age_s = static_cast<double>(arrived.count() - s.sample_time_ns) * 1e-9;
    const bool late = age_s > p_.planner.sensor_max_age_s;
    if (!replayed && !late) {
      sensors_stale_ = false;
      return false;
    }
    ++stale_readings_;
    if (!sensors_stale_)
      alarms_.Raise(hil_SEVERITY_ERROR, hil_ALARM_SENSORS_STALE, arrived,  // when it was found, not the last cycle
                    replayed ? "stale sensor reading (of %.3f s, the last used is of %.3f s): not used"
                             : "stale sensor reading (%.3f s old, more than %.3f s): not used",
                    replayed ? static_cast<double>(s.sample_time_ns) * 1e-9 : age_s,
                    replayed ? static_cast<double>(sensors_.sample_time_ns) * 1e-9 : p_.planner.sensor_max_age_s);
    sensors_stale_ = true;
    return true;
  }
  void UseSensors(const hil_SensorReadings& s) {
    sensors_ = s;
    have_sensors_ = true;
    if (s.out_of_range_flags != reported_flags_) {
      if (s.out_of_range_flags != 0)
        alarms_.Raise(hil_SEVERITY_WARNING, hil_ALARM_SENSOR_CLIPPED, now_,
                      "a sensor reads out of its range (flags %u)", s.out_of_range_flags);
      reported_flags_ = s.out_of_range_flags;
    }
  }
  void TakeStates() {
    hil_WinchStates s;
    while (r_states_.TakeOne(s)) {
      ++counters_.messages_received;
      if (Lockstep()) {
        states_window_.Put(s);
      } else {
        states_ = s;
        have_states_ = true;
        states_arrived_ = true;
      }
    }
  }
  // Commands are queued and applied at a step boundary: in lockstep exactly after the step
  // whose time they carry (docs/icd.md, "Lockstep"), in real time at the next cycle.
  void TakeCommands() {
    hil_MissionCommand c;
    while (r_cmd_.TakeOne(c)) {
      ++counters_.messages_received;
      if (!Accepted(c.issuer)) {
        RefuseIssuer(c);
        continue;
      }
      if (pending_.size() < 64) pending_.push_back(c);
      else Refuse(c, "too many commands pending");
    }
  }
  bool Accepted(const char* issuer) const {
    const std::string_view who(issuer);
    for (const std::string& a : o_.accept_issuers)
      if (a.empty() ? false : a.back() == '/' ? who.starts_with(a) : who == a) return true;
    return false;
  }
  // A command from an issuer this master does not take: refused (answered), logged, alarmed
  // (once per issuer, at most kMaxAlarmedIssuers of them) and counted on its port.
  void RefuseIssuer(const hil_MissionCommand& c) {
    ++counters_.inputs[port_cmd_].foreign;
    spdlog::warn(
        "command {} from '{}' (kind {}, target {:.2f} m, speed {:.2f} m/min) refused: not an issuer this "
        "master takes (--accept-issuer)",
        c.command_id, c.issuer, static_cast<int>(c.kind), c.target_depth_m, c.speed_m_per_min);
    Refuse(c, "issuer not accepted by this master (--accept-issuer)");
    for (const std::string& i : alarmed_issuers_)
      if (i == c.issuer) return;
    if (alarmed_issuers_.size() >= kMaxAlarmedIssuers) return;
    alarmed_issuers_.emplace_back(c.issuer);
    alarms_.Raise(hil_SEVERITY_ERROR, hil_ALARM_FOREIGN_ISSUER, now_,
                  "mission command from '%s' refused: not an issuer this master takes", c.issuer);
  }
  void ApplyCommands(nanoseconds now) {
    while (!pending_.empty() && (!Lockstep() || pending_.front().sample_time_ns <= now.count())) {
      const hil_MissionCommand c = pending_.front();
      pending_.pop_front();
      control::MissionRequest r;
      r.kind = control::FromIdl(c.kind);
      r.target_depth_m = c.target_depth_m;
      r.speed_m_per_min = c.speed_m_per_min;
      const double d0 = have_sensors_ ? Depth() : NAN;
      const control::MissionDecision d = mission_.Apply(r, d0, time::ToSeconds(now));
      if (d.accepted) active_command_ = c.command_id;
      if (d.accepted && r.kind == control::MissionCommandKind::kStart) plan_pending_ = true;
      Ack(c, d.accepted, d.reason, now);
      spdlog::info("command {} from '{}' (kind {}, target {:.2f} m, speed {:.2f} m/min): {} ({}); state {}",
                   c.command_id, c.issuer, static_cast<int>(c.kind), c.target_depth_m, c.speed_m_per_min,
                   d.accepted ? "accepted" : "refused", d.reason, control::MissionStateName(mission_.state()));
      if (r.kind == control::MissionCommandKind::kEmergencyStop && d.accepted)
        alarms_.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_EMERGENCY_STOP, now_, "emergency stop by '%s'", c.issuer);
      // On change in real time; in lockstep only at the status period, so that there is exactly
      // one status per sample time.
      if (!Lockstep()) PublishStatus(now);
    }
  }
  void Refuse(const hil_MissionCommand& c, const char* why) { Ack(c, false, why, nanoseconds(c.sample_time_ns)); }
  void Ack(const hil_MissionCommand& c, bool ok, const char* reason, nanoseconds now) {
    hil_MissionAck a{};
    a.sample_time_ns = now.count();
    a.command_id = c.command_id;
    std::strncpy(a.issuer, c.issuer, sizeof(a.issuer) - 1);
    a.accepted = ok;
    std::strncpy(a.reason, reason, sizeof(a.reason) - 1);
    w_ack_.Publish(a, mono_.Now());
    ++counters_.messages_sent;
  }

  // d_0: the mean of the four depth meters as the voter last gave them (an excluded meter's
  // reading replaced by the others' estimate), or as read before the first vote.
  double Depth() const {
    const auto& d = voted_once_ ? voted_.depth_m
                                : std::array<double, 4>{sensors_.depth_m[0], sensors_.depth_m[1], sensors_.depth_m[2],
                                                        sensors_.depth_m[3]};
    return 0.25 * (d[0] + d[1] + d[2] + d[3]);
  }

  // A winch that layer 3 reports stalled or running away, or whose drive is lost, faulted or
  // restarted (hil/winch_states; its drive is already disabled and braked): the platform cannot
  // be moved as planned, so the mission stops (emergency stop: every instruction 0, every drive
  // brakes), once.
  void WatchWinchFaults(nanoseconds now) {
    if (!have_states_ || winch_fault_stopped_) return;
    // A cable slack or broken (its tension from the load pressure of a drive that reports).
    std::uint8_t reporting = 0;
    std::array<double, 8> pressure{};
    for (std::size_t i = 0; i < 8; ++i) {
      pressure[i] = states_.load_pressure_pa[i];
      const bool up =
          states_.drive_state[i] == hil_DRIVE_STATE_RUNNING || states_.drive_state[i] == hil_DRIVE_STATE_READY;
      if (up && !(states_.fault_flags[i] & hil_WINCH_FAULT_COMM_TIMEOUT))
        reporting |= static_cast<std::uint8_t>(1u << i);
    }
    if (const std::uint8_t slack = diving_.WatchSlack(pressure, reporting, time::ToSeconds(now))) {
      for (std::size_t i = 0; i < 8; ++i)
        if ((slack >> i) & 1u)
          alarms_.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_CABLE_SLACK, now_,
                        "cable %s slack or broken: its tension low-passed over %.1f s below %.0f kN; emergency stop",
                        config::kCableNames[i], p_.planner.slack_time_s, p_.planner.slack_tension_n / 1e3);
      winch_fault_stopped_ = true;
      EmergencyStop(now, "a cable slack or broken");
      return;
    }
    // A winch layer 3 faulted (stalled, running away), or whose drive is lost, faulted or
    // restarted (drive_state FAULT): it does not follow its instruction.
    for (std::size_t i = 0; i < 8; ++i) {
      const std::uint32_t f = states_.fault_flags[i];
      const char* what = (f & hil_WINCH_FAULT_STALLED)                     ? "stalled"
                         : (f & hil_WINCH_FAULT_RUNAWAY)                   ? "running away"
                         : (f & hil_WINCH_FAULT_DRIVE_FAULT)               ? "with its drive faulted"
                         : (f & hil_WINCH_FAULT_DRIVE_RESTARTED)           ? "with its drive restarted"
                         : states_.drive_state[i] == hil_DRIVE_STATE_FAULT ? "with its drive lost"
                                                                           : nullptr;
      if (what == nullptr) continue;
      winch_fault_stopped_ = true;
      alarms_.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_WINCH_FAULT_STOP, now_, "winch %s %s: emergency stop",
                    config::kCableNames[i], what);
      EmergencyStop(now, "a winch faulted");
      return;
    }
  }

  // The mission to EMERGENCY_STOP for a fault the controllers found (every instruction 0: the
  // drives brake once at rest).
  void EmergencyStop(nanoseconds now, const char* why) {
    control::MissionRequest r;
    r.kind = control::MissionCommandKind::kEmergencyStop;
    const control::MissionDecision d = mission_.Apply(r, Depth(), time::ToSeconds(now));
    spdlog::error("{} at t = {:.3f} s: emergency stop {} ({}); state {}", why, time::ToSeconds(now),
                  d.accepted ? "accepted" : "refused", d.reason, control::MissionStateName(mission_.state()));
    if (!Lockstep()) PublishStatus(now);
  }

  // Plausibility and voting over layer 1's sensors (controller/dive/sensor_voter.hpp,
  // docs/controller.md "Sensor voting"): an alarm for each meter or inclinometer excluded or
  // back; fewer than two agreeing meters leave no depth to control on: a critical alarm and an
  // emergency stop (every instruction 0, the drives brake).
  void VoteSensors(nanoseconds now) {
    control::VoterInput vi;
    for (std::size_t i = 0; i < 4; ++i) vi.depth_m[i] = sensors_.depth_m[i];
    vi.heel_rad = sensors_.heel_rad;
    vi.trim_rad = sensors_.trim_rad;
    voted_ = voter_.Step(vi, voter_state_, time::ToSeconds(now));
    voted_once_ = true;
    for (int i = 0; i < 4; ++i) {
      const auto bit = static_cast<std::uint8_t>(1u << i);
      const std::size_t u = static_cast<std::size_t>(i);
      if (voted_.meters_excluded & bit) {
        const bool frozen = voted_.meter[u] == control::MeterStatus::kFrozen;
        alarms_.Raise(hil_SEVERITY_ERROR, frozen ? hil_ALARM_DEPTH_METER_FROZEN : hil_ALARM_DEPTH_METER_DISAGREE, now_,
                      frozen ? "depth meter %d froze at %.3f m while the others moved: excluded"
                             : "depth meter %d reads %.3f m, off the others by %.3f m: excluded",
                      i + 1, sensors_.depth_m[i], voted_.disagreement_m[u]);
      }
      if (voted_.meters_back & bit)
        alarms_.Raise(hil_SEVERITY_INFO, hil_ALARM_DEPTH_METER_BACK, now_, "depth meter %d agrees again: used", i + 1);
    }
    if (voted_.inclinometer_excluded)
      alarms_.Raise(hil_SEVERITY_ERROR, hil_ALARM_INCLINOMETER_DISAGREE, now_,
                    "inclinometer off the depth meters' attitude by %.2f deg heel, %.2f deg trim: excluded",
                    voted_.heel_error_rad * kDegPerRad, voted_.trim_error_rad * kDegPerRad);
    if (voted_.inclinometer_back)
      alarms_.Raise(hil_SEVERITY_INFO, hil_ALARM_INCLINOMETER_BACK, now_, "inclinometer agrees again: used");
    if (voted_.depth_lost_entered) {
      alarms_.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_DEPTH_LOST, now_,
                    "only %d depth meter(s) agree: no depth to control on, emergency stop", voted_.meters_used);
      EmergencyStop(now, "depth lost");
    }
  }

  // Sensors missing (none for kSensorTimeout of the node's time) or implausible (samples the reader
  // rejected: NaN, out of the documented range): one alarm per change.
  void WatchSensors(nanoseconds wall) {
    {  // `wall` and last_sensors_: the node's clock (simulated in lockstep)
      const nanoseconds timeout = have_sensors_ ? kSensorTimeout : kFirstSensorsTimeout;
      const bool missing = wall - last_sensors_ > timeout;
      if (missing && !sensors_missing_)
        alarms_.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_SENSORS_MISSING, now_,
                      "no sensor readings for %.1f s: layer 1 holds its last plan",
                      std::chrono::duration<double>(timeout).count());
      if (!missing && sensors_missing_)
        alarms_.Raise(hil_SEVERITY_INFO, hil_ALARM_SENSORS_BACK, now_, "sensor readings back");
      sensors_missing_ = missing;
    }
    if (r_sensors_.reader().rejected() > reported_rejected_) {
      alarms_.Raise(hil_SEVERITY_ERROR, hil_ALARM_SENSOR_IMPLAUSIBLE, now_, "implausible sensor reading rejected: %s",
                    r_sensors_.reader().last_rejection().ToString().c_str());
      reported_rejected_ = r_sensors_.reader().rejected();
    }
  }

  // Real time: layer 3 silent (no hil/winch_states for kLayer3Timeout of this loop's own
  // cycles, once they were heard) while the platform moves: the speed controller is gone or
  // hung, the drives brake on their own once its heartbeat stops; the mission stops (emergency
  // stop), once. A cycle counts for at most two periods, so that this node's own stall (a hung
  // hil-master continued) is not taken for the speed controller's.
  void WatchLayer3(nanoseconds wall) {
    const nanoseconds step = std::min<nanoseconds>(wall - last_watch_, 2 * period_);
    last_watch_ = wall;
    if (states_arrived_) layer3_silent_ = nanoseconds(0);
    else layer3_silent_ += step;
    states_arrived_ = false;
    if (!have_states_ || layer3_lost_ || layer3_silent_ <= kLayer3Timeout) return;
    layer3_lost_ = true;
    alarms_.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_SPEED_CONTROLLER_LOST, wall,
                  "no winch states from the speed controller for %.2f s: emergency stop",
                  std::chrono::duration<double>(layer3_silent_).count());
    EmergencyStop(wall, "the speed controller lost");
  }

  // --- one control cycle (k: cycle number, now: its time) ----------------------------------
  void Cycle(std::int64_t k, nanoseconds now) {
    now_ = now;
    // Ready once the plant's sensors are seen (layer 2 takes unmeasured winch speeds as 0).
    mission_.SetPlantSeen(have_sensors_);
    if (k % planner_every_ == 0 && have_sensors_) {
      VoteSensors(now);
      control::PlannerInput in;
      in.depth_m = voted_.depth_m;
      in.heel_rad = voted_.heel_rad;
      in.trim_rad = voted_.trim_rad;
      const control::AttitudeEvents ev = diving_.StepPlanner(in, mission_.planner_state(), time::ToSeconds(now));
      if (ev.entered_unsafe)
        alarms_.Raise(hil_SEVERITY_WARNING, hil_ALARM_ATTITUDE_UNSAFE, now_,
                      "attitude outside the safety range: heel %.2f deg, trim %.2f deg", sensors_.heel_rad * kDegPerRad,
                      sensors_.trim_rad * kDegPerRad);
      if (ev.entered_beyond)
        alarms_.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_ATTITUDE_BEYOND_LIMITS, now_,
                      "attitude beyond the limits of Section II.E: heel %.2f deg, trim %.2f deg",
                      sensors_.heel_rad * kDegPerRad, sensors_.trim_rad * kDegPerRad);
      plan_ = diving_.plan();
      mission_.Update(plan_);
      plan_pending_ = false;
    }
    WatchWinchFaults(now);
    hil_WinchSpeedInstructions out{};
    out.sample_time_ns = now.count();
    if (!mission_.outputs_zero() && have_sensors_) {
      control::WinchInstructions measured;
      for (std::size_t i = 0; i < 8; ++i) measured[i] = have_states_ ? states_.speed_m_per_min[i] : 0.0;
      if (have_states_) {
        std::array<double, 8> pressure{};
        for (std::size_t i = 0; i < 8; ++i) pressure[i] = states_.load_pressure_pa[i];
        const control::TensionEvents te =
            diving_.StepLoads(pressure, p_.cable.mooring_tension_ratio, time::ToSeconds(period_));
        for (std::size_t i = 0; i < 8; ++i)
          if ((te.entered_high >> i) & 1u)
            alarms_.Raise(hil_SEVERITY_WARNING, hil_ALARM_TENSION_HIGH, now_,
                          "cable %s tension %.0f kN: past %.0f %% of what its winch holds at the supply pressure",
                          config::kCableNames[i], te.tension_n[i] / 1e3, 100.0 * p_.planner.tension_alarm_fraction);
      }
      const control::WinchInstructions v = diving_.StepSync(measured);
      for (std::size_t i = 0; i < 8; ++i) out.speed_m_per_min[i] = v[i];
      out.ideal_speed_m_per_min = plan_.ideal_speed_m_per_min;
      out.mooring_ideal_speed_m_per_min = plan_.mooring_ideal_m_per_min;
      out.adjusting_attitude = plan_.adjusting_attitude;
    }
    out.planned_depth_m = std::isfinite(plan_.planned_depth_m) ? plan_.planned_depth_m : 0.0;
    out.phase = control::ToIdl(plan_.phase);
    for (double& v : out.speed_m_per_min)
      if (!std::isfinite(v)) v = 0.0;  // never pass on a NaN: the safe instruction is 0
    w_instr_.Publish(out, mono_.Now());
    ++counters_.messages_sent;
    if (k % status_every_ == 0) PublishStatus(now);
  }

  void PublishStatus(nanoseconds now) {
    hil_MissionStatus s{};
    s.sample_time_ns = now.count();
    s.state = control::ToIdl(mission_.state());
    s.depth_m = have_sensors_ ? Depth() : 0.0;
    // Between an accepted start and layer 1's next step (real time: up to one planner period),
    // the profile is at its beginning: the start depth, not the last plan's.
    const double planned = plan_pending_ ? mission_.start_depth_m() : plan_.planned_depth_m;
    s.planned_depth_m = std::isfinite(planned) ? planned : 0.0;
    s.target_depth_m = mission_.target_depth_m();
    s.speed_m_per_min = mission_.speed_m_per_min();
    s.active_command_id = active_command_;
    s.phase = control::ToIdl(plan_.phase);
    w_status_.Publish(s, mono_.Now());
    ++counters_.messages_sent;
  }

  // What the ports took in and did not use (docs/icd.md, "Input accounting").
  void CountInputs() {
    node::PortInputCounts& sensors = counters_.inputs[port_sensors_];
    sensors.malformed = r_sensors_.reader().rejected();
    sensors.extra = sensors_window_.refused() + stale_readings_;
    node::PortInputCounts& states = counters_.inputs[port_states_];
    states.malformed = r_states_.reader().rejected();
    states.extra = states_window_.refused();
    counters_.inputs[port_cmd_].malformed = r_cmd_.reader().rejected();
  }
  void PublishHealth(nanoseconds sample_time, hil_NodeState st) {
    CountInputs();
    counters_.rejected_samples =
        r_sensors_.reader().rejected() + r_states_.reader().rejected() + r_cmd_.reader().rejected();
    node::HealthCounters c = counters_;
    c.messages_sent += alarms_.raised();
    node::AddOffLoopLosses(c, writer_thread_, &reader_thread_);
    health_.Publish(st, stats_, overruns_, c, sample_time, mono_.Now());
  }

  // --- real time --------------------------------------------------------------------------
  int RunRealTime() {
    node::StartRealTimeLoop(o_, writer_thread_, &reader_thread_);
    time::PeriodicSchedule sched(mono_, period_);
    last_sensors_ = mono_.Now();  // the simulator gets kFirstSensorsTimeout to appear
    node::HealthCadence health_due(time::FromSeconds(o_.health_period_s));
    spdlog::info("running in real time: layer 2 every {} ms, layer 1 every {} cycles", period_.count() / 1e6,
                 planner_every_);
    for (std::int64_t k = 0; !node::StopRequested(); ++k) {
      const nanoseconds late = sched.WaitNext();
      stats_.Record(late);
      overruns_ = sched.Overruns();
      const nanoseconds now = mono_.Now();
      TakeSensors();
      TakeStates();
      TakeCommands();
      ApplyCommands(now);
      if (k % planner_every_ == 0) WatchSensors(now);
      WatchLayer3(now);
      Cycle(k, now);
      if (health_due.Due(now)) PublishHealth(now, hil_NODE_RUNNING);
    }
    reader_thread_.Stop();
    writer_thread_.Stop();
    health_.Leave();
    spdlog::info("stopped");
    return 0;
  }

  // --- lockstep ---------------------------------------------------------------------------
  // Waits for a condition with the watchdog; returns false on stop, exits 3 on a stuck wait.
  // Takes whatever every attached reader holds (a read condition stays triggered while its
  // reader has samples, so a wait must leave none behind, or it would spin).
  void PollAll() {
    TakeSensors();
    TakeStates();
    TakeCommands();
  }

  template <typename Ready>
  bool WaitFor(Ready ready, const char* what, std::int64_t step) {
    return node::WaitInStep(
        ws_, mono_, node::ParticipantWatchdog(o_), alarms_, now_, step, what, [this] { PollAll(); }, ready);
  }

  int RunLockstep() {
    // Health first: the node is up (hil-rig's readiness) while it waits for its writers.
    PublishHealth(nanoseconds(0), hil_NODE_RUNNING);
    // Join only once the step's inputs arrive from t = 0: their writers' priming samples are in
    // (docs/icd.md; a reader that misses the first samples has a step that never starts).
    const auto keep_alive = [this] { PublishHealth(nanoseconds(0), hil_NODE_RUNNING); };
    node::WaitForPrimeBeforeJoining(r_sensors_.reader(), "hil/sensor_readings", time::FromSeconds(o_.watchdog_s),
                                    keep_alive);
    node::WaitForPrimeBeforeJoining(r_states_.reader(), "hil/winch_states", time::FromSeconds(o_.watchdog_s),
                                    keep_alive);
    lockstep_->Join(mono_.Now());
    spdlog::info("joined lockstep: layer 2 every {} ms of simulated time", period_.count() / 1e6);
    node::HealthCadence health_due(time::FromSeconds(o_.health_period_s));
    health_due.Start(mono_.Now());
    hil_LockstepTick tick{};
    nanoseconds done_time(-1);  // time of the last step finished
    for (;;) {
      // Between steps: commands carrying a time up to the last finished step take effect now
      // (later ones wait for their step), so a command's effect does not depend on when it
      // arrived.
      if (!WaitFor(
              [&] {
                ApplyCommands(done_time);
                return lockstep_->PollTick(tick);
              },
              "the next tick from hil-simulator", lockstep_->next_step()))
        break;
      const nanoseconds now(tick.sample_time_ns);
      const std::int64_t k = tick.step;
      // Data of this step: the sensor readings of t_k when layer 1 runs, the winch states of
      // the previous step (layer 3 publishes them right after it reports that step done, so
      // they may still be on their way).
      // A step whose tick says the simulator published no sensor readings (a dropout) goes on
      // without, as in real time: layer 1 keeps the last readings, and after kSensorTimeout of
      // simulated time ALARM_SENSORS_MISSING.
      // A step whose sample the reader rejected (it failed validation: out of range, NaN) goes on
      // without it too, as in real time: each rejected sample stands for one step's.
      if (k % planner_every_ == 0 && tick.sensors_published) {
        if (!WaitFor(
                [&] { return sensors_window_.At(k) != nullptr || r_sensors_.reader().rejected() > rejected_steps_; },
                "hil/sensor_readings from hil-simulator", k))
          break;
        if (sensors_window_.At(k) != nullptr) {
          UseSensors(*sensors_window_.At(k));
          last_sensors_ = now;
        } else {
          ++rejected_steps_;
        }
        sensors_window_.Release(k + 1);
      } else if (k % planner_every_ == 0) {
        sensors_window_.Release(k + 1);  // the window moves on past the step without a sample
      }
      if (k > 0) {
        if (!WaitFor([&] { return states_window_.At(k - 1) != nullptr; }, "hil/winch_states from the speed controller",
                     k))
          break;
        states_ = *states_window_.At(k - 1);
        have_states_ = true;
        states_window_.Release(k);
      }
      if (k % planner_every_ == 0) WatchSensors(now);
      Cycle(k, now);
      if (health_due.DueAtStep(k, period_, mono_.Now())) PublishHealth(now, hil_NODE_RUNNING);
      lockstep_->Done(tick, k + 1, 0, mono_.Now());
      done_time = now;
    }
    health_.Leave();
    spdlog::info("stopped");
    return 0;
  }

  MasterOptions o_;
  config::Params p_;
  time::Clock& mono_;  ///< wall time (CLOCK_MONOTONIC in the nodes, handed in)
  dds::Participant part_;
  dds::WaitSet ws_;
  control::DivingController diving_;
  control::SensorVoter voter_;  ///< layer 1's sensors voted before it plans
  control::VoterState voter_state_;
  control::MissionManager mission_;
  dds::Topic<hil_SensorReadings> t_sensors_;
  dds::Topic<hil_WinchStates> t_states_;
  dds::Topic<hil_MissionCommand> t_cmd_;
  dds::Topic<hil_WinchSpeedInstructions> t_instr_;
  dds::Topic<hil_MissionStatus> t_status_;
  dds::Topic<hil_MissionAck> t_ack_;
  dds::QueuedReader<hil_SensorReadings> r_sensors_;
  dds::QueuedReader<hil_WinchStates> r_states_;
  dds::QueuedReader<hil_MissionCommand> r_cmd_;
  dds::QueuedWriter<hil_WinchSpeedInstructions> w_instr_;
  dds::QueuedWriter<hil_MissionStatus> w_status_;
  dds::QueuedWriter<hil_MissionAck> w_ack_;
  node::AlarmPublisher alarms_;
  node::HealthPublisher health_;
  std::optional<node::LockstepParticipant> lockstep_;
  /// Real time: writes the queued samples off the loop. Declared after the writers it drains.
  dds::WriterThread writer_thread_{mono_};
  /// Real time: takes the samples off the loop. Declared after the readers it fills.
  dds::ReaderThread reader_thread_{part_};
  nanoseconds period_;
  std::int64_t planner_every_, status_every_;
  hil_SensorReadings sensors_{};
  hil_WinchStates states_{};
  /// Lockstep: the sensor readings (one per layer-1 period) and winch states by step.
  node::StepWindow<hil_SensorReadings, 4> sensors_window_{period_.count(), planner_every_};
  node::StepWindow<hil_WinchStates, 4> states_window_{period_.count(), 1};
  bool have_sensors_ = false, have_states_ = false;
  static constexpr nanoseconds kSensorTimeout{500'000'000};  ///< 5 layer-1 periods
  /// Before the first reading: the plant's time to appear. Discovery with DDS Security
  /// authenticates every pair of participants first (a signed Diffie-Hellman handshake each),
  /// which took 0.6 s on a busy 2-core host; without security the first reading comes in
  /// milliseconds.
  static constexpr nanoseconds kFirstSensorsTimeout{3'000'000'000};
  std::uint32_t reported_flags_ = 0;
  nanoseconds last_sensors_{0};
  nanoseconds last_watch_{0};     ///< real time: WatchLayer3's last cycle
  nanoseconds layer3_silent_{0};  ///< real time: this loop's time without winch states
  bool states_arrived_ = false, layer3_lost_ = false;
  /// Real time: layer 3 publishes its winch states every 5 ms; 50 periods without one is a
  /// speed controller gone or hung (the drives' own heartbeat timeout is 250 ms).
  static constexpr nanoseconds kLayer3Timeout{std::chrono::milliseconds(250)};
  bool sensors_missing_ = false;
  bool sensors_stale_ = false;        ///< real time: the last reading was stale (alarmed)
  std::uint64_t stale_readings_ = 0;  ///< real time: readings not used as stale
  std::uint64_t rejected_steps_ = 0;  ///< lockstep: steps that went on without their rejected sample
  std::uint64_t reported_rejected_ = 0;
  control::PlannerOutput plan_{};
  control::VoterOutput voted_{};
  bool voted_once_ = false;
  bool winch_fault_stopped_ = false;  ///< a winch fault stopped the mission (alarmed once)
  std::deque<hil_MissionCommand> pending_;
  static constexpr std::size_t kMaxAlarmedIssuers = 16;
  std::vector<std::string> alarmed_issuers_;                       ///< issuers refused so far (alarmed once each)
  std::size_t port_sensors_ = 0, port_states_ = 0, port_cmd_ = 0;  ///< counters_.inputs' ports
  bool plan_pending_ = false;                                      ///< a start accepted, layer 1 not stepped since
  std::uint64_t active_command_ = 0;
  nanoseconds now_{0};
  time::LoopStats stats_;
  std::uint64_t overruns_ = 0;
  node::HealthCounters counters_;
};

}  // namespace

int RunMaster(const MasterOptions& o, const config::Params& p, time::Clock& wall) {
  MasterNode n(o, p, wall);
  return n.Run();
}

void AddMasterOptions(CLI::App& app, MasterOptions& o) {
  node::AddCommonOptions(app, o, "hil-master", false);
  app.add_option("--accept-issuer", o.accept_issuers,
                 "take mission commands from this issuer (repeatable; ending in '/': a prefix); others are refused "
                 "and alarmed")
      ->capture_default_str();
}

}  // namespace hil::master
