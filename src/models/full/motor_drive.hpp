#pragma once
// SimTK side only. Force elements of the full model:
//  - MotorDrive: the voltage source (held zero-order-hold voltages, or a continuous feedback
//    law on the canonical state) and the two DC motors acting on the wheel pins;
//  - ChassisLoad: the external horizontal force and pitch torque of ExternalLoad.
#include <Simbody.h>

#include <string>
#include <vector>

#include "robot_bodies.hpp"
#include "twip/models/actuator.hpp"

namespace twip::full {

/// DC motors per docs/conventions.md through the actuator law (twip/models/actuator.hpp,
/// docs/actuator.md): mobility force tau_i on wheel pin i (torque on the wheel about a2,
/// reaction on the chassis), tau_i = wheel_torque(V_i, w_i) with w_i = phi_i' - pitch' the pin
/// rate (the plain (k_m/R)(V_i - k_e w_i) by default); with armature inductance L > 0,
/// tau_i = wheel_torque_at_current(i_i, w_i) and L i_i' = V_a,i - R i_i - k_e N w_i; with gear
/// backlash, tau_i = wheel_torque_through_play(V_i, w_i, engaged_i) and the gap angles g_i
/// (rad) move at gear_play()'s rate (docs/actuator.md, "Backlash").
///
/// State it owns (in the force subsystem):
///  - discrete variables (Stage::Dynamics): held voltages, and whether the feedback law is on;
///  - continuous z: [shaft work W (J), (i_R, i_L if L > 0; g_R, g_L with backlash: never
///    both), controller z...], with
///    W' = sum tau_i w_i. The controller z is integrated by the same integrator as the
///    mechanics, its rate evaluated by the law at every realization; z is allocated at
///    Stage::Model, so changing its size means re-realizing Model (RobotSystem does that).
class MotorDrive : public SimTK::Force::Custom::Implementation {
 public:
  MotorDrive(const SimTK::GeneralForceSubsystem& forces, const RobotBodies& bodies,
             const RobotParams& params);

  /// Values computed with the forces, cached at Stage::Dynamics.
  struct Cache {
    SimTK::Vec2 voltages{0};
    SimTK::Vec2 torques{0};      ///< on the wheels about a2, N m
    SimTK::Vec2 shaft_rates{0};  ///< phi_i' - pitch', rad/s
    GearPlay plays[2];           ///< the gears' play (engaged without backlash)
  };

  // Configuration (not in the State). The law must outlive its use; null = none.
  void set_feedback(const PlainFeedback* feedback) { feedback_ = feedback; }
  /// Size of the controller z allocated at the next realizeModel.
  void set_controller_dim(int dim) { controller_dim_ = dim; }
  bool has_inductance() const { return inductance_ > 0.0; }
  bool has_backlash() const { return actuator_.backlash > 0.0; }
  /// The robot's actuator law (with its backlash), not the ideal driver's.
  const Actuator& actuator() const { return actuator_; }
  /// Gap angle of wheel i (0 right, 1 left), rad; has_backlash() only.
  double gap(const SimTK::State& state, int i) const;
  void set_gap(SimTK::State& state, int i, double gap_rad) const;
  /// The play of wheel i at the state's voltages and rates (Stage::Dynamics).
  GearPlay play(const SimTK::State& state, int i) const;
  /// While on, the law runs with the driver's dead band and current limit inactive: what the
  /// linearizations differentiate (docs/actuator.md). Not part of the State: RobotSystem
  /// turns it on only around a derivative_at on its scratch state.
  void set_ideal_driver(bool on) const { ideal_driver_ = on; }
  /// The last error a feedback callback caused inside a realization (Simbody's integrator
  /// swallows it and reports only that the step failed); empty if none.
  const std::string& last_error() const { return last_error_; }
  void clear_last_error() const { last_error_.clear(); }

  // State access.
  void set_held_voltages(SimTK::State& state, const Voltages& u) const;
  Voltages held_voltages(const SimTK::State& state) const;
  void set_feedback_on(SimTK::State& state, bool on) const;
  bool feedback_on(const SimTK::State& state) const;
  int controller_dim(const SimTK::State& state) const;
  std::vector<double> controller_state(const SimTK::State& state) const;
  void set_controller_state(SimTK::State& state, const std::vector<double>& values) const;
  double shaft_work(const SimTK::State& state) const;
  /// Zero work; currents at their no-inductance values (V - k_e w)/R for the state's voltages
  /// (call after q, u and the voltages are set).
  void reset_auxiliary_states(SimTK::State& state) const;
  /// Requires Stage::Dynamics.
  const Cache& cache(const SimTK::State& state) const;

  // Force::Custom::Implementation.
  void realizeTopology(SimTK::State& state) const override;
  void realizeModel(SimTK::State& state) const override;
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  void realizeAcceleration(const SimTK::State& state) const override;

 private:
  SimTK::Vec2 source_voltages(const SimTK::State& state) const;
  /// (V_a - k_e N w)/R, A: the current with no inductance.
  double resistive_current(double voltage_V, double shaft_rate) const;
  void fill_controller_state(const SimTK::State& state, std::vector<double>& out) const;
  /// Runs a feedback callback, remembering its exception's message before passing it on.
  template <class F>
  void call_feedback(F&& callback) const {
    try {
      callback();
    } catch (const std::exception& e) {
      last_error_ = std::string("the feedback law threw: ") + e.what();
      throw;
    }
  }
  int controller_start() const { return has_inductance() || has_backlash() ? 3 : 1; }

  const SimTK::GeneralForceSubsystem& forces_;
  const RobotBodies& bodies_;
  /// The law in force: the robot's, or the ideal driver's while linearizing.
  const Actuator& law() const { return ideal_driver_ ? ideal_actuator_ : actuator_; }

  Actuator actuator_;
  Actuator ideal_actuator_;    // actuator_ without dead band and current limit
  mutable bool ideal_driver_ = false;
  double inductance_;          // L, H
  const PlainFeedback* feedback_ = nullptr;
  int controller_dim_ = 0;

  // Indices into the State, fixed at realizeTopology / realizeModel.
  mutable SimTK::DiscreteVariableIndex held_voltages_index_, feedback_on_index_;
  mutable SimTK::CacheEntryIndex cache_index_;
  mutable SimTK::ZIndex z_start_;
  // Scratch for the feedback callbacks (avoids allocating at every evaluation).
  mutable std::vector<double> z_scratch_, zdot_scratch_;
  mutable std::string last_error_;
};

/// ExternalLoad's force F a1 at the chassis point h b3 and pitch torque T a2 on the chassis
/// (with no reaction: it comes from outside the robot). Held in a Stage::Dynamics discrete
/// variable. Gravity tilt for the slope is set on Force::Gravity by RobotSystem.
class ChassisLoad : public SimTK::Force::Custom::Implementation {
 public:
  ChassisLoad(const SimTK::GeneralForceSubsystem& forces, const RobotBodies& bodies)
      : forces_(forces), bodies_(bodies) {}
  /// (force_N, force_height_m, pitch_torque_Nm).
  void set_load(SimTK::State& state, const SimTK::Vec3& load) const;

  void realizeTopology(SimTK::State& state) const override;
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::GeneralForceSubsystem& forces_;
  const RobotBodies& bodies_;
  mutable SimTK::DiscreteVariableIndex load_index_;
};

}  // namespace twip::full
