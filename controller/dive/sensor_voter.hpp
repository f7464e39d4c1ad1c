// Plausibility checks and voting over layer 1's sensors: the four depth meters near the tension
// cables' action points A_i and the inclinometer (Section V). The four meters lie on one rigid
// top surface, so given the attitude each predicts the same depth of O1: a meter whose
// prediction disagrees with the others' median, or whose reading froze while the others moved,
// is excluded and replaced by the depth the others give at its corner. The meters also give the
// attitude (a plane through four corners); an inclinometer that disagrees with it is excluded
// and the meters' attitude used instead. Fewer than two agreeing meters: the depth is lost.
// Pure: time is an argument, no clock, no I/O, no allocation in Step (docs/controller.md,
// "Sensor voting").
//
// The geometry is the kinematics' (interfaces/platform/kinematics.hpp): meter i at body b_i
// reads d_i = z + (R(alpha, beta) b_i).z, the Z row of eq. (1)'s OO1 + R O1M_i for a point of
// the top surface, so its prediction of O1's depth is d_i - (R b_i).z.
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
  bool depth_lost = false;      ///< fewer than two meters agree: no depth to control on; depth_m holds
                                ///< the last values from two or more meters
  // Changes in this step, for the node's alarms (each true once per change).
  std::uint8_t meters_excluded = 0;  ///< bit i: meter i left kOk in this step
  std::uint8_t meters_back = 0;      ///< bit i: meter i came back to kOk in this step
  bool inclinometer_excluded = false, inclinometer_back = false;
  bool depth_lost_entered = false;
  // What the checks measured in this step, for logs and for the thresholds' margins (0 where a
  // check had nothing to compare with).
  std::array<double, 4> disagreement_m{};  ///< |meter's depth of O1 - the others' median|, m
  double twist_m = 0.0;                    ///< four used meters' departure from one plane: d1 - d2 + d3 - d4, m
  double heel_error_rad = 0.0;             ///< inclinometer's heel minus the meters' (when they give one)
  double trim_error_rad = 0.0;             ///< inclinometer's trim minus the meters'
};

/// The voter's memory between samples. A default-constructed state behaves as InitialState()'s.
struct VoterState {
  std::array<MeterStatus, 4> meter{};
  std::array<double, 4> last_reading_m{};      ///< each meter's previous reading
  std::array<double, 4> unchanged_since_s{};   ///< when its reading last changed
  std::array<double, 4> others_at_change_m{};  ///< the others' depth at its corner then (their median
                                               ///< depth of O1 plus its corner's offset; NaN: none)
  std::array<double, 4> disagree_since_s{-1.0, -1.0, -1.0, -1.0};  ///< start of its current disagreement (< 0: none)
  std::array<double, 4> agree_since_s{-1.0, -1.0, -1.0, -1.0};  ///< start of its agreement while excluded (< 0: none)
  double incl_disagree_since_s = -1.0, incl_agree_since_s = -1.0;
  bool inclinometer_ok = true;
  bool depth_lost = false;
  bool primed = false;
  std::array<double, 4> held_depth_m{};  ///< the last output depths from two or more meters
  double held_heel_rad = 0.0;            ///< the last output attitude, for a step with no other
  double held_trim_rad = 0.0;
};

/// The voter over the parameters' geometry (depth meters' body positions) and thresholds
/// (config::SensorVotingParams). Each step:
///  1. The attitude the meters are voted with: the plane through the four used meters while
///     they lie on one plane within disagree_threshold_m (then none of them disagrees, and an
///     inclinometer that is wrong but not yet excluded cannot exclude them); else the
///     inclinometer's while it is used (it tells which meter is off the plane); else the exact
///     plane through three used meters; else the last output attitude.
///  2. Each meter's prediction of O1's depth with that attitude, against the median of the other
///     used meters' predictions (three others: their median; two: the one nearer to it; one:
///     that one). With fewer than two used meters, against every other finite meter, so that
///     the meters can come back after all were lost.
///  3. A used meter disagreeing for disagree_time_s, or non-finite, is excluded (kDisagrees); one
///     whose reading stayed bit-identical for frozen_time_s while the others' depth at its corner
///     (their median depth of O1 plus its offset, with the inclinometer's attitude while it is
///     used) moved frozen_motion_m, or that is excluded for disagreeing with a reading that has
///     not changed since before the disagreement began while the others moved that far, is kFrozen.
///     An excluded meter agreeing for agree_time_s (a frozen one: from a change of its reading
///     on) is used again.
///  4. The attitude of the used meters (least squares plane: closed form for the rectangle of
///     four, exact for three, none for two) against the inclinometer, only where the meters are
///     self-consistent (three, or four on one plane within disagree_threshold_m): heel or trim off
///     by more than inclinometer_threshold_rad for inclinometer_time_s, or non-finite at once,
///     excludes it; agreeing for agree_time_s brings it back.
class SensorVoter {
 public:
  SensorVoter(const config::SensorVotingParams& p, const config::GeometryParams& g);

  /// A fresh state: every sensor used.
  VoterState InitialState() const;
  /// One sample at time `t` (s, finite, >= 0, not decreasing). A non-finite reading counts as a
  /// disagreeing meter (or inclinometer) at once. Does not allocate.
  VoterOutput Step(const VoterInput& in, VoterState& x, double t) const;

 private:
  config::SensorVotingParams p_;
  std::array<model::Vec3, 4> meter_body_{};
};

/// Short name of a status ("ok", "disagrees", "frozen").
const char* MeterStatusName(MeterStatus s);

}  // namespace hil::control
