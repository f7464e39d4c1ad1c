// A scenario's signal assertions (its `expect` list, docs/scenarios.md "Expectations"): a bound
// on one recorded signal over a window of the run (a time span, a phase of the dive profile, a
// mission state), always, never, or eventually within a time. The signals are those of the
// run's series (one value per ground-truth sample, 0.1 s), named as series.csv's columns read
// in the paper's terms; this file is their catalogue. Part of target hil_scenario.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hil::config {

/// The signals an expectation can bound: scalars, then families of one signal per winch
/// (index 0..7: T1..T4, M1..M4). A signal's index is its place in the series row.
enum class Signal : std::uint8_t {
  kDepth,               ///< depth_m: measured d_0 (the mean of the depth meters), m
  kPlannedDepth,        ///< planned_depth_m: z_d of layer 1, m
  kTrueDepth,           ///< true_depth_m: the plant's depth, m
  kDepthError,          ///< depth_error_m: d_0 - z_d once a profile started, m
  kHeel,                ///< heel_deg: true alpha, deg
  kTrim,                ///< trim_deg: true beta, deg
  kDepthRate,           ///< depth_rate_m_per_min: the true depth rate, m/min (positive down)
  kSyncErrorTension,    ///< sync_error_tension_m_per_min: layer 2's spread of T1..T4, m/min
  kSyncErrorMooring,    ///< sync_error_mooring_m_per_min: the spread of M1..M4, m/min
  kCanBusLoad,          ///< can_bus_load_pct: the drive network's load (hil/can_bus_load), %
  kWinchSpeed,          ///< winch_speed_m_per_min.X: measured (hil/winch_states), m/min
  kWinchInstruction,    ///< winch_instruction_m_per_min.X: layer 2's instruction, m/min
  kWinchSpeedError,     ///< winch_speed_error_m_per_min.X: measured - instruction, m/min
  kWinchSpeedErrorPct,  ///< winch_speed_error_pct.X: that in % of |instruction| (>= 0.1 m/min)
  kValve,               ///< valve_v.X: the valve command, V
  kLoadPressure,        ///< load_pressure_pa.X: measured p_L, Pa
  kCableTension,        ///< cable_tension_n.X: the plant's cable tension, N
};
inline constexpr int kScalarSignals = 10;  ///< kDepth..kCanBusLoad
inline constexpr int kWinchFamilies = 7;   ///< kWinchSpeed..kCableTension
/// Values in a series row: the scalars, then eight of each family.
inline constexpr int kSignalValues = kScalarSignals + 8 * kWinchFamilies;

/// The row index of `s` (a family's for winch `winch`, 0..7; a scalar's ignores it).
int SignalSlot(Signal s, int winch = 0);
/// The slot of a signal's name as a scenario writes it ("heel_deg", "valve_v.T3"); nullopt for
/// an unknown name or winch.
std::optional<int> ParseSignal(std::string_view name);
/// The name of slot `slot` (its inverse).
std::string SignalName(int slot);
/// Every signal's name, in slot order (for errors and docs).
const std::vector<std::string>& SignalNames();

/// When an expectation's bound applies.
struct ExpectWindow {
  double from_s = 0.0, to_s = 1e30;  ///< a time span of the run, s
  int phase = -1;                    ///< a DivePhase value (layer 1's profile), -1: any
  int state = -1;                    ///< a MissionState value, -1: any
};

/// One signal assertion.
struct ExpectSpec {
  enum class Condition : std::uint8_t { kBelow, kAbove, kWithin };
  enum class Temporal : std::uint8_t { kAlways, kNever, kEventually };
  int slot = 0;  ///< the signal's (ParseSignal)
  Condition condition = Condition::kBelow;
  double lo = 0.0, hi = 0.0;  ///< below: |v| < hi; above: v > lo; within: lo <= v <= hi
  Temporal temporal = Temporal::kAlways;
  double within_s = 0.0;  ///< eventually: the condition holds from at most this after the window opens
  ExpectWindow window;
  std::string window_text;  ///< the window as written, for the name ("during cruising, from 600 s")
  /// The name reported in the verdict: "expect[i] heel_deg within [-1, 1] from 600 s".
  std::string Name(std::size_t i) const;
};

/// The names of the profile's phases and of the mission's states, as a scenario writes them.
const std::vector<std::string>& PhaseNames();
const std::vector<std::string>& StateNames();

}  // namespace hil::config
