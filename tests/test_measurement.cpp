// Seeded sensor noise and measurement delay for sampled controllers (Scenario::measurement,
// twip/sim/noise.hpp). Delayed loops are checked against hand-written reference loops on the
// plant, the noise against its statistics, and the delay margin against the linear analysis.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <gtest/gtest.h>

#include "sample_statistics.hpp"
#include "test_support.hpp"
#include "twip/format.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/errors.hpp"
#include "twip/models/models.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/sim/noise.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

using testing::correlation;
using testing::expect_input_error;
using testing::Moments;
using testing::moments;

constexpr double kPeriod = 1e-3;  // control period of every sampled controller here, s

std::unique_ptr<Plant> reduced_plant() {
  return make_plant("reduced", paper_robot_params(), ModelOptions{}, "test");
}

/// The reduced model and the default LQR designed on its linearization.
struct LqrLoop {
  LqrLoop() : plant(reduced_plant()), lin(plant->linearize()), K(testing::default_lqr_gain(lin)) {}
  StateFeedback sampled(double period = kPeriod) const {
    ControllerOptions options;
    options.sample_period_s = period;
    return StateFeedback("lqr", K, options);
  }
  std::unique_ptr<Plant> plant;
  LinearModel lin;
  GainMatrix K;
};

Scenario tilted(double pitch, double duration) {
  Scenario s;
  s.initial_state[kPitch] = pitch;
  s.duration_s = duration;
  s.output_period_s = kPeriod;
  return s;
}

/// max over samples of |y_a - y_b| (all six states), and of the voltages; sizes must agree.
double max_state_difference(const Trajectory& a, const Trajectory& b) {
  EXPECT_EQ(a.samples.size(), b.samples.size());
  double worst = 0.0;
  for (size_t i = 0; i < std::min(a.samples.size(), b.samples.size()); ++i)
    worst = std::max(worst, (a.samples[i].y - b.samples[i].y).cwiseAbs().maxCoeff());
  return worst;
}

double peak_state(const Trajectory& t) {
  double peak = 0.0;
  for (const Observation& o : t.samples) peak = std::max(peak, o.y.cwiseAbs().maxCoeff());
  return peak;
}

void expect_bit_identical(const Trajectory& a, const Trajectory& b) {
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_EQ(a.samples[i].t_s, b.samples[i].t_s) << i;
    ASSERT_EQ(a.samples[i].y, b.samples[i].y) << "t = " << a.samples[i].t_s;
    ASSERT_EQ(a.samples[i].voltages, b.samples[i].voltages) << "t = " << a.samples[i].t_s;
  }
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  EXPECT_EQ(a.stats.rhs_evaluations, b.stats.rhs_evaluations);
}

// ------------------------------------------------------------------ the loop: delay

TEST(MeasurementLoop, AnInactiveMeasurementLeavesTheRunBitIdentical) {
  LqrLoop loop;
  const Scenario plain = tilted(0.1, 2.0);
  Scenario zero = plain;
  zero.measurement.seed = 12345;  // a seed alone is no noise
  zero.measurement.noise_std = State::Zero();
  zero.measurement.delay_s = 0.0;
  ASSERT_FALSE(zero.measurement.active());
  expect_bit_identical(simulate(*loop.plant, loop.sampled(), plain),
                       simulate(*loop.plant, loop.sampled(), zero));
}

TEST(MeasurementLoop, NegligibleNoiseTakesTheSamePathBitForBit) {
  // An active measurement with zero delay and noise 1e-300 (absorbed by round-off in u = -K y,
  // whose terms are >= 1e-12 V here) must reproduce the plain run bit for bit, integrator
  // step counts included: the active path adds no integration stops and hands control k the
  // measurement of t_k itself (t = 0 included), not a neighbour's.
  LqrLoop loop;
  const Scenario plain = tilted(0.1, 2.0);
  Scenario noisy = plain;
  noisy.measurement.noise_std = State::Constant(1e-300);
  noisy.measurement.seed = 7;
  ASSERT_TRUE(noisy.measurement.active());
  expect_bit_identical(simulate(*loop.plant, loop.sampled(), plain),
                       simulate(*loop.plant, loop.sampled(), noisy));
}

struct HandRun {
  std::vector<double> t;
  std::vector<State> y;
  std::vector<Input> u;
  IntegratorStats stats;
};

/// Reference for delay = one control period, written directly on the plant: control k holds
/// u_k = -K y(t_{k-1}) on [t_k, t_{k+1}) (u_0 = -K y(0)); the plant stops at t_k only.
HandRun one_period_delay_loop(const GainMatrix& K, const State& y0, long n_periods) {
  auto plant = reduced_plant();
  plant->reset(y0, 0.0, Eigen::VectorXd());
  plant->set_external_load(ExternalLoad{});
  plant->set_voltages(-K * y0);
  HandRun run;
  State previous = y0;  // y(t_{k-1})
  for (long k = 1; k <= n_periods; ++k) {
    plant->advance_to(k * kPeriod);
    const State now = plant->observe().y;
    const Input u = -K * previous;
    plant->set_voltages(u);
    previous = now;
    run.t.push_back(k * kPeriod);
    run.y.push_back(now);
    run.u.push_back(u);
  }
  run.stats = plant->stats();
  return run;
}

/// Reference for any delay d that is not a multiple of the period: the plant stops at every
/// control instant t_k = k T and every measurement instant m_k = t_k - d > 0 (k <= n), in
/// time order; control k holds u_k = -K y(m_k), or -K y(0) while m_k <= 0.
HandRun fractional_delay_loop(const GainMatrix& K, const State& y0, long n_periods, double d) {
  auto plant = reduced_plant();
  plant->reset(y0, 0.0, Eigen::VectorXd());
  plant->set_external_load(ExternalLoad{});
  plant->set_voltages(-K * y0);
  std::multimap<double, long> events;  // time -> +k control, -k measurement for control k
  for (long k = 1; k <= n_periods; ++k) {
    events.insert({k * kPeriod, k});
    if (k * kPeriod - d > 0.0) events.insert({k * kPeriod - d, -k});
  }
  std::map<long, State> measured;
  HandRun run;
  for (const auto& [time, event] : events) {
    plant->advance_to(time);
    const State now = plant->observe().y;
    if (event < 0) {
      measured[-event] = now;
      continue;
    }
    const auto m = measured.find(event);
    const Input u = -K * (m != measured.end() ? m->second : y0);
    plant->set_voltages(u);
    run.t.push_back(time);
    run.y.push_back(now);
    run.u.push_back(u);
  }
  run.stats = plant->stats();
  return run;
}

/// max |y - y_hand| over the control instants (sample k of traj is at t_k, k >= 1).
double difference_to(const Trajectory& traj, const HandRun& hand, double* voltage_difference) {
  EXPECT_EQ(traj.samples.size(), hand.t.size() + 1);
  double worst = 0.0, worst_u = 0.0;
  for (size_t k = 0; k < hand.t.size() && k + 1 < traj.samples.size(); ++k) {
    const Observation& o = traj.samples[k + 1];
    EXPECT_EQ(o.t_s, hand.t[k]);
    worst = std::max(worst, (o.y - hand.y[k]).cwiseAbs().maxCoeff());
    worst_u = std::max(worst_u, (o.voltages - hand.u[k]).cwiseAbs().maxCoeff());
  }
  *voltage_difference = worst_u;
  return worst;
}

TEST(MeasurementDelay, OnePeriodEqualsTheHandLoopHoldingMinusKYOfThePreviousInstant) {
  // Both runs integrate the same ODE between the same stops with the same held voltages, so
  // they may differ only by round-off in u (1 ulp) propagated by a stable loop: 1e-9 of the
  // peak state is six orders above that yet far below what a wrong measurement instant does
  // (asserted: zero delay or two periods change the trajectory by > 1e-3 of its peak). Equal
  // integrator step counts show the measurement instants t_k - T landed exactly on t_{k-1}
  // (no extra 1e-17 s steps).
  LqrLoop loop;
  const Scenario scenario = tilted(0.1, 2.0);
  Scenario delayed = scenario;
  delayed.measurement.delay_s = kPeriod;
  const Trajectory traj = simulate(*loop.plant, loop.sampled(), delayed);
  ASSERT_EQ(traj.status, RunStatus::ok) << traj.reason;
  const HandRun hand = one_period_delay_loop(loop.K, scenario.initial_state, 2000);
  double du = 0.0;
  const double dy = difference_to(traj, hand, &du);
  const double peak = peak_state(traj);
  std::printf("delay T: |y - y_hand| <= %.3g, |u - u_hand| <= %.3g V (peak state %.3g)\n", dy, du,
              peak);
  EXPECT_LE(dy, 1e-9 * peak);
  EXPECT_LE(du, 1e-9);
  EXPECT_EQ(traj.stats.steps, hand.stats.steps);
  EXPECT_EQ(traj.stats.rhs_evaluations, hand.stats.rhs_evaluations);

  for (const double other : {0.0, 2 * kPeriod}) {
    Scenario s = scenario;
    s.measurement.delay_s = other;
    const double d = max_state_difference(simulate(*loop.plant, loop.sampled(), s), traj);
    std::printf("delay %.4f s instead of T: max |dy| = %.3g\n", other, d);
    EXPECT_GT(d, 1e-3 * peak) << "delay " << other;
  }
}

TEST(MeasurementDelay, AFractionalDelayIsExactNotRoundedToTheGrid) {
  // delay 2.5 ms with T = 1 ms: control k uses y(t_k - 2.5 ms), half-way between two control
  // instants. Same tolerance argument as for one period; the delays rounded onto the grid
  // (2 ms, 3 ms) must differ by > 1e-3 of the peak, so the check tells them apart.
  LqrLoop loop;
  const double d = 0.0025;
  const Scenario scenario = tilted(0.1, 2.0);
  Scenario delayed = scenario;
  delayed.measurement.delay_s = d;
  const Trajectory traj = simulate(*loop.plant, loop.sampled(), delayed);
  ASSERT_EQ(traj.status, RunStatus::ok) << traj.reason;
  const HandRun hand = fractional_delay_loop(loop.K, scenario.initial_state, 2000, d);
  double du = 0.0;
  const double dy = difference_to(traj, hand, &du);
  const double peak = peak_state(traj);
  std::printf("delay 2.5 T: |y - y_hand| <= %.3g, |u - u_hand| <= %.3g V (peak state %.3g)\n", dy,
              du, peak);
  EXPECT_LE(dy, 1e-9 * peak);
  EXPECT_LE(du, 1e-9);
  EXPECT_EQ(traj.stats.steps, hand.stats.steps);  // the same stops: 2000 control + 1998 measurement

  for (const double rounded : {0.002, 0.003}) {
    Scenario s = scenario;
    s.measurement.delay_s = rounded;
    const double diff = max_state_difference(simulate(*loop.plant, loop.sampled(), s), traj);
    std::printf("delay %.4f s instead of 0.0025 s: max |dy| = %.3g\n", rounded, diff);
    EXPECT_GT(diff, 1e-3 * peak) << "delay " << rounded;
  }
}

// ------------------------------------------------------------------ the loop: noise

/// StateFeedback that records the state it is given at each decision (t, y).
class RecordingFeedback final : public Controller {
 public:
  RecordingFeedback(const GainMatrix& K, std::vector<std::pair<double, State>>* log)
      : Controller(options()), K_(K), log_(log) {}
  std::string name() const override { return "recording"; }
  Input law(double t, const State& error, const Eigen::VectorXd&) const override {
    log_->push_back({t, error});  // reference is zero: error = the measured y
    return -K_ * error;
  }

 private:
  static ControllerOptions options() {
    ControllerOptions o;
    o.sample_period_s = kPeriod;
    return o;
  }
  GainMatrix K_;
  std::vector<std::pair<double, State>>* log_;
};

TEST(MeasurementNoise, TheControllerSeesTrueStatePlusNoiseOfTheStatedSpread) {
  // 10 s at T = 1 ms: n = 10001 decisions. What the controller got minus the true state of the
  // trajectory (which must stay the true one) is the noise: per state the mean within 5
  // standard errors sigma/sqrt(n), the sample std within 5 standard errors sigma/sqrt(2n)
  // (3.5%), and correlations across states and between successive samples (white noise)
  // within 5/sqrt(n) = 0.05.
  LqrLoop loop;
  Scenario s = tilted(0.05, 10.0);
  s.measurement.noise_std << 1e-3, 2e-3, 1e-3, 5e-3, 2e-3, 1e-2;
  s.measurement.seed = 2024;
  std::vector<std::pair<double, State>> seen;
  const Trajectory traj = simulate(*loop.plant, RecordingFeedback(loop.K, &seen), s);
  ASSERT_EQ(traj.status, RunStatus::ok) << traj.reason;
  ASSERT_EQ(seen.size(), traj.samples.size());
  const size_t n = seen.size();
  std::vector<std::vector<double>> noise(6);
  for (size_t k = 0; k < n; ++k) {
    ASSERT_EQ(seen[k].first, traj.samples[k].t_s);
    for (int i = 0; i < 6; ++i) noise[i].push_back(seen[k].second[i] - traj.samples[k].y[i]);
  }
  const double sn = std::sqrt(static_cast<double>(n));
  for (int i = 0; i < 6; ++i) {
    const Moments m = moments(noise[i]);
    const double sigma = s.measurement.noise_std[i];
    std::printf("%-12s sigma %.0e: measured mean %+.2e std %.4e (ratio %.4f)\n",
                state_names()[i].c_str(), sigma, m.mean, std::sqrt(m.variance),
                std::sqrt(m.variance) / sigma);
    EXPECT_LT(std::abs(m.mean), 5 * sigma / sn) << state_names()[i];
    EXPECT_LT(std::abs(std::sqrt(m.variance) / sigma - 1.0), 5 / std::sqrt(2.0 * n))
        << state_names()[i];
    const std::vector<double> lag0(noise[i].begin(), noise[i].end() - 1);
    const std::vector<double> lag1(noise[i].begin() + 1, noise[i].end());
    EXPECT_LT(std::abs(correlation(lag0, lag1)), 5 / sn) << state_names()[i] << " lag 1";
    for (int j = 0; j < i; ++j)
      EXPECT_LT(std::abs(correlation(noise[i], noise[j])), 5 / sn)
          << state_names()[i] << " vs " << state_names()[j];
  }
}

TEST(MeasurementNoise, DelayedNoisyMeasurementsFollowTheDocumentedContract) {
  // The header's contract, number for number: the controller deciding at t_k gets
  // y_true(max(0, t_k - d)) + noise_std_i * standard_normal(seed, j, i) with j the index of
  // that measurement in time order (0 at t = 0). Output every 0.5 ms, so the true state at
  // each measurement instant k T - 2.5 ms is a trajectory sample.
  LqrLoop loop;
  Scenario s = tilted(0.05, 0.5);
  s.output_period_s = kPeriod / 2;
  s.measurement.noise_std << 1e-3, 0.0, 2e-3, 0.0, 0.0, 1e-2;
  s.measurement.delay_s = 0.0025;
  s.measurement.seed = 99;
  std::vector<std::pair<double, State>> seen;
  const Trajectory traj = simulate(*loop.plant, RecordingFeedback(loop.K, &seen), s);
  ASSERT_EQ(traj.status, RunStatus::ok) << traj.reason;
  ASSERT_EQ(seen.size(), 501u);
  for (size_t k = 0; k < seen.size(); ++k) {
    const long sample = std::max(0L, static_cast<long>(2 * k) - 5);  // t_k - d in half periods
    const std::uint64_t j = sample == 0 ? 0 : static_cast<std::uint64_t>(k - 2);
    for (int i = 0; i < 6; ++i) {
      const double expected = traj.samples[sample].y[i] +
                              s.measurement.noise_std[i] * standard_normal(99, j, i);
      ASSERT_NEAR(seen[k].second[i], expected, 1e-15 * (1 + std::abs(expected)))
          << "k " << k << " state " << state_names()[i];
    }
  }
}

TEST(MeasurementNoise, SameSeedSameRunAnotherSeedAnotherRun) {
  LqrLoop loop;
  Scenario s = tilted(0.05, 2.0);
  s.measurement.noise_std[kPitch] = 1e-3;
  s.measurement.noise_std[kPitchRate] = 1e-2;
  s.measurement.delay_s = 0.002;
  s.measurement.seed = 1;
  const Trajectory a = simulate(*loop.plant, loop.sampled(), s);
  expect_bit_identical(a, simulate(*loop.plant, loop.sampled(), s));
  s.measurement.seed = 2;
  const Trajectory b = simulate(*loop.plant, loop.sampled(), s);
  const double d = max_state_difference(a, b);
  std::printf("seed 1 vs seed 2: max |dy| = %.3g\n", d);
  EXPECT_GT(d, 1e-6);  // pitch noise 1e-3 rad through K moves the robot far more than this
}

TEST(MeasurementNoise, VoltageRmsGrowsInProportionToPitchNoiseAndTheRobotStaysUp) {
  // From upright rest the only excitation is the noise. The motion stays tiny, where the
  // closed loop is linear, and the noise sequence is the same (same seed) scaled by sigma:
  // the voltage RMS must scale with sigma, tenfold per decade within 2% (the nonlinear terms
  // are O(pitch^2)), and the robot must stay up.
  LqrLoop loop;
  double previous = 0.0;
  for (const double sigma : {1e-4, 1e-3, 1e-2}) {
    Scenario s = tilted(0.0, 5.0);
    s.measurement.noise_std[kPitch] = sigma;
    s.measurement.seed = 5;
    const Trajectory traj = simulate(*loop.plant, loop.sampled(), s);
    ASSERT_EQ(traj.status, RunStatus::ok) << traj.reason;
    double sum = 0.0, pitch_peak = 0.0;
    for (const Observation& o : traj.samples) {
      sum += o.voltages.squaredNorm() / 2;
      pitch_peak = std::max(pitch_peak, std::abs(o.y[kPitch]));
    }
    const double rms = std::sqrt(sum / traj.samples.size());
    std::printf("pitch noise %.0e rad: voltage RMS %.4g V, max |pitch| %.3g rad\n", sigma, rms,
                pitch_peak);
    EXPECT_LT(pitch_peak, 0.1);
    if (previous > 0.0) {
      EXPECT_GT(rms, previous);
      EXPECT_NEAR(rms / previous, 10.0, 0.2);
    }
    previous = rms;
  }
}

// ------------------------------------------------------------------ validation

TEST(MeasurementValidation, NoiseOrDelayWithAContinuousControllerIsRefused) {
  LqrLoop loop;
  const StateFeedback continuous("lqr", loop.K);
  Scenario s = tilted(0.1, 1.0);
  s.measurement.noise_std[kPitch] = 1e-3;
  expect_input_error([&] { simulate(*loop.plant, continuous, s, "my.yaml"); },
                     {"my.yaml", "measurement", "noise.pitch 0.001",
                      "noise and delay need a sampled controller (control_dt > 0)"});
  s = tilted(0.1, 1.0);
  s.measurement.delay_s = 0.01;
  expect_input_error([&] { simulate(*loop.plant, continuous, s); },
                     {"scenario", "measurement", "delay 0.01 s", "sampled controller"});
}

TEST(MeasurementValidation, BadNoiseAndDelayNameTheFieldAndTheValue) {
  LqrLoop loop;
  auto with = [](auto edit) {
    Scenario s = tilted(0.1, 1.0);
    edit(s.measurement);
    return s;
  };
  const Scenario negative_delay = with([](Measurement& m) { m.delay_s = -0.001; });
  expect_input_error([&] { simulate(*loop.plant, loop.sampled(), negative_delay); },
                     {"scenario", "delay", "-0.001", ">= 0"});
  const Scenario nan_delay = with([](Measurement& m) { m.delay_s = NAN; });
  expect_input_error([&] { validate_scenario(nan_delay, "exp.yaml", "scenario."); },
                     {"exp.yaml", "scenario.measurement.delay", "nan", "finite"});
  const Scenario negative_noise = with([](Measurement& m) { m.noise_std[kPitch] = -1e-3; });
  expect_input_error([&] { simulate(*loop.plant, loop.sampled(), negative_noise); },
                     {"scenario", "noise.pitch", "-0.001", ">= 0"});
  // The command line names fields as flags (src/cli/simulate_command.cpp passes as_flag).
  const KeyNamer flag_keys = twip::as_flag;
  const Scenario infinite_noise =
      with([](Measurement& m) { m.noise_std[kHeadingRate] = INFINITY; });
  expect_input_error([&] { validate_scenario(infinite_noise, "command line", flag_keys); },
                     {"command line", "--measurement.noise.heading-rate", "inf", "finite"});
  // the field check comes before the sampled-controller check
  expect_input_error(
      [&] { simulate(*loop.plant, StateFeedback("lqr", loop.K), negative_noise); },
      {"noise.pitch", "-0.001"});
}

// ------------------------------------------------------------------ delay margin

/// Spectral radius of the sampled loop (ZOH, period T) whose controller sees the state n
/// periods old: x_{k+1} = Phi x_k + Gamma u_k, u_k = -K x_{k-n}; state [x_k, x_{k-1}, ...,
/// x_{k-n}]. Any dimensions (A: d x d, B: d x m, K: m x d).
double spectral_radius_with_delay(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                  const Eigen::MatrixXd& K, int n) {
  const long d = A.rows(), m = B.cols();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(d + m, d + m);
  M.topLeftCorner(d, d) = A;
  M.topRightCorner(d, m) = B;
  const Eigen::MatrixXd E = (M * kPeriod).exp();
  const Eigen::MatrixXd Phi = E.topLeftCorner(d, d), Gamma = E.topRightCorner(d, m);
  const long dim = d * (n + 1);
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(dim, dim);
  F.topLeftCorner(d, d) = Phi;
  F.block(0, d * n, d, d) -= Gamma * K;
  for (int i = 1; i <= n; ++i) F.block(d * i, d * (i - 1), d, d).setIdentity();
  return F.eigenvalues().cwiseAbs().maxCoeff();
}

/// Smallest whole number of periods of measurement delay that makes the sampled loop unstable.
int unstable_delay_periods(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                           const Eigen::MatrixXd& K) {
  int n = 0;
  while (n < 100 && spectral_radius_with_delay(A, B, K, n) < 1.0) ++n;
  return n;
}

/// Continuous-time delay margins of u = -K x(t - tau) for x' = A x + B u, one per loop. The
/// robot is left-right symmetric, so the loop transfer L(s) = K (sI - A)^-1 B is [[a, b], [b, a]]
/// and splits into the common mode (V_R + V_L: balance, L = a + b) and the differential mode
/// (V_R - V_L: heading, L = a - b); the delay e^{-s tau} is the same scalar on both. A mode's
/// root reaches the imaginary axis where |L(jw)| = 1 (gain crossover w_c), at the smallest tau
/// with -e^{jw tau} = L(jw): tau = phase margin / w_c. Crossovers on a log grid over 0.01 ..
/// 1e4 rad/s, refined by bisection.
struct LoopMargin {
  double tau_s = INFINITY, crossover = 0.0, phase_margin_deg = 0.0;
};
LoopMargin continuous_delay_margin(const LinearModel& lin, const GainMatrix& K, bool heading) {
  using C = std::complex<double>;
  const Eigen::Vector2cd e = Eigen::Vector2cd(1.0, heading ? -1.0 : 1.0) / std::sqrt(2.0);
  const Eigen::Vector2cd other = Eigen::Vector2cd(1.0, heading ? 1.0 : -1.0) / std::sqrt(2.0);
  auto loop = [&](double w) {
    const Eigen::Matrix<C, 6, 6> sIA =
        C(0, w) * Eigen::Matrix<C, 6, 6>::Identity() - lin.A.cast<C>();
    const Eigen::Matrix2cd L = K.cast<C>() * sIA.partialPivLu().solve(lin.B.cast<C>());
    // the modes really decouple: no transfer from one to the other
    EXPECT_LT(std::abs(other.dot(L * e)), 1e-9 * L.norm()) << "w = " << w;
    return e.dot(L * e);
  };
  LoopMargin best;
  const int n = 4000;
  double w0 = 1e-2, m0 = std::abs(loop(w0)) - 1;
  for (int i = 1; i <= n; ++i) {
    const double w1 = 1e-2 * std::pow(1e6, static_cast<double>(i) / n);
    const double m1 = std::abs(loop(w1)) - 1;
    if ((m0 > 0) != (m1 > 0)) {
      double lo = w0, hi = w1;
      for (int it = 0; it < 60; ++it) {
        const double mid = std::sqrt(lo * hi);
        ((std::abs(loop(mid)) - 1 > 0) == (m0 > 0) ? lo : hi) = mid;
      }
      const double w = std::sqrt(lo * hi);
      const double phase = std::fmod(M_PI + std::arg(loop(w)) + 2 * M_PI, 2 * M_PI);
      if (phase / w < best.tau_s) best = {phase / w, w, phase * 180 / M_PI};
    }
    w0 = w1;
    m0 = m1;
  }
  return best;
}

/// Max |y_i| over the last second of a run.
double last_second_peak(const Trajectory& t, int i) {
  double peak = 0.0;
  for (const Observation& o : t.samples)
    if (o.t_s > t.samples.back().t_s - 1.0) peak = std::max(peak, std::abs(o.y[i]));
  return peak;
}

TEST(MeasurementDelay, ADelayBeyondTheLoopsDelayMarginMakesTheRobotFall) {
  // A loop tolerates a measurement delay up to phase margin / crossover (continuous); the ZOH
  // takes about T/2 of it, and the sampled loop's exact margin is the first whole number of
  // periods whose delayed loop has a pole outside the unit circle. Two loops: balance and
  // heading (left-right symmetric robot). The heading loop is the faster one and binds.
  // Simulated from pitch 0.05 rad and heading rate 0.1 rad/s: one period inside the sampled
  // margin the robot stays up and recovers; one period beyond it the run must fail; 0.05 s,
  // beyond the balance loop's margin as well, must make the robot fall.
  LqrLoop loop;
  const LoopMargin balance = continuous_delay_margin(loop.lin, loop.K, false);
  const LoopMargin heading = continuous_delay_margin(loop.lin, loop.K, true);
  for (const auto& [what, m] : {std::pair<const char*, LoopMargin>{"balance", balance},
                                std::pair<const char*, LoopMargin>{"heading", heading}})
    std::printf("%s loop: crossover %.2f rad/s, phase margin %.1f deg, delay margin %.4f s\n",
                what, m.crossover, m.phase_margin_deg, m.tau_s);
  const int n_unstable = unstable_delay_periods(loop.lin.A, loop.lin.B, loop.K);
  std::printf("sampled loop (T = 1 ms): stable with %d periods of delay, unstable with %d\n",
              n_unstable - 1, n_unstable);
  RecordProperty("delay_margin_balance_s", std::to_string(balance.tau_s));
  RecordProperty("delay_margin_heading_s", std::to_string(heading.tau_s));
  RecordProperty("delay_margin_sampled_periods", std::to_string(n_unstable));
  ASSERT_LT(heading.tau_s, balance.tau_s);
  ASSERT_LT(balance.tau_s, 0.05);  // the premise of the fall below
  ASSERT_GT(n_unstable, 1);
  ASSERT_LT(n_unstable, 100);
  // the exact sampled margin is the continuous one less the hold's T/2, to within a period
  EXPECT_NEAR(n_unstable * kPeriod, heading.tau_s - kPeriod / 2, 1.5 * kPeriod);

  Scenario s = tilted(0.05, 10.0);
  s.initial_state[kHeadingRate] = 0.1;
  s.measurement.delay_s = (n_unstable - 1) * kPeriod;
  const Trajectory inside = simulate(*loop.plant, loop.sampled(), s);
  EXPECT_EQ(inside.status, RunStatus::ok) << inside.reason;
  EXPECT_LT(last_second_peak(inside, kPitch), 1e-6);
  EXPECT_LT(last_second_peak(inside, kHeadingRate), 0.1);  // a slow decay: close to the margin

  s.measurement.delay_s = (n_unstable + 1) * kPeriod;
  const Trajectory outside = simulate(*loop.plant, loop.sampled(), s);
  std::printf("delay %.3f s: %s (%s)\n", s.measurement.delay_s, to_string(outside.status),
              outside.reason.c_str());
  EXPECT_NE(outside.status, RunStatus::ok);  // the heading oscillation runs away

  s.measurement.delay_s = 0.05;
  const Trajectory beyond = simulate(*loop.plant, loop.sampled(), s);
  std::printf("delay 0.05 s: %s (%s)\n", to_string(beyond.status), beyond.reason.c_str());
  EXPECT_EQ(beyond.status, RunStatus::fell) << beyond.reason;
}

TEST(MeasurementDelay, TheBalanceLoopAloneFailsAtItsOwnLargerMargin) {
  // Without heading feedback (heading columns of K zeroed) the heading is open loop and only
  // the balance loop's margin matters; its common-mode transfer is unchanged. The simulated
  // threshold must sit where the sampled analysis puts it: stable one period inside, failing
  // one period outside, i.e. the delay is applied exactly as modelled.
  // The sampled analysis runs on the balance subsystem (s, v, pitch, pitch_rate), which the
  // heading does not enter (and which no longer feeds back the heading); the open-loop
  // heading is an integrator (a pole at z = 1) that no delay changes.
  LqrLoop loop;
  GainMatrix K = loop.K;
  K.col(kHeading).setZero();
  K.col(kHeadingRate).setZero();
  const LoopMargin balance = continuous_delay_margin(loop.lin, K, false);
  ASSERT_EQ((loop.lin.A.topRightCorner<4, 2>().norm()), 0.0);  // heading does not enter balance
  const Eigen::MatrixXd Ab = loop.lin.A.topLeftCorner<4, 4>();
  const Eigen::MatrixXd Bb = loop.lin.B.topRows<4>();
  const Eigen::MatrixXd Kb = K.leftCols<4>();
  const int n_unstable = unstable_delay_periods(Ab, Bb, Kb);
  std::printf("balance loop alone: delay margin %.4f s continuous; sampled stable with %d "
              "periods, unstable with %d\n",
              balance.tau_s, n_unstable - 1, n_unstable);
  EXPECT_NEAR(n_unstable * kPeriod, balance.tau_s - kPeriod / 2, 1.5 * kPeriod);
  ControllerOptions options;
  options.sample_period_s = kPeriod;
  const StateFeedback balance_only("lqr-balance", K, options);
  Scenario s = tilted(0.05, 10.0);
  s.measurement.delay_s = (n_unstable - 1) * kPeriod;
  const Trajectory inside = simulate(*loop.plant, balance_only, s);
  std::printf("delay %.3f s: %s, last-second |pitch| %.3g rad (from 0.05)\n",
              s.measurement.delay_s, to_string(inside.status), last_second_peak(inside, kPitch));
  EXPECT_EQ(inside.status, RunStatus::ok) << inside.reason;
  EXPECT_LT(last_second_peak(inside, kPitch), 0.05);  // decays, slowly so close to the margin
  s.measurement.delay_s = (n_unstable + 1) * kPeriod;
  const Trajectory outside = simulate(*loop.plant, balance_only, s);
  std::printf("delay %.3f s: %s %s, last-second |pitch| %.3g rad (from 0.05)\n",
              s.measurement.delay_s, to_string(outside.status), outside.reason.c_str(),
              last_second_peak(outside, kPitch));
  // grows: the run fails, or ends swinging wider than it started
  EXPECT_TRUE(outside.status != RunStatus::ok || last_second_peak(outside, kPitch) > 0.05);
}

}  // namespace
}  // namespace twip
