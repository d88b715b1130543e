#pragma once
/// @file Scalar metrics of a trajectory (the paper reproduction's table).
#include <optional>
#include <vector>

#include "twip/controllers/forwarding_controller.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {

/// Times are s, angles rad, positions m, voltages V. An empty optional means "never".
struct RunMetrics {
  std::optional<double> pitch_first_zero_crossing_s;  ///< first sign change of pitch
  double pitch_overshoot_rad = 0.0;   ///< max |pitch| after the first crossing (opposite side)
  std::optional<double> pitch_settling_001rad_s;  ///< from then on |pitch| <= 0.01 rad
  std::optional<double> pitch_settling_2pct_s;    ///< from then on |pitch| <= 2% of |pitch(0)|
  double peak_abs_s_m = 0.0;
  std::optional<double> s_settling_1cm_s;  ///< from then on |s - s_ref(t)| <= 1 cm
  std::optional<double> s_settling_1mm_s;
  double max_abs_pitch_rad = 0.0;     ///< peak tilt over the run
  double final_s_error_m = 0.0;       ///< s - s_ref at the last sample
  double final_heading_error_rad = 0.0;  ///< heading - heading_ref at the last sample
  double rms_heading_rate_error_radps = 0.0;  ///< over the run, against the reference rate
  /// Means over the last second: the steady state under a constant load (tilt offset, drift).
  double mean_pitch_last_s_rad = 0.0;
  double mean_v_last_s_mps = 0.0;
  double rms_voltage_V = 0.0;         ///< over both motors and the run
  double peak_abs_voltage_V = 0.0;
  /// Peak unsaturated demand max_t max_i |law_i + offset_i| over the robot's
  /// motor_supply_voltage; empty when the supply is unlimited (not given). > 1: the run asked
  /// for more than the supply (set by the caller from DemandRecorder::peak_demand_V).
  std::optional<double> supply_demand_ratio;
  /// Voltage oscillation about its mean over the last second: max |V - mean| (both motors).
  double chattering_amplitude_V = 0.0;
  double max_slip_mps = 0.0;
  double max_penetration_m = 0.0;  ///< deepest wheel-ground penetration (0 but for soft contact)
  double max_constraint_error = 0.0;
  /// Smallest wheel normal force over the run's events, N (<= 0: a wheel lifted); and the
  /// largest friction demand mu_req while both wheels touched (ContactSummary). Empty for a
  /// model without contact forces (paper, reduced, mujoco).
  std::optional<double> min_normal_force_N;
  std::optional<double> max_friction_required;
  bool fell = false;
  bool diverged = false;
  double final_time_s = 0.0;
};

/// A metric as a table column: exactly one of the two member pointers is set.
struct MetricColumn {
  const char* name;  ///< column name with its unit, e.g. pitch_overshoot_rad
  double RunMetrics::*value;
  std::optional<double> RunMetrics::*maybe;  ///< empty cell = never
};
/// Every metric except the fell/diverged flags (the run status says those), in table order.
const std::vector<MetricColumn>& metric_columns();

/// A controller that behaves as `inner` and records the peak magnitude of the voltages its
/// law demands before saturation, the scenario's voltage offset included (V). It sees every
/// evaluation of the law: each control instant of a sampled controller, and each integrator
/// stage of a continuous one (stages lie within the step's error of the trajectory).
/// A controller that reads sensors is recorded the same way (law_from_readings).
/// One run at a time: the peak is mutable state of this object. Every virtual of Controller
/// is forwarded (a missed one silently changes the runs of `twip run` against simulate():
/// ControllerKinds.EveryKindRunsTheSameInsideTheDemandRecorder).
class DemandRecorder final : public ForwardingController {
 public:
  DemandRecorder(const Controller& inner, const Scenario& scenario)
      : ForwardingController(inner), scenario_(scenario) {}
  Input law(double t_s, const State& error, const Eigen::VectorXd& z) const override;
  Input law_from_readings(double t_s, const Eigen::VectorXd& readings,
                          const Eigen::VectorXd& z) const override;
  double peak_demand_V() const { return peak_demand_V_; }

 private:
  /// u, its peak (offset at t added) recorded.
  Input recorded(double t_s, const Input& u) const;
  const Scenario& scenario_;
  mutable double peak_demand_V_ = 0.0;
};

/// peak_demand_V / supply_V, or empty when supply_V is 0 (unlimited).
std::optional<double> supply_demand_ratio(double peak_demand_V, double supply_V);

/// Position and heading errors are against `reference` (empty = rest at the origin).
RunMetrics compute_metrics(const Trajectory& trajectory, const Reference& reference = {});

}  // namespace twip
