// hil-monitor's node: the monitoring center's components (rig/monitor) wired to DDS, the
// recording, the verdict channel and the web panel's server.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/params.hpp"
#include "config/scenario.hpp"
#include "interfaces/dds/dds.hpp"
#include "interfaces/node/alarm.hpp"
#include "interfaces/node/health.hpp"
#include "interfaces/node/lockstep.hpp"
#include "interfaces/node/node.hpp"
#include "rig/monitor/liveness_watch.hpp"
#include "rig/monitor/lockstep_inputs.hpp"
#include "rig/monitor/monitor_alarm.hpp"
#include "rig/monitor/panel_bridge.hpp"
#include "rig/monitor/reactions.hpp"
#include "rig/monitor/requirements.hpp"
#include "rig/monitor/sequence_gaps.hpp"
#include "rig/monitor/series_writer.hpp"
#include "rig/monitor/verdict_channel.hpp"
#include "rig/record/topic_recorder.hpp"
#include "rig/web/foxglove_server.hpp"
#include "rig/web/panel_server.hpp"

namespace hil::rig {

/// hil-monitor's command line.
struct MonitorOptions : node::NodeOptions {
  std::string scenario_path;
  double truth_period_s = 0.1;
  double status_period_s = 5.0;
  double node_timeout_s = 3.0;
  std::string record_path;  ///< MCAP recording of every topic ("" : none)
  std::string series_path;  ///< CSV time series for the run report ("" : none)
  // The web panel (docs/operating.md, "The panel").
  bool panel = true;
  std::string http_address = "127.0.0.1";
  int http_port = 8080;  ///< 0: any free port
  std::string web_root;
  std::string
      token;  ///< operator kDefaultOperatorName's token; "" : a random one, printed at start, unless operators_file
  std::string tls_cert;        ///< PEM certificate (chain): the panel is served over https and wss; "" : http
  std::string tls_key;         ///< its PEM private key
  std::string tls_client_ca;   ///< PEM CA of operators' client certificates (CN: the operator's name); "" : none
  std::string operators_file;  ///< the operators and their tokens (rig/web/operators.hpp); "" : only `token`
  double panel_messages_per_s = web::PanelServerConfig{}.messages_per_s;               ///< per session; 0: no limit
  int panel_message_burst = static_cast<int>(web::PanelServerConfig{}.message_burst);  ///< messages at once per session
  std::vector<std::string> allowed_origins;
  std::string panel_file;         ///< write {"url","port","token"} here (mode 0600)
  double panel_update_hz = 20.0;  ///< live-view snapshots per second (wall clock)
  // The Foxglove WebSocket (docs/operating.md, "Foxglove"), on the panel's address.
  bool foxglove = true;
  int foxglove_port = 0;                       ///< 0: any free port (see --panel-file); Foxglove's own default is 8765
  std::string foxglove_address = "127.0.0.1";  ///< a loopback address: the Foxglove WebSocket has no TLS
  int verdict_fd = -1;  ///< hil-rig's verdict channel (rig/monitor/verdict_channel.hpp); -1: none
};

/// The monitoring center. Subscribes to every topic, shows a live status line, evaluates Section
/// II.E's requirements as the run goes and publishes the verdict on hil/verdict and to hil-rig;
/// raises alarms for a node that stops publishing its health and for a loop that overruns. In
/// lockstep it takes part at every ground-truth sample, so the verdict is the same in every run.
class MonitorNode {
 public:
  /// Opens the output files and the panel; config::ConfigError names the option at fault.
  /// `wall` is the node's wall time (publish stamps, liveness in real time, the panel's pace).
  MonitorNode(const MonitorOptions& o, const config::Params& p, const config::Scenario& sc, time::Clock& wall);
  ~MonitorNode();

  /// Runs until a stop is requested; the node's exit code.
  int Run();

 private:
  enum Token : dds_attach_t { kTruth = 1, kStatus, kAlarm, kHealth, kAck };
  class ServerOutput;

  bool Lockstep() const { return o_.mode == node::Mode::kLockstep; }
  void WriteRunMetadata(const MonitorOptions& o, const config::Scenario& sc);
  /// Every sample of the 200 Hz topics is needed: for the recording, the series, or the
  /// scenario's expectations (judged on the series' rows).
  bool Recording() const { return !o_.record_path.empty() || !o_.series_path.empty() || !sc_.expectations.empty(); }
  dds::TopicKind StreamKind() const;
  std::chrono::nanoseconds Now() const { return mono_.Now(); }
  double RigSeconds(std::int64_t t_ns) const;
  /// RigSeconds' origin, s: 0 in lockstep (and before the first ground truth).
  double TimeOrigin() const;

  void StartPanel();
  void ServePanel(std::chrono::nanoseconds now);
  void PollAll();
  void TakeTruth(const hil_GroundTruth& g);
  bool EvaluatePending();
  bool StepLockstep();
  void BadTruth(const hil_GroundTruth& g, const dds::Validation& v);
  void Evaluate(const hil_GroundTruth& g);
  void AddRow(const hil_GroundTruth& g);
  void Finish();
  template <typename T>
  void Record(const T& sample);
  void OutputFailed(const char* what, const std::string& why);
  void WatchForeignVerdicts();
  VerdictReport Report() const;
  void OfferVerdict();
  void PublishVerdict(std::int64_t t);
  void CheckNodes(std::chrono::nanoseconds now);
  void Raise(const MonitorAlarm& a);
  void StatusLine();
  void PublishHealth(std::chrono::nanoseconds t);

  MonitorOptions o_;
  config::Params p_;
  config::Scenario sc_;
  RequirementsMonitor req_;
  ReactionMonitor reactions_;  ///< the scenario's reactions to its faults
  ExpectationMonitor expect_;  ///< the scenario's expectations, on the series' rows
  /// Hands each series row, with the latest CAN bus load, to expect_.
  struct ExpectationFeed : SeriesRowSink {
    explicit ExpectationFeed(MonitorNode& n) : node(n) {}
    void TakeRow(const SeriesRow& row) override;
    MonitorNode& node;
  };
  ExpectationFeed expect_feed_{*this};
  time::Clock& mono_;  ///< wall time, handed in
  dds::Participant part_;
  dds::WaitSet ws_;
  dds::Topic<hil_GroundTruth> t_truth_;
  dds::Topic<hil_SensorReadings> t_sensors_;
  dds::Topic<hil_WinchSpeedInstructions> t_instr_;
  dds::Topic<hil_MissionStatus> t_status_;
  dds::Topic<hil_WinchStates> t_states_;
  dds::Topic<hil_Alarm> t_alarm_;
  dds::Topic<hil_FaultEvent> t_fault_;
  dds::Topic<hil_NodeHealth> t_health_;
  dds::Topic<hil_Verdict> t_verdict_;
  dds::Topic<hil_MissionCommand> t_cmd_;
  dds::Topic<hil_MissionAck> t_ack_;
  dds::Topic<hil_CanBusLoad> t_busload_;
  dds::Reader<hil_GroundTruth> r_truth_;
  /// The 200 Hz topics and the sensor readings: in real time always; in lockstep only when
  /// recording or writing the series.
  std::optional<dds::Reader<hil_SensorReadings>> r_sensors_;
  std::optional<dds::Reader<hil_WinchSpeedInstructions>> r_instr_;
  dds::Reader<hil_MissionStatus> r_status_;
  std::optional<dds::Reader<hil_WinchStates>> r_states_;
  dds::Reader<hil_Alarm> r_alarm_;
  dds::Reader<hil_FaultEvent> r_fault_;
  std::optional<dds::Reader<hil_MissionCommand>> r_cmd_;  ///< recording only
  std::optional<dds::Reader<hil_MissionAck>> r_ack_;      ///< recording or the panel
  dds::Reader<hil_NodeHealth> r_health_;
  dds::Reader<hil_CanBusLoad> r_busload_;  ///< the simulator's measured CAN bus load
  dds::Reader<hil_Verdict> r_verdict_;     ///< others' verdicts: never taken for the run's, only alarmed
  std::optional<double> bus_load_pct_;
  dds::Writer<hil_Verdict> w_verdict_;
  node::AlarmPublisher alarms_;
  node::HealthPublisher health_;
  std::optional<node::LockstepParticipant> lockstep_;
  std::chrono::nanoseconds step_period_;
  std::int64_t truth_every_;
  hil_GroundTruth truth_{};
  bool pending_truth_ = false;           ///< real time: a ground truth not evaluated yet
  std::int64_t next_health_sim_ns_ = 0;  ///< lockstep: simulated time of the next own NodeHealth
  hil_MissionState last_state_{};        ///< for the log line on a change
  /// Lockstep: the ground truth (every ground-truth period) and mission status by step.
  LockstepInputs steps_;
  std::size_t port_truth_ = 0, port_status_ = 0, port_verdict_ = 0;  ///< counters_.inputs' ports
  hil_SensorReadings sensors_{};
  hil_WinchSpeedInstructions instr_{};
  hil_MissionStatus status_{};
  hil_WinchStates states_{};
  bool have_sensors_ = false, have_instr_ = false, have_status_ = false, have_states_ = false;
  LivenessWatch liveness_;
  SequenceGaps gaps_;
  hil_Verdict verdict_{};
  time::LoopStats stats_;
  node::HealthCounters counters_;
  record::TopicRecorder rec_;
  std::vector<std::string> output_errors_;           ///< files that could not be written ("recording: ...")
  std::uint64_t foreign_verdicts_ = 0;               ///< hil/verdict samples of other participants
  std::optional<VerdictChannelWriter> verdict_out_;  ///< hil-rig's verdict channel
  std::optional<SeriesWriter> series_;               ///< with the series file, or for the expectations alone
  /// Rig time's origin for people (series, panel, status lines), ns: 0 in lockstep, the first
  /// ground truth in real time; -1 before.
  std::int64_t t0_ns_ = -1;
  // The web panel.
  std::optional<dds::Writer<hil_MissionCommand>> w_cmd_;  ///< panel only
  PanelInbox inbox_;
  std::unique_ptr<ServerOutput> panel_out_;
  std::optional<PanelBridge> bridge_;
  std::unique_ptr<web::PanelServer> panel_;  ///< its thread stops before the above go
  // The Foxglove live view: every sample the monitor takes, as the CDR DDS carries, to the
  // clients that subscribe to its topic.
  void StartFoxglove();
  dds::CdrWriter live_cdr_;
  std::unique_ptr<web::FoxgloveServer> foxglove_;  ///< last: its thread stops first
};

}  // namespace hil::rig
