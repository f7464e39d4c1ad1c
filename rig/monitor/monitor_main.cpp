// hil-monitor: the simulation monitoring center. Subscribes to every topic, shows a live status
// line, evaluates Section II.E's requirements as the run goes (RequirementsMonitor) and publishes
// the verdict on hil/verdict for hil-rig; raises alarms for a node that stops publishing its
// health and for a loop that overruns. In lockstep it takes part at every ground-truth sample,
// so the verdict is the same in every run of a scenario.
// It also serves the web panel (rig/web): the live view to every browser, and the operators'
// commands, checked (rig/web/panel_protocol.hpp), to hil-master on hil/mission_command.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <stdexcept>
#include <sys/stat.h>

#include "config/params_loader.hpp"
#include "config/scenario.hpp"
#include "interfaces/dds/dds.hpp"
#include "interfaces/node/health.hpp"
#include "interfaces/node/lockstep.hpp"
#include "interfaces/node/node.hpp"
#include "interfaces/node/step_window.hpp"
#include "rig/monitor/requirements.hpp"
#include "rig/monitor/verdict_channel.hpp"
#include "rig/record/topic_recorder.hpp"
#include "rig/web/panel_protocol.hpp"
#include "rig/web/panel_server.hpp"

namespace {

using namespace hil;
using std::chrono::nanoseconds;
constexpr double kDeg = 180.0 / 3.14159265358979323846;

enum Token : dds_attach_t { kTruth = 1, kStatus, kAlarm, kHealth, kAck };

/// Alarm codes of hil-monitor (docs/icd.md, "Alarms").
constexpr std::uint32_t kAlarmOutputFile = 60;     ///< the recording or the series could not be written
constexpr std::uint32_t kAlarmForeignVerdict = 53;  ///< hil/verdict from another participant (ignored)

/// Only the samples of other participants: hil/verdict as someone else writes it.
dds::Qos ForeignOnly(dds::Qos q) {
  dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_PARTICIPANT);
  return q;
}

struct Options : node::NodeOptions {
  std::string scenario_path;
  double truth_period_s = 0.1;
  double status_period_s = 5.0;
  double node_timeout_s = 3.0;
  std::string record_path;  ///< MCAP recording of every topic ("" : none)
  std::string series_path;  ///< CSV time series for the run report ("" : none)
  // The web panel (docs/operating.md, "The panel").
  bool panel = true;
  std::string http_address = "127.0.0.1";
  int http_port = 8080;                ///< 0: any free port
  std::string web_root = HIL_WEB_ROOT;
  std::string token;                   ///< "" : a random one, printed at start
  std::vector<std::string> allowed_origins;
  std::string panel_file;              ///< write {"url","port","token"} here (mode 0600)
  double panel_update_hz = 20.0;       ///< live-view snapshots per second (wall clock)
  int verdict_fd = -1;                 ///< hil-rig's verdict channel (rig/monitor/verdict_channel.hpp); -1: none
};

/// `v` rounded to 0.001 (degrees from radians, for display).
double Round3(double v) { return std::round(v * 1000.0) / 1000.0; }

/// 128 random bits as 32 hex digits.
std::string RandomToken() {
  std::random_device rd;
  std::string t;
  for (int i = 0; i < 4; ++i) t += fmt::format("{:08x}", static_cast<std::uint32_t>(rd()));
  return t;
}

nanoseconds ToNs(double s) { return nanoseconds(std::llround(s * 1e9)); }

class MonitorNode {
 public:
  MonitorNode(const Options& o, const config::Params& p, const config::Scenario& sc)
      : o_(o),
        p_(p),
        sc_(sc),
        req_(sc.criteria),
        part_(o.dds),
        ws_(part_),
        t_truth_(part_), t_sensors_(part_), t_instr_(part_), t_status_(part_), t_states_(part_), t_alarm_(part_),
        t_health_(part_), t_verdict_(part_), t_cmd_(part_), t_ack_(part_), t_busload_(part_),
        // Validated here, not by the reader: a ground truth out of its documented range that is
        // the step's own ends the step with a critical alarm, one of another time is counted.
        r_truth_(part_, t_truth_, StreamQos(), dds::ReaderOptions{false}),
        r_status_(part_, t_status_),
        r_alarm_(part_, t_alarm_),
        r_health_(part_, t_health_),
        r_busload_(part_, t_busload_),
        r_verdict_(part_, t_verdict_, ForeignOnly(dds::Qos(dds::TopicKind::kStatus))),
        w_verdict_(part_, t_verdict_),
        w_alarm_(part_, t_alarm_),
        health_(part_, o.name, hil_ROLE_MONITOR, nanoseconds(0)),
        step_period_(ToNs(p.rates.speed_period_s)),
        truth_every_(std::max<std::int64_t>(1, std::llround(o.truth_period_s / p.rates.speed_period_s))) {
    // The 200 Hz topics (instructions, winch states) and the sensor readings wake nothing: they
    // are taken, for the live view, whenever the 10 Hz ground truth or an event wakes the loop.
    // In lockstep the 200 Hz topics are not subscribed at all: every extra reader of a per-step
    // sample costs the whole rig a process wake-up per step (docs/operating.md).
    // Recording (or the report's series) needs every sample of them, in lockstep too: their
    // readers then keep a history deep enough for the 20 steps between two wake-ups.
    if (Recording()) {
      constexpr int kDepth = 256;
      r_sensors_.emplace(part_, t_sensors_, dds::WithHistory(StreamKind(), kDepth));
      r_instr_.emplace(part_, t_instr_, dds::WithHistory(dds::TopicKind::kInstruction, kDepth));
      r_states_.emplace(part_, t_states_, dds::WithHistory(StreamKind(), kDepth));
      r_cmd_.emplace(part_, t_cmd_, dds::WithHistory(dds::TopicKind::kCommand, kDepth));
      r_ack_.emplace(part_, t_ack_, dds::WithHistory(dds::TopicKind::kCommand, kDepth));
    } else if (!Lockstep()) {
      r_sensors_.emplace(part_, t_sensors_, dds::Qos(dds::TopicKind::kStream));
      r_instr_.emplace(part_, t_instr_, dds::Qos(dds::TopicKind::kStream));
      r_states_.emplace(part_, t_states_, dds::Qos(dds::TopicKind::kStream));
    }
    port_truth_ = counters_.inputs.AddPort("hil/ground_truth");
    port_status_ = counters_.inputs.AddPort("hil/mission_status");
    port_verdict_ = counters_.inputs.AddPort("hil/verdict");
    if (o.verdict_fd >= 0) {
      try {
        verdict_out_.emplace(o.verdict_fd);
      } catch (const std::invalid_argument& e) {
        throw node::ConfigurationError(e.what());
      }
    }
    if (!o.record_path.empty()) {
      if (const record::Status st = rec_.Open(o.record_path); !st)
        throw node::ConfigurationError("--record: " + st.message());
    }
    if (!o.series_path.empty()) {
      series_.reset(std::fopen(o.series_path.c_str(), "w"));
      if (!series_) throw node::ConfigurationError("--series: cannot open '" + o.series_path + "' for writing");
      std::fputs("t_s,depth_m,planned_depth_m,true_depth_m,heel_deg,trim_deg", series_.get());
      for (int i = 1; i <= 8; ++i) std::fprintf(series_.get(), ",instr%d_m_per_min", i);
      for (int i = 1; i <= 8; ++i) std::fprintf(series_.get(), ",speed%d_m_per_min", i);
      std::fputs(",sync_error_tension_m_per_min,sync_error_mooring_m_per_min", series_.get());
      for (int i = 1; i <= 8; ++i) std::fprintf(series_.get(), ",valve%d_v", i);
      std::fputc('\n', series_.get());
    }
    // Last: the files named on the command line are checked before the port is taken.
    if (o.panel) {
      if (!r_ack_) r_ack_.emplace(part_, t_ack_, dds::Qos(dds::TopicKind::kCommand));
      w_cmd_.emplace(part_, t_cmd_);
      StartPanel();
    }
    ws_.Attach(r_truth_, kTruth);
    ws_.Attach(r_status_, kStatus);
    ws_.Attach(r_alarm_, kAlarm);
    ws_.Attach(r_health_, kHealth);
    if (r_ack_) ws_.Attach(*r_ack_, kAck);
    if (Lockstep()) lockstep_.emplace(part_, o.name);
    std::strncpy(verdict_.scenario, sc.name.c_str(), sizeof(verdict_.scenario) - 1);
  }

  int Run() {
    // Health first: the node is up (hil-rig's readiness) while it waits for its writers below.
    PublishHealth(nanoseconds(0));
    if (Lockstep()) {
      // The series and the recording need every sample from t = 0: join only once each writer's
      // priming sample has arrived (docs/icd.md, "Priming"; a reader that had only matched its
      // writer lost the first winch states, and the series then fell back to the latest values
      // in every row).
      const auto keep_alive = [this] { PublishHealth(nanoseconds(0)); };
      node::WaitForPrimeBeforeJoining(r_truth_, "hil/ground_truth", kJoinMatchTimeout, keep_alive);
      node::WaitForPrimeBeforeJoining(r_status_, "hil/mission_status", kJoinMatchTimeout, keep_alive);
      if (r_instr_) node::WaitForPrimeBeforeJoining(*r_instr_, "hil/winch_speed_instructions", kJoinMatchTimeout, keep_alive);
      if (r_states_) node::WaitForPrimeBeforeJoining(*r_states_, "hil/winch_states", kJoinMatchTimeout, keep_alive);
      if (r_sensors_) node::WaitForPrimeBeforeJoining(*r_sensors_, "hil/sensor_readings", kJoinMatchTimeout, keep_alive);
      lockstep_->Join(mono_.Now());
    }
    spdlog::info("monitoring scenario '{}' ({})", sc_.name, node::ModeName(o_.mode));
    nanoseconds next_status = mono_.Now() + ToNs(o_.status_period_s);
    nanoseconds next_health = mono_.Now();
    while (!node::StopRequested()) {
      PollAll();
      if (Lockstep() ? StepLockstep() : EvaluatePending()) continue;
      const nanoseconds now = mono_.Now();
      if (now >= next_status) {
        StatusLine();
        next_status = now + ToNs(o_.status_period_s);
      }
      if (now >= next_health) {
        CheckNodes(now);
        PublishHealth(nanoseconds(truth_.sample_time_ns));
        next_health = now + ToNs(o_.health_period_s);
      }
      WatchForeignVerdicts();
      if (verdict_out_) verdict_out_->Poll(now);
      nanoseconds wait = std::chrono::milliseconds(100);
      if (panel_) {
        ServePanel(now);
        wait = std::min(wait, std::max(nanoseconds(0), next_snapshot_ - mono_.Now()));
      }
      ws_.Wait(wait);
    }
    PollAll();  // what arrived since the last wake-up (the 200 Hz readers wake nothing) is recorded too
    StatusLine();
    FlushSeries(true);
    if (series_ && (std::fflush(series_.get()) != 0 || std::ferror(series_.get()))) SeriesFailed(errno);
    if (series_ && std::fclose(series_.release()) != 0) SeriesFailed(errno);
    if (rec_.IsOpen()) {
      // The samples taken per topic, beside the recording, for checking it (tests/js).
      nlohmann::json counts = rec_.Counts();
      if (const record::Status st = rec_.Close(); !st) OutputFailed("recording", st.message());
      std::ofstream(o_.record_path + ".counts.json") << counts.dump(2) << "\n";
      spdlog::info("recorded {}: {}", o_.record_path, counts.dump());
    }
    // The last report on the verdict channel, after the files are closed.
    if (verdict_out_) {
      verdict_out_->Offer(Report(), mono_.Now());
      if (!verdict_out_->Finish(kVerdictFinishTimeout)) spdlog::warn("verdict channel: the last report did not go out");
    }
    if (dropped_ > 0) spdlog::warn("samples lost on the way (gaps in seq): {}", dropped_);
    if (series_rows_incomplete_ > 0)
      spdlog::warn("series: {} rows lack the instructions or winch states of their own time (latest values used)",
                   series_rows_incomplete_);
    health_.Leave();
    if (panel_) {
      const web::PanelServerCounters pc = panel_->counters();
      spdlog::info("panel: {} wrong tokens ({} connections closed for them), {} closed without a token in time, {} idle, "
                   "{} closed to make room, {} refused (503), {} messages that raised an error",
                   pc.auth_failures, pc.closed_auth_failures, pc.closed_auth_deadline, pc.closed_idle, pc.evicted,
                   pc.refused_full, pc.bad_messages);
    }
    panel_.reset();
    spdlog::info("stopped");
    return output_errors_.empty() ? node::kExitOk : node::kExitOutputError;
  }

 private:
  /// A message from a browser, waiting for the loop (the server's thread puts it there).
  struct Inbound {
    std::string client;
    bool authorised;
    std::string text;
  };
  /// A panel command sent to hil-master: where its answer goes.
  struct PendingCommand {
    std::string client, request_id;
    nanoseconds sent;  ///< wall clock, for kAckTimeout
  };
  /// A command hil-master has not answered within this is reported refused ("no answer").
  static constexpr nanoseconds kAckTimeout = std::chrono::seconds(5);

  bool Lockstep() const { return o_.mode == node::Mode::kLockstep; }
  bool Recording() const { return !o_.record_path.empty() || !o_.series_path.empty(); }
  dds::TopicKind StreamKind() const {
    return Lockstep() ? dds::TopicKind::kStreamReliable : dds::TopicKind::kStream;
  }

  // --- the report's time series: one row per ground-truth sample ----------------------------
  // In lockstep a row takes the instructions and winch states stamped with the sample's own
  // time, which may arrive after it: rows wait in pending_rows_ until both are there, so that
  // the file is the same in every run. In real time the latest of each is used.
  static constexpr std::size_t kRing = 64;
  struct Row {
    hil_GroundTruth truth;
    hil_MissionStatus status;
  };
  std::int64_t Slot(std::int64_t t) const { return (t / step_period_.count()) % static_cast<std::int64_t>(kRing); }

  void AddRow(const hil_GroundTruth& g) {
    if (!series_) return;
    pending_rows_.push_back({g, status_});
    FlushSeries(false);
  }

  void FlushSeries(bool all) {
    while (series_ && !pending_rows_.empty()) {
      const Row& r = pending_rows_.front();
      const std::int64_t t = r.truth.sample_time_ns;
      const hil_WinchSpeedInstructions* in = &instr_;
      const hil_WinchStates* st = &states_;
      if (Lockstep()) {
        const auto k = static_cast<std::size_t>(Slot(t));
        // publish_time_ns > 0: a slot that has held a sample (an empty slot reads as time 0).
        const bool instr_at_t = instr_ring_[k].sample_time_ns == t && instr_ring_[k].publish_time_ns > 0;
        const bool states_at_t = states_ring_[k].sample_time_ns == t && states_ring_[k].publish_time_ns > 0;
        // A sample of time t that is missing while a later one of its topic is in will never
        // come (reliable delivery is in order): the row is written with the latest values and
        // counted, instead of holding back every row after it until the end of the run.
        const bool lost = (!instr_at_t && have_instr_ && instr_.sample_time_ns > t) ||
                          (!states_at_t && have_states_ && states_.sample_time_ns > t);
        if (!(instr_at_t && states_at_t) && !lost && !all) return;
        if (instr_at_t) in = &instr_ring_[k];
        if (states_at_t) st = &states_ring_[k];
        if (!(instr_at_t && states_at_t)) ++series_rows_incomplete_;
      }
      std::FILE* f = series_.get();
      std::fprintf(f, "%.3f,%.4f,%.4f,%.4f,%.5f,%.5f", RigSeconds(t), r.status.depth_m, r.status.planned_depth_m,
                   r.truth.depth_m, r.truth.heel_rad * kDeg, r.truth.trim_rad * kDeg);
      for (double v : in->speed_m_per_min) std::fprintf(f, ",%.5f", v);
      for (double v : st->speed_m_per_min) std::fprintf(f, ",%.5f", v);
      std::fprintf(f, ",%.5f,%.5f", web::SyncErrorMPerMin(*st, 0), web::SyncErrorMPerMin(*st, 4));
      for (double v : st->valve_v) std::fprintf(f, ",%.6f", v);
      std::fputc('\n', f);
      pending_rows_.pop_front();
      if (std::ferror(f)) {
        SeriesFailed(errno);
        return;
      }
    }
  }
  /// Lockstep, before joining: how long to wait for each reader's priming sample (the nodes' default
  /// lockstep watchdog; hil-monitor has no --watchdog).
  static constexpr std::chrono::seconds kJoinMatchTimeout{10};
  dds::Qos StreamQos() const {
    return dds::Qos(o_.mode == node::Mode::kLockstep ? dds::TopicKind::kStreamReliable : dds::TopicKind::kStream);
  }

  // Real time: the latest ground truth is evaluated with the latest of everything else.
  bool EvaluatePending() {
    if (!pending_truth_) return false;
    pending_truth_ = false;
    Evaluate(truth_);
    return true;
  }

  // Lockstep: the step the monitor is due at (every ground-truth period), once its ground
  // truth and the mission status of its instant are in, by their times (StepWindow): samples
  // from outside the rig, copies and a flood can neither stand in for them nor push them out.
  // Its verdict, its row, and its done report. A ground truth of the step that is out of its
  // documented range (the plant left them) stands for the step with a critical alarm, so that
  // the run ends with a verdict instead of a watchdog.
  bool StepLockstep() {
    const std::int64_t k = lockstep_->next_step();
    const std::int64_t t = k * step_period_.count();
    const hil_GroundTruth* g = truth_window_.At(k);
    if (!g && bad_truth_at_ != t) return false;
    const std::int64_t status_step = StatusStepOf(k);
    const hil_MissionStatus* st = status_window_.At(status_step);
    if (g && !st) return false;
    if (g) {
      truth_ = *g;
      status_ = *st;
      have_status_ = true;
      Evaluate(truth_);
    } else {
      PublishVerdict(t);
    }
    // In lockstep every node reports its health each health period of simulated time; so does
    // the monitor, and it judges the others' liveness on the same beat.
    if (t >= next_health_sim_ns_) {
      CheckNodes(mono_.Now());
      PublishHealth(nanoseconds(t));
      next_health_sim_ns_ = t + ToNs(o_.health_period_s).count();
    }
    lockstep_->DoneAt(k, t, k + truth_every_, 0, mono_.Now());
    truth_window_.Release(k + 1);
    status_window_.Release(status_step);
    return true;
  }
  // The mission status the verdict at step k uses: hil-master's of that instant, or the last
  // one before it (it publishes one every kStatusPeriod).
  std::int64_t StatusStepOf(std::int64_t k) const { return k - k % status_every_; }

  // A ground truth that fails validation: the step's own is the plant out of its documented
  // ranges (a critical alarm; in lockstep it stands for its step); any other is counted.
  void BadTruth(const hil_GroundTruth& g, const dds::Validation& v) {
    const bool the_steps = !Lockstep() || g.sample_time_ns == lockstep_->next_step() * step_period_.count();
    if (!the_steps) {
      ++counters_.inputs[port_truth_].malformed;
      return;
    }
    ++truth_rejected_;
    if (Lockstep()) bad_truth_at_ = g.sample_time_ns;
    req_.AddCriticalAlarm();
    Alarm(hil_SEVERITY_CRITICAL, 52, "ground truth out of its documented range: %s", v.ToString().c_str());
  }

  void PollAll() {
    hil_GroundTruth g;
    while (r_truth_.TakeOne(g)) {
      ++counters_.messages_received;
      if (const dds::Validation v = dds::Validate(g); !v.ok()) {
        BadTruth(g, v);
        continue;
      }
      if (Lockstep()) {
        if (truth_window_.Put(g) != node::StepAdmission::kAccepted) continue;
      } else {
        if (pending_truth_) Evaluate(truth_);
        truth_ = g;
        pending_truth_ = true;
      }
      Gap(seq_truth_, g.seq);
      if (t0_ns_ < 0) t0_ns_ = Lockstep() ? 0 : g.sample_time_ns;
      Record(g);
    }
    hil_SensorReadings s;
    while (r_sensors_ && r_sensors_->TakeOne(s)) {
      Gap(seq_sensors_, s.seq);
      sensors_ = s;
      have_sensors_ = true;
      ++counters_.messages_received;
      Record(s);
    }
    hil_WinchSpeedInstructions i;
    while (r_instr_ && r_instr_->TakeOne(i)) {
      Gap(seq_instr_, i.seq);
      instr_ = i;
      have_instr_ = true;
      ++counters_.messages_received;
      instr_ring_[static_cast<std::size_t>(Slot(i.sample_time_ns))] = i;
      Record(i);
    }
    hil_MissionStatus st;
    while (r_status_.TakeOne(st)) {
      ++counters_.messages_received;
      // Lockstep: kept by its step for the verdict of that instant (StepLockstep takes it).
      if (Lockstep() && status_window_.Put(st) != node::StepAdmission::kAccepted) continue;
      if (have_status_ && st.state != last_state_) {
        spdlog::info("mission: {} at t = {:.1f} s", MissionName(st.state), RigSeconds(st.sample_time_ns));
        next_snapshot_ = nanoseconds(0);  // a new state is shown at once
      }
      last_state_ = st.state;
      if (!Lockstep()) {
        status_ = st;
        have_status_ = true;
      }
      Record(st);
    }
    hil_WinchStates ws;
    while (r_states_ && r_states_->TakeOne(ws)) {
      Gap(seq_states_, ws.seq);
      states_ = ws;
      have_states_ = true;
      ++counters_.messages_received;
      states_ring_[static_cast<std::size_t>(Slot(ws.sample_time_ns))] = ws;
      Record(ws);
    }
    hil_MissionCommand mc;
    while (r_cmd_ && r_cmd_->TakeOne(mc)) {
      ++counters_.messages_received;
      Record(mc);
    }
    hil_MissionAck ack;
    while (r_ack_ && r_ack_->TakeOne(ack)) {
      ++counters_.messages_received;
      Record(ack);
      PanelAck(ack);
    }
    if (pending_truth_ || !pending_rows_.empty()) FlushSeries(false);
    hil_Alarm a;
    while (r_alarm_.TakeOne(a)) {
      ++counters_.messages_received;
      Record(a);
      if (a.severity == hil_SEVERITY_CRITICAL) req_.AddCriticalAlarm();
      spdlog::info("alarm from {} (code {}, severity {}): {}", a.source, a.code, static_cast<int>(a.severity), a.text);
      if (panel_) {
        alarms_.Add(a);
        panel_->Retain("alarms", alarms_.Json(std::max<std::int64_t>(t0_ns_, 0)));
      }
    }
    hil_CanBusLoad bl;
    while (r_busload_.TakeOne(bl)) {
      ++counters_.messages_received;
      Record(bl);
      bus_load_pct_ = bl.load_pct;
    }
    hil_NodeHealth h;
    while (r_health_.TakeOne(h)) {
      ++counters_.messages_received;
      Record(h);
      NodeSeen& n = nodes_[h.node_name];
      if (n.seen && h.overruns > n.overruns)
        Alarm(hil_SEVERITY_WARNING, 51, "%s overran its loop %llu times (total %llu)", h.node_name,
              static_cast<unsigned long long>(h.overruns - n.overruns), static_cast<unsigned long long>(h.overruns));
      if (n.lost) spdlog::info("node {} is back", h.node_name);
      if (!n.seen) next_snapshot_ = nanoseconds(0);
      n.seen = true;
      n.lost = false;
      n.overruns = h.overruns;
      n.last = mono_.Now();
      n.health = h;
    }
  }

  // --- the web panel ------------------------------------------------------------------------
  /// Rig time in seconds for people: simulated in lockstep; in real time since the first ground truth.
  /// (The series, the panel and the status lines share this one origin.)
  double RigSeconds(std::int64_t t_ns) const {
    return t0_ns_ < 0 ? t_ns * 1e-9 : std::max<std::int64_t>(0, t_ns - t0_ns_) * 1e-9;
  }

  /// Counts the samples missing between two of one writer (a restarted writer starts again).
  void Gap(std::uint64_t& last, std::uint64_t seq) {
    if (last != 0 && seq > last + 1) dropped_ += seq - last - 1;
    // Lockstep: every writer's first sample (seq 1) is of the run, so a later first one means
    // the ones before it were lost.
    if (last == 0 && Lockstep() && seq > 1) dropped_ += seq - 1;
    last = seq;
  }

  void StartPanel() {
    if (o_.token.empty()) o_.token = RandomToken();
    limits_ = {p_.panel.min_target_depth_m, p_.panel.max_target_depth_m, p_.panel.min_speed_m_per_min,
               p_.panel.max_speed_m_per_min};
    web::PanelServerConfig c;
    c.address = o_.http_address;
    c.port = static_cast<std::uint16_t>(o_.http_port);
    c.web_root = o_.web_root;
    c.token = o_.token;
    c.allowed_origins = o_.allowed_origins;
    nlohmann::json hello = {
        {"scenario", sc_.name},
        {"mode", node::ModeName(o_.mode)},
        {"update_hz", o_.panel_update_hz},
        {"panel_limits",
         {{"min_depth_m", limits_.min_depth_m}, {"max_depth_m", limits_.max_depth_m},
          {"min_speed_m_per_min", limits_.min_speed_m_per_min}, {"max_speed_m_per_min", limits_.max_speed_m_per_min}}},
        {"attitude_limits_deg",
         {{"safe_heel", Round3(p_.planner.safe_heel_rad * kDeg)}, {"safe_trim", Round3(p_.planner.safe_trim_rad * kDeg)},
          {"limit_heel", Round3(p_.planner.limit_heel_rad * kDeg)}, {"limit_trim", Round3(p_.planner.limit_trim_rad * kDeg)}}}};
    c.hello_json = hello.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    try {
      panel_ = std::make_unique<web::PanelServer>(c, [this](const std::string& client, bool authorised, std::string text) {
        {
          const std::lock_guard<std::mutex> lock(inbox_mu_);
          if (inbox_.size() < kMaxInbox) inbox_.push_back({client, authorised, std::move(text)});
        }
        ws_.Wake();
      });
    } catch (const web::PanelServerError& e) {
      using S = web::PanelServerError::Setting;
      const char* flag = e.setting() == S::kWebRoot ? "--web-root" : e.setting() == S::kAddress ? "--http-address"
                                                                                               : "--http-port";
      throw node::ConfigurationError(std::string(flag) + ": " + e.what() + " (or --no-panel)");
    }
    issuer_prefix_ = o_.name + "/panel/";
    spdlog::info("panel: {} (operator token: {})", panel_->url(), o_.token);
    if (!o_.panel_file.empty()) {
      std::ofstream f(o_.panel_file, std::ios::trunc);
      if (!f) throw node::ConfigurationError("--panel-file: cannot open '" + o_.panel_file + "' for writing");
      ::chmod(o_.panel_file.c_str(), S_IRUSR | S_IWUSR);
      f << nlohmann::json{{"url", panel_->url()}, {"port", panel_->port()}, {"token", o_.token}}.dump() << "\n";
    }
    panel_->Retain("alarms", alarms_.Json(std::max<std::int64_t>(t0_ns_, 0)));
    panel_->Retain("commands", commands_.Json());
  }

  /// Handles what the browsers sent, and sends the live view when it is due.
  void ServePanel(nanoseconds now) {
    std::vector<Inbound> in;
    {
      const std::lock_guard<std::mutex> lock(inbox_mu_);
      in.swap(inbox_);
    }
    for (Inbound& m : in) {
      // Whatever a browser sends, the monitor (its verdict, its recording, the panel's emergency
      // stop) goes on: a message that throws is refused with an error reply.
      try {
        HandlePanelMessage(m);
      } catch (const std::exception& e) {
        spdlog::warn("panel {}: refused a message that could not be handled: {}", m.client, e.what());
        panel_->SendTo(m.client, R"({"type":"error","reason":"message not understood"})");
      }
    }
    for (auto it = pending_commands_.begin(); it != pending_commands_.end();) {
      if (now - it->second.sent < kAckTimeout) {
        ++it;
        continue;
      }
      const std::string why = fmt::format("no answer from hil-master within {} s", kAckTimeout.count() / 1000000000);
      spdlog::warn("panel: command {}: {}", it->first, why);
      panel_->SendTo(it->second.client, web::CommandResultJson(it->second.request_id, it->first, false, "master", why));
      commands_.Resolve(it->first, false, why);
      panel_->Retain("commands", commands_.Json());
      it = pending_commands_.erase(it);
    }
    if (now < next_snapshot_) return;
    next_snapshot_ = now + ToNs(1.0 / o_.panel_update_hz);
    web::SnapshotInput si;
    // The newest instant shown: the 200 Hz streams move on between two ground-truth samples.
    std::int64_t newest = truth_.sample_time_ns;
    if (have_states_) newest = std::max<std::int64_t>(newest, states_.sample_time_ns);
    if (have_sensors_) newest = std::max<std::int64_t>(newest, sensors_.sample_time_ns);
    si.t_s = RigSeconds(newest);
    si.status = have_status_ ? &status_ : nullptr;
    si.sensors = have_sensors_ ? &sensors_ : nullptr;
    si.instructions = have_instr_ ? &instr_ : nullptr;
    si.states = have_states_ ? &states_ : nullptr;
    si.samples_received = counters_.messages_received;
    si.samples_dropped = dropped_;
    si.can_bus_load_pct = bus_load_pct_;
    si.updates_dropped = panel_->dropped();
    si.clients = panel_->clients();
    web::SnapshotBuilder b(si);
    for (const auto& [name, n] : nodes_) b.AddNode({&n.health, n.seen && !n.lost});
    panel_->Retain("snapshot", b.Dump());
  }

  void HandlePanelMessage(Inbound& m) {
    const std::string issuer = issuer_prefix_ + m.client;
    const web::ParseResult r = web::ParseClientMessage(m.text, limits_);
    if (!r.message) {
      spdlog::warn("panel {}: refused a message: {}", issuer, r.error);
      if (r.type == "command") {
        panel_->SendTo(m.client, web::CommandResultJson(r.request_id, 0, false, "panel", r.error));
        commands_.AddRefused(issuer, r.kind, r.error);
        panel_->Retain("commands", commands_.Json());
      } else {
        panel_->SendTo(m.client, web::ErrorJson(r.error));
      }
      return;
    }
    if (std::holds_alternative<web::AuthRequest>(*r.message)) return;  // answered by the server
    if (!m.authorised) {
      constexpr const char* kWhy = "not authorised: enter the operator token";
      spdlog::warn("panel {}: refused {} ({})", issuer, r.type, kWhy);
      if (std::holds_alternative<web::AlarmAcknowledgement>(*r.message))
        panel_->SendTo(m.client, web::AckResultJson(r.request_id, std::get<web::AlarmAcknowledgement>(*r.message).alarm_id, false, kWhy));
      else
        panel_->SendTo(m.client, web::CommandResultJson(r.request_id, 0, false, "panel", kWhy));
      return;
    }
    if (const auto* a = std::get_if<web::AlarmAcknowledgement>(&*r.message)) {
      const bool ok = alarms_.Acknowledge(a->alarm_id, issuer);
      spdlog::info("panel {}: alarm {} acknowledged: {}", issuer, a->alarm_id, ok ? "yes" : "no such open alarm");
      panel_->SendTo(m.client, web::AckResultJson(a->request_id, a->alarm_id, ok,
                                                  ok ? "acknowledged" : "no unacknowledged alarm with that id"));
      if (ok) panel_->Retain("alarms", alarms_.Json(std::max<std::int64_t>(t0_ns_, 0)));
      return;
    }
    const auto& c = std::get<web::PanelCommand>(*r.message);
    hil_MissionCommand mc{};
    mc.sample_time_ns = have_status_ ? status_.sample_time_ns : truth_.sample_time_ns;
    mc.command_id = next_command_id_++;
    std::snprintf(mc.issuer, sizeof mc.issuer, "%s", issuer.c_str());
    mc.kind = web::ToIdl(c.kind);
    mc.target_depth_m = c.target_depth_m;
    mc.speed_m_per_min = c.speed_m_per_min;
    w_cmd_->Publish(mc, mono_.Now());  // recorded when the monitor's own reader takes it
    ++counters_.messages_sent;
    pending_commands_[mc.command_id] = {m.client, c.request_id, mono_.Now()};
    commands_.AddSent(mc.command_id, issuer, c);
    panel_->Retain("commands", commands_.Json());
    spdlog::info("panel {}: command {} ({}{}) sent to hil-master", issuer, mc.command_id, web::PanelCommandKindName(c.kind),
                 c.kind == web::PanelCommandKind::kStart
                     ? fmt::format(" to {:.2f} m at {:.2f} m/min", c.target_depth_m, c.speed_m_per_min)
                     : std::string());
  }

  /// hil-master's answer to a command of the panel goes back to the browser that sent it.
  void PanelAck(const hil_MissionAck& a) {
    if (!panel_ || std::strncmp(a.issuer, issuer_prefix_.c_str(), issuer_prefix_.size()) != 0) return;
    const auto it = pending_commands_.find(a.command_id);
    if (it == pending_commands_.end()) return;
    spdlog::info("panel {}: command {} {} by hil-master ({})", a.issuer, a.command_id,
                 a.accepted ? "accepted" : "refused", a.reason);
    panel_->SendTo(it->second.client, web::CommandResultJson(it->second.request_id, a.command_id, a.accepted, "master", a.reason));
    commands_.Resolve(a.command_id, a.accepted, a.reason);
    panel_->Retain("commands", commands_.Json());
    pending_commands_.erase(it);
  }

  void Evaluate(const hil_GroundTruth& g) {
    rig::RequirementSample s;
    s.t_s = g.sample_time_ns * 1e-9;
    s.measured_depth_m = status_.depth_m;
    s.planned_depth_m = status_.planned_depth_m;
    s.phase = static_cast<control::DivePhase>(status_.phase);
    s.state = static_cast<control::MissionState>(status_.state);
    s.target_depth_m = status_.target_depth_m;
    s.speed_m_per_min = status_.speed_m_per_min;
    s.true_depth_rate_m_per_s = g.depth_rate_m_per_s;
    s.true_heel_rad = g.heel_rad;
    s.true_trim_rad = g.trim_rad;
    req_.Add(s);
    PublishVerdict(g.sample_time_ns);
    AddRow(g);
  }

  template <typename T>
  void Record(const T& sample) {
    if (!rec_.IsOpen()) return;
    if (const record::Status st = rec_.Record(sample); !st) {
      // The recording ends here, closed as a valid file up to its last message (a full disk:
      // rig/record/mcap_writer.hpp); the run goes on, and fails for it.
      ++counters_.errors;
      OutputFailed("recording", st.message());
      if (const record::Status c = rec_.Close(); !c && c.message() != st.message()) OutputFailed("recording", c.message());
    }
  }

  static void Fill(hil_AbsStats& o, const rig::AbsStatistics& s) {
    o.avg = s.avg();
    o.max = s.max;
    o.min = s.min;
    o.count = s.count;
  }

  // An output file could not be written: a critical alarm (the verdict fails), hil-rig is told
  // on the verdict channel, and the node exits with kExitOutputError.
  void OutputFailed(const char* what, const std::string& why) {
    const std::string text = std::string(what) + ": " + why;
    for (const std::string& e : output_errors_)
      if (e == text) return;
    output_errors_.push_back(text);
    spdlog::error("{}", text);
    Alarm(hil_SEVERITY_CRITICAL, kAlarmOutputFile, "%s", text.c_str());
    OfferVerdict();
  }
  void SeriesFailed(int err) {
    series_.reset();  // the rows written so far stay; no more are written
    OutputFailed("series", "cannot write '" + o_.series_path + "': " + std::strerror(err));
  }

  // hil/verdict samples of other participants: never the run's verdict (hil-rig takes the
  // monitor's on its verdict channel); the first one raises an alarm, every one is counted.
  void WatchForeignVerdicts() {
    hil_Verdict v;
    dds_sample_info_t si;
    while (r_verdict_.TakeOne(v, &si)) {
      if (foreign_verdicts_++ == 0)
        Alarm(hil_SEVERITY_ERROR, kAlarmForeignVerdict,
              "a hil/verdict from another participant (scenario '%s', passed %s) was ignored: the run's verdict is "
              "this monitor's",
              v.scenario, v.passed ? "true" : "false");
      OfferVerdict();
    }
  }

  rig::VerdictReport Report() const {
    rig::VerdictReport r;
    r.verdict = verdict_;
    r.output_errors = output_errors_;
    r.foreign_verdicts = foreign_verdicts_;
    return r;
  }
  void OfferVerdict() {
    if (verdict_out_) verdict_out_->Offer(Report(), mono_.Now());
  }

  void PublishVerdict(std::int64_t t) {
    hil_Verdict& v = verdict_;
    v.sample_time_ns = t;
    v.passed = req_.Passed();
    v.samples = req_.samples();
    v.start_depth_m = req_.start_depth_m();
    v.target_depth_m = req_.target_depth_m();
    v.speed_m_per_min = req_.speed_m_per_min();
    Fill(v.depth_error_m, req_.depth_error_m());
    Fill(v.speed_error_m_per_min, req_.speed_error_m_per_min());
    Fill(v.speed_error_pct, req_.speed_error_pct());
    Fill(v.heel_rad, req_.heel_rad());
    Fill(v.trim_rad, req_.trim_rad());
    v.final_depth_error_m = req_.final_depth_error_m();
    v.critical_alarms = req_.critical_alarms();
    const auto crit = req_.Criteria();
    v.criteria_count = static_cast<std::uint32_t>(crit.size());
    for (std::size_t i = 0; i < crit.size(); ++i) {
      hil_Criterion& c = v.criteria[i];
      std::memset(c.name, 0, sizeof c.name);
      std::strncpy(c.name, crit[i].name, sizeof(c.name) - 1);
      c.value = std::isfinite(crit[i].value) ? crit[i].value : 0.0;
      c.limit = crit[i].limit;
      c.upper_bound = crit[i].upper_bound;
      c.evaluated = crit[i].evaluated;
      c.passed = crit[i].passed;
    }
    w_verdict_.Publish(v, mono_.Now());
    ++counters_.messages_sent;
    Record(v);
    OfferVerdict();
  }

  // A node whose health stopped for node_timeout_s is reported once: in real time of wall
  // clock; in lockstep of simulated time (every node reports every health period of it), so
  // that a rig that stands still (a slow host, a paused node) loses no one: a stuck step is
  // the lockstep watchdog's to name.
  void CheckNodes(nanoseconds now) {
    for (auto& [name, n] : nodes_) {
      if (name == o_.name) continue;  // its own health is the one it publishes
      const bool silent = Lockstep() ? truth_.sample_time_ns - n.health.sample_time_ns > ToNs(o_.node_timeout_s).count()
                                     : now - n.last > ToNs(o_.node_timeout_s);
      if (n.seen && !n.lost && silent) {
        n.lost = true;
        Alarm(hil_SEVERITY_CRITICAL, 50, "node %s stopped: no health for %.1f s of %s time", name.c_str(), o_.node_timeout_s,
              Lockstep() ? "simulated" : "wall-clock");
      }
    }
  }

  template <typename... A>
  void Alarm(hil_Severity sev, std::uint32_t code, const char* fmt, A... a) {
    hil_Alarm al{};
    al.sample_time_ns = truth_.sample_time_ns;
    al.severity = sev;
    std::strncpy(al.source, o_.name.c_str(), sizeof(al.source) - 1);
    al.code = code;
    std::snprintf(al.text, sizeof(al.text), fmt, a...);
    w_alarm_.Publish(al, mono_.Now());
    spdlog::warn("alarm {}: {}", code, al.text);
  }

  static const char* MissionName(hil_MissionState s) {
    return control::MissionStateName(static_cast<control::MissionState>(s));
  }

  void StatusLine() {
    std::string nodes;
    for (const auto& [name, n] : nodes_)
      nodes += fmt::format(" {}:{}", name, n.lost ? "LOST" : "ok");
    spdlog::info("t = {:.1f} s | {} | depth {:.2f} m (planned {:.2f}) | heel {:.3f} deg trim {:.3f} deg | verdict {} |{}",
                 RigSeconds(truth_.sample_time_ns), have_status_ ? MissionName(status_.state) : "no status",
                 truth_.depth_m, status_.planned_depth_m, truth_.heel_rad * kDeg, truth_.trim_rad * kDeg,
                 req_.Passed() ? "pass" : "not (yet) passed", nodes);
    spdlog::debug("matched writers: status {}, truth {}, accepted status {}", r_status_.MatchedWriters(), r_truth_.MatchedWriters(), r_status_.accepted());
    if (r_status_.rejected() + r_truth_.rejected() > 0)
      spdlog::warn("rejected samples: mission status {} ({}), ground truth {}", r_status_.rejected(),
                   r_status_.last_rejection().ToString(), r_truth_.rejected());
  }

  // What the ports took in and did not use (docs/icd.md, "Input accounting").
  void CountInputs() {
    counters_.inputs[port_truth_].extra = truth_window_.refused();
    node::PortInputCounts& status = counters_.inputs[port_status_];
    status.malformed = r_status_.rejected();
    status.extra = status_window_.refused();
    counters_.inputs[port_verdict_].foreign = foreign_verdicts_;
  }
  void PublishHealth(nanoseconds t) {
    CountInputs();
    counters_.rejected_samples = r_truth_.rejected() + r_status_.rejected() + r_alarm_.rejected() + r_health_.rejected() +
                                 (r_sensors_ ? r_sensors_->rejected() : 0) + (r_instr_ ? r_instr_->rejected() : 0) +
                                 (r_states_ ? r_states_->rejected() : 0) + r_busload_.rejected();
    health_.Publish(hil_NODE_RUNNING, stats_, 0, counters_, t, mono_.Now());
  }

  struct NodeSeen {
    bool seen = false, lost = false;
    std::uint64_t overruns = 0;
    nanoseconds last{0};
    hil_NodeHealth health{};
  };

  Options o_;
  config::Params p_;
  config::Scenario sc_;
  rig::RequirementsMonitor req_;
  time::MonotonicClock mono_;
  dds::Participant part_;
  dds::WaitSet ws_;
  dds::Topic<hil_GroundTruth> t_truth_;
  dds::Topic<hil_SensorReadings> t_sensors_;
  dds::Topic<hil_WinchSpeedInstructions> t_instr_;
  dds::Topic<hil_MissionStatus> t_status_;
  dds::Topic<hil_WinchStates> t_states_;
  dds::Topic<hil_Alarm> t_alarm_;
  dds::Topic<hil_NodeHealth> t_health_;
  dds::Topic<hil_Verdict> t_verdict_;
  dds::Topic<hil_MissionCommand> t_cmd_;
  dds::Topic<hil_MissionAck> t_ack_;
  dds::Topic<hil_CanBusLoad> t_busload_;
  dds::Reader<hil_GroundTruth> r_truth_;
  std::optional<dds::Reader<hil_SensorReadings>> r_sensors_;        ///< real time only
  std::optional<dds::Reader<hil_WinchSpeedInstructions>> r_instr_;  ///< real time only
  dds::Reader<hil_MissionStatus> r_status_;
  std::optional<dds::Reader<hil_WinchStates>> r_states_;            ///< real time only
  dds::Reader<hil_Alarm> r_alarm_;
  std::optional<dds::Reader<hil_MissionCommand>> r_cmd_;  ///< recording only
  std::optional<dds::Reader<hil_MissionAck>> r_ack_;      ///< recording only
  dds::Reader<hil_NodeHealth> r_health_;
  dds::Reader<hil_CanBusLoad> r_busload_;  ///< the simulator's measured CAN bus load
  dds::Reader<hil_Verdict> r_verdict_;     ///< others' verdicts: never taken for the run's, only alarmed
  std::optional<double> bus_load_pct_;
  dds::Writer<hil_Verdict> w_verdict_;
  dds::Writer<hil_Alarm> w_alarm_;
  node::HealthPublisher health_;
  std::optional<node::LockstepParticipant> lockstep_;
  nanoseconds step_period_;
  std::int64_t truth_every_;
  hil_GroundTruth truth_{};
  bool pending_truth_ = false;               ///< real time: a ground truth not evaluated yet
  std::uint64_t truth_rejected_ = 0;
  std::int64_t bad_truth_at_ = -1;           ///< lockstep: the step time whose ground truth was out of range
  std::int64_t next_health_sim_ns_ = 0;      ///< lockstep: simulated time of the next own NodeHealth
  hil_MissionState last_state_{};            ///< for the log line on a change
  /// hil-master's mission status period (it publishes one per 0.1 s), in steps.
  std::int64_t status_every_ = std::max<std::int64_t>(1, std::llround(0.1 / p_.rates.speed_period_s));
  /// Lockstep: the ground truth (every ground-truth period) and mission status by step.
  node::StepWindow<hil_GroundTruth, 4> truth_window_{step_period_.count(), truth_every_};
  node::StepWindow<hil_MissionStatus, 4> status_window_{step_period_.count(), status_every_};
  std::size_t port_truth_ = 0, port_status_ = 0, port_verdict_ = 0;  ///< counters_.inputs' ports
  hil_SensorReadings sensors_{};
  hil_WinchSpeedInstructions instr_{};
  hil_MissionStatus status_{};
  hil_WinchStates states_{};
  bool have_sensors_ = false, have_instr_ = false, have_status_ = false;
  std::map<std::string, NodeSeen> nodes_;
  hil_Verdict verdict_{};
  time::LoopStats stats_;
  node::HealthCounters counters_;
  record::TopicRecorder rec_;
  std::vector<std::string> output_errors_;  ///< files that could not be written ("recording: ...")
  std::uint64_t foreign_verdicts_ = 0;       ///< hil/verdict samples of other participants
  std::optional<rig::VerdictChannelWriter> verdict_out_;  ///< hil-rig's verdict channel
  static constexpr std::chrono::seconds kVerdictFinishTimeout{1};
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, FileCloser> series_;
  std::deque<Row> pending_rows_;
  std::array<hil_WinchSpeedInstructions, kRing> instr_ring_{};
  std::array<hil_WinchStates, kRing> states_ring_{};
  // The web panel.
  static constexpr std::size_t kMaxInbox = 256;  ///< messages waiting for the loop; more are dropped
  std::optional<dds::Writer<hil_MissionCommand>> w_cmd_;  ///< panel only
  web::PanelLimits limits_;
  web::AlarmList alarms_;
  web::CommandLog commands_;
  std::map<std::uint64_t, PendingCommand> pending_commands_;
  std::uint64_t next_command_id_ = 1;
  std::string issuer_prefix_;
  bool have_states_ = false;
  std::uint64_t dropped_ = 0;
  std::uint64_t series_rows_incomplete_ = 0;  ///< lockstep: rows written without their own instant's samples
  std::uint64_t seq_truth_ = 0, seq_sensors_ = 0, seq_instr_ = 0, seq_states_ = 0;
  nanoseconds next_snapshot_{0};
  std::int64_t t0_ns_ = -1;  ///< rig time's origin for people (series, panel, status lines), ns: 0 in lockstep, the first ground truth in real time
  std::mutex inbox_mu_;
  std::vector<Inbound> inbox_;
  std::unique_ptr<web::PanelServer> panel_;  ///< last: its thread stops first
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-monitor: the monitoring center (live status, Section II.E's verdict, node alarms)", "hil-monitor"};
  Options o;
  node::AddCommonOptions(app, o, "hil-monitor", false);
  app.add_option("--scenario", o.scenario_path, "scenario file: name and pass criteria (default: built in)")
      ->check(CLI::ExistingFile);
  app.add_option("--truth-period", o.truth_period_s, "hil/ground_truth period of the simulator, s")
      ->check(node::NumberIn(0.001, 1.0, "seconds in [0.001, 1]"))->capture_default_str();
  app.add_option("--status-period", o.status_period_s, "seconds between status lines")
      ->check(node::NumberIn(0.1, 3600.0, "seconds in [0.1, 3600]"))->capture_default_str();
  app.add_option("--record", o.record_path, "record every topic into this MCAP file (JSON with JSON Schemas)");
  app.add_option("--series", o.series_path, "write the run report's time series (CSV, one row per ground-truth sample)");
  app.add_option("--node-timeout", o.node_timeout_s, "a node silent for this long (s) is reported stopped")
      ->check(node::NumberIn(0.5, 60.0, "seconds in [0.5, 60]"))->capture_default_str();
  app.add_flag("!--no-panel", o.panel, "do not serve the web panel");
  app.add_option("--http-address", o.http_address, "the panel's listen address (IP)")->capture_default_str();
  app.add_option("--http-port", o.http_port, "the panel's TCP port (0: any free port, see --panel-file)")
      ->check(CLI::Range(0, 65535))->capture_default_str();
  app.add_option("--web-root", o.web_root, "the panel's files")->check(CLI::ExistingDirectory)->capture_default_str();
  app.add_option("--token", o.token, "the operator token that authorises commands (default: a random one, printed)");
  app.add_option("--allow-origin", o.allowed_origins, "another Origin the panel's WebSocket accepts (e.g. http://host:8080)");
  app.add_option("--panel-file", o.panel_file, "write the panel's URL, port and token here as JSON (mode 0600)");
  app.add_option("--verdict-fd", o.verdict_fd,
                 "report the verdict on this inherited pipe (hil-rig passes it; hil/verdict on DDS stays the live view)")
      ->check(CLI::Range(3, 65535));
  app.add_option("--panel-update-hz", o.panel_update_hz, "live-view updates per second to each browser")
      ->check(node::NumberIn(1.0, 50.0, "updates per second in [1, 50]"))->capture_default_str();
  return node::RunMain(app, argc, argv, [&] {
    node::ValidateCommonOptions(o);
    node::SetUpLogging(o);
    node::EnterRealTime(o);
    node::InstallStopHandlers();
    const config::Params p = o.params_path.empty() ? config::DefaultParams() : config::LoadParams(o.params_path);
    const config::Criteria crit = config::DefaultCriteria(p);
    const config::Scenario sc = config::LoadScenarioOrDefault(o.scenario_path, crit);
    MonitorNode n(o, p, sc);
    return n.Run();
  });
}
