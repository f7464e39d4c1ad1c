// Checks of every incoming sample: the first bad field (NaN, infinity, out of its documented
// range, unknown enum value) or ok. Ranges are in docs/icd.md (part 1, DDS) ("Units and ranges").
// No function here allocates.
#pragma once

#include <string>

#include "hil.h"

namespace hil::dds {

/// Documented ranges (physical limits of the rig, wider than the controllers' own clamps).
namespace range {
inline constexpr double kDepthMax_m = 100.0;              // depth meters: 0..100 m
inline constexpr double kPlatformDepthMax_m = 200.0;      // ground truth, planned, target
inline constexpr double kInclinometer_rad = 0.1745330;    // +-10 deg (+ resolution)
inline constexpr double kAttitudeMax_rad = 1.5707963;     // ground truth: +-90 deg
inline constexpr double kRateMax_per_s = 100.0;           // ground-truth rates, m/s and rad/s
inline constexpr double kWinchSpeedMax_m_per_min = 10.0;  // MRH750 400 rpm = 3.6 m/min, margin
inline constexpr double kMotorSpeedMax_rad_per_s = 200.0;
inline constexpr double kPressureMax_pa = 5.0e7;     // |p_L| <= 50 MPa
inline constexpr double kTensionMax_n = 1.0e8;       // 0..1e8 N
inline constexpr double kCableLengthMax_m = 1000.0;  // 0..1000 m
inline constexpr double kValveMax_v = 10.5;          // |u| <= 10 V saturation (+ margin)
inline constexpr double kMissionSpeedMax_m_per_min = 3.6;
// CanBusLoad.bitrate_bps: classic CAN, interfaces/can/bus_load.hpp's kMinBitRate_bps..kMaxBitRate_bps.
inline constexpr double kCanBitRateMin_bps = 10'000.0;
inline constexpr double kCanBitRateMax_bps = 1'000'000.0;
// CanBusLoad.load_pct against bits / (bitrate_bps * window) * 100: relative tolerance.
inline constexpr double kLoadConsistency = 1e-9;
}  // namespace range

struct Validation {
  const char* field = nullptr;  ///< nullptr: ok
  int index = -1;               ///< array element, or -1
  double value = 0.0;           ///< the offending value (enums and integers as double)
  const char* expected = nullptr;

  bool ok() const noexcept { return field == nullptr; }
  explicit operator bool() const noexcept { return ok(); }
  /// "depth_m[2] = nan: expected finite, 0..100" (allocates; not for the hot path).
  std::string ToString() const;
};

Validation Validate(const hil_SensorReadings& s) noexcept;
Validation Validate(const hil_GroundTruth& s) noexcept;
Validation Validate(const hil_WinchSpeedInstructions& s) noexcept;
Validation Validate(const hil_WinchStates& s) noexcept;
Validation Validate(const hil_MissionCommand& s) noexcept;
Validation Validate(const hil_MissionAck& s) noexcept;
Validation Validate(const hil_MissionStatus& s) noexcept;
Validation Validate(const hil_Alarm& s) noexcept;
Validation Validate(const hil_FaultEvent& s) noexcept;
Validation Validate(const hil_NodeHealth& s) noexcept;
/// CanBusLoad: names non-empty, window_ns > 0, bitrate_bps a classic CAN rate, load_pct finite,
/// >= 0 (no upper bound: an emulated bus has no physical limit) and equal to
/// bits / (bitrate_bps * window) * 100.
Validation Validate(const hil_CanBusLoad& s) noexcept;
Validation Validate(const hil_LockstepTick& s) noexcept;
Validation Validate(const hil_LockstepDone& s) noexcept;
Validation Validate(const hil_Verdict& s) noexcept;

}  // namespace hil::dds
