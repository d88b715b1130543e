// Loop transfer and closed-loop matrix of a plant under a linear compensator, continuous or
// sampled with a zero-order hold and a measurement delay (exact discretization).
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "sampled_step.hpp"
#include "twip/analysis/loop_analysis.hpp"
#include "twip/analysis/periodic_loop.hpp"
#include "twip/design/control_design.hpp"

namespace twip {
namespace {

using Complex = std::complex<double>;

/// A resolvent solve this badly conditioned is a pole on the evaluation contour.
constexpr double kSingularRcond = 1e-13;

/// Exact discretization of the plant over T and of the measurement's fraction T - tau.
struct SampledPlant {
  Discretization period;
  Discretization measurement;
  int whole_steps = 0;
};

SampledPlant sample(const Loop& loop) {
  const analysis_detail::DelaySplit d = analysis_detail::split_delay(loop.delay_s, loop.period_s);
  return {discretize_zoh(loop.A, loop.B, loop.period_s),
          discretize_zoh(loop.A, loop.B, loop.period_s - d.fraction_s), d.whole_steps};
}

/// (p I - M)^-1 N, or NaN where p I - M is singular.
Eigen::MatrixXcd resolvent_times(Complex p, const Eigen::MatrixXd& M, const Eigen::MatrixXd& N) {
  if (M.rows() == 0) return Eigen::MatrixXcd::Zero(0, N.cols());
  const Eigen::MatrixXcd shifted =
      p * Eigen::MatrixXcd::Identity(M.rows(), M.rows()) - M.cast<Complex>();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(shifted);
  if (!(lu.rcond() > kSingularRcond))
    return Eigen::MatrixXcd::Constant(M.rows(), N.cols(), Complex(NAN, NAN));
  return lu.solve(N.cast<Complex>());
}

/// C_K(p) = D + C (p I - A_c)^-1 B_c.
Eigen::MatrixXcd compensator_transfer(const LinearCompensator& c, Complex p) {
  return c.D.cast<Complex>() + c.C.cast<Complex>() * resolvent_times(p, c.A, c.B);
}

void require(bool ok, const std::string& problem) {
  if (!ok) throw std::invalid_argument("loop analysis: " + problem);
}

}  // namespace

Eigen::MatrixXd measured_output_matrix(const Loop& loop) {
  return loop.C_m.size() == 0 ? Eigen::MatrixXd::Identity(loop.A.rows(), loop.A.rows()) : loop.C_m;
}

Eigen::MatrixXd measured_feedthrough(const Loop& loop) {
  return loop.D_m.size() == 0 ? Eigen::MatrixXd::Zero(measured_output_matrix(loop).rows(), loop.B.cols())
                              : loop.D_m;
}

namespace {

/// (I + D_c D_m)^-1: the continuous loop's algebraic part (identity without feedthrough).
Eigen::MatrixXd algebraic_inverse(const Loop& loop) {
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(loop.B.cols(), loop.B.cols());
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(I + loop.controller.D * measured_feedthrough(loop));
  require(lu.isInvertible(), "the continuous loop's algebraic part I + D_c D_m is singular");
  return lu.inverse();
}

}  // namespace

void validate_loop(const Loop& loop) {
  const auto n = loop.A.rows(), m = loop.B.cols();
  const LinearCompensator& c = loop.controller;
  const auto nz = c.A.rows();
  require(loop.A.cols() == n && loop.B.rows() == n, "A must be n x n and B n x m");
  const Eigen::Index p = loop.C_m.size() == 0 ? n : loop.C_m.rows();
  require(loop.C_m.size() == 0 || loop.C_m.cols() == n, "C_m must be p x n");
  require(loop.D_m.size() == 0 || (loop.D_m.rows() == p && loop.D_m.cols() == m),
          "D_m must be p x m");
  require(c.A.cols() == nz && c.B.rows() == nz && c.B.cols() == p && c.C.rows() == m &&
              c.C.cols() == nz && c.D.rows() == m && c.D.cols() == p,
          "the compensator's sizes do not fit the plant's measured outputs");
  require(loop.A.allFinite() && loop.B.allFinite() && c.A.allFinite() && c.B.allFinite() &&
              c.C.allFinite() && c.D.allFinite() && loop.C_m.allFinite() && loop.D_m.allFinite(),
          "non-finite matrix entries");
  require(loop.period_s >= 0.0 && std::isfinite(loop.period_s), "the period must be >= 0");
  require(loop.delay_s >= 0.0 && std::isfinite(loop.delay_s), "the delay must be >= 0");
  require(loop.period_s > 0.0 || loop.delay_s == 0.0,
          "a measurement delay needs sampled control (period > 0)");
  if (loop.period_s == 0.0) algebraic_inverse(loop);
  require(loop.phases.empty() || loop.period_s > 0.0, "a periodic compensator needs sampling");
  for (const LinearCompensator& ph : loop.phases)
    require(ph.A.rows() == nz && ph.A.cols() == nz && ph.B.rows() == nz && ph.B.cols() == p &&
                ph.C.rows() == m && ph.C.cols() == nz && ph.D.rows() == m && ph.D.cols() == p &&
                ph.A.allFinite() && ph.B.allFinite() && ph.C.allFinite() && ph.D.allFinite(),
            "every phase of a periodic compensator must have the sizes of the first, finite");
}

std::function<Eigen::MatrixXcd(double)> loop_transfer_function(const Loop& loop) {
  validate_loop(loop);
  require(!is_periodic(loop),
          "an N-periodic loop (N = " + std::to_string(loop.phases.size()) +
              ") has no transfer function in z: its frequency response is the lifted loop's "
              "(periodic_loop.hpp)");
  const Eigen::MatrixXcd Cm = measured_output_matrix(loop).cast<Complex>();
  const Eigen::MatrixXcd Dm = measured_feedthrough(loop).cast<Complex>();
  if (loop.period_s == 0.0)
    return [loop, Cm, Dm](double w) -> Eigen::MatrixXcd {
      const Complex s(0.0, w);
      return compensator_transfer(loop.controller, s) * (Cm * resolvent_times(s, loop.A, loop.B) + Dm);
    };
  const SampledPlant p = sample(loop);
  return [loop, p, Cm, Dm](double w) -> Eigen::MatrixXcd {
    const Complex z = std::exp(Complex(0.0, w * loop.period_s));
    // P(z) = z^-(l+1) [C_m (Phi_a (zI - Phi)^-1 Gamma + Gamma_a) + D_m] from u to m.
    const Eigen::MatrixXcd plant =
        std::pow(z, -(p.whole_steps + 1)) *
        (Cm * (p.measurement.Phi.cast<Complex>() * resolvent_times(z, p.period.Phi, p.period.Gamma) +
               p.measurement.Gamma.cast<Complex>()) +
         Dm);
    return compensator_transfer(loop.controller, z) * plant;
  };
}

Eigen::MatrixXcd loop_transfer(const Loop& loop, double omega_radps) {
  return loop_transfer_function(loop)(omega_radps);
}

namespace {

/// x' = A x + B u, z' = A_c z + B_c m, m = C_m x + D_m u, u = -(D_c m + C_c z), solved for u:
/// u = -E (D_c C_m x + C_c z), E = (I + D_c D_m)^-1.
Eigen::MatrixXd continuous_closed_loop(const Loop& loop) {
  const auto n = loop.A.rows(), nz = loop.controller.A.rows();
  const LinearCompensator& c = loop.controller;
  const Eigen::MatrixXd Cm = measured_output_matrix(loop), Dm = measured_feedthrough(loop);
  const Eigen::MatrixXd E = algebraic_inverse(loop);
  Eigen::MatrixXd input(c.D.rows(), n + nz);  // u = input * [x; z]
  input << -E * c.D * Cm, -E * c.C;
  Eigen::MatrixXd M(n + nz, n + nz);
  M.topRows(n) = loop.B * input;
  M.topLeftCorner(n, n) += loop.A;
  M.bottomRows(nz) = c.B * Dm * input;
  M.bottomLeftCorner(nz, n) += c.B * Cm;
  M.bottomRightCorner(nz, nz) += c.A;
  return M;
}

/// The step of sampled_step.hpp on the loop's discretization.
LoopStep sampled_step(const Loop& loop, const SampledPlant& p, const LinearCompensator& c) {
  analysis_detail::StepMatrices<Eigen::MatrixXd> s = analysis_detail::sampled_step(
      p.period.Phi, p.period.Gamma, p.measurement.Phi, p.measurement.Gamma,
      measured_output_matrix(loop), measured_feedthrough(loop), c, p.whole_steps);
  return {std::move(s.A), std::move(s.B), std::move(s.U)};
}

}  // namespace

bool is_periodic(const Loop& loop) { return loop.phases.size() > 1; }

std::vector<LoopStep> loop_steps(const Loop& loop) {
  validate_loop(loop);
  require(loop.period_s > 0.0, "a continuous loop has no steps");
  const SampledPlant p = sample(loop);
  if (!is_periodic(loop)) return {sampled_step(loop, p, loop.controller)};
  std::vector<LoopStep> steps;
  for (const LinearCompensator& c : loop.phases) steps.push_back(sampled_step(loop, p, c));
  return steps;
}

Eigen::MatrixXd closed_loop_matrix(const Loop& loop) {
  if (loop.period_s == 0.0) {
    validate_loop(loop);
    return continuous_closed_loop(loop);
  }
  return analysis_detail::closed_monodromy(loop_steps(loop));
}

double closed_loop_rate(const Loop& loop) {
  const Eigen::VectorXcd eig = closed_loop_matrix(loop).eigenvalues();
  if (loop.period_s == 0.0) return eig.real().maxCoeff();
  const double steps = is_periodic(loop) ? static_cast<double>(loop.phases.size()) : 1.0;
  return std::log(eig.cwiseAbs().maxCoeff()) / (steps * loop.period_s);
}

}  // namespace twip
