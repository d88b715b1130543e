#pragma once
/// @file The one bisection of a pass/fail boundary: the runner's bisection.csv searches
/// (run_worker.cpp) and the region-of-attraction rays (roa_outer.cpp) both call it.
#include <functional>

namespace twip {

/// The bracket a bisection ends with: passes(largest_ok) and !passes(smallest_failed).
struct BisectionBracket {
  double largest_ok = 0.0;
  double smallest_failed = 0.0;
  int midpoints = 0;       ///< calls of `passes` made by the bisection
  bool converged = false;  ///< false: max_midpoints reached first
};

/// Bisects [ok, failed] (the caller has seen passes(ok) and !passes(failed); ok < failed or
/// ok > failed) until |failed - ok| <= relative_tolerance * |failed|, or `max_midpoints`
/// midpoints were tried.
BisectionBracket bisect_bracket(double ok, double failed, double relative_tolerance,
                                int max_midpoints, const std::function<bool(double)>& passes);

}  // namespace twip
