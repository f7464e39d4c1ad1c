// The whole simulated plant: platform dynamics (11)-(12) in heave, heel and trim, eight elastic
// cables and eight hydraulic winches, integrated together by a fixed-step RK4.
//
// Step() reads no clock, does no I/O and does not allocate: time and the step come in as
// arguments, the state is the caller's.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "config/params.hpp"
#include "config/scenario.hpp"
#include "interfaces/platform/kinematics.hpp"
#include "simulator/model/hydraulic_winch.hpp"
#include "simulator/model/world.hpp"

namespace hil::model {

/// Everything that evolves in time.
struct PlantState {
  Pose pose;
  PoseRate rate;
  std::array<WinchState, kCables> winch{};
  /// Unstretched cable length when the winch angle is zero; the length paid out at angle
  /// theta_m is rest_length0 - R theta_m / n (hauling in shortens it).
  std::array<double, kCables> rest_length0_m{};
  /// Winch i's brake is on: its drum is held (speed 0) and its valve stays at brake_valve_v[i],
  /// the voltage that held the winch when the brake came on.
  std::array<bool, kCables> braked{};
  std::array<double, kCables> brake_valve_v{};
};

/// The plant's inputs for one step: the eight valve voltages and the drives' brakes.
struct PlantInput {
  std::array<double, kCables> valve_v{};
  std::array<bool, kCables> brake{};  ///< true: the drive brakes winch i (spring-applied, holds the drum)
};

/// Derived quantities of a state, for sensors and monitoring (ground truth).
struct PlantTruth {
  std::array<double, kCables> tension_n{};
  std::array<double, kCables> length_m{};    ///< geometric cable length
  std::array<double, kCables> paid_out_m{};  ///< unstretched length on the water side
  std::array<double, kCables> load_pressure_pa{};
  std::array<double, kCorners> mooring_sigma_rad{};  ///< angle of M1..M4 from the vertical
  std::array<double, kCorners> corner_depth_m{};     ///< depth at the depth meters
};

/// Result of one step.
enum class PlantStatus : std::uint8_t {
  kOk,
  kRejectedInput,  ///< a NaN/inf valve voltage: the step ran with that valve closed
  kDiverged,       ///< the state became non-finite: broken invariant, state left unchanged
};

/// The simulated platform, cables and winches.
class Plant {
 public:
  /// The plant of the parameters `p`, deviating from them by `deviation` (the controllers keep
  /// `p` as their model: a model mismatch), in `world` (its winches' spread, the current and
  /// the weight's offset; the default is the ideal world). Throws std::invalid_argument on
  /// inconsistent parameters.
  Plant(const config::Params& p, ValveModel valve = ValveModel::kNonlinear,
        const config::PlantDeviation& deviation = {}, const model::World& world = {});

  /// The state at rest in static equilibrium at the given pose: every tension cable carries
  /// the same tension, the mooring cables mooring_tension_ratio of it, trimmed per corner so
  /// that heave, heel and trim forces balance exactly; winches at rest holding their load.
  PlantState Equilibrium(const Pose& pose) const;

  /// One RK4 step of dt seconds from time t. NaN or infinite valve voltages are treated as 0
  /// (valve closed) and reported; a non-finite result leaves the state unchanged. A winch whose
  /// brake comes on keeps the valve voltage that holds it then, and its drum stops.
  PlantStatus Step(const PlantInput& in, PlantState& x, double t, double dt) const;

  /// Valve voltages that hold every winch of x at rest: the flow that makes up the leakage
  /// C_lm p_L at the winch's present load pressure.
  PlantInput HoldingInput(const PlantState& x) const;
  /// The voltage of HoldingInput for winch i alone.
  double HoldingVoltage(const PlantState& x, std::size_t i) const;

  /// Tensions, lengths, pressures and corner depths of a state.
  PlantTruth Observe(const PlantState& x) const;

  /// Sets the compound uncertainty of winch i (0..7).
  void SetUncertainty(std::size_t i, const CompoundUncertainty& u) {
    uncertainty_.at(i) = u;
    const auto any = [](const UncertaintyChannel& c) {
      return c.regular_amplitude != 0.0 || c.sudden_amplitude != 0.0 || c.offset != 0.0;
    };
    uncertain_[i] = any(u.lambda1) || any(u.lambda2);
  }
  /// Clears every uncertainty.
  void ClearUncertainties() {
    uncertainty_ = {};
    uncertain_ = {};
  }

  // Faults of a fault insertion unit (simulator/faults, docs/scenarios.md "Faults"), set
  // between steps when a fault begins or ends; none allocates.
  /// Winch i's valve gain, internal leakage and supply pressure as factors of the world's
  /// winch i (1, 1, 1: no fault).
  void SetWinchFault(std::size_t i, double valve_gain, double leakage, double supply_pressure);
  /// Cable i (0..7) snapped: it carries no tension from now on (false: intact again).
  void SetCableSnapped(std::size_t i, bool snapped) {
    if (i >= kCables) throw std::out_of_range("Plant::SetCableSnapped: no cable " + std::to_string(i));
    intact_[static_cast<Eigen::Index>(i)] = snapped ? 0.0 : 1.0;
  }
  /// Cable i's anchor has dragged `meters` towards the platform: its unstretched length is that
  /// much longer (0: in place).
  void SetAnchorDrag(std::size_t i, double meters) {
    if (i >= kCables) throw std::out_of_range("Plant::SetAnchorDrag: no cable " + std::to_string(i));
    anchor_drag_m_[static_cast<Eigen::Index>(i)] = meters;
  }
  /// True if cable i is snapped.
  bool CableSnapped(std::size_t i) const { return intact_[static_cast<Eigen::Index>(i)] == 0.0; }
  /// The net buoyancy changed by `fraction` of the parameter's (0: none).
  void SetBuoyancyChange(double fraction) { buoyancy_change_ = fraction; }
  /// A gust of `speed_m_s` more current from `direction_rad` on top of the world's (0: none).
  void SetCurrentGust(double speed_m_s, double direction_rad) { world_.SetGust(speed_m_s, direction_rad); }

  /// The nominal winch (the parameter file's: the one the controllers model).
  const HydraulicWinch& Winch() const { return winch_; }
  /// Winch i (0..7) as the world made it.
  const HydraulicWinch& Winch(std::size_t i) const { return winches_.at(i); }
  /// The world the plant lives in.
  const model::World& Environment() const { return world_; }
  /// The cable attachment points.
  const CableGeometry& Geometry() const { return geo_; }
  /// The parameters.
  const config::Params& Params() const { return p_; }

 private:
  static constexpr std::size_t kN = 6 + 3 * kCables;
  using Vector = std::array<double, kN>;

  void Pack(const PlantState& x, Vector& v) const;
  void Unpack(const Vector& v, PlantState& x) const;
  void Derivative(const Vector& v, const Attitude& att, const PlantState& fixed, const PlantInput& in, double t,
                  Vector& dv) const;
  static std::array<HydraulicWinch, kCables> MakeWinches(const config::WinchParams& nominal, ValveModel valve,
                                                         const model::World& world);
  /// Tension and generalised force of every cable at one state, as structure-of-arrays loops
  /// (independent cables overlap in the pipeline; one division per cable).
  using CableArray = Eigen::Array<double, kCables, 1>;
  struct CableForces {
    CableArray tension, length, heave, heel, trim;
  };
  void ComputeCables(const Pose& pose, const Attitude& att, const PoseRate& rate, const CableArray& angle,
                     const CableArray& speed, const CableArray& rest0, CableForces& out) const;

  config::Params p_;
  ValveModel valve_;
  HydraulicWinch winch_;
  model::World world_;
  std::array<HydraulicWinch, kCables> winches_;
  CableGeometry geo_;
  // The geometry as structure of arrays, for ComputeCables.
  CableArray fair_x_, fair_y_, fair_z_, anchor_x_, anchor_y_, anchor_z_;
  std::array<CompoundUncertainty, kCables> uncertainty_{};
  std::array<bool, kCables> uncertain_{};          ///< winch i has a non-zero uncertainty
  CableArray intact_ = CableArray::Ones();         ///< 0 for a snapped cable
  CableArray anchor_drag_m_ = CableArray::Zero();  ///< a dragged anchor's lengthening, m
  double buoyancy_change_ = 0.0;                   ///< fraction of net_buoyancy_n added by a fault
  double heave_mass_, roll_inertia_, pitch_inertia_;
};

}  // namespace hil::model
