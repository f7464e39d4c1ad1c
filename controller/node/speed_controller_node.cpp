#include "controller/node/speed_controller_node.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "config/params_loader.hpp"
#include "controller/speed/winch_speed_loop.hpp"
#include "controller/speed/winch_supervisor.hpp"
#include "interfaces/can/bus.hpp"
#include "interfaces/can/canopen.hpp"
#include "interfaces/can/lockstep_frames.hpp"
#include "interfaces/dds/dds.hpp"
#include "interfaces/node/alarm.hpp"
#include "interfaces/node/health.hpp"
#include "interfaces/node/lockstep.hpp"
#include "interfaces/node/node.hpp"
#include "interfaces/node/step_window.hpp"
#include "interfaces/platform/winch_units.hpp"
#include "interfaces/time/loop_stats.hpp"
#include "interfaces/time/step_clock.hpp"

namespace hil::speed {
namespace {

using namespace hil;
using std::chrono::nanoseconds;

enum Token : dds_attach_t { kInstructions = 1 };

static_assert(hil_ALARM_DRIVE8_LOST == hil_ALARM_DRIVE1_LOST + 7 && can::kNumDrives == 8,
              "drive n's alarm is ALARM_DRIVE1_LOST + n - 1");

/// The CANopen master's settings from the parameters: a TPDO1 is stale after
/// speed_loop.feedback_timeout_s (in SYNC periods, at least 2).
can::Master::Config MasterConfig(const config::Params& p) {
  can::Master::Config c;
  c.stale_cycles =
      std::max<int>(2, static_cast<int>(std::lround(p.speed_loop.feedback_timeout_s / p.rates.speed_period_s)));
  return c;
}

class SpeedControllerNode {
 public:
  SpeedControllerNode(const SpeedControllerOptions& o, const config::Params& p, std::unique_ptr<can::CanBus> bus,
                      time::Clock& wall)
      : o_(o),
        p_(p),
        bus_(std::move(bus)),
        mono_(wall),
        part_(o.dds),
        ws_(part_),
        loop_(p, o.law == "pid" ? control::SpeedLaw::kPid : control::SpeedLaw::kArbfnnBsmc),
        supervisor_(p.speed_loop),
        master_(MasterConfig(p)),
        t_instr_(part_),
        t_states_(part_),
        r_instr_(part_, t_instr_, dds::WithHistory(dds::TopicKind::kInstruction, 4)),
        w_states_(part_, t_states_),
        alarms_(part_, o.name, mono_),
        health_(part_, o.name, hil_ROLE_SPEED_CONTROLLER, time::FromSeconds(p.rates.speed_period_s)),
        period_(time::FromSeconds(p.rates.speed_period_s)) {
    port_can_ = counters_.inputs.AddPort("can " + bus_->uri());
    port_instr_ = counters_.inputs.AddPort("hil/winch_speed_instructions");
    if (period_.count() != can::kSyncPeriodNs)
      throw config::ConfigError("rates.speed_period_s must equal the DBC's SYNC period (0.005 s), not " +
                                config::FormatNumber(p.rates.speed_period_s));
    for (auto& s : loop_state_) s = loop_.InitialState();
    if (o.mode == node::Mode::kLockstep) {
      ws_.Attach(r_instr_.reader(), kInstructions);
      lockstep_.emplace(part_, o.name);
      w_states_.WritePrime();  // hil-master and hil-monitor join once it has reached them (docs/icd.md)
    } else {
      // Real time: the loop queues its samples; Cyclone's write (which allocates) runs on the
      // writer thread, after the RPDO1s have gone out; its takes run on the reader thread.
      r_instr_.OffloadTo(reader_thread_);
      w_states_.OffloadTo(writer_thread_);
      alarms_.OffloadTo(writer_thread_);
      health_.OffloadTo(writer_thread_);
    }
    // The loop reads the bus itself, in both modes (no receive thread: a hand-off between
    // threads would put a second wake-up into the feedback-to-command path).
  }

  int Run() { return o_.mode == node::Mode::kLockstep ? RunLockstep() : RunRealTime(); }

 private:
  void Send(const can::FrameOut& out) {
    if (out.size() == 0) return;
    const std::size_t n = bus_->SendBatch(std::span<const can::CanFrame>(out.begin(), out.end()));
    frames_sent_ += n;
    counters_.errors += static_cast<std::uint64_t>(out.size()) - n;
  }
  /// Real time: waits up to `wait` for a frame, then takes every frame the bus holds, stamped
  /// with the time they were taken, and sends the master's answers.
  void PumpCan(nanoseconds wait) {
    out_.Clear();
    can::CanFrame f;
    if (bus_->Receive(f, std::max(wait, nanoseconds(0)))) {
      const std::int64_t taken = mono_.Now().count();
      do {
        if (can::TakenByMaster(f)) master_.OnFrame(f, taken, out_);
        else if (can::TakenByDrives(f)) ++impostor_frames_;  // this node's own ids: another sender
        else ++foreign_ids_;                                 // not the drives': from outside the rig
      } while (bus_->Receive(f, nanoseconds(0)));
    }
    Send(out_);
  }
  bool AllTpdosAt(nanoseconds t) const {
    for (int id = 1; id <= can::kNumDrives; ++id) {
      const can::DriveView& d = master_.drive(id);
      if (!d.tpdo_seen || d.tpdo_ns < t.count()) return false;
    }
    return true;
  }
  /// Takes every new instruction sample; true if there was one. Real time: the latest is used.
  /// Lockstep: they are kept by their step (StepWindow), so that the step uses exactly the one
  /// of t_k-1 even when t_k's is in, and one from outside the rig cannot replace it.
  bool TakeInstructions() {
    hil_WinchSpeedInstructions s;
    bool any = false;
    while (r_instr_.TakeOne(s)) {
      ++counters_.messages_received;
      if (o_.mode == node::Mode::kLockstep) {
        if (window_.Put(s) != node::StepAdmission::kAccepted) continue;
      } else {
        instr_ = s;
      }
      have_instr_ = any = true;
    }
    return any;
  }
  /// The instruction stamped exactly t (lockstep), or nullptr.
  const hil_WinchSpeedInstructions* InstructionAt(nanoseconds t) const {
    return window_.At(t.count() / period_.count());
  }

  // One layer-3 cycle at time `now` with the instruction `in` (nullptr: instructions lost).
  // The RPDO1s go out at once with `send` (real time: before the DDS write, the shortest path
  // back to the drives), and the winch states are published; without, the RPDO1s are left in
  // out_ for the caller to send with more, and the states in states_out_ for PublishStates().
  void Control(nanoseconds now, bool instructions_ok, bool send) {
    const double h = time::ToSeconds(period_), t = time::ToSeconds(now);
    std::array<double, can::kNumDrives> valve{};
    std::uint8_t enable = 0;
    const std::uint8_t lost = master_.lost_drives();
    hil_WinchStates st{};
    st.sample_time_ns = now.count();
    for (std::size_t i = 0; i < can::kNumDrives; ++i) {
      bool stale = true;
      const can::Tpdo1 m = master_.Measurement(static_cast<int>(i) + 1, now.count(), stale);
      const auto bit = static_cast<std::uint8_t>(1u << i);
      const bool is_lost = (lost & bit) != 0;
      const bool faulted = !stale && (m.status_word & can::kStatusFault) != 0;
      WatchDrive(i, faulted, is_lost || stale, instructions_ok, now);
      const bool held = (held_ & bit) != 0;
      const bool drive_ok = !stale && !is_lost && !faulted && !held;
      // A drive whose TPDO1 has not come since the last cycle (a late frame, a stall of the host
      // or the bus shorter than speed_loop.feedback_timeout_s): its last command is sent again
      // and the law is not stepped on the old measurement. Past the timeout it is stale (above).
      const std::int64_t tpdo_ns = master_.drive(static_cast<int>(i) + 1).tpdo_ns;
      const bool late = drive_ok && tpdo_ns == used_tpdo_ns_[i];
      used_tpdo_ns_[i] = tpdo_ns;
      st.speed_rad_per_s[i] = stale ? 0.0 : m.speed_rad_s;
      st.speed_m_per_min[i] = model::RadPerSecToMPerMin(st.speed_rad_per_s[i], p_.winch);
      st.load_pressure_pa[i] = stale ? 0.0 : m.pressure_pa;
      st.drive_state[i] = is_lost || faulted || held              ? hil_DRIVE_STATE_FAULT
                          : stale                                 ? hil_DRIVE_STATE_OFF
                          : (m.status_word & can::kStatusEnabled) ? hil_DRIVE_STATE_RUNNING
                                                                  : hil_DRIVE_STATE_READY;
      if (stale || is_lost) st.fault_flags[i] |= hil_WINCH_FAULT_COMM_TIMEOUT;
      if (faulted) st.fault_flags[i] |= hil_WINCH_FAULT_DRIVE_FAULT;
      if (held) st.fault_flags[i] |= hil_WINCH_FAULT_DRIVE_RESTARTED;
      // Lost inputs: the safe output (valve closed, drive disabled) and the law's state reset,
      // so that it starts clean when they come back; a NaN from the law is never passed on.
      // A brake that does not hold: the winch turns while its drive reports the brake on. The
      // winch is then held at rest on its valve instead of braked (docs/controller.md, "Brake
      // check").
      const bool brake_on = !stale && !is_lost && (m.status_word & can::kStatusBrakeEngaged) != 0;
      if (supervisor_.BrakeFailed(brake_on, m.speed_rad_s, supervised_[i], t) && !(brake_failed_ & bit)) {
        brake_failed_ |= bit;
        alarms_.Raise(hil_SEVERITY_ERROR, hil_ALARM_BRAKE_FAILED, now,
                      "winch %s turns at %.2f rad/s with its brake on: the brake does not hold; held on its valve",
                      config::kCableNames[i], m.speed_rad_s);
      }
      if (brake_failed_ & bit) st.fault_flags[i] |= hil_WINCH_FAULT_BRAKE_FAILED;
      // Instructions lost after they came: each winch is asked to rest (instruction 0), so that
      // the reference filter ramps it down and it brakes once at rest; before the first
      // instruction, and for a drive that is lost or faulted, the safe output at once.
      const bool ramp_down = !instructions_ok && instructions_seen_;
      if (late && (last_enable_ & bit) && (instructions_ok || ramp_down)) {
        ++feedback_late_;
        valve[i] = last_valve_[i];
        enable |= bit;
        continue;
      }
      control::WinchSpeedInput in{ramp_down ? 0.0 : instr_.speed_m_per_min[i],
                                  {m.speed_rad_s, m.pressure_pa},
                                  (instructions_ok || ramp_down) && drive_ok};
      in.brake_usable = !(brake_failed_ & bit);
      const control::WinchSpeedOutput u = loop_.Step(in, loop_state_[i], t, h);
      // A winch that does not follow its reference is faulted for good: its drive disabled (the
      // valve closed, the brake on) and the fault reported to hil-master in hil/winch_states.
      const control::WinchFault wf =
          supervisor_.Step(loop_state_[i].filter.speed_rad_s, m.speed_rad_s, u.enabled, supervised_[i], t);
      if (wf != control::WinchFault::kNone) {
        const bool stalled = wf == control::WinchFault::kStalled;
        st.fault_flags[i] |= stalled ? hil_WINCH_FAULT_STALLED : hil_WINCH_FAULT_RUNAWAY;
        if (!((reported_faulted_ >> i) & 1u)) {
          alarms_.Raise(hil_SEVERITY_CRITICAL, stalled ? hil_ALARM_WINCH_STALLED : hil_ALARM_WINCH_RUNAWAY, now,
                        "winch %s %s: %.2f rad/s against its reference %.2f rad/s; drive disabled, braked",
                        config::kCableNames[i], control::WinchFaultName(wf), m.speed_rad_s,
                        loop_state_[i].filter.speed_rad_s);
          reported_faulted_ |= static_cast<std::uint8_t>(1u << i);
        }
        continue;
      }
      if (!u.enabled) continue;
      valve[i] = u.valve_v;
      enable |= static_cast<std::uint8_t>(1u << i);
      if (u.saturated) st.fault_flags[i] |= hil_WINCH_FAULT_VALVE_SATURATED;
    }
    for (std::size_t i = 0; i < can::kNumDrives; ++i) st.valve_v[i] = valve[i];
    last_valve_ = valve;
    last_enable_ = enable;
    out_.Clear();
    master_.SendValveCommands(valve, enable, out_);
    states_out_ = st;
    if (send) {
      Send(out_);
      out_.Clear();
      PublishStates();
    }
    // Alarms on a change of the lost-drive set or of the instructions' presence.
    if (lost != reported_lost_) {
      for (int i = 0; i < can::kNumDrives; ++i)
        if (((lost >> i) & 1u) && !((reported_lost_ >> i) & 1u))
          alarms_.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_DRIVE1_LOST + static_cast<std::uint32_t>(i), now,
                        "drive %d lost (no heartbeat for 250 ms): valve 0 V, disabled", i + 1);
      reported_lost_ = lost;
    }
    // Until the first instruction arrives the valves are closed as well, but nothing was lost:
    // the master may start after this node (real time), so the start is not an alarm.
    if (instructions_ok != instructions_reported_ok_) {
      if (!instructions_ok)
        alarms_.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_INSTRUCTIONS_LOST, now,
                      "speed instructions lost: every winch ramps to rest and brakes");
      else if (instructions_seen_)
        alarms_.Raise(hil_SEVERITY_INFO, hil_ALARM_INSTRUCTIONS_BACK, now, "speed instructions back");
      else spdlog::info("first speed instructions at t = {:.3f} s", time::ToSeconds(now));
      instructions_reported_ok_ = instructions_ok;
      instructions_seen_ = instructions_seen_ || instructions_ok;
    }
  }

  // A drive's own faults (docs/controller.md, "Drive faults"): an alarm when it starts to
  // report a fault (its EMCY's code); a drive that rebooted (a boot-up message after it was
  // seen) is held, disabled and braked, until its winch is asked to rest (instruction 0, or
  // none) while the drive answers: only then may it move again.
  void WatchDrive(std::size_t i, bool faulted, bool silent, bool instructions_ok, nanoseconds now) {
    const auto bit = static_cast<std::uint8_t>(1u << i);
    const can::DriveView& d = master_.drive(static_cast<int>(i) + 1);
    if (faulted && !(reported_drive_fault_ & bit))
      alarms_.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_DRIVE_FAULT, now,
                    "drive %zu (%s) reports a fault, EMCY 0x%04X: valve 0 V, disabled", i + 1, config::kCableNames[i],
                    static_cast<unsigned>(d.last_emcy.error_code));
    reported_drive_fault_ =
        static_cast<std::uint8_t>(faulted ? reported_drive_fault_ | bit : reported_drive_fault_ & ~bit);
    if (d.reboots != reboots_seen_[i]) {
      reboots_seen_[i] = d.reboots;
      held_ |= bit;
      alarms_.Raise(hil_SEVERITY_WARNING, hil_ALARM_DRIVE_RESTARTED, now,
                    "drive %zu (%s) rebooted: kept disabled and braked until its winch is asked to rest", i + 1,
                    config::kCableNames[i]);
    }
    const bool rest_asked = !instructions_ok || instr_.speed_m_per_min[i] == 0.0;
    if ((held_ & bit) && rest_asked && !silent && !faulted) {
      held_ = static_cast<std::uint8_t>(held_ & ~bit);
      spdlog::info("drive {} ({}): its winch asked to rest: released at t = {:.3f} s", i + 1, config::kCableNames[i],
                   time::ToSeconds(now));
    }
  }

  // What the ports took in and did not use (docs/icd.md, "Input accounting").
  void CountInputs() {
    const can::BusCounters b = bus_->counters();
    node::PortInputCounts& can = counters_.inputs[port_can_];
    can.foreign = b.foreign + foreign_ids_ + impostor_frames_ + step_frames_.counts().foreign;
    can.malformed = b.malformed + step_frames_.counts().malformed;
    can.extra = step_frames_.counts().extra;
    can.lost = b.kernel_dropped + b.dropped;
    node::PortInputCounts& instr = counters_.inputs[port_instr_];
    instr.malformed = r_instr_.reader().rejected();
    instr.extra = window_.refused();
  }
  // Frames from an unexpected source (docs/operating.md, "DDS Security", the CAN side): datagrams
  // the UDP link dropped for not coming from its peer, and frames of the ids only this node
  // sends (NMT, SYNC, RPDO1, its heartbeat: someone else commands the drives). An error alarm
  // for each health period in which more came.
  void WatchCanSources(nanoseconds t) {
    const std::uint64_t foreign = bus_->counters().foreign;
    if (foreign > alarmed_foreign_source_)
      alarms_.Raise(hil_SEVERITY_ERROR, hil_ALARM_CAN_FOREIGN_SOURCE, t,
                    "%llu CAN datagrams from another sender than the link's peer, dropped (%llu in all)",
                    static_cast<unsigned long long>(foreign - alarmed_foreign_source_),
                    static_cast<unsigned long long>(foreign));
    alarmed_foreign_source_ = foreign;
    if (impostor_frames_ > alarmed_impostor_)
      alarms_.Raise(hil_SEVERITY_ERROR, hil_ALARM_CAN_IMPOSTOR, t,
                    "%llu frames with the ids only this speed controller sends (NMT, SYNC, RPDO1) from another "
                    "sender on the bus, ignored (%llu in all)",
                    static_cast<unsigned long long>(impostor_frames_ - alarmed_impostor_),
                    static_cast<unsigned long long>(impostor_frames_));
    alarmed_impostor_ = impostor_frames_;
  }
  void PublishHealth(nanoseconds t) {
    WatchCanSources(t);
    CountInputs();
    counters_.rejected_samples = r_instr_.reader().rejected();
    node::HealthCounters c = counters_;
    c.messages_sent += alarms_.raised();
    node::AddOffLoopLosses(c, writer_thread_, &reader_thread_);
    health_.Publish(hil_NODE_RUNNING, stats_, overruns_, c, t, mono_.Now());
  }

  int RunRealTime() {
    node::StartRealTimeLoop(o_, writer_thread_, &reader_thread_);
    out_.Clear();
    master_.Start(mono_.Now().count(), out_);
    Send(out_);
    time::PeriodicSchedule sched(mono_, period_);
    nanoseconds last_instr = mono_.Now();
    node::HealthCadence health_due(time::FromSeconds(o_.health_period_s));
    spdlog::info("running in real time: SYNC and layer 3 every {} ms, law {}", period_.count() / 1e6, o_.law);
    while (!node::StopRequested()) {
      stats_.Record(sched.WaitNext());
      overruns_ = sched.Overruns();
      const nanoseconds now = mono_.Now();
      PumpCan(nanoseconds(0));
      out_.Clear();
      master_.Tick(now.count(), out_);
      Send(out_);
      // The drives answer the SYNC at once: wait up to half a period for their TPDO1s. Only a
      // TPDO1 taken after this SYNC went out answers it; the ones taken above came in since the
      // last cycle and answer an earlier SYNC (after a stall). Counting them would leave the
      // loop a cycle behind from that stall on (rt_commands_follow_feedback).
      const nanoseconds sync_sent = mono_.Now();
      const nanoseconds until = now + period_ / 2;
      while (!AllTpdosAt(sync_sent) && mono_.Now() < until && !node::StopRequested()) {
        if (TakeInstructions()) last_instr = now;  // one may come while the drives answer
        PumpCan(until - mono_.Now());
      }
      PumpCan(nanoseconds(0));
      if (TakeInstructions()) last_instr = now;
      const bool instr_ok = have_instr_ && now - last_instr <= time::FromSeconds(o_.instruction_timeout_s);
      Control(mono_.Now(), instr_ok, /*send=*/true);
      if (health_due.Due(now)) PublishHealth(now);
    }
    reader_thread_.Stop();
    writer_thread_.Stop();
    health_.Leave();
    spdlog::info("stopped; {} drive-cycles held their last command on late feedback", feedback_late_);
    return 0;
  }

  // Leaves no sample behind in an attached reader (its condition would keep the wait from
  // blocking): instructions are kept as the latest one. The bus is left alone: the frames after
  // the drives' TPDO1s are WaitForStepFrames' to take, at the next step's time.
  template <typename Ready>
  bool WaitFor(Ready ready, const char* what, std::int64_t step) {
    return node::WaitInStep(
        ws_, mono_, node::ParticipantWatchdog(o_), alarms_, nanoseconds(0), step, what, [this] { TakeInstructions(); },
        ready);
  }

  // Lockstep (docs/icd.md, "Lockstep"): the drives see every frame of step k at t_k+1, so this
  // node sends the SYNC of step k+1 at the end of step k (the first one on joining) and step k
  // begins when the drives' TPDO1s of t_k arrive. It reads no ticks: t_k = k * period.
  int RunLockstep() {
    // The frames sent on joining must find the simulator's bus open.
    spdlog::info("lockstep: waiting for the time master (hil-simulator) before joining");
    while (!lockstep_->WaitForCoordinator(std::chrono::milliseconds(200)))
      if (node::StopRequested()) return 0;
    // Health first: the node is up (hil-rig's readiness) while it waits for hil-master's prime.
    PublishHealth(nanoseconds(0));
    // Layer 2's instructions must reach this node from t = 0 (see hil-master's join).
    node::WaitForPrimeBeforeJoining(r_instr_.reader(), "hil/winch_speed_instructions", time::FromSeconds(o_.watchdog_s),
                                    [this] { PublishHealth(nanoseconds(0)); });
    out_.Clear();
    master_.Start(0, out_);
    master_.Tick(0, out_);  // SYNC of step 0 and the first heartbeat
    SendAndKeep(out_);
    // Paced by its SYNCs: the simulator takes the SYNC of step k+1, the last frame this node
    // sends in step k, for the done report of step k (docs/icd.md, "Lockstep").
    lockstep_->JoinPacedBySync(mono_.Now(), frames_sent_);
    spdlog::info("joined lockstep: SYNC and layer 3 every {} ms of simulated time, law {}", period_.count() / 1e6,
                 o_.law);
    node::HealthCadence health_due(time::FromSeconds(o_.health_period_s));
    health_due.Start(mono_.Now());
    for (std::int64_t k = 0;; ++k) {
      const nanoseconds now = time::StepTime(k, period_);
      last_ = now;
      if (!WaitForStepFrames(now, k)) break;
      // Layer 2's instruction of the previous step: hil-master computes step k while this
      // node does, so its output reaches layer 3 one period later, as between asynchronous
      // nodes in real time (docs/icd.md, "Lockstep").
      const nanoseconds lag = period_ * o_.instruction_lag;
      if (k >= o_.instruction_lag && !WaitFor([&] { return InstructionAt(now - lag) != nullptr; },
                                              "hil/winch_speed_instructions from hil-master", k))
        break;
      if (k >= o_.instruction_lag) {
        instr_ = *InstructionAt(now - lag);
        window_.Release((now - lag).count() / period_.count());
      }
      // The RPDO1s, then the SYNC (and heartbeat) of step k+1: one UDP datagram, one send.
      Control(now, true, /*send=*/false);
      master_.Tick((now + period_).count(), out_);
      SendAndKeep(out_);
      if (health_due.DueAtStep(k, period_, mono_.Now())) PublishHealth(now);
      // The SYNC above stands for the done report: the simulator integrates the plant (on its
      // own core) while this write goes out. hil-master waits for these states by their time.
      PublishStates();
    }
    health_.Leave();
    spdlog::info("stopped; {} drive-cycles held their last command on late feedback", feedback_late_);
    return 0;
  }

  // Publishes the winch states of the last Control().
  void PublishStates() {
    w_states_.Publish(states_out_, mono_.Now());
    ++counters_.messages_sent;
  }

  // Lockstep: reads the bus until the simulator's TIME of t_k closes the step's frames, and
  // takes the frames before it as t_k's (docs/icd.md, "Lockstep"): a drive that did not answer
  // the SYNC (stopped, faulted) simply has no TPDO1 of t_k. Frames of an earlier step (a copy
  // sent again) are dropped; a frame no master takes is counted and dropped. If the step's
  // frames do not come within kResendAfter, the last frames sent (this step's SYNC with them)
  // go again: a flood can make the kernel drop either side's datagrams, and the simulator
  // answers a SYNC it already has with its step's frames once more.
  bool WaitForStepFrames(nanoseconds now, std::int64_t k) {
    const nanoseconds start = mono_.Now();
    nanoseconds last_send = start;
    step_frames_.Await(now.count());
    can::CanFrame f;
    for (;;) {
      if (node::StopRequested()) return false;
      const nanoseconds wall = mono_.Now();
      if (wall - start > node::ParticipantWatchdog(o_)) {
        spdlog::error(
            "lockstep watchdog: step {} waited {} s for the drives' frames of t = {:.3f} s (CAN, from "
            "hil-simulator; {} sent again)",
            k, std::chrono::duration<double>(node::ParticipantWatchdog(o_)).count(), time::ToSeconds(now), resends_);
        alarms_.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_LOCKSTEP_STUCK, now,
                      "lockstep: step %lld stuck waiting for the drives' frames (TIME of t = %.3f s)",
                      static_cast<long long>(k), time::ToSeconds(now));
        std::exit(node::kExitWatchdog);
      }
      if (wall - last_send >= kResendAfter) {
        Send(last_batch_);
        ++resends_;
        last_send = wall;
      }
      if (!bus_->Receive(f, std::min<nanoseconds>(kResendAfter - (wall - last_send), std::chrono::milliseconds(50))))
        continue;
      if (can::TakenByDrives(f)) {  // this node's own ids: another sender on the bus
        ++impostor_frames_;
        continue;
      }
      if (step_frames_.Add(f) != can::StepFrames::Result::kComplete) continue;
      out_.Clear();
      for (const can::CanFrame& g : step_frames_.frames()) master_.OnFrame(g, now.count(), out_);
      Send(out_);  // the master's answers (an NMT start for a drive that booted or was stopped)
      return true;
    }
  }
  // Sends `out` and keeps it as the last batch (lockstep: sent again if the step's frames do not come).
  void SendAndKeep(const can::FrameOut& out) {
    Send(out);
    last_batch_ = out;
  }

  SpeedControllerOptions o_;
  config::Params p_;
  std::unique_ptr<can::CanBus> bus_;
  time::Clock& mono_;  ///< wall time (CLOCK_MONOTONIC in the nodes, handed in)
  dds::Participant part_;
  dds::WaitSet ws_;
  control::WinchSpeedLoop loop_;         ///< layer 3 of one winch
  control::WinchSupervisor supervisor_;  ///< runaway and stall of each winch
  std::array<control::WinchSupervisorState, can::kNumDrives> supervised_{};
  std::uint8_t reported_faulted_ = 0;                                   ///< bit i: winch i's fault alarmed
  std::uint8_t reported_drive_fault_ = 0;                               ///< bit i: drive i+1's fault alarmed
  std::uint8_t held_ = 0;                                               ///< bit i: drive i+1 rebooted, held
  std::uint8_t brake_failed_ = 0;                                       ///< bit i: winch i's brake does not hold
  std::array<std::uint32_t, can::kNumDrives> reboots_seen_{};           ///< DriveView::reboots taken
  std::array<control::WinchSpeedState, can::kNumDrives> loop_state_{};  ///< each drive's
  can::Master master_;
  dds::Topic<hil_WinchSpeedInstructions> t_instr_;
  dds::Topic<hil_WinchStates> t_states_;
  dds::QueuedReader<hil_WinchSpeedInstructions> r_instr_;
  dds::QueuedWriter<hil_WinchStates> w_states_;
  hil_WinchStates states_out_{};  ///< the last Control()'s winch states (lockstep: published after the done report)
  node::AlarmPublisher alarms_;
  node::HealthPublisher health_;
  std::optional<node::LockstepParticipant> lockstep_;
  /// Real time: writes the queued samples off the loop. Declared after the writers it drains.
  dds::WriterThread writer_thread_{mono_};
  /// Real time: takes the instructions off the loop. Declared after the reader it fills.
  dds::ReaderThread reader_thread_{part_};
  can::FrameOut out_;
  nanoseconds period_;
  hil_WinchSpeedInstructions instr_{};
  bool have_instr_ = false;
  /// Lockstep: the instructions by step, from the one the next step uses.
  node::StepWindow<hil_WinchSpeedInstructions, 4> window_{period_.count(), 1};
  nanoseconds last_{0};  ///< lockstep: time of the step being processed
  std::uint8_t reported_lost_ = 0;
  /// Each drive's TPDO1 arrival time the last cycle used (a cycle without a newer one holds).
  std::array<std::int64_t, can::kNumDrives> used_tpdo_ns_{};
  std::array<double, can::kNumDrives> last_valve_{};  ///< the last cycle's valve commands, V
  std::uint8_t last_enable_ = 0;                      ///< the last cycle's enabled drives
  std::uint64_t feedback_late_ = 0;                   ///< drive-cycles held on late feedback
  bool instructions_reported_ok_ = false;             ///< as last reported; none yet at the start
  bool instructions_seen_ = false;                    ///< an instruction has arrived since the start
  std::uint64_t frames_sent_ = 0;
  // Lockstep: the frames of the step under way (up to the simulator's TIME), the last batch
  // sent (for a resend), and what was not of this step or not the drives'.
  static constexpr nanoseconds kResendAfter{std::chrono::milliseconds(200)};
  can::StepFrames step_frames_;
  can::FrameOut last_batch_;
  std::uint64_t resends_ = 0, foreign_ids_ = 0;  ///< real time: frames of ids the master does not take
  std::uint64_t impostor_frames_ = 0;            ///< frames of the ids only this node sends, received
  std::uint64_t alarmed_foreign_source_ = 0, alarmed_impostor_ = 0;  ///< counts of the last alarms
  std::size_t port_can_ = 0, port_instr_ = 0;                        ///< counters_.inputs' ports
  time::LoopStats stats_;
  std::uint64_t overruns_ = 0;
  node::HealthCounters counters_;
};

}  // namespace

int RunSpeedController(const SpeedControllerOptions& o, const config::Params& p, time::Clock& wall) {
  can::OpenResult bus = can::OpenBus(o.can_uri);
  if (!bus.bus) throw config::ConfigError("--can: " + bus.error);
  SpeedControllerNode n(o, p, std::move(bus.bus), wall);
  return n.Run();
}

void AddSpeedControllerOptions(CLI::App& app, SpeedControllerOptions& o) {
  node::AddCommonOptions(app, o, "hil-speed-controller", true);
  app.add_option("--law", o.law, "speed law: arbfnn (ARBFNN-BSMC, the paper's) or pid (the baseline)")
      ->check(node::OneOf({"arbfnn", "pid"}))
      ->capture_default_str();
  app.add_option("--instruction-timeout", o.instruction_timeout_s,
                 "real time: instructions older than this are lost (valves 0 V), s")
      ->check(node::NumberIn(0.01, 10.0, "seconds in [0.01, 10]"))
      ->capture_default_str();
  app.add_option("--instruction-lag", o.instruction_lag,
                 "lockstep: layer 3 at step k uses layer 2's instruction of step k - lag (0: wait for this step's)")
      ->check(CLI::Range(0, 2))
      ->capture_default_str();
}

}  // namespace hil::speed
