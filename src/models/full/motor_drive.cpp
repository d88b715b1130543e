// SimTK side: the DC motor drive and the external chassis load (force elements).
#include "motor_drive.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace twip::full {

using SimTK::State;
using SimTK::Value;
using SimTK::Vec2;
using SimTK::Vec3;

MotorDrive::MotorDrive(const SimTK::GeneralForceSubsystem& forces, const RobotBodies& bodies,
                       const RobotParams& p)
    : forces_(forces),
      bodies_(bodies),
      actuator_(actuator_of(p)),
      ideal_actuator_(actuator_),
      inductance_(p.motor_inductance) {
  ideal_actuator_.voltage_dead_band = 0.0;
  ideal_actuator_.current_limit = 0.0;
  ideal_actuator_.backlash = 0.0;  // linearized with the teeth touching
}

void MotorDrive::realizeTopology(State& state) const {
  // Changing either invalidates Stage::Dynamics: forces are recomputed, positions and
  // velocities stay realized.
  held_voltages_index_ =
      forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics, new Value<Vec2>(Vec2(0)));
  feedback_on_index_ =
      forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics, new Value<bool>(false));
  cache_index_ = forces_.allocateCacheEntry(state, SimTK::Stage::Dynamics, new Value<Cache>());
}

void MotorDrive::realizeModel(State& state) const {
  z_start_ = forces_.allocateZ(state, SimTK::Vector(controller_start() + controller_dim_, 0.0));
}

void MotorDrive::set_held_voltages(State& state, const Voltages& u) const {
  Value<Vec2>::updDowncast(forces_.updDiscreteVariable(state, held_voltages_index_)) =
      Vec2(u[0], u[1]);
}

Voltages MotorDrive::held_voltages(const State& state) const {
  const Vec2& held = Value<Vec2>::downcast(forces_.getDiscreteVariable(state, held_voltages_index_));
  return {held[0], held[1]};
}

void MotorDrive::set_feedback_on(State& state, bool on) const {
  Value<bool>::updDowncast(forces_.updDiscreteVariable(state, feedback_on_index_)) = on;
}

bool MotorDrive::feedback_on(const State& state) const {
  return Value<bool>::downcast(forces_.getDiscreteVariable(state, feedback_on_index_));
}

int MotorDrive::controller_dim(const State& state) const {
  return forces_.getZ(state).size() - z_start_ - controller_start();
}

std::vector<double> MotorDrive::controller_state(const State& state) const {
  std::vector<double> controller;
  fill_controller_state(state, controller);
  return controller;
}

void MotorDrive::fill_controller_state(const State& state, std::vector<double>& out) const {
  const SimTK::Vector& z = forces_.getZ(state);
  out.resize(controller_dim(state));
  for (int i = 0; i < static_cast<int>(out.size()); ++i)
    out[i] = z[z_start_ + controller_start() + i];
}

void MotorDrive::set_controller_state(State& state, const std::vector<double>& values) const {
  SimTK::Vector& z = forces_.updZ(state);
  for (int i = 0; i < static_cast<int>(values.size()); ++i)
    z[z_start_ + controller_start() + i] = values[i];
}

double MotorDrive::shaft_work(const State& state) const { return forces_.getZ(state)[z_start_]; }

double MotorDrive::gap(const State& state, int i) const { return forces_.getZ(state)[z_start_ + 1 + i]; }

void MotorDrive::set_gap(State& state, int i, double gap_rad) const {
  forces_.updZ(state)[z_start_ + 1 + i] = gap_rad;
}

GearPlay MotorDrive::play(const State& state, int i) const { return cache(state).plays[i]; }

void MotorDrive::reset_auxiliary_states(State& state) const {
  SimTK::Vector& z = forces_.updZ(state);
  z[z_start_] = 0.0;
  if (has_backlash()) z[z_start_ + 1] = z[z_start_ + 2] = 0.0;  // the teeth centred in the play
  if (has_inductance()) {
    const Vec2 volts = source_voltages(state);
    const std::array<double, 2> rates = bodies_.shaft_rates(state);
    for (int i = 0; i < 2; ++i)
      z[z_start_ + 1 + i] = resistive_current(volts[i], rates[i]);
  }
}

double MotorDrive::resistive_current(double voltage_V, double shaft_rate) const {
  return (driver_voltage(law(), voltage_V) -
          law().back_emf_constant * (law().gear_ratio * shaft_rate)) /
         law().resistance;
}

const MotorDrive::Cache& MotorDrive::cache(const State& state) const {
  return Value<Cache>::downcast(forces_.getCacheEntry(state, cache_index_));
}

Vec2 MotorDrive::source_voltages(const State& state) const {
  if (!(feedback_ && feedback_on(state)))
    return Value<Vec2>::downcast(forces_.getDiscreteVariable(state, held_voltages_index_));
  fill_controller_state(state, z_scratch_);
  Voltages u{};
  call_feedback([&] { feedback_->voltages(state.getTime(), bodies_.canonical(state), z_scratch_, u); });
  if (!std::isfinite(u[0]) || !std::isfinite(u[1])) {
    last_error_ = "the feedback law returned non-finite voltages (" + std::to_string(u[0]) +
                  ", " + std::to_string(u[1]) + ") at t = " + std::to_string(state.getTime()) +
                  " s";
    throw std::runtime_error(last_error_);
  }
  return Vec2(u[0], u[1]);
}

void MotorDrive::calcForce(const State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                           SimTK::Vector_<Vec3>&, SimTK::Vector& mobility_forces) const {
  Cache& cache = Value<Cache>::updDowncast(forces_.updCacheEntry(state, cache_index_));
  cache.voltages = source_voltages(state);
  const std::array<double, 2> rates = bodies_.shaft_rates(state);
  for (int i = 0; i < 2; ++i) {
    cache.shaft_rates[i] = rates[i];
    if (has_inductance())
      cache.torques[i] = wheel_torque_at_current(law(), forces_.getZ(state)[z_start_ + 1 + i], rates[i]);
    else if (has_backlash()) {
      cache.plays[i] = gear_play(law(), cache.voltages[i], rates[i], gap(state, i));
      cache.torques[i] = wheel_torque_through_play(law(), cache.voltages[i], rates[i], cache.plays[i].engaged);
    } else
      cache.torques[i] = wheel_torque(law(), cache.voltages[i], rates[i]);
  }
  // A mobility force on the wheel pin is the motor torque on the wheel about a2 together with
  // its reaction on the chassis.
  bodies_.wheel_right.applyOneMobilityForce(state, 0, cache.torques[0], mobility_forces);
  bodies_.wheel_left.applyOneMobilityForce(state, 0, cache.torques[1], mobility_forces);
}

void MotorDrive::realizeAcceleration(const State& state) const {
  const Cache& values = cache(state);
  SimTK::Vector& zdot = forces_.updZDot(state);
  zdot[z_start_] = ~values.torques * values.shaft_rates;  // shaft power, W
  if (has_inductance()) {
    const SimTK::Vector& z = forces_.getZ(state);
    // L i' = V_a - R i - k_e N w: the driver's voltage after its dead band, the motor's
    // speed through the gear.
    for (int i = 0; i < 2; ++i)
      zdot[z_start_ + 1 + i] =
          (driver_voltage(law(), values.voltages[i]) -
           law().resistance * z[z_start_ + 1 + i] -
           law().back_emf_constant * (law().gear_ratio * values.shaft_rates[i])) /
          inductance_;
  }
  if (has_backlash())
    for (int i = 0; i < 2; ++i)
      zdot[z_start_ + 1 + i] = values.plays[i].gap_rate;  // calcForce's, at this state
  const int dim = controller_dim(state);
  if (dim == 0) return;
  const int start = z_start_ + controller_start();
  if (feedback_ && feedback_on(state) && feedback_->state_rate) {
    fill_controller_state(state, z_scratch_);
    zdot_scratch_.assign(dim, 0.0);
    call_feedback([&] {
      feedback_->state_rate(state.getTime(), bodies_.canonical(state), z_scratch_, zdot_scratch_);
    });
    for (int i = 0; i < dim; ++i) {
      if (!std::isfinite(zdot_scratch_[i])) {
        last_error_ = "the feedback law's state_rate is not finite at t = " +
                      std::to_string(state.getTime()) + " s";
        throw std::runtime_error(last_error_);
      }
      zdot[start + i] = zdot_scratch_[i];
    }
  } else {
    for (int i = 0; i < dim; ++i) zdot[start + i] = 0.0;  // held voltages: z is held too
  }
}

void ChassisLoad::realizeTopology(State& state) const {
  load_index_ =
      forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics, new Value<Vec3>(Vec3(0)));
}

void ChassisLoad::set_load(State& state, const Vec3& load) const {
  Value<Vec3>::updDowncast(forces_.updDiscreteVariable(state, load_index_)) = load;
}

void ChassisLoad::calcForce(const State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                            SimTK::Vector_<Vec3>&, SimTK::Vector&) const {
  const Vec3& load = Value<Vec3>::downcast(forces_.getDiscreteVariable(state, load_index_));
  const double force_N = load[0], height_m = load[1], torque_Nm = load[2];
  if (force_N != 0.0)  // horizontal, along a1, at the chassis point h b3
    bodies_.chassis.applyForceToBodyPoint(state, Vec3(0, 0, height_m),
                                          force_N * bodies_.forward_direction(state),
                                          body_forces);
  if (torque_Nm != 0.0)
    bodies_.chassis.applyBodyTorque(state, torque_Nm * bodies_.axle_direction(state),
                                    body_forces);
}

}  // namespace twip::full
