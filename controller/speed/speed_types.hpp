// Inputs and outputs of a layer-3 speed controller.
#pragma once

#include "controller/status.hpp"

namespace hil::control {

/// The reference speed x1d and its first two derivatives (Section III.D assumes all bounded).
struct SpeedReference {
  double speed_rad_s = 0.0;   ///< x1d
  double accel_rad_s2 = 0.0;  ///< dx1d/dt
  double jerk_rad_s3 = 0.0;   ///< d2x1d/dt2
};

/// What the drive reports back: motor speed x1 and load pressure p_L (x2 = D_m p_L).
struct WinchFeedback {
  double speed_rad_s = 0.0;
  double load_pressure_pa = 0.0;
};

/// The valve voltage u and how it was obtained.
struct ValveCommand {
  double valve_v = 0.0;
  StepStatus status = StepStatus::kOk;
};

}  // namespace hil::control
