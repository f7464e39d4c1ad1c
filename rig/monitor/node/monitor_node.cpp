#include "rig/monitor/node/monitor_node.hpp"

#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>

#include "config/params_loader.hpp"
#include "config/units.hpp"
#include "hil_idl_text.hpp"
#include "interfaces/file/digest.hpp"
#include "interfaces/node/build_info.hpp"
#include "interfaces/time/step_clock.hpp"
#include "rig/monitor/verdict.hpp"

namespace hil::rig {
namespace {

using std::chrono::nanoseconds;

/// Alarm codes of hil-monitor (docs/icd.md, "Alarms"); the liveness watch raises 50 and 51.

/// Lockstep, before joining: how long to wait for each reader's priming sample (the nodes' default
/// lockstep watchdog; hil-monitor has no --watchdog).
constexpr std::chrono::seconds kJoinMatchTimeout{10};
constexpr std::chrono::seconds kVerdictFinishTimeout{1};

/// Only the samples of other participants: hil/verdict as someone else writes it.
dds::Qos ForeignOnly(dds::Qos q) {
  dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_PARTICIPANT);
  return q;
}

/// 128 random bits as 32 hex digits.
std::string RandomToken() {
  std::random_device rd;
  std::string t;
  for (int i = 0; i < 4; ++i) t += fmt::format("{:08x}", static_cast<std::uint32_t>(rd()));
  return t;
}

const char* MissionName(hil_MissionState s) { return control::MissionStateName(static_cast<control::MissionState>(s)); }

}  // namespace

/// The panel bridge's output: the panel server.
class MonitorNode::ServerOutput : public PanelOutput {
 public:
  explicit ServerOutput(web::PanelServer& server) : server_(server) {}
  void SendTo(const std::string& client, std::string json) override { server_.SendTo(client, std::move(json)); }
  void Retain(const std::string& key, std::string json) override { server_.Retain(key, std::move(json)); }

 private:
  web::PanelServer& server_;
};

dds::TopicKind MonitorNode::StreamKind() const {
  return Lockstep() ? dds::TopicKind::kStreamReliable : dds::TopicKind::kStream;
}

MonitorNode::MonitorNode(const MonitorOptions& o, const config::Params& p, const config::Scenario& sc,
                         time::Clock& wall)
    : o_(o),
      p_(p),
      sc_(sc),
      req_(sc.criteria),
      reactions_(sc.reactions, sc.faults.size()),
      expect_(sc.expectations),
      mono_(wall),
      part_(o.dds),
      ws_(part_),
      t_truth_(part_),
      t_sensors_(part_),
      t_instr_(part_),
      t_status_(part_),
      t_states_(part_),
      t_alarm_(part_),
      t_fault_(part_),
      t_health_(part_),
      t_verdict_(part_),
      t_cmd_(part_),
      t_ack_(part_),
      t_busload_(part_),
      // Validated here, not by the reader: a ground truth out of its documented range that is
      // the step's own ends the step with a critical alarm, one of another time is counted.
      r_truth_(part_, t_truth_, dds::Qos(StreamKind()), dds::ReaderOptions{false}),
      r_status_(part_, t_status_),
      r_alarm_(part_, t_alarm_),
      r_fault_(part_, t_fault_),
      r_health_(part_, t_health_),
      r_busload_(part_, t_busload_),
      r_verdict_(part_, t_verdict_, ForeignOnly(dds::Qos(dds::TopicKind::kStatus))),
      w_verdict_(part_, t_verdict_),
      alarms_(part_, o.name, wall),
      health_(part_, o.name, hil_ROLE_MONITOR, nanoseconds(0)),
      step_period_(time::FromSeconds(p.rates.speed_period_s)),
      truth_every_(std::max<std::int64_t>(1, std::llround(o.truth_period_s / p.rates.speed_period_s))),
      // hil-master publishes its mission status every 0.1 s.
      steps_(step_period_.count(), truth_every_, std::max<std::int64_t>(1, std::llround(0.1 / p.rates.speed_period_s))),
      liveness_(o.name, o.node_timeout_s, o.mode == node::Mode::kLockstep),
      gaps_(o.mode == node::Mode::kLockstep) {
  // The 200 Hz topics (instructions, winch states) and the sensor readings wake nothing: they
  // are taken, for the live view, whenever the 10 Hz ground truth or an event wakes the loop.
  // In lockstep they are not subscribed unless recorded: every extra reader of a per-step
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
      throw config::ConfigError(e.what());
    }
  }
  if (!o.record_path.empty()) {
    if (const record::Status st = rec_.Open(o.record_path); !st) throw config::ConfigError("--record: " + st.message());
    WriteRunMetadata(o, sc);
  }
  if (!o.series_path.empty() || !sc.expectations.empty()) {
    try {
      series_.emplace(o.series_path, step_period_.count(), Lockstep(), &expect_feed_);
    } catch (const SeriesOpenError& e) {
      throw config::ConfigError(std::string("--series: ") + e.what());
    }
  }
  // Last: the files named on the command line are checked before the ports are taken.
  if (o.foxglove) StartFoxglove();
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

// The recording says what ran: a Metadata record "run" (scenario, seed, mode, the parameters'
// SHA-256, the rig's version and commit) and the scenario and parameter files as attachments,
// built in or read from where the options point (StartNode has read both already).
void MonitorNode::WriteRunMetadata(const MonitorOptions& o, const config::Scenario& sc) {
  std::string params, scenario;
  try {
    params = o.params_path.empty() ? std::string(config::DefaultParamsYaml()) : file::ReadWholeFile(o.params_path);
    scenario =
        o.scenario_path.empty() ? std::string(config::DefaultScenarioYaml()) : file::ReadWholeFile(o.scenario_path);
  } catch (const std::runtime_error& e) {
    throw config::ConfigError(std::string("--record: the run's metadata: ") + e.what());
  }
  const std::map<std::string, std::string> run{
      {"scenario", sc.name},
      {"scenario_file", o.scenario_path.empty() ? "built-in default.yaml" : o.scenario_path},
      {"seed", std::to_string(sc.seed)},
      {"mode", Lockstep() ? "lockstep" : "realtime"},
      {"params_file", o.params_path.empty() ? "built-in params.yaml" : o.params_path},
      {"params_sha256", file::Sha256Hex(params)},
      {"scenario_sha256", file::Sha256Hex(scenario)},
      {"rig_version", build::Version()},
      {"rig_commit", build::Commit()},
      {"recorder", o.name}};
  record::Status st = rec_.AddMetadata("run", run);
  if (st) st = rec_.AddAttachment("scenario.yaml", "application/yaml", scenario, 0, 0);
  if (st) st = rec_.AddAttachment("params.yaml", "application/yaml", params, 0, 0);
  if (!st) throw config::ConfigError("--record: " + st.message());
}

MonitorNode::~MonitorNode() = default;

int MonitorNode::Run() {
  // Health first: the node is up (hil-rig's readiness) while it waits for its writers below.
  PublishHealth(nanoseconds(0));
  if (Lockstep()) {
    // The series and the recording need every sample from t = 0: join only once each writer's
    // priming sample has arrived (docs/icd.md, "Priming"; a reader that had only matched its
    // writer would lose the first winch states, and the series would fall back to the latest
    // values in every row).
    const auto keep_alive = [this] { PublishHealth(nanoseconds(0)); };
    node::WaitForPrimeBeforeJoining(r_truth_, "hil/ground_truth", kJoinMatchTimeout, keep_alive);
    node::WaitForPrimeBeforeJoining(r_status_, "hil/mission_status", kJoinMatchTimeout, keep_alive);
    if (r_instr_)
      node::WaitForPrimeBeforeJoining(*r_instr_, "hil/winch_speed_instructions", kJoinMatchTimeout, keep_alive);
    if (r_states_) node::WaitForPrimeBeforeJoining(*r_states_, "hil/winch_states", kJoinMatchTimeout, keep_alive);
    if (r_sensors_) node::WaitForPrimeBeforeJoining(*r_sensors_, "hil/sensor_readings", kJoinMatchTimeout, keep_alive);
    lockstep_->Join(Now());
  }
  spdlog::info("monitoring scenario '{}' ({})", sc_.name, node::ModeName(o_.mode));
  nanoseconds next_status = Now() + time::FromSeconds(o_.status_period_s);
  node::HealthCadence health_due(time::FromSeconds(o_.health_period_s));
  while (!node::StopRequested()) {
    PollAll();
    if (Lockstep() ? StepLockstep() : EvaluatePending()) continue;
    const nanoseconds now = Now();
    if (now >= next_status) {
      StatusLine();
      next_status = now + time::FromSeconds(o_.status_period_s);
    }
    if (health_due.Due(now)) {
      CheckNodes(now);
      PublishHealth(nanoseconds(truth_.sample_time_ns));
    }
    WatchForeignVerdicts();
    if (verdict_out_) verdict_out_->Poll(now);
    nanoseconds wait = std::chrono::milliseconds(100);
    if (panel_) {
      ServePanel(now);
      wait = std::min(wait, std::max(nanoseconds(0), bridge_->next_snapshot() - Now()));
    }
    ws_.Wait(wait);
  }
  PollAll();  // what arrived since the last wake-up (the 200 Hz readers wake nothing) is recorded too
  StatusLine();
  Finish();
  return output_errors_.empty() ? node::kExitOk : node::kExitOutputError;
}

// The files closed, the last verdict report, the run's counts in the log.
void MonitorNode::Finish() {
  if (series_) {
    if (const auto e = series_->Close()) OutputFailed("series", *e);
  }
  // Every row is in: the expectations whose window is still open are judged, and the last
  // report carries them.
  expect_.Finish();
  PackVerdict(req_, verdict_.sample_time_ns, verdict_, &reactions_, &expect_, TimeOrigin());
  if (rec_.IsOpen()) {
    // The samples taken per topic, beside the recording, for checking it (tests/js).
    nlohmann::json counts = rec_.Counts();
    if (const record::Status st = rec_.Close(); !st) OutputFailed("recording", st.message());
    std::ofstream(o_.record_path + ".counts.json") << counts.dump(2) << "\n";
    spdlog::info("recorded {}: {}", o_.record_path, counts.dump());
  }
  // The last report on the verdict channel, after the files are closed.
  if (verdict_out_) {
    verdict_out_->Offer(Report(), Now());
    if (!verdict_out_->Finish(kVerdictFinishTimeout)) spdlog::warn("verdict channel: the last report did not go out");
  }
  if (gaps_.lost() > 0) spdlog::warn("samples lost on the way (gaps in seq): {}", gaps_.lost());
  if (series_ && series_->rows_incomplete() > 0)
    spdlog::warn("series: {} rows lack the instructions or winch states of their own time (latest values used)",
                 series_->rows_incomplete());
  health_.Leave();
  if (panel_) {
    const web::PanelServerCounters pc = panel_->counters();
    spdlog::info(
        "panel: {} wrong tokens ({} connections closed for them), {} closed without a token in time, {} idle, "
        "{} closed to make room, {} refused (503), {} messages that raised an error, {} refused for the rate",
        pc.auth_failures, pc.closed_auth_failures, pc.closed_auth_deadline, pc.closed_idle, pc.evicted, pc.refused_full,
        pc.bad_messages, pc.rate_limited);
  }
  panel_.reset();
  if (foxglove_ && foxglove_->dropped() > 0)
    spdlog::info("foxglove: {} messages not sent to clients too slow to take them", foxglove_->dropped());
  foxglove_.reset();
  spdlog::info("stopped");
}

/// Rig time in seconds for people: simulated in lockstep; in real time since the first ground truth.
/// (The series, the panel and the status lines share this one origin.)
double MonitorNode::RigSeconds(std::int64_t t_ns) const {
  return t0_ns_ < 0 ? t_ns * 1e-9 : std::max<std::int64_t>(0, t_ns - t0_ns_) * 1e-9;
}

void MonitorNode::ExpectationFeed::TakeRow(const SeriesRow& row) {
  node.expect_.Take(SignalsOf(row, node.bus_load_pct_.value_or(std::numeric_limits<double>::quiet_NaN())));
}

double MonitorNode::TimeOrigin() const { return t0_ns_ < 0 ? 0.0 : t0_ns_ * 1e-9; }

void MonitorNode::AddRow(const hil_GroundTruth& g) {
  if (!series_) return;
  if (const auto e = series_->AddRow(g, status_, RigSeconds(g.sample_time_ns))) OutputFailed("series", *e);
}

// Real time: the latest ground truth is evaluated with the latest of everything else.
bool MonitorNode::EvaluatePending() {
  if (!pending_truth_) return false;
  pending_truth_ = false;
  Evaluate(truth_);
  return true;
}

// Lockstep: the step the monitor is due at (every ground-truth period), once its inputs are in
// (LockstepInputs): its verdict, its row, and its done report.
bool MonitorNode::StepLockstep() {
  const std::int64_t k = lockstep_->next_step();
  const std::optional<LockstepInputs::Step> step = steps_.Due(k);
  if (!step) return false;
  const std::int64_t t = step->t_ns;
  if (step->truth) {
    truth_ = *step->truth;
    status_ = *step->status;
    have_status_ = true;
    Evaluate(truth_);
  } else {
    PublishVerdict(t);
  }
  // In lockstep every node reports its health each health period of simulated time; so does
  // the monitor, and it judges the others' liveness on the same beat.
  if (t >= next_health_sim_ns_) {
    CheckNodes(Now());
    PublishHealth(nanoseconds(t));
    next_health_sim_ns_ = t + time::FromSeconds(o_.health_period_s).count();
  }
  lockstep_->DoneAt(k, t, k + truth_every_, 0, Now());
  steps_.Release(k);
  return true;
}

// A ground truth that fails validation: the step's own is the plant out of its documented
// ranges (a critical alarm; in lockstep it stands for its step); any other is counted.
void MonitorNode::BadTruth(const hil_GroundTruth& g, const dds::Validation& v) {
  const bool the_steps =
      !Lockstep() || g.sample_time_ns == time::StepTime(lockstep_->next_step(), step_period_).count();
  if (!the_steps) {
    ++counters_.inputs[port_truth_].malformed;
    return;
  }
  if (Lockstep()) steps_.MarkTruthOutOfRange(g.sample_time_ns);
  req_.AddCriticalAlarm();
  Raise({hil_SEVERITY_CRITICAL, hil_ALARM_TRUTH_OUT_OF_RANGE,
         "ground truth out of its documented range: " + v.ToString()});
}

void MonitorNode::TakeTruth(const hil_GroundTruth& g) {
  ++counters_.messages_received;
  if (foxglove_ && g.sample_time_ns >= 0) foxglove_->PublishTime(static_cast<std::uint64_t>(g.sample_time_ns));
  if (const dds::Validation v = dds::Validate(g); !v.ok()) {
    BadTruth(g, v);
    return;
  }
  if (Lockstep()) {
    if (steps_.PutTruth(g) != node::StepAdmission::kAccepted) return;
  } else {
    if (pending_truth_) Evaluate(truth_);
    truth_ = g;
    pending_truth_ = true;
  }
  gaps_.Take(SequenceGaps::kGroundTruth, g.seq);
  if (t0_ns_ < 0) {
    t0_ns_ = Lockstep() ? 0 : g.sample_time_ns;
    if (bridge_) bridge_->SetTimeOrigin(t0_ns_);
  }
  Record(g);
}

void MonitorNode::PollAll() {
  hil_GroundTruth g;
  while (r_truth_.TakeOne(g)) TakeTruth(g);
  hil_SensorReadings s;
  while (r_sensors_ && r_sensors_->TakeOne(s)) {
    gaps_.Take(SequenceGaps::kSensorReadings, s.seq);
    sensors_ = s;
    have_sensors_ = true;
    ++counters_.messages_received;
    Record(s);
  }
  hil_WinchSpeedInstructions i;
  while (r_instr_ && r_instr_->TakeOne(i)) {
    gaps_.Take(SequenceGaps::kInstructions, i.seq);
    instr_ = i;
    have_instr_ = true;
    ++counters_.messages_received;
    if (series_) series_->TakeInstructions(i);
    Record(i);
  }
  hil_MissionStatus st;
  while (r_status_.TakeOne(st)) {
    ++counters_.messages_received;
    // Lockstep: kept by its step for the verdict of that instant (StepLockstep takes it).
    if (Lockstep() && steps_.PutStatus(st) != node::StepAdmission::kAccepted) continue;
    reactions_.TakeState(static_cast<std::uint8_t>(st.state), st.sample_time_ns * 1e-9);
    if (have_status_ && st.state != last_state_) {
      spdlog::info("mission: {} at t = {:.1f} s", MissionName(st.state), RigSeconds(st.sample_time_ns));
      if (bridge_) bridge_->ShowSoon();  // a new state is shown at once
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
    gaps_.Take(SequenceGaps::kWinchStates, ws.seq);
    states_ = ws;
    have_states_ = true;
    ++counters_.messages_received;
    if (series_) series_->TakeStates(ws);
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
    if (bridge_) bridge_->TakeAck(ack);
  }
  if (series_) {
    if (const auto e = series_->Flush(false)) OutputFailed("series", *e);
  }
  hil_Alarm a;
  while (r_alarm_.TakeOne(a)) {
    ++counters_.messages_received;
    Record(a);
    if (a.severity == hil_SEVERITY_CRITICAL) req_.AddCriticalAlarm();
    reactions_.TakeAlarm(a.code, static_cast<int>(a.severity), a.sample_time_ns * 1e-9);
    spdlog::info("alarm from {} (code {}, severity {}): {}", a.source, a.code, static_cast<int>(a.severity), a.text);
    if (bridge_) bridge_->TakeAlarm(a);
  }
  hil_FaultEvent fe;
  while (r_fault_.TakeOne(fe)) {
    ++counters_.messages_received;
    Record(fe);
    reactions_.TakeFault(fe.fault_index, fe.active, fe.sample_time_ns * 1e-9);
    if (bridge_) bridge_->TakeFault(fe);
    spdlog::info("fault {} ({} on {}) {} at t = {:.3f} s", fe.fault_index, fe.kind, fe.target,
                 fe.active ? "began" : "ended", RigSeconds(fe.sample_time_ns));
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
    const LivenessWatch::HealthNews news = liveness_.Take(h, Now());
    if (news.alarm) Raise(*news.alarm);
    if (news.back) spdlog::info("node {} is back", h.node_name);
    if (news.first && bridge_) bridge_->ShowSoon();
  }
}

void MonitorNode::StartFoxglove() {
  web::FoxgloveServerConfig c;
  c.address = o_.foxglove_address;
  c.port = static_cast<std::uint16_t>(o_.foxglove_port);
  c.name = o_.name;
  for (std::size_t i = 0; i < static_cast<std::size_t>(record::RecordedTopic::kCount); ++i) {
    const auto t = static_cast<record::RecordedTopic>(i);
    c.channels.push_back({static_cast<std::uint32_t>(i + 1), record::TopicRecorder::TopicName(t), "cdr",
                          record::TopicRecorder::TypeName(t), kHilIdlText, "omgidl"});
  }
  try {
    foxglove_ = std::make_unique<web::FoxgloveServer>(std::move(c));
  } catch (const web::FoxgloveServerError& e) {
    using S = web::FoxgloveServerError::Setting;
    if (e.setting() == S::kInsecureAddress)
      throw config::ConfigError(std::string("--foxglove-address: ") + e.what() +
                                ": use 127.0.0.1 and an SSH tunnel (or --no-foxglove)");
    const char* flag = e.setting() == S::kAddress ? "--foxglove-address" : "--foxglove-port";
    throw config::ConfigError(std::string(flag) + ": " + e.what() + " (or --no-foxglove)");
  }
  spdlog::info("foxglove: {} (Foxglove: Open connection, Foxglove WebSocket)", foxglove_->url());
}

void MonitorNode::StartPanel() {
  std::vector<web::Operator> operators;
  if (!o_.operators_file.empty()) {
    try {
      operators = web::LoadOperators(o_.operators_file);
    } catch (const web::OperatorsFileError& e) {
      throw config::ConfigError(std::string("--operators: ") + e.what());
    }
    for (const web::Operator& op : operators)
      if (!o_.token.empty() && op.name == web::kDefaultOperatorName)
        throw config::ConfigError("--token: '" + o_.operators_file + "' already names an operator '" +
                                  web::kDefaultOperatorName + "': expected --token or that operator, not both");
  } else if (o_.token.empty()) {
    o_.token = RandomToken();
  }
  if (o_.token.size() > web::kMaxOperatorTokenBytes)
    throw config::ConfigError("--token: a token of " + std::to_string(o_.token.size()) +
                              " bytes (not shown): expected 1 to " + std::to_string(web::kMaxOperatorTokenBytes) +
                              " bytes");
  const web::PanelLimits limits{p_.panel.min_target_depth_m, p_.panel.max_target_depth_m, p_.panel.min_speed_m_per_min,
                                p_.panel.max_speed_m_per_min};
  web::PanelServerConfig c;
  c.address = o_.http_address;
  c.port = static_cast<std::uint16_t>(o_.http_port);
  c.web_root = o_.web_root;
  c.tls = {o_.tls_cert, o_.tls_key, o_.tls_client_ca};
  c.token = o_.token;
  c.operators = operators;
  c.messages_per_s = o_.panel_messages_per_s;
  c.message_burst = static_cast<std::size_t>(o_.panel_message_burst);
  c.allowed_origins = o_.allowed_origins;
  c.hello_json = PanelHelloJson(sc_.name, node::ModeName(o_.mode), o_.panel_update_hz, limits, p_.planner);
  try {
    panel_ = std::make_unique<web::PanelServer>(
        c, [this](const std::string& client, const std::string& op, std::string text) {
          // Dropped only when the loop is far behind (a command then gets no answer).
          if (!inbox_.Post(client, op, std::move(text)))
            spdlog::warn("panel client {}: a message dropped: hil-monitor's inbox is full", client);
          ws_.Wake();
        });
  } catch (const web::PanelServerError& e) {
    using S = web::PanelServerError::Setting;
    if (e.setting() == S::kInsecureAddress)
      throw config::ConfigError(std::string("--http-address: ") + e.what() +
                                ": give --tls-cert FILE --tls-key FILE, or use 127.0.0.1");
    if (e.setting() == S::kTlsKey && o_.tls_key.empty())
      throw config::ConfigError(std::string("--tls-key: missing: ") + e.what());
    if (e.setting() == S::kTlsCert && o_.tls_cert.empty())
      throw config::ConfigError(std::string("--tls-cert: missing: ") + e.what());
    const char* flag = e.setting() == S::kWebRoot       ? "--web-root"
                       : e.setting() == S::kAddress     ? "--http-address"
                       : e.setting() == S::kTlsCert     ? "--tls-cert"
                       : e.setting() == S::kTlsKey      ? "--tls-key"
                       : e.setting() == S::kTlsClientCa ? "--tls-client-ca"
                                                        : "--http-port";
    throw config::ConfigError(std::string(flag) + ": " + e.what() + " (or --no-panel)");
  }
  panel_out_ = std::make_unique<ServerOutput>(*panel_);
  bridge_.emplace(*panel_out_, limits, o_.name + "/panel/", o_.panel_update_hz, [this](hil_MissionCommand& mc) {
    w_cmd_->Publish(mc, Now());  // recorded when the monitor's own reader takes it
    ++counters_.messages_sent;
  });
  std::string names;
  for (const web::Operator& op : operators) names += (names.empty() ? "" : ", ") + op.name;
  if (!o_.token.empty()) spdlog::info("panel: {} (operator token: {})", panel_->url(), o_.token);
  if (!names.empty()) spdlog::info("panel: {} (operators of {}: {})", panel_->url(), o_.operators_file, names);
  if (!o_.panel_file.empty()) {
    std::ofstream f(o_.panel_file, std::ios::trunc);
    if (!f) throw config::ConfigError("--panel-file: cannot open '" + o_.panel_file + "' for writing");
    ::chmod(o_.panel_file.c_str(), S_IRUSR | S_IWUSR);
    nlohmann::json j{{"url", panel_->url()}, {"port", panel_->port()}};
    if (!o_.token.empty()) j["token"] = o_.token;
    if (!operators.empty()) {
      j["operators_file"] = o_.operators_file;
      j["operators"] = nlohmann::json::array();
      for (const web::Operator& op : operators) j["operators"].push_back(op.name);
    }
    if (foxglove_) j["foxglove_url"] = foxglove_->url();
    f << j.dump() << "\n";
  }
  bridge_->Start();
}

/// Handles what the browsers sent, and sends the live view when it is due.
void MonitorNode::ServePanel(nanoseconds now) {
  bridge_->Serve(inbox_.TakeAll(), now, have_status_ ? status_.sample_time_ns : truth_.sample_time_ns);
  if (!bridge_->SnapshotDue(now)) return;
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
  si.samples_dropped = gaps_.lost();
  si.can_bus_load_pct = bus_load_pct_;
  si.updates_dropped = panel_->dropped();
  si.clients = panel_->clients();
  web::SnapshotBuilder b(si);
  for (const auto& [name, n] : liveness_.nodes()) b.AddNode({&n.health, n.seen && !n.lost});
  panel_->Retain("snapshot", b.Dump());
}

void MonitorNode::Evaluate(const hil_GroundTruth& g) {
  RequirementSample s;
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
  reactions_.TakeWinchSpeeds(g.winch_speed_m_per_min, s.t_s);
  PublishVerdict(g.sample_time_ns);
  AddRow(g);
}

template <typename T>
void MonitorNode::Record(const T& sample) {
  if (foxglove_) {
    const auto channel = static_cast<std::uint32_t>(record::TopicRecorder::TopicOf<T>()) + 1;
    if (foxglove_->Subscribed(channel))
      foxglove_->Publish(channel, static_cast<std::uint64_t>(std::max<std::int64_t>(0, sample.sample_time_ns)),
                         live_cdr_.Write(sample));
  }
  if (!rec_.IsOpen()) return;
  if (const record::Status st = rec_.Record(sample); !st) {
    // The recording ends here, closed as a valid file up to its last message (a full disk:
    // rig/record/mcap_writer.hpp); the run goes on, and fails for it.
    ++counters_.errors;
    OutputFailed("recording", st.message());
    if (const record::Status c = rec_.Close(); !c && c.message() != st.message())
      OutputFailed("recording", c.message());
  }
}

// An output file could not be written: a critical alarm (the verdict fails), hil-rig is told
// on the verdict channel, and the node exits with kExitOutputError.
void MonitorNode::OutputFailed(const char* what, const std::string& why) {
  const std::string text = std::string(what) + ": " + why;
  for (const std::string& e : output_errors_)
    if (e == text) return;
  output_errors_.push_back(text);
  spdlog::error("{}", text);
  Raise({hil_SEVERITY_CRITICAL, hil_ALARM_MONITOR_OUTPUT_FILE, text});
  OfferVerdict();
}

// hil/verdict samples of other participants: never the run's verdict (hil-rig takes the
// monitor's on its verdict channel); the first one raises an alarm, every one is counted.
void MonitorNode::WatchForeignVerdicts() {
  hil_Verdict v;
  dds_sample_info_t si;
  while (r_verdict_.TakeOne(v, &si)) {
    if (foreign_verdicts_++ == 0)
      Raise({hil_SEVERITY_ERROR, hil_ALARM_FOREIGN_VERDICT,
             fmt::format("a hil/verdict from another participant (scenario '{}', passed {}) was ignored: the run's "
                         "verdict is this monitor's",
                         static_cast<const char*>(v.scenario), v.passed ? "true" : "false")});
    OfferVerdict();
  }
}

VerdictReport MonitorNode::Report() const {
  VerdictReport r;
  r.verdict = verdict_;
  r.output_errors = output_errors_;
  r.foreign_verdicts = foreign_verdicts_;
  return r;
}

void MonitorNode::OfferVerdict() {
  if (verdict_out_) verdict_out_->Offer(Report(), Now());
}

void MonitorNode::PublishVerdict(std::int64_t t) {
  PackVerdict(req_, t, verdict_, &reactions_, &expect_, TimeOrigin());
  w_verdict_.Publish(verdict_, Now());
  ++counters_.messages_sent;
  Record(verdict_);
  OfferVerdict();
}

void MonitorNode::CheckNodes(nanoseconds now) {
  for (const MonitorAlarm& a : liveness_.Check(now, truth_.sample_time_ns)) Raise(a);
}

// Published on hil/alarm at the rig's time, under this node's name.
void MonitorNode::Raise(const MonitorAlarm& a) {
  alarms_.Raise(a.severity, a.code, nanoseconds(truth_.sample_time_ns), "%s", a.text.c_str());
}

void MonitorNode::StatusLine() {
  std::string nodes;
  for (const auto& [name, n] : liveness_.nodes()) nodes += fmt::format(" {}:{}", name, n.lost ? "LOST" : "ok");
  spdlog::info("t = {:.1f} s | {} | depth {:.2f} m (planned {:.2f}) | heel {:.3f} deg trim {:.3f} deg | verdict {} |{}",
               RigSeconds(truth_.sample_time_ns), have_status_ ? MissionName(status_.state) : "no status",
               truth_.depth_m, status_.planned_depth_m, truth_.heel_rad * kDegPerRad, truth_.trim_rad * kDegPerRad,
               req_.Passed() ? "pass" : "not (yet) passed", nodes);
  spdlog::debug("matched writers: status {}, truth {}, accepted status {}", r_status_.MatchedWriters(),
                r_truth_.MatchedWriters(), r_status_.accepted());
  if (r_status_.rejected() + r_truth_.rejected() > 0)
    spdlog::warn("rejected samples: mission status {} ({}), ground truth {}", r_status_.rejected(),
                 r_status_.last_rejection().ToString(), r_truth_.rejected());
}

// What the ports took in and did not use (docs/icd.md, "Input accounting"), and the node's health.
void MonitorNode::PublishHealth(nanoseconds t) {
  counters_.inputs[port_truth_].extra = steps_.truth_refused();
  node::PortInputCounts& status = counters_.inputs[port_status_];
  status.malformed = r_status_.rejected();
  status.extra = steps_.status_refused();
  counters_.inputs[port_verdict_].foreign = foreign_verdicts_;
  counters_.rejected_samples = r_truth_.rejected() + r_status_.rejected() + r_alarm_.rejected() + r_health_.rejected() +
                               (r_sensors_ ? r_sensors_->rejected() : 0) + (r_instr_ ? r_instr_->rejected() : 0) +
                               (r_states_ ? r_states_->rejected() : 0) + r_busload_.rejected();
  health_.Publish(hil_NODE_RUNNING, stats_, 0, counters_, t, Now());
}

}  // namespace hil::rig
