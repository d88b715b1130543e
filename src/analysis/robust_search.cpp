// The two bounds of the robust stability margin (twip/analysis/robust_stability.hpp): the
// destabilising point by search over the box's vertices and faces, the proof by interval
// branch and bound on the characteristic polynomial's Routh array.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "interval_dual.hpp"
#include "robust_continuous.hpp"
#include "robust_polynomial.hpp"
#include "robust_sampled.hpp"
#include "twip/analysis/robust_stability.hpp"
#include "twip/models/actuator.hpp"
#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/bisect.hpp"
#include "twip/format.hpp"

namespace twip {
namespace {

using interval::Interval;
using Coords = std::vector<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNarrowestBox = 1e-10;  ///< in box coordinates w (the box is [-1, 1]^n)

double inf_norm(const Coords& w) {
  double n = 0.0;
  for (const double x : w) n = std::max(n, std::abs(x));
  return n;
}

/// The largest scale keeping every varied parameter > 0, capped at max_scale.
double scale_limit(const RobustRequest& r) {
  double limit = r.max_scale;
  for (const ParameterRange& p : r.ranges)
    if (p.minus > 0)
      limit =
          std::min(limit, (1.0 - 1e-9) * (r.nominal.*(find_robot_param(p.key)->member)) / p.minus);
  return limit;
}

/// The scale of the first unstable point along box direction w (rate >= 0), or +inf when none
/// below `limit`: 16 even steps, then bisection to 1e-6 relative; the unstable end is returned.
double critical_scale(const RobustRequest& r, const Coords& w, double limit) {
  auto stable = [&](double k) { return loop_rate_at(r, robot_at(r, w, k)) < 0.0; };
  constexpr int kSteps = 16;
  double ok = 0.0;
  for (int i = 1; i <= kSteps; ++i) {
    const double k = limit * i / kSteps;
    if (!stable(k)) return bisect_bracket(ok, k, 1e-6, 60, stable).smallest_failed;
    ok = k;
  }
  return kInf;
}

struct Found {
  double scale = kInf;  ///< the point's scale: critical scale times ||w||_inf
  Coords w;             ///< the direction; the point is robot_at(w, scale / ||w||_inf)
};

void consider(const RobustRequest& r, const Coords& w, double limit, Found& best) {
  const double n = inf_norm(w);
  if (n == 0.0) return;
  const double s = critical_scale(r, w, limit) * n;
  if (s < best.scale) best = {s, w};
}

/// Every vertex of the box, then coordinate descent on the faces around the best one.
Found destabilising_point(const RobustRequest& r, double limit) {
  const size_t n = r.ranges.size();
  Found best;
  for (unsigned long v = 0; v < (1UL << n); ++v) {
    Coords w(n);
    for (size_t i = 0; i < n; ++i) w[i] = (v >> i) & 1 ? 1.0 : -1.0;
    consider(r, w, limit, best);
  }
  if (!std::isfinite(best.scale)) return best;
  for (double step = 0.5; step >= 1.0 / 64; step /= 2)
    for (bool improved = true; improved;) {
      improved = false;
      for (size_t i = 0; i < n; ++i)
        for (const double sign : {-1.0, 1.0}) {
          Coords w = best.w;
          w[i] = std::clamp(w[i] + sign * step, -1.0, 1.0);
          const double before = best.scale;
          consider(r, w, limit, best);
          improved = improved || best.scale < before;
        }
    }
  return best;
}

/// The enclosure of parameter i over box coordinates [lo, hi] at scale k, widened by 1e-14
/// relative (above the few ulps of k * deviation * w + p0).
Interval parameter_interval(const RobustRequest& r, size_t i, double lo, double hi, double k) {
  const ParameterRange& p = r.ranges[i];
  const double p0 = r.nominal.*(find_robot_param(p.key)->member);
  const double a = p0 + k * (lo >= 0 ? p.plus : p.minus) * lo,
               b = p0 + k * (hi >= 0 ? p.plus : p.minus) * hi;
  return {a - 1e-14 * std::abs(a), b + 1e-14 * std::abs(b)};
}

/// The slowest rate on the closed form (equal to the model's linearization, tested), without
/// building a plant: the branch and bound's centre check.
double closed_form_rate(const RobustRequest& r, const RobotParams& p) {
  return loop_rate_of(r, exact_upright_linearization(p), p);
}

/// The loop the proof encloses: continuous (the characteristic polynomial) or sampled (the
/// step matrix: robust_sampled.hpp), fixed over the box.
struct Enclosed {
  const RobustRequest& request;
  std::optional<robust::SampledController> sampled;  ///< set for sample_period_s > 0
};

/// Every point of the sub-box provably stable. Continuous: the Routh test (Kharitonov) on the
/// enclosure of the characteristic polynomial, of degree 6 (static feedback) or 6 + nz (a
/// compensator with a state, reading the state). Sampled: the Stein test on the enclosure of
/// the loop's step matrix.
/// `split`: the parameter to split when not proven (the one widening the enclosure most).
bool proven_stable(const Enclosed& e, const Coords& lo, const Coords& hi, double k,
                   std::optional<size_t>& split) {
  const RobustRequest& r = e.request;
  std::vector<Interval> box;
  for (size_t i = 0; i < r.ranges.size(); ++i)
    box.push_back(parameter_interval(r, i, lo[i], hi[i], k));
  try {
    if (e.sampled) {  // its own parameter enclosures: the box's, and the box's derivatives
      const robust::SampledProof proof = robust::sampled_loop_proven_stable(r, *e.sampled, box);
      split = proof.split;
      return proof.proven;
    }
    if (r.controller) {
      const std::optional<LinearPart> part = r.controller->linear_part(0.0);
      if (!part || part->sensors) return false;  // only loops that read the state are enclosed
    }
    return robust::kharitonov_stable(robust::loop_polynomial(r, box, split));
  } catch (const std::domain_error&) {
    return false;  // a divisor interval held 0: not proven here, split further
  }
}

struct Proof {
  bool proven = false;
  long boxes = 0;
  Found counterexample;  ///< set when a sub-box's centre is unstable
};

/// Branch and bound over w in [-1, 1]^n at scale k (depth first, split at the widest side).
Proof prove_box(const Enclosed& e, double k) {
  const RobustRequest& r = e.request;
  const size_t n = r.ranges.size();
  std::vector<std::pair<Coords, Coords>> stack{{Coords(n, -1.0), Coords(n, 1.0)}};
  Proof proof;
  while (!stack.empty()) {
    if (++proof.boxes > r.max_boxes) return proof;
    auto [lo, hi] = stack.back();
    stack.pop_back();
    std::optional<size_t> split;
    if (proven_stable(e, lo, hi, k, split)) continue;
    Coords mid(n);
    for (size_t i = 0; i < n; ++i) mid[i] = 0.5 * (lo[i] + hi[i]);
    if (closed_form_rate(r, robot_at(r, mid, k)) >= 0.0) {
      proof.counterexample = {k * inf_norm(mid), mid};
      return proof;
    }
    size_t widest = 0;
    for (size_t i = 1; i < n; ++i)
      if (hi[i] - lo[i] > hi[widest] - lo[widest]) widest = i;
    const size_t side = split.value_or(widest);
    // A stable sub-box this narrow that is still not proven is limited by the enclosure's
    // rounding, not its width (a loop whose margin vanishes there, as the sampled loop's at
    // com_height -> 0): splitting further would only spend the budget; this scale is given up.
    if (hi[side] - lo[side] < kNarrowestBox) return proof;
    Coords upper_lo = lo, lower_hi = hi;
    upper_lo[side] = lower_hi[side] = mid[side];
    stack.push_back({lo, lower_hi});
    stack.push_back({upper_lo, hi});
  }
  proof.proven = true;
  return proof;
}

void report_point(const RobustRequest& r, const Found& f, RobustMargin& m) {
  m.upper = f.scale;
  const RobotParams p = robot_at(r, f.w, f.scale / inf_norm(f.w));
  m.point.clear();
  for (const ParameterRange& range : r.ranges)
    m.point.push_back(p.*(find_robot_param(range.key)->member));
  m.rate_at_point = loop_rate_at(r, p);
}

/// Lower bounds tried at these gaps below the upper bound, the request's first.
bool certify_below(const Enclosed& e, Found& upper, RobustMargin& m) {
  const RobustRequest& r = e.request;
  const double gaps[] = {0.9 * r.relative_gap, 0.02, 0.05, 0.1, 0.25, 0.5};
  for (size_t g = 0; g < std::size(gaps);) {
    if (gaps[g] < 0.9 * r.relative_gap && g > 0) {
      ++g;
      continue;
    }
    const double k = upper.scale * (1.0 - gaps[g]);
    const Proof proof = prove_box(e, k);
    if (proof.proven) {
      m.lower = k, m.lower_certified = true, m.boxes = proof.boxes;
      return true;
    }
    if (!std::isfinite(proof.counterexample.scale)) {
      ++g;
      continue;
    }  // budget spent
    // A point of the box inside: the upper bound falls to its direction's critical scale.
    Found sharper;
    consider(r, proof.counterexample.w, k / inf_norm(proof.counterexample.w), sharper);
    upper = std::isfinite(sharper.scale) && sharper.scale < proof.counterexample.scale
                ? sharper
                : proof.counterexample;
    report_point(r, upper, m);
  }
  return false;
}

}  // namespace

RobustMargin robust_margin(const RobustRequest& r) {
  if (r.ranges.empty()) throw std::invalid_argument("robust_margin: no parameter varies");
  if (r.ranges.size() > 12)
    throw std::invalid_argument("robust_margin: at most 12 parameters (2^n vertices)");
  if (!has_loop(r))
    throw std::invalid_argument("robust_margin: the controller has no linear part for this period");
  // The interval polynomial has the gear and the friction's slopes at rest
  // (robust_polynomial.hpp); a driver limit, dead band or play the linearization leaves out.
  if (const char* key = first_unlinearized_actuator_key_set(r.nominal))
    throw input_error("robustness", key, format_number(r.nominal.*find_robot_param(key)->member),
                      "the linearized loop takes it as inactive (docs/actuator.md), so its margin "
                      "would not be this robot's; use the default with it");
  if (loop_rate_at(r, r.nominal) >= 0.0)
    throw InputError("robustness: the loop is unstable at the nominal robot: no margin");
  RobustMargin m;
  m.scale_limit = scale_limit(r);
  Found upper = destabilising_point(r, m.scale_limit);
  if (!std::isfinite(upper.scale)) {
    m.max_scale_reached = true;
    m.upper = m.scale_limit;
    upper = {m.scale_limit / (1.0 - 0.9 * r.relative_gap), Coords(r.ranges.size(), 1.0)};
  } else {
    report_point(r, upper, m);
  }
  Enclosed enclosed{r, std::nullopt};
  if (r.sample_period_s > 0.0) {
    enclosed.sampled = robust::sampled_controller(r);
  } else if (r.controller) {  // continuous: enclosed only when it reads the state (pismc, lqi)
    const std::optional<LinearPart> part = r.controller->linear_part(0.0);
    if (!part || part->sensors) return m;
  }
  certify_below(enclosed, upper, m);
  if (m.max_scale_reached && m.lower > m.scale_limit) m.lower = m.scale_limit;
  return m;
}

namespace robust {

// The continuous proof's enclosure (robust_continuous.hpp).
PolyN<Interval> loop_polynomial(const RobustRequest& r, const std::vector<Interval>& box,
                                std::optional<size_t>& split) {
  std::optional<LinearCompensator> compensator;  // the controller's, fixed over the box
  if (r.controller) compensator = r.controller->linear_part(0.0)->compensator;
  const auto polynomial = [&](const auto& p) {
    using T = typename std::decay_t<decltype(p.Mp)>;
    const UprightEquations<T> eq = upright_equations(p);
    if (!compensator) {
      const Poly<T> c = characteristic_polynomial(eq, r.K);
      return PolyN<T>(c.begin(), c.end());
    }
    const LinearCompensator& c = *compensator;
    return closed_loop_polynomial(eq, c.A, c.B, c.C, c.D);
  };
  const auto count = static_cast<int>(box.size());
  const interval::MeanValuePoints at = interval::mean_value_points(box);
  PolyN<Interval> c = polynomial(params_with(r, at.centre));
  const PolyN<interval::Dual> slopes = polynomial(params_with(r, at.over_box));
  std::vector<double> widening(count, 0.0);
  if (c.size() != slopes.size()) {  // a structural zero at the centre only: the plain form
    c.assign(slopes.size(), Interval(0.0));
    for (size_t k = 0; k < slopes.size(); ++k) c[k] = slopes[k].v;
    return c;
  }
  for (size_t k = 0; k < c.size(); ++k) {
    const double size = std::max(interval::magnitude(slopes[k].v), 1e-300);
    for (int i = 0; i < count; ++i) {
      const Interval term = slopes[k].d[i] * (box[i] - at.centre[i]);
      c[k] += term;
      widening[i] += term.width() / size;
    }
    c[k] = {std::max(c[k].lo, slopes[k].v.lo), std::min(c[k].hi, slopes[k].v.hi)};
    if (c[k].lo > c[k].hi) c[k] = slopes[k].v;  // both enclose c(p): only rounding gets here
  }
  split = static_cast<size_t>(std::max_element(widening.begin(), widening.end()) - widening.begin());
  return c;
}

}  // namespace robust

}  // namespace twip
