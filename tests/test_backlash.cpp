// Gear backlash (docs/actuator.md, "Backlash"): a massless motor side with rigid teeth. In the
// play the gear transmits nothing and the motor runs at its no-load speed; at an end the law's
// torque reaches the wheel. Checked against closed forms: the delay a play adds to a voltage
// step from rest, and the limit cycle it creates under a linear controller, computed exactly
// for the linearized loop (matrix exponentials and switching conditions) and by the
// describing function.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "test_support.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/format.hpp"
#include "twip/identification/identify.hpp"
#include "twip/models/actuator.hpp"
#include "twip/models/models.hpp"

namespace twip {
namespace {

constexpr double kPlay_rad = 0.05;  // total play at the wheel: a worn hobby gearbox

RobotParams with_play(double play_rad = kPlay_rad) {
  RobotParams p = paper_robot_params();
  p.gear_backlash = play_rad;
  return p;
}

// From upright rest with V held, the teeth start centred: the wheel feels nothing while the
// free motor crosses half the play at its no-load speed V / (k_e N), so the robot stays exactly
// at rest until t_c = (b/2) k_e N / V, then moves as the robot without play moved from t = 0.
// Both runs integrate the same equations from the same state, so they agree to the
// integrators' tolerance (1e-8 relative per unit time); the meeting is located to 1e-9 of the
// play, which shifts the motion by ~1e-9 t_c. Asserted to 1e-7; measured 6.6e-10 (reduced,
// exact) and 2.6e-13 (full).
TEST(Backlash, ThePlayDelaysAVoltageStepByTheFreeMotorsCrossing) {
  const double V = 0.02, T = 0.1;
  const RobotParams p = with_play();
  const double t_c = 0.5 * kPlay_rad * p.motor_back_emf_constant * p.gear_ratio / V;
  ASSERT_GT(t_c, 1e-3);
  for (const char* model : {"reduced", "exact", "full"}) {
    const auto played = make_plant(model, p, ModelOptions{});
    const auto plain = make_plant(model, paper_robot_params(), ModelOptions{});
    played->reset(State::Zero());
    plain->reset(State::Zero());
    played->set_voltages(Input(V, V));
    plain->set_voltages(Input(V, V));
    played->advance_to(0.9 * t_c);
    EXPECT_EQ(played->observe().y, State::Zero()) << model << ": moved inside the play";
    played->advance_to(T);
    plain->advance_to(T - t_c);
    const State a = played->observe().y, b = plain->observe().y;
    ASSERT_GT(b.norm(), 1e-4) << model;
    EXPECT_LT((a - b).norm(), 1e-7 * b.norm()) << model << "\n" << a.transpose() << "\n" << b.transpose();
    std::cout << model << ": |delayed - plain| / |plain| = " << (a - b).norm() / b.norm() << "\n";
  }
}

/// The loop the play sits in, linearized about upright rest with a state feedback u = -K x,
/// in the forward subsystem x = [s, v, pitch, pitch_rate] (both wheels alike: heading stays 0).
/// With the teeth touching x' = (A - B K) x; in the play no motor torque acts, x' = A0 x, A0 =
/// A + B k_e N C_w (the back-EMF's torque removed with the rest); the gap moves at g = c x,
/// the no-load speed less the wheel's rate, c = -(K_R + k_e N C_w) / (k_e N).
struct PlayLoop {
  Eigen::Matrix4d closed, open;
  Eigen::RowVector4d gap_rate;

  PlayLoop(const LinearModel& lin, const GainMatrix& K, const RobotParams& p) {
    const double keN = p.motor_back_emf_constant * p.gear_ratio;
    Eigen::RowVector4d wheel_rate(0, 1 / p.wheel_radius, 0, -1);  // phi' - pitch', both wheels
    const Eigen::Matrix4d A = lin.A.topLeftCorner<4, 4>();
    const Eigen::Matrix<double, 4, 2> B = lin.B.topRows<4>();
    const Eigen::Matrix<double, 2, 4> Kf = K.leftCols<4>();
    closed = A - B * Kf;
    open = A + B * Eigen::Vector2d::Ones() * (keN * wheel_rate);
    gap_rate = -(Kf.row(0) + keN * wheel_rate) / keN;
  }
};

/// The symmetric limit cycle of the loop with a play of total width b, solved exactly: x0 the
/// state as the teeth leave the +end (g = c x0 = 0), t2 the crossing of the play (x' = A0 x
/// until the integral of g is -b), t1 the contact at the -end (x' = (A - B K) x until g = 0
/// again), and by symmetry exp((A - BK) t1) exp(A0 t2) x0 = -x0. Newton on (t1, t2, x0 in the
/// null space of c with its first coordinate 1), the scale then fixed by the crossing.
struct Orbit {
  double t1 = 0, t2 = 0;
  Eigen::Vector4d x0;
  double period() const { return 2 * (t1 + t2); }
};

Orbit exact_orbit(const PlayLoop& loop, double play_rad, double period_guess) {
  const Eigen::JacobiSVD<Eigen::RowVector4d> svd(loop.gap_rate, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 4, 3> Z = svd.matrixV().rightCols<3>();  // c Z = 0
  const auto residual = [&](const Eigen::Vector4d& u) -> Eigen::Vector4d {
    const Eigen::Vector4d x0 = Z * Eigen::Vector3d(1, u[2], u[3]);
    return (loop.closed * u[0]).exp() * (loop.open * u[1]).exp() * x0 + x0;
  };
  Orbit best;
  double best_miss = INFINITY;
  for (double split = 0.2; split < 0.85; split += 0.1) {  // seeds along the simulated period
    Eigen::Vector4d u(0.5 * period_guess * (1 - split), 0.5 * period_guess * split, 0, 0);
    for (int it = 0; it < 60 && u.allFinite(); ++it) {
      Eigen::Matrix4d J;
      for (int j = 0; j < 4; ++j) {
        Eigen::Vector4d h = Eigen::Vector4d::Zero();
        h[j] = 1e-7 * std::max(1.0, std::abs(u[j]));
        J.col(j) = (residual(u + h) - residual(u - h)) / (2 * h[j]);
      }
      u -= J.fullPivLu().solve(residual(u));
    }
    if (!u.allFinite() || u[0] <= 0 || u[1] <= 0 || residual(u).norm() > 1e-10) continue;
    Orbit o;
    o.t1 = u[0];
    o.t2 = u[1];
    o.x0 = Z * Eigen::Vector3d(1, u[2], u[3]);
    // The crossing: integral of c exp(A0 t) x0 over [0, t2], from the augmented exponential.
    Eigen::Matrix<double, 5, 5> aug = Eigen::Matrix<double, 5, 5>::Zero();
    aug.topLeftCorner<4, 4>() = loop.open;
    aug.topRightCorner<4, 1>() = o.x0;
    const double crossed = loop.gap_rate * (aug * o.t2).exp().topRightCorner<4, 1>();
    o.x0 *= -play_rad / crossed;
    const double miss = std::abs(o.period() - period_guess);
    if (miss < best_miss) {
      best_miss = miss;
      best = o;
    }
  }
  return best;
}

/// The orbit's largest |pitch| over a half period (the other half is its negative).
double orbit_peak_pitch(const PlayLoop& loop, const Orbit& o) {
  double peak = 0;
  const int n = 4000;
  const Eigen::Vector4d x1 = (loop.open * o.t2).exp() * o.x0;
  for (int k = 0; k <= n; ++k) {
    peak = std::max(peak, std::abs(((loop.open * (o.t2 * k / n)).exp() * o.x0)[2]));
    peak = std::max(peak, std::abs(((loop.closed * (o.t1 * k / n)).exp() * x1)[2]));
  }
  return peak;
}

/// The classic backlash describing function for an input of amplitude A through a play of
/// half-width h, rho = h / A (Gelb & Vander Velde): N = (pi/2 + asin(1 - 2 rho) + 2 (1 - 2 rho)
/// sqrt(rho (1 - rho))) / pi - j 4 rho (1 - rho) / pi.
std::complex<double> backlash_df(double rho) {
  const double pi = M_PI;
  return {(pi / 2 + std::asin(1 - 2 * rho) + 2 * (1 - 2 * rho) * std::sqrt(rho * (1 - rho))) / pi,
          -4 * rho * (1 - rho) / pi};
}

struct Oscillation {
  double period_s, peak;
};

/// Period (mean interval between upward crossings of the mean, linearly interpolated) and
/// peak ((max - min) / 2) of pitch over the samples after t_from.
Oscillation measure(const Trajectory& traj, double t_from) {
  std::vector<double> t, pitch;
  for (const Observation& o : traj.samples)
    if (o.t_s >= t_from) {
      t.push_back(o.t_s);
      pitch.push_back(o.y[kPitch]);
    }
  const auto [lo, hi] = std::minmax_element(pitch.begin(), pitch.end());
  const double mid = 0.5 * (*lo + *hi);
  std::vector<double> up;
  for (size_t k = 0; k + 1 < t.size(); ++k)
    if (pitch[k] < mid && pitch[k + 1] >= mid)
      up.push_back(t[k] + (mid - pitch[k]) / (pitch[k + 1] - pitch[k]) * (t[k + 1] - t[k]));
  return {(up.back() - up.front()) / static_cast<double>(up.size() - 1), 0.5 * (*hi - *lo)};
}

// Under the continuous LQR the play makes a limit cycle. Simulated, it is the exact orbit of
// the linearized loop: the pitch amplitude is ~1e-5 rad, so the linearization's error is at
// most ~1e-5 relative; the meetings are located to 1e-9 of the play and the integrators'
// error is 1e-8. Asserted to 1e-5 on the period and 1e-4 on the peak (sampling a peak at
// 1 ms: (omega dt)^2 / 2 = 5e-5). Measured: period 1.1e-7 (reduced, exact) and 1.5e-7 (full),
// peak 3e-8 and 7.7e-7.
// The describing function is not that accurate here, and is checked only to what it can
// give: the loop from the play's output to its input is first order (the torque integrates
// once into the rates the no-load speed is compared with), so the play's harmonics (its
// torque is chopped: 18 % third harmonic in pitch) are not filtered. Measured: frequency 32 %
// high, first-harmonic amplitude 5 % high; asserted within 40 % and 10 %.
TEST(Backlash, LimitCycleUnderLqrIsTheLinearLoopsExactOrbit) {
  for (const char* model : {"reduced", "exact", "full"}) {
    RunSpecification run;
    run.model = model;
    run.robot = with_play();
    run.controller.type = "lqr";
    run.controller.design_robot = run.robot;
    run.scenario.scenario.initial_state[kPitch] = 1e-5;  // near the cycle: a short transient
    run.scenario.scenario.duration_s = 14.0;
    run.scenario.scenario.output_period_s = 1e-3;
    const PipelineRun done = run_pipeline(run);
    ASSERT_EQ(done.run.trajectory.status, RunStatus::ok) << done.run.trajectory.reason;
    const Oscillation sim = measure(done.run.trajectory, 8.0);

    const PlayLoop loop(done.designed.design, done.designed.K, run.robot);
    const Orbit orbit = exact_orbit(loop, kPlay_rad, sim.period_s);
    ASSERT_GT(orbit.t1, 0.0) << model << ": no orbit near the simulated period " << sim.period_s;
    EXPECT_NEAR(sim.period_s / orbit.period(), 1.0, 1e-5) << model;
    EXPECT_NEAR(sim.peak / orbit_peak_pitch(loop, orbit), 1.0, 1e-4) << model;
    std::cout << model << ": simulated / exact orbit - 1: period " << sim.period_s / orbit.period() - 1
              << ", peak pitch " << sim.peak / orbit_peak_pitch(loop, orbit) - 1 << "\n";

    if (std::string(model) != "exact") continue;
    // Harmonic balance: the loop with the play replaced by its gain N(rho) on the gap rate,
    // A0 - N B (K + k_e N C_w), has an eigenvalue j omega. Bisect on rho for the crossing.
    const LinearModel& lin = done.designed.design;
    const double keN = run.robot.motor_back_emf_constant * run.robot.gear_ratio;
    const Eigen::RowVector4d wheel_rate(0, 1 / run.robot.wheel_radius, 0, -1);
    const Eigen::Matrix4cd A0 = loop.open.cast<std::complex<double>>();
    const Eigen::Matrix4d F = lin.B.topRows<4>() * Eigen::Vector2d::Ones() *
                              (done.designed.K.row(0).leftCols<4>() + keN * wheel_rate);
    const auto mode = [&](double rho) {  // the least stable eigenvalue with omega > 0
      const Eigen::ComplexEigenSolver<Eigen::Matrix4cd> es(A0 - backlash_df(rho) * F.cast<std::complex<double>>());
      std::complex<double> worst(-INFINITY, 0);
      for (int i = 0; i < 4; ++i)
        if (es.eigenvalues()[i].imag() > 1.0 && es.eigenvalues()[i].real() > worst.real()) worst = es.eigenvalues()[i];
      return worst;
    };
    double lo = 0.3, hi = 0.7;  // stable loop at lo, unstable at hi (measured: crossing 0.574)
    ASSERT_LT(mode(lo).real(), 0);
    ASSERT_GT(mode(hi).real(), 0);
    for (int i = 0; i < 60; ++i) (mode(0.5 * (lo + hi)).real() < 0 ? lo : hi) = 0.5 * (lo + hi);
    const double rho = 0.5 * (lo + hi), omega = mode(rho).imag();
    const Eigen::ComplexEigenSolver<Eigen::Matrix4cd> es(A0 - backlash_df(rho) * F.cast<std::complex<double>>());
    int i = 0;
    for (int k = 0; k < 4; ++k)
      if (std::abs(es.eigenvalues()[k] - mode(rho)) < 1e-9) i = k;
    const Eigen::Vector4cd e = es.eigenvectors().col(i);
    // The play's input x is the integral of the gap rate: amplitude h / rho, its rate omega times that.
    const std::complex<double> g = loop.gap_rate.cast<std::complex<double>>() * e;
    const double pitch_first_harmonic = std::abs(e[2]) / std::abs(g) * omega * (0.5 * kPlay_rad) / rho;
    EXPECT_NEAR(omega / (2 * M_PI / orbit.period()), 1.0, 0.4);
    // The orbit's first harmonic in pitch, from its samples over one period.
    std::complex<double> c1 = 0;
    const int n = 4000;
    const double w = 2 * M_PI / orbit.period();
    const Eigen::Vector4d x1 = (loop.open * orbit.t2).exp() * orbit.x0;
    for (int k = 0; k < n; ++k) {  // the half period, doubled by the orbit's symmetry
      const double t = 0.5 * orbit.period() * (k + 0.5) / n;
      const double pitch = t < orbit.t2 ? ((loop.open * t).exp() * orbit.x0)[2]
                                        : ((loop.closed * (t - orbit.t2)).exp() * x1)[2];
      c1 += pitch * std::exp(std::complex<double>(0, -w * t));
    }
    const double orbit_first_harmonic = 2.0 * std::abs(c1) / n;
    EXPECT_NEAR(pitch_first_harmonic / orbit_first_harmonic, 1.0, 0.1);
    std::cout << "backlash limit cycle, exact: simulated period " << sim.period_s << " s, peak pitch "
              << sim.peak << " rad; exact orbit " << orbit.period() << " s, " << orbit_peak_pitch(loop, orbit)
              << " rad; describing function omega " << omega << " rad/s (orbit " << w
              << "), first harmonic " << pitch_first_harmonic << " rad (orbit " << orbit_first_harmonic
              << "), rho " << rho << "\n";
  }
}

// The linearizations take the teeth as touching (the describing function's large-amplitude
// limit): the same A, B as without play. Models that cannot carry the play refuse it by name.
TEST(Backlash, LinearizationsIgnoreThePlayAndOtherModelsRefuseIt) {
  for (const char* model : {"reduced", "exact", "full"}) {
    const LinearModel a = make_plant(model, with_play(), ModelOptions{})->linearize();
    const LinearModel b = make_plant(model, paper_robot_params(), ModelOptions{})->linearize();
    EXPECT_EQ(a.A, b.A) << model;
    EXPECT_EQ(a.B, b.B) << model;
  }
  const auto refused = [](const char* model, const RobotParams& p, const std::string& expected) {
    try {
      make_plant(model, p, ModelOptions{});
      ADD_FAILURE() << model << " accepted it";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refused("paper", with_play(), "paper model: gear_backlash: 0.05");
  RobotParams inductance = with_play();
  inductance.motor_inductance = 1e-3;
  refused("full", inductance, "full model: gear_backlash: 0.05: not modelled together with motor_inductance");
  refused("mujoco", with_play(), "mujoco model: gear_backlash: 0.05");
  RobotParams coulomb = with_play();
  coulomb.motor_coulomb_friction = 1e-3;
  refused("exact", coulomb, "exact model: motor_coulomb_friction: 0.001: not modelled together with gear_backlash");
}

}  // namespace
}  // namespace twip

namespace twip {
namespace {

class BacklashInTheData : public testing::ScratchDirTest {
 protected:
  /// An excited closed-loop log of the paper robot with `play_rad` of backlash, by twip simulate.
  std::string log(double play_rad, int seed) {
    const std::string out = path("log_" + format_number(play_rad) + "_" + std::to_string(seed) + ".csv").string();
    const testing::RunResult r = testing::run_cli(
        {"simulate", "--model", "exact", "--set", "gear_backlash=" + format_number(play_rad),
         "--controller", "lqr", "--control-dt", "0.005", "--sample-dt", "0.005", "--x0", "pitch=0.05",
         "--excitation", "prbs:amplitude=1.5,bit_period=0.02,seed=" + std::to_string(seed), "--duration",
         "5", "-o", out},
        dir_);
    EXPECT_EQ(r.exit_code, 0) << testing::describe(r);
    return out;
  }
};

// A wrong model (play in the data, none in the model) shows as a worse validation NRMSE, not as
// silently good estimates: fitted on a log with 0.05 rad of play, the no-play model predicts a
// held-out log far worse than the same fit does on play-free logs, which are predicted to the
// integrators' tolerance (noise-free; measured 1.3e-10 against 0.0126 with play). The identification refuses a model robot
// with play (its predictor starts from the logged state, which has no gap angle).
TEST_F(BacklashInTheData, AWrongModelShowsAsAWorseValidationNrmse) {
  IdentificationProblem problem;
  problem.nominal = paper_robot_params();
  problem.fit_keys = {"chassis_mass", "com_height", "chassis_pitch_inertia"};
  const auto validation_nrmse = [&](double play_rad) {
    const IdentificationResult r = identify(problem, {read_identification_log(log(play_rad, 1))},
                                            {read_identification_log(log(play_rad, 2))});
    const PredictionFit& v = r.validation.front();
    const auto pitch_rate = std::find(v.channels.begin(), v.channels.end(), "pitch_rate") - v.channels.begin();
    return v.nrmse[static_cast<size_t>(pitch_rate)];
  };
  const double clean = validation_nrmse(0.0), played = validation_nrmse(kPlay_rad);
  std::cout << "validation NRMSE of pitch_rate: play-free data " << clean << ", data with play " << played << "\n";
  EXPECT_LT(clean, 1e-4);
  EXPECT_GT(played, 100 * clean);
  EXPECT_GT(played, 5e-3);  // measured 0.0126
  problem.nominal.gear_backlash = kPlay_rad;
  try {
    identify(problem, {read_identification_log(log(0.0, 1))});
    ADD_FAILURE() << "identified a robot with play";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gear_backlash: 0.05"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twip
