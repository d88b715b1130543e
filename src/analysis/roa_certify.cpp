// The loop a certificate covers, its Lyapunov candidates, and the search for the largest
// certified level (twip/analysis/roa_certificate.hpp; docs/robustness.md, "The inner estimate").
#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "twip/analysis/region_of_attraction.hpp"
#include "twip/analysis/roa_certificate.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/models/actuator.hpp"
#include "twip/models/exact_model.hpp"

namespace twip {

std::optional<Eigen::RowVector4d> straight_motion_gain(const GainMatrix& K) {
  const Eigen::RowVector4d right = K.row(0).head<4>(), left = K.row(1).head<4>();
  // Equal within the design's rounding: twip's LQR rows come out of SLICOT's Riccati solver
  // equal to ~1e-11 relative (paper robot: 1.8e-9 V/m of 170 V/m), so the certificate is for
  // their mean; a gain asymmetric by design (> 1e-9 relative) is refused.
  if ((right - left).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, K.cwiseAbs().maxCoeff()))
    return std::nullopt;
  return Eigen::RowVector4d(0.5 * (right + left));
}

namespace {

void require_covered_controller(const RunSpecification& spec, const DesignedController& d) {
  const std::string& source = spec.site.source;
  const ControllerSpec& c = spec.controller;
  const Measurement& m = spec.scenario.scenario.measurement;
  if (m.delay_s != 0.0)
    throw input_error(source, "measurement delay", format_number(m.delay_s),
                      "the certificate's sampled loop holds the state sampled at t_k without delay");
  if (m.active())
    throw input_error(source, "measurement noise", "set",
                      "the certificate is about the noise-free loop");
  if (d.trim || !c.options.reference.points.empty())
    throw input_error(source, "design point / reference", c.label,
                      "the certificate is about upright rest: no trim, no reference");
  ControllerSpec as_run;
  const auto built = build_run_controller(c, d, as_run, source);
  // Why not, from what the kind builds (not from a list of kind names).
  const std::string kinds =
      "the certificate covers static state feedback (lqr, pp, gains), continuous or sampled";
  if (built->sensors() != nullptr)
    throw input_error(source, "controller", c.type,
                      "reads sensors through an estimator (noisy by default: that loop never "
                      "settles to a point, so no V decreases to 0), and the estimator's states "
                      "are not in the proof: " + kinds);
  if (built->state_dim() != 0)
    throw input_error(source, "controller", c.type,
                      "has a state of its own (an integrator, a sliding surface's integral) "
                      "that the proof does not carry: " + kinds);
  if (dynamic_cast<const StateFeedback*>(built.get()) == nullptr)
    throw input_error(source, "controller", c.type, "not static state feedback: " + kinds);
}

}  // namespace

std::optional<std::array<double, 4>> straight_motion_ray(const State& d) {
  if (d[kHeading] != 0.0 || d[kHeadingRate] != 0.0) return std::nullopt;
  return std::array<double, 4>{d[kS], d[kV], d[kPitch], d[kPitchRate]};
}

CertificateLoop certificate_loop(const RunSpecification& spec, const DesignedController& d) {
  const std::string& source = spec.site.source;
  if (spec.model != "exact")
    throw input_error(source, "model", spec.model,
                      "the certificate is computed on exact's closed-form equations: use exact");
  if (spec.scenario.scenario.ground_slope_rad != 0.0)
    throw input_error(source, "slope", format_number(spec.scenario.scenario.ground_slope_rad),
                      "the certificate is about upright rest on flat ground");
  // exact_planar.hpp writes the gear and the friction; a driver limit, dead band or the gear's
  // play would be silently left out of the proof.
  if (const char* key = first_unlinearized_actuator_key_set(spec.robot))
    throw input_error(source, key, format_number(spec.robot.*find_robot_param(key)->member),
                      "the certificate's equations have the gear and the friction, not the "
                      "driver's limits or the play (docs/actuator.md); use the default with it");
  require_covered_controller(spec, d);
  const auto K4 = straight_motion_gain(d.K);
  if (!K4)
    throw input_error(source, "controller", spec.controller.label,
                      "the gains of V_R and V_L differ in s, v, pitch or pitch_rate: straight "
                      "motion is not invariant, the 4-state certificate does not apply");
  // The proof is on the straight-motion subspace; it is a region of attraction of the whole
  // loop only if the subspace attracts: the heading loop must be stable too (at 30 ms twip's
  // default LQR keeps pitch stable and loses heading, and the certificate alone would pass).
  const double T = spec.controller.options.sample_period_s;
  const LinearModel lin = ExactDynamics{spec.robot}.linearization();
  const double rate = closed_loop_rate(lin.A, lin.B, d.K, T);
  if (!(rate < 0.0))
    throw input_error(source, "controller", spec.controller.label,
                      "the linearized loop at upright rest is not stable (slowest rate " +
                          format_number(rate) + " 1/s" +
                          (T > 0.0 ? " at control_dt " + format_number(T) + " s" : "") +
                          "): there is no region of attraction to certify");
  return {spec.robot, *K4, spec.controller.options.saturation_V, T};
}

LyapunovCandidate lyapunov_candidate(const CertificateLoop& loop, const std::array<double, 4>& scale) {
  const LinearModel lin = ExactDynamics{loop.robot}.linearization();
  const Eigen::Vector4d B4 = lin.B.topRows<4>() * Eigen::Vector2d::Ones();  // V_R = V_L = u
  const Eigen::Matrix4d A4 = lin.A.topLeftCorner<4, 4>();
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 4; ++i) Q(i, i) = 1.0 / (scale[i] * scale[i]);
  const double T = loop.sample_period_s;
  LyapunovResult r;
  if (T > 0.0) {  // the step's Stein equation with Q T: V's decrease per period ~ T V'
    const Discretization d = discretize_zoh(A4, B4, T);
    r = dlyap(d.Phi - d.Gamma * loop.K4, Q * T);
  } else {
    r = lyap(A4 - B4 * loop.K4, Q);
  }
  if (!r.positive_definite)
    throw InputError(std::string("the ") + (T > 0.0 ? "sampled" : "closed") +
                     " loop is not stable at upright rest: no Lyapunov function");
  LyapunovCandidate c;
  c.scale = scale;
  c.P = r.P;
  return c;
}

std::vector<std::array<double, 4>> default_scales() {
  // Typical magnitudes of (s m, v m/s, pitch rad, pitch_rate rad/s): Q = I, and scalings of
  // the size the states reach in a recovery from about 0.1 rad (docs/robustness.md: on the
  // paper robot's LQR at 12 V these gave the largest extents of the ones tried).
  return {{1.0, 1.0, 1.0, 1.0}, {0.3, 0.3, 0.1, 1.0}, {0.1, 0.3, 0.1, 1.0}, {0.3, 0.3, 0.2, 1.0}};
}

double ray_extent(const Eigen::Matrix4d& P, double c, const std::array<double, 4>& d) {
  const Eigen::Vector4d x(d[0], d[1], d[2], d[3]);
  return std::sqrt(c / x.dot(P * x));
}

namespace {

/// One level's branch and bound, counted into r: the largest proven and smallest refused.
bool level_proven(const CertificateLoop& loop, CertifiedLevel& r, double c, const BranchAndBound& bb) {
  const LevelTest t = test_level(loop, r.lyapunov.P, c, bb);
  r.boxes += t.boxes;
  ++r.level_tests;
  if (t.verdict == LevelVerdict::proven) {
    if (c > r.level) r.level = c, r.boxes_at_level = t.boxes;
    return true;
  }
  if (r.rejected_level == 0.0 || c < r.rejected_level) r.rejected = t, r.rejected_level = c;
  return false;
}

/// The first level tried: the ellipse touching the saturation |K4 x| = U (inside it the loop
/// is unsaturated), or without a saturation the one reaching 0.01 rad of pitch.
double starting_level(const CertificateLoop& loop, const Eigen::Matrix4d& P) {
  if (loop.saturation_V > 0.0)
    return loop.saturation_V * loop.saturation_V / loop.K4.dot(P.ldlt().solve(loop.K4.transpose()));
  return 1e-4 * P(2, 2);
}

CertifiedLevel certify_candidate(const CertificateLoop& loop, const std::array<double, 4>& scale,
                                 const CertifyRequest& request) {
  CertifiedLevel r;
  r.lyapunov = lyapunov_candidate(loop, scale);
  const auto proven = [&](double c) { return level_proven(loop, r, c, request.bb); };
  if (request.level) {
    proven(*request.level);
  } else {
    double lo = 0.0, hi = 0.0, c = starting_level(loop, r.lyapunov.P);
    const bool start_proven = proven(c);
    (start_proven ? lo : hi) = c;
    for (int k = 0; k < 40 && (lo == 0.0 || hi == 0.0); ++k) {  // bracket by factors of 4
      c = start_proven ? 4.0 * c : 0.25 * c;
      (proven(c) ? lo : hi) = c;
    }
    while (lo > 0.0 && hi > 0.0 && hi > lo * (1.0 + request.level_tolerance)) {
      const double mid = std::sqrt(lo * hi);  // bisection in log c
      (proven(mid) ? lo : hi) = mid;
    }
  }
  for (const auto& d : request.rays) r.extents.push_back(ray_extent(r.lyapunov.P, r.level, d));
  return r;
}

double geometric_mean_extent(const CertifiedLevel& c) {
  double log_sum = 0.0;
  for (const double e : c.extents) log_sum += std::log(std::max(e, 1e-300));
  return c.extents.empty() ? c.level : std::exp(log_sum / c.extents.size());
}

}  // namespace

RoaCertificate certify_roa(const CertificateLoop& loop, const CertifyRequest& request, int jobs) {
  std::vector<std::array<double, 4>> scales = request.scales.empty() ? default_scales() : request.scales;
  if (request.level) scales.resize(1);
  for (const auto& s : scales)
    for (const double v : s)
      if (!(std::isfinite(v) && v > 0.0))
        throw InputError("certificate: scale: " + format_number(v) + ": must be a finite number > 0");
  RoaCertificate out;
  out.candidates.resize(scales.size());
  parallel_indices(static_cast<long>(scales.size()), jobs, [&](long k) {
    out.candidates[k] = certify_candidate(loop, scales[k], request);
  });
  for (size_t k = 1; k < out.candidates.size(); ++k)
    if (geometric_mean_extent(out.candidates[k]) > geometric_mean_extent(out.candidates[out.best]))
      out.best = static_cast<int>(k);
  return out;
}

}  // namespace twip
