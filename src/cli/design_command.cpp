// `twip design`: a controller's gain and its loop's eigenvalues, ranks and Lyapunov verdict.
#include <algorithm>
#include <complex>
#include <iostream>
#include <stdexcept>

#include <Eigen/Dense>

#include "array_output.hpp"
#include "design_report.hpp"
#include "loop_flags.hpp"
#include "command_flags.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "operating_flags.hpp"
#include "twip/controllers/pismc.hpp"
#include "twip/design/control_design.hpp"
#include "twip/design/sampled_loop.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/format.hpp"
#include "twip/io/results.hpp"

namespace twip::cli {
namespace {

/// The output the design's loop is judged through: LQR's Q^(1/2) (detectability of (Q, A)
/// is what its Riccati equation needs), PISMC's sliding surface C, else the full state.
Eigen::MatrixXd judged_output(const ControllerSpec& spec) {
  if (spec.type == "lqr") {
    const std::vector<double>& q = spec.kind<LqrWeights>().Q;
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(q.data(), 6)).cwiseSqrt().asDiagonal();
  }
  if (spec.type == "pismc") return spec.kind<PismcOptions>().sliding_surface;
  return Eigen::MatrixXd::Identity(6, 6);
}

/// Sampled-loop eigenvalues of u = -K x at --control-dt with --delay (the runner's exact
/// discretization of static state feedback; a dynamic kind's whole loop is in "loop").
nlohmann::json sampled_json(const LinearModel& lin, const GainMatrix& K, double T, double delay) {
  const Eigen::VectorXcd z = sampled_closed_loop_eigenvalues(lin.A, lin.B, K, T, delay);
  return {{"control_dt", T},
          {"delay", delay},
          {"closed_loop_eigenvalues", eigenvalues_json(z)},
          {"spectral_radius", z.cwiseAbs().maxCoeff()},
          {"stable", z.cwiseAbs().maxCoeff() < 1.0}};
}

/// PISMC's Lyapunov verdict, paper (3.9): on sigma = 0 the error obeys e' = (A - B K) e; P > 0
/// for Q = I proves it.
nlohmann::json lyapunov_json(const Eigen::MatrixXd& closed) {
  const LyapunovResult l = lyap(closed, Eigen::MatrixXd::Identity(6, 6));
  return {{"Q", "identity"}, {"P_positive_definite", l.positive_definite},
          {"P_eigenvalues", std::vector<double>(l.eigenvalues.data(), l.eigenvalues.data() + 6)},
          {"relative_residual", l.relative_residual}};
}

}  // namespace

int design_command(int argc, char** argv, std::ostream&) {
  const Args a = parse_command(argc, argv, "design");
  require_no_positional(a);
  check_array_output(a);
  const std::string model = require_model(a);
  if (!a.has("--controller"))
    throw input_error("command line", "--controller", "",
                      "required: " + one_of(controller_kind_flag_forms()));
  const ControllerSpec spec = controller_from(a, model);
  const double T = spec.options.sample_period_s, delay = measurement_delay_from(a, T);
  const RobotParams robot = robot_from(a);
  auto plant = make_plant(spec.design_model, robot, model_options_from(a, {spec.design_model}),
                          "--design-model");
  nlohmann::json out{{"model", spec.design_model}, {"controller", spec.label}};
  LinearModel lin = plant->linearize();
  SensorOperatingPoint at;  // where the loop's sensor rows are taken
  if (a.has("--about")) {
    const Trim trim = trim_from(*plant, about_from(a), "--about", a.get("--about"));
    lin = linearize_at_trim(*plant, trim);
    at = {trim.y, trim.load.ground_slope_rad};
    out["trim"] = trim_json(trim);
  }
  const GainMatrix K = design_gain(spec, lin, "command line");
  const auto controller = build_controller_with_gain(spec, K, lin, "command line");  // refuses e.g. a singular C B
  const Eigen::MatrixXd closed = lin.A - lin.B * K;
  out["A"] = to_json(Eigen::MatrixXd(lin.A));  // the loop's model, for --format npz|mat users
  out["B"] = to_json(Eigen::MatrixXd(lin.B));
  out["states"] = state_names();
  out["inputs"] = input_names();
  out["K"] = to_json(Eigen::MatrixXd(K));
  out["open_loop_eigenvalues"] = eigenvalues_json(lin.A.eigenvalues());
  out["closed_loop_eigenvalues"] = eigenvalues_json(closed.eigenvalues());
  out["controllability_rank"] = controllability_rank(lin.A, lin.B);
  out["observability_rank"] = observability_rank(lin.A, judged_output(spec));
  out.update(kind_design_json(spec, *controller));
  if (spec.type == "pismc") out["lyapunov"] = lyapunov_json(closed);
  if (T > 0) out["sampled"] = sampled_json(lin, K, T, delay);
  try {
    out["loop"] = whole_loop_json(*controller, lin, robot, delay, at);
  } catch (const std::invalid_argument& e) {
    out["loop"] = {{"note", e.what()}};  // e.g. sensors at different rates: a periodic loop
  }
  write_array_output(a, out);
  return 0;
}

}  // namespace twip::cli
