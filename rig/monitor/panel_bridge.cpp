#include "rig/monitor/panel_bridge.hpp"
#include "config/units.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <utility>
#include <variant>

namespace hil::rig {
namespace {

/// `v` rounded to 0.001 (degrees from radians, for display).
double Round3(double v) { return std::round(v * 1000.0) / 1000.0; }

}  // namespace

bool PanelInbox::Post(std::string client, std::string operator_name, std::string text) {
  const std::lock_guard<std::mutex> lock(mu_);
  if (messages_.size() >= (operator_name.empty() ? kMaxViewerMessages : kMax)) return false;
  messages_.push_back({std::move(client), std::move(operator_name), std::move(text)});
  return true;
}

std::vector<PanelInbound> PanelInbox::TakeAll() {
  std::vector<PanelInbound> in;
  const std::lock_guard<std::mutex> lock(mu_);
  in.swap(messages_);
  return in;
}

PanelBridge::PanelBridge(PanelOutput& out, const web::PanelLimits& limits, std::string issuer_prefix, double update_hz,
                         CommandSink send)
    : out_(out),
      limits_(limits),
      issuer_prefix_(std::move(issuer_prefix)),
      update_period_(std::llround(1.0 / update_hz * 1e9)),
      send_(std::move(send)) {}

void PanelBridge::Start() {
  out_.Retain("alarms", alarms_.Json(std::max<std::int64_t>(t0_ns_, 0)));
  out_.Retain("commands", commands_.Json());
}

void PanelBridge::Serve(std::vector<PanelInbound> messages, std::chrono::nanoseconds now,
                        std::int64_t command_time_ns) {
  for (const PanelInbound& m : messages) {
    // Whatever a browser sends, the monitor (its verdict, its recording, the panel's emergency
    // stop) goes on: a message that throws is refused with an error reply.
    try {
      Handle(m, now, command_time_ns);
    } catch (const std::exception& e) {
      spdlog::warn("panel {}: refused a message that could not be handled: {}", m.client, e.what());
      out_.SendTo(m.client, R"({"type":"error","reason":"message not understood"})");
    }
  }
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (now - it->second.sent < kAckTimeout) {
      ++it;
      continue;
    }
    const std::string why = fmt::format("no answer from hil-master within {} s", kAckTimeout.count() / 1000000000);
    spdlog::warn("panel: command {}: {}", it->first, why);
    out_.SendTo(it->second.client, web::CommandResultJson(it->second.request_id, it->first, false, "master", why));
    commands_.Resolve(it->first, false, why);
    out_.Retain("commands", commands_.Json());
    it = pending_.erase(it);
  }
}

void PanelBridge::Handle(const PanelInbound& m, std::chrono::nanoseconds now, std::int64_t command_time_ns) {
  // Who sent it: the operator by name (the command's issuer, the log, the command log and the
  // alarm list name them), or a viewer by its client id.
  const std::string issuer = issuer_prefix_ + (m.operator_name.empty() ? "viewer-" + m.client : m.operator_name);
  const web::ParseResult r = web::ParseClientMessage(m.text, limits_);
  if (!r.message) {
    spdlog::warn("panel {}: refused a message: {}", issuer, r.error);
    if (r.type == "command") {
      out_.SendTo(m.client, web::CommandResultJson(r.request_id, 0, false, "panel", r.error));
      commands_.AddRefused(issuer, r.kind, r.error);
      out_.Retain("commands", commands_.Json());
    } else {
      out_.SendTo(m.client, web::ErrorJson(r.error));
    }
    return;
  }
  if (std::holds_alternative<web::AuthRequest>(*r.message)) return;  // answered by the server
  if (m.operator_name.empty()) {
    constexpr const char* kWhy = "not authorised: enter an operator's token (viewers watch only)";
    spdlog::warn("panel {}: refused {} ({})", issuer, r.type, kWhy);
    if (std::holds_alternative<web::AlarmAcknowledgement>(*r.message))
      out_.SendTo(m.client, web::AckResultJson(r.request_id, std::get<web::AlarmAcknowledgement>(*r.message).alarm_id,
                                               false, kWhy));
    else out_.SendTo(m.client, web::CommandResultJson(r.request_id, 0, false, "panel", kWhy));
    return;
  }
  if (const auto* a = std::get_if<web::AlarmAcknowledgement>(&*r.message)) {
    const bool ok = alarms_.Acknowledge(a->alarm_id, issuer);
    spdlog::info("panel {}: alarm {} acknowledged: {}", issuer, a->alarm_id, ok ? "yes" : "no such open alarm");
    out_.SendTo(m.client, web::AckResultJson(a->request_id, a->alarm_id, ok,
                                             ok ? "acknowledged" : "no unacknowledged alarm with that id"));
    if (ok) out_.Retain("alarms", alarms_.Json(std::max<std::int64_t>(t0_ns_, 0)));
    return;
  }
  const auto& c = std::get<web::PanelCommand>(*r.message);
  hil_MissionCommand mc{};
  mc.sample_time_ns = command_time_ns;
  mc.command_id = next_command_id_++;
  std::snprintf(mc.issuer, sizeof mc.issuer, "%s", issuer.c_str());
  mc.kind = web::ToIdl(c.kind);
  mc.target_depth_m = c.target_depth_m;
  mc.speed_m_per_min = c.speed_m_per_min;
  send_(mc);
  pending_[mc.command_id] = {m.client, c.request_id, now};
  commands_.AddSent(mc.command_id, issuer, c);
  out_.Retain("commands", commands_.Json());
  spdlog::info("panel {}: command {} ({}{}) sent to hil-master", issuer, mc.command_id,
               web::PanelCommandKindName(c.kind),
               c.kind == web::PanelCommandKind::kStart
                   ? fmt::format(" to {:.2f} m at {:.2f} m/min", c.target_depth_m, c.speed_m_per_min)
                   : std::string());
}

void PanelBridge::TakeAck(const hil_MissionAck& a) {
  if (std::strncmp(a.issuer, issuer_prefix_.c_str(), issuer_prefix_.size()) != 0) return;
  const auto it = pending_.find(a.command_id);
  if (it == pending_.end()) return;
  spdlog::info("panel {}: command {} {} by hil-master ({})", a.issuer, a.command_id,
               a.accepted ? "accepted" : "refused", a.reason);
  out_.SendTo(it->second.client,
              web::CommandResultJson(it->second.request_id, a.command_id, a.accepted, "master", a.reason));
  commands_.Resolve(a.command_id, a.accepted, a.reason);
  out_.Retain("commands", commands_.Json());
  pending_.erase(it);
}

void PanelBridge::TakeAlarm(const hil_Alarm& a) {
  alarms_.Add(a);
  out_.Retain("alarms", alarms_.Json(std::max<std::int64_t>(t0_ns_, 0)));
}

void PanelBridge::TakeFault(const hil_FaultEvent& e) {
  faults_.Add(e);
  out_.Retain("faults", faults_.Json(std::max<std::int64_t>(t0_ns_, 0)));
}

bool PanelBridge::SnapshotDue(std::chrono::nanoseconds now) {
  if (now < next_snapshot_) return false;
  next_snapshot_ = now + update_period_;
  return true;
}

std::string PanelHelloJson(std::string_view scenario, std::string_view mode, double update_hz,
                           const web::PanelLimits& limits, const config::DivePlannerParams& planner) {
  const nlohmann::json hello = {{"scenario", std::string(scenario)},
                                {"mode", std::string(mode)},
                                {"update_hz", update_hz},
                                {"panel_limits",
                                 {{"min_depth_m", limits.min_depth_m},
                                  {"max_depth_m", limits.max_depth_m},
                                  {"min_speed_m_per_min", limits.min_speed_m_per_min},
                                  {"max_speed_m_per_min", limits.max_speed_m_per_min}}},
                                {"attitude_limits_deg",
                                 {{"safe_heel", Round3(planner.safe_heel_rad * kDegPerRad)},
                                  {"safe_trim", Round3(planner.safe_trim_rad * kDegPerRad)},
                                  {"limit_heel", Round3(planner.limit_heel_rad * kDegPerRad)},
                                  {"limit_trim", Round3(planner.limit_trim_rad * kDegPerRad)}}}};
  return hello.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace hil::rig
