// The Simbody bound (issue 28 part 4): the same robot assembled from Simbody's built-in
// elements against twip's `full` model (custom axle mobilizer, custom rolling constraint,
// custom motor force), in one process, 10 s LQR from 0.1 rad at 1 kHz ZOH, rk-merson at
// accuracy 1e-8 and constraint tolerance 1e-10 for both.
//
//   build/twip_bench --benchmark_filter=SimbodyBuiltIn
//
// Built-in robot: the axle frame on a Planar mobilizer (heading, x, y; massless, not
// terminal), the chassis on a Pin about the axle (pitch), each wheel on a Pin about the chassis
// at +-D/2 (its angle relative to the chassis: the motor's); three Constraint::NoSlip1D with
// the axle frame as the case body (the contact points below the wheel centres move with it):
// longitudinal at each wheel, lateral at the right wheel (the left wheel's lateral condition is
// the same equation: the rigid axle). The DC motor is Force::MobilityConstantForce (k_m V / R,
// set at each control instant) plus Force::MobilityLinearDamper (k_m k_e / R) on the wheel's
// pin; Force::Gravity. So the same physics as `full` (docs/models.md) from stock parts; the
// pitch of the two runs agrees to the integrators' tolerance (printed).
//
// Printed per robot: CPU per run, integrator steps, realizations, CPU per realization. The
// built-in loop does only what the ZOH law needs (no contact forces, no observation), so its
// figure bounds what any twip layer could save.
#include <benchmark/benchmark.h>

#include <Simbody.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "support/process_cpu.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

using bench::process_cpu_s;

using SimTK::Vec3;

SimTK::Transform pin_about_y_at(const Vec3& origin) {
  return SimTK::Transform(SimTK::Rotation(-SimTK::Pi / 2, SimTK::XAxis), origin);
}

struct BuiltInRobot {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Planar axle;
  SimTK::MobilizedBody::Pin chassis, wheel_R, wheel_L;
  SimTK::Force::MobilityConstantForce drive_R, drive_L;

  explicit BuiltInRobot(const RobotParams& p) {
    const double r = p.wheel_radius, half = 0.5 * p.wheel_track;
    SimTK::Force::Gravity(forces, matter, -SimTK::ZAxis, p.gravity);
    const Vec3 com(0, 0, p.com_height);
    const SimTK::Inertia central(p.chassis_roll_inertia, p.chassis_pitch_inertia, p.chassis_yaw_inertia);
    const SimTK::Body::Rigid chassis_body(
        SimTK::MassProperties(p.chassis_mass, com, central.shiftFromMassCenter(com, p.chassis_mass)));
    const SimTK::Body::Rigid wheel_body(SimTK::MassProperties(
        p.wheel_mass, Vec3(0), SimTK::Inertia(p.wheel_inertia / 2, p.wheel_inertia, p.wheel_inertia / 2)));
    axle = SimTK::MobilizedBody::Planar(matter.updGround(), SimTK::Transform(Vec3(0, 0, r)),
                                        SimTK::Body::Massless(), SimTK::Transform());
    chassis = SimTK::MobilizedBody::Pin(axle, pin_about_y_at(Vec3(0)), chassis_body, pin_about_y_at(Vec3(0)));
    wheel_R = SimTK::MobilizedBody::Pin(chassis, pin_about_y_at(Vec3(0, -half, 0)), wheel_body, pin_about_y_at(Vec3(0)));
    wheel_L = SimTK::MobilizedBody::Pin(chassis, pin_about_y_at(Vec3(0, half, 0)), wheel_body, pin_about_y_at(Vec3(0)));
    const SimTK::UnitVec3 forward(SimTK::XAxis), lateral(SimTK::YAxis);
    SimTK::Constraint::NoSlip1D(axle, Vec3(0, -half, -r), forward, matter.updGround(), wheel_R);
    SimTK::Constraint::NoSlip1D(axle, Vec3(0, half, -r), forward, matter.updGround(), wheel_L);
    SimTK::Constraint::NoSlip1D(axle, Vec3(0, -half, -r), lateral, matter.updGround(), wheel_R);
    const double damping = p.motor_torque_constant * p.motor_back_emf_constant / p.motor_resistance;
    SimTK::Force::MobilityLinearDamper(forces, wheel_R, SimTK::MobilizerUIndex(0), damping);
    SimTK::Force::MobilityLinearDamper(forces, wheel_L, SimTK::MobilizerUIndex(0), damping);
    drive_R = SimTK::Force::MobilityConstantForce(forces, wheel_R, SimTK::MobilizerUIndex(0), 0.0);
    drive_L = SimTK::Force::MobilityConstantForce(forces, wheel_L, SimTK::MobilizerUIndex(0), 0.0);
    system.realizeTopology();
  }

  /// Canonical state (straight runs: s = x along the heading from the origin).
  State canonical(const SimTK::State& s) const {
    const double heading = axle.getOneQ(s, 0), c = std::cos(heading), sn = std::sin(heading);
    State y;
    y << c * axle.getOneQ(s, 1) + sn * axle.getOneQ(s, 2), c * axle.getOneU(s, 1) + sn * axle.getOneU(s, 2),
        chassis.getOneQ(s, 0), chassis.getOneU(s, 0), heading, axle.getOneU(s, 0);
    return y;
  }
};

struct Measured {
  double cpu_s = 0.0;
  long steps = 0, realizations = 0;
  std::vector<double> pitch;  ///< every 10 ms
};

Measured run_built_in(const RobotParams& p, const GainMatrix& K) {
  BuiltInRobot robot(p);
  SimTK::State s = robot.system.getDefaultState();
  robot.chassis.setOneQ(s, 0, 0.1);
  robot.wheel_R.setOneQ(s, 0, -0.1);  // wheels at absolute angle zero
  robot.wheel_L.setOneQ(s, 0, -0.1);
  SimTK::RungeKuttaMersonIntegrator integrator(robot.system);
  integrator.setAccuracy(1e-8);
  integrator.setConstraintTolerance(1e-10);
  integrator.setAllowInterpolation(false);
  Measured out;
  const double start = process_cpu_s();
  integrator.initialize(s);
  const double gain = p.motor_torque_constant / p.motor_resistance;
  for (int k = 0; k < 10000; ++k) {
    if (k % 10 == 0) out.pitch.push_back(integrator.getState().getQ()[robot.chassis.getFirstQIndex(s)]);
    SimTK::State& now = integrator.updAdvancedState();
    const Input u = -K * robot.canonical(now);
    robot.drive_R.setForce(now, gain * u[0]);
    robot.drive_L.setForce(now, gain * u[1]);
    integrator.reinitialize(SimTK::Stage::Dynamics, false);
    // After a reinitialize the first stepTo only reports the start of the interval.
    while (integrator.getTime() < 1e-3 * (k + 1) && !integrator.isSimulationOver())
      integrator.stepTo(1e-3 * (k + 1));
  }
  out.pitch.push_back(robot.chassis.getOneQ(integrator.getState(), 0));
  out.cpu_s = process_cpu_s() - start;
  out.steps = integrator.getNumStepsTaken();
  out.realizations = integrator.getNumRealizations();
  return out;
}

Measured run_twip_full(const RobotParams& p, const ControllerSpec& spec, const LinearModel& design) {
  const auto plant = make_plant("full", p);
  const auto controller = build_controller(spec, design, "bench");
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.1;
  scenario.duration_s = 10.0;
  scenario.output_period_s = 0.01;
  Measured out;
  const double start = process_cpu_s();
  const Trajectory t = simulate(*plant, *controller, scenario);
  out.cpu_s = process_cpu_s() - start;
  out.steps = t.stats.steps;
  out.realizations = t.stats.rhs_evaluations;
  for (const Observation& o : t.samples) out.pitch.push_back(o.y[kPitch]);
  return out;
}

void BM_SimbodyBuiltIn(benchmark::State& state) {
  const RobotParams p;
  ControllerSpec spec;
  spec.type = "lqr";
  spec.options.sample_period_s = 1e-3;
  const LinearModel design = make_plant("reduced", p)->linearize();
  const GainMatrix K = build_controller(spec, design, "bench")->linear_part(0.0)->compensator.D;
  std::vector<Measured> built_in, custom;
  for (auto _ : state)
    for (int round = 0; round < 3; ++round) {  // interleaved against load changes
      built_in.push_back(run_built_in(p, K));
      custom.push_back(run_twip_full(p, spec, design));
    }
  const auto median_cpu = [](std::vector<Measured> runs) {
    std::sort(runs.begin(), runs.end(), [](const Measured& a, const Measured& b) { return a.cpu_s < b.cpu_s; });
    return runs[runs.size() / 2];
  };
  const Measured b = median_cpu(built_in), c = median_cpu(custom);
  double difference = 0.0;
  for (size_t i = 0; i < std::min(b.pitch.size(), c.pitch.size()); ++i)
    difference = std::max(difference, std::abs(b.pitch[i] - c.pitch[i]));
  std::printf("\n10 s LQR from 0.1 rad, 1 kHz ZOH, rk-merson 1e-8, median of 3:\n"
              "%-34s %10s %7s %13s %16s\n", "robot", "CPU_ms", "steps", "realizations", "us/realization");
  for (const auto& [name, m] : {std::pair<const char*, Measured>{"Simbody built-in elements", b},
                                {"twip full (custom elements)", c}})
    std::printf("%-34s %10.1f %7ld %13ld %16.2f\n", name, 1e3 * m.cpu_s, m.steps, m.realizations,
                1e6 * m.cpu_s / static_cast<double>(m.realizations));
  std::printf("largest pitch difference at the 10 ms samples: %.2g rad\n", difference);
  state.counters["built_in_ms"] = 1e3 * b.cpu_s;
  state.counters["custom_ms"] = 1e3 * c.cpu_s;
  state.counters["pitch_difference_rad"] = difference;
}
BENCHMARK(BM_SimbodyBuiltIn)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace twip
