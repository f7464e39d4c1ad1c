// A scenario file (docs/scenarios.md): what one rig run does and how it is judged. YAML, read
// strictly: unknown keys are rejected, every value is range-checked, and every error is a
// ConfigError naming the file, the key, the value and what was expected.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/expectation.hpp"
#include "config/fault_plan.hpp"
#include "config/params.hpp"
#include "config/world.hpp"

namespace hil::config {

/// One mission step, issued at a simulated time.
struct MissionStep {
  enum class Kind : std::uint8_t { kStart, kHold, kResume, kAbort, kEmergencyStop };
  double at_s = 0.0;
  Kind kind = Kind::kStart;
  double target_depth_m = 0.0;   ///< start only
  double speed_m_per_min = 0.0;  ///< start only
};

/// lambda_1 or lambda_2 of Section IV: regular c cos(x^2), a sudden amplitude in a window, and
/// a long-term offset from a start time.
struct UncertaintySpec {
  double regular = 0.0, sudden = 0.0, offset = 0.0;
};

/// The compound uncertainty of one winch (index 0..7: T1..T4, M1..M4).
struct WinchUncertainty {
  int winch = 0;
  UncertaintySpec lambda1, lambda2;
  double sudden_start_s = 1e30, sudden_duration_s = 0.0, offset_start_s = 1e30;
};

/// Pass criteria; Section II.E's by default (from params.yaml's planner limits).
struct Criteria {
  double final_depth_error_m = 0.5;  ///< |d_0 - target| at the end < this (II.E: "less than")
  double speed_error_avg_pct = 5.0;  ///< mean |speed error| in the cruise phase < this
  double heel_max_deg = 3.0;         ///< max |alpha| over the run <= this
  double trim_max_deg = 2.0;         ///< max |beta| over the run <= this
  bool require_cruise = true;        ///< the speed criterion needs a cruise phase to pass
  bool no_critical_alarms = true;    ///< no CRITICAL alarm during the run
};

/// How the plant differs from the model of it that the controllers have (params.yaml, which
/// every node reads): the controllers keep the parameter file's platform, the simulator builds
/// its plant with these deviations (model mismatch, docs/scenarios.md "plant").
struct PlantDeviation {
  /// The plant's net buoyancy is the parameter's times (1 + this / 100).
  double net_buoyancy_error_pct = 0.0;
  /// Where each gravity anchor (1..4, below T1..T4's fairleads) really lies against the
  /// parameter file's geometry, {O} x, y, z in m.
  std::array<std::array<double, 3>, 4> anchor_offset_m{};
  /// True if the plant is the model (every deviation zero).
  bool None() const {
    if (net_buoyancy_error_pct != 0.0) return false;
    for (const auto& a : anchor_offset_m)
      for (double v : a)
        if (v != 0.0) return false;
    return true;
  }
};

enum class ScenarioMode : std::uint8_t { kLockstep, kRealTime };

struct Scenario {
  std::string name;
  std::string description;
  ScenarioMode mode = ScenarioMode::kLockstep;
  std::uint64_t seed = 1;
  double duration_s = 1380.0;
  double initial_depth_m = 10.0, initial_heel_deg = 0.0, initial_trim_deg = 0.0;
  std::vector<MissionStep> mission;
  std::vector<WinchUncertainty> uncertainties;
  Criteria criteria;
  PlantDeviation plant;                  ///< the plant against the controllers' model of it
  WorldSpec world;                       ///< the world the plant lives in (lake unless the file says otherwise)
  std::vector<FaultSpec> faults;         ///< the fault plan, in the file's order
  std::vector<ReactionSpec> reactions;   ///< what the controllers must do about the faults
  std::vector<ExpectSpec> expectations;  ///< bounds on the run's signals (`expect`)
  std::vector<std::string> tags;         ///< names `hil-rig test --tag` selects by, in the file's order
  bool expected_fail = false;            ///< `expected: fail`: a known failure (reported as expected)
  std::string expected_reason;           ///< why it is expected to fail (required with expected: fail)
  double timeout_s = 0.0;                ///< `hil-rig test`'s wall-time limit for this run, s; 0: its --timeout
  std::string source;                    ///< the file it came from
};

/// The most reactions and expectations a scenario may have together: the verdict's criteria
/// (idl/hil.idl, Verdict) less Section II.E's five.
inline constexpr std::size_t kMaxChecks = 43;

/// The most tags a scenario may have.
inline constexpr std::size_t kMaxScenarioTags = 16;

/// Section II.E's criteria from the parameters (planner.limit_*).
Criteria DefaultCriteria(const Params& p);

/// Parses a scenario text; `source_name` names it in errors. Criteria not given take `defaults`.
Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name, const Criteria& defaults);
/// Reads and parses a scenario file.
Scenario LoadScenario(const std::string& path, const Criteria& defaults);

/// LoadScenario, or the built-in default scenario when `path` is empty.
Scenario LoadScenarioOrDefault(const std::string& path, const Criteria& defaults);

/// The built-in default scenario (rig/scenarios/default.yaml as it was built).
std::string_view DefaultScenarioYaml();

/// "start", "hold", ...
const char* MissionStepName(MissionStep::Kind k);

}  // namespace hil::config
