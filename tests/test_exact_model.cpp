// Validation of the `exact` model (closed-form 3-DOF equations of the full 3D robot) against
// the Simbody `full` model, the `reduced` model and its own closed-form Jacobian. Every
// tolerance states its numerical reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include <Eigen/Dense>

#include "test_support.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/models/exact_model.hpp"
#include "twip/models/full_model.hpp"
#include "twip/models/reduced_models.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

using twip::testing::expect_input_error;
using twip::testing::source_file;

/// Random states over the robot's whole working range (tilts to 86 deg, fast turns), volts
/// over the supply range; every other one also under a push at a height, a pitch torque and
/// a slope in either direction.
struct RandomCase {
  State y;
  Input u;
  ExternalLoad load;
};

RandomCase random_case(std::mt19937& rng, bool loaded) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  RandomCase c;
  c.y << unit(rng), 2 * unit(rng), 1.5 * unit(rng), 4 * unit(rng), 3.2 * unit(rng),
      8 * unit(rng);
  c.u << 12 * unit(rng), 12 * unit(rng);
  if (loaded) {
    c.load.force_N = 2 * unit(rng);
    c.load.force_height_m = 0.1 * (1 + unit(rng));
    c.load.pitch_torque_Nm = 0.2 * unit(rng);
    c.load.ground_slope_rad = 0.4 * unit(rng);
  }
  return c;
}

double max_abs(const State& y) { return y.cwiseAbs().maxCoeff(); }

/// The accelerations (v', pitch'', heading'') of a derivative.
Eigen::Vector3d accelerations(const State& dy) {
  return Eigen::Vector3d(dy[kV], dy[kPitchRate], dy[kHeadingRate]);
}

// ------------------------------------------------------------------ exact against full

TEST(ExactModel, AccelerationsEqualFullAtRandomStatesWithLoadsAndSlopes) {
  const RobotParams p = paper_robot_params();
  const ExactDynamics exact{p};
  const auto full = make_plant("full", p);
  std::mt19937 rng(20261216);
  double worst_component = 0.0, worst_vector = 0.0;
  for (int trial = 0; trial < 1000; ++trial) {
    const RandomCase c = random_case(rng, trial % 2 == 1);
    const Eigen::Vector3d a_exact = accelerations(exact.derivative(c.y, c.u, c.load));
    const Eigen::Vector3d a_full = accelerations(full->derivative_at(c.y, c.u, c.load));
    const Eigen::Vector3d diff = (a_full - a_exact).cwiseAbs();
    for (int i = 0; i < 3; ++i)
      worst_component = std::max(worst_component, diff[i] / std::abs(a_exact[i]));
    worst_vector = std::max(worst_vector, diff.maxCoeff() / a_exact.cwiseAbs().maxCoeff());
  }
  std::printf("[ figures  ] exact vs full: max component-relative %.3g, vector-relative %.3g\n",
              worst_component, worst_vector);
  // Both sides are exact equations of the same bodies; they differ by rounding only: ~1e-14
  // of the largest acceleration (Simbody's articulated-body solve and constraint projection
  // against a 2x2 solve). Relative to a single component the same rounding is larger where
  // that component is small by cancellation of its terms (measured 1.8e-12 at worst), so the
  // brief's 1e-12 bound applies to the vector and 1e-10 to each component.
  EXPECT_LT(worst_vector, 1e-12);
  EXPECT_LT(worst_component, 1e-10);
}

/// The experiment's scenario called `name`.
const NamedScenario& scenario_named(const Experiment& e, const std::string& name) {
  for (const NamedScenario& s : e.scenarios)
    if (s.name == name) return s;
  throw std::runtime_error("no scenario " + name);
}

/// The mismatch study's `lqr_reduced` controller on scenario `named`.
std::unique_ptr<Controller> mismatch_controller(const Experiment& e, const NamedScenario& named) {
  for (ControllerSpec spec : e.controllers) {
    if (spec.label != "lqr_reduced") continue;
    if (named.reference) spec.options.reference = *named.reference;
    const LinearModel design = make_plant(spec.design_model, e.robot)->linearize();
    return build_controller(spec, design, "mismatch controller");
  }
  throw std::runtime_error("no lqr_reduced in the mismatch study");
}

TEST(ExactModel, MismatchTurningTrajectoriesEqualFullToIntegratorAccuracy) {
  const Experiment e = load_experiment(source_file("experiments/mismatch.yaml"));
  ModelOptions tight;  // local error 1e-10 per step: both integrators far below the figures
  tight.accuracy = 1e-10;
  tight.constraint_tolerance = 1e-12;
  const auto exact = make_plant("exact", e.robot, tight);
  const auto full = make_plant("full", e.robot, tight);
  const auto reduced = make_plant("reduced", e.robot, tight);
  for (const std::string name : {"turn1", "turn2", "turn4", "turn8", "drive_turn"}) {
    const NamedScenario& named = scenario_named(e, name);
    Scenario scenario = named.scenario;
    scenario.duration_s = 2.0;  // the transient of the tilted start and the turn-in
    const auto controller = mismatch_controller(e, named);
    const Trajectory a = simulate(*exact, *controller, scenario);
    const Trajectory b = simulate(*full, *controller, scenario);
    const Trajectory c = simulate(*reduced, *controller, scenario);
    ASSERT_EQ(a.status, RunStatus::ok) << name << ": " << a.reason;
    ASSERT_EQ(b.status, RunStatus::ok) << name << ": " << b.reason;
    ASSERT_EQ(a.samples.size(), b.samples.size());
    double exact_vs_full = 0.0, reduced_vs_full = 0.0;
    for (std::size_t k = 0; k < a.samples.size(); ++k) {
      exact_vs_full = std::max(exact_vs_full, max_abs(a.samples[k].y - b.samples[k].y));
      if (k < c.samples.size())
        reduced_vs_full = std::max(reduced_vs_full, max_abs(c.samples[k].y - b.samples[k].y));
    }
    std::printf("[ figures  ] %s (2 s, lqr_reduced): max |y_exact - y_full| = %.3g, "
                "max |y_reduced - y_full| = %.3g\n", name.c_str(), exact_vs_full,
                reduced_vs_full);
    // Local error 1e-10 per step in both integrators over ~1e3 steps of a stable closed
    // loop: global errors ~1e-9 (measured <= 1.4e-9; 1e-10 with accuracy 1e-11, so they are
    // the integrators', not the models'); 1e-7 leaves a margin and is 1e4 below what the
    // dropped terms cost the reduced model.
    EXPECT_LT(exact_vs_full, 1e-7) << name;
    EXPECT_GT(reduced_vs_full, 1e3 * exact_vs_full) << name;  // the test can tell models apart
  }
}

// --------------------------------------------------------------- exact against reduced

TEST(ExactModel, EqualsReducedWithoutTurning) {
  const RobotParams p = paper_robot_params();
  const ExactDynamics exact{p};
  const ReducedDynamics reduced{p};
  std::mt19937 rng(7);
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial) {
    RandomCase c = random_case(rng, trial % 2 == 1);
    // No turning: heading_rate = 0, equal volts (so equal wheel torques), and the slope's
    // heading torque zero (heading along the fall line: 0 or pi).
    c.y[kHeadingRate] = 0.0;
    c.y[kHeading] = trial % 4 < 2 ? 0.0 : M_PI;
    c.u[kVL] = c.u[kVR];
    const State a = exact.derivative(c.y, c.u, c.load), b = reduced.derivative(c.y, c.u, c.load);
    // Every term exact adds is a product with heading_rate, or J(pitch) times a zero heading
    // acceleration: the same floating-point sums, equal to the last bit but for sin(pi) ~ 1e-16
    // in the slope's heading torque, divided by J ~ 1e-3: 1e-12 absolute.
    for (int i = 0; i < 6; ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  }
  EXPECT_LT(worst, 1e-12);
  std::printf("[ figures  ] exact vs reduced without turning: max |difference| = %.3g\n", worst);
}

TEST(ExactModel, DiffersFromReducedExactlyByThePitchYawCouplingWhenTurning) {
  const RobotParams p = paper_robot_params();
  State y = State::Zero();
  y[kPitch] = 0.1;
  y[kHeadingRate] = 2.0;
  const State a = ExactDynamics{p}.derivative(y, Input::Zero());
  const State b = ReducedDynamics{p}.derivative(y, Input::Zero());
  // The turning adds (M_p l s w^2, K2 s c w^2) to the planar forces; the heading torque
  // (motor yaw damping only, the Coriolis terms vanish at pitch' = v = 0) is the same in
  // both and divided by J(pitch) instead of J(0).
  const double l = p.com_height, Mp = p.chassis_mass, r = p.wheel_radius;
  const double m = Mp + 2 * p.wheel_mass + 2 * p.wheel_inertia / (r * r);
  const double A1 = p.chassis_pitch_inertia + Mp * l * l;
  const double K2 = Mp * l * l + p.chassis_roll_inertia - p.chassis_yaw_inertia;
  const double sn = std::sin(0.1), cs = std::cos(0.1), w = 2.0;
  Eigen::Matrix2d mass;
  mass << m, Mp * l * cs, Mp * l * cs, A1;
  const Eigen::Vector2d extra =
      mass.inverse() * Eigen::Vector2d(Mp * l * sn * w * w, K2 * sn * cs * w * w);
  EXPECT_NEAR(a[kV] - b[kV], extra[0], 1e-12);  // rounding of accelerations ~10 m/s^2
  EXPECT_NEAR(a[kPitchRate] - b[kPitchRate], extra[1], 1e-12);
  const double J0 = ReducedDynamics{p}.yaw_inertia();
  const double J = J0 + K2 * sn * sn;  // J(pitch) - J(0) = (I_roll + M_p l^2 - I_yaw) s^2
  EXPECT_NEAR(a[kHeadingRate] * J, b[kHeadingRate] * J0, 1e-15);  // same torque, N m ~ 1e-3
  EXPECT_GT(std::abs(extra[1]), 0.01);  // the coupling is visible at these rates
}

// -------------------------------------------------------------------- linearizations

/// max |A - A'| and |B - B'| entrywise, relative to (1 + |entry|).
double linearization_difference(const LinearModel& a, const LinearModel& b) {
  const auto rel = [](double x, double y) { return std::abs(x - y) / (1.0 + std::abs(y)); };
  double worst = 0.0;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) worst = std::max(worst, rel(a.A(i, j), b.A(i, j)));
    for (int j = 0; j < 2; ++j) worst = std::max(worst, rel(a.B(i, j), b.B(i, j)));
  }
  return worst;
}

/// Column j of the central difference of f at x (step 1e-5 relative to the coordinate).
template <class Vector, class Function>
State central_difference(const Vector& x, int j, const Function& f) {
  const double h = 1e-5 * std::max(1.0, std::abs(x[j]));
  Vector plus = x, minus = x;
  plus[j] += h;
  minus[j] -= h;
  return (f(plus) - f(minus)) / (2 * h);
}

/// Central differences of ExactDynamics::derivative in the state and in the volts.
LinearModel central_differences(const ExactDynamics& d, const State& y, const Input& u,
                                const ExternalLoad& load) {
  LinearModel lin;
  const auto of_state = [&](const State& x) { return d.derivative(x, u, load); };
  const auto of_volts = [&](const Input& x) { return d.derivative(y, x, load); };
  for (int j = 0; j < 6; ++j) lin.A.col(j) = central_difference(y, j, of_state);
  for (int j = 0; j < 2; ++j) lin.B.col(j) = central_difference(u, j, of_volts);
  return lin;
}

// Central differences with h = 1e-5: truncation h^2 |f'''| / 6 ~ 2e-11 |f'''| (|f'''| up to
// ~1e3 for the pitch terms: 2e-8) and rounding eps |f| / h ~ 2e-11 |f| (|f| up to ~1e3: 2e-8),
// relative to 1 + |entry|; 1e-6 bounds both. A wrong or missing term costs >= 1e-3.
constexpr double kDifferenceTolerance = 1e-6;

TEST(ExactModel, JacobianEqualsCentralDifferencesAtRandomStates) {
  const ExactDynamics exact{paper_robot_params()};
  std::mt19937 rng(11);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const RandomCase c = random_case(rng, trial % 2 == 1);
    const double d = linearization_difference(exact.linearization_about(c.y, c.u, c.load),
                                              central_differences(exact, c.y, c.u, c.load));
    EXPECT_LT(d, kDifferenceTolerance) << "trial " << trial;
    worst = std::max(worst, d);
  }
  std::printf("[ figures  ] exact Jacobian vs central differences: %.3g\n", worst);
}

/// Steady motions: straight driving at v (with the volts that hold it), turning at w while
/// driving and tilted, standing tilted on a slope, and turning on a slope. (Trimming them to
/// equilibria is the operating-point code's job; the Jacobian holds at any state.)
std::vector<RandomCase> steady_motions(const RobotParams& p) {
  const double volts_per_speed = p.motor_back_emf_constant / p.wheel_radius;
  std::vector<RandomCase> cases(4);
  for (RandomCase& c : cases) c.y.setZero(), c.u.setZero();
  cases[0].y[kV] = 0.5;
  cases[0].u << 0.5 * volts_per_speed, 0.5 * volts_per_speed;
  cases[1].y[kPitch] = 0.05;
  cases[1].y[kV] = 0.3;
  cases[1].y[kHeadingRate] = 3.0;
  cases[1].u << 1.0, 0.2;
  cases[2].y[kPitch] = -0.1;
  cases[2].y[kHeading] = 0.7;
  cases[2].load.ground_slope_rad = 0.2;
  cases[3] = cases[1];
  cases[3].y[kHeading] = 2.0;
  cases[3].load.ground_slope_rad = -0.15;
  return cases;
}

TEST(ExactModel, JacobianAtSteadyMotionsEqualsDifferencesAndFull) {
  const RobotParams p = paper_robot_params();
  const ExactDynamics exact{p};
  const auto full = make_plant("full", p);
  double worst_differences = 0.0, worst_full = 0.0;
  for (const RandomCase& c : steady_motions(p)) {
    const LinearModel lin = exact.linearization_about(c.y, c.u, c.load);
    worst_differences = std::max(worst_differences,
                                 linearization_difference(lin, central_differences(exact, c.y, c.u, c.load)));
    // full's linearize_about: central differences of Simbody, the same bound.
    worst_full = std::max(worst_full,
                          linearization_difference(lin, full->linearize_about(c.y, c.u, c.load)));
  }
  EXPECT_LT(worst_differences, kDifferenceTolerance);
  EXPECT_LT(worst_full, kDifferenceTolerance);
  std::printf("[ figures  ] steady motions: exact Jacobian vs differences %.3g, vs full %.3g\n",
              worst_differences, worst_full);
}

TEST(ExactModel, LinearizationAtRestEqualsReducedsEntryByEntry) {
  const RobotParams p = paper_robot_params();
  const LinearModel exact = ExactDynamics{p}.linearization();
  const LinearModel reduced = ReducedDynamics{p}.linearization();
  // At upright rest every added term is a product of sin(pitch) or of two rates: all their
  // derivatives vanish, and J(0) = reduced's J. So no entry must differ; they are the same
  // formulas summed in another order: a few ulp (1e-16 relative of entries up to 172).
  EXPECT_LT(linearization_difference(exact, reduced), 1e-14);
  EXPECT_EQ(exact.A(kPitchRate, kHeadingRate), 0.0);  // no pitch-yaw coupling upright
  EXPECT_EQ(exact.A(kHeadingRate, kPitch), 0.0);
  EXPECT_NE(exact.A(kPitchRate, kPitch), 0.0);
  EXPECT_EQ(exact.A, make_plant("exact", p)->linearize().A);  // the plant serves this one
}

TEST(ExactModel, TurningCouplesPitchAndYawInTheLinearization) {
  const RobotParams p = paper_robot_params();
  State y = State::Zero();
  y[kHeadingRate] = 2.0;
  const LinearModel turning = ExactDynamics{p}.linearization_about(y, Input::Zero());
  const LinearModel rest = ExactDynamics{p}.linearization();
  // Upright, turning at w: the pitch derivatives of the planar forces gain (M_p l w^2, K2 w^2)
  // (centrifugal on s, pitch-yaw coupling on pitch); M^-1's second row maps them to
  // d pitch''/d pitch += (m K2 - (M_p l)^2) w^2 / det M.
  const double l = p.com_height, Mp = p.chassis_mass, r = p.wheel_radius;
  const double K2 = Mp * l * l + p.chassis_roll_inertia - p.chassis_yaw_inertia;
  const double m = Mp + 2 * p.wheel_mass + 2 * p.wheel_inertia / (r * r);
  const double A1 = p.chassis_pitch_inertia + Mp * l * l;
  const double expected = (m * K2 - Mp * l * Mp * l) * 4.0 / (m * A1 - Mp * l * Mp * l);
  // Entries ~172 1/s^2: rounding 1e-13; the shift itself is several 1/s^2.
  EXPECT_NEAR(turning.A(kPitchRate, kPitch) - rest.A(kPitchRate, kPitch), expected, 1e-10);
  EXPECT_GT(std::abs(expected), 1.0);
  // Upright, the pitch-rate and v Coriolis derivatives vanish except through the tilt's
  // first-order terms: d heading''/d pitch = -(2 K2 pitch' + M_p l v) w / J = 0 here.
  EXPECT_EQ(turning.A(kHeadingRate, kPitch), 0.0);
}

// ---------------------------------------------------------------------------- plant

TEST(ExactModel, RefusesAnInductanceItWouldIgnore) {
  RobotParams p = paper_robot_params();
  p.motor_inductance = 1e-3;
  expect_input_error([&] { make_plant("exact", p, {}); },
                     {"exact model: motor_inductance: 0.001", "no armature inductance"});
}

TEST(ExactModel, IsAPlantOfTheRegistry) {
  const RobotParams p = paper_robot_params();
  auto plant = make_plant("exact", p), reduced = make_plant("reduced", p);
  EXPECT_EQ(plant->name(), "exact");
  State y0 = State::Zero();
  y0[kPitch] = 1e-3;
  plant->reset(y0);
  reduced->reset(y0);
  plant->advance_to(0.2);  // open loop, unstable at 13.1 1/s: the tilt grows ~7x in 0.2 s
  reduced->advance_to(0.2);
  EXPECT_GT(plant->observe().y[kPitch], 5e-3);
  // Without turning the two models have the same derivative to rounding (above), and the
  // same integrator: the same steps, so the same solution to ~1e-15 of the tilt.
  EXPECT_NEAR(plant->observe().y[kPitch], reduced->observe().y[kPitch], 1e-15);
  ModelOptions bad;
  bad.accuracy = 0.0;
  expect_input_error([&] { make_plant("exact", p, bad); }, {"accuracy", "must be in (0, 1)"});
}

TEST(ExactModel, TheCliLinearizesAndSimulatesIt) {
  using twip::testing::describe;
  using twip::testing::run_cli;
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const auto lin = run_cli({"linearize", "--model", "exact", "--json"}, dir);
  ASSERT_EQ(lin.exit_code, 0) << describe(lin);
  // The unstable pitch entry A[pitch_rate, pitch] = 172.116 (docs/models.md), as printed.
  EXPECT_NE(lin.out.find("172.11"), std::string::npos) << lin.out;
  const std::string csv = (dir / "twip_exact_cli.csv").string();
  const auto sim = run_cli({"simulate", "--model", "exact", "--controller", "lqr", "--x0",
                            "pitch=0.1", "--duration", "1", "-o", csv}, dir);
  EXPECT_EQ(sim.exit_code, 0) << describe(sim);
  EXPECT_NE(sim.err.find("exact / lqr: ok"), std::string::npos) << describe(sim);
  std::filesystem::remove(csv);
}

}  // namespace
}  // namespace twip
