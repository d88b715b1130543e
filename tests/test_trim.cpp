// Trim against the closed forms of docs/models.md ("Trim") and the analytic linearization
// about any point against central differences.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "twip/design/trim.hpp"
#include "twip/models/models.hpp"
#include "twip/models/reduced_models.hpp"

namespace twip {
namespace {

using testing::expect_input_error;

// Newton stops at residual <= 1e-12; the trim then sits within residual / stiffness of the
// exact root (stiffness ~ 1..1e3 per unit), so 1e-10 bounds its error in rad and volts.
constexpr double kTrimTolerance = 1e-10;

/// The trim of the paper robot on `model`, its supply `supply_V` (robot key
/// motor_supply_voltage; 0 = unlimited).
Trim trim_of(const std::string& model, OperatingPoint point, double supply_V = 0.0) {
  TrimRequest request;
  request.point = point;
  RobotParams robot;
  robot.motor_supply_voltage = supply_V;
  return find_trim(*make_plant(model, robot, ModelOptions{}), request);
}

OperatingPoint slope(double alpha) {
  OperatingPoint p;
  p.slope_rad = alpha;
  return p;
}

OperatingPoint motion(double v, double w) {
  OperatingPoint p;
  p.v_mps = v;
  p.heading_rate_radps = w;
  return p;
}

/// The closed form on a slope: M_p g l sin(pitch - alpha) = (M_p + 2 M_w) g r sin(alpha)
/// (pitch from the ground normal) and V = (M_p + 2 M_w) g r sin(alpha) / (2 k_m / R).
struct SlopeClosedForm {
  double pitch, volts;
  SlopeClosedForm(const RobotParams& p, double alpha, double reaction_sign) {
    const double total = p.chassis_mass + 2 * p.wheel_mass;
    pitch = alpha + reaction_sign * std::asin(total * p.wheel_radius * std::sin(alpha) /
                                              (p.chassis_mass * p.com_height));
    volts = total * p.gravity * p.wheel_radius * std::sin(alpha) /
            (2 * p.motor_torque_constant / p.motor_resistance);
  }
};

TEST(Trim, ReducedOnASlopeLeansUphillByTheClosedForm) {
  const RobotParams p;
  for (double alpha : {0.035, 0.0523599, -0.2}) {
    const Trim t = trim_of("reduced", slope(alpha));
    const SlopeClosedForm expected(p, alpha, +1.0);
    EXPECT_NEAR(t.y[kPitch], expected.pitch, kTrimTolerance) << alpha;
    EXPECT_NEAR(t.u[kVR], expected.volts, kTrimTolerance) << alpha;
    EXPECT_NEAR(t.u[kVL], expected.volts, kTrimTolerance) << alpha;
    EXPECT_LE(t.residual, 1e-12);
  }
}

TEST(Trim, PaperOnASlopeLeansByTheClosedFormWithItsFlippedMotorReaction) {
  // The paper's (2.1) applies the motor torque to the chassis with the wheel's sign, so its
  // chassis must lean the other way from alpha to hold the same wheel torque.
  const RobotParams p;
  const Trim t = trim_of("paper", slope(0.0523599));
  const SlopeClosedForm expected(p, 0.0523599, -1.0);
  EXPECT_NEAR(t.y[kPitch], expected.pitch, kTrimTolerance);
  EXPECT_NEAR(t.u[kVR], expected.volts, kTrimTolerance);
  EXPECT_LE(t.residual, 1e-12);
}

TEST(Trim, StraightDrivingNeedsTheBackEmfVoltageOnEveryModel) {
  const RobotParams p;
  const double v = 0.5, volts = p.motor_back_emf_constant * v / p.wheel_radius;
  for (const std::string model : {"paper", "reduced", "full"}) {
    const Trim t = trim_of(model, motion(v, 0.0));
    // full: its derivative_at solves the constrained accelerations to ~1e-13, so its root
    // is as good as the ODE models'.
    EXPECT_NEAR(t.y[kPitch], 0.0, kTrimTolerance) << model;
    EXPECT_NEAR(t.u[kVR], volts, kTrimTolerance) << model;
    EXPECT_NEAR(t.u[kVL], volts, kTrimTolerance) << model;
    EXPECT_EQ(t.y[kV], v);
    EXPECT_LE(t.residual, 1e-12) << model;
  }
}

TEST(Trim, ReducedSteadyTurnBalancesTheYawBackEmfOfEachWheel) {
  // heading'' = 0 needs tau_R = tau_L: V_i = k_e (v +- D w / 2) / r, upright.
  const RobotParams p;
  const double v = 0.5, w = 2.0, D = p.wheel_track, r = p.wheel_radius;
  const Trim t = trim_of("reduced", motion(v, w));
  EXPECT_NEAR(t.y[kPitch], 0.0, kTrimTolerance);
  EXPECT_NEAR(t.u[kVR], p.motor_back_emf_constant * (v + D * w / 2) / r, kTrimTolerance);
  EXPECT_NEAR(t.u[kVL], p.motor_back_emf_constant * (v - D * w / 2) / r, kTrimTolerance);
  EXPECT_EQ(t.y[kHeadingRate], w);
  EXPECT_LE(t.residual, 1e-12);
}

TEST(Trim, FullModelHoldsSlopeAndTurnToTheResidual) {
  const RobotParams p;
  const Trim on_slope = trim_of("full", slope(0.0523599));
  EXPECT_LE(on_slope.residual, 1e-12);
  // Full is the same rigid-body physics as reduced in the plane: the slope trim is the closed
  // form (its wheels' extra inertia matters only under acceleration).
  const SlopeClosedForm expected(p, 0.0523599, +1.0);
  EXPECT_NEAR(on_slope.y[kPitch], expected.pitch, 1e-8);
  EXPECT_NEAR(on_slope.u[kVR], expected.volts, 1e-8);
  const Trim turning = trim_of("full", motion(0.5, 2.0));
  EXPECT_LE(turning.residual, 1e-12);
  // Upright by symmetry: every pitch-yaw term of the turn is proportional to sin(pitch).
  EXPECT_NEAR(turning.y[kPitch], 0.0, 1e-9);
}

TEST(LinearizationAbout, FullModelTurnGainsThePitchYawTermsOfDocsModels) {
  // docs/models.md, Trim: about a steady turn (v, w) the generalized forces gain
  // dF_s/dpitch = M_p l w^2, dF_pitch/dpitch = (M_p l^2 + I_roll - I_yaw) w^2 and
  // J dheading''/dpitch = -M_p l v w; through the planar mass matrix [[m, M_p l], [M_p l, A1]].
  const RobotParams p;
  const double v = 0.5, w = 2.0, Mpl = p.chassis_mass * p.com_height;
  auto full = make_plant("full", p, ModelOptions{});
  TrimRequest request;
  request.point = motion(v, w);
  const Trim turn = find_trim(*full, request);
  const LinearModel at_turn = linearize_at_trim(*full, turn);
  const LinearModel at_rest = full->linearize();
  const double r = p.wheel_radius;
  const double m = p.chassis_mass + 2 * p.wheel_mass + 2 * p.wheel_inertia / (r * r);
  const double A1 = p.chassis_pitch_inertia + Mpl * p.com_height;
  const double det = m * A1 - Mpl * Mpl;
  const double dF_s = Mpl * w * w;
  const double dF_pitch =
      (Mpl * p.com_height + p.chassis_roll_inertia - p.chassis_yaw_inertia) * w * w;
  const double J = ReducedDynamics{p}.yaw_inertia();
  // Central differences of full: ~1e-9 relative of the largest entry (172 1/s^2), so 1e-6.
  EXPECT_NEAR(at_turn.A(kPitchRate, kPitch) - at_rest.A(kPitchRate, kPitch),
              (m * dF_pitch - Mpl * dF_s) / det, 1e-6);
  EXPECT_NEAR(at_turn.A(kV, kPitch) - at_rest.A(kV, kPitch), (A1 * dF_s - Mpl * dF_pitch) / det, 1e-6);
  EXPECT_NEAR(at_turn.A(kHeadingRate, kPitch), -Mpl * v * w / J, 1e-6);
  // No coupling to v or w themselves: those derivatives carry sin(pitch) = 0.
  EXPECT_NEAR(at_turn.A(kHeadingRate, kV), at_rest.A(kHeadingRate, kV), 1e-6);
  EXPECT_NEAR(at_turn.A(kPitchRate, kHeadingRate), 0.0, 1e-6);
}

TEST(Trim, RefusesWhatHasNoEquilibrium) {
  expect_input_error([] { trim_of("reduced", slope(0.0523599), 0.5); },
                     {"trim: operating point: v=0,heading_rate=0,slope=0.0523599",
                      "no equilibrium of the reduced model", "beyond the supply of 0.5 V"});
  OperatingPoint turn_on_slope = slope(0.1);
  turn_on_slope.heading_rate_radps = 1.0;
  expect_input_error([&] { trim_of("reduced", turn_on_slope); }, {"turn on a slope"});
  // A pitch torque beyond M_p g l = 0.776 N m tips the chassis whatever the lean.
  OperatingPoint pushed;
  pushed.load.pitch_torque_Nm = 1.0;
  expect_input_error([&] { trim_of("reduced", pushed); }, {"no equilibrium of the reduced model"});
}

/// A plant with no derivative_at (the default throws), like a soft-contact model.
class NoDerivativePlant : public Plant {
 public:
  std::string name() const override { return "soft"; }
  const RobotParams& params() const override { return params_; }
  void reset(const State&, double, const Eigen::VectorXd&) override {}
  void set_voltages(const Input&) override {}
  void set_feedback(FeedbackLaw) override {}
  void set_external_load(const ExternalLoad&) override {}
  void advance_to(double) override {}
  Observation observe() const override { return {}; }
  LinearModel linearize() const override { return {}; }
  IntegratorStats stats() const override { return {}; }

 private:
  RobotParams params_;
};

TEST(Trim, RefusesAPlantWithoutAStateDerivativeNamingIt) {
  expect_input_error([] { find_trim(NoDerivativePlant{}, TrimRequest{}); },
                     {"no equilibrium of the soft model", "state derivative is not available"});
}

template <class Dynamics>
void expect_analytic_matches_differences(const Dynamics& dynamics) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    State y;
    for (int i = 0; i < 6; ++i) y[i] = d(rng);
    const Input u(5 * d(rng), 5 * d(rng));
    ExternalLoad load{d(rng), 0.1 * d(rng), 0.1 * d(rng), 0.3 * d(rng)};
    const LinearModel analytic = dynamics.linearization_about(y, u, load);
    const LinearModel numeric = central_difference_linearization(
        [&](const State& x, const Input& v) { return dynamics.derivative(x, v, load); }, y, u);
    // Central differences are good to ~1e-9 relative of the largest entry (plant.hpp).
    const double scale = std::max(analytic.A.cwiseAbs().maxCoeff(), analytic.B.cwiseAbs().maxCoeff());
    EXPECT_LE((analytic.A - numeric.A).cwiseAbs().maxCoeff(), 1e-7 * scale) << trial;
    EXPECT_LE((analytic.B - numeric.B).cwiseAbs().maxCoeff(), 1e-7 * scale) << trial;
  }
  // At upright rest it is the upright linearization.
  const LinearModel rest = dynamics.linearization_about(State::Zero(), Input::Zero());
  EXPECT_LE((rest.A - dynamics.linearization().A).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((rest.B - dynamics.linearization().B).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(LinearizationAbout, ReducedAnalyticEqualsCentralDifferencesAnywhere) {
  expect_analytic_matches_differences(ReducedDynamics{RobotParams{}});
}

TEST(LinearizationAbout, PaperAnalyticEqualsCentralDifferencesAnywhere) {
  expect_analytic_matches_differences(PaperDynamics{RobotParams{}});
}

}  // namespace
}  // namespace twip
