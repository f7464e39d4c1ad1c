#include "rig/monitor/liveness_watch.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace hil::rig {

LivenessWatch::LivenessWatch(std::string own_name, double timeout_s, bool simulated_time)
    : own_name_(std::move(own_name)),
      timeout_s_(timeout_s),
      timeout_(std::llround(timeout_s * 1e9)),
      simulated_time_(simulated_time) {}

LivenessWatch::HealthNews LivenessWatch::Take(const hil_NodeHealth& h, std::chrono::nanoseconds now) {
  HealthNews news;
  Node& n = nodes_[h.node_name];
  if (n.seen && h.overruns > n.overruns) {
    char text[sizeof(hil_Alarm::text)];
    std::snprintf(text, sizeof text, "%s overran its loop %llu times (total %llu)", h.node_name,
                  static_cast<unsigned long long>(h.overruns - n.overruns),
                  static_cast<unsigned long long>(h.overruns));
    news.alarm = MonitorAlarm{hil_SEVERITY_WARNING, kAlarmOverrun, text};
  }
  news.back = n.lost;
  news.first = !n.seen;
  n.seen = true;
  n.lost = false;
  n.overruns = h.overruns;
  n.last = now;
  n.health = h;
  return news;
}

std::vector<MonitorAlarm> LivenessWatch::Check(std::chrono::nanoseconds now, std::int64_t sim_ns) {
  std::vector<MonitorAlarm> alarms;
  for (auto& [name, n] : nodes_) {
    if (name == own_name_) continue;  // its own health is the one it publishes
    const bool silent = simulated_time_ ? sim_ns - n.health.sample_time_ns > timeout_.count() : now - n.last > timeout_;
    if (n.seen && !n.lost && silent) {
      n.lost = true;
      char text[sizeof(hil_Alarm::text)];
      std::snprintf(text, sizeof text, "node %s stopped: no health for %.1f s of %s time", name.c_str(), timeout_s_,
                    simulated_time_ ? "simulated" : "wall-clock");
      alarms.push_back({hil_SEVERITY_CRITICAL, kAlarmNodeStopped, text});
    }
  }
  return alarms;
}

}  // namespace hil::rig
