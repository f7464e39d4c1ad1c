// hil-master: the master and diving controller. Mission management, layer 1 (DivePlanner) and
// layer 2 (two RelativeCoupling synchronizers), wired to DDS and a clock:
//   in:  hil/sensor_readings, hil/winch_states, hil/mission_command (and lockstep ticks)
//   out: hil/winch_speed_instructions (every layer-2 period), hil/mission_status, hil/mission_ack,
//        hil/alarm, hil/node_health (and lockstep done reports)
// docs/operating.md describes its options; docs/icd.md the topics.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstring>
#include <deque>
#include <optional>

#include "config/params_loader.hpp"
#include "controller/dive/dive_planner.hpp"
#include "controller/mission/mission_manager.hpp"
#include "controller/sync/relative_coupling.hpp"
#include "interfaces/dds/dds.hpp"
#include "interfaces/node/health.hpp"
#include "interfaces/node/lockstep.hpp"
#include "interfaces/node/node.hpp"
#include "interfaces/node/step_window.hpp"
#include "interfaces/time/loop_stats.hpp"

namespace {

using namespace hil;
using std::chrono::nanoseconds;
constexpr double kDeg = 180.0 / 3.14159265358979323846;

enum Token : dds_attach_t { kTick = 1, kSensors, kStates, kCommands };

struct Alarms {
  std::uint32_t code = 0;
  bool active = false;
};

struct Options : node::NodeOptions {
  /// Issuers whose mission commands this master takes; one ending in '/' is a prefix (the
  /// panel's operators are "<monitor>/panel/<client>"). Anyone on the DDS domain can publish
  /// a command under any name: this keeps a stray or mistyped issuer out, it does not
  /// authenticate one (docs/operating.md).
  std::vector<std::string> accept_issuers{"hil-rig", "hil-monitor/panel/"};
};

/// Alarm code of a command from an issuer the master does not take (docs/icd.md, "Alarms").
constexpr std::uint32_t kAlarmForeignIssuer = 5;

class MasterNode {
 public:
  MasterNode(const Options& o, const config::Params& p)
      : o_(o),
        p_(p),
        part_(o.dds),
        ws_(part_),
        planner_(p.planner, p.geometry),
        mission_(planner_, {1.0, 100.0, 0.1, p.planner.max_speed_m_per_min}),
        sync_tension_(p.sync.tension_gain, p.sync.min_speed_m_per_min),
        sync_mooring_(p.sync.mooring_gain, p.sync.min_speed_m_per_min),
        t_sensors_(part_), t_states_(part_), t_cmd_(part_), t_instr_(part_), t_status_(part_), t_ack_(part_),
        t_alarm_(part_),
        r_sensors_(part_, t_sensors_, dds::Qos(Lockstep() ? dds::TopicKind::kStreamReliable : dds::TopicKind::kStream)),
        r_states_(part_, t_states_, Lockstep() ? dds::WithHistory(dds::TopicKind::kStreamReliable, 4)
                                               : dds::Qos(dds::TopicKind::kStream)),
        r_cmd_(part_, t_cmd_, 64),
        w_instr_(part_, t_instr_),
        w_status_(part_, t_status_),
        w_ack_(part_, t_ack_),
        w_alarm_(part_, t_alarm_),
        health_(part_, o.name, hil_ROLE_MASTER, ToNs(p.rates.sync_period_s)),
        period_(ToNs(p.rates.sync_period_s)),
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
      w_alarm_.OffloadTo(writer_thread_);
      health_.OffloadTo(writer_thread_);
    }
  }

  int Run() {
    if (Lockstep()) return RunLockstep();
    return RunRealTime();
  }

 private:
  static nanoseconds ToNs(double s) { return nanoseconds(std::llround(s * 1e9)); }
  bool Lockstep() const { return o_.mode == node::Mode::kLockstep; }

  // --- inputs -----------------------------------------------------------------------------
  // Real time: the latest sample of each is used. Lockstep: they are kept by their step
  // (StepWindow) and a step uses exactly its own, so that a sample from outside the rig, or a
  // copy, can neither stand in for it nor push it out; what is refused is counted.
  void TakeSensors() {
    hil_SensorReadings s;
    while (r_sensors_.TakeOne(s)) {
      ++counters_.messages_received;
      if (Lockstep()) sensors_window_.Put(s);
      else UseSensors(s);
      last_sensors_ = mono_.Now();
    }
  }
  void UseSensors(const hil_SensorReadings& s) {
    sensors_ = s;
    have_sensors_ = true;
    if (s.out_of_range_flags != reported_flags_) {
      if (s.out_of_range_flags != 0)
        Raise(hil_SEVERITY_WARNING, 20, "a sensor reads out of its range (flags %u)", s.out_of_range_flags);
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
    spdlog::warn("command {} from '{}' (kind {}, target {:.2f} m, speed {:.2f} m/min) refused: not an issuer this "
                 "master takes (--accept-issuer)",
                 c.command_id, c.issuer, static_cast<int>(c.kind), c.target_depth_m, c.speed_m_per_min);
    Refuse(c, "issuer not accepted by this master (--accept-issuer)");
    for (const std::string& i : alarmed_issuers_)
      if (i == c.issuer) return;
    if (alarmed_issuers_.size() >= kMaxAlarmedIssuers) return;
    alarmed_issuers_.emplace_back(c.issuer);
    Raise(hil_SEVERITY_ERROR, kAlarmForeignIssuer, "mission command from '%s' refused: not an issuer this master takes",
          c.issuer);
  }
  void ApplyCommands(nanoseconds now) {
    while (!pending_.empty() && (!Lockstep() || pending_.front().sample_time_ns <= now.count())) {
      const hil_MissionCommand c = pending_.front();
      pending_.pop_front();
      control::MissionRequest r;
      r.kind = static_cast<control::MissionCommandKind>(c.kind);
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
        Raise(hil_SEVERITY_CRITICAL, 1, "emergency stop by '%s'", c.issuer);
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

  double Depth() const {
    return 0.25 * (sensors_.depth_m[0] + sensors_.depth_m[1] + sensors_.depth_m[2] + sensors_.depth_m[3]);
  }

  template <typename... A>
  void Raise(hil_Severity sev, std::uint32_t code, const char* fmt, A... a) {
    hil_Alarm al{};
    al.sample_time_ns = now_.count();
    al.severity = sev;
    std::strncpy(al.source, o_.name.c_str(), sizeof(al.source) - 1);
    al.code = code;
    std::snprintf(al.text, sizeof(al.text), fmt, a...);
    w_alarm_.Publish(al, mono_.Now());
    ++counters_.messages_sent;
    if (sev >= hil_SEVERITY_ERROR) spdlog::warn("alarm {}: {}", code, al.text);
    else spdlog::info("alarm {}: {}", code, al.text);
  }

  // Sensors missing (real time: none for sensor_timeout) or implausible (samples the reader
  // rejected: NaN, out of the documented range): one alarm per change.
  void WatchSensors(nanoseconds wall) {
    if (!Lockstep()) {
      const bool missing = wall - last_sensors_ > kSensorTimeout;
      if (missing && !sensors_missing_)
        Raise(hil_SEVERITY_CRITICAL, 21, "no sensor readings for %.1f s: layer 1 holds its last plan",
              std::chrono::duration<double>(kSensorTimeout).count());
      if (!missing && sensors_missing_) Raise(hil_SEVERITY_INFO, 23, "sensor readings back");
      sensors_missing_ = missing;
    }
    if (r_sensors_.reader().rejected() > reported_rejected_) {
      Raise(hil_SEVERITY_ERROR, 22, "implausible sensor reading rejected: %s",
            r_sensors_.reader().last_rejection().ToString().c_str());
      reported_rejected_ = r_sensors_.reader().rejected();
    }
  }

  // Section II.E's watch: entering the unsafe range and passing the hard limits raise alarms
  // once per excursion.
  void WatchAttitude() {
    const double a = std::abs(sensors_.heel_rad), b = std::abs(sensors_.trim_rad);
    const bool unsafe = a > p_.planner.safe_heel_rad || b > p_.planner.safe_trim_rad;
    const bool beyond = a > p_.planner.limit_heel_rad || b > p_.planner.limit_trim_rad;
    if (unsafe && !unsafe_)
      Raise(hil_SEVERITY_WARNING, 10, "attitude outside the safety range: heel %.2f deg, trim %.2f deg",
            sensors_.heel_rad * kDeg, sensors_.trim_rad * kDeg);
    if (beyond && !beyond_)
      Raise(hil_SEVERITY_CRITICAL, 11, "attitude beyond the limits of Section II.E: heel %.2f deg, trim %.2f deg",
            sensors_.heel_rad * kDeg, sensors_.trim_rad * kDeg);
    unsafe_ = unsafe;
    beyond_ = beyond;
  }

  // --- one control cycle (k: cycle number, now: its time) ----------------------------------
  void Cycle(std::int64_t k, nanoseconds now) {
    now_ = now;
    // Ready once the plant's sensors are seen (layer 2 takes unmeasured winch speeds as 0).
    mission_.SetPlantSeen(have_sensors_);
    if (k % planner_every_ == 0 && have_sensors_) {
      WatchAttitude();
      control::PlannerInput in;
      for (int i = 0; i < 4; ++i) in.depth_m[static_cast<std::size_t>(i)] = sensors_.depth_m[i];
      in.heel_rad = sensors_.heel_rad;
      in.trim_rad = sensors_.trim_rad;
      plan_ = planner_.Step(in, mission_.planner_state(), time::ToSeconds(now));
      mission_.Update(plan_);
      plan_pending_ = false;
    }
    hil_WinchSpeedInstructions out{};
    out.sample_time_ns = now.count();
    if (!mission_.outputs_zero() && have_sensors_) {
      control::SyncInput ti, mi;
      for (std::size_t i = 0; i < 4; ++i) {
        ti.instruction_m_per_min[i] = plan_.tension_m_per_min[i];
        mi.instruction_m_per_min[i] = plan_.mooring_m_per_min[i];
        ti.measured_m_per_min[i] = have_states_ ? states_.speed_m_per_min[i] : 0.0;
        mi.measured_m_per_min[i] = have_states_ ? states_.speed_m_per_min[4 + i] : 0.0;
      }
      ti.criterion_m_per_min = plan_.ideal_speed_m_per_min;
      mi.criterion_m_per_min = plan_.mooring_ideal_m_per_min;
      const control::SyncOutput to = sync_tension_.Step(ti), mo = sync_mooring_.Step(mi);
      for (std::size_t i = 0; i < 4; ++i) {
        out.speed_m_per_min[i] = to.instruction_m_per_min[i];
        out.speed_m_per_min[4 + i] = mo.instruction_m_per_min[i];
      }
      out.ideal_speed_m_per_min = plan_.ideal_speed_m_per_min;
      out.mooring_ideal_speed_m_per_min = plan_.mooring_ideal_m_per_min;
      out.adjusting_attitude = plan_.adjusting_attitude;
    }
    out.planned_depth_m = std::isfinite(plan_.planned_depth_m) ? plan_.planned_depth_m : 0.0;
    out.phase = static_cast<hil_DivePhase>(plan_.phase);
    for (double& v : out.speed_m_per_min)
      if (!std::isfinite(v)) v = 0.0;  // never pass on a NaN: the safe instruction is 0
    w_instr_.Publish(out, mono_.Now());
    ++counters_.messages_sent;
    if (k % status_every_ == 0) PublishStatus(now);
  }

  void PublishStatus(nanoseconds now) {
    hil_MissionStatus s{};
    s.sample_time_ns = now.count();
    s.state = static_cast<hil_MissionState>(mission_.state());
    s.depth_m = have_sensors_ ? Depth() : 0.0;
    // Between an accepted start and layer 1's next step (real time: up to one planner period),
    // the profile is at its beginning: the start depth, not the last plan's.
    const double planned = plan_pending_ ? mission_.start_depth_m() : plan_.planned_depth_m;
    s.planned_depth_m = std::isfinite(planned) ? planned : 0.0;
    s.target_depth_m = mission_.target_depth_m();
    s.speed_m_per_min = mission_.speed_m_per_min();
    s.active_command_id = active_command_;
    s.phase = static_cast<hil_DivePhase>(plan_.phase);
    w_status_.Publish(s, mono_.Now());
    ++counters_.messages_sent;
  }

  // What the ports took in and did not use (docs/icd.md, "Input accounting").
  void CountInputs() {
    node::PortInputCounts& sensors = counters_.inputs[port_sensors_];
    sensors.malformed = r_sensors_.reader().rejected();
    sensors.extra = sensors_window_.refused();
    node::PortInputCounts& states = counters_.inputs[port_states_];
    states.malformed = r_states_.reader().rejected();
    states.extra = states_window_.refused();
    counters_.inputs[port_cmd_].malformed = r_cmd_.reader().rejected();
  }
  void PublishHealth(nanoseconds sample_time, hil_NodeState st) {
    CountInputs();
    counters_.rejected_samples = r_sensors_.reader().rejected() + r_states_.reader().rejected() +
                                 r_cmd_.reader().rejected();
    node::HealthCounters c = counters_;
    // Real time: writes and takes lost off the loop.
    c.errors += writer_thread_.errors() + writer_thread_.dropped() + reader_thread_.errors() + reader_thread_.dropped();
    health_.Publish(st, stats_, overruns_, c, sample_time, mono_.Now());
  }

  // --- real time --------------------------------------------------------------------------
  int RunRealTime() {
    node::StartWriterThread(writer_thread_, o_);
    node::StartReaderThread(reader_thread_, o_);
    node::RaiseToLoopPriority();
    time::PeriodicSchedule sched(mono_, period_);
    last_sensors_ = mono_.Now();  // the simulator gets kSensorTimeout to appear
    const nanoseconds health_every = ToNs(o_.health_period_s);
    nanoseconds next_health = mono_.Now();
    spdlog::info("running in real time: layer 2 every {} ms, layer 1 every {} cycles", period_.count() / 1e6, planner_every_);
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
      Cycle(k, now);
      if (now >= next_health) {
        PublishHealth(now, hil_NODE_RUNNING);
        next_health = now + health_every;
      }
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
    const nanoseconds start = mono_.Now();
    for (;;) {
      PollAll();
      if (ready()) break;
      if (node::StopRequested()) return false;
      if (mono_.Now() - start > node::ParticipantWatchdog(o_)) {
        spdlog::error("lockstep watchdog: step {} waited {} s for {}", step,
                      std::chrono::duration<double>(node::ParticipantWatchdog(o_)).count(), what);
        Raise(hil_SEVERITY_CRITICAL, 90, "lockstep: step %lld stuck waiting for %s", static_cast<long long>(step), what);
        std::exit(node::kExitWatchdog);
      }
      ws_.Wait(std::chrono::milliseconds(50));
    }
    return true;
  }

  int RunLockstep() {
    // Health first: the node is up (hil-rig's readiness) while it waits for its writers.
    PublishHealth(nanoseconds(0), hil_NODE_RUNNING);
    // Join only once the step's inputs arrive from t = 0: their writers' priming samples are in
    // (docs/icd.md; a reader that misses the first samples has a step that never starts).
    const auto keep_alive = [this] { PublishHealth(nanoseconds(0), hil_NODE_RUNNING); };
    node::WaitForPrimeBeforeJoining(r_sensors_.reader(), "hil/sensor_readings", ToNs(o_.watchdog_s), keep_alive);
    node::WaitForPrimeBeforeJoining(r_states_.reader(), "hil/winch_states", ToNs(o_.watchdog_s), keep_alive);
    lockstep_->Join(mono_.Now());
    spdlog::info("joined lockstep: layer 2 every {} ms of simulated time", period_.count() / 1e6);
    const std::int64_t health_every = std::max<std::int64_t>(1, std::llround(o_.health_period_s * 1e9 / period_.count()));
    nanoseconds next_health_wall = mono_.Now() + ToNs(o_.health_period_s);
    hil_LockstepTick tick{};
    nanoseconds done_time(-1);  // time of the last step finished
    for (;;) {
      // Between steps: commands carrying a time up to the last finished step take effect now
      // (later ones wait for their step), so a command's effect does not depend on when it
      // arrived.
      if (!WaitFor([&] {
            ApplyCommands(done_time);
            return lockstep_->PollTick(tick);
          }, "the next tick from hil-simulator", lockstep_->next_step()))
        break;
      const nanoseconds now(tick.sample_time_ns);
      const std::int64_t k = tick.step;
      // Data of this step: the sensor readings of t_k when layer 1 runs, the winch states of
      // the previous step (layer 3 publishes them right after it reports that step done, so
      // they may still be on their way).
      if (k % planner_every_ == 0) {
        if (!WaitFor([&] { return sensors_window_.At(k) != nullptr; }, "hil/sensor_readings from hil-simulator", k))
          break;
        UseSensors(*sensors_window_.At(k));
        sensors_window_.Release(k + 1);
      }
      if (k > 0) {
        if (!WaitFor([&] { return states_window_.At(k - 1) != nullptr; }, "hil/winch_states from the speed controller", k))
          break;
        states_ = *states_window_.At(k - 1);
        have_states_ = true;
        states_window_.Release(k);
      }
      if (k % planner_every_ == 0) WatchSensors(now);
      Cycle(k, now);
      // Every health period of simulated time, and at least every one of wall time: a slow
      // lockstep run (a VM) must not look like a node that stopped to hil-monitor.
      if (k % health_every == 0 || mono_.Now() >= next_health_wall) {
        PublishHealth(now, hil_NODE_RUNNING);
        next_health_wall = mono_.Now() + ToNs(o_.health_period_s);
      }
      lockstep_->Done(tick, k + 1, 0, mono_.Now());
      done_time = now;
    }
    health_.Leave();
    spdlog::info("stopped");
    return 0;
  }

  Options o_;
  config::Params p_;
  time::MonotonicClock mono_;
  dds::Participant part_;
  dds::WaitSet ws_;
  control::DivePlanner planner_;
  control::MissionManager mission_;
  control::RelativeCoupling sync_tension_, sync_mooring_;
  dds::Topic<hil_SensorReadings> t_sensors_;
  dds::Topic<hil_WinchStates> t_states_;
  dds::Topic<hil_MissionCommand> t_cmd_;
  dds::Topic<hil_WinchSpeedInstructions> t_instr_;
  dds::Topic<hil_MissionStatus> t_status_;
  dds::Topic<hil_MissionAck> t_ack_;
  dds::Topic<hil_Alarm> t_alarm_;
  dds::QueuedReader<hil_SensorReadings> r_sensors_;
  dds::QueuedReader<hil_WinchStates> r_states_;
  dds::QueuedReader<hil_MissionCommand> r_cmd_;
  dds::QueuedWriter<hil_WinchSpeedInstructions> w_instr_;
  dds::QueuedWriter<hil_MissionStatus> w_status_;
  dds::QueuedWriter<hil_MissionAck> w_ack_;
  dds::QueuedWriter<hil_Alarm> w_alarm_;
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
  bool unsafe_ = false, beyond_ = false;
  static constexpr nanoseconds kSensorTimeout{500'000'000};  ///< 5 layer-1 periods
  std::uint32_t reported_flags_ = 0;
  nanoseconds last_sensors_{0};
  bool sensors_missing_ = false;
  std::uint64_t reported_rejected_ = 0;
  control::PlannerOutput plan_{};
  std::deque<hil_MissionCommand> pending_;
  static constexpr std::size_t kMaxAlarmedIssuers = 16;
  std::vector<std::string> alarmed_issuers_;       ///< issuers refused so far (alarmed once each)
  std::size_t port_sensors_ = 0, port_states_ = 0, port_cmd_ = 0;  ///< counters_.inputs' ports
  bool plan_pending_ = false;  ///< a start accepted, layer 1 not stepped since
  std::uint64_t active_command_ = 0;
  nanoseconds now_{0};
  time::LoopStats stats_;
  std::uint64_t overruns_ = 0;
  node::HealthCounters counters_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-master: the master and diving controller (mission management, layers 1 and 2)", "hil-master"};
  Options o;
  node::AddCommonOptions(app, o, "hil-master", false);
  app.add_option("--accept-issuer", o.accept_issuers,
                 "take mission commands from this issuer (repeatable; ending in '/': a prefix); others are refused "
                 "and alarmed")
      ->capture_default_str();
  return node::RunMain(app, argc, argv, [&] {
    node::ValidateCommonOptions(o);
    node::SetUpLogging(o);
    node::EnterRealTime(o);
    node::InstallStopHandlers();
    const config::Params p = o.params_path.empty() ? config::DefaultParams() : config::LoadParams(o.params_path);
    MasterNode n(o, p);
    return n.Run();
  });
}
