#pragma once
// The brute-force grid check of a two-parameter robust margin, shared by the static-feedback
// and the dynamic-controller tests (test_robust_stability.cpp, test_robust_dynamic.cpp).
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <complex>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "twip/analysis/robust_stability.hpp"
#include "twip/experiment/bisect.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/models/robot_params.hpp"

namespace twip::testing {

/// The paper robot's box `vary` under `spec` designed on it, as `twip robustness` builds the
/// loop (the run controller's linear part; static feedback becomes K), at the spec's period.
inline RobustRequest controller_request(const ControllerSpec& spec, const std::string& vary) {
  RobustRequest r;
  r.nominal = paper_robot_params();
  r.ranges = parse_parameter_ranges(vary, r.nominal, "test", "--vary");
  const DesignedController d =
      design_controller(spec, "exact", r.nominal, {}, 0.0, std::nullopt, {"test", "about"});
  ControllerSpec as_run;
  set_controller(r, build_run_controller(spec, d, as_run, "test"), "test", "controller");
  r.sample_period_s = spec.options.sample_period_s;
  return r;
}

/// Every point of an (n + 1) x (n + 1) grid over the box scaled by the certified lower bound
/// is stable (rate < 0); scanning each grid direction in steps of 1 % of the upper bound
/// finds no unstable point below 0.99 times the upper bound (the step's resolution).
inline void expect_bounds_agree_with_grid(const RobustRequest& r, const RobustMargin& m, int n,
                                          const std::function<double(const RobotParams&)>& rate) {
  ASSERT_FALSE(m.max_scale_reached);
  ASSERT_TRUE(m.lower_certified);
  EXPECT_LE(m.upper - m.lower, 0.01 * m.upper);
  EXPECT_GE(m.rate_at_point, 0.0);
  double smallest_unstable_scale = INFINITY;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const std::vector<double> w{-1.0 + 2.0 * i / n, -1.0 + 2.0 * j / n};
      EXPECT_LT(rate(robot_at(r, w, m.lower)), 0.0) << w[0] << " " << w[1];
      for (double k = m.lower; k <= 1.5 * m.upper; k += 0.01 * m.upper)
        if (rate(robot_at(r, w, k)) >= 0.0) {
          smallest_unstable_scale =
              std::min(smallest_unstable_scale, k * std::max(std::abs(w[0]), std::abs(w[1])));
          break;
        }
    }
  EXPECT_GE(smallest_unstable_scale, m.upper * 0.99);
}

/// The box com_height = 0.07..0.57 (0.07 + 0.5 k at scale k): the upper bound equals a
/// bisection of `stable` along it, to 1e-5 relative (the search bisects to 1e-6 relative; the
/// bracket here to 1e-8).
inline void expect_upper_is_com_height_bisection(
    const RobustMargin& m, const std::function<bool(const RobotParams&)>& stable_at,
    const RobotParams& nominal) {
  ASSERT_FALSE(m.max_scale_reached);
  auto stable = [&](double h) {
    RobotParams p = nominal;
    p.com_height = h;
    return stable_at(p);
  };
  const double end = 0.07 + 0.5 * m.upper * 1.001;
  ASSERT_TRUE(stable(0.07));
  ASSERT_FALSE(stable(end));
  const BisectionBracket b = bisect_bracket(0.07, end, 1e-8, 80, stable);
  EXPECT_NEAR(0.07 + 0.5 * m.upper, b.smallest_failed, 1e-5 * b.smallest_failed);
}

/// Each eigenvalue is a root of c[0] + c[1] s + ...: |c(lambda)| <= 1e-9 of sum |c_j| |lambda|^j
/// (Horner's rounding, relative to the terms' size).
inline void expect_roots(const std::vector<double>& c, const Eigen::VectorXcd& eig) {
  for (Eigen::Index i = 0; i < eig.size(); ++i) {
    std::complex<double> value = 0.0, scale = 0.0;
    for (size_t j = c.size(); j-- > 0;)
      value = value * eig[i] + c[j], scale = scale * std::abs(eig[i]) + std::abs(c[j]);
    EXPECT_LE(std::abs(value), 1e-9 * std::abs(scale)) << eig[i];
  }
}

}  // namespace twip::testing
