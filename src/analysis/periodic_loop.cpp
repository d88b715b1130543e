// Monodromy margins and the lifted loop of an N-periodic sampled loop (periodic_loop.hpp).
#include "twip/analysis/periodic_loop.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "frequency_search.hpp"

namespace twip {
namespace {

using Complex = std::complex<double>;
using namespace analysis_detail;
constexpr double kPi = 3.14159265358979323846;

double spectral_radius(const Eigen::MatrixXcd& M) {
  return Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(M, false).eigenvalues().cwiseAbs().maxCoeff();
}

/// Input factors: 1 everywhere but f on input i.
Eigen::VectorXcd factor_on(Eigen::Index inputs, Eigen::Index i, Complex f) {
  Eigen::VectorXcd factors = Eigen::VectorXcd::Ones(inputs);
  factors[i] = f;
  return factors;
}

/// The first x = start * ratio^j (j = 1, 2, ...; |log x| <= |log limit|) where unstable(x),
/// bisected in log x against the last stable one to 1e-12 relative; NaN when none.
template <class F>
double first_unstable(const F& unstable, double start, double ratio, double limit) {
  double previous = start;
  for (double x = start * ratio; std::abs(std::log(x)) <= std::abs(std::log(limit)) * (1 + 1e-12);
       x *= ratio) {
    if (!unstable(x)) {
      previous = x;
      continue;
    }
    double a = previous, b = x;
    for (int i = 0; i < 200 && std::abs(std::log(b / a)) > 1e-12; ++i) {
      const double mid = std::sqrt(a * b);
      (unstable(mid) ? b : a) = mid;
    }
    return std::sqrt(a * b);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// The same for phi in steps of +-step up to pi (linear, not log): the smallest |phi|.
template <class F>
double first_unstable_phase(const F& unstable, double step) {
  double best = std::numeric_limits<double>::infinity();
  for (double sign : {1.0, -1.0}) {
    for (double phi = step; phi <= kPi + 0.5 * step && phi < best; phi += step) {
      if (!unstable(sign * std::min(phi, kPi))) continue;
      double a = phi - step, b = std::min(phi, kPi);
      for (int i = 0; i < 200 && b - a > 1e-12; ++i) {
        const double mid = (a + b) / 2.0;
        (unstable(sign * mid) ? b : a) = mid;
      }
      best = std::min(best, (a + b) / 2.0);
      break;
    }
  }
  return best;
}

}  // namespace

Eigen::MatrixXcd monodromy(const std::vector<LoopStep>& steps, const Eigen::VectorXcd& factors) {
  const Eigen::Index size = steps.front().A.rows();
  Eigen::MatrixXcd product = Eigen::MatrixXcd::Identity(size, size);
  for (const LoopStep& s : steps)
    product =
        (s.A.cast<Complex>() + s.B.cast<Complex>() * factors.asDiagonal() * s.U.cast<Complex>()) *
        product;
  return product;
}

double mu_scalar_upper_bound(const Eigen::MatrixXcd& M) {
  const Eigen::Index n = M.rows();
  const auto sigma = [](const Eigen::MatrixXcd& X) {
    return Eigen::JacobiSVD<Eigen::MatrixXcd>(X).singularValues()(0);
  };
  if (n == 1) return std::abs(M(0, 0));
  // Osborne balancing: equal off-diagonal row and column norms of D M D^-1; 50 sweeps bound
  // the work (any D gives an upper bound, so stopping early is safe, only less tight).
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  const Eigen::MatrixXd a = M.cwiseAbs();
  for (int sweep = 0; sweep < 50; ++sweep) {
    double change = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      double row = 0.0, col = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        row += std::pow(a(i, j) * d[i] / d[j], 2), col += std::pow(a(j, i) * d[j] / d[i], 2);
      }
      if (!(row > 0.0 && col > 0.0)) continue;
      const double f = std::pow(col / row, 0.25);
      d[i] *= f, change = std::max(change, std::abs(std::log(f)));
    }
    if (change < 1e-14) break;
  }
  const Eigen::MatrixXcd scaled =
      d.cast<Complex>().asDiagonal() * M * d.cwiseInverse().cast<Complex>().asDiagonal();
  return std::min(sigma(M), sigma(scaled));
}

std::function<Eigen::MatrixXcd(double)> lifted_loop_transfer(const Loop& loop) {
  const std::vector<LoopStep> steps = loop_steps(loop);
  const Eigen::Index N = static_cast<Eigen::Index>(steps.size()), m = steps[0].B.cols();
  const Eigen::Index size = steps[0].A.rows();
  // Lambda w = -u (the commands), u_i = U_i xi_i, xi_i = A_{i-1}..A_0 xi_0 + sum_j<i ...
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(size, size),
                  Bl = Eigen::MatrixXd::Zero(size, m * N);
  Eigen::MatrixXd Cl(m * N, size), Dl = Eigen::MatrixXd::Zero(m * N, m * N);
  for (Eigen::Index i = 0; i < N; ++i) {
    const LoopStep& s = steps[i];
    Cl.middleRows(i * m, m) = -s.U * Phi;  // Phi = A_{i-1}..A_0, Bl = the inputs' effect on xi_i
    Dl.middleRows(i * m, m) = -s.U * Bl;
    Phi = s.A * Phi;
    Bl = s.A * Bl;
    Bl.middleCols(i * m, m) += s.B;
  }
  const double hyperperiod_s = loop.period_s * static_cast<double>(N);
  return [Phi, Bl, Cl, Dl, hyperperiod_s](double w) -> Eigen::MatrixXcd {
    const Complex lambda = std::exp(Complex(0.0, w * hyperperiod_s));
    const Eigen::MatrixXcd shifted =
        lambda * Eigen::MatrixXcd::Identity(Phi.rows(), Phi.rows()) - Phi.cast<Complex>();
    return Dl.cast<Complex>() +
           Cl.cast<Complex>() * shifted.partialPivLu().solve(Bl.cast<Complex>());
  };
}

namespace {

/// The lifted loop broken at input i of every phase, the other inputs closed.
Eigen::MatrixXcd lifted_at_input(const Eigen::MatrixXcd& L, Eigen::Index i, Eigen::Index m) {
  std::vector<Eigen::Index> in, out;
  for (Eigen::Index r = 0; r < L.rows(); ++r) (r % m == i ? in : out).push_back(r);
  if (out.empty()) return L;
  const Eigen::MatrixXcd closed = Eigen::MatrixXcd::Identity(out.size(), out.size()) + L(out, out);
  return L(in, in) - L(in, out) * closed.partialPivLu().solve(L(out, in));
}

Eigen::MatrixXcd sensitivity(const Eigen::MatrixXcd& L) {
  return (Eigen::MatrixXcd::Identity(L.rows(), L.cols()) + L).inverse();
}

double sigma_max(const Eigen::MatrixXcd& X) {
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(X).singularValues()(0);
}

/// max over the grid, refined (golden section), of f(w).
double grid_peak(const std::function<double(double)>& f, const std::vector<double>& w) {
  std::vector<double> v(w.size());
  for (size_t k = 0; k < w.size(); ++k) v[k] = f(w[k]);
  return refined_peak(f, w, v).second;
}

using Lifted = std::function<Eigen::MatrixXcd(double)>;

void lifted_input_figures(const Lifted& L, Eigen::Index i, Eigen::Index m,
                          const std::vector<double>& w, PeriodicInputMargins& r) {
  const auto S = [&](double x) { return sensitivity(lifted_at_input(L(x), i, m)); };
  const auto half = [&](double x) {
    const Eigen::MatrixXcd s = S(x);
    return mu_scalar_upper_bound(s - 0.5 * Eigen::MatrixXcd::Identity(s.rows(), s.cols()));
  };
  r.disk_margin_lower_bound = 1.0 / grid_peak(half, w);
  r.sensitivity_peak = grid_peak([&](double x) { return sigma_max(S(x)); }, w);
  r.complementary_peak = grid_peak(
      [&](double x) {
        const Eigen::MatrixXcd s = S(x);
        return sigma_max(Eigen::MatrixXcd::Identity(s.rows(), s.cols()) - s);  // T = I - S
      },
      w);
}

void lifted_mimo_figures(const Lifted& L, const std::vector<double>& w, PeriodicMargins& r) {
  const auto shifted = [&](double x, double shift) {
    const Eigen::MatrixXcd s = sensitivity(L(x));
    return Eigen::MatrixXcd(s + shift * Eigen::MatrixXcd::Identity(s.rows(), s.cols()));
  };
  for (int k = 0; k < 3; ++k) {  // skew sigma = k - 1: 1 / max mu(S + (sigma - 1)/2 I)
    const double shift = (k - 2) / 2.0;
    r.skewed_disk_margin_lower_bound[k] =
        1.0 / grid_peak([&](double x) { return mu_scalar_upper_bound(shifted(x, shift)); }, w);
  }
  r.unstructured_disk_margin =
      1.0 / grid_peak([&](double x) { return sigma_max(shifted(x, -0.5)); }, w);
  r.sensitivity_peak = grid_peak([&](double x) { return sigma_max(shifted(x, 0.0)); }, w);
  r.complementary_peak = grid_peak([&](double x) { return sigma_max(shifted(x, -1.0)); }, w);
}

}  // namespace

PeriodicMargins periodic_margins(const Loop& loop, const PeriodicSearch& search) {
  const std::vector<LoopStep> steps = loop_steps(loop);
  const Eigen::Index m = loop.B.cols();
  PeriodicMargins r;
  r.hyperperiod = static_cast<int>(steps.size());
  r.spectral_radius = spectral_radius(monodromy(steps, Eigen::VectorXcd::Ones(m)));
  r.stable = r.spectral_radius < 1.0;
  r.closed_loop_rate = std::log(r.spectral_radius) / (r.hyperperiod * loop.period_s);
  if (!r.stable) return r;  // margins of an unstable loop mean nothing
  const double hyperperiod_s = r.hyperperiod * loop.period_s;
  const std::vector<double> w = log_grid(1e-4, kPi / hyperperiod_s, search.points_per_decade);
  const Lifted L = lifted_loop_transfer(loop);
  for (Eigen::Index i = 0; i < m; ++i) {
    PeriodicInputMargins in;
    const auto unstable = [&](Complex f) {
      return spectral_radius(monodromy(steps, factor_on(m, i, f))) >= 1.0;
    };
    const auto real_gain = [&](double k) { return unstable(Complex(k, 0.0)); };
    in.gain_margin_upper = first_unstable(real_gain, 1.0, search.gain_ratio, search.gain_max);
    in.gain_margin_lower =
        first_unstable(real_gain, 1.0, 1.0 / search.gain_ratio, 1.0 / search.gain_max);
    in.phase_margin_rad = first_unstable_phase(
        [&](double phi) { return unstable(std::exp(Complex(0.0, phi))); }, search.phase_step_rad);
    lifted_input_figures(L, i, m, w, in);
    r.per_input.push_back(in);
  }
  lifted_mimo_figures(L, w, r);
  return r;
}

}  // namespace twip
