// hil-monitor: the simulation monitoring center. Subscribes to every topic, shows a live status
// line, evaluates Section II.E's requirements as the run goes (RequirementsMonitor) and publishes
// the verdict on hil/verdict for hil-rig; raises alarms for a node that stops publishing its
// health and for a loop that overruns. In lockstep it takes part at every ground-truth sample,
// so the verdict is the same in every run of a scenario.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstring>
#include <map>
#include <optional>

#include "config/params_loader.hpp"
#include "config/scenario.hpp"
#include "interfaces/dds/dds.hpp"
#include "interfaces/node/health.hpp"
#include "interfaces/node/lockstep.hpp"
#include "interfaces/node/node.hpp"
#include "rig/monitor/requirements.hpp"

namespace {

using namespace hil;
using std::chrono::nanoseconds;
constexpr double kDeg = 180.0 / 3.14159265358979323846;

enum Token : dds_attach_t { kTruth = 1, kStatus, kAlarm, kHealth };

struct Options : node::NodeOptions {
  std::string scenario_path;
  double truth_period_s = 0.1;
  double status_period_s = 5.0;
  double node_timeout_s = 3.0;
};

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
        t_health_(part_), t_verdict_(part_),
        r_truth_(part_, t_truth_, StreamQos()),
        r_status_(part_, t_status_),
        r_alarm_(part_, t_alarm_),
        r_health_(part_, t_health_),
        w_verdict_(part_, t_verdict_),
        w_alarm_(part_, t_alarm_),
        health_(part_, o.name, hil_ROLE_MONITOR, nanoseconds(0)),
        step_period_(ToNs(p.rates.speed_period_s)),
        truth_every_(std::max<std::int64_t>(1, std::llround(o.truth_period_s / p.rates.speed_period_s))) {
    // The 200 Hz topics (instructions, winch states) and the sensor readings wake nothing: they
    // are taken, for the live view, whenever the 10 Hz ground truth or an event wakes the loop.
    // In lockstep the 200 Hz topics are not subscribed at all: every extra reader of a per-step
    // sample costs the whole rig a process wake-up per step (docs/operating.md).
    if (!Lockstep()) {
      r_sensors_.emplace(part_, t_sensors_, dds::Qos(dds::TopicKind::kStream));
      r_instr_.emplace(part_, t_instr_, dds::Qos(dds::TopicKind::kStream));
      r_states_.emplace(part_, t_states_, dds::Qos(dds::TopicKind::kStream));
    }
    ws_.Attach(r_truth_, kTruth);
    ws_.Attach(r_status_, kStatus);
    ws_.Attach(r_alarm_, kAlarm);
    ws_.Attach(r_health_, kHealth);
    if (Lockstep()) lockstep_.emplace(part_, o.name);
    std::strncpy(verdict_.scenario, sc.name.c_str(), sizeof(verdict_.scenario) - 1);
  }

  int Run() {
    if (Lockstep()) lockstep_->Join(mono_.Now());
    PublishHealth(nanoseconds(0));
    spdlog::info("monitoring scenario '{}' ({})", sc_.name, node::ModeName(o_.mode));
    nanoseconds next_status = mono_.Now() + ToNs(o_.status_period_s);
    nanoseconds next_health = mono_.Now();
    hil_GroundTruth gt{};
    while (!node::StopRequested()) {
      PollAll();
      // A ground-truth sample the reader rejected (the plant left the documented ranges) is a
      // critical alarm; in lockstep the step it belonged to is reported done all the same, so
      // that the run ends with a verdict instead of a watchdog.
      if (r_truth_.rejected() > truth_rejected_) {
        truth_rejected_ = r_truth_.rejected();
        req_.AddCriticalAlarm();
        Alarm(hil_SEVERITY_CRITICAL, 52, "ground truth out of its documented range: %s",
              r_truth_.last_rejection().ToString().c_str());
        if (Lockstep() && !pending_truth_) {
          const std::int64_t k = lockstep_->next_step();
          PublishVerdict(k * step_period_.count());
          lockstep_->DoneAt(k, k * step_period_.count(), k + truth_every_, 0, mono_.Now());
        }
      }
      if (pending_truth_) {
        gt = truth_;
        // In lockstep the other data of this instant are waited for (they are on their way);
        // in real time the latest of each is used.
        if (!Lockstep() || Complete(gt.sample_time_ns)) {
          pending_truth_ = false;
          Evaluate(gt);
          if (Lockstep()) {
            const std::int64_t k = gt.sample_time_ns / step_period_.count();
            lockstep_->DoneAt(k, gt.sample_time_ns, k + truth_every_, 0, mono_.Now());
          }
          continue;
        }
      }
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
      ws_.Wait(std::chrono::milliseconds(100));
    }
    StatusLine();
    health_.Leave();
    spdlog::info("stopped");
    return 0;
  }

 private:
  bool Lockstep() const { return o_.mode == node::Mode::kLockstep; }
  dds::Qos StreamQos() const {
    return dds::Qos(o_.mode == node::Mode::kLockstep ? dds::TopicKind::kStreamReliable : dds::TopicKind::kStream);
  }

  // The verdict of an instant needs the ground truth and the mission status of that instant
  // (both at the ground-truth period); the other topics are for the live view only.
  bool Complete(std::int64_t t) const { return have_status_ && status_.sample_time_ns >= t; }

  void PollAll() {
    hil_GroundTruth g;
    while (r_truth_.TakeOne(g)) {
      if (pending_truth_ && !Lockstep()) Evaluate(truth_);
      truth_ = g;
      pending_truth_ = true;
      ++counters_.messages_received;
    }
    hil_SensorReadings s;
    while (r_sensors_ && r_sensors_->TakeOne(s)) {
      sensors_ = s;
      have_sensors_ = true;
      ++counters_.messages_received;
    }
    hil_WinchSpeedInstructions i;
    while (r_instr_ && r_instr_->TakeOne(i)) {
      instr_ = i;
      have_instr_ = true;
      ++counters_.messages_received;
    }
    hil_MissionStatus st;
    while (r_status_.TakeOne(st)) {
      if (have_status_ && st.state != status_.state)
        spdlog::info("mission: {} at t = {:.1f} s", MissionName(st.state), st.sample_time_ns * 1e-9);
      status_ = st;
      have_status_ = true;
      ++counters_.messages_received;
    }
    hil_WinchStates ws;
    while (r_states_ && r_states_->TakeOne(ws)) {
      states_ = ws;
      ++counters_.messages_received;
    }
    hil_Alarm a;
    while (r_alarm_.TakeOne(a)) {
      ++counters_.messages_received;
      if (a.severity == hil_SEVERITY_CRITICAL) req_.AddCriticalAlarm();
      spdlog::info("alarm from {} (code {}, severity {}): {}", a.source, a.code, static_cast<int>(a.severity), a.text);
    }
    hil_NodeHealth h;
    while (r_health_.TakeOne(h)) {
      ++counters_.messages_received;
      NodeSeen& n = nodes_[h.node_name];
      if (n.seen && h.overruns > n.overruns)
        Alarm(hil_SEVERITY_WARNING, 51, "%s overran its loop %llu times (total %llu)", h.node_name,
              static_cast<unsigned long long>(h.overruns - n.overruns), static_cast<unsigned long long>(h.overruns));
      if (n.lost) spdlog::info("node {} is back", h.node_name);
      n.seen = true;
      n.lost = false;
      n.overruns = h.overruns;
      n.last = mono_.Now();
      n.health = h;
    }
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
  }

  static void Fill(hil_AbsStats& o, const rig::AbsStatistics& s) {
    o.avg = s.avg();
    o.max = s.max;
    o.min = s.min;
    o.count = s.count;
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
  }

  // A node whose health stopped for node_timeout_s (wall clock) is reported once.
  void CheckNodes(nanoseconds now) {
    for (auto& [name, n] : nodes_) {
      if (n.seen && !n.lost && now - n.last > ToNs(o_.node_timeout_s)) {
        n.lost = true;
        Alarm(hil_SEVERITY_CRITICAL, 50, "node %s stopped: no health for %.1f s", name.c_str(), o_.node_timeout_s);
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
                 truth_.sample_time_ns * 1e-9, have_status_ ? MissionName(status_.state) : "no status",
                 truth_.depth_m, status_.planned_depth_m, truth_.heel_rad * kDeg, truth_.trim_rad * kDeg,
                 req_.Passed() ? "pass" : "not (yet) passed", nodes);
    spdlog::debug("matched writers: status {}, truth {}, accepted status {}", r_status_.MatchedWriters(), r_truth_.MatchedWriters(), r_status_.accepted());
    if (r_status_.rejected() + r_truth_.rejected() > 0)
      spdlog::warn("rejected samples: mission status {} ({}), ground truth {}", r_status_.rejected(),
                   r_status_.last_rejection().ToString(), r_truth_.rejected());
  }

  void PublishHealth(nanoseconds t) {
    counters_.rejected_samples = r_truth_.rejected() + r_status_.rejected() + r_alarm_.rejected() + r_health_.rejected() +
                                 (r_sensors_ ? r_sensors_->rejected() : 0) + (r_instr_ ? r_instr_->rejected() : 0) +
                                 (r_states_ ? r_states_->rejected() : 0);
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
  dds::Reader<hil_GroundTruth> r_truth_;
  std::optional<dds::Reader<hil_SensorReadings>> r_sensors_;        ///< real time only
  std::optional<dds::Reader<hil_WinchSpeedInstructions>> r_instr_;  ///< real time only
  dds::Reader<hil_MissionStatus> r_status_;
  std::optional<dds::Reader<hil_WinchStates>> r_states_;            ///< real time only
  dds::Reader<hil_Alarm> r_alarm_;
  dds::Reader<hil_NodeHealth> r_health_;
  dds::Writer<hil_Verdict> w_verdict_;
  dds::Writer<hil_Alarm> w_alarm_;
  node::HealthPublisher health_;
  std::optional<node::LockstepParticipant> lockstep_;
  nanoseconds step_period_;
  std::int64_t truth_every_;
  hil_GroundTruth truth_{};
  bool pending_truth_ = false;
  std::uint64_t truth_rejected_ = 0;
  hil_SensorReadings sensors_{};
  hil_WinchSpeedInstructions instr_{};
  hil_MissionStatus status_{};
  hil_WinchStates states_{};
  bool have_sensors_ = false, have_instr_ = false, have_status_ = false;
  std::map<std::string, NodeSeen> nodes_;
  hil_Verdict verdict_{};
  time::LoopStats stats_;
  node::HealthCounters counters_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-monitor: the monitoring center (live status, Section II.E's verdict, node alarms)", "hil-monitor"};
  Options o;
  node::AddCommonOptions(app, o, "hil-monitor", false);
  app.add_option("--scenario", o.scenario_path, "scenario file: name and pass criteria (default: built in)")
      ->check(CLI::ExistingFile);
  app.add_option("--truth-period", o.truth_period_s, "hil/ground_truth period of the simulator, s")
      ->check(CLI::Range(0.001, 1.0))->capture_default_str();
  app.add_option("--status-period", o.status_period_s, "seconds between status lines")
      ->check(CLI::Range(0.1, 3600.0))->capture_default_str();
  app.add_option("--node-timeout", o.node_timeout_s, "a node silent for this long (s) is reported stopped")
      ->check(CLI::Range(0.5, 60.0))->capture_default_str();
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
