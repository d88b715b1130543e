#pragma once
// The continuous loop's characteristic polynomial enclosed over a box of parameters, in
// mean-value form (robust_search.cpp, the continuous proof; docs/robustness.md).
#include <optional>
#include <vector>

#include "interval.hpp"
#include "robust_polynomial.hpp"
#include "twip/analysis/robust_stability.hpp"

namespace twip::robust {

/// c[0] + c[1] s + ... of det(mass) det(s I - A_cl) for every robot with the request's varied
/// parameters in `box` (ranges' order): static feedback K (degree 6) or the request's
/// controller reading the state (6 + nz). The mean-value form
///   c(p) in c(m) + sum_i (p_i - m_i) [dc/dp_i over the box],  m the box's midpoint,
/// (derivatives by interval forward differentiation) intersected with the plain interval
/// evaluation: its overestimation is second order in the box's width, the plain one's first.
/// `split`: the parameter whose term widens the coefficients most, relative to their size.
/// May throw std::domain_error (an interval divisor holding 0).
PolyN<interval::Interval> loop_polynomial(const RobustRequest& r,
                                          const std::vector<interval::Interval>& box,
                                          std::optional<size_t>& split);

}  // namespace twip::robust
