// twip.roa_rays, twip.roa_slice and twip.robust_margin: `twip roa` and
// `twip robustness` from Python, through the same library calls (the same numbers), as NumPy
// arrays.
#include <cmath>
#include <limits>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "controllers.hpp"
#include "twip/analysis/region_of_attraction.hpp"
#include "twip/analysis/robust_stability.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/run_checks.hpp"

namespace twip::python {
namespace {

const BuiltInController& built_in(const py::object& controller, const std::string& source) {
  if (!py::isinstance<BuiltInController>(controller))
    throw input_error(source, "controller", repr_for_message(controller),
                      "expected a built-in controller (twip.LQR, ...)");
  return controller.cast<const BuiltInController&>();
}

RunSpecification run_of(const std::string& model, const py::object& controller,
                        const std::optional<RobotParams>& params, const std::string& source) {
  const BuiltInController& c = built_in(controller, source);
  RunSpecification run;
  run.model = model;
  run.robot = params ? *params : paper_robot_params();
  run.controller = c.spec;
  run.controller.design_robot = run.robot;
  run.given_K = c.gain;
  run.scenario = NamedScenario{source, Scenario{}, std::nullopt};
  run.site = {source, "about"};
  return run;
}

RecoveryCriterion criterion_of(double duration, const py::dict& settle, const std::string& source) {
  RecoveryCriterion c;
  c.duration_s = duration;
  for (const auto& [key, value] : settle) {
    const std::string k = py::str(key).cast<std::string>();
    double* slot = k == "pitch"          ? &c.pitch_rad
                   : k == "pitch_rate"   ? &c.pitch_rate_radps
                   : k == "v"            ? &c.v_mps
                   : k == "heading_rate" ? &c.heading_rate_radps
                                         : nullptr;
    if (!slot)
      throw input_error(source, "settle", k, "expected pitch, pitch_rate, v or heading_rate");
    *slot = number_from(value, source, "settle." + k);
  }
  return c;
}

int jobs_of(const py::handle& jobs, const std::string& source) {
  return static_cast<int>(whole_from(jobs, source, "jobs", 1, kMaxJobs));
}

/// (n, 2) array: largest recovered and smallest failed scale (inf: none failed) per ray.
py::array_t<double> limits_array(const std::vector<RayLimit>& limits) {
  py::array_t<double> out({static_cast<py::ssize_t>(limits.size()), py::ssize_t{2}});
  auto a = out.mutable_unchecked<2>();
  for (size_t i = 0; i < limits.size(); ++i)
    a(i, 0) = limits[i].largest_recovered, a(i, 1) = limits[i].smallest_failed;
  return out;
}

void bind_rays(py::module_& m) {
  m.def(
      "roa_rays",
      [](const std::string& model, const py::object& controller, const py::list& rays,
         const std::optional<RobotParams>& params, double duration, const py::dict& settle,
         double tolerance, const py::object& jobs) {
        const std::string source = "twip.roa_rays";
        std::vector<State> directions;
        for (const auto& ray : rays) directions.push_back(state_from(ray, source, "rays"));
        const RecoverySimulator sim(run_of(model, controller, params, source),
                                    criterion_of(duration, settle, source));
        RaySearch search;
        search.relative_tolerance = tolerance;
        std::vector<RayLimit> limits;
        {
          py::gil_scoped_release release;
          limits = ray_limits(sim, directions, search, jobs_of(jobs, source));
        }
        return limits_array(limits);
      },
      py::arg("model"), py::arg("controller"), py::arg("rays"), py::kw_only(),
      py::arg("params") = py::none(), py::arg("duration") = 10.0, py::arg("settle") = py::dict(),
      py::arg("tolerance") = 1e-3, py::arg("jobs") = 1,
      "`twip roa --ray ...`: per ray (6 numbers or a dict by state name) the largest recovered "
      "and the smallest failed scale a of x0 = a d, as an (n, 2) array.");
}

void bind_slice(py::module_& m) {
  m.def(
      "roa_slice",
      [](const std::string& model, const py::object& controller, const std::string& x,
         const std::string& y, const std::vector<double>& box, int n, int rays,
         const std::optional<RobotParams>& params, double duration, const py::object& jobs) {
        const std::string source = "twip.roa_slice";
        SliceRequest r;
        const auto index = [&](const std::string& name, const std::string& key) {
          for (int i = 0; i < 6; ++i)
            if (state_names()[i] == name) return i;
          throw input_error(source, key, name, "unknown state");
        };
        r.axis_x = index(x, "x"), r.axis_y = index(y, "y");
        if (box.size() != 4 || !(box[1] > box[0] && box[3] > box[2]) || r.axis_x == r.axis_y ||
            n < 2 || rays < 0)
          throw input_error(source, "box", repr_for_message(py::cast(box)),
                            "expected [x_min, x_max, y_min, y_max], two states, n >= 2");
        r.x_min = box[0], r.x_max = box[1], r.y_min = box[2], r.y_max = box[3], r.nx = r.ny = n,
        r.boundary_rays = rays;
        const RecoverySimulator sim(run_of(model, controller, params, source),
                                    criterion_of(duration, py::dict(), source));
        Slice s;
        {
          py::gil_scoped_release release;
          s = recovery_slice(sim, r, RaySearch{}, jobs_of(jobs, source));
        }
        py::array_t<std::uint8_t> map({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(n)});
        std::copy(s.recovered.begin(), s.recovered.end(), map.mutable_data());
        py::array_t<double> boundary({static_cast<py::ssize_t>(s.boundary.size()), py::ssize_t{2}});
        auto b = boundary.mutable_unchecked<2>();
        for (size_t k = 0; k < s.boundary.size(); ++k)
          b(k, 0) = s.boundary[k].largest_recovered * s.boundary[k].direction[r.axis_x],
               b(k, 1) = s.boundary[k].largest_recovered * s.boundary[k].direction[r.axis_y];
        return py::dict(py::arg("xs") = s.xs, py::arg("ys") = s.ys, py::arg("recovered") = map,
                        py::arg("boundary") = boundary);
      },
      py::arg("model"), py::arg("controller"), py::kw_only(), py::arg("x") = "pitch",
      py::arg("y") = "pitch_rate", py::arg("box") = std::vector<double>{-0.3, 0.3, -3.0, 3.0},
      py::arg("n") = 21, py::arg("rays") = 16, py::arg("params") = py::none(),
      py::arg("duration") = 10.0, py::arg("jobs") = 1,
      "`twip roa --slice x,y`: {xs, ys, recovered (n x n, rows by y), boundary (rays x 2: the "
      "recovered limit's (x, y))}.");
}

void bind_robust(py::module_& m) {
  m.def(
      "robust_margin",
      [](const py::object& controller, const std::string& vary,
         const std::optional<RobotParams>& params) {
        const std::string source = "twip.robust_margin";
        RobustRequest r;
        r.nominal = params ? *params : paper_robot_params();
        r.ranges = parse_parameter_ranges(vary, r.nominal, source, "vary");
        const RunSpecification run = run_of("exact", controller, r.nominal, source);
        ControllerSpec as_run;
        const DesignedController d =
            design_controller(run.controller, "exact", r.nominal, {}, 0.0, run.given_K, run.site);
        if (build_run_controller(run.controller, d, as_run, source)->state_dim() != 0)
          throw input_error(source, "controller", run.controller.type,
                            "has a state of its own: only static state feedback is covered");
        r.K = d.K;
        RobustMargin margin;
        {
          py::gil_scoped_release release;
          margin = robust_margin(r);
        }
        return py::dict(
            py::arg("upper") = margin.upper,
            py::arg("lower") = margin.lower_certified ? margin.lower : std::nan(""),
            py::arg("point") = py::array_t<double>(margin.point.size(), margin.point.data()),
            py::arg("keys") =
                [&] {
                  std::vector<std::string> k;
                  for (const auto& p : r.ranges) k.push_back(p.key);
                  return k;
                }(),
            py::arg("rate_at_point") = margin.rate_at_point, py::arg("boxes") = margin.boxes);
      },
      py::arg("controller"), py::arg("vary"), py::kw_only(), py::arg("params") = py::none(),
      "`twip robustness --model exact --vary ...` (continuous loop): {upper, lower (certified; "
      "nan: none), point (the destabilising parameters, keys' order), keys, rate_at_point, "
      "boxes}.");
}

}  // namespace

void bind_robustness(py::module_& m) {
  bind_rays(m);
  bind_slice(m);
  bind_robust(m);
}

}  // namespace twip::python
