// Tests of the control-design layer (include/twip/design/control_design.hpp).
//
// Every result is checked independently of SLICOT: closed-loop spectra with Eigen's
// EigenSolver, Lyapunov solutions against a Kronecker-product linear solve, Riccati solutions
// against closed forms, their residuals and a Lyapunov identity. Each tolerance comment gives the
// numerical reason for its size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "twip/design/control_design.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/models/reduced_models.hpp"

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
using Complex = std::complex<double>;

// Linearization of the paper's robot at upright rest, canonical state
// [s, v, pitch, pitch_rate, heading, heading_rate], inputs [V_R, V_L].
struct RobotModel {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(6, 2);
};

RobotModel robot_model() {
  const double a22 = -0.2405, a23 = -9.66, a24 = 0.0122, a42 = 4.53, a43 = 246.0, a44 = -0.233,
               a66 = -0.0854, b2 = 0.0395, b4 = -0.753, b6 = 3.577;
  RobotModel model;
  model.A << 0, 1, 0, 0, 0, 0,
             0, a22, a23, a24, 0, 0,
             0, 0, 0, 1, 0, 0,
             0, a42, a43, a44, 0, 0,
             0, 0, 0, 0, 0, 1,
             0, 0, 0, 0, 0, a66;
  model.B << 0, 0,
             b2, b2,
             0, 0,
             b4, b4,
             0, 0,
             b6, -b6;
  return model;
}

Eigen::VectorXcd poles_of(std::initializer_list<Complex> values) {
  Eigen::VectorXcd poles(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (const Complex& value : values) poles[i++] = value;
  return poles;
}

Eigen::VectorXcd paper_poles() { return poles_of({-1, -9, -50, -80, -100, -150}); }

Eigen::VectorXcd sorted_by_real_then_imag(Eigen::VectorXcd values) {
  std::sort(values.data(), values.data() + values.size(), [](const Complex& x, const Complex& y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return values;
}

Eigen::VectorXcd eigenvalues_of(const Eigen::MatrixXd& matrix) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(matrix, false).eigenvalues();
}

// Largest eigenvalue condition number kappa_i = ||y_i|| ||x_i|| / |y_i^H x_i| of a matrix
// (x_i, y_i right and left eigenvectors): first-order perturbation theory moves eigenvalue i
// by about kappa_i times the size of the perturbation.
double largest_eigenvalue_condition(const Eigen::MatrixXd& matrix) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(matrix, true);
  const Eigen::MatrixXcd right = solver.eigenvectors();
  const Eigen::MatrixXcd left_rows = right.inverse();  // rows are y_i^H, scaled so y_i^H x_i = 1
  double largest = 1.0;
  for (Eigen::Index i = 0; i < right.cols(); ++i) {
    largest = std::max(largest, left_rows.row(i).norm() * right.col(i).norm());
  }
  return largest;
}

// Relative tolerance for the closed-loop eigenvalues of a placement. Rounding in SB01BD's
// orthogonal transformations and in the test's eigenvalue computation perturbs A - B K
// entry-wise by relative O(eps); an eigenvalue then moves by ~kappa_i eps |lambda_i|. (The
// norm-wise bound kappa_i eps ||A - B K|| is useless here: the robot's MIMO gain makes
// ||A - B K|| ~ 2e7 while |lambda| <= 150, yet the errors follow the spectrum's scale, ~1e-8
// relative for kappa ~ 4e6.) The factor 1e3 n covers the O(n) rounding constants of the
// Schur-method steps and of the eigenvalue solver.
double placement_tolerance(const Eigen::MatrixXd& closed_loop) {
  return 1e3 * static_cast<double>(closed_loop.rows()) * kEps *
         largest_eigenvalue_condition(closed_loop);
}

// Sorted element-wise comparison of two spectra: |actual - expected| <= tolerance * |expected|
// (absolute tolerance where expected = 0).
void expect_same_spectrum(const Eigen::VectorXcd& actual, const Eigen::VectorXcd& expected,
                          double relative_tolerance) {
  ASSERT_EQ(actual.size(), expected.size());
  const Eigen::VectorXcd a = sorted_by_real_then_imag(actual);
  const Eigen::VectorXcd e = sorted_by_real_then_imag(expected);
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    EXPECT_LE(std::abs(a[i] - e[i]), relative_tolerance * std::max(std::abs(e[i]), 1.0))
        << "eigenvalue " << i << ": got " << a[i] << ", want " << e[i];
  }
}

// A tolerance is only a test if it is far tighter than the spacing of the requested poles
// (otherwise a pole could be swapped for its neighbour): demand 1e-3 of the smallest gap
// relative to the pole size.
void expect_meaningful(double relative_tolerance, const Eigen::VectorXcd& poles) {
  double smallest_relative_gap = 1.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i)
    for (Eigen::Index j = 0; j < i; ++j) {
      const double size = std::max({std::abs(poles[i]), std::abs(poles[j]), 1.0});
      smallest_relative_gap = std::min(smallest_relative_gap, std::abs(poles[i] - poles[j]) / size);
    }
  EXPECT_LT(relative_tolerance, 1e-3 * smallest_relative_gap) << "tolerance too loose to be a test";
}

// Verifies eig(A - B K) = poles with the conditioning-based tolerance above.
void expect_places(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& K,
                   const Eigen::VectorXcd& poles) {
  ASSERT_EQ(K.rows(), B.cols());
  ASSERT_EQ(K.cols(), A.rows());
  const Eigen::MatrixXd closed_loop = A - B * K;
  const double tolerance = placement_tolerance(closed_loop);
  expect_meaningful(tolerance, poles);
  expect_same_spectrum(eigenvalues_of(closed_loop), poles, tolerance);
}

Eigen::MatrixXd random_matrix(std::mt19937& generator, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd matrix(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) matrix(i, j) = normal(generator);
  return matrix;
}

// ---------------------------------------------------------------------------- rank tests

TEST(DesignRank, RobotModelIsControllable) {
  const RobotModel robot = robot_model();
  EXPECT_EQ(twip::controllability_rank(robot.A, robot.B), 6);
}

TEST(DesignRank, UncontrollableAndUnobservablePairsAreRankDeficient) {
  // The mode at +2 is neither driven by B nor seen by C: ranks drop by one (resp. two).
  Eigen::MatrixXd A = Eigen::Vector3d(-1.0, 2.0, -3.0).asDiagonal();
  Eigen::MatrixXd B(3, 1);
  B << 1, 0, 1;
  EXPECT_EQ(twip::controllability_rank(A, B), 2);
  Eigen::MatrixXd C(1, 3);
  C << 1, 0, 0;
  EXPECT_EQ(twip::observability_rank(A, C), 1);
}

TEST(DesignRank, RobotObservabilityDependsOnTheSensors) {
  const RobotModel robot = robot_model();
  // Encoders (s, heading) and tilt sensor (pitch): every state is reconstructible.
  Eigen::MatrixXd encoders_and_tilt = Eigen::MatrixXd::Zero(3, 6);
  encoders_and_tilt(0, 0) = encoders_and_tilt(1, 2) = encoders_and_tilt(2, 4) = 1;
  EXPECT_EQ(twip::observability_rank(robot.A, encoders_and_tilt), 6);
  // A gyro alone sees nothing of the heading pair nor the position s (integrator).
  Eigen::MatrixXd gyro = Eigen::MatrixXd::Zero(1, 6);
  gyro(0, 3) = 1;
  EXPECT_LT(twip::observability_rank(robot.A, gyro), 6);
}

TEST(DesignRank, ExplicitToleranceIsHonoured) {
  // [B, A B] = [1 1; 1 1 + 1e-8] for A = diag(1, 1 + 1e-8), B = [1; 1]: singular values ~2 and
  // ~5e-9 (nearly equal modes, nearly uncontrollable). The default threshold
  // 2 eps sigma_max ~ 9e-16 counts both, tol = 1e-6 only one.
  Eigen::MatrixXd A = Eigen::Vector2d(1.0, 1.0 + 1e-8).asDiagonal();
  Eigen::MatrixXd B = Eigen::Vector2d(1.0, 1.0);
  EXPECT_EQ(twip::controllability_rank(A, B), 2);
  EXPECT_EQ(twip::controllability_rank(A, B, 1e-6), 1);
}

TEST(DesignRank, WrongSizesThrow) {
  EXPECT_THROW(twip::controllability_rank(Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(2, 1)),
               std::invalid_argument);
  EXPECT_THROW(twip::controllability_rank(Eigen::MatrixXd::Zero(3, 3), Eigen::MatrixXd::Zero(2, 1)),
               std::invalid_argument);
  EXPECT_THROW(twip::observability_rank(Eigen::MatrixXd::Zero(3, 3), Eigen::MatrixXd::Zero(1, 2)),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------- place

TEST(DesignPlace, DoubleIntegratorGainHasClosedFormAndSign) {
  // x1' = x2, x2' = u, u = -K x: char. polynomial s^2 + k2 s + k1 = (s + 2)(s + 3), so
  // K = [6, 5] exactly; a flipped sign convention would give [-6, -5]. Single-input placement
  // is unique; 1e-12 allows the ~10 eps rounding of entries of size ~5.
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, 0, 0;
  Eigen::MatrixXd B(2, 1);
  B << 0, 1;
  const Eigen::MatrixXd K = twip::place(A, B, poles_of({-2, -3}));
  ASSERT_EQ(K.rows(), 1);
  ASSERT_EQ(K.cols(), 2);
  EXPECT_NEAR(K(0, 0), 6.0, 1e-12);
  EXPECT_NEAR(K(0, 1), 5.0, 1e-12);
}

TEST(DesignPlace, RandomControllableSystemGetsRequestedPoles) {
  std::mt19937 generator(20240611);  // fixed seed: reproducible
  const Eigen::MatrixXd A = random_matrix(generator, 5, 5);
  const Eigen::MatrixXd B = random_matrix(generator, 5, 2);
  ASSERT_EQ(twip::controllability_rank(A, B), 5);
  // A conjugate pair given in "wrong" order and not adjacent: place() must reorder it.
  const Eigen::VectorXcd poles = poles_of({-0.5, {-2, -1}, -3, {-2, 1}, -4});
  expect_places(A, B, twip::place(A, B, poles), poles);
}

TEST(DesignPlace, RobotModelGetsThePapersPoles) {
  // MIMO placement of P = [-1 -9 -50 -80 -100 -150] (paper Sec. III-A) on the full model.
  const RobotModel robot = robot_model();
  const Eigen::VectorXcd poles = paper_poles();
  const Eigen::MatrixXd K = twip::place(robot.A, robot.B, poles);
  expect_places(robot.A, robot.B, K, poles);
}

TEST(DesignPlace, RobotModelGetsComplexPoles) {
  const RobotModel robot = robot_model();
  const Eigen::VectorXcd poles = poles_of({{-3, 2}, {-3, -2}, -10, {-20, 15}, {-20, -15}, -2});
  expect_places(robot.A, robot.B, twip::place(robot.A, robot.B, poles), poles);
}

TEST(DesignPlace, BadInputsThrow) {
  const RobotModel robot = robot_model();
  // Wrong sizes: B rows, pole count, non-square A.
  EXPECT_THROW(twip::place(robot.A, robot.B.topRows(5), paper_poles()), std::invalid_argument);
  EXPECT_THROW(twip::place(robot.A, robot.B, paper_poles().head(5)), std::invalid_argument);
  EXPECT_THROW(twip::place(robot.A.leftCols(5), robot.B, paper_poles()), std::invalid_argument);
  // A complex pole whose partner is not its conjugate.
  EXPECT_THROW(twip::place(robot.A, robot.B, poles_of({{-1, 1}, {-1, 2}, -3, -4, -5, -6})),
               std::invalid_argument);
  EXPECT_THROW(twip::place(robot.A, robot.B, poles_of({{-1, 1}, -2, -3, -4, -5, -6})),
               std::invalid_argument);
  // Uncontrollable: the mode at +2 is not driven.
  Eigen::MatrixXd A = Eigen::Vector3d(-1.0, 2.0, -3.0).asDiagonal();
  Eigen::MatrixXd B(3, 1);
  B << 1, 0, 1;
  EXPECT_THROW(twip::place(A, B, poles_of({-1, -2, -3})), std::invalid_argument);
  // The robot's heading pair cannot be reached through V_R + V_L alone.
  const Eigen::MatrixXd common_mode = robot.B.col(0) + robot.B.col(1);
  EXPECT_THROW(twip::place(robot.A, common_mode, paper_poles()), std::invalid_argument);
}

// ---------------------------------------------------------------------------- lyap

// Relative residual ||M^T P + P M + Q||_F / ||Q||_F of a computed P.
double lyapunov_residual(const Eigen::MatrixXd& M, const Eigen::MatrixXd& P,
                         const Eigen::MatrixXd& Q) {
  return (M.transpose() * P + P * M + Q).norm() / Q.norm();
}
// Its tolerance: Bartels-Stewart is backward stable, and merely evaluating M^T P + P M in
// floating point costs ~eps (2 ||M|| ||P|| + ||Q||); so the residual relative to ||Q|| is
// O(n eps) (2 ||M|| ||P|| + ||Q||) / ||Q||. Factor 100 n for the rounding constants.
double lyapunov_tolerance(const Eigen::MatrixXd& M, const Eigen::MatrixXd& P,
                          const Eigen::MatrixXd& Q) {
  const double n = static_cast<double>(M.rows());
  return 100.0 * n * kEps * (2.0 * M.norm() * P.norm() + Q.norm()) / Q.norm();
}

// The Lyapunov operator as a matrix: vec(M^T P + P M) = (I kron M^T + M^T kron I) vec(P).
Eigen::MatrixXd lyapunov_operator(const Eigen::MatrixXd& M) {
  const Eigen::Index n = M.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      L.block(i * n, j * n, n, n) += I(i, j) * M.transpose();
      L.block(i * n, j * n, n, n) += M(j, i) * I;
    }
  return L;
}

// 2-norm condition number of the Lyapunov operator: relative forward errors of any
// backward-stable Lyapunov solver are bounded by ~ eps times this.
double lyapunov_condition(const Eigen::MatrixXd& M) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(lyapunov_operator(M));
  const Eigen::VectorXd& sigma = svd.singularValues();
  return sigma[0] / sigma[sigma.size() - 1];
}

// Independent reference solution: LU solve of the n^2 x n^2 Kronecker system.
Eigen::MatrixXd kronecker_lyapunov(const Eigen::MatrixXd& M, const Eigen::MatrixXd& Q) {
  const Eigen::Index n = M.rows();
  const Eigen::VectorXd vec_q = Eigen::Map<const Eigen::VectorXd>(Q.data(), n * n);
  const Eigen::VectorXd vec_p = lyapunov_operator(M).partialPivLu().solve(-vec_q);
  return Eigen::Map<const Eigen::MatrixXd>(vec_p.data(), n, n);
}

TEST(DesignLyap, HurwitzClosedLoopOfRobotHasPositiveDefiniteSolution) {
  // Paper (3.8)-(3.9): M = A - B K with a pole-placement gain (the paper's poles, decoupled
  // with the fast pair on heading: ||K|| ~ 2e4), Q = I.
  const RobotModel robot = robot_model();
  const Eigen::MatrixXd K = twip::place_decoupled(robot.A, robot.B, poles_of({-1, -9, -50, -80}),
                                                  poles_of({-100, -150}));
  const Eigen::MatrixXd M = robot.A - robot.B * K;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(6, 6);
  const twip::LyapunovResult result = twip::lyap(M, Q);
  const double residual = lyapunov_residual(M, result.P, Q);
  const double tolerance = lyapunov_tolerance(M, result.P, Q);
  // Meaningful: a sign error (solving M^T P + P M = +Q) leaves a residual of 2.
  EXPECT_LT(tolerance, 1e-5);
  EXPECT_LE(residual, tolerance);
  // The reported residual is the same quantity, up to rounding in its evaluation (~eps).
  EXPECT_NEAR(result.relative_residual, residual, 1e-3 * tolerance);
  EXPECT_TRUE(result.positive_definite);
  // Independent verdict: Cholesky succeeds only for a positive definite matrix.
  EXPECT_EQ(result.P.llt().info(), Eigen::Success);
  EXPECT_GT(result.eigenvalues.minCoeff(), 0.0);
  EXPECT_TRUE(std::is_sorted(result.eigenvalues.data(),
                             result.eigenvalues.data() + result.eigenvalues.size()));
}

TEST(DesignLyap, MatchesKroneckerSolution) {
  std::mt19937 generator(7);
  // Shift a random matrix to make it Hurwitz with margin 1, so the operator is invertible.
  Eigen::MatrixXd M = random_matrix(generator, 4, 4);
  M -= (eigenvalues_of(M).real().maxCoeff() + 1.0) * Eigen::MatrixXd::Identity(4, 4);
  const Eigen::MatrixXd G = random_matrix(generator, 4, 4);
  const Eigen::MatrixXd Q = G * G.transpose() + Eigen::MatrixXd::Identity(4, 4);
  const twip::LyapunovResult result = twip::lyap(M, Q);
  const Eigen::MatrixXd reference = kronecker_lyapunov(M, Q);
  // Both solutions are within ~eps * cond(operator) of the truth; 100 n^2 for the constants of
  // the two backward-stable solvers on the n^2 = 16 unknowns.
  EXPECT_LE((result.P - reference).norm(),
            100.0 * 16.0 * kEps * lyapunov_condition(M) * reference.norm());
  EXPECT_LE(result.relative_residual, lyapunov_tolerance(M, result.P, Q));
  EXPECT_TRUE(result.positive_definite);
}

TEST(DesignLyap, UnstableMatrixGivesIndefiniteSolution) {
  // Eigenvalues 1, -2, -3: no two sum to zero, so P is unique, but M is not Hurwitz, so by
  // Lyapunov's theorem P cannot be positive definite for Q = I.
  Eigen::MatrixXd M(3, 3);
  M << 1, 2, 0,
       0, -2, 1,
       0, 0, -3;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(3, 3);
  const twip::LyapunovResult result = twip::lyap(M, Q);
  EXPECT_LE(lyapunov_residual(M, result.P, Q), lyapunov_tolerance(M, result.P, Q));
  EXPECT_FALSE(result.positive_definite);
  EXPECT_LT(result.eigenvalues.minCoeff(), 0.0);
  EXPECT_NE(result.P.llt().info(), Eigen::Success);
}

TEST(DesignLyap, SingularEquationThrows) {
  // The open-loop robot has eigenvalue 0 twice (s and heading integrators): lambda_i +
  // lambda_j = 0, the Lyapunov operator is singular (SB03MD INFO = n+1).
  const RobotModel robot = robot_model();
  EXPECT_THROW(twip::lyap(robot.A, Eigen::MatrixXd::Identity(6, 6)), std::runtime_error);
}

TEST(DesignLyap, BadInputsThrow) {
  const Eigen::MatrixXd M = -Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW(twip::lyap(Eigen::MatrixXd::Zero(3, 2), Eigen::MatrixXd::Identity(3, 3)),
               std::invalid_argument);
  EXPECT_THROW(twip::lyap(M, Eigen::MatrixXd::Identity(2, 2)), std::invalid_argument);
  Eigen::MatrixXd asymmetric = Eigen::MatrixXd::Identity(3, 3);
  asymmetric(0, 1) = 0.5;
  EXPECT_THROW(twip::lyap(M, asymmetric), std::invalid_argument);
}

// ---------------------------------------------------------------------------- lqr

// Riccati residual normalized by the sizes of its terms (as in SLICOT's own tests): for a
// backward-stable solver it is O(eps) times the condition of the equation.
double riccati_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                        const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd G = B * R.llt().solve(B.transpose());
  const Eigen::MatrixXd residual = A.transpose() * P + P * A - P * G * P + Q;
  return residual.norm() /
         (Q.norm() + 2.0 * A.norm() * P.norm() + G.norm() * P.norm() * P.norm());
}

TEST(DesignLqr, DoubleIntegratorMatchesClosedForm) {
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, 0, 0;
  Eigen::MatrixXd B(2, 1);
  B << 0, 1;
  const twip::LqrResult result =
      twip::lqr(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
  const double root3 = std::sqrt(3.0);
  Eigen::MatrixXd P_exact(2, 2);
  P_exact << root3, 1, 1, root3;
  Eigen::MatrixXd K_exact(1, 2);
  K_exact << 1, root3;
  // This CARE is well conditioned (entries O(1), closed-loop poles (-sqrt3 +- i)/2 far from the
  // axis): a backward-stable solve is accurate to ~100 eps; 1e-12 leaves a margin of ~50.
  // A flipped sign (K = -B^T P) or a wrong solution (anti-stabilizing P) misses by O(1).
  EXPECT_LE((result.P - P_exact).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((result.K - K_exact).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::VectorXcd expected = poles_of({{-root3 / 2, 0.5}, {-root3 / 2, -0.5}});
  expect_same_spectrum(result.closed_loop_poles, expected, 1e-12);
}

TEST(DesignLqr, RobotRiccatiSolutionIsAccurateAndOptimal) {
  const RobotModel robot = robot_model();
  Eigen::VectorXd q(6);
  q << 100, 1, 100, 1, 10, 1;
  const Eigen::MatrixXd Q = q.asDiagonal();
  const Eigen::MatrixXd R = 0.5 * Eigen::MatrixXd::Identity(2, 2);
  const twip::LqrResult result = twip::lqr(robot.A, robot.B, Q, R);

  // Normalized residual: 100 n eps (constants of QZ + reordering + solve for Y2 Y1^-1).
  EXPECT_LE(riccati_residual(robot.A, robot.B, Q, R, result.P), 100.0 * 6 * kEps);
  // K = R^-1 B^T P; the only rounding is the 6-term product: 1e-12 relative.
  const Eigen::MatrixXd K_reference = R.inverse() * robot.B.transpose() * result.P;
  EXPECT_LE((result.K - K_reference).norm(), 1e-12 * K_reference.norm());
  // Stabilizing, and the reported poles are those of A - B K (Bauer-Fike tolerance).
  const Eigen::VectorXcd achieved = eigenvalues_of(robot.A - robot.B * result.K);
  EXPECT_LT(achieved.real().maxCoeff(), 0.0);
  expect_same_spectrum(result.closed_loop_poles, achieved,
                       placement_tolerance(robot.A - robot.B * result.K));
  // Optimality identity, checked with a different routine (SB03MD): the cost matrix of u = -K x,
  // (A - B K)^T X + X (A - B K) = -(Q + K^T R K), is P itself. Both P and X are accurate to
  // ~eps * cond(Lyapunov operator) (~3e3 here) relative; 100 n for the solvers' constants.
  const Eigen::MatrixXd M = robot.A - robot.B * result.K;
  const twip::LyapunovResult cost = twip::lyap(M, Q + result.K.transpose() * R * result.K);
  EXPECT_LE((cost.P - result.P).norm(),
            100.0 * 6 * kEps * lyapunov_condition(M) * result.P.norm());
  EXPECT_EQ(result.P.llt().info(), Eigen::Success);  // Q > 0 => P > 0
}

TEST(DesignLqr, BadWeightsThrow) {
  const RobotModel robot = robot_model();
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(6, 6);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd asymmetric = Q;
  asymmetric(0, 5) = 1.0;
  Eigen::MatrixXd indefinite = Q;
  indefinite(2, 2) = -1.0;
  Eigen::MatrixXd singular_R = R;
  singular_R(1, 1) = 0.0;
  EXPECT_THROW(twip::lqr(robot.A, robot.B, asymmetric, R), std::invalid_argument);
  EXPECT_THROW(twip::lqr(robot.A, robot.B, indefinite, R), std::invalid_argument);
  EXPECT_THROW(twip::lqr(robot.A, robot.B, Q, singular_R), std::invalid_argument);
  EXPECT_THROW(twip::lqr(robot.A, robot.B, Q, Eigen::MatrixXd::Identity(3, 3)),
               std::invalid_argument);
  EXPECT_THROW(twip::lqr(robot.A, robot.B.topRows(5), Q, R), std::invalid_argument);
}

TEST(DesignLqr, UnstabilizablePairThrows) {
  // The mode at +2 is not driven: no feedback stabilizes it, no stabilizing P exists.
  Eigen::MatrixXd A = Eigen::Vector2d(-1.0, 2.0).asDiagonal();
  Eigen::MatrixXd B(2, 1);
  B << 1, 0;
  EXPECT_THROW(
      twip::lqr(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)),
      std::runtime_error);
}

// ---------------------------------------------------------------------------- decoupled

TEST(DesignDecoupled, RobotClosedLoopHasUnionOfBothPoleSets) {
  const RobotModel robot = robot_model();
  const Eigen::VectorXcd balance = poles_of({-1, -9, -50, -80});
  const Eigen::VectorXcd heading = poles_of({-100, -150});
  const Eigen::MatrixXd K = twip::place_decoupled(robot.A, robot.B, balance, heading);
  Eigen::VectorXcd all(6);
  all << balance, heading;
  expect_places(robot.A, robot.B, K, all);

  // Sum/difference structure, exact by construction (both rows are built from the same halves).
  EXPECT_EQ(K.row(0).head(4), K.row(1).head(4));
  EXPECT_EQ(K.row(0).tail(2), -K.row(1).tail(2));
  // So the closed loop stays block diagonal: balance and heading do not interact.
  const Eigen::MatrixXd M = robot.A - robot.B * K;
  EXPECT_EQ(M.topRightCorner(4, 2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(M.bottomLeftCorner(2, 4).cwiseAbs().maxCoeff(), 0.0);

  // Heading block in closed form: A_h = [0 1; 0 a66], b_diff = [0; b6], so
  // s^2 + (b6 k2 - a66) s + b6 k1 = (s - p1)(s - p2) gives k1 = p1 p2 / b6,
  // k2 = (a66 - (p1 + p2)) / b6, and row V_R carries K_head / 2. Single-input placement is
  // unique; 1e-10 relative covers the rounding of SB01BD on a 2 x 2 problem with margin.
  const double a66 = robot.A(5, 5), b6 = robot.B(5, 0);
  const double k1 = (-100.0 * -150.0) / b6, k2 = (a66 + 250.0) / b6;
  EXPECT_NEAR(K(0, 4), 0.5 * k1, 1e-10 * std::abs(k1));
  EXPECT_NEAR(K(0, 5), 0.5 * k2, 1e-10 * std::abs(k2));
}

TEST(DesignDecoupled, EverySplitOfThePapersPolesIsPlaced) {
  const RobotModel robot = robot_model();
  for (const auto& [balance, heading] : twip::pole_splits(paper_poles())) {
    const Eigen::MatrixXd K = twip::place_decoupled(robot.A, robot.B, balance, heading);
    expect_places(robot.A, robot.B, K, paper_poles());
  }
}

TEST(DesignDecoupled, BrokenStructureThrowsNamingTheEntry) {
  const RobotModel robot = robot_model();
  const Eigen::VectorXcd balance = poles_of({-1, -9, -50, -80});
  const Eigen::VectorXcd heading = poles_of({-100, -150});
  const auto message_of = [&](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
    try {
      twip::place_decoupled(A, B, balance, heading);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no exception");
  };
  Eigen::MatrixXd coupled_A = robot.A;
  coupled_A(3, 5) = 0.5;  // heading rate feeding pitch acceleration
  EXPECT_NE(message_of(coupled_A, robot.B).find("A(3,5)"), std::string::npos)
      << message_of(coupled_A, robot.B);
  Eigen::MatrixXd unequal_B = robot.B;
  unequal_B(3, 1) *= 1.01;  // left motor 1 % stronger in the pitch row
  EXPECT_NE(message_of(robot.A, unequal_B).find("B(3,1)"), std::string::npos);
  Eigen::MatrixXd same_sign_B = robot.B;
  same_sign_B(5, 1) = same_sign_B(5, 0);  // heading row driven by the sum
  EXPECT_NE(message_of(robot.A, same_sign_B).find("B(5,1)"), std::string::npos);
  // A coupling below 1e-9 of max|A| = 246 is rounding, not structure: accepted.
  Eigen::MatrixXd rounding_A = robot.A;
  rounding_A(3, 5) = 1e-12;
  EXPECT_NO_THROW(twip::place_decoupled(rounding_A, robot.B, balance, heading));
}

TEST(DesignDecoupled, BadSizesAndPolesThrow) {
  const RobotModel robot = robot_model();
  const Eigen::VectorXcd balance = poles_of({-1, -9, -50, -80});
  const Eigen::VectorXcd heading = poles_of({-100, -150});
  EXPECT_THROW(twip::place_decoupled(robot.A, robot.B, balance.head(3), heading),
               std::invalid_argument);
  EXPECT_THROW(twip::place_decoupled(robot.A, robot.B, balance, paper_poles()),
               std::invalid_argument);
  EXPECT_THROW(twip::place_decoupled(robot.A.topLeftCorner(4, 4), robot.B, balance, heading),
               std::invalid_argument);
  EXPECT_THROW(twip::place_decoupled(robot.A, robot.B.leftCols(1), balance, heading),
               std::invalid_argument);
  // A lone complex pole in the heading pair (its conjugate sits in the balance set).
  EXPECT_THROW(twip::place_decoupled(robot.A, robot.B, poles_of({{-2, 1}, -9, -50, -80}),
                                     poles_of({{-2, -1}, -150})),
               std::invalid_argument);
  // Heading uncontrollable when the motors cannot turn the robot (b6 = 0).
  Eigen::MatrixXd no_turning_B = robot.B;
  no_turning_B.bottomRows(2).setZero();
  EXPECT_THROW(twip::place_decoupled(robot.A, no_turning_B, balance, heading),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------- pole_splits

// Multiset equality of two pole lists (exact: splits copy the input values).
bool same_multiset(const Eigen::VectorXcd& x, const Eigen::VectorXcd& y) {
  return x.size() == y.size() && sorted_by_real_then_imag(x) == sorted_by_real_then_imag(y);
}

TEST(DesignPoleSplits, FifteenDistinctSplitsOfDistinctRealPoles) {
  const Eigen::VectorXcd poles = paper_poles();
  const auto splits = twip::pole_splits(poles);
  ASSERT_EQ(splits.size(), 15u);  // C(6, 4)
  for (std::size_t i = 0; i < splits.size(); ++i) {
    ASSERT_EQ(splits[i].first.size(), 4);
    ASSERT_EQ(splits[i].second.size(), 2);
    Eigen::VectorXcd all(6);
    all << splits[i].first, splits[i].second;
    EXPECT_TRUE(same_multiset(all, poles)) << "split " << i << " loses or invents a pole";
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_FALSE(same_multiset(splits[i].second, splits[j].second))
          << "splits " << j << " and " << i << " are the same";
    }
  }
}

TEST(DesignPoleSplits, ConjugatePairsStayTogether) {
  // Pair in the balance set with 2 of the 4 reals: C(4, 2) = 6; pair as the heading set: 1.
  const auto splits = twip::pole_splits(poles_of({-1, {-5, 2}, -2, -3, {-5, -2}, -4}));
  EXPECT_EQ(splits.size(), 7u);
  for (const auto& [balance, heading] : splits) {
    const auto non_real = (heading.imag().array() != 0.0).count();
    EXPECT_TRUE(non_real == 0 || non_real == 2);
  }
}

TEST(DesignPoleSplits, RepeatedPolesAreListedOnce) {
  // Distinct heading multisets from {-1, -1, -2, -3, -4, -5}: {-1, -1} plus C(5, 2) = 10.
  EXPECT_EQ(twip::pole_splits(poles_of({-1, -1, -2, -3, -4, -5})).size(), 11u);
}

TEST(DesignPoleSplits, BadInputsThrow) {
  EXPECT_THROW(twip::pole_splits(paper_poles().head(5)), std::invalid_argument);
  EXPECT_THROW(twip::pole_splits(poles_of({{-1, 1}, -2, -3, -4, -5, -6})), std::invalid_argument);
}

}  // namespace

// ------------------------------------------------------------- zero-order-hold discretization

TEST(DesignDiscretize, DoubleIntegratorIsExact) {
  // x'' = u: Phi = [[1, T], [0, 1]], Gamma = [T^2/2, T] exactly (the exponential series of a
  // nilpotent matrix ends after two terms). The augmented matrix M = [[A T, B T], [0, 0]] has
  // 1-norm T = 0.02, so Eigen's exp() takes the degree-5 Pade approximant without squaring;
  // M^2 has one entry and M^3 = 0, so the approximant is exact up to rounding: the diagonal
  // comes out exactly 1 and the T entries within a few ulp(0.02) = 3.5e-18 each (measured:
  // 1 ulp). So the bound 1e-15 (4.5 eps of the unit entries) is above the true error, with
  // room for a few roundings more in another Eigen version.
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const double T = 0.02;
  const twip::Discretization d = twip::discretize_zoh(A, B, T);
  Eigen::MatrixXd Phi(2, 2), Gamma(2, 1);
  Phi << 1, T, 0, 1;
  Gamma << T * T / 2, T;
  EXPECT_LT((d.Phi - Phi).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((d.Gamma - Gamma).cwiseAbs().maxCoeff(), 1e-16);
}

TEST(DesignDiscretize, ScalarSystemMatchesTheClosedForm) {
  // x' = a x + b u: Phi = e^{aT}, Gamma = (e^{aT} - 1) b / a. Relative 1e-14.
  for (const double a : {13.1, -4.0}) {
    Eigen::MatrixXd A(1, 1), B(1, 1);
    A << a;
    B << 2.5;
    const double T = 0.01;
    const twip::Discretization d = twip::discretize_zoh(A, B, T);
    EXPECT_NEAR(d.Phi(0, 0), std::exp(a * T), 1e-14 * std::exp(a * T));
    EXPECT_NEAR(d.Gamma(0, 0), (std::exp(a * T) - 1) * 2.5 / a, 1e-14);
  }
}

TEST(DesignDiscretize, ClosedLoopRateTendsToTheContinuousOneAsTheHoldShrinks) {
  // The ZOH loop's rate log|eig(Phi - Gamma K)| / T -> max Re eig(A - B K) as T -> 0, with an
  // O(T) error; and the paper's pole-placement gain (poles down to -150 1/s) loses stability
  // on the reduced model once the hold is long against its fast poles.
  const twip::LinearModel lin = twip::ReducedDynamics{twip::paper_robot_params()}.linearization();
  twip::ControllerSpec spec;  // default: the paper's poles, decoupled
  const twip::GainMatrix K = twip::design_gain(spec, lin, "test");
  const double continuous = twip::closed_loop_rate(lin.A, lin.B, K, 0.0);
  EXPECT_NEAR(continuous, -1.0, 1e-9);  // the slowest requested pole
  double previous_error = INFINITY;
  for (const double T : {1e-3, 1e-4, 1e-5}) {
    const double error = std::abs(twip::closed_loop_rate(lin.A, lin.B, K, T) - continuous);
    EXPECT_LT(error, previous_error);
    previous_error = error;
  }
  EXPECT_LT(previous_error, 1e-3);
  EXPECT_GT(twip::closed_loop_rate(lin.A, lin.B, K, 0.02), 0.0) << "20 ms hold: unstable";
}
