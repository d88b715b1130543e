#pragma once
// Root and peak refinement on a log-frequency axis, shared by the margin computations.
#include <functional>
#include <vector>

namespace twip::analysis_detail {

/// Log-spaced points on [low, high] (both included), points_per_decade per decade.
std::vector<double> log_grid(double low, double high, int points_per_decade);

/// A root of f between a and b (f(a), f(b) of opposite signs) by bisection in log w, to
/// relative width 1e-13.
double bisect_log(const std::function<double(double)>& f, double a, double b);

/// The maximum of f on the grid, refined by golden section in log w on the neighbouring
/// interval; returns (w, f(w)).
std::pair<double, double> refined_peak(const std::function<double(double)>& f,
                                       const std::vector<double>& grid,
                                       const std::vector<double>& values);

/// The refined roots of f between consecutive grid points where its sign changes (f's values
/// on the grid given).
std::vector<double> sign_changes(const std::function<double(double)>& f,
                                 const std::vector<double>& grid,
                                 const std::vector<double>& values);

}  // namespace twip::analysis_detail
