// A scenario's signal assertions (`expect`, docs/scenarios.md "Expectations"), judged row by row
// of the run's series: for each, the worst value in its window and when it occurred, or for
// `never` how often and first when, or for `eventually` when the signal settled. Pure: rows come
// in as arguments with their times; no clock, no I/O, no allocation after construction.
// Target hil_expectations.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "config/expectation.hpp"

namespace hil::rig {

/// One series row: its time, the mission's state and the profile's phase at it, and every
/// signal's value (config::SignalSlot order; NaN: not available in this row).
struct SignalRow {
  double t_s = 0.0;
  int phase = 0;  ///< a DivePhase value
  int state = 0;  ///< a MissionState value
  std::array<double, config::kSignalValues> values{};
};

/// One expectation's state as the verdict reports it.
struct ExpectationResult {
  std::string name;    ///< config::ExpectSpec::Name
  double value = 0.0;  ///< the worst value (always), the count (never), the settling time (eventually)
  double limit = 0.0;
  double at_s = -1.0;       ///< when `value` occurred (the worst row, the first, the settling); -1: none
  bool upper_bound = true;  ///< passes while value <= limit (else value >= limit)
  bool evaluated = false;   ///< false: no row of its window yet (eventually: the window is not over)
  bool passed = false;
};

class ExpectationMonitor {
 public:
  explicit ExpectationMonitor(const std::vector<config::ExpectSpec>& specs);

  /// The next row (rows in time order).
  void Take(const SignalRow& row);
  /// The run is over: an `eventually` whose window is still open is judged.
  void Finish();

  /// Every expectation, in the scenario's order.
  const std::vector<ExpectationResult>& Results() const { return results_; }
  /// True if every expectation is evaluated and passed (true for none).
  bool Passed() const;

 private:
  struct Track {
    bool seen = false;     ///< a row of the window with a value
    double first_t = 0.0;  ///< the window's first such row
    double worst_margin = 1e300;
    double worst_value = 0.0, worst_t = -1.0;
    double count = 0.0, first_hit_t = -1.0;  ///< never: rows where the condition held
    double violations = 0.0;                 ///< rows where it did not
    double last_t = 0.0;                     ///< the window's latest row with a value
    bool violated_last = false;              ///< eventually: the last row broke the condition
    double settled_t = -1.0;                 ///< eventually: the row from which it has held
    bool closed = false;                     ///< eventually: its time window is over
  };
  bool InWindow(const config::ExpectSpec& e, const SignalRow& r) const;
  void Judge(std::size_t i);

  std::vector<config::ExpectSpec> specs_;
  std::vector<Track> tracks_;
  std::vector<ExpectationResult> results_;
};

}  // namespace hil::rig
