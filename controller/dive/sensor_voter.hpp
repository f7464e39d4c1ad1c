// Plausibility checks and voting over layer 1's sensors: the four depth meters near the tension
// cables' action points A_i and the inclinometer (Section V). The four meters lie on one rigid
// top surface, so given the attitude each predicts the same depth of O1: a meter whose
// prediction disagrees with the others' median, or whose reading froze while the others moved,
// is excluded and replaced by the depth the others give at its corner. The meters also give the
// attitude (a plane through four corners); an inclinometer that disagrees with it is excluded
// and the meters' attitude used instead. Fewer than two agreeing meters: the depth is lost.
// Pure: time is an argument, no clock, no I/O, no allocation in Step (docs/controller.md,
// "Sensor voting").
#pragma once

#include <array>
#include <cstdint>

#include "config/params.hpp"
#include "interfaces/platform/kinematics.hpp"

namespace hil::control {

/// What one depth meter is to the voter.
enum class MeterStatus : std::uint8_t {
  kOk,         ///< agrees with the others: used
  kDisagrees,  ///< its depth of O1 is off the others' median: excluded
  kFrozen,     ///< its reading has not changed while the others moved: excluded
};

/// One sample of layer 1's sensors as hil/sensor_readings carries it.
struct VoterInput {
  std::array<double, 4> depth_m{};  ///< depth meters 1..4, m
  double heel_rad = 0.0;            ///< inclinometer alpha
  double trim_rad = 0.0;            ///< inclinometer beta
};

/// The voted sample, for layer 1 (PlannerInput), and what changed in this step.
struct VoterOutput {
  std::array<double, 4> depth_m{};  ///< a used meter's reading; an excluded one's estimate from the others
  double heel_rad = 0.0;            ///< the inclinometer's, or the meters' if it is excluded
  double trim_rad = 0.0;
  std::array<MeterStatus, 4> meter{};
  bool inclinometer_ok = true;  ///< false: excluded, the attitude is the meters'
  int meters_used = 4;          ///< meters in kOk
  bool depth_lost = false;      ///< fewer than two meters agree: no depth to control on
  // Changes in this step, for the node's alarms (each true once per change).
  std::uint8_t meters_excluded = 0;  ///< bit i: meter i left kOk in this step
  std::uint8_t meters_back = 0;      ///< bit i: meter i came back to kOk in this step
  bool inclinometer_excluded = false, inclinometer_back = false;
  bool depth_lost_entered = false;
};

/// The voter's memory between samples.
struct VoterState {
  std::array<MeterStatus, 4> meter{};
  std::array<double, 4> last_reading_m{};        ///< each meter's previous reading
  std::array<double, 4> unchanged_since_s{};     ///< when its reading last changed
  std::array<double, 4> others_at_change_m{};    ///< the others' median depth of O1 then
  std::array<double, 4> disagree_since_s{};      ///< start of its current disagreement (< 0: none)
  std::array<double, 4> agree_since_s{};         ///< start of its agreement while excluded (< 0: none)
  double incl_disagree_since_s = -1.0, incl_agree_since_s = -1.0;
  bool inclinometer_ok = true;
  bool depth_lost = false;
  bool primed = false;
};

/// The voter over the parameters' geometry (depth meters' body positions) and thresholds
/// (config::SensorVotingParams).
class SensorVoter {
 public:
  SensorVoter(const config::SensorVotingParams& p, const config::GeometryParams& g);

  /// A fresh state: every sensor used.
  VoterState InitialState() const;
  /// One sample at time `t` (s). A non-finite reading counts as a disagreeing meter (or
  /// inclinometer) at once. Does not allocate.
  VoterOutput Step(const VoterInput& in, VoterState& x, double t) const;

 private:
  config::SensorVotingParams p_;
  std::array<model::Vec3, 4> meter_body_{};
};

/// Short name of a status ("ok", "disagrees", "frozen").
const char* MeterStatusName(MeterStatus s);

}  // namespace hil::control
