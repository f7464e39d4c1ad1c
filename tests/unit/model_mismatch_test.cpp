// The controllers dive a plant that differs from their model of it (config::PlantDeviation):
// anchor 1 lies 0.5 m off where params.yaml puts it and the net buoyancy is 5 % above the
// parameter. The layers keep the parameter file's platform; the dive must still meet Section
// II.E, and the plant must really be another one (its state differs from the matched run's).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "config/params.hpp"
#include "config/scenario.hpp"
#include "config/units.hpp"
#include "rig/scenario/closed_loop.hpp"

namespace hil::rig {
namespace {

constexpr double kTarget_m = 12.0;

struct DiveResult {
  double final_depth_m = 0.0;
  double max_heel_deg = 0.0, max_trim_deg = 0.0;
  double anchor1_tension_n = 0.0;  ///< T1's tension at the end
  double mean_tension_n = 0.0;     ///< the tension cables' mean at the end
};

// A dive of 2 m at 1.5 m/min (10 m to 12 m: the start and stop ramps, a short cruise) and 60 s
// to settle: the simulated time the check needs, also under the sanitizers.
DiveResult Dive(const config::PlantDeviation& deviation) {
  const config::Params p;
  ClosedLoopOptions o;
  o.plant = deviation;
  ClosedLoop loop(p, o);
  loop.StartMission({kTarget_m, 1.5});
  DiveResult r;
  const double end_s = 2.0 / 1.5 * 60.0 + 60.0 + 60.0;
  while (loop.Time() < end_s) {
    EXPECT_TRUE(loop.Step());
    const model::Pose& pose = loop.Snapshot().plant.pose;
    r.max_heel_deg = std::max(r.max_heel_deg, std::abs(pose.heel_rad) * kDegPerRad);
    r.max_trim_deg = std::max(r.max_trim_deg, std::abs(pose.trim_rad) * kDegPerRad);
  }
  r.final_depth_m = loop.Snapshot().plant.pose.depth_m;
  const model::PlantTruth truth = loop.PlantModel().Observe(loop.Snapshot().plant);
  r.anchor1_tension_n = truth.tension_n[0];
  for (int i = 0; i < 4; ++i) r.mean_tension_n += truth.tension_n[static_cast<std::size_t>(i)] / 4.0;
  return r;
}

TEST(ModelMismatch, ADiveMeetsSectionIIEOnAPlantThatIsNotTheModel) {
  config::PlantDeviation mismatch;
  mismatch.anchor_offset_m[0] = {0.5, 0.0, 0.0};
  mismatch.net_buoyancy_error_pct = 5.0;
  ASSERT_FALSE(mismatch.None());
  const DiveResult matched = Dive({});
  const DiveResult off = Dive(mismatch);

  for (const auto& [name, r] : {std::pair{"matched", matched}, std::pair{"mismatched", off}})
    std::printf("%-10s final depth %.3f m, max heel %.3f deg, max trim %.3f deg, T1 %.0f N, tension mean %.0f N\n",
                name, r.final_depth_m, r.max_heel_deg, r.max_trim_deg, r.anchor1_tension_n, r.mean_tension_n);
  // Section II.E's limits (config::Params' planner.limit_*).
  const config::Params p;
  EXPECT_LT(std::abs(off.final_depth_m - kTarget_m), p.planner.limit_depth_error_m);
  EXPECT_LE(off.max_heel_deg, p.planner.limit_heel_rad * kDegPerRad);
  EXPECT_LE(off.max_trim_deg, p.planner.limit_trim_rad * kDegPerRad);

  // The plant is another one: 5 % more net buoyancy (1.4e6 N x 5 % = 70 kN) is carried by the
  // eight cables, about 9 kN more each, and the moved anchor changes T1's share.
  EXPECT_GT(off.mean_tension_n - matched.mean_tension_n, 5e3);
  EXPECT_NE(off.anchor1_tension_n - off.mean_tension_n, matched.anchor1_tension_n - matched.mean_tension_n);
}

TEST(ModelMismatch, NoDeviationIsThePlantOfTheParameters) {
  const config::Params p;
  const model::Plant a(p), b(p, model::ValveModel::kNonlinear, config::PlantDeviation{});
  for (std::size_t i = 0; i < model::kCables; ++i) {
    EXPECT_EQ(a.Geometry().anchor_world[i].x, b.Geometry().anchor_world[i].x);
    EXPECT_EQ(a.Geometry().anchor_world[i].z, b.Geometry().anchor_world[i].z);
  }
  EXPECT_EQ(a.Params().platform.net_buoyancy_n, b.Params().platform.net_buoyancy_n);
}

TEST(ModelMismatch, AMovedAnchorMovesBothCablesThatRunToIt) {
  const config::Params p;
  config::PlantDeviation d;
  d.anchor_offset_m[0] = {0.5, -0.25, 1.0};
  const model::Plant nominal(p), moved(p, model::ValveModel::kNonlinear, d);
  int changed = 0;
  for (std::size_t i = 0; i < model::kCables; ++i) {
    const model::Vec3 a = nominal.Geometry().anchor_world[i], b = moved.Geometry().anchor_world[i];
    if (a.x == b.x && a.y == b.y && a.z == b.z) continue;
    ++changed;
    EXPECT_DOUBLE_EQ(b.x - a.x, 0.5);
    EXPECT_DOUBLE_EQ(b.y - a.y, -0.25);
    EXPECT_DOUBLE_EQ(b.z - a.z, 1.0);
  }
  EXPECT_EQ(changed, 2) << "T1 and the mooring cable that shares anchor 1";
  EXPECT_DOUBLE_EQ(moved.Params().platform.net_buoyancy_n, p.platform.net_buoyancy_n);
}

}  // namespace
}  // namespace hil::rig
