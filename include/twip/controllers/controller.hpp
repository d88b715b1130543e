#pragma once
/// @file Controller interface: immutable laws over the tracking error; state lives outside.
///
/// input:  t (s), measured canonical state y, controller state z; T (s) for sampled control
/// output: voltages [V_R, V_L] (V), after saturation; for controllers with state, dz/dt
///         (continuous control) or z[k+1] (sampled control, period T)
#include <memory>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "twip/controllers/linear_part.hpp"
#include "twip/types.hpp"

namespace twip {

struct SensorSet;  // twip/estimation/sensors.hpp

/// One point of a reference. From t_s on, until the next point:
///  - v and heading_rate hold this point's values (they step at t_s), unless the *next* point
///    has `ramp`: then they change linearly from this point's values at t_s to the next
///    point's at its time (v and heading_rate piecewise linear, s and heading quadratic there);
///  - s and heading integrate v and heading_rate (exactly: linear, or quadratic on a ramp);
///  - s and heading start from this point's s_m and heading_rad when given, else continue from
///    the previous segment (so a reference is continuous unless s or heading is given).
/// Before the first point the reference is rest at the origin; a first point with `ramp`
/// ramps v and heading_rate from that rest at t = 0. Pitch references are zero.
struct ReferencePoint {
  double t_s = 0.0;
  std::optional<double> s_m;  ///< m; unset = continue from the previous segment
  double v_mps = 0.0;
  std::optional<double> heading_rad;  ///< rad; unset = continue from the previous segment
  double heading_rate_radps = 0.0;
  bool ramp = false;  ///< v, heading_rate reach this point's values linearly from the previous
};

struct Reference {
  std::vector<ReferencePoint> points;  ///< sorted by t_s; empty = rest at the origin
  /// Reference state [s, v, 0, 0, heading, heading_rate] at time t_s (see ReferencePoint).
  State at(double t_s) const;
  /// s and heading at point i's time as the reference gives them there (its own values when
  /// given, else the continuation of the previous segment): m, rad.
  std::pair<double, double> position_at_point(size_t i) const;
};

/// Options every controller accepts.
struct ControllerOptions {
  Reference reference;
  double saturation_V = 0.0;      ///< |V_i| <= saturation_V; 0 = no saturation (default)
  double sample_period_s = 0.0;   ///< zero-order hold period; 0 = continuous
};

class Controller {
 public:
  explicit Controller(ControllerOptions options) : options_(std::move(options)) {}
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  /// Dimension of the controller's own state z (0 for static state feedback).
  virtual int state_dim() const { return 0; }
  /// Voltages before saturation from the tracking error e = y - reference(t).
  virtual Input law(double t_s, const State& error, const Eigen::VectorXd& z) const = 0;
  /// dz/dt for the tracking error e; empty when state_dim() == 0.
  virtual Eigen::VectorXd state_rate(double t_s, const State& error,
                                     const Eigen::VectorXd& z) const;
  /// The discrete update of a sampled controller (period_s = T = options().sample_period_s):
  /// inputs t = t_k (s), tracking error e = y_k - reference(t_k), z = z_k, T (s);
  /// output z[k+1], the state the next control instant t_k + T uses. Override it to write an
  /// observer, filter or integrator (with anti-windup) directly as a discrete law. Default:
  /// the explicit Euler step of the rate, z + T * state_rate(t, e, z). Unused when continuous.
  virtual Eigen::VectorXd update(double t_s, const State& error, const Eigen::VectorXd& z,
                                 double period_s) const;

  /// The entry point: saturate(law(t, y - reference(t), z) + offset_V). The offset is a
  /// voltage added to the command (e.g. `--voltage-offset`); the supply limit bounds the sum.
  Input voltages(double t_s, const State& y, const Eigen::VectorXd& z,
                 const Input& offset_V = Input::Zero()) const;
  /// dz/dt at measured state y.
  Eigen::VectorXd rate(double t_s, const State& y, const Eigen::VectorXd& z) const;
  /// z[k+1] at measured state y: update(t, y - reference(t), z, period_s).
  Eigen::VectorXd next_state(double t_s, const State& y, const Eigen::VectorXd& z,
                             double period_s) const;

  // ---- Controllers that read sensors instead of the state (twip/estimation/sensors.hpp).
  /// The sensors this controller reads; nullptr (the default) = it sees the state y. A
  /// controller with sensors is sampled: at each control instant t_k the loop passes it the
  /// readings m_k (Readings, taken at t_k with the input u_{k-1} still held) below.
  virtual const SensorSet* sensors() const { return nullptr; }
  /// Voltages before saturation from readings m_k and z_k. Default: std::logic_error.
  virtual Input law_from_readings(double t_s, const Eigen::VectorXd& readings,
                                  const Eigen::VectorXd& z) const;
  /// z[k+1] from readings m_k, z_k and the voltages u_k actually applied (after saturation
  /// and offset). Default: std::logic_error.
  virtual Eigen::VectorXd update_from_readings(double t_s, const Eigen::VectorXd& readings,
                                               const Eigen::VectorXd& z, const Input& applied_V,
                                               double period_s) const;
  /// z_0 from the first readings m_0 (taken under u_-1 = 0) and the loop's z = 0, before the
  /// first law_from_readings: an estimator's start on its prior. Default: z unchanged.
  virtual Eigen::VectorXd start_from_readings(const Eigen::VectorXd& readings,
                                              const Eigen::VectorXd& z) const {
    (void)readings;
    return z;
  }
  /// saturate(law_from_readings(t, m, z) + offset_V), as voltages() for the state.
  Input voltages_from_readings(double t_s, const Eigen::VectorXd& readings,
                               const Eigen::VectorXd& z, const Input& offset_V = Input::Zero()) const;

  // ---- Loop analysis (twip/analysis/loop_analysis.hpp).
  /// The linearized compensator from the measured outputs to the voltages for control period
  /// period_s (0 = continuous; a sampled controller is asked for its own period), about the
  /// operating point it was designed at; unset when there is none (a kind that runs only
  /// sampled asked for the continuous one, or one with no linearization). Saturation and
  /// anti-windup are inactive on it. Default: unset.
  virtual std::optional<LinearPart> linear_part(double period_s) const {
    (void)period_s;
    return std::nullopt;
  }

  const ControllerOptions& options() const { return options_; }

 private:
  /// u clipped to +-saturation_V (unchanged when saturation_V = 0).
  Input saturated(const Input& u) const;
  ControllerOptions options_;
};

}  // namespace twip
