// Log-frequency grids, bisection and golden-section refinement (frequency_search.hpp).
#include "frequency_search.hpp"

#include <cmath>

namespace twip::analysis_detail {

std::vector<double> log_grid(double low, double high, int points_per_decade) {
  const double decades = std::log10(high / low);
  const int count = std::max(2, static_cast<int>(std::ceil(decades * points_per_decade)) + 1);
  std::vector<double> w(count);
  for (int i = 0; i < count; ++i) w[i] = low * std::pow(high / low, double(i) / (count - 1));
  w.back() = high;  // exactly, so a sampled loop's last point is its Nyquist frequency
  return w;
}

double bisect_log(const std::function<double(double)>& f, double a, double b) {
  const bool negative_at_a = f(a) < 0.0;
  // 1e-13 relative: far below the ~1e-9 accuracy claimed, above round-off of log/exp.
  for (int i = 0; i < 200 && (b - a) > 1e-13 * b; ++i) {
    const double mid = std::sqrt(a * b);
    ((f(mid) < 0.0) == negative_at_a ? a : b) = mid;
  }
  return std::sqrt(a * b);
}

std::pair<double, double> refined_peak(const std::function<double(double)>& f,
                                       const std::vector<double>& grid,
                                       const std::vector<double>& values) {
  size_t best = 0;
  for (size_t i = 1; i < values.size(); ++i)
    if (values[i] > values[best]) best = i;
  double a = std::log(grid[best > 0 ? best - 1 : 0]);
  double b = std::log(grid[std::min(best + 1, grid.size() - 1)]);
  const auto g = [&f](double x) { return f(std::exp(x)); };
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - ratio * (b - a), d = a + ratio * (b - a), fc = g(c), fd = g(d);
  for (int i = 0; i < 200 && (b - a) > 1e-13; ++i) {
    if (fc > fd) {
      b = d, d = c, fd = fc, c = b - ratio * (b - a), fc = g(c);
    } else {
      a = c, c = d, fc = fd, d = a + ratio * (b - a), fd = g(d);
    }
  }
  // The grid point wins if refinement found nothing larger (a peak at an end of the grid).
  const double x = (a + b) / 2.0, fx = g(x);
  return fx >= values[best] ? std::make_pair(std::exp(x), fx)
                            : std::make_pair(grid[best], values[best]);
}

std::vector<double> sign_changes(const std::function<double(double)>& f,
                                 const std::vector<double>& grid,
                                 const std::vector<double>& values) {
  std::vector<double> roots;
  for (size_t i = 1; i < grid.size(); ++i) {
    const double u = values[i - 1], v = values[i];
    if (!std::isfinite(u) || !std::isfinite(v)) continue;
    if (v == 0.0) roots.push_back(grid[i]);
    else if ((u < 0.0) != (v < 0.0) && u != 0.0) roots.push_back(bisect_log(f, grid[i - 1], grid[i]));
  }
  return roots;
}

}  // namespace twip::analysis_detail
