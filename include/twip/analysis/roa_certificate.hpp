#pragma once
/// @file The certified inner estimate of the region of attraction (docs/robustness.md,
/// "The inner estimate"): the largest sublevel set {x : x^T P x <= c} of a quadratic Lyapunov
/// function on which V decreases, proven for the saturated loop u = sat(-K x) on exact's
/// straight-motion subspace x = (s, v, pitch, pitch_rate) by interval branch and bound of a
/// mean-value (Lebourg) form with an interval Jacobian by dual numbers: V' < 0 for the
/// continuous loop, V(x_{k+1}) < V(x_k) for the sampled one (its one-period flow enclosed).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "twip/experiment/run_pipeline.hpp"

namespace twip {

/// The loop to certify: exact with `robot`, u = sat(-K4 x) volts on both motors.
struct CertificateLoop {
  RobotParams robot;
  Eigen::RowVector4d K4 = Eigen::RowVector4d::Zero();  ///< V per (m, m/s, rad, rad/s)
  double saturation_V = 0.0;                           ///< 0 = none
  /// 0: continuous feedback; else the controller samples x every period_s and holds its
  /// voltage (zero-order hold, no delay): the certificate is then for x_{k+1} = F(x_k).
  double sample_period_s = 0.0;
};

/// The loop of a designed run, or InputError (source, key, value) naming why it is not
/// covered: the model must be exact on flat ground; the controller static state feedback on
/// the state (lqr, pp, gains), continuous or sampled with a zero-order hold and no measurement
/// delay or noise (stateful or sensor-reading kinds such as pismc, lqg, lqi, complementary are
/// refused by name), designed at upright rest, with equal
/// gains on both motors for s, v, pitch, pitch_rate (then V_R = V_L on the subspace and the
/// subspace is invariant: straight_motion_gain checks it).
CertificateLoop certificate_loop(const RunSpecification& spec, const DesignedController& d);
/// K's straight-motion row, or nullopt when V_R - V_L is not zero on the subspace (rows differ
/// in the s, v, pitch or pitch_rate columns by more than 1e-9 of max |K_ij|; else their mean).
std::optional<Eigen::RowVector4d> straight_motion_gain(const GainMatrix& K);
/// A ray's direction (canonical state order) in the subspace's coordinates (s, v, pitch,
/// pitch_rate), or nullopt when it has a heading or heading_rate component (outside it).
std::optional<std::array<double, 4>> straight_motion_ray(const State& direction);

/// The outcome of one level's branch and bound.
enum class LevelVerdict { proven, refuted, undecided };
const char* to_string(LevelVerdict v);
struct LevelTest {
  LevelVerdict verdict = LevelVerdict::undecided;
  long boxes = 0;  ///< direction boxes examined
  /// refuted: a state with x^T P x <= c where V'(x) >= 0 (sampled: V(x_1) >= V(x)), in
  /// double arithmetic.
  Eigen::Vector4d counterexample = Eigen::Vector4d::Zero();
};

/// The Lyapunov function V = x^T P x, P from A_cl^T P + P A_cl = -Q, Q = diag(1/scale_i^2)
/// (scale: typical magnitudes of s, v, pitch, pitch_rate), A_cl exact's closed-loop
/// linearization on the subspace (SLICOT SB03MD through lyap()); for a sampled loop
/// M^T P M - P = -Q T with M = Phi - Gamma K its step (dlyap()), the same P as T -> 0.
struct LyapunovCandidate {
  std::array<double, 4> scale{};
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
};
LyapunovCandidate lyapunov_candidate(const CertificateLoop& loop, const std::array<double, 4>& scale);

struct BranchAndBound {
  long max_boxes = 20000;  ///< per level test
  int shells = 16;         ///< radial shells of the mean-value form per direction box
};
/// Proves V' < 0 (sampled: V(x_{k+1}) < V(x_k)) on {0 < x^T P x <= c}, finds a
/// counterexample, or runs out of boxes.
LevelTest test_level(const CertificateLoop& loop, const Eigen::Matrix4d& P, double c,
                     const BranchAndBound& bb);

struct CertifyRequest {
  std::vector<std::array<double, 4>> rays;  ///< directions (s, v, pitch, pitch_rate)
  /// Typical magnitudes for Q; empty = the candidates of default_scales().
  std::vector<std::array<double, 4>> scales;
  std::optional<double> level;  ///< test this level only (with the first scale)
  BranchAndBound bb;
  double level_tolerance = 0.01;  ///< relative, of the bisection on c
};
/// The built-in candidate scalings (docs/robustness.md).
std::vector<std::array<double, 4>> default_scales();

struct CertifiedLevel {
  LyapunovCandidate lyapunov;
  double level = 0.0;                 ///< largest c proven (0: none)
  long boxes_at_level = 0;            ///< boxes of the proof at `level`
  long boxes = 0;                     ///< boxes of all level tests of this candidate
  int level_tests = 0;
  std::vector<double> extents;        ///< per ray: the largest a with V(a d) <= level
  LevelTest rejected;                 ///< the smallest level refused (or the given one)
  double rejected_level = 0.0;
};
struct RoaCertificate {
  std::vector<CertifiedLevel> candidates;
  int best = 0;  ///< index of the candidate with the largest geometric-mean extent
};
/// Every candidate scaling's search, on `jobs` threads (one candidate per thread: the result
/// does not depend on the thread count).
RoaCertificate certify_roa(const CertificateLoop& loop, const CertifyRequest& request, int jobs = 1);

/// The largest a with a^2 d^T P d <= c.
double ray_extent(const Eigen::Matrix4d& P, double c, const std::array<double, 4>& d);

}  // namespace twip
