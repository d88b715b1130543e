// SimTK side: the full model's Simbody system, its integrator and the plain interface.
#include "robot_system.hpp"

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "contact_forces.hpp"
#include "motor_drive.hpp"
#include "robot_bodies.hpp"
#include "twip/format.hpp"

namespace twip::full {
namespace {

using SimTK::Stage;
using SimTK::State;

std::unique_ptr<SimTK::Integrator> make_integrator(const std::string& name,
                                                   const SimTK::System& system) {
  // Only integrators built on Simbody's AbstractIntegratorRep: with interpolation off they
  // stop exactly at the report time, and reinitialize() after a discrete change is just a
  // flag (the step size is kept). CPodes is left out: it steps past the report time and
  // interpolates back, and a multistep restart at every control sample would be costly.
  if (name == "rk-merson") return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  if (name == "rk3") return std::make_unique<SimTK::RungeKutta3Integrator>(system);
  if (name == "rk-feldberg") return std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
  if (name == "rk2") return std::make_unique<SimTK::RungeKutta2Integrator>(system);
  if (name == "verlet") return std::make_unique<SimTK::VerletIntegrator>(system);
  throw std::invalid_argument("unknown integrator " + name);
}

/// Largest raw position (m, rad) or velocity (m/s) constraint residual; Stage::Velocity.
double max_abs_constraint_error(const State& s) {
  double worst = 0.0;
  for (int i = 0; i < s.getQErr().size(); ++i) worst = std::max(worst, std::abs(s.getQErr()[i]));
  for (int i = 0; i < s.getUErr().size(); ++i) worst = std::max(worst, std::abs(s.getUErr()[i]));
  return worst;
}

}  // namespace

const std::vector<std::string>& integrator_names() {
  static const std::vector<std::string> names{"rk-merson", "rk3", "rk-feldberg", "rk2",
                                              "verlet"};
  return names;
}

struct RobotSystem::Impl {
  RobotParams params;
  SystemOptions options;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  RobotBodies bodies{matter, params};
  SimTK::Force::Gravity gravity{forces, matter, -SimTK::ZAxis, params.gravity};
  MotorDrive* motors = nullptr;  // owned by `forces`
  ChassisLoad* load = nullptr;   // owned by `forces`
  std::unique_ptr<SimTK::Integrator> integrator;
  PlainFeedback feedback;        // the law MotorDrive calls while feedback is on
  bool must_restart = false;     // a discrete input changed since the last step
  Counters earlier;              // statistics of earlier integrator runs since reset()
  // Scratch state for derivative_at(): copying a Simbody State (with all its cache) costs
  // several realizations, so one copy is kept and refreshed only when the layout changes.
  mutable State scratch;
  mutable bool scratch_valid = false;
  bool integrator_started = false;

  Impl(const RobotParams& p, const SystemOptions& o) : params(p), options(o) {
    // A Force::Custom handle adopts its implementation into the subsystem, which owns it
    // from then on; the temporary handle itself is not needed.
    motors = new MotorDrive(forces, bodies, params);
    SimTK::Force::Custom(forces, motors);  // NOLINT(bugprone-unused-raii): adopts, see above
    load = new ChassisLoad(forces, bodies);
    SimTK::Force::Custom(forces, load);  // NOLINT(bugprone-unused-raii): adopts, see above
    system.realizeTopology();
    const State& defaults = system.getDefaultState();
    system.realize(defaults, Stage::Instance);
    bodies.cache_constraint_layout(defaults);
    integrator = configured(options.integrator.empty() ? kDefaultIntegrator : options.integrator);
  }

  // rk-merson for every control mode, from measurements (docs/performance.md): rk3 is 1.45x
  // faster for a smooth 1 kHz zero-order-hold LQR but took 5x the steps under PISMC's 1 kHz
  // chattering (mismatch study), so an automatic switch to it was built, measured and dropped.
  static constexpr const char* kDefaultIntegrator = "rk-merson";

  std::unique_ptr<SimTK::Integrator> configured(const std::string& name) const {
    std::unique_ptr<SimTK::Integrator> made = make_integrator(name, system);
    made->setAccuracy(options.accuracy);
    made->setConstraintTolerance(options.constraint_tolerance);
    if (options.max_step_s > 0) made->setMaximumStepSize(options.max_step_s);
    // Output instants between input changes are interpolated (the integrator steps on up to
    // the advance limit, the next input change); at an input change stepTo() is called with
    // the limit at the report time, so it stops exactly there.
    made->setAllowInterpolation(true);
    // With gear backlash each internal step returns, so a step past an end of the play can
    // be undone (advance_with_play).
    if (params.gear_backlash > 0.0) made->setReturnEveryInternalStep(true);
    // stepTo() returns after this many internal steps, so advance_to() can check the work
    // budget; the next stepTo() continues the same step sequence.
    made->setInternalStepLimit(kStepsBetweenChecks);
    return made;
  }

  static constexpr int kStepsBetweenChecks = 1000;

  /// Steps attempted (accepted and rejected) since reset().
  long attempted_steps() const {
    return earlier.steps + earlier.failed_steps + integrator->getNumStepsAttempted();
  }

  const State& state() const { return integrator->getState(); }
  State& mutable_state() { return integrator->updAdvancedState(); }

  /// `base` re-realized at Model stage with a controller z of size `controller_dim`. Discrete
  /// variables (allocated at Topology stage) keep their values; the continuous variables
  /// q, u, z are re-allocated with default values.
  State resized(const State& base, int controller_dim) {
    motors->set_controller_dim(controller_dim);
    State s = base;
    s.invalidateAll(Stage::Model);
    system.realizeModel(s);
    return s;
  }

  /// Adds the stepping integrator's statistics to `earlier` (before it is re-initialized).
  void retire_statistics() {
    earlier.steps += integrator->getNumStepsTaken();
    earlier.failed_steps += integrator->getNumStepsAttempted() - integrator->getNumStepsTaken();
    earlier.realizations += integrator->getNumRealizations();
    earlier.projections += integrator->getNumProjections();
  }

  void start_integrator(const State& initial) {
    // Simbody asserts when asked for statistics before the first initialize().
    if (integrator_started) retire_statistics();
    integrator->initialize(initial);
    integrator->resetAllStatistics();  // initialize() keeps the realization count
    integrator_started = true;
    must_restart = false;
  }

  /// Before an input changes: if the reported state is interpolated (the integrator has
  /// stepped past it), restart from the reported state, so the change takes effect at the
  /// reported time and not at the integrator's. Only when the caller changes an input before
  /// the limit it gave advance_to(); the simulate loop never does.
  void settle_at_reported_time() {
    if (!integrator->isStateInterpolated()) return;
    const State reported = state();
    start_integrator(reported);
  }

  /// Projects u onto the rolling constraints (the rolling formulas already satisfy them up to
  /// rounding, so this only cleans rounding) and realizes through Acceleration.
  void make_consistent(State& s) const {
    system.realize(s, Stage::Velocity);
    system.projectU(s, options.constraint_tolerance);
    system.realize(s, Stage::Acceleration);
  }

  void set_gravity_for_slope(State& s, double slope_rad) const {
    gravity.setGravityVector(
        s, params.gravity * SimTK::Vec3(-std::sin(slope_rad), 0, -std::cos(slope_rad)));
  }

  /// Throws when the integration ended or used up the run's work budget.
  void check_progress() const {
    if (integrator->isSimulationOver())
      throw std::runtime_error(SimTK::Integrator::getTerminationReasonString(
          integrator->getTerminationReason()));
    if (attempted_steps() >= options.max_steps_per_run)
      throw std::runtime_error("the run's work budget of " +
                               std::to_string(options.max_steps_per_run) +
                               " integration steps is used up (a stiff or runaway solution)");
  }

  /// To t_s with gear backlash, one internal step at a time and never past t_s, as the ODE
  /// models step: a step in which a gap met an end of its play is undone and retried shorter,
  /// and a gap at an end is set onto it (actuator.hpp, play_meeting_fraction and
  /// snapped_gap). False when `stop` was raised.
  bool advance_with_play(double t_s, const std::atomic<bool>* stop) {
    const Actuator& law = motors->actuator();
    double target = t_s;
    while (integrator->getTime() < t_s) {
      const State before = state();
      integrator->stepTo(target, target);
      check_progress();
      const double fraction = play_meeting_fraction(law, {motors->gap(before, 0), motors->gap(before, 1)},
                                                    {motors->gap(state(), 0), motors->gap(state(), 1)});
      if (fraction < 1.0) {
        const double t0 = before.getTime();
        target = t0 + std::max(fraction * (integrator->getTime() - t0), 1e-14 * std::max(1.0, t0));
        start_integrator(before);
        continue;
      }
      State at = state();
      system.realize(at, Stage::Dynamics);
      const double snapped[] = {snapped_gap(law, motors->gap(at, 0), motors->play(at, 0)),
                                snapped_gap(law, motors->gap(at, 1), motors->play(at, 1))};
      if (snapped[0] != motors->gap(at, 0) || snapped[1] != motors->gap(at, 1)) {
        for (int i = 0; i < 2; ++i) motors->set_gap(at, i, snapped[i]);
        start_integrator(at);
      }
      if (integrator->getTime() >= target) target = t_s;
      if (stop && stop->load()) return false;
    }
    return true;
  }

  /// Runs `action`; Simbody's exceptions become std::runtime_error naming what failed, when,
  /// and the underlying cause (a feedback-law error is reported first: Simbody's integrator
  /// only says that the step could not be taken).
  template <class F>
  auto translating_simbody_errors(const char* what, F&& action) const {
    motors->clear_last_error();
    try {
      return action();
    } catch (const std::invalid_argument&) {
      throw;
    } catch (const std::exception& e) {
      const std::string cause =
          motors->last_error().empty() ? "" : motors->last_error() + "; Simbody: ";
      throw std::runtime_error(std::string("full model: ") + what + " failed at t = " +
                               format_number(state().getTime()) + " s: " + cause + e.what());
    }
  }
};

RobotSystem::RobotSystem(const RobotParams& params, const SystemOptions& options)
    : impl_(std::make_unique<Impl>(params, options)) {
  reset(Canonical{}, 0.0, {});
}

RobotSystem::~RobotSystem() = default;

void RobotSystem::reset(const Canonical& y0, double t0_s, const std::vector<double>& z0) {
  Impl& m = *impl_;
  m.translating_simbody_errors("reset", [&] {
    m.motors->set_feedback(nullptr);
    m.feedback = PlainFeedback{};
    State s = m.resized(m.system.getDefaultState(), static_cast<int>(z0.size()));
    s.updTime() = t0_s;
    m.bodies.set_canonical(s, y0);
    m.motors->set_held_voltages(s, {0.0, 0.0});
    m.motors->set_feedback_on(s, false);
    m.motors->set_controller_state(s, z0);
    m.load->set_load(s, SimTK::Vec3(0));
    m.set_gravity_for_slope(s, 0.0);
    m.make_consistent(s);
    m.motors->reset_auxiliary_states(s);
    m.start_integrator(s);
    m.integrator->resetAllStatistics();  // statistics count from here
    m.earlier = Counters{};
    // Verify: the projected state still reads back as y0 and satisfies the constraints.
    const State& started = m.state();
    m.system.realize(started, Stage::Velocity);
    const Canonical y = m.bodies.canonical(started);
    double worst = 0.0;
    for (int i = 0; i < 6; ++i)
      worst = std::max(worst, std::abs(y[i] - y0[i]) / std::max(1.0, std::abs(y0[i])));
    const double residual = max_abs_constraint_error(started);
    if (!(worst <= 1e-9) || !(residual <= m.options.constraint_tolerance))
      throw std::runtime_error("state not consistent with rolling (canonical mismatch " +
                               std::to_string(worst) + ", constraint residual " +
                               std::to_string(residual) + ")");
    return 0;
  });
}

void RobotSystem::set_voltages(const Voltages& u) {
  Impl& m = *impl_;
  // Unchanged held voltages are no discontinuity: the integrator just continues.
  if (!m.motors->feedback_on(m.state()) && m.motors->held_voltages(m.state()) == u) return;
  m.settle_at_reported_time();
  State& s = m.mutable_state();
  if (m.motors->feedback_on(s)) {
    m.motors->set_feedback_on(s, false);
    m.must_restart = true;
  }
  if (m.motors->held_voltages(s) != u) {
    m.motors->set_held_voltages(s, u);
    m.must_restart = true;
  }
}

void RobotSystem::set_feedback(PlainFeedback feedback) {
  Impl& m = *impl_;
  m.translating_simbody_errors("set_feedback", [&] {
    m.settle_at_reported_time();
    const int dim = m.motors->controller_dim(m.state());
    if (feedback.state_dim != dim && dim != 0)
      throw std::invalid_argument("controller state z has size " + std::to_string(dim) +
                                  ", the law's state_dim is " +
                                  std::to_string(feedback.state_dim));
    m.feedback = std::move(feedback);
    m.motors->set_feedback(&m.feedback);
    if (m.feedback.state_dim == dim) {
      m.motors->set_feedback_on(m.mutable_state(), true);
      m.must_restart = true;
      return 0;
    }
    // z was empty: re-allocate it at Model stage (zeros), carrying the rest of the state over.
    const State old = m.state();
    State s = m.resized(old, m.feedback.state_dim);
    s.updTime() = old.getTime();
    s.updQ() = old.getQ();
    s.updU() = old.getU();
    SimTK::Vector& z = m.forces.updZ(s);
    const SimTK::Vector& old_z = m.forces.getZ(old);
    for (int i = 0; i < old_z.size(); ++i) z[i] = old_z[i];
    m.motors->set_feedback_on(s, true);
    m.system.realize(s, Stage::Acceleration);  // no projection: the state was consistent
    m.start_integrator(s);
    return 0;
  });
}

void RobotSystem::set_load(const LoadValues& load) {
  Impl& m = *impl_;
  m.translating_simbody_errors("set_load", [&] {
    m.settle_at_reported_time();
    return 0;
  });
  State& s = m.mutable_state();
  m.load->set_load(s, SimTK::Vec3(load.force_N, load.force_height_m, load.pitch_torque_Nm));
  m.set_gravity_for_slope(s, load.ground_slope_rad);
  m.must_restart = true;
}

bool RobotSystem::advance_to(double t_s, double advance_limit_s,
                             const std::atomic<bool>* stop) {
  Impl& m = *impl_;
  const double now = m.state().getTime();
  if (!(t_s >= now))
    throw std::invalid_argument("time " + format_number(t_s) + " s is before the current time " +
                                format_number(now) + " s");
  if (t_s == now) return true;
  return m.translating_simbody_errors("integration", [&] {
    if (m.must_restart) {
      // The inputs changed discontinuously: restart the step (Simbody keeps the step size).
      m.integrator->reinitialize(Stage::Dynamics, false);
      m.must_restart = false;
    }
    if (m.params.gear_backlash > 0.0) {
      if (!m.advance_with_play(t_s, stop)) return false;
    }
    while (m.integrator->getTime() < t_s) {
      m.integrator->stepTo(t_s, std::max(t_s, advance_limit_s));
      m.check_progress();
      if (stop && stop->load()) return false;
    }
    const SimTK::Vector& y = m.state().getY();
    for (int i = 0; i < y.size(); ++i)
      if (!std::isfinite(y[i])) throw std::runtime_error("non-finite state");
    return true;
  });
}

Snapshot RobotSystem::snapshot() const {
  const Impl& m = *impl_;
  return m.translating_simbody_errors("observe", [&] {
    const State& s = m.state();
    m.system.realize(s, Stage::Acceleration);  // the contact forces need the multipliers
    Snapshot out;
    out.t_s = s.getTime();
    out.y = m.bodies.canonical(s);
    out.z = m.motors->controller_state(s);
    const SimTK::Vec3& origin = m.bodies.axle.getBodyOriginLocation(s);
    out.x_m = origin[0];
    out.y_m = origin[1];
    const MotorDrive::Cache& motor = m.motors->cache(s);
    out.voltages = {motor.voltages[0], motor.voltages[1]};
    const std::array<double, 2> phi = m.bodies.wheel_angles(s);
    out.wheel_angle_R_rad = phi[0];
    out.wheel_angle_L_rad = phi[1];
    out.slip_speed_mps = m.bodies.slip_speed(s);
    out.constraint_error = max_abs_constraint_error(s);
    out.contact = ground_forces(m.matter, m.bodies, s);
    return out;
  });
}

Canonical RobotSystem::derivative() const {
  const Impl& m = *impl_;
  return m.translating_simbody_errors("derivative", [&] {
    m.system.realize(m.state(), Stage::Acceleration);
    return m.bodies.canonical_derivative(m.state());
  });
}

Canonical RobotSystem::derivative_at(const Canonical& y, const Voltages& u,
                                      const LoadValues& load, bool ideal_driver) const {
  const Impl& m = *impl_;
  // Off again however this returns (the flag is not in the State, see MotorDrive).
  struct IdealDriver {
    const MotorDrive& motors;
    IdealDriver(const MotorDrive& d, bool on) : motors(d) { motors.set_ideal_driver(on); }
    ~IdealDriver() { motors.set_ideal_driver(false); }
  } ideal(*m.motors, ideal_driver);
  return m.translating_simbody_errors("derivative", [&] {
    if (!m.scratch_valid || m.scratch.getNY() != m.state().getNY()) {
      m.scratch = m.state();  // the integrator's state itself is never touched here
      m.scratch_valid = true;
    }
    State& s = m.scratch;
    s.updTime() = m.state().getTime();
    m.bodies.set_canonical(s, y);
    m.motors->set_held_voltages(s, u);
    m.motors->set_feedback_on(s, false);
    m.load->set_load(s, SimTK::Vec3(load.force_N, load.force_height_m, load.pitch_torque_Nm));
    m.set_gravity_for_slope(s, load.ground_slope_rad);
    m.system.realize(s, Stage::Velocity);
    m.motors->reset_auxiliary_states(s);  // armature currents at their resistive values
    m.make_consistent(s);
    return m.bodies.canonical_derivative(s);
  });
}

double RobotSystem::mechanical_energy() const {
  const Impl& m = *impl_;
  m.system.realize(m.state(), Stage::Dynamics);
  return m.system.calcEnergy(m.state());
}

double RobotSystem::motor_shaft_power() const {
  const Impl& m = *impl_;
  m.system.realize(m.state(), Stage::Dynamics);
  const MotorDrive::Cache& motor = m.motors->cache(m.state());
  return ~motor.torques * motor.shaft_rates;
}

double RobotSystem::motor_shaft_work() const { return impl_->motors->shaft_work(impl_->state()); }

std::array<double, 2> RobotSystem::wheel_centre_heights() const {
  const Impl& m = *impl_;
  m.system.realize(m.state(), Stage::Position);
  return {m.bodies.wheel_right.getBodyOriginLocation(m.state())[2],
          m.bodies.wheel_left.getBodyOriginLocation(m.state())[2]};
}

Counters RobotSystem::counters() const {
  const SimTK::Integrator& integ = *impl_->integrator;
  Counters c = impl_->earlier;
  c.steps += integ.getNumStepsTaken();
  c.failed_steps += integ.getNumStepsAttempted() - integ.getNumStepsTaken();
  c.realizations += integ.getNumRealizations();
  c.projections += integ.getNumProjections();
  return c;
}

}  // namespace twip::full
