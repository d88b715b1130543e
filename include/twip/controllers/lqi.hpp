#pragma once
/// @file LQI: LQR on the state augmented with the position integral xi = int (s - s_ref) dt,
/// with conditional-integration anti-windup under the supply limit.
///
/// input:  tracking error e = y - reference(t) (canonical), z = [xi] (m s)
/// output: u = -K e - k_i xi (V), saturated; xi' = e_s unless the anti-windup holds it
/// Anti-windup (conditional integration, docs/estimation.md): while a motor's unsaturated
/// command is beyond the limit and integrating would push it further out (the sign of
/// -k_i,j e_s equals that of u_j), xi is held. A constant disturbance (slope, chassis torque)
/// is then rejected with zero steady-state s error, and a saturated start does not wind up.
#include <string>

#include "twip/controllers/controller.hpp"

namespace twip {

/// The LQI gain of the augmented pair ([A 0; e_s^T 0], [B; 0]) with weights diag(Q, q_i), R.
struct LqiGain {
  GainMatrix K;                          ///< on the tracking error (2 x 6), V per state unit
  Eigen::Vector2d integral_gain;         ///< k_i on xi, V / (m s)
};
/// (continuous linearization, Q (6), q_i (1/(m s)^2), R (2 x 2)) => the gain, by lqr().
LqiGain lqi_gain(const LinearModel& model, const Eigen::Matrix<double, 6, 6>& Q,
                 double integral_weight, const Eigen::Matrix2d& R);

/// The conditional-integration rate of xi (docs/estimation.md): e_s (m), unless some motor's
/// unsaturated command u (V) is at or beyond `limit_V` and integrating would push it further
/// (the sign of -k_i,j e_s equals that of u_j): then 0. limit_V = 0 (no supply limit): e_s.
/// Shared by Lqi and the LQG's integral action (twip/estimation/lqg.hpp).
double conditional_integration_rate(double error_s, const Input& unsaturated_V,
                                    const Eigen::Vector2d& integral_gain, double limit_V);

class Lqi final : public Controller {
 public:
  /// anti_windup false: plain integration (to show windup).
  Lqi(std::string label, LqiGain gain, bool anti_windup, ControllerOptions options);
  std::string name() const override { return label_; }
  int state_dim() const override { return 1; }
  Input law(double t_s, const State& error, const Eigen::VectorXd& z) const override;
  Eigen::VectorXd state_rate(double t_s, const State& error,
                             const Eigen::VectorXd& z) const override;
  const LqiGain& gain() const { return gain_; }
  /// u = -K e - k_i xi with its integrator (continuous, or the Euler step of period T).
  std::optional<LinearPart> linear_part(double period_s) const override;

 private:
  std::string label_;
  LqiGain gain_;
  bool anti_windup_;
};

}  // namespace twip
