#include "rig/monitor/expectations.hpp"

#include <cmath>

namespace hil::rig {
namespace {

using Condition = config::ExpectSpec::Condition;
using Temporal = config::ExpectSpec::Temporal;

bool Holds(const config::ExpectSpec& e, double v) {
  switch (e.condition) {
    case Condition::kBelow:
      return std::abs(v) < e.hi;
    case Condition::kAbove:
      return v > e.lo;
    case Condition::kWithin:
      return v >= e.lo && v <= e.hi;
  }
  return false;
}

/// How far inside its bound `v` is (negative: outside).
double Margin(const config::ExpectSpec& e, double v) {
  switch (e.condition) {
    case Condition::kBelow:
      return e.hi - std::abs(v);
    case Condition::kAbove:
      return v - e.lo;
    case Condition::kWithin:
      return std::min(v - e.lo, e.hi - v);
  }
  return 0.0;
}

}  // namespace

ExpectationMonitor::ExpectationMonitor(const std::vector<config::ExpectSpec>& specs)
    : specs_(specs), tracks_(specs.size()), results_(specs.size()) {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    results_[i].name = specs_[i].Name(i);
    Judge(i);
  }
}

bool ExpectationMonitor::InWindow(const config::ExpectSpec& e, const SignalRow& r) const {
  const config::ExpectWindow& w = e.window;
  return r.t_s >= w.from_s - 1e-9 && r.t_s <= w.to_s + 1e-9 && (w.phase < 0 || r.phase == w.phase) &&
         (w.state < 0 || r.state == w.state);
}

void ExpectationMonitor::Take(const SignalRow& row) {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const config::ExpectSpec& e = specs_[i];
    Track& k = tracks_[i];
    if (row.t_s > e.window.to_s + 1e-9) {
      if (k.seen && !k.closed) {
        k.closed = true;
        Judge(i);
      }
      continue;
    }
    const double v = row.values[static_cast<std::size_t>(e.slot)];
    if (!std::isfinite(v) || !InWindow(e, row)) continue;
    if (!k.seen) {
      k.seen = true;
      k.first_t = row.t_s;
    }
    const bool holds = Holds(e, v);
    const double m = Margin(e, v);
    if (m < k.worst_margin) {
      k.worst_margin = m;
      k.worst_value = e.condition == Condition::kBelow ? std::abs(v) : v;
      k.worst_t = row.t_s;
    }
    if (holds) {
      k.count += 1.0;
      if (k.first_hit_t < 0.0) k.first_hit_t = row.t_s;
      if (k.violated_last || k.settled_t < 0.0) k.settled_t = row.t_s;
    }
    k.violated_last = !holds;
    if (!holds) k.violations += 1.0;
    k.last_t = row.t_s;
    Judge(i);
  }
}

void ExpectationMonitor::Finish() {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    tracks_[i].closed = true;
    Judge(i);
  }
}

void ExpectationMonitor::Judge(std::size_t i) {
  const config::ExpectSpec& e = specs_[i];
  const Track& k = tracks_[i];
  ExpectationResult& r = results_[i];
  switch (e.temporal) {
    case Temporal::kAlways:
      r.value = k.worst_value;
      r.at_s = k.worst_t;
      r.upper_bound = e.condition == Condition::kBelow ||
                      (e.condition == Condition::kWithin && k.worst_value - e.lo > e.hi - k.worst_value);
      r.limit = e.condition == Condition::kBelow   ? e.hi
                : e.condition == Condition::kAbove ? e.lo
                : r.upper_bound                    ? e.hi
                                                   : e.lo;
      r.evaluated = k.seen;
      r.passed = k.seen && k.violations == 0.0;
      break;
    case Temporal::kNever:
      r.value = k.count;
      r.limit = 0.0;
      r.at_s = k.first_hit_t;
      r.upper_bound = true;
      r.evaluated = k.seen;
      r.passed = k.seen && k.count == 0.0;
      break;
    case Temporal::kEventually: {
      r.limit = e.within_s;
      r.upper_bound = true;
      const bool settled = k.seen && !k.violated_last && k.settled_t >= 0.0;
      // Not settled: the time it was watched, unsettled to its last row.
      r.value = (settled ? k.settled_t : k.last_t) - k.first_t;
      r.at_s = settled ? k.settled_t : -1.0;
      r.evaluated = k.seen && k.closed;
      r.passed = r.evaluated && settled && r.value <= e.within_s + 1e-9;
      break;
    }
  }
}

bool ExpectationMonitor::Passed() const {
  for (const ExpectationResult& r : results_)
    if (!r.evaluated || !r.passed) return false;
  return true;
}

}  // namespace hil::rig
