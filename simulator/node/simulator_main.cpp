// hil-simulator: the real-time simulator. Steps the plant (platform, cables, eight hydraulic
// winches) and its sensors, plays the eight CANopen drives on CAN, and publishes what the
// controllers may see (hil/sensor_readings) and what only monitoring may see (hil/ground_truth).
// In lockstep mode it is the time master (interfaces/node/lockstep.hpp). It sees every frame on
// the bus (the drives' and the controller's), so it also measures the bus load
// (hil/can_bus_load, once per health period).
//
// Each drive brakes its winch whenever it is not enabled (not operational, master lost, or
// disabled by the controller): the drum is held and the valve closed to the holding flow, so a
// loaded winch does not creep out on a lost controller.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <optional>

#include "config/params_loader.hpp"
#include "config/scenario.hpp"
#include "interfaces/can/bus.hpp"
#include "interfaces/can/bus_load.hpp"
#include "interfaces/can/candump_log.hpp"
#include "interfaces/can/canopen.hpp"
#include "interfaces/can/lockstep_frames.hpp"
#include "interfaces/dds/dds.hpp"
#include "interfaces/node/can_thread.hpp"
#include "interfaces/node/health.hpp"
#include "interfaces/node/lockstep.hpp"
#include "interfaces/node/node.hpp"
#include "interfaces/platform/winch_units.hpp"
#include "interfaces/time/loop_stats.hpp"
#include "simulator/model/plant.hpp"
#include "simulator/model/sensors.hpp"

namespace {

using namespace hil;
using std::chrono::nanoseconds;
constexpr double kDeg = 180.0 / 3.14159265358979323846;

enum Token : dds_attach_t { kDone = 1 };
constexpr std::uint32_t kAlarmOutputFile = 61;  ///< the CAN log could not be written (docs/icd.md, "Alarms")

struct Options : node::NodeOptions {
  std::string scenario_path;
  std::vector<std::string> participants{"hil-master", "hil-speed-controller", "hil-monitor", "hil-rig"};
  double sensor_period_s = 0.1;  ///< layer 1's period: the depth meters and inclinometer feed only layer 1
  double truth_period_s = 0.1;
  double run_for_s = 0.0;
  std::string latency_out;
  std::string can_log;  ///< candump -l log of every frame the drives receive and send ("": none)
};

nanoseconds ToNs(double s) { return nanoseconds(std::llround(s * 1e9)); }

/// The eight drives, shared between the CAN receive thread (frames) and the plant loop. Every
/// frame they receive or send is counted for the bus load (TakeLoad).
class DriveBank {
 public:
  /// `deferred` (lockstep): frames are queued as they arrive and delivered to the drives at the
  /// start of the next step (Advance), so that a frame sent during step k acts at t_k+1 whatever
  /// the wall-clock order; otherwise (real time) each frame is handled on arrival. The load is a
  /// percentage of `bitrate_bps` (config can.bitrate_bps).
  DriveBank(can::CanBus& bus, const time::Clock& clock, bool deferred, double bitrate_bps)
      : bus_(bus), clock_(clock), deferred_(deferred), load_(bitrate_bps) {
    for (int i = 0; i < can::kNumDrives; ++i) {
      can::DriveNode::Config c;
      c.node_id = static_cast<std::uint8_t>(i + 1);
      drives_[static_cast<std::size_t>(i)].emplace(c);
    }
  }
  void PowerOn(std::int64_t now_ns) {
    std::lock_guard<std::mutex> l(m_);
    now_ns_ = now_ns;
    out_.Clear();
    for (auto& d : drives_) d->PowerOn(now_ns, out_);
    SendLocked();
  }
  /// The plant loop: time moves on; heartbeats; the latest measurements. Lockstep: first the
  /// frames of the last step (in arrival order, before the measurements change: a SYNC among
  /// them answers with the state at now_ns), then the heartbeats, then TIME(now_ns): the last
  /// frame of the step, after which the controllers' master takes the step's frames as in.
  void Advance(std::int64_t now_ns, const model::SensorReadings& s) {
    std::lock_guard<std::mutex> l(m_);
    now_ns_ = now_ns;
    out_.Clear();
    for (std::size_t i = 0; i < drives_.size(); ++i) drives_[i]->SetMeasurement(s.speed_rad_s[i], s.load_pressure_pa[i]);
    if (deferred_) {
      step_frames_n_ = 0;
      const int n = queue_.PopAll(batch_);
      for (int j = 0; j < n; ++j) {
        for (auto& d : drives_) d->OnFrame(batch_[static_cast<std::size_t>(j)], now_ns_, out_);
        if (out_.size() > can::FrameOut::kCapacity - 16) SendLocked(), out_.Clear();
      }
    }
    if (out_.size() > can::FrameOut::kCapacity - 16) SendLocked(), out_.Clear();
    for (auto& d : drives_) d->Tick(now_ns, out_);
    if (deferred_) {
      can::CanFrame t;
      if (can::Encode(can::TimeOfNs(now_ns), t) == can::Status::kOk) out_.Push(t);
    }
    SendLocked();
    ReportChangesLocked();
  }
  /// A frame from the bus (lockstep: the plant loop's DrainCan; real time: the receive thread).
  /// Lockstep: a frame no drive takes is counted and dropped; the others wait for the SYNC that
  /// closes the controller's step (by its counter: the SYNC of the next step), and go to the
  /// drives at the next step with it. A SYNC of the step already begun is the controller asking
  /// again (it did not get this step's frames): its frames are dropped and this step's frames
  /// are sent once more (ResendIfAsked).
  void OnFrame(const can::CanFrame& f) {
    std::lock_guard<std::mutex> l(m_);
    if (deferred_) {
      const can::SyncGroups::Result r = groups_.Add(f);
      if (r == can::SyncGroups::Result::kDropped && !can::TakenByDrives(f)) return;  // from outside: counted
      LogLocked(f);
      load_.Add(f);
      ++processed_;
      if (r == can::SyncGroups::Result::kStepClosed)
        for (const can::CanFrame& g : groups_.TakeClosed()) queue_.Push(g);  // a full queue counts the drop
      if (r == can::SyncGroups::Result::kResendAsked) resend_asked_ = true;
      return;
    }
    if (!can::TakenByDrives(f)) ++foreign_ids_;  // the drives' decoders ignore it; the log keeps the bus
    LogLocked(f);
    load_.Add(f);  // every frame on the bus, whether a drive takes it or not
    out_.Clear();
    for (auto& d : drives_) d->OnFrame(f, now_ns_, out_);
    // The probe's two ends of a cycle: the TPDO1s leave (wall time just before their send;
    // CLOCK_REALTIME, the clock of the frames' kernel receive stamps) and drive 1's next RPDO1
    // arrives (its kernel receive stamp), and, as measured before 2026-12-14, the same from
    // after the send to when this thread takes the RPDO1 (monotonic).
    const bool probe = latency_capacity_ > 0;
    if (probe && f.id == can::kCobSync) tpdo_left_wall_ns_ = wall_.Now().count();
    SendLocked();
    if (probe) {
      if (f.id == can::kCobSync) tpdo_sent_ = clock_.Now();
      else if (f.id == can::kCobRpdo1 + 1 && tpdo_sent_.count() > 0 && latencies_.size() < latency_capacity_) {
        latencies_.push_back((clock_.Now() - tpdo_sent_).count());
        arrivals_.push_back(f.stamp_ns - tpdo_left_wall_ns_);
        tpdo_sent_ = nanoseconds(0);
      }
    }
    ++processed_;
  }
  /// Lockstep: sends this step's frames once more if the controller asked for them (a SYNC of
  /// the step already begun came in); true if it did.
  bool ResendIfAsked() {
    std::lock_guard<std::mutex> l(m_);
    if (!resend_asked_) return false;
    resend_asked_ = false;
    const std::size_t n = bus_.SendBatch(std::span<const can::CanFrame>(step_frames_.data(), step_frames_n_));
    for (std::size_t i = 0; i < n; ++i) load_.Add(step_frames_[i]);
    ++resends_;
    return true;
  }
  /// Valve voltages the drives apply and which winches they brake.
  void Outputs(std::array<double, 8>& valve, std::array<bool, 8>& brake) {
    std::lock_guard<std::mutex> l(m_);
    for (std::size_t i = 0; i < drives_.size(); ++i) {
      valve[i] = drives_[i]->valve_command();
      brake[i] = (drives_[i]->status_word() & can::kStatusEnabled) == 0;
    }
  }
  /// The frames received and sent since the last call, as the load of a window `window_ns` long.
  can::BusLoad TakeLoad(std::int64_t window_ns) {
    std::lock_guard<std::mutex> l(m_);
    return load_.Take(window_ns);
  }
  /// Frames lost because the lockstep queue was full, or because more of them came than a
  /// step's without a SYNC.
  std::uint64_t dropped() const { return queue_.dropped(); }
  /// Frames with an id no drive takes (not the controller's: from outside the rig), dropped.
  std::uint64_t foreign_ids() const {
    std::lock_guard<std::mutex> l(m_);
    return foreign_ids_ + groups_.counts().foreign;
  }
  /// Lockstep: frames of no step the drives wait for (a step the controller sent again, a
  /// SYNC of no step), dropped.
  std::uint64_t extra_frames() const {
    std::lock_guard<std::mutex> l(m_);
    return groups_.counts().extra;
  }
  std::uint64_t resends() const {
    std::lock_guard<std::mutex> l(m_);
    return resends_;
  }
  std::uint64_t processed() const {
    std::lock_guard<std::mutex> l(m_);
    return processed_;
  }
  std::uint64_t sent() const {
    std::lock_guard<std::mutex> l(m_);
    return sent_;
  }
  /// Lockstep: the latest step whose SYNC (by its counter) the drives have received, -1 for
  /// none, for a participant paced by its SYNCs.
  std::int64_t synced_step() const {
    std::lock_guard<std::mutex> l(m_);
    return groups_.synced_step();
  }
  /// Logs every frame the drives receive and send to `path` in candump's -l format, stamped
  /// with the plant's time (simulated in lockstep). Throws node::ConfigurationError naming the path.
  void EnableLog(const std::string& path) {
    std::lock_guard<std::mutex> l(m_);
    std::string error;
    if (!log_.Open(path, error)) throw node::ConfigurationError("--can-log: " + error);
  }
  /// Closes the log (flushes what is buffered); the first write failure since it was opened
  /// ("" if none: a full disk, say, names the file and the reason).
  std::string CloseLog() {
    std::lock_guard<std::mutex> l(m_);
    log_.Close();
    return log_.error();
  }
  /// The log's first write failure so far ("" if none).
  std::string LogError() const {
    std::lock_guard<std::mutex> l(m_);
    return log_.error();
  }
  /// Records feedback-to-command latencies (TPDO1 sent at SYNC to the next RPDO1 of drive 1).
  void EnableLatencyProbe(std::size_t capacity) {
    std::lock_guard<std::mutex> l(m_);
    latencies_.reserve(capacity);
    arrivals_.reserve(capacity);
    latency_capacity_ = capacity;
  }
  /// From after the TPDO1s' send to when the receive thread took the RPDO1, ns, per cycle.
  std::vector<std::int64_t> Latencies() const {
    std::lock_guard<std::mutex> l(m_);
    return latencies_;
  }
  /// From just before the TPDO1s' send to the RPDO1's kernel receive stamp, ns, per cycle.
  std::vector<std::int64_t> Arrivals() const {
    std::lock_guard<std::mutex> l(m_);
    return arrivals_;
  }
 private:
  void SendLocked() {
    if (out_.size() == 0) return;
    const std::size_t n = bus_.SendBatch(std::span<const can::CanFrame>(out_.begin(), out_.end()));
    sent_ += n;
    // Only what went out loads the bus. SendBatch sends in order and says how many: a frame given
    // up in between (ENOBUFS, rare) is miscounted as the last one, and the frames of one batch
    // are all TPDO1s or all heartbeats, so the bits are right.
    for (std::size_t i = 0; i < n && i < static_cast<std::size_t>(out_.size()); ++i)
      load_.Add(out_[static_cast<int>(i)]);
    for (const can::CanFrame& f : out_) LogLocked(f);
    // Lockstep: the step's frames, kept in case the controller asks for them again.
    if (deferred_)
      for (const can::CanFrame& f : out_)
        if (step_frames_n_ < step_frames_.size()) step_frames_[step_frames_n_++] = f;
  }

  // The CAN log: the frame at the drives' time; flushed every second of it, so that a killed
  // simulator leaves all but about its last second on disk.
  void LogLocked(const can::CanFrame& f) {
    if (!log_.is_open()) return;
    can::CanFrame g = f;
    g.stamp_ns = now_ns_;
    bool ok = log_.Write(g, kLogIface);
    if (ok && now_ns_ - log_flushed_ns_ >= kLogFlushNs) {
      ok = log_.Flush();
      log_flushed_ns_ = now_ns_;
    }
    if (!ok && !log_.error().empty()) log_.Close();  // the log ends at its last whole line; the plant goes on
  }
  static constexpr const char* kLogIface = "vcan0";  ///< the interface canplayer replays onto by default
  static constexpr std::int64_t kLogFlushNs = 1'000'000'000;
  // Logs a drive's master-lost and brake transitions (with the simulated time).
  void ReportChangesLocked() {
    for (std::size_t i = 0; i < drives_.size(); ++i) {
      const bool lost = drives_[i]->master_lost();
      if (lost && !lost_[i])
        spdlog::warn("drive {}: master heartbeat lost at t = {:.3f} s, {:.3f} s after it was last heard: "
                     "valve {:.3f} V, brake on", i + 1, static_cast<double>(now_ns_) * 1e-9,
                     static_cast<double>(now_ns_ - drives_[i]->master_last_heard_ns()) * 1e-9,
                     drives_[i]->valve_command());
      lost_[i] = lost;
    }
  }

  can::CanBus& bus_;
  const time::Clock& clock_;
  bool deferred_;
  node::FrameQueue queue_;
  std::array<can::CanFrame, node::FrameQueue::kCapacity> batch_{};
  mutable std::mutex m_;
  can::CandumpLogger log_;
  std::int64_t log_flushed_ns_ = 0;
  std::array<std::optional<can::DriveNode>, can::kNumDrives> drives_;
  std::array<bool, can::kNumDrives> lost_{};
  can::FrameOut out_;
  can::BusLoadMeter load_;
  std::int64_t now_ns_ = 0;
  std::uint64_t processed_ = 0, sent_ = 0;
  // Lockstep: the controller's frames by step (closed by its SYNCs), this step's frames (for a
  // resend), and frames no drive takes (real time; lockstep: SyncGroups counts them).
  can::SyncGroups groups_;
  std::array<can::CanFrame, can::kMaxStepFrames> step_frames_{};
  std::size_t step_frames_n_ = 0;
  bool resend_asked_ = false;
  std::uint64_t foreign_ids_ = 0, resends_ = 0;
  std::size_t latency_capacity_ = 0;
  std::vector<std::int64_t> latencies_;
  std::vector<std::int64_t> arrivals_;
  nanoseconds tpdo_sent_{0};
  std::int64_t tpdo_left_wall_ns_ = 0;
  time::WallClock wall_;  // the probe's: frames are stamped in CLOCK_REALTIME
};

class SimulatorNode {
 public:
  SimulatorNode(const Options& o, const config::Params& p, const config::Scenario& sc,
                std::unique_ptr<can::CanBus> bus)
      : o_(o),
        p_(p),
        plant_(p, model::ValveModel::kNonlinear),
        sensors_(p.sensors, sc.seed),
        bus_(std::move(bus)),
        part_(o.dds),
        ws_(part_),
        t_sensors_(part_), t_truth_(part_), t_alarm_(part_), t_load_(part_),
        w_sensors_(part_, t_sensors_, dds::Qos(dds::TopicKind::kStreamReliable)),
        w_truth_(part_, t_truth_, dds::Qos(dds::TopicKind::kStreamReliable)),
        w_alarm_(part_, t_alarm_),
        w_load_(part_, t_load_),  // status QoS, like hil/node_health
        health_(part_, o.name, hil_ROLE_SIMULATOR, ToNs(p.rates.plant_step_s)),
        drives_(*bus_, mono_, o.mode == node::Mode::kLockstep, p.can.bitrate_bps),
        dt_(ToNs(p.rates.plant_step_s)),
        sync_period_(ToNs(p.rates.speed_period_s)) {
    port_can_ = counters_.inputs.AddPort("can " + bus_->uri());
    if (o.mode == node::Mode::kLockstep) port_done_ = counters_.inputs.AddPort("hil/lockstep_done");
    std::strncpy(load_.node_name, o.name.c_str(), sizeof(load_.node_name) - 1);
    std::strncpy(load_.bus, bus_->uri().c_str(), sizeof(load_.bus) - 1);  // a longer URI is cut
    load_.bitrate_bps = p.can.bitrate_bps;
    load_errors_ = TransportErrors();
    x_ = plant_.Equilibrium({sc.initial_depth_m, sc.initial_heel_deg / kDeg, sc.initial_trim_deg / kDeg});
    for (const config::WinchUncertainty& u : sc.uncertainties) {
      model::CompoundUncertainty cu;
      cu.lambda1 = {u.lambda1.regular, u.lambda1.sudden, u.lambda1.offset};
      cu.lambda2 = {u.lambda2.regular, u.lambda2.sudden, u.lambda2.offset};
      cu.sudden_start_s = u.sudden_start_s;
      cu.sudden_duration_s = u.sudden_duration_s;
      cu.offset_start_s = u.offset_start_s;
      plant_.SetUncertainty(static_cast<std::size_t>(u.winch), cu);
    }
    hold_ = plant_.HoldingInput(x_);
    sample_ = sensors_.Sample(plant_, x_);
    if (o.mode == node::Mode::kLockstep) {
      coordinator_.emplace(part_, ws_, kDone, o.participants, sync_period_);
      // The readers of the plant's outputs join once these have reached them (docs/icd.md).
      w_sensors_.WritePrime();
      w_truth_.WritePrime();
    }
    // Real time: frames are handled on a receive thread as they arrive (a SYNC is answered at
    // once). Lockstep: the plant loop reads the bus itself while it waits (no thread hand-off).
    if (!o.can_log.empty()) drives_.EnableLog(o.can_log);
    if (o.mode == node::Mode::kRealTime) {
      rx_.emplace(*bus_, [this](const can::CanFrame& f) { drives_.OnFrame(f); });
      // The plant loop queues its samples; Cyclone's write (which allocates for the ground
      // truth, the health and the bus load) runs on the writer thread.
      w_sensors_.OffloadTo(writer_thread_);
      w_truth_.OffloadTo(writer_thread_);
      w_alarm_.OffloadTo(writer_thread_);
      w_load_.OffloadTo(writer_thread_);
      health_.OffloadTo(writer_thread_);
    }
    spdlog::info("plant at rest at {:.2f} m, heel {:.3f} deg, trim {:.3f} deg; {} uncertain winches; CAN {}",
                 sc.initial_depth_m, sc.initial_heel_deg, sc.initial_trim_deg, sc.uncertainties.size(), bus_->uri());
  }

  int Run() { return o_.mode == node::Mode::kLockstep ? RunLockstep() : RunRealTime(); }

 private:
  // One plant step of dt with the drives' outputs; a braked winch is held.
  bool StepPlant(double t) {
    std::array<double, 8> valve{};
    std::array<bool, 8> brake{};
    drives_.Outputs(valve, brake);
    model::PlantInput in;
    for (std::size_t i = 0; i < 8; ++i) {
      if (brake[i] && !braked_[i]) hold_.valve_v[i] = plant_.HoldingInput(x_).valve_v[i];
      in.valve_v[i] = brake[i] ? hold_.valve_v[i] : valve[i];
      braked_[i] = brake[i];
    }
    const model::PlantStatus st = plant_.Step(in, x_, t, time::ToSeconds(dt_));
    for (std::size_t i = 0; i < 8; ++i)
      if (brake[i]) x_.winch[i].speed_rad_s = 0.0;
    if (st == model::PlantStatus::kDiverged) {
      Alarm(hil_SEVERITY_CRITICAL, 99, nanoseconds(0), "the plant diverged at t = %.3f s", t);
      return false;
    }
    return true;
  }

  void PublishSensors(nanoseconds sample_time) {
    hil_SensorReadings s{};
    s.sample_time_ns = sample_time.count();
    for (int i = 0; i < 4; ++i) s.depth_m[i] = sample_.depth_m[static_cast<std::size_t>(i)];
    s.heel_rad = sample_.heel_rad;
    s.trim_rad = sample_.trim_rad;
    s.out_of_range_flags = sample_.out_of_range;
    w_sensors_.Publish(s, mono_.Now());
    ++counters_.messages_sent;
  }
  void PublishTruth(nanoseconds sample_time) {
    const model::PlantTruth tr = plant_.Observe(x_);
    hil_GroundTruth g{};
    g.sample_time_ns = sample_time.count();
    g.depth_m = x_.pose.depth_m;
    g.heel_rad = x_.pose.heel_rad;
    g.trim_rad = x_.pose.trim_rad;
    g.depth_rate_m_per_s = x_.rate.depth_m_s;
    g.heel_rate_rad_per_s = x_.rate.heel_rad_s;
    g.trim_rate_rad_per_s = x_.rate.trim_rad_s;
    for (std::size_t i = 0; i < 8; ++i) {
      g.cable_tension_n[i] = tr.tension_n[i];
      g.cable_length_m[i] = tr.length_m[i];
      g.winch_speed_m_per_min[i] = model::RadPerSecToMPerMin(x_.winch[i].speed_rad_s, p_.winch);
      g.load_pressure_pa[i] = tr.load_pressure_pa[i];
    }
    w_truth_.Publish(g, mono_.Now());
    ++counters_.messages_sent;
  }
  template <typename... A>
  void Alarm(hil_Severity sev, std::uint32_t code, nanoseconds t, const char* fmt, A... a) {
    hil_Alarm al{};
    al.sample_time_ns = t.count();
    al.severity = sev;
    std::strncpy(al.source, o_.name.c_str(), sizeof(al.source) - 1);
    al.code = code;
    std::snprintf(al.text, sizeof(al.text), fmt, a...);
    w_alarm_.Publish(al, mono_.Now());
    spdlog::warn("alarm {}: {}", code, al.text);
  }
  // The CAN log could not be written (a full disk): a critical alarm once (the run fails),
  // and the node exits with kExitOutputError.
  void CheckLog(nanoseconds t, const std::string& error) {
    if (error.empty()) return;
    output_failed_ = true;
    if (log_alarmed_) return;
    log_alarmed_ = true;
    Alarm(hil_SEVERITY_CRITICAL, kAlarmOutputFile, t, "%s", error.c_str());
  }
  // What the ports took in and did not use (docs/icd.md, "Input accounting").
  void CountInputs() {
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
  void PublishHealth(nanoseconds t) {
    CheckLog(t, drives_.LogError());
    CountInputs();
    counters_.errors = TransportErrors() + writer_thread_.errors() + writer_thread_.dropped();
    counters_.messages_received = drives_.processed();
    health_.Publish(hil_NODE_RUNNING, stats_, overruns_, counters_, t, mono_.Now());
    PublishBusLoad(t);
  }
  // Errors of the bus (error frames, failed sends, malformed datagrams) and frames the lockstep
  // queue dropped, since the start.
  std::uint64_t TransportErrors() const { return bus_->counters().errors + drives_.dropped(); }
  // hil/can_bus_load: the window from the last sample (or the start of the rig's time base) to
  // `t`. A window shorter than one SYNC period holds no whole cycle of the traffic (the first
  // health sample, at power-on; a repeated t = 0 in lockstep): it is not published, and its
  // frames count in the next one.
  void PublishBusLoad(nanoseconds t) {
    const std::int64_t window = t.count() - load_start_ns_;
    if (window < sync_period_.count()) return;
    const can::BusLoad l = drives_.TakeLoad(window);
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
  void Leave() {
    CheckLog(nanoseconds(0), drives_.CloseLog());
    writer_thread_.Stop();  // real time: what is queued goes out before the instances leave
    health_.Leave();
    w_load_.writer().Dispose(load_);
  }

  int RunLockstep() {
    const std::int64_t sub = sync_period_ / dt_;
    const std::int64_t sensor_every = std::max<std::int64_t>(1, std::llround(o_.sensor_period_s * 1e9 / sync_period_.count()));
    const std::int64_t truth_every = std::max<std::int64_t>(1, std::llround(o_.truth_period_s * 1e9 / sync_period_.count()));
    const std::int64_t health_every = std::max<std::int64_t>(1, std::llround(o_.health_period_s * 1e9 / sync_period_.count()));
    nanoseconds next_health_wall = mono_.Now() + ToNs(o_.health_period_s);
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
      if (mono_.Now() - wait_start > ToNs(o_.watchdog_s * 6)) return Stuck(-1);
      WaitForDoneOrFrames(-1);
    }
    // The drives power on (boot-up messages) only now that every participant has joined, so
    // the speed controller's socket is open and it always sees them: powered on before, whether
    // the boot-ups reached it depended on which process started first, and so did can.log (the
    // CANopen master answers a boot-up with an NMT start of that node).
    drives_.PowerOn(0);
    spdlog::info("every participant joined: stepping");
    for (std::int64_t k = 0;; ++k) {
      const nanoseconds t(k * sync_period_.count());
      sample_ = sensors_.Sample(plant_, x_);
      drives_.Advance(t.count(), sample_);
      if (k % sensor_every == 0) PublishSensors(t);
      if (k % truth_every == 0) PublishTruth(t);
      // Every health period of simulated time, and at least every one of wall time: a slow
      // lockstep run (a VM) must not look like a node that stopped to hil-monitor.
      if (k % health_every == 0 || mono_.Now() >= next_health_wall) {
        PublishHealth(t);
        next_health_wall = mono_.Now() + ToNs(o_.health_period_s);
      }
      coordinator_->PublishTick(k, mono_.Now());
      wait_start = mono_.Now();
      for (;;) {
        DrainCan();
        if (coordinator_->StepComplete(k, drives_.processed(), drives_.synced_step())) break;
        if (node::StopRequested()) {
          spdlog::info("stopped at step {} (t = {:.3f} s)", k, time::ToSeconds(t));
          return Stop();
        }
        if (mono_.Now() - wait_start > ToNs(o_.watchdog_s)) return Stuck(k);
        WaitForDoneOrFrames(k);
      }
      for (std::int64_t j = 0; j < sub; ++j)
        if (!StepPlant(time::ToSeconds(t + j * dt_))) return 1;
      if (k % 12000 == 0)
        spdlog::debug("t = {:.0f} s: depth {:.3f} m, heel {:.3f} deg, trim {:.3f} deg", time::ToSeconds(t),
                      x_.pose.depth_m, x_.pose.heel_rad * kDeg, x_.pose.trim_rad * kDeg);
    }
  }

  // Lockstep: every frame now readable goes to the drives' queue (delivered at the next step);
  // a controller that asked again for this step's frames gets them.
  void DrainCan() {
    can::CanFrame f;
    while (bus_->Receive(f, nanoseconds(0))) drives_.OnFrame(f);
    drives_.ResendIfAsked();
  }
  // Blocks on what step k still lacks: a done report (DDS), or, when every participant that
  // reports is done, frames (the CAN socket): those they sent before their report, normally in
  // by the time it arrives, and the SYNC of a participant paced by it (the speed controller).
  void WaitForDoneOrFrames(std::int64_t k) {
    if (coordinator_->WaitsOnBus(k, drives_.processed(), drives_.synced_step())) {
      can::CanFrame f;
      if (bus_->Receive(f, std::chrono::milliseconds(50))) drives_.OnFrame(f);
      drives_.ResendIfAsked();
    } else {
      ws_.Wait(std::chrono::milliseconds(50));
    }
  }

  int Stuck(std::int64_t k) {
    const std::string who = coordinator_->Waiting(k, drives_.processed(), drives_.synced_step());
    spdlog::error("lockstep watchdog: step {} waited more than {} s for: {}", k, o_.watchdog_s, who);
    Alarm(hil_SEVERITY_CRITICAL, 90, nanoseconds(std::max<std::int64_t>(0, k) * sync_period_.count()),
          "lockstep: step %lld stuck, waiting for %s", static_cast<long long>(k), who.c_str());
    Leave();
    return 3;
  }
  int Stop() {
    Leave();
    spdlog::info("stopped");
    return output_failed_ ? node::kExitOutputError : node::kExitOk;
  }

  int RunRealTime() {
    const time::RealTimeResult rt = node::RealTimeStatus();
    const std::int64_t sensor_every = std::max<std::int64_t>(1, std::llround(o_.sensor_period_s / p_.rates.plant_step_s));
    const std::int64_t truth_every = std::max<std::int64_t>(1, std::llround(o_.truth_period_s / p_.rates.plant_step_s));
    // Raw latencies for the benchmark: room for --run-for, or 10 minutes, allocated up front.
    const double record_s = o_.run_for_s > 0 ? o_.run_for_s : 600.0;
    const std::size_t cap = static_cast<std::size_t>(record_s / p_.rates.plant_step_s) + 16;
    std::vector<std::int64_t> wakeups, work;
    if (!o_.latency_out.empty()) {
      wakeups.reserve(cap);
      work.reserve(cap);
      drives_.EnableLatencyProbe(cap / 5 + 16);
    }
    node::StartWriterThread(writer_thread_, o_);
    node::RaiseToLoopPriority();
    load_start_ns_ = mono_.Now().count();  // the bus-load window starts with the drives' boot-up
    drives_.PowerOn(load_start_ns_);
    time::PeriodicSchedule sched(mono_, dt_);
    const nanoseconds start = sched.NextDeadline();
    nanoseconds next_health = start;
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
      const double t = static_cast<double>(k) * time::ToSeconds(dt_);
      if (!StepPlant(t)) return 1;
      sample_ = sensors_.Sample(plant_, x_);
      drives_.Advance(now.count(), sample_);
      if (k % sensor_every == 0) PublishSensors(now);
      if (k % truth_every == 0) PublishTruth(now);
      if (now >= next_health) {
        PublishHealth(now);
        next_health = now + ToNs(o_.health_period_s);
      }
      if (o_.run_for_s > 0 && now - start >= ToNs(o_.run_for_s)) break;
    }
    spdlog::info("stopped after {} steps: wake-up latency mean {} us, p99 <= {} us, max {} us, {} overruns",
                 k, total_.Mean().count() / 1e3, total_.Quantile(0.99).count() / 1e3, total_.Max().count() / 1e3,
                 sched.Overruns());
    if (!o_.latency_out.empty()) WriteLatencies(wakeups, work, sched, rt);
    return Stop();
  }

  void WriteLatencies(std::vector<std::int64_t> wake, std::vector<std::int64_t> work, const time::PeriodicSchedule& sched,
                      const time::RealTimeResult& rt) {
    {  // in time order (before the quantiles sort them), one wake-up per line, ns
      std::ofstream raw(o_.latency_out + ".wakeups.txt");
      for (std::int64_t v : wake) raw << v << "\n";
    }
    std::vector<std::int64_t> fb = drives_.Latencies();
    std::vector<std::int64_t> arr = drives_.Arrivals();
    {  // the same for the feedback-to-command latencies, one cycle per line, ns
      std::ofstream raw(o_.latency_out + ".feedback.txt");
      for (std::int64_t v : fb) raw << v << "\n";
      std::ofstream raw_arrival(o_.latency_out + ".feedback_arrival.txt");
      for (std::int64_t v : arr) raw_arrival << v << "\n";
    }
    // One distribution: its count, quantiles and extremes (sorts `v`), ns.
    const auto distribution = [](std::vector<std::int64_t>& v) {
      std::sort(v.begin(), v.end());
      const auto q = [&v](double p) -> double {
        return v.empty() ? 0.0 : static_cast<double>(v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))]);
      };
      return nlohmann::json{{"count", v.size()}, {"p50", q(0.5)}, {"p90", q(0.9)}, {"p99", q(0.99)}, {"p999", q(0.999)},
                            {"min", v.empty() ? 0.0 : static_cast<double>(v.front())},
                            {"max", v.empty() ? 0.0 : static_cast<double>(v.back())}};
    };
    nlohmann::json j;
    j["wakeup_ns"] = distribution(wake);
    j["feedback_to_command_ns"] = distribution(fb);
    // Negative: a command that reached this host before the feedback left (sent on older feedback).
    j["feedback_to_command_arrival_ns"] = distribution(arr);
    // Each cycle's own work (wake-up to the next wait): the share of the overruns the loop made.
    j["work_ns"] = distribution(work);
    j["overruns"] = sched.Overruns();
    j["work_overruns"] = sched.WorkOverruns();
    j["sched_fifo"] = rt.fifo;
    j["mlockall"] = rt.locked;
    j["resident_bytes"] = node::ResidentBytes();
    std::ofstream f(o_.latency_out);
    f << j.dump(2) << "\n";
    spdlog::info("latencies written to {}", o_.latency_out);
  }

  Options o_;
  config::Params p_;
  time::MonotonicClock mono_;
  model::Plant plant_;
  model::Sensors sensors_;
  model::PlantState x_;
  model::PlantInput hold_{};
  std::array<bool, 8> braked_{};
  model::SensorReadings sample_{};
  std::unique_ptr<can::CanBus> bus_;
  dds::Participant part_;
  dds::WaitSet ws_;
  dds::Topic<hil_SensorReadings> t_sensors_;
  dds::Topic<hil_GroundTruth> t_truth_;
  dds::Topic<hil_Alarm> t_alarm_;
  dds::Topic<hil_CanBusLoad> t_load_;
  dds::QueuedWriter<hil_SensorReadings> w_sensors_;
  dds::QueuedWriter<hil_GroundTruth> w_truth_;
  dds::QueuedWriter<hil_Alarm> w_alarm_;
  dds::QueuedWriter<hil_CanBusLoad> w_load_;
  hil_CanBusLoad load_{};                ///< the node's instance; the counts of each window
  std::int64_t load_start_ns_ = 0;       ///< start of the bus-load window (lockstep: simulated 0)
  std::uint64_t load_errors_ = 0;        ///< TransportErrors() at that start
  node::HealthPublisher health_;
  DriveBank drives_;
  std::optional<node::LockstepCoordinator> coordinator_;
  /// Real time: writes the queued samples off the loop. Declared after the writers it drains.
  dds::WriterThread writer_thread_{mono_};
  nanoseconds dt_, sync_period_;
  time::LoopStats stats_, total_;
  std::uint64_t overruns_ = 0;
  node::HealthCounters counters_;
  bool output_failed_ = false, log_alarmed_ = false;  ///< the CAN log could not be written
  std::size_t port_can_ = 0, port_done_ = 0;          ///< counters_.inputs' ports
  std::optional<node::CanReceiveThread> rx_;  // last: stopped first
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-simulator: the plant, its sensors and the eight CANopen drives (lockstep time master)", "hil-simulator"};
  Options o;
  node::AddCommonOptions(app, o, "hil-simulator", true);
  app.add_option("--scenario", o.scenario_path, "scenario file: initial state, seed, uncertainties (default: built in)")
      ->check(CLI::ExistingFile);
  app.add_option("--participants", o.participants, "lockstep: the node names to wait for each step")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--sensor-period", o.sensor_period_s, "hil/sensor_readings period, s")
      ->check(node::NumberIn(0.001, 1.0, "seconds in [0.001, 1]"))->capture_default_str();
  app.add_option("--truth-period", o.truth_period_s, "hil/ground_truth period, s")
      ->check(node::NumberIn(0.001, 1.0, "seconds in [0.001, 1]"))->capture_default_str();
  app.add_option("--run-for", o.run_for_s, "real time: stop after this many seconds (0: until SIGTERM)")
      ->check(node::NumberIn(0.0, 86400.0, "seconds in [0, 86400]"))->capture_default_str();
  app.add_option("--can-log", o.can_log, "log every CAN frame of the drives here (candump -l format, canplayer replays it)");
  app.add_option("--latency-out", o.latency_out, "real time: write wake-up and feedback-to-command latencies (JSON) here at exit");
  return node::RunMain(app, argc, argv, [&] {
    node::ValidateCommonOptions(o);
    node::SetUpLogging(o);
    node::EnterRealTime(o);
    node::InstallStopHandlers();
    const config::Params p = o.params_path.empty() ? config::DefaultParams() : config::LoadParams(o.params_path);
    const config::Criteria crit = config::DefaultCriteria(p);
    const config::Scenario sc = config::LoadScenarioOrDefault(o.scenario_path, crit);
    if (o.mode == node::Mode::kLockstep && o.participants.empty())
      throw node::ConfigurationError("--participants: empty; expected the lockstep participants' node names");
    can::OpenResult bus = can::OpenBus(o.can_uri);
    if (!bus.bus) throw node::ConfigurationError("--can: " + bus.error);
    SimulatorNode n(o, p, sc, std::move(bus.bus));
    return n.Run();
  });
}
