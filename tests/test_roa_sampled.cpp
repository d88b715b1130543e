// The sampled loop's certificate (src/analysis/roa_sampled.hpp): the one-period flow
// enclosure against the integrated map's own sensitivity, levels proven and levels too large
// rejected by the same code, the certified set inside the simulated region of the sampled
// loop along rays, and the same numbers through the command line.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../src/analysis/roa_sampled.hpp"
#include "roa_support.hpp"
#include "test_support.hpp"
#include "twip/design/control_design.hpp"
#include "twip/models/exact_model.hpp"

namespace twip {
namespace {

using interval::Interval;
using roa_sampled::M5;
using testing::paper_lqr_loop;
using testing::paper_lqr_on_exact;

constexpr double kPeriod = 0.005;  // s: the period of the study's LQG, a common embedded rate
const std::array<double, 4> kScale{0.3, 0.3, 0.1, 1.0};  // one of default_scales()

/// x in the enclosure a, within tol (the double computation's own error).
void expect_inside(double x, const Interval& a, double tol, const std::string& what) {
  EXPECT_GE(x, a.lo - tol) << what << " [" << a.lo << ", " << a.hi << "]";
  EXPECT_LE(x, a.hi + tol) << what << " [" << a.lo << ", " << a.hi << "]";
}

// The enclosures hold what they claim, and are not vacuous:
// - hold = exp(A T) and sweep (exp(A theta), theta in [0, T]) contain discretize_zoh's
//   Phi, Gamma (its Padé exponential in doubles: 1e-13 of the entries, a few roundings of
//   products of entries up to ~40);
// - one_period's E contains d z(T)/d z0 - exp(A T) at random points of a box away from the
//   origin, the sensitivity by central differences (h = 1e-6) of the RK4 map: truncation
//   h^2 |F'''| ~ 1e-11, cancellation 1e-16 |F| / h ~ 1e-11, and the 40-step RK4's own
//   error in the sensitivity ~ (|A| T / 40)^4 / 120 < 1e-12, so 1e-8 is a wide margin;
// - E's radius is below half the largest deviation the samples reach (infinity norms;
//   measured 0.34 of it): the enclosure resolves the deviation, it is not a bound that
//   would prove nothing.
TEST(RoaSampledCertificate, PeriodEnclosureHoldsTheIntegratedSensitivity) {
  const RobotParams robot = paper_robot_params();
  const roa_sampled::Flow flow(robot, kPeriod);
  const LinearModel lin = ExactDynamics{robot}.linearization();
  const Eigen::Matrix4d A4 = lin.A.topLeftCorner<4, 4>();
  const Eigen::Vector4d B4 = lin.B.topRows<4>() * Eigen::Vector2d::Ones();
  for (const double theta : {0.0, 0.3 * kPeriod, 0.71 * kPeriod, kPeriod}) {
    const Discretization d = discretize_zoh(A4, B4, theta > 0.0 ? theta : 1e-300);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        expect_inside(d.Phi(i, j), flow.sweep(i, j), 1e-13, "sweep Phi");
        if (theta == kPeriod) expect_inside(d.Phi(i, j), flow.hold(i, j), 1e-13, "hold Phi");
      }
    if (theta == kPeriod)
      for (int i = 0; i < 4; ++i) expect_inside(d.Gamma(i), flow.hold(i, 4), 1e-13, "hold Gamma");
  }

  const Eigen::Vector4d centre(0.01, -0.05, 0.08, -0.3), half(0.002, 0.01, 0.01, 0.05);
  const Interval u(2.0, 3.0);
  roa_boxes::Vec X;
  for (int i = 0; i < 4; ++i) X[i] = Interval(centre[i] - half[i], centre[i] + half[i]);
  const std::optional<M5> E = roa_sampled::one_period(flow, X, u);
  ASSERT_TRUE(E.has_value());
  const planar::Coefficients<double> c(robot);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Matrix<double, 4, 5> lo = Eigen::Matrix<double, 4, 5>::Constant(INFINITY), hi = -lo;
  for (int sample = 0; sample < 20; ++sample) {
    Eigen::Vector4d x0;
    for (int i = 0; i < 4; ++i) x0[i] = centre[i] + half[i] * unit(rng);
    const double u0 = u.mid() + 0.5 * u.width() * unit(rng);
    constexpr double h = 1e-6;
    for (int j = 0; j < 5; ++j) {
      Eigen::Vector4d xp = x0, xm = x0;
      double up = u0, um = u0;
      if (j < 4) xp[j] += h, xm[j] -= h;
      else up += h, um -= h;
      const Eigen::Vector4d column = (roa_sampled::flow_point(c, xp, up, kPeriod) -
                                      roa_sampled::flow_point(c, xm, um, kPeriod)) / (2.0 * h);
      for (int i = 0; i < 4; ++i) {
        const double deviation = column[i] - flow.hold(i, j).mid();
        expect_inside(deviation, (*E)(i, j) + flow.hold(i, j) - Interval(flow.hold(i, j).mid()),
                      1e-8, "E(" + std::to_string(i) + ", " + std::to_string(j) + ")");
        lo(i, j) = std::min(lo(i, j), deviation), hi(i, j) = std::max(hi(i, j), deviation);
      }
    }
  }
  Eigen::Matrix<double, 4, 5> radius, reached;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 5; ++j)
      radius(i, j) = 0.5 * (*E)(i, j).width(),
      reached(i, j) = std::max(std::abs(lo(i, j)), std::abs(hi(i, j)));
  const double r = radius.rowwise().sum().maxCoeff(), e = reached.rowwise().sum().maxCoeff();
  EXPECT_GT(e, 1e-4);  // the box is far enough from the origin for the deviation to show
  EXPECT_LE(r, 0.5 * e) << "radius\n" << radius << "\nreached\n" << reached;
}

// A level is proven by the sampled branch and bound; the same code rejects a level holding a
// state from which the sampled simulation falls (1.5 x V at the pitch ray's smallest failed
// scale), and a far larger level is refuted with a state where V(x_1) >= V(x_0).
TEST(RoaSampledCertificate, ProvesASmallLevelAndRejectsOneHoldingAFallingState) {
  const CertificateLoop loop = paper_lqr_loop(kPeriod);
  ASSERT_EQ(loop.sample_period_s, kPeriod);
  const LyapunovCandidate v = lyapunov_candidate(loop, kScale);
  BranchAndBound bb;
  bb.max_boxes = 3000;
  // 0.002: a quarter of the level this scaling reaches at 5 ms with 5000 boxes (0.0077).
  const LevelTest small = test_level(loop, v.P, 0.002, bb);
  EXPECT_EQ(small.verdict, LevelVerdict::proven) << small.boxes;
  const RecoverySimulator sim(paper_lqr_on_exact("lqr", kPeriod), RecoveryCriterion{});
  State d = State::Zero();
  d[kPitch] = 1.0;
  const RayLimit outer = ray_limit(sim, d, RaySearch{});
  ASSERT_FALSE(sim.attempt(outer.smallest_failed * d).recovered);
  const double falling_level = 1.5 * outer.smallest_failed * outer.smallest_failed * v.P(2, 2);
  EXPECT_NE(test_level(loop, v.P, falling_level, bb).verdict, LevelVerdict::proven);
  const LevelTest huge = test_level(loop, v.P, 100.0 * falling_level, bb);
  ASSERT_EQ(huge.verdict, LevelVerdict::refuted);
  const Eigen::Vector4d& x = huge.counterexample;
  EXPECT_LE(x.dot(v.P * x), 100.0 * falling_level);
  const double u = std::clamp(-loop.K4.dot(x), -12.0, 12.0);
  const Eigen::Vector4d next =
      roa_sampled::flow_point(planar::Coefficients<double>(loop.robot), x, u, kPeriod);
  EXPECT_GE(next.dot(v.P * next), x.dot(v.P * x));
}

// The certified set lies inside the sampled loop's simulated region: along the pitch ray and
// (pitch, v) = (1, -2) the sampled run from 0.999 x the certified extent recovers, and the
// extent is below the outer limit. `twip roa --control-dt --certify` gives the library's
// numbers. (500 boxes and two rays: the test's cost under ASan, ~20 s with 1000 and four.)
TEST(RoaSampledCertificate, CertifiedExtentsRecoverInSimulationAndTheCommandAgrees) {
  const CertificateLoop loop = paper_lqr_loop(kPeriod);
  CertifyRequest request;
  request.rays = {{0, 0, 1, 0}, {0, -2, 1, 0}};
  request.scales = {kScale};
  request.bb.max_boxes = 500;
  const CertifiedLevel c = certify_roa(loop, request).candidates.at(0);
  ASSERT_GT(c.level, 0.0);
  EXPECT_GT(c.rejected_level, c.level);
  const RecoverySimulator sim(paper_lqr_on_exact("lqr", kPeriod), RecoveryCriterion{});
  for (size_t k = 0; k < request.rays.size(); ++k) {
    const auto& r = request.rays[k];
    const State d = (State() << r[0], r[1], r[2], r[3], 0.0, 0.0).finished();
    EXPECT_TRUE(sim.attempt(0.999 * c.extents[k] * d).recovered) << k;
    EXPECT_LT(c.extents[k], ray_limit(sim, d, RaySearch{}).largest_recovered) << k;
  }
  const auto r = testing::run_cli(
      {"roa", "--model", "exact", "--controller", "lqr", "--saturation", "12", "--control-dt",
       "0.005", "--ray", "pitch=1", "--ray", "pitch=1,v=-2", "--certify", "--certify-scale",
       "s=0.3,v=0.3,pitch=0.1,pitch_rate=1", "--certify-boxes", "500", "--json", "--jobs", "1"},
      std::filesystem::temp_directory_path());
  ASSERT_EQ(r.exit_code, 0) << testing::describe(r);
  const auto cert = nlohmann::json::parse(r.out)["certificate"];
  EXPECT_EQ(cert["level"].get<double>(), c.level);
  for (size_t k = 0; k < request.rays.size(); ++k)
    EXPECT_EQ(cert["rays"][k]["certified_extent"].get<double>(), c.extents[k]) << k;
}

}  // namespace
}  // namespace twip
