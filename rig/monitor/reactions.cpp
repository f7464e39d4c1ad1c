#include "rig/monitor/reactions.hpp"

#include <algorithm>
#include <cmath>

namespace hil::rig {
namespace {
constexpr int kCritical = 3;  // hil_SEVERITY_CRITICAL (the contract's enum; checked in the test)
}  // namespace

// When the reaction's fault began (< 0: not yet, or a reaction of no fault).
double ReactionMonitor::StartOf(const config::ReactionSpec& r) const {
  const auto f = static_cast<std::size_t>(r.fault);
  return r.kind == config::ReactionKind::kNoAlarm || f >= fault_start_s_.size() ? -1.0 : fault_start_s_[f];
}

ReactionMonitor::ReactionMonitor(const std::vector<config::ReactionSpec>& reactions, std::size_t faults)
    : spec_(reactions),
      results_(reactions.size()),
      fault_start_s_(faults, -1.0),
      met_at_s_(reactions.size(), -1.0),
      count_(reactions.size(), 0),
      first_count_s_(reactions.size(), -1.0),
      held_since_s_(reactions.size(), -1.0) {
  alarms_.reserve(kMaxAlarms);
  for (std::size_t i = 0; i < spec_.size(); ++i) {
    results_[i].name = spec_[i].Name(i);
    results_[i].limit = spec_[i].within_s;
    Judge(i);
  }
}

void ReactionMonitor::TakeFault(std::size_t index, bool active, double t_s) {
  if (!active || index >= fault_start_s_.size() || fault_start_s_[index] >= 0.0) return;
  fault_start_s_[index] = t_s;
  for (std::size_t i = 0; i < spec_.size(); ++i) {
    const config::ReactionSpec& r = spec_[i];
    if (static_cast<std::size_t>(r.fault) != index) continue;
    for (const auto& [code, at] : alarms_) {
      if (r.kind == config::ReactionKind::kAlarm && code == r.alarm && at >= t_s &&
          (met_at_s_[i] < 0.0 || at < met_at_s_[i]))
        met_at_s_[i] = at;
    }
  }
  for (std::size_t i = 0; i < spec_.size(); ++i) {
    // A mission already in the state asked for meets it at the fault's start.
    if (spec_[i].kind == config::ReactionKind::kMissionState && static_cast<std::size_t>(spec_[i].fault) == index &&
        have_state_ && state_ == spec_[i].state && met_at_s_[i] < 0.0)
      met_at_s_[i] = t_s;
    Judge(i);
  }
}

void ReactionMonitor::TakeAlarm(std::uint32_t code, int severity, double t_s) {
  if (alarms_.size() < kMaxAlarms) alarms_.emplace_back(code, t_s);
  for (std::size_t i = 0; i < spec_.size(); ++i) {
    const config::ReactionSpec& r = spec_[i];
    const double start = StartOf(r);
    switch (r.kind) {
      case config::ReactionKind::kAlarm:
        if (code == r.alarm && start >= 0.0 && t_s >= start && met_at_s_[i] < 0.0) met_at_s_[i] = t_s;
        break;
      case config::ReactionKind::kNoAlarm:
        if (code == r.alarm && count_[i]++ == 0) first_count_s_[i] = t_s;
        break;
      case config::ReactionKind::kNoCriticalBefore:
        if (severity == kCritical && (start < 0.0 || t_s < start) && count_[i]++ == 0) first_count_s_[i] = t_s;
        break;
      case config::ReactionKind::kMissionState:
        break;
    }
    Judge(i);
  }
}

void ReactionMonitor::TakeState(std::uint8_t state, double t_s) {
  state_ = state;
  have_state_ = true;
  for (std::size_t i = 0; i < spec_.size(); ++i) {
    const config::ReactionSpec& r = spec_[i];
    const double start = StartOf(r);
    if (r.kind == config::ReactionKind::kMissionState && state == r.state && start >= 0.0 && t_s >= start &&
        met_at_s_[i] < 0.0)
      met_at_s_[i] = t_s;
    Judge(i);
  }
}

void ReactionMonitor::TakeWinchSpeeds(const double (&m_per_min)[8], double t_s) {
  for (std::size_t i = 0; i < spec_.size(); ++i) {
    if (spec_[i].kind != config::ReactionKind::kWinchesHeld) continue;
    bool held = true;
    for (double v : m_per_min) held = held && std::abs(v) < spec_[i].below_m_per_min;  // NaN: not held
    if (!held) held_since_s_[i] = -1.0;
    else if (held_since_s_[i] < 0.0) held_since_s_[i] = t_s;
  }
  Advance(t_s);
}

void ReactionMonitor::Advance(double t_s) {
  now_s_ = std::max(now_s_, t_s);
  for (std::size_t i = 0; i < spec_.size(); ++i) Judge(i);
}

void ReactionMonitor::Judge(std::size_t i) {
  const config::ReactionSpec& r = spec_[i];
  ReactionResult& out = results_[i];
  const double start = StartOf(r);
  switch (r.kind) {
    case config::ReactionKind::kAlarm:
    case config::ReactionKind::kMissionState:
    case config::ReactionKind::kWinchesHeld: {
      // When it was met: the alarm or the state seen; the winches held since (now, to the end:
      // held before the fault counts as 0). Not met yet: open until its time is over, failed
      // after (winches that move again fail it again).
      const double met = r.kind == config::ReactionKind::kWinchesHeld ? held_since_s_[i] : met_at_s_[i];
      if (start < 0.0) {
        out.evaluated = out.passed = false;
        out.value = 0.0;
      } else if (met >= 0.0) {
        out.value = std::max(0.0, met - start);
        out.at_s = met;
        out.evaluated = true;
        out.passed = out.value <= r.within_s + 1e-9;
      } else {
        out.value = std::max(0.0, now_s_ - start);
        out.evaluated = now_s_ > start + r.within_s;
        out.passed = false;
      }
      break;
    }
    case config::ReactionKind::kNoAlarm:
      out.value = count_[i];
      out.at_s = first_count_s_[i];
      out.evaluated = true;
      out.passed = count_[i] == 0;
      break;
    case config::ReactionKind::kNoCriticalBefore:
      out.value = count_[i];
      out.at_s = first_count_s_[i];
      out.evaluated = start >= 0.0;
      out.passed = count_[i] == 0;
      break;
  }
}

bool ReactionMonitor::Passed() const {
  return std::all_of(results_.begin(), results_.end(), [](const ReactionResult& r) { return r.evaluated && r.passed; });
}

}  // namespace hil::rig
