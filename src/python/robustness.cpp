// twip.roa_rays, twip.roa_slice, twip.roa_certify and twip.robust_margin: `twip roa` and
// `twip robustness` from Python, through the same library calls (the same numbers), as NumPy
// arrays.
#include <cmath>
#include <limits>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "controllers.hpp"
#include "twip/analysis/region_of_attraction.hpp"
#include "twip/analysis/roa_certificate.hpp"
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

std::array<double, 4> subspace_ray(const State& d, const std::string& source) {
  const auto ray = straight_motion_ray(d);
  if (!ray) throw input_error(source, "rays", "heading", "the certificate is on straight motion (s, v, pitch, pitch_rate)");
  return *ray;
}

py::dict certified_dict(const RoaCertificate& cert) {
  const CertifiedLevel& c = cert.candidates[cert.best];
  py::list candidates;
  for (const CertifiedLevel& k : cert.candidates)
    candidates.append(py::dict(py::arg("scale") = k.lyapunov.scale, py::arg("level") = k.level,
                               py::arg("boxes") = k.boxes));
  py::array_t<double> P({py::ssize_t{4}, py::ssize_t{4}});
  auto pm = P.mutable_unchecked<2>();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) pm(i, j) = c.lyapunov.P(i, j);
  return py::dict(py::arg("level") = c.level, py::arg("proven") = c.level > 0.0,
                  py::arg("extents") = py::array_t<double>(c.extents.size(), c.extents.data()),
                  py::arg("P") = P, py::arg("scale") = c.lyapunov.scale,
                  py::arg("boxes_at_level") = c.boxes_at_level, py::arg("boxes") = c.boxes,
                  py::arg("level_tests") = c.level_tests,
                  py::arg("rejected_level") = c.rejected_level > 0.0 ? c.rejected_level : std::nan(""),
                  py::arg("rejected_verdict") = c.rejected_level > 0.0 ? to_string(c.rejected.verdict) : "",
                  py::arg("candidates") = candidates);
}

void bind_certify(py::module_& m) {
  m.def(
      "roa_certify",
      [](const std::string& model, const py::object& controller, const py::list& rays,
         const std::optional<RobotParams>& params, const std::optional<std::array<double, 4>>& scale,
         const std::optional<double>& level, const py::object& boxes, const py::object& shells,
         const py::object& jobs) {
        const std::string source = "twip.roa_certify";
        CertifyRequest request;
        for (const auto& ray : rays)
          request.rays.push_back(subspace_ray(state_from(ray, source, "rays"), source));
        if (scale) request.scales.push_back(*scale);
        if (level && !(std::isfinite(*level) && *level > 0.0))
          throw input_error(source, "level", std::to_string(*level), "must be a finite number > 0");
        request.level = level;
        request.bb.max_boxes = whole_from(boxes, source, "boxes", 1, 1000000000);
        request.bb.shells = static_cast<int>(whole_from(shells, source, "shells", 1, 1000));
        const RecoverySimulator sim(run_of(model, controller, params, source), RecoveryCriterion{});
        const CertificateLoop loop = certificate_loop(sim.spec(), sim.designed());
        RoaCertificate cert;
        {
          py::gil_scoped_release release;
          cert = certify_roa(loop, request, jobs_of(jobs, source));
        }
        return certified_dict(cert);
      },
      py::arg("model"), py::arg("controller"), py::arg("rays"), py::kw_only(),
      py::arg("params") = py::none(), py::arg("scale") = py::none(), py::arg("level") = py::none(),
      py::arg("boxes") = 20000, py::arg("shells") = 16, py::arg("jobs") = 1,
      "`twip roa --certify`: the largest certified level of V = x^T P x on exact's straight-motion "
      "subspace (s, v, pitch, pitch_rate) and its extent along each ray: {level, proven, extents, "
      "P, scale, boxes_at_level, boxes, level_tests, rejected_level, rejected_verdict, "
      "candidates}. The controller's control_dt makes it the sampled loop's (V decreasing from "
      "sample to sample). scale: typical magnitudes for Q (default: the built-in four); level: "
      "test that level only; jobs: threads, one candidate scaling each (same numbers).");
}

void bind_volume(py::module_& m) {
  m.def(
      "roa_volume",
      [](const std::string& model, const py::object& controller, const py::object& box,
         long samples, long seed, const std::optional<RobotParams>& params, double duration,
         const py::object& jobs) {
        const std::string source = "twip.roa_volume";
        const State half = state_from(box, source, "box");
        if ((half.array() < 0.0).any())
          throw input_error(source, "box", repr_for_message(box), "half-widths must be >= 0");
        if (samples < 1 || seed < 0)
          throw input_error(source, samples < 1 ? "samples" : "seed",
                            std::to_string(samples < 1 ? samples : seed), "must be >= 1 (seed >= 0)");
        VolumeRequest r;  // the box |x_i| <= half_i, as `twip roa --box`
        r.low = -half, r.high = half, r.samples = samples, r.seed = static_cast<std::uint64_t>(seed);
        const RecoverySimulator sim(run_of(model, controller, params, source),
                                    criterion_of(duration, py::dict(), source));
        VolumeEstimate e;
        {
          py::gil_scoped_release release;
          e = roa_volume(sim, r, jobs_of(jobs, source));
        }
        return py::dict(py::arg("samples") = e.samples, py::arg("recovered") = e.recovered,
                        py::arg("fraction") = e.fraction,
                        py::arg("fraction_interval") = std::vector<double>{e.fraction_low, e.fraction_high},
                        py::arg("box_volume") = e.box_volume, py::arg("volume") = e.volume,
                        py::arg("volume_interval") = std::vector<double>{e.volume_low, e.volume_high});
      },
      py::arg("model"), py::arg("controller"), py::kw_only(), py::arg("box"),
      py::arg("samples") = 200, py::arg("seed") = 1, py::arg("params") = py::none(),
      py::arg("duration") = 10.0, py::arg("jobs") = 1,
      "`twip roa --box KEY=HALF,... --samples N --seed S`: the Monte-Carlo volume of the region "
      "of attraction inside |x_i| <= HALF_i (box: 6 numbers or a dict by state name) as "
      "{samples, recovered, fraction, fraction_interval (95 % Wilson), box_volume, volume, "
      "volume_interval}.");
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
        set_controller(r, build_run_controller(run.controller, d, as_run, source), source,
                       "controller");
        if (!has_loop(r)) r.sample_period_s = run.controller.options.sample_period_s;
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
      "`twip robustness --model exact --vary ...`: the continuous loop's bounds (a kind that "
      "runs only sampled, lqg or complementary: its sampled loop's, `sampled` in the CLI's "
      "JSON) as {upper, lower (certified; nan: none), point (the destabilising parameters, keys' "
      "order), keys, rate_at_point, boxes}.");
}

}  // namespace

void bind_robustness(py::module_& m) {
  bind_rays(m);
  bind_slice(m);
  bind_certify(m);
  bind_volume(m);
  bind_robust(m);
}

}  // namespace twip::python
