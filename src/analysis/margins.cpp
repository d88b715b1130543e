// Gain, phase, delay and disk margins and sensitivity peaks of a loop (loop_analysis.hpp).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "frequency_search.hpp"
#include "twip/analysis/loop_analysis.hpp"

namespace twip {
namespace {

using Complex = std::complex<double>;
using namespace analysis_detail;
constexpr double kPi = 3.14159265358979323846;

/// The phase lag (rad, in [0, 2 pi)) that turns a point on the unit circle into -1.
double lag_to_minus_one(Complex l) {
  const double lag = std::fmod(std::arg(l) + kPi, 2.0 * kPi);
  return lag < 0.0 ? lag + 2.0 * kPi : lag;
}

/// Evaluates f on the grid.
template <class F>
std::vector<double> values_on(const F& f, const std::vector<double>& grid) {
  std::vector<double> v(grid.size());
  for (size_t i = 0; i < grid.size(); ++i) v[i] = f(grid[i]);
  return v;
}

/// 1/peak of f over the grid, refined (0 when the peak is infinite).
double peak(const std::function<double(double)>& f, const std::vector<double>& grid) {
  return refined_peak(f, grid, values_on(f, grid)).second;
}

/// A critical gain factor k = -1/Re l at a phase crossover, folded into the margins.
void add_critical_gain(Complex l, ScalarMargins& m) {
  if (!(l.real() < 0.0)) return;
  const double k = -1.0 / l.real();
  if (k > 1.0) m.gain_margin_upper = std::min(m.gain_margin_upper, k);
  if (k < 1.0) m.gain_margin_lower = std::max(m.gain_margin_lower, k);
}

void gain_margins(const std::function<Complex(double)>& l, const FrequencyGrid& grid,
                  const std::vector<double>& w, ScalarMargins& m) {
  const auto imaginary = [&l](double x) { return l(x).imag(); };
  for (double x : sign_changes(imaginary, w, values_on(imaginary, w))) add_critical_gain(l(x), m);
  // Ends where l is real: w = 0 (when finite) and a sampled loop's Nyquist frequency.
  const Complex at_zero = l(0.0);
  if (std::isfinite(at_zero.real()) && std::abs(at_zero.imag()) <= 1e-12 * std::abs(at_zero))
    add_critical_gain(at_zero, m);
  if (grid.real_at_high) add_critical_gain(l(grid.high_radps), m);
}

void phase_and_delay_margins(const std::function<Complex(double)>& l,
                             const std::vector<double>& w, ScalarMargins& m) {
  const auto log_gain = [&l](double x) { return std::log(std::abs(l(x))); };
  for (double wc : sign_changes(log_gain, w, values_on(log_gain, w))) {
    const double lag = lag_to_minus_one(l(wc));
    const double margin = std::min(lag, 2.0 * kPi - lag);  // lead or lag, whichever is nearer
    if (margin < m.phase_margin_rad) m.phase_margin_rad = margin, m.crossover_radps = wc;
    m.delay_margin_s = std::min(m.delay_margin_s, lag / wc);
  }
}

/// mu of a 2x2 matrix over diagonal complex perturbations: the D-scaled bound, exact for two
/// blocks; min over d of sigma_max([[a, d b], [c/d, e]]) is reached at d^2 = |c|/|b|, where
/// the Frobenius norm F = |a|^2 + |e|^2 + 2|b||c| (the determinant does not change with d).
double mu_diagonal(const Eigen::MatrixXcd& M) {
  if (M.rows() == 1) return std::abs(M(0, 0));
  if (M.rows() != 2) throw std::invalid_argument("loop analysis: mu for 1 or 2 inputs only");
  const double F = std::norm(M(0, 0)) + std::norm(M(1, 1)) + 2.0 * std::abs(M(0, 1)) * std::abs(M(1, 0));
  const double det = std::abs(M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0));
  return std::sqrt((F + std::sqrt(std::max(0.0, F * F - 4.0 * det * det))) / 2.0);
}

double largest_singular_value(const Eigen::MatrixXcd& M) {
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(M).singularValues()(0);
}

}  // namespace

Complex loop_at_input(const Eigen::MatrixXcd& L, Eigen::Index i) {
  const Eigen::Index m = L.rows();
  if (m == 1) return L(0, 0);
  std::vector<Eigen::Index> others;
  for (Eigen::Index j = 0; j < m; ++j)
    if (j != i) others.push_back(j);
  const Eigen::Index k = m - 1;
  Eigen::MatrixXcd Loo(k, k), Lio(1, k), Loi(k, 1);
  for (Eigen::Index a = 0; a < k; ++a) {
    Lio(0, a) = L(i, others[a]);
    Loi(a, 0) = L(others[a], i);
    for (Eigen::Index b = 0; b < k; ++b) Loo(a, b) = L(others[a], others[b]);
  }
  const Eigen::MatrixXcd closed = Eigen::MatrixXcd::Identity(k, k) + Loo;
  return L(i, i) - (Lio * closed.partialPivLu().solve(Loi))(0, 0);
}

namespace {

double common_delay_margin(const std::function<Eigen::MatrixXcd(double)>& L,
                           const std::vector<double>& w) {
  // Sign of prod (|lambda_i| - 1) changes where one eigenvalue crosses the unit circle; the
  // product does not depend on the order the eigenvalues come in.
  const auto crossing = [&L](double x) {
    double p = 1.0;
    const Eigen::VectorXcd lambda = Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(L(x)).eigenvalues();
    for (Eigen::Index i = 0; i < lambda.size(); ++i) p *= std::abs(lambda[i]) - 1.0;
    return p;
  };
  double margin = std::numeric_limits<double>::infinity();
  for (double wc : sign_changes(crossing, w, values_on(crossing, w))) {
    const Eigen::VectorXcd lambda = Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(L(wc)).eigenvalues();
    Eigen::Index nearest = 0;
    (lambda.cwiseAbs().array() - 1.0).abs().minCoeff(&nearest);
    margin = std::min(margin, lag_to_minus_one(lambda[nearest]) / wc);
  }
  return margin;
}

}  // namespace

ScalarMargins scalar_margins(const std::function<Complex(double)>& l, const FrequencyGrid& grid) {
  if (!(grid.low_radps > 0.0 && grid.high_radps > grid.low_radps && grid.points_per_decade >= 2))
    throw std::invalid_argument("loop analysis: a grid needs 0 < low < high, >= 2 per decade");
  const std::vector<double> w = log_grid(grid.low_radps, grid.high_radps, grid.points_per_decade);
  ScalarMargins m;
  gain_margins(l, grid, w, m);
  phase_and_delay_margins(l, w, m);
  m.sensitivity_peak = peak([&l](double x) { return 1.0 / std::abs(1.0 + l(x)); }, w);
  m.complementary_peak = peak([&l](double x) { return std::abs(l(x) / (1.0 + l(x))); }, w);
  m.disk_margin = 1.0 / peak([&l](double x) { return std::abs(1.0 / (1.0 + l(x)) - 0.5); }, w);
  return m;
}

FrequencyGrid default_grid(const Loop& loop) {
  FrequencyGrid g;
  g.low_radps = 1e-4;
  if (loop.period_s > 0.0) {
    g.high_radps = kPi / loop.period_s, g.real_at_high = true;
    return g;
  }
  const double fastest = std::max({1.0, Eigen::MatrixXd(loop.A).eigenvalues().cwiseAbs().maxCoeff(),
                                   closed_loop_matrix(loop).eigenvalues().cwiseAbs().maxCoeff()});
  g.high_radps = 1e3 * fastest;  // a strictly proper loop rolls off well below this
  return g;
}

LoopMargins loop_margins(const Loop& loop) { return loop_margins(loop, default_grid(loop)); }

LoopMargins loop_margins(const Loop& loop, const FrequencyGrid& grid) {
  const auto L = loop_transfer_function(loop);
  LoopMargins r;
  r.closed_loop_rate = closed_loop_rate(loop);
  r.stable = r.closed_loop_rate < 0.0;
  for (Eigen::Index i = 0; i < loop.B.cols(); ++i)
    r.per_input.push_back(scalar_margins([&L, i](double w) { return loop_at_input(L(w), i); }, grid));
  const std::vector<double> w = log_grid(grid.low_radps, grid.high_radps, grid.points_per_decade);
  const auto sensitivity = [&L](double x) {
    const Eigen::MatrixXcd l = L(x);
    return Eigen::MatrixXcd((Eigen::MatrixXcd::Identity(l.rows(), l.cols()) + l).inverse());
  };
  const auto half = [&](double x) {
    const Eigen::MatrixXcd S = sensitivity(x);
    return Eigen::MatrixXcd(S - 0.5 * Eigen::MatrixXcd::Identity(S.rows(), S.cols()));
  };
  r.sensitivity_peak = peak([&](double x) { return largest_singular_value(sensitivity(x)); }, w);
  r.complementary_peak = peak([&](double x) { return largest_singular_value(L(x) * sensitivity(x)); }, w);
  r.disk_margin = 1.0 / peak([&](double x) { return mu_diagonal(half(x)); }, w);
  for (int k = 0; k < 3; ++k) {  // skew sigma = k - 1: 1 / max mu(S + (sigma - 1)/2 I)
    const double shift = (k - 2) / 2.0;
    const auto skewed = [&](double x) {
      const Eigen::MatrixXcd S = sensitivity(x);
      return mu_diagonal(Eigen::MatrixXcd(S + shift * Eigen::MatrixXcd::Identity(S.rows(), S.cols())));
    };
    r.skewed_disk_margin[k] = k == 1 ? r.disk_margin : 1.0 / peak(skewed, w);
  }
  r.unstructured_disk_margin = 1.0 / peak([&](double x) { return largest_singular_value(half(x)); }, w);
  r.common_delay_margin_s = common_delay_margin(L, w);
  return r;
}

double disk_gain_margin(double a) {
  return a >= 2.0 ? std::numeric_limits<double>::infinity() : (2.0 + a) / (2.0 - a);
}
double disk_phase_margin_rad(double a) { return 2.0 * std::atan(std::min(a, 2.0) / 2.0); }

DiskGuarantee disk_guarantee(double alpha, double sigma) {
  DiskGuarantee g;
  const double inf = std::numeric_limits<double>::infinity();
  if (!(alpha > 0.0)) return g;
  g.gain_lower = std::max(0.0, (2.0 - alpha * (1.0 - sigma)) / (2.0 + alpha * (1.0 + sigma)));
  const double denominator = 2.0 - alpha * (1.0 + sigma);
  g.gain_upper = denominator > 0.0 ? (2.0 + alpha * (1.0 - sigma)) / denominator : inf;
  // e^{j phi} = (2 + alpha (1 - sigma) d) / (2 - alpha (1 + sigma) d) with |d| <= 1 exactly when
  // cos phi >= (4 - alpha^2 (1 + sigma^2)) / (4 + alpha^2 (1 - sigma^2)) (solve for d).
  const double c = (4.0 - alpha * alpha * (1.0 + sigma * sigma)) /
                   (4.0 + alpha * alpha * (1.0 - sigma * sigma));
  g.phase_rad = std::acos(std::clamp(c, -1.0, 1.0));
  return g;
}

double critical_measurement_delay_s(const Loop& loop, double max_delay_s) {
  validate_loop(loop);
  if (!(loop.period_s > 0.0)) throw std::invalid_argument("loop analysis: the loop is not sampled");
  const auto stable_at = [&loop](double d) {
    Loop l = loop;
    l.delay_s = d;
    return closed_loop_rate(l) < 0.0;
  };
  if (!stable_at(loop.delay_s)) return loop.delay_s;
  const double step = loop.period_s / 4.0;
  for (double d = loop.delay_s + step; d <= max_delay_s + 0.5 * step; d += step) {
    if (stable_at(d)) continue;
    double a = d - step, b = d;
    while (b - a > 1e-9 * loop.period_s) {
      const double mid = (a + b) / 2.0;
      (stable_at(mid) ? a : b) = mid;
    }
    return (a + b) / 2.0;
  }
  return std::numeric_limits<double>::infinity();
}

FrequencyResponse frequency_response(const Loop& loop, const FrequencyGrid& grid) {
  const auto L = loop_transfer_function(loop);
  FrequencyResponse r;
  r.omega_radps = log_grid(grid.low_radps, grid.high_radps, grid.points_per_decade);
  for (double w : r.omega_radps) r.L.push_back(L(w));
  return r;
}

}  // namespace twip
