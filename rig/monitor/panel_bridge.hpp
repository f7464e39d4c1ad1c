// Between the web panel's browsers and the rig (docs/operating.md, "The panel"): the messages
// the browsers sent, checked (rig/web/panel_protocol.hpp), the operators' commands to hil-master
// on hil/mission_command, hil-master's answers back to the browser that asked, the alarm list
// and the command log the panel shows.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "config/params.hpp"
#include "hil.h"
#include "rig/web/panel_protocol.hpp"

namespace hil::rig {

/// Where the panel's replies and views go: the panel server (rig/web/panel_server.hpp), or a
/// test's record of them.
class PanelOutput {
 public:
  virtual ~PanelOutput() = default;
  /// A reply to one browser.
  virtual void SendTo(const std::string& client, std::string json) = 0;
  /// The latest view under `key`, for every browser now and later.
  virtual void Retain(const std::string& key, std::string json) = 0;
};

/// A message from a browser, waiting for the node's loop.
struct PanelInbound {
  std::string client;         ///< the panel server's client id ("c1", ...)
  std::string operator_name;  ///< the operator whose token the session gave ("": a viewer)
  std::string text;
};

/// The messages the panel server's thread hands over to the node's loop; at most kMax wait,
/// more are dropped. Viewers' messages fill at most kMaxViewerMessages of them: the rest is kept
/// for operators', so that many viewers sending at once cannot push an operator's command out.
class PanelInbox {
 public:
  static constexpr std::size_t kMax = 256;
  static constexpr std::size_t kMaxViewerMessages = 192;
  /// From any thread. False: the inbox was full (for a viewer: held kMaxViewerMessages) and
  /// the message dropped.
  bool Post(std::string client, std::string operator_name, std::string text);
  /// Every message waiting, oldest first; the inbox is then empty.
  std::vector<PanelInbound> TakeAll();

 private:
  std::mutex mu_;
  std::vector<PanelInbound> messages_;
};

/// The panel's side of the rig, driven by the node's loop with its time.
class PanelBridge {
 public:
  /// A command hil-master has not answered within this is reported refused ("no answer").
  static constexpr std::chrono::nanoseconds kAckTimeout = std::chrono::seconds(5);

  /// Sends a command to hil-master (hil/mission_command); the writer may stamp it.
  using CommandSink = std::function<void(hil_MissionCommand&)>;

  /// `issuer_prefix`: the commands' issuer before the operator's name ("hil-monitor/panel/": a
  /// command of alice's is "hil-monitor/panel/alice"; a viewer's refused message is logged under
  /// the prefix and "viewer-" and its client id);
  /// `update_hz`: live-view updates per second.
  PanelBridge(PanelOutput& out, const web::PanelLimits& limits, std::string issuer_prefix, double update_hz,
              CommandSink send);

  /// Shows the (empty) alarm list and command log.
  void Start();

  /// Rig time for people starts at `t0_ns` (the alarm list's times); before: at 0.
  void SetTimeOrigin(std::int64_t t0_ns) { t0_ns_ = t0_ns; }

  /// Handles `messages` at wall-clock time `now` (a command sent is stamped `command_time_ns`),
  /// then refuses the commands left unanswered for kAckTimeout.
  void Serve(std::vector<PanelInbound> messages, std::chrono::nanoseconds now, std::int64_t command_time_ns);

  /// hil-master's answer to a command: back to the browser that sent it, if it was the panel's.
  void TakeAck(const hil_MissionAck& a);

  /// An alarm of the rig, shown in the list.
  void TakeAlarm(const hil_Alarm& a);
  /// A fault began or ended: shown in the fault list and as marks on the charts.
  void TakeFault(const hil_FaultEvent& e);

  /// The live view is due at `now` (then the next is one update period later).
  bool SnapshotDue(std::chrono::nanoseconds now);
  /// The next live view goes out at once (a new mission state, a new node).
  void ShowSoon() { next_snapshot_ = std::chrono::nanoseconds(0); }
  /// When the next live view is due.
  std::chrono::nanoseconds next_snapshot() const { return next_snapshot_; }

  /// Commands waiting for hil-master's answer.
  std::size_t pending_commands() const { return pending_.size(); }

 private:
  struct PendingCommand {
    std::string client, request_id;
    std::chrono::nanoseconds sent;
  };
  void Handle(const PanelInbound& m, std::chrono::nanoseconds now, std::int64_t command_time_ns);

  PanelOutput& out_;
  web::PanelLimits limits_;
  std::string issuer_prefix_;
  std::chrono::nanoseconds update_period_;
  CommandSink send_;
  web::AlarmList alarms_;
  web::FaultList faults_;
  web::CommandLog commands_;
  std::map<std::uint64_t, PendingCommand> pending_;
  std::uint64_t next_command_id_ = 1;
  std::int64_t t0_ns_ = 0;
  std::chrono::nanoseconds next_snapshot_{0};
};

/// The panel's hello message: the scenario, the mode, the update rate, the command limits and
/// the attitude limits in degrees (rounded to 0.001).
std::string PanelHelloJson(std::string_view scenario, std::string_view mode, double update_hz,
                           const web::PanelLimits& limits, const config::DivePlannerParams& planner);

}  // namespace hil::rig
