#pragma once
/// @file LQG: a state-feedback gain K on the steady-state Kalman filter of the sampled
/// linearization, reading an IMU and wheel encoders (twip/estimation/sensors.hpp).
///
/// input:  readings m_k (Readings) at control instant t_k = k T, taken under u_{k-1}
/// output: u_k = -K (x_k|k - reference(t_k)) [- k_i xi_k], saturated;
///         z = [x_k+1|k (6), u_k (2)] [, xi_k+1 (1) with integral action]
/// The filter (docs/estimation.md): with the rows of SensorLinearization,
///   x_k|k   = x_k|k-1 + M (m_k - C x_k|k-1 - D u_{k-1})
///   x_k+1|k = Phi x_k|k + Gamma u_k
/// so on the linear model the closed loop has the LQR poles eig(Phi - Gamma K), the
/// estimator poles eig(Phi - L C) and two zeros (the stored u_{k-1}): the separation principle.
/// With integral action (LqgDesign::integral, the LQI gain of twip/controllers/lqi.hpp) the
/// controller also integrates the estimate's position error, xi_k+1 = xi_k + T (s_k|k - s_ref)
/// (conditional integration under saturation as Lqi), and the LQR poles become those of the
/// sampled augmented loop [Phi 0; T e_s^T 1] - [Gamma; 0] [K k_i].
#include <optional>
#include <string>

#include "twip/controllers/controller.hpp"
#include "twip/design/control_design.hpp"
#include "twip/estimation/periodic_kalman.hpp"
#include "twip/estimation/sensor_timing.hpp"
#include "twip/estimation/sensors.hpp"

namespace twip {

/// The robot geometry an estimator needs (its own nominal values), m and m/s^2.
struct EstimatorGeometry {
  double wheel_radius_m = 0.051;
  double wheel_track_m = 0.2;
  double gravity_mps2 = 9.81;
};

/// Process noise of the filter's model, per sample: W = process_noise_V^2 Gamma Gamma^T (a
/// random voltage-equivalent disturbance on each motor) + diag(state_noise^2) (in the state's
/// units, canonical order).
struct ProcessNoise {
  double input_V = 0.5;
  State state = State::Constant(1e-6);
  /// Std of the state before the first reading (prior P0 = diag(prior^2) about x = 0), in the
  /// state's units: a robot released within ~0.3 rad of upright, slowly moving.
  State prior = (State() << 0.1, 0.1, 0.3, 1.0, 0.3, 1.0).finished();
};

/// Integral action on the estimate's position error (LQG-I): the LQI gain's k_i (V / (m s))
/// on xi = int (s_k|k - s_ref) dt, with conditional-integration anti-windup or none.
struct LqgIntegral {
  Eigen::Vector2d gain = Eigen::Vector2d::Zero();
  bool anti_windup = true;
};

/// Everything the LQG controller holds: the sampled model, the sensor rows, the filter.
struct LqgDesign {
  GainMatrix K;
  Discretization plant;          ///< exact ZOH of the continuous linearization, period T
  SensorLinearization sensors;
  KalmanResult filter;           ///< from discrete_kalman (SLICOT SB02OD), every row fresh
  /// The sensors' sampling pattern (sensor_schedule of the SensorSet at T) and the update gain
  /// of each phase k mod hyperperiod: {filter.M} itself when every sensor is sampled at every
  /// instant, else the periodic filter's gains (periodic_kalman, zero columns on stale rows).
  SensorSchedule schedule;
  std::vector<Eigen::MatrixXd> phase_gains;
  /// Update gain of the first reading m_0 on the prior (start_from_readings): P0 C^T (C P0 C^T + V)^-1 (6 x 5). The
  /// steady-state M trusts the model so much that a start 0.1 rad off would decay only with
  /// the slowest estimator pole (~0.2 s at 5 ms), slower than the robot falls.
  Eigen::MatrixXd initial_gain;
  /// Integral action; unset = plain LQG (K then the LQR gain, with it the LQI gain's K).
  std::optional<LqgIntegral> integral;
};

/// (continuous linearization about upright rest, K, T > 0 in s, sensors, geometry, process
/// noise) => the design. Throws std::invalid_argument / std::runtime_error as
/// discrete_kalman (every used sensor channel needs a nonzero noise or quantization) and
/// sensor_schedule (a period or the delay not a whole number of T).
LqgDesign design_lqg(const LinearModel& model, const GainMatrix& K, double period_s,
                     const SensorSet& sensors, const EstimatorGeometry& geometry,
                     const ProcessNoise& noise);

class LqgController final : public Controller {
 public:
  /// options.sample_period_s must be the design's T.
  LqgController(std::string label, LqgDesign design, SensorSet sensors,
                ControllerOptions options);
  std::string name() const override { return label_; }
  /// 8: [x_k+1|k, u_k]; 9 with integral action (xi last).
  int state_dim() const override { return design_.integral ? 9 : 8; }
  /// The full-state law -K e (what the loop never calls while sensors() is set).
  Input law(double t_s, const State& error, const Eigen::VectorXd& z) const override;
  const SensorSet* sensors() const override { return &sensor_set_; }
  Input law_from_readings(double t_s, const Eigen::VectorXd& readings,
                          const Eigen::VectorXd& z) const override;
  Eigen::VectorXd update_from_readings(double t_s, const Eigen::VectorXd& readings,
                                       const Eigen::VectorXd& z, const Input& applied_V,
                                       double period_s) const override;
  const LqgDesign& design() const { return design_; }
  /// The filter and law as a compensator from the 5 linearized readings at the design's
  /// period (unset for another period or continuous); z as the controller's. Throws
  /// std::invalid_argument when the sensors run at different rates (periodic gains: the loop
  /// is periodic, not covered).
  std::optional<LinearPart> linear_part(double period_s) const override;
  /// x_k|k from readings m_k and z_k = [x_k|k-1, u_{k-1}] at t_k: the update with the gain of
  /// phase k mod hyperperiod, so a held (stale) reading does not enter.
  State filtered(double t_s, const Eigen::VectorXd& readings, const Eigen::VectorXd& z) const;
  /// The update gain used at control instant t_k (LqgDesign::phase_gains).
  const Eigen::MatrixXd& gain_at(double t_s) const;
  /// z_0 = [x_0|-1 + initial_gain (m_0 - C x_0|-1 - D u_-1), u_-1]: the first reading on the
  /// prior (then the regular update corrects the small residual with M).
  Eigen::VectorXd start_from_readings(const Eigen::VectorXd& readings,
                                      const Eigen::VectorXd& z) const override;

 private:
  /// The command before saturation from x_k|k: -K (x - reference(t)) [- k_i xi_k].
  Input unsaturated(double t_s, const State& filtered_state, const Eigen::VectorXd& z) const;
  /// xi_k+1 from xi_k = z[8], the filtered position error and the unsaturated command.
  double next_integral(double t_s, const State& filtered_state, const Eigen::VectorXd& z,
                       double period_s) const;
  /// m_k - C x_k|k-1 - D u_{k-1} on the filter's channels.
  Eigen::Matrix<double, 5, 1> innovation(const Eigen::VectorXd& readings,
                                         const Eigen::VectorXd& z) const;
  std::string label_;
  LqgDesign design_;
  SensorSet sensor_set_;
};

}  // namespace twip
