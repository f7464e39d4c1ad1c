// Node liveness: which nodes of the rig publish their health (hil/node_health), which stopped,
// and which overran their loops.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hil.h"
#include "rig/monitor/monitor_alarm.hpp"

namespace hil::rig {

/// Watches the other nodes' health. A node whose health stopped for the timeout is reported
/// once: in real time of wall-clock time; in lockstep of simulated time (every node reports
/// every health period of it), so that a rig that stands still (a slow host, a paused node)
/// loses no one: a stuck step is the lockstep watchdog's to name.
class LivenessWatch {
 public:
  /// Alarm code: a node stopped publishing its health (critical).
  static constexpr std::uint32_t kAlarmNodeStopped = hil_ALARM_NODE_STOPPED;
  /// Alarm code: a node's overrun count went up (warning).
  static constexpr std::uint32_t kAlarmOverrun = hil_ALARM_NODE_OVERRUNS;

  /// What is known of one node.
  struct Node {
    bool seen = false, lost = false;
    std::uint64_t overruns = 0;
    std::chrono::nanoseconds last{0};  ///< wall-clock time its last health was taken
    hil_NodeHealth health{};           ///< its last health
  };

  /// What a health sample changed.
  struct HealthNews {
    bool first = false;                 ///< the node's first health
    bool back = false;                  ///< the node had been reported stopped
    std::optional<MonitorAlarm> alarm;  ///< its overruns went up
  };

  /// `own_name`: this monitor, whose own health is never judged; `timeout_s`: silence that
  /// stops a node; `simulated_time`: judge by the health samples' times (lockstep).
  LivenessWatch(std::string own_name, double timeout_s, bool simulated_time);

  /// A health sample `h`, taken at wall-clock time `now`.
  HealthNews Take(const hil_NodeHealth& h, std::chrono::nanoseconds now);

  /// The nodes that stopped since the last check, as alarms: at wall-clock time `now` and rig
  /// (simulated) time `sim_ns`.
  std::vector<MonitorAlarm> Check(std::chrono::nanoseconds now, std::int64_t sim_ns);

  /// Every node seen (or named by a health sample), by name.
  const std::map<std::string, Node>& nodes() const { return nodes_; }

 private:
  std::string own_name_;
  double timeout_s_;
  std::chrono::nanoseconds timeout_;
  bool simulated_time_;
  std::map<std::string, Node> nodes_;
};

}  // namespace hil::rig
