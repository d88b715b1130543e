// The sampled loop's certified robust bound (robust_sampled.hpp): interval zero-order hold,
// the loop's step matrix over intervals, and the Stein test.
#include "robust_sampled.hpp"

#include <optional>
#include <stdexcept>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "interval_dual.hpp"
#include "interval_matrix.hpp"
#include "sampled_step.hpp"
#include "twip/analysis/margins_output.hpp"
#include "twip/design/control_design.hpp"
#include "twip/estimation/sensors.hpp"

namespace twip::robust {

using interval::IMatrix;
using interval::Interval;

SampledController sampled_controller(const RobustRequest& r) {
  if (!r.controller) return {{state_feedback_compensator(r.K)}, std::nullopt, 0.0};
  std::optional<ControllerLinearPart> linear =
      controller_linear_part(*r.controller, r.sample_period_s);
  if (!linear)
    throw std::invalid_argument("robust_margin: controller " + r.controller->name() +
                                " has no linear part for its period");
  SampledController c{std::move(linear->phases), linear->part.sensors, linear->part.delay_s};
  if (c.phases.empty()) c.phases.push_back(std::move(linear->part.compensator));
  return c;
}

namespace {

/// The Stein test in the coordinates the enclosure is given in.
bool stein_proven(const IMatrix& M) {
  const Eigen::MatrixXd centre = interval::midpoint(M);
  LyapunovResult lyapunov;
  try {
    lyapunov = dlyap(centre, Eigen::MatrixXd::Identity(M.rows(), M.rows()));
  } catch (const std::runtime_error&) {
    return false;  // reciprocal eigenvalues at the centre: not Schur there
  }
  if (!lyapunov.positive_definite) return false;
  const IMatrix P = lyapunov.P.cast<Interval>();
  if (!interval::positive_definite_proven(P)) return false;
  const IMatrix decrease = P - IMatrix(M.transpose() * IMatrix(P * M));
  return interval::positive_definite_proven(decrease);
}

/// An enclosure of V^-1 from an approximate inverse X: V X = I - E, so V^-1 = X (I - E)^-1
/// = X + X E (I - E)^-1, whose entries are bounded by ||X||_inf ||E||_inf / (1 - ||E||_inf).
/// Unset when ||E||_inf >= 1/2 (V too badly conditioned to be worth it).
std::optional<IMatrix> inverse_enclosure(const Eigen::MatrixXd& V, const Eigen::MatrixXd& X) {
  const Eigen::Index n = V.rows();
  const IMatrix E = IMatrix::Identity(n, n) - IMatrix(V.cast<Interval>() * X.cast<Interval>());
  const double e = interval::inf_norm_upper(E);
  if (!(e < 0.5)) return std::nullopt;
  const double bound =
      interval::up(interval::up(interval::inf_norm_upper(X.cast<Interval>()) * e) /
                   interval::down(1.0 - e));
  IMatrix inverse = X.cast<Interval>();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) inverse(i, j) += Interval(-bound, bound);
  return inverse;
}

/// Osborne's balancing (as LAPACK's dgebal, radix 2): a diagonal D of powers of two with
/// D^-1 M D's rows and columns of comparable norm; exact to invert.
Eigen::VectorXd balancing(const Eigen::MatrixXd& M) {
  const Eigen::Index n = M.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  Eigen::MatrixXd B = M;
  for (bool changed = true; changed;) {
    changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = B.col(i).cwiseAbs().sum() - std::abs(B(i, i)),
                   r = B.row(i).cwiseAbs().sum() - std::abs(B(i, i));
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0, cc = c, rr = r;
      while (cc < rr / 2) cc *= 2, rr /= 2, f *= 2;
      while (cc >= rr * 2) cc /= 2, rr *= 2, f /= 2;
      if ((cc + rr) < 0.95 * (c + r)) {
        d[i] *= f, changed = true;
        B.col(i) *= f;
        B.row(i) /= f;
      }
    }
  }
  return d;
}

/// The modal coordinates of a centre matrix: EigenSolver's pseudo-eigenvectors (real
/// block-diagonal form) for its eigenvalues away from 0, and for the cluster at 0 (a delay
/// chain's or a reading state's nilpotent part, whose eigenvectors are nearly parallel) an
/// orthonormal basis of its invariant subspace, the null space of M^z (z the cluster's size).
/// Any invertible V serves (V^-1 is enclosed); unset where V is badly conditioned.
struct Modal {
  IMatrix V, V_inverse;
};
std::optional<Modal> modal_coordinates(const Eigen::MatrixXd& unbalanced) {
  const Eigen::VectorXd scaling = balancing(unbalanced);
  const Eigen::MatrixXd centre = scaling.cwiseInverse().asDiagonal() * unbalanced * scaling.asDiagonal();
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(centre);
  if (eigen.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXcd lambda = eigen.eigenvalues();
  const Eigen::MatrixXd vectors = eigen.pseudoEigenvectors();
  const Eigen::Index n = centre.rows();
  const double cluster = 1e-6 * std::max(1.0, lambda.cwiseAbs().maxCoeff());
  Eigen::MatrixXd V(n, n);
  Eigen::Index columns = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::abs(lambda[i]) > cluster) V.col(columns++) = vectors.col(i);
  const Eigen::Index zeros = n - columns;
  if (zeros > 0) {
    Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);
    for (Eigen::Index k = 0; k < zeros; ++k) power = centre * power;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(power, Eigen::ComputeFullV);
    V.rightCols(zeros) = svd.matrixV().rightCols(zeros);
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(V);
  if (!(lu.rcond() > 1e-10)) return std::nullopt;
  std::optional<IMatrix> inverse = inverse_enclosure(V, lu.inverse());
  if (!inverse) return std::nullopt;
  const IMatrix D = Eigen::MatrixXd(scaling.asDiagonal()).cast<Interval>(),
                D_inverse = Eigen::MatrixXd(scaling.cwiseInverse().asDiagonal()).cast<Interval>();
  return Modal{IMatrix(D * V.cast<Interval>()), IMatrix(*inverse * D_inverse)};
}

}  // namespace

bool schur_stable_proven(const IMatrix& M) {
  // In the centre's modal coordinates the Lyapunov matrix is near diagonal and the test's
  // margin is not lost to the eigenvectors' conditioning: M is Schur iff V^-1 M V is.
  if (const std::optional<Modal> modal = modal_coordinates(interval::midpoint(M)))
    return stein_proven(IMatrix(modal->V_inverse * IMatrix(M * modal->V)));
  return stein_proven(M);
}

namespace {

/// The closed loop's step matrix over one hyperperiod, enclosed over the robots in p. A
/// controller reading the state without delay closes as [[Phi - Gamma D, -Gamma C], [B_c,
/// A_c]]: the general step's reading state equals x_k there (it only adds eigenvalues at 0),
/// so it is left out.
template <class Scalar>
interval::Mat<Scalar> closed_loop_enclosure(const RobustRequest& r, const SampledController& c,
                                            const UprightParams<Scalar>& p) {
  using Matrix = interval::Mat<Scalar>;
  const UprightStateSpace<Scalar> ss = upright_state_space(upright_equations(p));
  const Matrix A = ss.A, B = ss.B;
  const double T = r.sample_period_s;
  const analysis_detail::DelaySplit d = analysis_detail::split_delay(c.delay_s, T);
  const interval::IntervalDiscretization<Scalar> period = interval::zoh_enclosure(A, B, T);
  if (!c.sensors && d.whole_steps == 0 && d.fraction_s == 0.0 && c.phases.size() == 1) {
    const LinearCompensator& k = c.phases.front();
    const Eigen::Index n = A.rows(), nz = k.A.rows();
    Matrix M(n + nz, n + nz);
    M.topLeftCorner(n, n) = period.Phi - Matrix(period.Gamma * k.D.cast<Scalar>());
    M.topRightCorner(n, nz) = -Matrix(period.Gamma * k.C.cast<Scalar>());
    M.bottomLeftCorner(nz, n) = k.B.cast<Scalar>();
    M.bottomRightCorner(nz, nz) = k.A.cast<Scalar>();
    return M;
  }
  const interval::IntervalDiscretization<Scalar> measurement =
      d.fraction_s == 0.0 ? period : interval::zoh_enclosure(A, B, T - d.fraction_s);
  Matrix Cm = Matrix::Identity(6, 6), Dm = Matrix::Zero(6, 2);
  if (c.sensors) {
    Cm.resize(5, 6), Dm.resize(5, 2);
    upright_sensor_rows(A, B, c.sensors->imu_height_m, p.r, p.D, p.g, Cm, Dm);
  }
  std::vector<analysis_detail::StepMatrices<Matrix>> steps;
  for (const LinearCompensator& phase : c.phases)
    steps.push_back(analysis_detail::sampled_step(period.Phi, period.Gamma, measurement.Phi,
                                                  measurement.Gamma, Cm, Dm, phase,
                                                  d.whole_steps));
  return analysis_detail::closed_monodromy(steps);
}

}  // namespace

SampledProof sampled_loop_proven_stable(const RobustRequest& r, const SampledController& c,
                                        const std::vector<Interval>& box) {
  // The mean-value form M(p) in M(m) + sum_i (p_i - m_i) [dM/dp_i over the box], m the box's
  // midpoint: the derivatives by interval forward differentiation (interval_dual.hpp). Each
  // term is mapped to modal coordinates on its own, so a perturbation along one parameter
  // keeps its matrix structure instead of becoming a box of independent entries.
  const auto count = static_cast<int>(box.size());
  const interval::MeanValuePoints at = interval::mean_value_points(box);
  const std::vector<Interval>& centre = at.centre;
  const IMatrix at_centre = closed_loop_enclosure(r, c, params_with(r, centre));
  const interval::Mat<interval::Dual> slopes = closed_loop_enclosure(r, c, params_with(r, at.over_box));
  const std::optional<Modal> modal = modal_coordinates(interval::midpoint(at_centre));
  auto to_modal = [&](const IMatrix& m) {
    return modal ? IMatrix(modal->V_inverse * IMatrix(m * modal->V)) : m;
  };
  IMatrix M = to_modal(at_centre);
  SampledProof proof;
  double largest = -1.0;
  for (int i = 0; i < count; ++i) {
    const IMatrix slope = slopes.unaryExpr([i](const interval::Dual& a) { return a.d[i]; });
    const IMatrix term = to_modal(slope) * (box[i] - centre[i]);
    const double radius = interval::inf_norm_upper(term);
    if (radius > largest) largest = radius, proof.split = static_cast<size_t>(i);
    M += term;
  }
  proof.proven = stein_proven(M);
  return proof;
}

}  // namespace twip::robust
