// The controllers' reactions to a scenario's faults, judged as a run goes (docs/scenarios.md,
// "Reactions"): an alarm raised within a time of a fault's start, an alarm never raised, the
// mission in a state within a time, no critical alarm before the fault, the winches held (every
// true winch speed under a limit) within a time and to the end. Each reaction is one
// criterion of the verdict, after Section II.E's. Pure: events come in as arguments with their
// sample times; no clock, no I/O, no allocation after construction.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "config/fault_plan.hpp"
#include "rig/monitor/requirements.hpp"

namespace hil::rig {

/// One reaction's state as the verdict reports it.
struct ReactionResult {
  std::string name;  ///< config::ReactionSpec::Name
  double value =
      0.0;  ///< s from the fault's start to the reaction (alarm, state); a count (no_alarm, no_critical_before)
  double limit = 0.0;  ///< within_s; 0 for the counts
  double at_s =
      -1.0;  ///< when it was met (the alarm, the state, the winches held; no_alarm: the first such alarm); -1: not
  bool evaluated = false;  ///< false: the fault has not begun, or the time is not over yet
  bool passed = false;
};

/// The reactions of one scenario.
class ReactionMonitor {
 public:
  /// The plan's reactions; `faults` is the plan's size (reaction.fault indexes into it).
  ReactionMonitor(const std::vector<config::ReactionSpec>& reactions, std::size_t faults);

  /// Fault `index` began (active) or ended at `t_s`. Only the first begin counts.
  void TakeFault(std::size_t index, bool active, double t_s);
  /// An alarm of `code` and `severity` (hil Severity value; 3 = critical) raised at `t_s`.
  void TakeAlarm(std::uint32_t code, int severity, double t_s);
  /// The mission's state (hil MissionState value) at `t_s`.
  void TakeState(std::uint8_t state, double t_s);
  /// The winches' true speeds (hil/ground_truth winch_speed_m_per_min) at `t_s`.
  void TakeWinchSpeeds(const double (&m_per_min)[8], double t_s);
  /// The run's time has reached `t_s` (a reaction whose time is over is judged).
  void Advance(double t_s);

  /// Every reaction, in the scenario's order.
  const std::vector<ReactionResult>& Results() const { return results_; }
  /// True if every reaction is evaluated and passed (true for none).
  bool Passed() const;

 private:
  void Judge(std::size_t i);
  double StartOf(const config::ReactionSpec& r) const;

  std::vector<config::ReactionSpec> spec_;
  std::vector<ReactionResult> results_;
  std::vector<double> fault_start_s_;  ///< < 0: not begun
  std::vector<double> met_at_s_;       ///< when the reaction was seen (< 0: not yet)
  std::vector<std::uint32_t> count_;   ///< no_alarm, no_critical_before: how many
  std::vector<double> first_count_s_;  ///< no_alarm, no_critical_before: the first counted alarm's time
  std::vector<double> held_since_s_;   ///< winches_held: since when every winch is below (< 0: not now)
  /// The alarms seen so far (code, time), for a fault event that arrives after the alarms it
  /// caused (two writers' samples are not ordered); the first kMaxAlarms are kept.
  static constexpr std::size_t kMaxAlarms = 512;
  std::vector<std::pair<std::uint32_t, double>> alarms_;
  std::uint8_t state_ = 0;
  bool have_state_ = false;
  double now_s_ = 0.0;
};

}  // namespace hil::rig
