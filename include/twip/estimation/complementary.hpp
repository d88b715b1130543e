#pragma once
/// @file A complementary filter for pitch (gyro + accelerometer) and wheel odometry, with a
/// state-feedback gain on the estimate: what a hobby balancing robot runs.
///
/// input:  readings m_k (Readings) at control instant t_k = k T, taken under u_{k-1}, each
///         sensor at its own rate and held between samples (twip/estimation/sensor_timing.hpp)
/// output: u_k = the state law on x_k - reference(t_k) (LQR -K e, or LQI with its integral),
///         saturated, with the estimate x_k:
///   pitch    th_k = a (th_{k-1} + T gyro_pitch) + (1 - a) th_acc   (accelerometer fresh)
///            th_k = th_{k-1} + T gyro_pitch                         (else),  a = tau/(tau + T_a)
///   th_acc   = atan2(-(accel_x - motion), accel_z),  motion = v' + h pitch'' of the linear
///            model at the estimate and u_{k-1} (compensated) or 0 (ignored)
///   s        = r ((enc_R + enc_L)/2 + th_k),  heading = r (enc_R - enc_L) / D
///   v        = v_{k-1} + b ((s - s at the previous encoder sample) / T_e - v_{k-1}) at an
///            encoder sample, else held; b = T_e / (velocity_filter + T_e)
///   pitch_rate = gyro_pitch,  heading_rate = gyro_yaw / cos th_k
/// z = [th_k-1, s at the last encoder sample, v_k-1, u_k-1 (2), the law's own z].
/// Derivations: docs/estimation.md.
#include <memory>
#include <string>

#include "twip/controllers/controller.hpp"
#include "twip/estimation/lqg.hpp"
#include "twip/estimation/sensor_timing.hpp"
#include "twip/estimation/sensors.hpp"

namespace twip {

/// s (m) and heading (rad) from the encoder readings (motor angles phi_i - pitch, rad) and a
/// pitch (rad): s = r ((enc_R + enc_L)/2 + pitch), heading = r (enc_R - enc_L) / D.
struct Odometry {
  double s_m = 0.0;
  double heading_rad = 0.0;
};
Odometry odometry(double encoder_R_rad, double encoder_L_rad, double pitch_rad,
                  const EstimatorGeometry& geometry);

/// Pitch (rad) the accelerometer indicates when the chassis' own acceleration along e1 is
/// `motion_mps2`: atan2(-(accel_x - motion), accel_z). Exact at rest on flat ground
/// (f = g (-sin pitch, 0, cos pitch)).
double accelerometer_pitch(double accel_x_mps2, double accel_z_mps2, double motion_mps2);

/// The filter's tuning.
struct ComplementaryTuning {
  double time_constant_s = 0.5;   ///< crossover tau: gyro above 1/tau, accelerometer below, s
  bool compensate_motion = true;  ///< subtract the modelled v' + h pitch'' from accel_x
  /// Time constant of the first-order low-pass on the differenced velocity, s (0 = the raw
  /// difference). One count of 1024 differenced over 5 ms is 0.063 m/s of v, volts through
  /// the LQR's K_v: 20 ms cut the settled command noise from 0.91 to 0.29 V rms
  /// (test_complementary.cpp) for a lag of ~20 ms in v.
  double velocity_filter_s = 0.02;
};

struct ComplementaryDesign {
  ComplementaryTuning tuning;
  SensorLinearization sensors;    ///< row 2 (accel_x) gives the modelled motion term
  EstimatorGeometry geometry;
  SensorSchedule schedule;        ///< the sensors' rates, in control periods
};

/// (continuous linearization about upright rest, tuning (tau > 0, velocity filter >= 0),
/// sensors, geometry, T > 0 in s) => the design. Throws std::invalid_argument as
/// sensor_schedule, or for a tuning out of range.
ComplementaryDesign design_complementary(const LinearModel& model,
                                         const ComplementaryTuning& tuning,
                                         const SensorSet& sensors,
                                         const EstimatorGeometry& geometry, double period_s);

class ComplementaryController final : public Controller {
 public:
  /// `state_law`: a full-state controller (StateFeedback, Lqi) fed the estimate's tracking
  /// error; its law is used unsaturated and its z advanced by its own update. options:
  /// sample_period_s must be the design's T.
  ComplementaryController(std::string label, ComplementaryDesign design,
                          std::shared_ptr<const Controller> state_law, SensorSet sensors,
                          ControllerOptions options);
  std::string name() const override { return label_; }
  int state_dim() const override { return 5 + state_law_->state_dim(); }
  Input law(double t_s, const State& error, const Eigen::VectorXd& z) const override;
  const SensorSet* sensors() const override { return &sensor_set_; }
  Input law_from_readings(double t_s, const Eigen::VectorXd& readings,
                          const Eigen::VectorXd& z) const override;
  Eigen::VectorXd update_from_readings(double t_s, const Eigen::VectorXd& readings,
                                       const Eigen::VectorXd& z, const Input& applied_V,
                                       double period_s) const override;
  /// z_0: pitch from the accelerometer alone (motion ignored: at rest, u_-1 = 0), s from the
  /// first encoder readings, v = 0.
  Eigen::VectorXd start_from_readings(const Eigen::VectorXd& readings,
                                      const Eigen::VectorXd& z) const override;
  /// The estimate x_k from readings m_k and z_k at control instant t_k.
  State estimate(double t_s, const Eigen::VectorXd& readings, const Eigen::VectorXd& z) const;
  const ComplementaryDesign& design() const { return design_; }
  /// The full-state law fed the estimate (StateFeedback or Lqi).
  const Controller& state_law() const { return *state_law_; }
  /// Filter, odometry, velocity filter and the state law's own linear part, as a compensator
  /// from the 5 linearized readings at the design's period (unset otherwise); throws
  /// std::invalid_argument for sensors at different rates, as LqgController's.
  std::optional<LinearPart> linear_part(double period_s) const override;

 private:
  /// The modelled v' + h pitch'' at estimate x and u_{k-1} (0 when not compensating).
  double motion(const State& x, const Input& previous_u) const;
  std::string label_;
  ComplementaryDesign design_;
  std::shared_ptr<const Controller> state_law_;
  SensorSet sensor_set_;
};

}  // namespace twip
