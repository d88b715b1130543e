// The one pass/fail bisection (twip/experiment/bisect.hpp).
#include "twip/experiment/bisect.hpp"

#include <cmath>

namespace twip {

BisectionBracket bisect_bracket(double ok, double failed, double relative_tolerance,
                                int max_midpoints, const std::function<bool(double)>& passes) {
  BisectionBracket b;
  b.largest_ok = ok;
  b.smallest_failed = failed;
  while (b.midpoints < max_midpoints) {
    if (std::abs(b.smallest_failed - b.largest_ok) <=
        relative_tolerance * std::abs(b.smallest_failed)) {
      b.converged = true;
      break;
    }
    const double mid = 0.5 * (b.largest_ok + b.smallest_failed);
    ++b.midpoints;
    (passes(mid) ? b.largest_ok : b.smallest_failed) = mid;
  }
  return b;
}

}  // namespace twip
