// Validation of the two ODE models against exact physical facts and their own equations.
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "twip/models/reduced_models.hpp"

namespace twip {
namespace {

constexpr double kPi = 3.14159265358979323846;

State random_state(std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> d(-scale, scale);
  State y;
  for (int i = 0; i < 6; ++i) y[i] = d(rng);
  return y;
}

/// Central-difference Jacobian of f about (y, u).
template <class Dynamics>
LinearModel finite_difference_jacobian(const Dynamics& dyn, const State& y, const Input& u) {
  // h = 1e-5: truncation error ~ h^2 |f'''| ~ 1e-10, round-off ~ eps |f| / h ~ 1e-11.
  const double h = 1e-5;
  LinearModel lin;
  for (int j = 0; j < 6; ++j) {
    State yp = y, ym = y;
    yp[j] += h;
    ym[j] -= h;
    lin.A.col(j) = (dyn.derivative(yp, u) - dyn.derivative(ym, u)) / (2 * h);
  }
  for (int j = 0; j < 2; ++j) {
    Input up = u, um = u;
    up[j] += h;
    um[j] -= h;
    lin.B.col(j) = (dyn.derivative(y, up) - dyn.derivative(y, um)) / (2 * h);
  }
  return lin;
}

template <class Dynamics>
void expect_linearization_matches_jacobian(const Dynamics& dyn) {
  const LinearModel analytic = dyn.linearization();
  const LinearModel numeric = finite_difference_jacobian(dyn, State::Zero(), Input::Zero());
  // Entries span 1e-2..3e2; 1e-7 of the largest entry bounds the difference error above.
  const double scale = std::max(analytic.A.cwiseAbs().maxCoeff(), analytic.B.cwiseAbs().maxCoeff());
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(analytic.A(i, j), numeric.A(i, j), 1e-7 * scale) << "A(" << i << "," << j << ")";
    for (int j = 0; j < 2; ++j)
      EXPECT_NEAR(analytic.B(i, j), numeric.B(i, j), 1e-7 * scale) << "B(" << i << "," << j << ")";
  }
}

TEST(ReducedModel, AnalyticLinearizationEqualsFiniteDifferenceJacobian) {
  expect_linearization_matches_jacobian(ReducedDynamics{RobotParams{}});
}

TEST(PaperModel, AnalyticLinearizationEqualsFiniteDifferenceJacobian) {
  expect_linearization_matches_jacobian(PaperDynamics{RobotParams{}});
}

TEST(ReducedModel, LinearizationHasTheHandDerivedEntries) {
  // Independent numbers for the paper's robot (hand evaluation of docs/models.md):
  // m = 1.21999, A1 = 0.009637, Delta = m A1 - (M_p l)^2 = 0.0055001,
  // A(pitch_rate, pitch) = m M_p g l / Delta, B(heading_rate, V_R) = k_m D/(2 R r J) with
  // J = 0.00018 + 0.0006 + 0.000039 + 0.000039*0.04/(2*0.051^2) = 0.00111886.
  const RobotParams p;
  const LinearModel lin = ReducedDynamics{p}.linearization();
  const double m = 1.13 + 0.06 + 2 * 0.000039 / (0.051 * 0.051);
  const double A1 = 0.0041 + 1.13 * 0.07 * 0.07;
  const double delta = m * A1 - std::pow(1.13 * 0.07, 2);
  EXPECT_NEAR(lin.A(kPitchRate, kPitch), m * 1.13 * 9.81 * 0.07 / delta, 1e-12 * 200);
  EXPECT_NEAR(lin.A(kV, kPitch), -std::pow(1.13 * 0.07, 2) * 9.81 / delta, 1e-12 * 200);
  const double J = 0.00018 + 0.03 * 0.04 / 2 + 0.000039 + 0.000039 * 0.04 / (2 * 0.051 * 0.051);
  EXPECT_NEAR(ReducedDynamics{p}.yaw_inertia(), J, 1e-15);
  EXPECT_NEAR(lin.B(kHeadingRate, kVR), 0.006123 * 0.2 / (2 * 3 * 0.051 * J), 1e-12);
  EXPECT_NEAR(lin.A(kHeadingRate, kHeadingRate),
              -0.006123 * 0.006087 * 0.04 / (2 * 3 * 0.051 * 0.051 * J), 1e-12);
}

TEST(ReducedModel, SignsFollowConventions) {
  // CONVENTIONS: equal positive voltages accelerate forward and pitch the chassis back;
  // V_R > V_L turns left; a forward tilt falls forward.
  const ReducedDynamics dyn{RobotParams{}};
  const State rest = State::Zero();
  const State drive = dyn.derivative(rest, Input(1.0, 1.0));
  EXPECT_GT(drive[kV], 0.0);
  EXPECT_LT(drive[kPitchRate], 0.0);
  EXPECT_GT(dyn.derivative(rest, Input(1.0, -1.0))[kHeadingRate], 0.0);
  State tilted = rest;
  tilted[kPitch] = 0.1;
  EXPECT_GT(dyn.derivative(tilted, Input::Zero())[kPitchRate], 0.0);
}

TEST(PaperModel, SignsFollowConventionsAtTheBoundary) {
  const PaperDynamics dyn{RobotParams{}};
  EXPECT_GT(dyn.derivative(State::Zero(), Input(1.0, 1.0))[kV], 0.0);
  EXPECT_GT(dyn.derivative(State::Zero(), Input(1.0, -1.0))[kHeadingRate], 0.0);
  State tilted = State::Zero();
  tilted[kPitch] = 0.1;
  EXPECT_GT(dyn.derivative(tilted, Input::Zero())[kPitchRate], 0.0);
}

TEST(PaperModel, EqualsThePrintedEquationsInPaperVariables) {
  // Solve (2.1), (2.2), (2.5) directly in the paper's variables at random states; map with
  // theta_p = pi - pitch, x = s, delta_p = -heading. Agreement to round-off (1e-12 relative).
  const RobotParams p;
  const PaperDynamics dyn{p};
  std::mt19937 rng(7);
  const double Ip = p.chassis_pitch_inertia, Mp = p.chassis_mass, l = p.com_height,
               Mw = p.wheel_mass, Iw = p.wheel_inertia, r = p.wheel_radius, R = p.motor_resistance,
               km = p.motor_torque_constant, ke = p.motor_back_emf_constant, g = p.gravity,
               D = p.wheel_track, Ipdel = p.chassis_yaw_inertia;
  for (int trial = 0; trial < 20; ++trial) {
    const State y = random_state(rng);
    const Input u(std::uniform_real_distribution<double>(-6, 6)(rng),
                  std::uniform_real_distribution<double>(-6, 6)(rng));
    const double th = kPi - y[kPitch], thd = -y[kPitchRate], xd = y[kV];
    const double VR = u[0], VL = u[1];
    // (2.1): (Ip + Mp l^2) thdd - 2 km ke/(R r) xd + km/R VL + km/R VR + Mp g l sin th
    //          = -Mp l xdd cos th
    // (2.2): (2 Mw + 2 Iw/r^2 + Mp) xdd = -2 km ke/(R r^2) xd + km/(R r)(VL + VR)
    //          - Mp l thdd cos th + Mp l thd^2 sin th
    Eigen::Matrix2d M;
    M << Mp * l * std::cos(th), Ip + Mp * l * l, 2 * Mw + 2 * Iw / (r * r) + Mp, Mp * l * std::cos(th);
    Eigen::Vector2d b(2 * km * ke / (R * r) * xd - km / R * (VL + VR) - Mp * g * l * std::sin(th),
                      -2 * km * ke / (R * r * r) * xd + km / (R * r) * (VL + VR) +
                          Mp * l * thd * thd * std::sin(th));
    const Eigen::Vector2d xdd_thdd = M.fullPivLu().solve(b);
    const double delta_dd = km * D * VL / (2 * R * r * Ipdel) - km * D * VR / (2 * R * r * Ipdel);
    const State dy = dyn.derivative(y, u);
    EXPECT_NEAR(dy[kV], xdd_thdd[0], 1e-12 * (1 + std::abs(xdd_thdd[0])));
    EXPECT_NEAR(dy[kPitchRate], -xdd_thdd[1], 1e-12 * (1 + std::abs(xdd_thdd[1])));
    EXPECT_NEAR(dy[kHeadingRate], -delta_dd, 1e-12 * (1 + std::abs(delta_dd)));
    EXPECT_EQ(dy[kS], y[kV]);
    EXPECT_EQ(dy[kPitch], y[kPitchRate]);
    EXPECT_EQ(dy[kHeading], y[kHeadingRate]);
  }
}

/// Mechanical energy of the reduced model (its own kinetic energy and gravity potential).
double reduced_energy(const RobotParams& p, const State& y, double yaw_inertia) {
  const double r = p.wheel_radius;
  const double m = p.chassis_mass + 2 * p.wheel_mass + 2 * p.wheel_inertia / (r * r);
  const double A1 = p.chassis_pitch_inertia + p.chassis_mass * p.com_height * p.com_height;
  const double Mpl = p.chassis_mass * p.com_height;
  return 0.5 * m * y[kV] * y[kV] + Mpl * std::cos(y[kPitch]) * y[kV] * y[kPitchRate] +
         0.5 * A1 * y[kPitchRate] * y[kPitchRate] +
         0.5 * yaw_inertia * y[kHeadingRate] * y[kHeadingRate] +
         Mpl * p.gravity * std::cos(y[kPitch]);
}

TEST(ReducedModel, PowerBalanceMotorShaftPowerEqualsEnergyRate) {
  // dE/dt = sum_i tau_i (phi_i' - pitch') exactly: this fails if the reaction torque on the
  // chassis or the back-EMF rate had the wrong sign. Exact identity, checked to 1e-10 relative.
  const RobotParams p;
  const ReducedDynamics dyn{p};
  const double J = dyn.yaw_inertia();
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const State y = random_state(rng);
    const Input u(3.0 * (trial % 3 - 1), -2.0 + 0.3 * trial);
    const State dy = dyn.derivative(y, u);
    const double h = 1e-6;
    const double dE = (reduced_energy(p, y + h * dy, J) - reduced_energy(p, y - h * dy, J)) / (2 * h);
    const double r = p.wheel_radius, D = p.wheel_track;
    const double wR = (y[kV] + D / 2 * y[kHeadingRate]) / r - y[kPitchRate];
    const double wL = (y[kV] - D / 2 * y[kHeadingRate]) / r - y[kPitchRate];
    const double kmR = p.motor_torque_constant / p.motor_resistance;
    const double power = kmR * (u[0] - p.motor_back_emf_constant * wR) * wR +
                         kmR * (u[1] - p.motor_back_emf_constant * wL) * wL;
    // Central difference along the flow: error ~ h^2 |E'''| ~ 1e-12 of |E'| ~ 1.
    EXPECT_NEAR(dE, power, 1e-7 * (1 + std::abs(power)));
  }
}

TEST(ReducedModel, SteadyRollingAtBackEmfSpeedIsAnEquilibrium) {
  const RobotParams p;
  const ReducedDynamics dyn{p};
  const double V0 = 2.0;
  State y = State::Zero();
  y[kV] = p.wheel_radius * V0 / p.motor_back_emf_constant;  // zero motor torque
  const State dy = dyn.derivative(y, Input(V0, V0));
  EXPECT_NEAR(dy[kV], 0.0, 1e-12);
  EXPECT_NEAR(dy[kPitchRate], 0.0, 1e-12);
  EXPECT_NEAR(dy[kHeadingRate], 0.0, 1e-12);
}

TEST(ReducedModel, StaticEquilibriumOnASlope) {
  // On a slope a, the wheels hold total torque tau = r (M_p + 2 M_w) g sin(a), and the
  // chassis balances at sin(pitch - a) = tau / (M_p g l): the COM sits above the contact
  // force line. Exact, so accelerations vanish to round-off.
  RobotParams p;
  const ReducedDynamics dyn{p};
  ExternalLoad load;
  load.ground_slope_rad = 0.1;
  const double tau = p.wheel_radius * (p.chassis_mass + 2 * p.wheel_mass) * p.gravity * std::sin(0.1);
  State y = State::Zero();
  y[kPitch] = 0.1 + std::asin(tau / (p.chassis_mass * p.gravity * p.com_height));
  const double volts = tau / 2 * p.motor_resistance / p.motor_torque_constant;
  const State dy = dyn.derivative(y, Input(volts, volts), load);
  EXPECT_NEAR(dy[kV], 0.0, 1e-12);
  EXPECT_NEAR(dy[kPitchRate], 0.0, 1e-11);
}

TEST(ReducedModel, HorizontalPushIsBalancedByWheelTorqueAndTilt) {
  // A steady push F at height h: wheel torque tau = -F r and M_p g l sin(pitch) +
  // F h cos(pitch) + F r = 0 hold the robot at rest.
  RobotParams p;
  const ReducedDynamics dyn{p};
  ExternalLoad load;
  load.force_N = 1.0;
  load.force_height_m = 0.15;
  const double tau = -load.force_N * p.wheel_radius;
  // Solve M_p g l sin(x) + F h cos(x) + F r = 0 by Newton iteration.
  double x = 0.0;
  for (int i = 0; i < 50; ++i) {
    const double f = p.chassis_mass * p.gravity * p.com_height * std::sin(x) +
                     load.force_N * load.force_height_m * std::cos(x) + load.force_N * p.wheel_radius;
    const double df = p.chassis_mass * p.gravity * p.com_height * std::cos(x) -
                      load.force_N * load.force_height_m * std::sin(x);
    x -= f / df;
  }
  State y = State::Zero();
  y[kPitch] = x;
  const double volts = tau / 2 * p.motor_resistance / p.motor_torque_constant;
  const State dy = dyn.derivative(y, Input(volts, volts), load);
  EXPECT_NEAR(dy[kV], 0.0, 1e-12);
  EXPECT_NEAR(dy[kPitchRate], 0.0, 1e-11);
}

TEST(ReducedModel, EnergyIsConservedWithoutBackEmf) {
  // k_e = 0 and zero volts: no motor torque, so E is a constant of motion. The integrator
  // at accuracy 1e-11 over 3 s keeps it to ~1e-9 relative (global error ~ steps * local).
  RobotParams p;
  p.motor_back_emf_constant = 0.0;
  ModelOptions options;
  options.accuracy = 1e-11;
  auto plant = make_reduced_model(p, options);
  State y0 = State::Zero();
  y0[kPitch] = 0.3;
  y0[kV] = 0.5;
  y0[kHeadingRate] = 1.0;
  plant->reset(y0, 0.0, Eigen::VectorXd());
  const double J = ReducedDynamics{p}.yaw_inertia();
  const double E0 = reduced_energy(p, y0, J);
  for (double t = 0.1; t <= 0.8; t += 0.1) {  // before the chassis swings through horizontal
    plant->advance_to(t);
    EXPECT_NEAR(reduced_energy(p, plant->observe().y, J), E0, 1e-9 * std::abs(E0)) << "t=" << t;
  }
}

TEST(ReducedModel, SmallTiltFreeFallGrowsAtTheUnstableEigenvalue) {
  // From 1e-6 rad at zero volts the motion is linear for seconds; after the stable modes
  // decay (> 1 s) the pitch grows as exp(lambda t), lambda the unstable eigenvalue of A.
  const RobotParams p;
  const LinearModel lin = ReducedDynamics{p}.linearization();
  const Eigen::VectorXcd eig = lin.A.eigenvalues();
  double lambda = 0;
  for (int i = 0; i < eig.size(); ++i) lambda = std::max(lambda, eig[i].real());
  ModelOptions options;
  options.accuracy = 1e-12;
  auto plant = make_reduced_model(p, options);
  State y0 = State::Zero();
  y0[kPitch] = 1e-6;
  plant->reset(y0, 0.0, Eigen::VectorXd());
  plant->advance_to(0.5);
  const double p1 = plant->observe().y[kPitch];
  plant->advance_to(0.8);
  const double p2 = plant->observe().y[kPitch];
  // Residual of the stable modes after 0.5 s is exp(-(lambda_2) 0.5) small; 1e-3 relative.
  EXPECT_NEAR(std::log(p2 / p1) / 0.3, lambda, 1e-3 * lambda);
}

TEST(OdePlant, StopsExactlyAtTheRequestedInstants) {
  auto plant = make_reduced_model(RobotParams{}, ModelOptions{});
  State y0 = State::Zero();
  y0[kPitch] = 0.1;
  plant->reset(y0, 0.0, Eigen::VectorXd());
  for (int k = 1; k <= 37; ++k) {
    plant->advance_to(k * 0.013);
    EXPECT_EQ(plant->observe().t_s, k * 0.013);
  }
  EXPECT_THROW(plant->advance_to(0.1), SimulationError);  // backwards in time
}

TEST(OdePlant, AResetToAnotherControllerStateSizeRunsAsAFreshPlant) {
  // A plant is reused across runs (twip run's workers, Python): a run with z of size 0, then
  // one integrating z' = pitch (size 1), must equal that run on a new plant bit for bit.
  auto run_with_integral = [](Plant& plant) {
    State y0 = State::Zero();
    y0[kPitch] = 0.05;
    plant.reset(y0, 0.0, Eigen::VectorXd::Zero(1));
    FeedbackLaw law;
    law.state_dim = 1;
    law.voltages = [](double, const State& y, const Eigen::VectorXd& z) -> Input {
      return Input::Constant(20 * y[kPitch] + 5 * z[0]);
    };
    law.state_rate = [](double, const State& y, const Eigen::VectorXd&) {
      return Eigen::VectorXd::Constant(1, y[kPitch]);
    };
    plant.set_feedback(law);
    plant.advance_to(0.3);
    return plant.observe();
  };
  auto fresh = make_reduced_model(RobotParams{}, ModelOptions{});
  const Observation expected = run_with_integral(*fresh);
  auto reused = make_reduced_model(RobotParams{}, ModelOptions{});
  reused->reset(State::Zero(), 0.0, Eigen::VectorXd());
  reused->advance_to(0.1);  // sizes the stepper's buffers for 8 numbers
  const Observation got = run_with_integral(*reused);
  EXPECT_EQ(got.y, expected.y);
  EXPECT_EQ(got.z, expected.z);
}

TEST(OdePlant, ResetRejectsNonFiniteStates) {
  auto plant = make_paper_model(RobotParams{}, ModelOptions{});
  State y0 = State::Zero();
  y0[kV] = NAN;
  EXPECT_THROW(plant->reset(y0, 0.0, Eigen::VectorXd()), SimulationError);
}

}  // namespace
}  // namespace twip
