// Periodic loops (sensors at different rates) against independent computations: the periodic
// linear parts against the controllers' own updates on held readings, the monodromy margins
// against the LTI frequency-domain margins at N = 1, the gain margin of a multi-rate LQG loop
// against step-by-step simulation of the controller's own code on the sampled plant, and the
// sensor rows at a trim against central differences of the nonlinear readings.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "sensor_support.hpp"
#include "test_support.hpp"
#include "twip/analysis/margins_output.hpp"
#include "twip/analysis/periodic_loop.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/trim.hpp"
#include "twip/estimation/complementary.hpp"
#include "twip/estimation/lqg.hpp"
#include "twip/estimation/periodic_linear_part.hpp"
#include "twip/estimation/sensor_rows_at_trim.hpp"
#include "twip/models/models.hpp"

namespace twip {
namespace {

constexpr double kT = 0.005;
constexpr double kPi = 3.14159265358979323846;

LinearModel reduced_rest() { return make_plant("reduced", paper_robot_params())->linearize(); }

ControllerOptions sampled() {
  ControllerOptions o;
  o.sample_period_s = kT;
  return o;
}

std::unique_ptr<LqgController> lqg(const LinearModel& lin, const SensorSet& sensors) {
  return std::make_unique<LqgController>(
      "lqg", design_lqg(lin, testing::default_lqr_gain(lin), kT, sensors, {}, ProcessNoise{}),
      sensors, sampled());
}

std::unique_ptr<ComplementaryController> complementary(const LinearModel& lin,
                                                       const SensorSet& sensors) {
  auto law = std::make_shared<StateFeedback>("lqr", testing::default_lqr_gain(lin), sampled());
  return std::make_unique<ComplementaryController>(
      "complementary", design_complementary(lin, ComplementaryTuning{}, sensors, {}, kT), law,
      sensors, sampled());
}

/// Sensors at 10 ms on a 5 ms loop: the accelerometer, or the encoders and the gyro.
SensorSet slow(bool accel, bool encoders_and_gyro) {
  SensorSet s = testing::noisy_sensors(1);
  if (accel) s.accel_period_s = 2 * kT;
  if (encoders_and_gyro) s.encoder_period_s = 2 * kT, s.gyro_period_s = 2 * kT;
  return s;
}

/// The readings the controller sees at step k: each channel's last fresh sample (as
/// SampledSensors holds them), the operating point's accel_z = g.
Readings held(const Readings& previous, const Eigen::Matrix<double, 5, 1>& fresh_m,
              const SensorSchedule& schedule, long k) {
  Readings r = previous;
  const FreshChannels fresh = schedule.fresh(k);
  for (int row = 0; row < 5; ++row) {
    const int channel = SensorLinearization::channels[row];
    if (fresh[channel]) r[channel] = fresh_m[row];
  }
  r[kAccelZ] = 9.81;
  return r;
}

/// The phases driven by the fresh readings give the commands the controller computes from the
/// held readings (no saturation).
void expect_phases_match(const Controller& c, const SensorSchedule& schedule, double tolerance) {
  const std::vector<LinearCompensator> phases = periodic_linear_part(c, kT);
  ASSERT_EQ(static_cast<long>(phases.size()), schedule.hyperperiod());
  Eigen::VectorXd z = Eigen::VectorXd::Zero(c.state_dim()),
                  zc = Eigen::VectorXd::Zero(phases[0].A.rows());
  Readings r = Readings::Zero();
  for (long k = 0; k < 200; ++k) {
    const double t = k * kT;
    Eigen::Matrix<double, 5, 1> m;
    m << 0.01 * std::sin(3 * t), 0.02 * std::cos(5 * t), 0.1 * std::sin(7 * t), 0.3 * t, 0.25 * t;
    m *= 1e-3;  // small signals: the complementary filter's atan2 and 1/cos are linear there
    r = held(r, m, schedule, k);
    const LinearCompensator& p = phases[k % phases.size()];
    const Input u = c.law_from_readings(t, r, z);
    const Eigen::Vector2d uc = -(p.D * m + p.C * zc);
    EXPECT_LT((u - uc).norm(), tolerance * u.norm() + 1e-12) << c.name() << " step " << k;
    z = c.update_from_readings(t, r, z, u, kT);
    zc = p.A * zc + p.B * m;
  }
}

TEST(PeriodicLoops, PhasesFollowTheControllersOwnUpdateOnHeldReadings) {
  const LinearModel lin = reduced_rest();
  for (const SensorSet& s : {slow(true, false), slow(false, true), slow(true, true)}) {
    const SensorSchedule schedule = sensor_schedule(s, kT);
    // LQG is linear: round-off (as the time-invariant test). Complementary: its linearized
    // atan2 and 1/cos at 1e-3 readings (the bound of tests/test_linear_parts.cpp).
    expect_phases_match(*lqg(lin, s), schedule, 1e-9);
    expect_phases_match(*complementary(lin, s), schedule, 1e-3);
  }
  EXPECT_TRUE(periodic_linear_part(*lqg(lin, testing::noisy_sensors(1)), kT).empty());
}

/// A sampled loop's periodic analysis with N = 1 (the time-invariant loop) against loop_margins.
void expect_same_as_lti(const Loop& loop) {
  const LoopMargins lti = loop_margins(loop);
  const PeriodicMargins p = periodic_margins(loop);
  ASSERT_TRUE(lti.stable && p.stable);
  EXPECT_NEAR(p.closed_loop_rate, lti.closed_loop_rate, 1e-9);
  for (size_t i = 0; i < 2; ++i) {
    const ScalarMargins& f = lti.per_input[i];
    const PeriodicInputMargins& g = p.per_input[i];
    // Monodromy bisection (1e-12 in log k) against the frequency-domain crossing: both exact,
    // eigenvalue round-off of a 17..20-state loop near the unit circle: 1e-7 relative.
    EXPECT_NEAR(g.gain_margin_lower, f.gain_margin_lower, 1e-7 * f.gain_margin_lower);
    EXPECT_NEAR(g.gain_margin_upper, f.gain_margin_upper, 1e-7 * f.gain_margin_upper);
    // (c) e^{j phi} on the monodromy is the frequency-domain phase margin.
    EXPECT_NEAR(g.phase_margin_rad, f.phase_margin_rad, 1e-7);
    // Same grid, same refinement, the lifted loop at N = 1 is L itself: round-off.
    EXPECT_NEAR(g.disk_margin_lower_bound, f.disk_margin, 1e-8 * f.disk_margin);
    EXPECT_NEAR(g.sensitivity_peak, f.sensitivity_peak, 1e-8 * f.sensitivity_peak);
  }
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(p.skewed_disk_margin_lower_bound[k], lti.skewed_disk_margin[k], 1e-8) << k;
  EXPECT_NEAR(p.unstructured_disk_margin, lti.unstructured_disk_margin, 1e-8);
}

TEST(PeriodicLoops, WithOnePhaseTheyReproduceTheTimeInvariantFigures) {
  const LinearModel lin = reduced_rest();
  const GainMatrix K = testing::default_lqr_gain(lin);
  const Loop lqr{Eigen::MatrixXd(lin.A), Eigen::MatrixXd(lin.B), state_feedback_compensator(K), kT};
  expect_same_as_lti(lqr);
  const PeriodicMargins p = periodic_margins(lqr);
  // The figures (docs/control.md) to their printed digits.
  EXPECT_NEAR(p.per_input[0].gain_margin_lower, 0.262, 0.0005);
  EXPECT_NEAR(p.per_input[0].gain_margin_upper, 7.31, 0.005);
  EXPECT_NEAR(p.per_input[0].phase_margin_rad * 180 / kPi, 73.8, 0.05);
  EXPECT_NEAR(p.skewed_disk_margin_lower_bound[1], 0.843, 0.0005);
  const auto c = lqg(lin, testing::noisy_sensors(1));
  const Loop loop = *controller_loop(*c, lin, paper_robot_params(), kT, 0.0);
  expect_same_as_lti(loop);
  const PeriodicMargins q = periodic_margins(loop);
  EXPECT_NEAR(q.per_input[0].gain_margin_lower, 0.271, 0.0005);
  EXPECT_NEAR(q.per_input[0].gain_margin_upper, 10.33, 0.005);
  EXPECT_NEAR(q.per_input[0].phase_margin_rad * 180 / kPi, 66.8, 0.05);
  EXPECT_NEAR(q.skewed_disk_margin_lower_bound[1], 0.783, 0.0005);
}

/// |x| after `steps` control periods of the controller's own code (law_from_readings and
/// update_from_readings on held readings) on the exactly sampled linear plant, V_R scaled by
/// `factor`, from a 1e-3 rad tilt, relative to the start.
double growth(const LqgController& c, const LinearModel& lin, double factor, long steps) {
  const Discretization p = discretize_zoh(lin.A, lin.B, kT);
  const SensorLinearization rows = linearize_sensors(lin, *c.sensors(), 0.051, 0.2, 9.81);
  const SensorSchedule schedule = c.design().schedule;
  State x = State::Zero();
  x[kPitch] = 1e-3;
  Input applied = Input::Zero();
  Eigen::VectorXd z = Eigen::VectorXd::Zero(c.state_dim());
  Readings r = Readings::Zero();
  for (long k = 0; k < steps; ++k) {
    r = held(r, rows.C * x + rows.D * applied, schedule, k);  // read at t_k under u_{k-1}
    const Input u = c.law_from_readings(k * kT, r, z);
    z = c.update_from_readings(k * kT, r, z, u, kT);
    applied = u;
    applied[kVR] *= factor;
    x = p.Phi * x + p.Gamma * applied;
    if (x.norm() > 1.0) break;  // diverged (a fast instability would overflow to NaN)
  }
  return x.norm() / 1e-3;
}

TEST(PeriodicLoops, MultiRateLqgGainMarginIsWhereItsOwnCodeStopsConverging) {
  const LinearModel lin = reduced_rest();
  const auto c = lqg(lin, slow(true, false));  // accelerometer at 10 ms, loop at 5 ms
  const Loop loop = *controller_loop(*c, lin, paper_robot_params(), kT, 0.0);
  ASSERT_TRUE(is_periodic(loop));
  const PeriodicMargins m = periodic_margins(loop);
  ASSERT_TRUE(m.stable);
  const PeriodicInputMargins& g = m.per_input[kVR];
  ASSERT_TRUE(std::isfinite(g.gain_margin_lower) && std::isfinite(g.gain_margin_upper));
  // 2 % inside / outside each margin; near the lower margin the slowest mode stays close to
  // the circle (8000 steps left a factor 0.48 at 1.02 x), so 200 s (40000 steps).
  EXPECT_LT(growth(*c, lin, 1.02 * g.gain_margin_lower, 40000), 0.1);
  EXPECT_GT(growth(*c, lin, 0.98 * g.gain_margin_lower, 40000), 10.0);
  EXPECT_LT(growth(*c, lin, 0.98 * g.gain_margin_upper, 40000), 0.1);
  EXPECT_GT(growth(*c, lin, 1.02 * g.gain_margin_upper, 40000), 10.0);
}

/// Readings at (y, u) on the nonlinear reduced model: its accelerations, wheel angles from s
/// and heading (rolling, reset()'s convention), no quantization.
Readings readings_at(const Plant& plant, const State& y, const Input& u, const SensorSet& s,
                     double slope) {
  ExternalLoad load;
  load.ground_slope_rad = slope;
  const RobotParams r = paper_robot_params();
  const double right = (y[kS] + 0.5 * r.wheel_track * y[kHeading]) / r.wheel_radius;
  const double left = (y[kS] - 0.5 * r.wheel_track * y[kHeading]) / r.wheel_radius;
  return ideal_readings(y, plant.derivative_at(y, u, load), right, left, s, r.gravity, slope);
}

TEST(PeriodicLoops, SensorRowsAtATrimAreTheNonlinearReadingsDerivatives) {
  const RobotParams robot = paper_robot_params();
  const auto plant = make_plant("exact", robot);
  SensorSet s;
  s.imu_height_m = 0.05;
  const LinearModel rest = plant->linearize();
  const SensorLinearization a =
      linearize_sensors(rest, s, robot.wheel_radius, robot.wheel_track, robot.gravity);
  const SensorLinearization b =
      linearize_sensors_at(rest, s, robot.wheel_radius, robot.wheel_track, robot.gravity, {});
  EXPECT_EQ(a.C, b.C);  // at rest: today's rows exactly
  EXPECT_EQ(a.D, b.D);
  for (const OperatingPoint& point :
       {OperatingPoint{0.5, 2.0, 0.0}, OperatingPoint{0.3, 0.0, 0.05}}) {
    TrimRequest request;
    request.point = point;
    const Trim trim = find_trim(*plant, request);
    const LinearModel lin = linearize_at_trim(*plant, trim);
    const SensorLinearization rows = linearize_sensors_at(
        lin, s, robot.wheel_radius, robot.wheel_track, robot.gravity, {trim.y, point.slope_rad});
    // The trim's centripetal and slope terms are there: the rest formula is off.
    const SensorLinearization at_rest_formula =
        linearize_sensors(lin, s, robot.wheel_radius, robot.wheel_track, robot.gravity);
    EXPECT_GT((rows.C - at_rest_formula.C).cwiseAbs().maxCoeff(), 1e-2);
    const double h = 1e-5;
    for (int j = 0; j < 8; ++j) {  // the 6 states, then the 2 inputs
      State dy = State::Zero();
      Input du = Input::Zero();
      (j < 6 ? dy[j] : du[j - 6]) = h;
      const Readings d = (readings_at(*plant, trim.y + dy, trim.u + du, s, point.slope_rad) -
                          readings_at(*plant, trim.y - dy, trim.u - du, s, point.slope_rad)) /
                         (2 * h);
      for (int row = 0; row < 5; ++row) {
        const double got = j < 6 ? rows.C(row, j) : rows.D(row, j - 6);
        // Central difference: O(h^2) = 1e-10 truncation times the readings' third derivatives
        // (order 1e2 at most here), rounding 1e-16 |m| / h ~ 1e-10; the rows themselves are
        // analytic (exact's linearization). 1e-6 is far above both and far below a missing
        // centripetal or slope term (h w^2 = 0.2, g sin(slope) = 0.5).
        EXPECT_NEAR(got, d[SensorLinearization::channels[row]], 1e-6) << row << "," << j;
      }
    }
  }
}

}  // namespace
}  // namespace twip

namespace twip {
namespace {

TEST(PeriodicLoops, MarginsCliPrintsThePeriodicAnalysisAndRefusesBode) {
  const std::vector<std::string> args{"margins", "--model",      "reduced", "--controller",
                                      "lqg",     "--control-dt", "0.005",   "--accel-period",
                                      "0.01",    "--json"};
  const testing::RunResult r = testing::run_cli(args, std::filesystem::temp_directory_path());
  ASSERT_EQ(r.exit_code, 0) << testing::describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out)["sampled"];
  EXPECT_EQ(j["verdict"], "stable");
  EXPECT_EQ(j["periodic"]["hyperperiod_steps"], 2);
  EXPECT_TRUE(j["per_input"]["V_R"]["delay_margin_s"].is_null());
  EXPECT_TRUE(j["per_input"]["V_R"]["gain_margin_lower"].is_number());
  EXPECT_TRUE(j["critical_measurement_delay_s"].is_number());
  std::vector<std::string> bode = args;
  bode.push_back("--bode");
  bode.push_back((std::filesystem::temp_directory_path() / "periodic_bode.csv").string());
  const testing::RunResult b = testing::run_cli(bode, std::filesystem::temp_directory_path());
  EXPECT_EQ(b.exit_code, 2) << testing::describe(b);
  EXPECT_NE(b.err.find("periodic"), std::string::npos) << b.err;
  // Beyond the critical delay (18.7 ms) the periodic loop is unstable: a verdict, no margins.
  std::vector<std::string> late = args;
  late.insert(late.end(), {"--delay", "0.05"});
  const testing::RunResult u = testing::run_cli(late, std::filesystem::temp_directory_path());
  ASSERT_EQ(u.exit_code, 0) << testing::describe(u);
  const nlohmann::json k = nlohmann::json::parse(u.out)["sampled"];
  EXPECT_EQ(k["verdict"], "unstable");
  EXPECT_TRUE(k["per_input"].is_null() && k["mimo"].is_null());
  EXPECT_TRUE(k["critical_measurement_delay_s"].is_null());
}

}  // namespace
}  // namespace twip
