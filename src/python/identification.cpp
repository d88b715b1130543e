// twip.identify: grey-box identification from logs (twip/identification/identify.hpp), the
// same library call as `twip identify` (docs/identification.md).
#include <limits>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "controllers.hpp"
#include "scenario.hpp"
#include "twip/cpu_count.hpp"
#include "twip/identification/compare.hpp"
#include "twip/identification/identify.hpp"
#include "twip/models/models.hpp"

namespace twip::python {
namespace {

py::list fits_of(const std::vector<PredictionFit>& fits) {
  py::list out;
  for (const PredictionFit& f : fits) {
    py::dict nrmse;
    for (size_t c = 0; c < f.channels.size(); ++c) nrmse[py::str(f.channels[c])] = f.nrmse[c];
    out.append(py::dict(py::arg("log") = f.log, py::arg("intervals") = f.intervals, py::arg("nrmse") = nrmse));
  }
  return out;
}

py::dict result_of(const IdentificationResult& r) {
  py::list unidentifiable;
  for (const Unidentifiable& u : r.unidentifiable)
    unidentifiable.append(py::dict(py::arg("keys") = u.keys, py::arg("combination") = u.combination,
                                   py::arg("direction") = Eigen::VectorXd(u.direction),
                                   py::arg("singular_value_ratio") = u.singular_value_ratio));
  py::dict weights;
  for (size_t c = 0; c < r.channels.size(); ++c) weights[py::str(r.channels[c])] = r.channel_weights[c];
  return py::dict(py::arg("method") = r.method, py::arg("keys") = r.keys, py::arg("units") = r.units,
                  py::arg("nominal") = r.nominal,
                  py::arg("estimate") = r.estimate, py::arg("standard_error") = r.standard_error,
                  py::arg("covariance") = r.covariance, py::arg("correlation") = r.correlation,
                  py::arg("singular_values") = r.singular_values, py::arg("identifiable") = r.identifiable,
                  py::arg("unidentifiable") = unidentifiable, py::arg("channel_weights") = weights,
                  py::arg("noise_variance") = r.noise_variance, py::arg("iterations") = r.iterations,
                  py::arg("fitted") = r.fitted, py::arg("fit") = fits_of(r.fit),
                  py::arg("validation") = fits_of(r.validation));
}

/// log_imu_height= (m, > 0) for a log's accelerometer columns; NaN when None.
double imu_height_of(const std::optional<double>& imu_height, const std::string& source) {
  return imu_height ? checked_imu_height(*imu_height, source, "log_imu_height")
                    : std::numeric_limits<double>::quiet_NaN();
}

py::dict identify_logs(const std::string& model, const std::optional<RobotParams>& params,
                       const std::vector<std::string>& logs, const std::vector<std::string>& fit,
                       const std::vector<std::string>& validate, const std::string& predictor,
                       const std::optional<double>& imu_height) {
  IdentificationProblem problem;
  problem.model = model;
  problem.nominal = params.value_or(paper_robot_params());
  problem.fit_keys = fit;
  problem.source = "twip.identify";
  problem.threads = usable_cpus();
  problem.predictor = predictor;
  problem.imu_height_m = imu_height_of(imu_height, problem.source);
  std::vector<IdentificationLog> fitting, held_out;
  for (const std::string& path : logs) fitting.push_back(read_identification_log(path));
  for (const std::string& path : validate) held_out.push_back(read_identification_log(path));
  IdentificationResult result;
  {
    py::gil_scoped_release release;  // minutes of C++ on long logs: other Python threads run
    result = identify(problem, fitting, held_out);
  }
  return result_of(result);
}

py::dict compare_log(const std::string& log_path, const std::string& model,
                     const std::optional<RobotParams>& params, const py::object& controller,
                     const py::object& excitation, const std::optional<double>& imu_height) {
  const std::string source = "twip.compare";
  if (!controller.is_none() && !py::isinstance<BuiltInController>(controller))
    throw input_error(source, "controller", repr_for_message(controller),
                      "expected None or a twip.Controller (twip.Controller(type, ...), twip.LQR, ...)");
  const BuiltInController c = controller.is_none() ? make_controller("none", py::dict(), source)
                                                   : controller.cast<BuiltInController>();
  RunSpecification run;
  run.model = model;
  run.robot = params.value_or(paper_robot_params());
  run.controller = c.spec;
  run.controller.design_robot = run.robot;  // the estimators' geometry, as the CLI's --params
  run.given_K = c.gain;
  run.site = {source, "design_point"};
  ScenarioArguments scenario;  // only the excitation: read (and checked) as twip.simulate's
  scenario.excitation = excitation;
  run.scenario.scenario.excitation = scenario_from(scenario, source).excitation;
  const IdentificationLog log = read_identification_log(log_path);
  const double imu_height_m = imu_height_of(imu_height, source);
  Comparison out;
  {
    py::gil_scoped_release release;
    out = compare_with_log(log, run, imu_height_m);
  }
  py::dict nrmse;
  for (size_t j = 0; j < out.channels.size(); ++j) nrmse[py::str(out.channels[j])] = out.nrmse[j];
  const Trajectory& t = out.run.run.trajectory;
  return py::dict(py::arg("t") = out.t_s, py::arg("channels") = out.channels,
                  py::arg("measured") = out.measured, py::arg("simulated") = out.simulated,
                  py::arg("nrmse") = nrmse, py::arg("reference") = out.reference_columns,
                  py::arg("status") = std::string(to_string(t.status)),
                  py::arg("reason") = t.reason);
}

}  // namespace

void bind_identification(py::module_& m) {
  m.def("identify", &identify_logs, py::arg("model"), py::arg("params") = py::none(), py::kw_only(),
        py::arg("logs"), py::arg("fit"), py::arg("validate") = std::vector<std::string>{},
        py::arg("predictor") = "auto", py::arg("log_imu_height") = py::none(),
        "identify(model, params=None, *, logs, fit, validate=[], predictor='auto', log_imu_height=None): "
        "grey-box estimation of the robot-file keys `fit` from log CSVs by prediction error "
        "(one-step from a logged state, or a Kalman predictor's innovations), as `twip identify` "
        "(docs/identification.md). Returns a dict: keys, estimate, standard_error (NaN where "
        "undetermined), covariance, correlation, singular_values (NumPy arrays), identifiable, "
        "unidentifiable [{keys, combination, ...}], fit / validation [{log, nrmse}], fitted "
        "(a RobotParams).");
  m.def("compare", &compare_log, py::arg("log"), py::arg("model"), py::arg("params") = py::none(),
        py::arg("controller") = py::none(), py::kw_only(), py::arg("excitation") = py::none(),
        py::arg("log_imu_height") = py::none(),
        "compare(log, model, params=None, controller=None, *, excitation=None, log_imu_height=None): "
        "the controller run on the model from the log's first state (estimated by the Kalman "
        "predictor without the full state) over its span, with the log's excitation "
        "replayed when given ({type, amplitude, ...}, as twip.simulate's), and its sensor "
        "channels by twip's sensor model (log_imu_height: the CLI's --log-imu-height), as `twip compare` "
        "(docs/identification.md). Returns "
        "a dict: t, measured, simulated (rows = the log's instants, columns = channels), "
        "channels, nrmse {channel: value}, reference (the log's reference columns the run "
        "followed; [] = the controller's own), status, reason.");
}

}  // namespace twip::python
