#pragma once
/// @file Parametric robust stability of the linearized closed loop u = -K x on the `exact`
/// model at upright rest (docs/robustness.md, "Parametric robust stability").
///
/// A box of robot parameters p = p0 + k (plus_i w_i for w_i >= 0, minus_i w_i for w_i < 0),
/// w in [-1, 1]^n, scaled by k >= 0. The margin k* is the largest k for which the loop is
/// stable at every p of the box. Two bounds:
///  - upper: a found destabilising point (the loop's slowest rate >= 0 there), the smallest
///    scale over the box's vertices and a local search on its faces, by bisection per
///    direction on the run model's own linearization (Plant::linearize);
///  - lower: a proof by branch and bound over sub-boxes of w that every point is stable. The
///    continuous loop: the characteristic polynomial's coefficients are enclosed by
///    outward-rounded interval arithmetic on exact's closed-form upright linearization
///    (exact_upright_linearization), and its Routh array's first column is positive. The
///    sampled loop: its step matrix (zero-order hold, sensors, delay, phases) enclosed in
///    mean-value form and proven Schur stable by Stein's test (src/analysis/robust_sampled.hpp).
/// Controllers with a state of their own (pismc, lqi, lqg, complementary) close the loop
/// through their linear part (Controller::linear_part, as loop analysis does: controller_loop);
/// the continuous loop's lower bound is then the Routh test on the interval enclosure of the
/// closed loop's characteristic polynomial of degree 6 + nz (closed_loop_polynomial).
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "twip/controllers/controller.hpp"
#include "twip/models/plant.hpp"
#include "twip/models/robot_params.hpp"

namespace twip {

/// One uncertain parameter: a robot_param_fields() key and its deviations at scale 1 (>= 0,
/// not both 0), in the key's unit.
struct ParameterRange {
  std::string key;
  double minus = 0.0, plus = 0.0;
};

/// "chassis_mass=±20%,com_height=+-0.01,motor_resistance=2.5..4" => ranges about `nominal`:
/// ±X% (or +-X%) relative, ±X absolute, LO..HI an absolute interval holding the nominal.
/// InputError(source, flag, text) for an unknown key, a key that does not enter the upright
/// linearization, a bad number or a range without the nominal.
std::vector<ParameterRange> parse_parameter_ranges(const std::string& text,
                                                   const RobotParams& nominal,
                                                   const std::string& source,
                                                   const std::string& flag);

/// exact's upright linearization in closed form (the formulas of src/models/ode/
/// exact_dynamics.cpp at y = 0, u = 0, no load), in double: the cross-check against
/// ExactDynamics::linearization that ties the interval enclosure to the model.
LinearModel exact_upright_linearization(const RobotParams& p);

struct RobustRequest {
  RobotParams nominal;
  std::vector<ParameterRange> ranges;
  Eigen::Matrix<double, 2, 6> K = Eigen::Matrix<double, 2, 6>::Zero();
  /// A controller with a state of its own or sensors (set_controller): its linear part for
  /// sample_period_s closes the loop instead of u = -K x. Null: the static feedback K.
  std::shared_ptr<const Controller> controller;
  double sample_period_s = 0.0;  ///< 0: the continuous loop; > 0: zero-order hold
  double relative_gap = 0.01;    ///< (upper - lower) / upper the lower bound aims for
  long max_boxes = 400000;       ///< branch-and-bound budget per attempted lower bound
  double max_scale = 20.0;       ///< the search stops here (and where a parameter reaches 0)
};

struct RobustMargin {
  double upper = 0.0;  ///< the destabilising point's scale (max_scale_reached: no point found)
  bool max_scale_reached = false;
  std::vector<double> point;   ///< the destabilising parameter values, in ranges' order
  double rate_at_point = 0.0;  ///< the loop's slowest rate there, 1/s (>= 0)
  double lower = 0.0;          ///< proven stable on the whole box scaled by it (0: none proven)
  bool lower_certified = false;
  long boxes = 0;            ///< sub-boxes the accepted proof took
  double scale_limit = 0.0;  ///< the largest scale keeping every parameter > 0 (capped)
};

/// The loop of a built run controller: static state feedback (no state, no sensors) sets K
/// from its linear part, anything else is kept as `controller`. InputError(source, flag,
/// kind) when the controller has no linear part for the continuous loop nor for its own
/// sampled period.
void set_controller(RobustRequest& request, std::shared_ptr<const Controller> controller,
                    const std::string& source, const std::string& flag);

/// Whether the request's loop exists for its sample_period_s (an estimating controller runs
/// only sampled: its continuous loop does not exist).
bool has_loop(const RobustRequest& request);

/// The bounds; std::invalid_argument for an empty box; InputError for a loop unstable at
/// the nominal point.
RobustMargin robust_margin(const RobustRequest& request);

/// The loop's slowest rate (1/s) on a grid of the box scaled by `scale` (1 or 2 parameters,
/// n points per axis, w from -1 to 1): for the figure of `twip robustness --plot`.
struct RateMap {
  std::vector<std::vector<double>> axes;  ///< per parameter, its n values (key's unit)
  std::vector<double> rate;               ///< n (one parameter) or n x n, by the second axis' row
};
RateMap rate_map(const RobustRequest& request, double scale, int n);

/// The robot at box coordinates w (|w_i| <= 1) scaled by k.
RobotParams robot_at(const RobustRequest& request, const std::vector<double>& w, double k);

/// The slowest closed-loop rate (1/s) of the request's loop on plant linearization `lin` of
/// robot p (p gives the sensors' geometry).
double loop_rate_of(const RobustRequest& request, const LinearModel& lin, const RobotParams& p);

/// The slowest closed-loop rate (1/s) at robot p: closed_loop_rate on make_plant("exact", p)'s
/// linearization (with the controller's linear part when it has one).
double loop_rate_at(const RobustRequest& request, const RobotParams& p);

}  // namespace twip
