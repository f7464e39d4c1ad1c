// Unit tests of interfaces/platform/winch_units: the cable speed of a motor speed through the
// reducer and the drum, v = omega R / n (Table 9: R = 0.768 m, n = 536), and back.
#include "interfaces/platform/winch_units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace hil::model {
namespace {

TEST(WinchUnits, OneRadianPerSecondIsTheDrumsSurfaceSpeed) {
  const config::WinchParams p;
  // 1 rad/s at the motor: 1/536 rad/s at the drum, 0.768/536 m/s of cable, x 60 per minute.
  EXPECT_NEAR(RadPerSecToMPerMin(1.0, p), 60.0 * 0.768 / 536.0, 1e-15);
  EXPECT_EQ(RadPerSecToMPerMin(0.0, p), 0.0);
  EXPECT_EQ(RadPerSecToMPerMin(-2.0, p), -RadPerSecToMPerMin(2.0, p)) << "hauling in is negative";
}

TEST(WinchUnits, TheMotorsRatedSpeedIsAbout3Point6MetresAMinute) {
  // The MRH750's 400 rpm (DivePlannerParams::max_speed_m_per_min's note).
  const config::WinchParams p;
  EXPECT_NEAR(RadPerSecToMPerMin(400.0 * 2.0 * std::numbers::pi / 60.0, p), 3.6, 0.01);
}

TEST(WinchUnits, TheTwoConversionsAreInverse) {
  config::WinchParams p;
  for (double r : {0.5, 0.768, 2.0}) {
    p.drum_radius_m = r;
    for (double v : {-3.5, -0.05, 0.0, 1.5, 2.5})
      EXPECT_NEAR(RadPerSecToMPerMin(MPerMinToRadPerSec(v, p), p), v, 1e-12);
  }
}

}  // namespace
}  // namespace hil::model
