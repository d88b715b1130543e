// Scheduled disturbances and the ground slope in the simulation loop (Scenario::disturbances,
// Scenario::ground_slope_rad), and their experiment-file keys. Each test checks exact physics.
#include <stdlib.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/models/models.hpp"
#include "twip/models/reduced_models.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

namespace fs = std::filesystem;
using testing::expect_input_error;
using testing::source_file;

GainMatrix lqr_gain(const LinearModel& lin) { return testing::default_lqr_gain(lin); }

/// The reduced model at integrator accuracy 1e-12 with the default LQR designed on it.
struct TightLqrLoop {
  explicit TightLqrLoop(const RobotParams& p)
      : plant(make_plant("reduced", p, tight_options())),
        lin(plant->linearize()),
        K(lqr_gain(lin)) {}
  static ModelOptions tight_options() {
    ModelOptions options;
    options.accuracy = 1e-12;
    return options;
  }
  std::unique_ptr<Plant> plant;
  LinearModel lin;
  GainMatrix K;
};

/// Planar mass matrix about upright, rows/columns (s, pitch) (docs/models.md).
Eigen::Matrix2d upright_mass(const RobotParams& p) {
  const double m = p.chassis_mass + 2 * p.wheel_mass + 2 * p.wheel_inertia / (p.wheel_radius * p.wheel_radius);
  const double coupling = p.chassis_mass * p.com_height;
  const double A1 = p.chassis_pitch_inertia + p.chassis_mass * p.com_height * p.com_height;
  Eigen::Matrix2d M;
  M << m, coupling, coupling, A1;
  return M;
}

Disturbance impulse(double t, double P, double h, double width) {
  Disturbance d;
  d.kind = Disturbance::Kind::impulse;
  d.t_s = t;
  d.impulse_Ns = P;
  d.height_m = h;
  d.duration_s = width;
  return d;
}

TEST(DisturbanceImpulse, VelocitiesJumpByTheInverseMassMatrixTimesTheImpulse) {
  // At rest, zero volts and k_e = 0 no motor torque acts; during the pulse the only other
  // generalized forces are gravity (M_p g l sin(pitch), with pitch = O(w)) and the velocity-
  // quadratic terms, so the velocity error after the pulse is O(w) at worst (measured O(w^2):
  // the disturbing terms grow from zero during the pulse). The positions move by the mean
  // velocity times w: pitch(w) = pitch_rate/2 w + O(w^2), the offset from an ideal impulse.
  RobotParams p;
  p.motor_back_emf_constant = 0.0;
  ModelOptions options;
  options.accuracy = 1e-13;
  const double P = 0.05, h = 0.1;
  const Eigen::Vector2d ideal = upright_mass(p).inverse() * Eigen::Vector2d(P, P * h);
  std::printf("[ figures  ] ideal jump: v = %.9g m/s, pitch_rate = %.9g rad/s\n", ideal[0], ideal[1]);
  std::printf("[ figures  ]   width w   |dq - M^-1 [P, P h]| / |.|   pitch(w) / (pitch_rate w / 2) - 1\n");
  std::vector<double> errors;
  for (const double w : {1e-3, 1e-4, 1e-5}) {
    auto plant = make_plant("reduced", p, options);
    Scenario scenario;
    scenario.duration_s = w;
    scenario.output_period_s = w;
    scenario.disturbances = {impulse(0.0, P, h, w)};
    const Trajectory traj = simulate(*plant, ZeroVoltage(), scenario);
    ASSERT_EQ(traj.status, RunStatus::ok) << traj.reason;
    const State& y = traj.samples.back().y;
    ASSERT_EQ(traj.samples.back().t_s, w);
    const Eigen::Vector2d jump(y[kV], y[kPitchRate]);
    const double error = (jump - ideal).norm() / ideal.norm();
    const double pitch_offset = y[kPitch] / (y[kPitchRate] * w / 2) - 1;
    std::printf("[ figures  ]   %8.0e   %.3e                   %.3e\n", w, error, pitch_offset);
    errors.push_back(error);
    // O(w) bound; measured 28.7 w^2 (2.9e-5, 2.9e-7, 2.9e-9), i.e. second order.
    EXPECT_LT(error, 20 * w) << w;
    EXPECT_NEAR(pitch_offset, 0.0, 50 * w) << w;
  }
  // Shrinking w by 10 shrinks the error at least ~linearly (factor >= 8), down to round-off.
  for (size_t i = 1; i < errors.size(); ++i)
    if (errors[i - 1] > 1e-11) EXPECT_LT(errors[i], errors[i - 1] / 8) << i;
}

TEST(DisturbanceImpulse, ReducedAndFullFollowTheSamePushUnderLqr) {
  // A planar push (no turning): the full multibody model and the reduced ODE are the same
  // physics, so the runs differ only by the integrators' errors (accuracy 1e-8 each).
  RobotParams p;
  auto reduced = make_plant("reduced", p);
  auto full = make_plant("full", p);
  const StateFeedback controller("lqr", lqr_gain(reduced->linearize()));
  Scenario scenario;
  scenario.duration_s = 2.0;
  scenario.output_period_s = 0.01;
  scenario.disturbances = {impulse(0.2, 0.05, 0.1, 1e-3)};
  const Trajectory a = simulate(*reduced, controller, scenario);
  const Trajectory b = simulate(*full, controller, scenario);
  ASSERT_EQ(a.status, RunStatus::ok) << a.reason;
  ASSERT_EQ(b.status, RunStatus::ok) << b.reason;
  ASSERT_EQ(a.samples.size(), b.samples.size());
  double peak = 0.0, worst = 0.0;
  for (size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_EQ(a.samples[k].t_s, b.samples[k].t_s);
    peak = std::max(peak, a.samples[k].y.cwiseAbs().maxCoeff());
    worst = std::max(worst, (a.samples[k].y - b.samples[k].y).cwiseAbs().maxCoeff());
    EXPECT_NEAR(b.samples[k].y[kHeading], 0.0, 1e-12);  // no turning
  }
  std::printf("[ figures  ] reduced vs full after a push: max |dy| = %.3g (peak |y| = %.3g)\n",
              worst, peak);
  RecordProperty("reduced_vs_full_max_abs", std::to_string(worst));
  EXPECT_GT(peak, 0.1);  // the push is felt
  // Measured 3.6e-8 = 1.2e-7 of the peak: the accumulated error of two adaptive integrators at
  // 1e-8 local tolerance over ~2 s of a closed loop with fast poles. 1e-6 of the peak keeps a
  // margin of ~8 while a physics difference (a 1e-4 relative parameter error) exceeds it.
  EXPECT_LT(worst, 1e-6 * peak);
}

TEST(DisturbanceTorque, StepSettlesAtTheLinearClosedLoopEquilibrium) {
  // A torque tau on the chassis enters the generalized forces as [0, tau] in (s, pitch), so
  // its column in the canonical rates is b_tau = M^-1 [0, 1] in the (v', pitch'') rows. The
  // steady state solves (A - B K) y + b_tau tau = 0; the nonlinear one differs by O(pitch^2)
  // relative (sin vs pitch): pitch^2 / 6 = 2.8e-7 for tau = 1 mN m, which is what is measured.
  const RobotParams p;
  TightLqrLoop loop(p);
  Plant& plant = *loop.plant;
  const LinearModel& lin = loop.lin;
  const GainMatrix& K = loop.K;
  const double tau = 1e-3;
  const Eigen::Vector2d column = upright_mass(p).inverse() * Eigen::Vector2d(0, 1);
  State b_tau = State::Zero();
  b_tau[kV] = column[0];
  b_tau[kPitchRate] = column[1];
  // The derivation against the model: the torque's effect on the rates at rest.
  ExternalLoad unit;
  unit.pitch_torque_Nm = 1.0;
  const ReducedDynamics dyn{p};
  const State effect = dyn.derivative(State::Zero(), Input::Zero(), unit) -
                       dyn.derivative(State::Zero(), Input::Zero());
  EXPECT_LT((effect - b_tau).norm(), 1e-12 * b_tau.norm());

  const StateMatrix closed = lin.A - lin.B * K;
  const double slowest = closed.eigenvalues().real().cwiseAbs().minCoeff();
  const State expected = closed.fullPivLu().solve(-b_tau * tau);
  Disturbance step;
  step.kind = Disturbance::Kind::torque_step;
  step.t_s = 0.1;
  step.torque_Nm = tau;
  Scenario scenario;
  scenario.duration_s = 0.1 + 25.0 / slowest;  // transient e^-25 ~ 1e-11
  scenario.output_period_s = 0.1;
  scenario.disturbances = {step};
  const Trajectory traj = simulate(plant, StateFeedback("lqr", K), scenario);
  ASSERT_EQ(traj.status, RunStatus::ok) << traj.reason;
  const State& y = traj.samples.back().y;
  const double error = (y - expected).norm() / expected.norm();
  std::printf("[ figures  ] torque step: s = %.6g m, pitch = %.6g rad; |y - y_lin| / |y_lin| = %.3g\n",
              y[kS], y[kPitch], error);
  EXPECT_LT(error, 1e-6);
}

TEST(DisturbanceSlope, SettlesAtTheExactStaticBalanceOnTheSlope) {
  // Whatever the controller, a rest state on slope a needs the wheels' total torque
  // r (M_p + 2 M_w) g sin(a) and the chassis at sin(pitch - a) = r (M_p + 2 M_w) sin(a) /
  // (M_p l) (ReducedModel.StaticEquilibriumOnASlope): exact nonlinear statics, so the final
  // state meets it up to the decayed transient and the integrator (accuracy 1e-12).
  const RobotParams p;
  TightLqrLoop loop(p);
  Plant& plant = *loop.plant;
  const LinearModel& lin = loop.lin;
  const GainMatrix& K = loop.K;
  const double slowest = (lin.A - lin.B * K).eigenvalues().real().cwiseAbs().minCoeff();
  const double a = 0.05;
  Scenario scenario;
  scenario.ground_slope_rad = a;
  scenario.duration_s = 25.0 / slowest;
  scenario.output_period_s = 0.1;
  const Trajectory traj = simulate(plant, StateFeedback("lqr", K), scenario);
  ASSERT_EQ(traj.status, RunStatus::ok) << traj.reason;
  const Observation& end = traj.samples.back();
  const double wheels = p.wheel_radius * (p.chassis_mass + 2 * p.wheel_mass) * p.gravity * std::sin(a);
  const double pitch = a + std::asin(wheels / (p.chassis_mass * p.gravity * p.com_height));
  const double volts = wheels / 2 * p.motor_resistance / p.motor_torque_constant;
  std::printf("[ figures  ] slope %.3g rad: pitch = %.12g rad (static %.12g), V = %.9g V (static %.9g)\n",
              a, end.y[kPitch], pitch, end.voltages[0], volts);
  EXPECT_NEAR(end.y[kPitch], pitch, 1e-9);
  EXPECT_NEAR(end.y[kV], 0.0, 1e-9);
  EXPECT_NEAR(end.y[kPitchRate], 0.0, 1e-9);
  EXPECT_NEAR(end.voltages[0], volts, 1e-7);
  EXPECT_NEAR(end.voltages[1], volts, 1e-7);
  EXPECT_GT(end.y[kPitch], a);  // leans into the slope, beyond it
}

/// Forwards to a real plant and logs the loop's calls.
class RecordingPlant final : public Plant {
 public:
  explicit RecordingPlant(std::unique_ptr<Plant> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  const RobotParams& params() const override { return inner_->params(); }
  void reset(const State& y0, double t0, const Eigen::VectorXd& z0) override { inner_->reset(y0, t0, z0); }
  void set_voltages(const Input& u) override { inner_->set_voltages(u); }
  void set_feedback(FeedbackLaw law) override { inner_->set_feedback(std::move(law)); }
  void set_external_load(const ExternalLoad& load) override {
    loads.push_back({inner_->observe().t_s, load});
    inner_->set_external_load(load);
  }
  void advance_to(double t) override {
    targets.push_back(t);
    inner_->advance_to(t);
  }
  Observation observe() const override { return inner_->observe(); }
  LinearModel linearize() const override { return inner_->linearize(); }
  IntegratorStats stats() const override { return inner_->stats(); }

  std::vector<double> targets;
  std::vector<std::pair<double, ExternalLoad>> loads;

 private:
  std::unique_ptr<Plant> inner_;
};

TEST(DisturbanceBreakpoints, TheLoopStopsExactlyAtEveryStartAndEnd) {
  // A pulse inside one output period: the loop must stop at 0.0377 and 0.0377 + 0.0123 and
  // switch the load there, so a coarse-output run equals a fine-output run up to the
  // integrator (accuracy 1e-13: both stop at the same discontinuities, ~1e-12 apart).
  RobotParams p;
  ModelOptions options;
  options.accuracy = 1e-13;
  const GainMatrix K = lqr_gain(make_plant("reduced", p)->linearize());
  Disturbance pulse;
  pulse.kind = Disturbance::Kind::force_pulse;
  pulse.t_s = 0.0377;
  pulse.duration_s = 0.0123;
  pulse.force_N = 2.0;
  pulse.height_m = 0.1;
  Scenario scenario;
  scenario.duration_s = 0.2;
  scenario.output_period_s = 0.1;
  scenario.disturbances = {pulse};
  RecordingPlant coarse(make_plant("reduced", p, options));
  const Trajectory a = simulate(coarse, StateFeedback("lqr", K), scenario);
  ASSERT_EQ(a.status, RunStatus::ok) << a.reason;
  EXPECT_EQ(coarse.targets, (std::vector<double>{0.0377, 0.0377 + 0.0123, 0.1, 0.2}));
  ASSERT_EQ(coarse.loads.size(), 3u);
  EXPECT_EQ(coarse.loads[0].first, 0.0);
  EXPECT_EQ(coarse.loads[0].second.force_N, 0.0);
  EXPECT_EQ(coarse.loads[1].first, 0.0377);
  EXPECT_EQ(coarse.loads[1].second.force_N, 2.0);
  EXPECT_EQ(coarse.loads[1].second.force_height_m, 0.1);
  EXPECT_EQ(coarse.loads[2].first, 0.0377 + 0.0123);
  EXPECT_EQ(coarse.loads[2].second.force_N, 0.0);

  scenario.output_period_s = 1e-4;
  auto fine_plant = make_plant("reduced", p, options);
  const Trajectory b = simulate(*fine_plant, StateFeedback("lqr", K), scenario);
  scenario.disturbances.clear();
  auto quiet_plant = make_plant("reduced", p, options);
  const Trajectory quiet = simulate(*quiet_plant, StateFeedback("lqr", K), scenario);
  ASSERT_EQ(b.status, RunStatus::ok);
  ASSERT_EQ(a.samples.size(), 3u);
  double worst = 0.0;
  for (const Observation& o : a.samples) {
    const size_t k = static_cast<size_t>(std::lround(o.t_s / 1e-4));
    ASSERT_NEAR(b.samples[k].t_s, o.t_s, 1e-15);
    worst = std::max(worst, (o.y - b.samples[k].y).cwiseAbs().maxCoeff());
  }
  const double effect = (a.samples[1].y - quiet.samples[1000].y).cwiseAbs().maxCoeff();
  std::printf("[ figures  ] coarse vs fine output: max |dy| = %.3g; effect of the pulse %.3g\n",
              worst, effect);
  EXPECT_GT(effect, 1e-3);
  EXPECT_LT(worst, 1e-10);
  // In the fine run the pulse acts on exactly the samples in [0.0377, 0.05): their voltage
  // responds to it only through the state, so check the state left rest only after 0.0377.
  for (const Observation& o : b.samples)
    if (o.t_s <= 0.0377) EXPECT_EQ(o.y.norm(), 0.0) << o.t_s;
}

TEST(DisturbanceValidation, BadDisturbancesNameTheFieldAndTheValue) {
  auto plant = make_plant("reduced", RobotParams{});
  auto refused = [&](const std::vector<Disturbance>& list, double slope,
                     const std::vector<std::string>& fragments) {
    Scenario s;
    s.duration_s = 0.1;
    s.ground_slope_rad = slope;
    s.disturbances = list;
    expect_input_error([&] { simulate(*plant, ZeroVoltage(), s, "test"); }, fragments);
  };
  const Disturbance ok = impulse(0.01, 0.1, 0.1, 1e-3);
  Disturbance d = ok;
  d.t_s = -1;
  refused({ok, d}, 0, {"test", "disturbances[1].t", "-1", ">= 0"});
  d = ok;
  d.duration_s = 0;
  refused({ok, d}, 0, {"disturbances[1].width", "0", "> 0"});
  d = ok;
  d.kind = Disturbance::Kind::torque_pulse;
  d.duration_s = -0.5;
  refused({d}, 0, {"disturbances[0].duration", "-0.5"});
  d = ok;
  d.impulse_Ns = NAN;
  refused({d}, 0, {"disturbances[0].impulse", "nan", "finite"});
  d = ok;
  d.kind = Disturbance::Kind::force_pulse;
  d.force_N = INFINITY;
  refused({d}, 0, {"disturbances[0].force", "inf"});
  d = ok;
  d.kind = Disturbance::Kind::torque_step;
  d.torque_Nm = NAN;
  refused({d}, 0, {"disturbances[0].torque", "nan"});
  d = ok;
  d.height_m = 0.2;  // same time, another height
  refused({ok, d}, 0, {"disturbances[1].height", "0.2", "disturbances[0]", "share one height"});
  refused({}, 1.6, {"slope", "1.6", "pi/2"});
  refused({}, NAN, {"slope", "nan"});

  // Allowed: forces at one height overlap and add; torques add to any force.
  Scenario s;
  s.duration_s = 0.1;
  d = ok;
  Disturbance torque;
  torque.kind = Disturbance::Kind::torque_step;
  torque.t_s = 0.0;
  torque.torque_Nm = 0.01;
  s.disturbances = {ok, d, torque};
  EXPECT_NO_THROW(validate_scenario(s, "test"));
  const ExternalLoad load = load_at(s.disturbances, 0.0105, 0.02);
  EXPECT_EQ(load.force_N, 2 * 0.1 / 1e-3);
  EXPECT_EQ(load.force_height_m, 0.1);
  EXPECT_EQ(load.pitch_torque_Nm, 0.01);
  EXPECT_EQ(load.ground_slope_rad, 0.02);
  EXPECT_EQ(load_at(s.disturbances, 0.01 + 1e-3, 0).force_N, 0.0);  // end is exclusive
  // Forces at different heights that do not overlap are fine.
  d.t_s = 0.05;
  d.height_m = 0.3;
  s.disturbances = {ok, d};
  EXPECT_NO_THROW(validate_scenario(s, "test"));
}

class DisturbanceFile : public twip::testing::ScratchDirTest {
 protected:
  /// An experiment whose scenario is `scenario_lines` (indented under `scenario:`).
  std::string write(const std::string& scenario_lines) const {
    const fs::path path = dir_ / "exp.yaml";
    std::ofstream(path) << "name: d\nrobot: " << source_file("models/paper.yaml")
                        << "\nmodels: [reduced]\nscenario:\n  duration: 5\n"
                        << scenario_lines << "controllers:\n  - {name: pp, type: pp}\n";
    return path.string();
  }
};

TEST_F(DisturbanceFile, ReadsTheSlopeAndEveryKind) {
  const Experiment e = load_experiment(write(
      "  slope: 0.03\n"
      "  disturbances:\n"
      "    - {type: impulse, t: 1.0, impulse: 0.5, height: 0.1, width: 0.002}\n"
      "    - {type: force_pulse, t: 2, duration: 0.1, force: 3, height: 0.2}\n"
      "    - {type: torque_step, t: 3, torque: 0.05}\n"
      "    - {type: torque_pulse, t: 4, duration: 0.25, torque: -0.2}\n"
      "    - {type: impulse, t: 4.5, impulse: 0.1}\n"));
  EXPECT_EQ(e.scenarios.front().scenario.ground_slope_rad, 0.03);
  const std::vector<Disturbance>& d = e.scenarios.front().scenario.disturbances;
  ASSERT_EQ(d.size(), 5u);
  using Kind = Disturbance::Kind;
  EXPECT_EQ(d[0].kind, Kind::impulse);
  EXPECT_EQ(d[0].t_s, 1.0);
  EXPECT_EQ(d[0].impulse_Ns, 0.5);
  EXPECT_EQ(d[0].height_m, 0.1);
  EXPECT_EQ(d[0].duration_s, 0.002);
  EXPECT_EQ(d[1].kind, Kind::force_pulse);
  EXPECT_EQ(d[1].duration_s, 0.1);
  EXPECT_EQ(d[1].force_N, 3.0);
  EXPECT_EQ(d[1].height_m, 0.2);
  EXPECT_EQ(d[2].kind, Kind::torque_step);
  EXPECT_EQ(d[2].t_s, 3.0);
  EXPECT_EQ(d[2].torque_Nm, 0.05);
  EXPECT_EQ(d[3].kind, Kind::torque_pulse);
  EXPECT_EQ(d[3].duration_s, 0.25);
  EXPECT_EQ(d[3].torque_Nm, -0.2);
  EXPECT_EQ(d[4].duration_s, 1e-3);  // default width
  EXPECT_EQ(d[4].height_m, 0.0);
}

TEST_F(DisturbanceFile, RejectsBadKeysNamingThePath) {
  const std::string list = "  disturbances:\n    - {type: torque_step, t: 0, torque: 1}\n";
  auto refused = [&](const std::string& lines, const std::vector<std::string>& fragments) {
    const std::string path = write(lines);
    std::vector<std::string> all = fragments;
    all.push_back(path);
    expect_input_error([&] { load_experiment(path); }, all);
  };
  refused(list + "    - {type: impulse, t: 1, impulse: 0.5, width: 0}\n",
          {"scenario.disturbances[1].width", "0", "> 0"});
  refused(list + "    - {type: impulse, t: 1, impulse: abc}\n",
          {"scenario.disturbances[1].impulse", "abc"});
  refused(list + "    - {type: impulse, t: 1}\n", {"scenario.disturbances[1].impulse", "missing"});
  refused(list + "    - {type: impulse, t: 1, impulse: 1, duration: 0.1}\n",
          {"scenario.disturbances[1].duration"});
  refused(list + "    - {type: torque_step, t: 1, torque: 1, height: 0.1}\n",
          {"scenario.disturbances[1].height"});
  refused(list + "    - {type: push, t: 1}\n", {"scenario.disturbances[1].type", "push"});
  refused(list + "    - {type: force_pulse, t: 1, force: 1}\n",
          {"scenario.disturbances[1].duration", "missing"});
  refused(list + "    - {type: torque_pulse, t: -2, duration: 1, torque: 1}\n",
          {"scenario.disturbances[1].t", "-2"});
  refused("  slope: 2\n", {"scenario.slope", "2"});
  refused("  disturbances: {type: impulse}\n", {"scenario.disturbances", "list"});
}

}  // namespace
}  // namespace twip
