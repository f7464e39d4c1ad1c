// Unit tests of the in-process closed loop: no heap allocation in steady state, and
// determinism (allocations counted by tests/unit/alloc_counter).
#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include "config/params.hpp"
#include "rig/scenario/benches.hpp"
#include "rig/scenario/closed_loop.hpp"
#include "tests/unit/alloc_counter.hpp"

namespace {

// Escapes a pointer so that the compiler cannot elide the allocation that made it.
void* volatile g_sink = nullptr;

}  // namespace

namespace hil::rig {
namespace {

using hil::test::AllocationCounter;

TEST(AllocationCounter, SeesEveryKindOfAllocation) {
  std::uint64_t n = 0;
  {
    AllocationCounter c;
    g_sink = new int(3);
    delete static_cast<int*>(g_sink);
    g_sink = new double[4];
    delete[] static_cast<double*>(g_sink);
    struct alignas(64) Wide {
      double v[8];
    };
    g_sink = new Wide;
    delete static_cast<Wide*>(g_sink);
    g_sink = new (std::nothrow) int(4);
    delete static_cast<int*>(g_sink);
    std::vector<double> v;
    v.push_back(1.0);
    g_sink = v.data();
    n = c.Stop();
  }
  EXPECT_EQ(n, 5u);
}

void ExpectNoAllocationInSteadyState(SpeedControllerKind kind) {
  const config::Params p;
  ClosedLoopOptions o;
  o.controller = kind;
  ClosedLoop loop(p, o);
  loop.StartMission({40.0, 1.5});
  bool ok = true;
  for (int k = 0; k < 1000; ++k) ok = loop.Step() && ok;
  ASSERT_TRUE(ok);
  std::uint64_t count = 0;
  {
    AllocationCounter c;
    for (int k = 0; k < 10000; ++k) ok = loop.Step() && ok;
    count = c.Stop();
  }
  EXPECT_TRUE(ok);
  EXPECT_EQ(count, 0u);
  EXPECT_NEAR(loop.Time(), 11.0, 1e-9);
}

TEST(ClosedLoop, NoHeapAllocationInSteadyStateArbfnn) {
  ExpectNoAllocationInSteadyState(SpeedControllerKind::kArbfnnBsmc);
}

TEST(ClosedLoop, NoHeapAllocationInSteadyStatePid) { ExpectNoAllocationInSteadyState(SpeedControllerKind::kPid); }

// ---------------------------------------------------------------------------------------------
// Determinism
// ---------------------------------------------------------------------------------------------

// Every field of a snapshot as bits, in a fixed order.
class Bits {
 public:
  void Add(double v) { bits_.push_back(std::bit_cast<std::uint64_t>(v)); }
  void Add(std::uint64_t v) { bits_.push_back(v); }
  template <std::size_t N>
  void Add(const std::array<double, N>& a) {
    for (double v : a) Add(v);
  }
  const std::vector<std::uint64_t>& Get() const { return bits_; }

 private:
  std::vector<std::uint64_t> bits_;
};

std::vector<std::uint64_t> Flatten(const LoopSnapshot& s) {
  Bits b;
  b.Add(s.t_s);
  const model::PlantState& x = s.plant;
  b.Add(x.pose.depth_m);
  b.Add(x.pose.heel_rad);
  b.Add(x.pose.trim_rad);
  b.Add(x.rate.depth_m_s);
  b.Add(x.rate.heel_rad_s);
  b.Add(x.rate.trim_rad_s);
  for (const model::WinchState& w : x.winch) {
    b.Add(w.angle_rad);
    b.Add(w.speed_rad_s);
    b.Add(w.torque_n_m);
  }
  b.Add(x.rest_length0_m);
  const model::SensorReadings& r = s.sensors;
  b.Add(r.depth_m);
  b.Add(r.heel_rad);
  b.Add(r.trim_rad);
  b.Add(r.speed_rad_s);
  b.Add(r.load_pressure_pa);
  b.Add(static_cast<std::uint64_t>(r.out_of_range));
  const control::PlannerOutput& o = s.planner;
  b.Add(o.tension_m_per_min);
  b.Add(o.mooring_m_per_min);
  b.Add(o.ideal_speed_m_per_min);
  b.Add(o.mooring_ideal_m_per_min);
  b.Add(o.planned_depth_m);
  b.Add(o.planned_speed_m_per_min);
  b.Add(o.measured_depth_m);
  b.Add(static_cast<std::uint64_t>(o.adjusting_attitude));
  b.Add(static_cast<std::uint64_t>(o.beyond_requirement));
  b.Add(static_cast<std::uint64_t>(o.phase));
  b.Add(static_cast<std::uint64_t>(o.status));
  b.Add(s.instruction_m_per_min);
  b.Add(s.valve_v);
  return b.Get();
}

config::Params NoisyParams() {
  config::Params p;  // noise on, so that the seeded generator is part of what must repeat
  p.sensors.depth_noise_std_m = 0.005;
  p.sensors.inclinometer_noise_std_rad = 1e-4;
  p.sensors.speed_noise_std_rad_s = 0.01;
  p.sensors.pressure_noise_std_pa = 1e3;
  return p;
}

void RunLoops(const config::Params& p, const ClosedLoopOptions& oa, const ClosedLoopOptions& ob,
              std::vector<std::uint64_t>& fa, std::vector<std::uint64_t>& fb, double& depth_change) {
  ClosedLoop a(p, oa), b(p, ob);
  a.StartMission({40.0, 1.5});
  b.StartMission({40.0, 1.5});
  const double start = a.Snapshot().plant.pose.depth_m;
  bool ok = true;
  for (int k = 0; k < 20000; ++k) {
    ok = a.Step() && ok;
    ok = b.Step() && ok;
  }
  ASSERT_TRUE(ok);
  fa = Flatten(a.Snapshot());
  fb = Flatten(b.Snapshot());
  depth_change = a.Snapshot().plant.pose.depth_m - start;
}

TEST(ClosedLoop, SameOptionsGiveBitwiseIdenticalSnapshots) {
  for (const config::Params& p : {config::Params{}, NoisyParams()}) {
    for (SpeedControllerKind kind : {SpeedControllerKind::kArbfnnBsmc, SpeedControllerKind::kPid}) {
      ClosedLoopOptions o;
      o.controller = kind;
      o.seed = 77;
      std::vector<std::uint64_t> fa, fb;
      double moved = 0.0;
      RunLoops(p, o, o, fa, fb, moved);
      ASSERT_EQ(fa.size(), fb.size());
      std::size_t first_diff = fa.size();
      for (std::size_t i = 0; i < fa.size(); ++i)
        if (fa[i] != fb[i]) {
          first_diff = i;
          break;
        }
      EXPECT_EQ(first_diff, fa.size()) << "snapshots differ at field " << first_diff;
      // The mission did start moving the platform in those 20 s.
      EXPECT_GT(moved, 0.0);
    }
  }
}

TEST(ClosedLoop, DifferentNoiseSeedsDiverge) {
  // The converse check: the comparison above would notice a difference.
  const config::Params p = NoisyParams();
  ClosedLoopOptions oa, ob;
  oa.seed = 1;
  ob.seed = 2;
  std::vector<std::uint64_t> fa, fb;
  double moved = 0.0;
  RunLoops(p, oa, ob, fa, fb, moved);
  EXPECT_NE(fa, fb);
}

// The platform rides on its elastic cables, a heave mode of about 14 s that the lake's noise
// keeps ringing while the winches hold their speeds; layer 1's heave damping takes it out
// (docs/controller.md, "Heave damping").
TEST(ClosedLoop, HeaveDampingQuietsTheCruiseInTheLake) {
  DiveOptions o;
  o.from_m = 20.0;
  o.to_m = 32.0;
  o.speed_m_per_min = 2.0;
  o.settle_s = 10.0;
  config::Params on;
  config::Params off = on;
  off.planner.heave_damping_gain_per_s = 0.0;
  const DiveResult with = RunDive(on, o), without = RunDive(off, o);
  EXPECT_LT(with.velocity_error_pct.avg, 0.5 * without.velocity_error_pct.avg)
      << "cruise speed error with the heave damping " << with.velocity_error_pct.avg << " %, without "
      << without.velocity_error_pct.avg << " %";
  EXPECT_LT(with.final_depth_error_m, 0.1);
}

}  // namespace
}  // namespace hil::rig
