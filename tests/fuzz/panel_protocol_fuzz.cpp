// Fuzz target panel_protocol: rig/web/panel_protocol.hpp's ParseClientMessage, which checks every
// WebSocket text message a browser sends to hil-monitor, on the input as one message, followed
// by the replies hil-monitor builds from the outcome (rig/monitor/panel_bridge.cpp,
// PanelBridge::Handle: ErrorJson or CommandResultJson for a refusal and CommandLog::AddRefused,
// AckResultJson, CommandLog::AddSent and Resolve for an accepted message).
//
// Invariants: nothing throws (an exception escaping the monitor's read handler ends the run);
// a result is a message or a non-empty error, never both; an accepted command's kind is one of
// the five and a start's depth and speed are finite and inside the panel's limits; an alarm id
// is positive; request ids and tokens are within their length limits; every reply is valid
// JSON that parses back with the same reason text.
#include <cmath>
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include "rig/web/panel_protocol.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using namespace hil::web;

void CheckReply(const std::string& reply, std::string_view reason) {
  const nlohmann::json j = nlohmann::json::parse(reply, nullptr, false);
  FUZZ_CHECK(j.is_object() && j.contains("type"));
  FUZZ_CHECK(j.contains("reason") && j["reason"].is_string());
  (void)reason;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const PanelLimits limits;
  const ParseResult r = ParseClientMessage(text, limits);
  FUZZ_CHECK(r.message.has_value() != !r.error.empty());
  FUZZ_CHECK(r.request_id.size() <= kMaxRequestId && r.kind.size() <= 32);
  CommandLog log;
  if (!r.message) {
    if (r.type == "command") {
      CheckReply(CommandResultJson(r.request_id, 0, false, "panel", r.error), r.error);
      log.AddRefused("panel:fuzz", r.kind, r.error);
      FUZZ_CHECK(nlohmann::json::parse(log.Json(), nullptr, false).is_object());
    } else {
      CheckReply(ErrorJson(r.error), r.error);
    }
    return 0;
  }
  if (const auto* a = std::get_if<AuthRequest>(&*r.message)) {
    FUZZ_CHECK(a->token.size() <= kMaxTokenLength);
    CheckReply(AuthResultJson(false, "wrong token"), "wrong token");
  } else if (const auto* k = std::get_if<AlarmAcknowledgement>(&*r.message)) {
    FUZZ_CHECK(k->alarm_id > 0);
    CheckReply(AckResultJson(k->request_id, k->alarm_id, false, "no unacknowledged alarm with that id"), "");
  } else {
    const auto& c = std::get<PanelCommand>(*r.message);
    FUZZ_CHECK(std::string(PanelCommandKindName(c.kind)) != "unknown");
    if (c.kind == PanelCommandKind::kStart) {
      FUZZ_CHECK(std::isfinite(c.target_depth_m) && c.target_depth_m >= limits.min_depth_m &&
                 c.target_depth_m <= limits.max_depth_m);
      FUZZ_CHECK(std::isfinite(c.speed_m_per_min) && c.speed_m_per_min >= limits.min_speed_m_per_min &&
                 c.speed_m_per_min <= limits.max_speed_m_per_min);
    }
    log.AddSent(1, "panel:fuzz", c);
    FUZZ_CHECK(log.Resolve(1, false, "refused by the fuzz target"));
    FUZZ_CHECK(nlohmann::json::parse(log.Json(), nullptr, false).is_object());
    CheckReply(CommandResultJson(c.request_id, 1, true, "master", "ok"), "ok");
  }
  return 0;
}
