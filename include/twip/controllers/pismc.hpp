#pragma once
/// @file Proportional-integral sliding mode control (Nawawi et al., (3.2)-(3.7)), in one
/// sign-consistent version.
///
/// With the design model e' = A e + B u and a gain K such that A - B K is Hurwitz
/// (CONVENTIONS: u = -K e; the paper writes +K with A + B K Hurwitz):
///   sigma = C e - z,          z' = C (A - B K) e,  z(0) = 0            (3.2)
///   sigma' = C B (u + K e)    on the nominal model                      (3.6)
///   u = -K e - (C B)^-1 eta^2 sgn(sigma)                                (3.7)
/// so that sigma' = -eta^2 sgn(sigma) (3.4) holds exactly on the nominal linear model and,
/// on sigma = 0, e' = (A - B K) e (3.8). The paper's -(CB)^-1 C f term needs the unknown
/// nonlinearity f and is omitted: the switching term must dominate C f.
/// With boundary_layer phi > 0, sgn(sigma) is replaced by sat(sigma / phi) per component.
/// Anti-windup by back-calculation (docs/control.md, "PISMC anti-windup"): under the supply
/// limit u_max, z' = C (A - B K) e + C B (sat(u) - u), so that with the applied, saturated
/// input the nominal sigma' = C B (u + K e) = -eta^2 sgn(sigma) still holds: sigma cannot
/// grow while the motors saturate, and z follows what the plant did instead of winding up.
#include "twip/controllers/controller.hpp"

namespace twip {

struct PismcDesign {
  StateMatrix A;                         ///< design model, 6x6
  InputMatrix B;                         ///< 6x2
  GainMatrix K;                          ///< 2x6, A - B K Hurwitz
  Eigen::Matrix<double, 2, 6> C;         ///< sliding-surface matrix, C B nonsingular
  double eta = 100.0;                    ///< reaching gain: sigma' = -eta^2 sgn(sigma)
  double boundary_layer = 0.0;           ///< phi >= 0: sat(sigma / phi) instead of sgn; 0 = sgn
  /// Back-calculation anti-windup under ControllerOptions::saturation_V; false = the paper's
  /// z' = C (A - B K) e always (it winds up while the motors saturate).
  bool back_calculation = false;
};

class Pismc final : public Controller {
 public:
  /// Throws std::invalid_argument if C B is singular or eta is not positive and finite.
  Pismc(const PismcDesign& design, ControllerOptions options = {});
  std::string name() const override { return "pismc"; }
  int state_dim() const override { return 2; }
  Input law(double t_s, const State& error, const Eigen::VectorXd& z) const override;
  Eigen::VectorXd state_rate(double t_s, const State& error,
                             const Eigen::VectorXd& z) const override;
  /// sigma = C e - z (2).
  Eigen::Vector2d sliding_variable(const State& error, const Eigen::VectorXd& z) const;
  const PismcDesign& design() const { return design_; }
  /// pismc_compensator(design(), period_s).
  std::optional<LinearPart> linear_part(double period_s) const override;

 private:
  PismcDesign design_;
  Eigen::Matrix<double, 2, 6> integral_gain_;  ///< C (A - B K)
  Eigen::Matrix2d CB_;
  Eigen::Matrix2d CB_inverse_;
};

/// The linear part of PISMC as a dynamic compensator from e, z = the integral state (dim 2):
/// inside the boundary layer phi > 0, sat(sigma/phi) = sigma/phi, so
/// u = -K e - (C B)^-1 (eta^2/phi) (C e - z), z' = C (A - B K) e; sampled with period T > 0,
/// z[k+1] = z[k] + T C (A - B K) e[k] (the runner's explicit Euler update). For phi = 0 the
/// switching term sgn(sigma) has no linearization; its equivalent control on the sliding
/// surface is u = -K e, which is returned (margins of K). (A, B, C B) are the design model's.
LinearCompensator pismc_compensator(const PismcDesign& design, double period_s);

/// The paper's sliding-surface matrix C (Sec. III.B).
Eigen::Matrix<double, 2, 6> paper_sliding_surface();

}  // namespace twip
