#include "config/expectation.hpp"

#include <array>

#include "config/params_loader.hpp"

namespace hil::config {
namespace {

constexpr std::array<const char*, kScalarSignals> kScalarNames = {"depth_m",
                                                                  "planned_depth_m",
                                                                  "true_depth_m",
                                                                  "depth_error_m",
                                                                  "heel_deg",
                                                                  "trim_deg",
                                                                  "depth_rate_m_per_min",
                                                                  "sync_error_tension_m_per_min",
                                                                  "sync_error_mooring_m_per_min",
                                                                  "can_bus_load_pct"};
constexpr std::array<const char*, kWinchFamilies> kFamilyNames = {"winch_speed_m_per_min",
                                                                  "winch_instruction_m_per_min",
                                                                  "winch_speed_error_m_per_min",
                                                                  "winch_speed_error_pct",
                                                                  "valve_v",
                                                                  "load_pressure_pa",
                                                                  "cable_tension_n"};
constexpr std::array<const char*, 8> kWinchNames = {"T1", "T2", "T3", "T4", "M1", "M2", "M3", "M4"};

}  // namespace

int SignalSlot(Signal s, int winch) {
  const int k = static_cast<int>(s);
  return k < kScalarSignals ? k : kScalarSignals + 8 * (k - kScalarSignals) + winch;
}

std::optional<int> ParseSignal(std::string_view name) {
  for (int k = 0; k < kScalarSignals; ++k)
    if (name == kScalarNames[static_cast<std::size_t>(k)]) return k;
  const std::size_t dot = name.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  const std::string_view family = name.substr(0, dot), winch = name.substr(dot + 1);
  for (int f = 0; f < kWinchFamilies; ++f) {
    if (family != kFamilyNames[static_cast<std::size_t>(f)]) continue;
    for (int w = 0; w < 8; ++w)
      if (winch == kWinchNames[static_cast<std::size_t>(w)]) return kScalarSignals + 8 * f + w;
  }
  return std::nullopt;
}

std::string SignalName(int slot) {
  if (slot < 0 || slot >= kSignalValues) return "?";
  if (slot < kScalarSignals) return kScalarNames[static_cast<std::size_t>(slot)];
  const int f = (slot - kScalarSignals) / 8, w = (slot - kScalarSignals) % 8;
  return std::string(kFamilyNames[static_cast<std::size_t>(f)]) + "." + kWinchNames[static_cast<std::size_t>(w)];
}

const std::vector<std::string>& SignalNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (int k = 0; k < kSignalValues; ++k) v.push_back(SignalName(k));
    return v;
  }();
  return names;
}

const std::vector<std::string>& PhaseNames() {
  static const std::vector<std::string> names{"idle", "accelerating", "cruising", "decelerating", "arrived"};
  return names;
}

const std::vector<std::string>& StateNames() {
  static const std::vector<std::string> names{"idle",      "ready",   "diving",        "holding",
                                              "surfacing", "aborted", "emergency_stop"};
  return names;
}

std::string ExpectSpec::Name(std::size_t i) const {
  std::string n = "expect[" + std::to_string(i) + "] " + SignalName(slot);
  switch (condition) {
    case Condition::kBelow:
      n += " below " + FormatNumber(hi);
      break;
    case Condition::kAbove:
      n += " above " + FormatNumber(lo);
      break;
    case Condition::kWithin:
      n += " within [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
      break;
  }
  if (temporal == Temporal::kNever) n = "expect[" + std::to_string(i) + "] never " + n.substr(n.find(' ') + 1);
  if (temporal == Temporal::kEventually) n += " within " + FormatNumber(within_s) + " s";
  if (!window_text.empty()) n += " " + window_text;
  return n;
}

}  // namespace hil::config
