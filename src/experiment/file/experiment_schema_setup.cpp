// The keys of the robot-side parts (payload, model_options), controllers, bisection and the
// top level.
#include <cmath>
#include <optional>

#include "../controller_kinds/kind.hpp"
#include "experiment_schema.hpp"
#include "twip/models/models.hpp"

namespace twip::experiment_schema {
namespace {

using nlohmann::json;
using schema::Field;
using schema::Key;

/// A number of the spec's shared options.
Key<ControllerSpec> option_number(std::string name, double ControllerOptions::*member,
                                  std::string unit, std::string doc, std::string problem) {
  return {std::move(name), std::move(unit), std::move(doc), false,
          [member, problem](const Field& f, ControllerSpec& c) {
            c.options.*member = f.number();
            if (c.options.*member < 0) f.fail(problem);
          },
          [member](const ControllerSpec& c) { return json(c.options.*member); }, {},
          [member](ControllerSpec& c, long index) { return index < 0 ? &(c.options.*member) : nullptr; }};
}

void read_design_point(const Field& f, ControllerSpec& c) {
  f.require_map();
  f.only_keys({"v", "heading_rate", "slope"});
  DesignPoint p;
  const auto number = [&f](const char* key) -> std::optional<double> {
    if (!f.has(key)) return std::nullopt;
    const Field value = f.child(key);
    const double x = value.number();
    if (!std::isfinite(x)) value.fail("must be finite");
    return x;
  };
  p.v_mps = number("v");
  p.heading_rate_radps = number("heading_rate");
  p.slope_rad = number("slope");
  if (p.slope_rad && !(std::abs(*p.slope_rad) < M_PI / 2))
    f.child("slope").fail("must be finite with |slope| < pi/2 rad");
  c.design_point = p;
}

json design_point_json(const ControllerSpec& c) {
  if (!c.design_point) return json(nullptr);
  json out = json::object();
  const auto put = [&out](const char* key, const std::optional<double>& x) {
    out[key] = x ? json(*x) : json("(scenario)");
  };
  put("v", c.design_point->v_mps);
  put("heading_rate", c.design_point->heading_rate_radps);
  put("slope", c.design_point->slope_rad);
  return out;
}

schema::Section<ControllerSpec> make_controller_keys() {
  using C = ControllerSpec;
  return {
      {"name", "", "unique; default the type", false, nullptr,
       [](const C& c) { return json(c.label); }},
      {"type", "", "the controller kind: " + one_of(controller_kind_names()), true, nullptr,
       [](const C& c) { return json(c.type); }},
      {"design_model", "", "model whose linearization designs the gain: " + one_of(model_names()) +
                               "; default the model it runs on",
       false,
       [](const Field& f, C& c) {
         c.design_model = f.string();
         if (std::find(model_names().begin(), model_names().end(), c.design_model) ==
             model_names().end())
           f.fail("unknown model; expected " + one_of(model_names()));
       },
       [](const C& c) { return c.design_model.empty() ? json("(run model)") : json(c.design_model); }},
      option_number("control_dt", &ControllerOptions::sample_period_s, "s",
                    "zero-order-hold period; 0 = continuous", "must be >= 0 s (0 = continuous)"),
      option_number("saturation", &ControllerOptions::saturation_V, "V",
                    "limit of each voltage magnitude; 0 = none", "must be >= 0 V (0 = none)"),
      {"reference", "m, rad", "{s, heading}: constant reference of this controller", false,
       [](const Field& r, C& c) {
         r.only_keys({"s", "heading"});
         ReferencePoint p;
         p.s_m = r.number_or("s", 0.0);
         p.heading_rad = r.number_or("heading", 0.0);
         c.options.reference.points = {p};
       },
       [](const C& c) { return reference_json(c.options.reference); }},
      {"design_point", "m/s, rad/s, rad",
       "{v, heading_rate, slope}: design about this steady motion's trim (trim voltages fed "
       "forward, feedback on the deviation; docs/control.md); an unset key takes the "
       "scenario's (slope, the reference's v and heading_rate), so {} is each scenario's own "
       "operating point; absent = upright rest",
       false, read_design_point, design_point_json},
      {"redesign", "",
       "nominal (designed on the nominal robot) or per_point (on each sweep point's robot)",
       false,
       [](const Field& f, C& c) {
         const std::string how = f.string();
         if (how != "nominal" && how != "per_point") f.fail("expected nominal or per_point");
         c.redesign_per_point = how == "per_point";
       },
       [](const C& c) { return json(c.redesign_per_point ? "per_point" : "nominal"); }},
  };
}

}  // namespace

const schema::Section<ControllerSpec>& controller_keys() {
  static const schema::Section<ControllerSpec> keys = make_controller_keys();
  return keys;
}

const std::vector<TopLevelKey>& top_level_keys() {
  static const std::vector<TopLevelKey> keys{
      {"name", "required; names the study"},
      {"description", "one line for the report"},
      {"notes", "free text printed in the report (the study's physics)"},
      {"robot", "required; robot parameter file, relative to this file"},
      {"set", "{key: number}: overrides of the robot file's parameters"},
      {"payload", "point mass on the chassis axis (table below)"},
      {"models", "required; list of " + one_of(model_names()) + ", each once"},
      {"model_options", "integration options (table below), checked for every model"},
      {"scenario", "one scenario, named default (table below)"},
      {"scenarios", "several scenarios, each with a unique name (instead of scenario)"},
      {"controllers", "required; one or more, designed on the nominal robot (tables below)"},
      {"sweeps", "axes of the run grid: {param, and values, scale, or range with count}"},
      {"sampling", "{mode: grid or random, count}: random draws each axis uniform in its span"},
      {"seed", "base of every random draw (sampling, sensor noise); default 1"},
      {"bisection", "largest value each (controller, model) recovers from (table below)"},
      {"trajectories", "all or none; default all without sweeps, none with sweeps"},
      {"animations", "[{scenario, controller, models: [one or two], file: NAME.gif}]"},
      {"pole_split_study", "true: pp with every 4+2 split of split_poles, on every model"},
      {"split_poles", "the six poles of the split study, 1/s"},
      {"report", "paper or study; default study"},
      {"roa", "regions of attraction of every controller (table below): roa.json"},
      {"robustness", "robust stability margin of every controller on exact (table below): "
                     "robustness.json"}};
  return keys;
}

const schema::Section<Payload>& payload_keys() {
  static const schema::Section<Payload> keys{
      schema::number<Payload>("mass", &Payload::mass_kg, "kg", "point mass on the chassis axis, >= 0"),
      schema::number<Payload>("height", &Payload::height_m, "m", "above the axle")};
  return keys;
}

const schema::Section<ModelOptions>& model_options_keys() {
  using M = ModelOptions;
  static const schema::Section<M> keys{
      schema::number<M>("accuracy", &M::accuracy, "", "relative and absolute integrator tolerance"),
      schema::number<M>("constraint_tolerance", &M::constraint_tolerance, "m, rad",
                        "full model: constraint projection tolerance"),
      schema::number<M>("max_step", &M::max_step_s, "s", "largest integrator step; 0 = none"),
      schema::text<M>("integrator", &M::integrator, "full model: rk-merson (\"\"), rk3, "
                      "rk-feldberg, rk2 or verlet"),
      schema::whole_number<M>("max_steps_per_run", &M::max_steps_per_run, 1, 1'000'000'000'000,
                              "work budget: integration steps (accepted and rejected) a run "
                              "may attempt before it ends as diverged")};
  static const schema::Section<M> all = [] {
    schema::Section<M> merged = keys;
    for (const schema::Key<M>& k : schema::nested(mujoco_options_keys(), &M::mujoco))
      merged.push_back(k);
    return merged;
  }();
  return all;
}

const schema::Section<MujocoOptions>& mujoco_options_keys() {
  using O = MujocoOptions;
  static const schema::Section<O> keys{
      schema::number<O>("mujoco_timestep", &O::timestep_s, "s", "mujoco model: fixed MuJoCo step"),
      schema::text<O>("mujoco_integrator", &O::integrator, "mujoco model: euler or rk4"),
      schema::text<O>("mujoco_contact", &O::contact, "mujoco model: wheel shape, sphere or cylinder"),
      schema::number<O>("mujoco_friction", &O::friction, "", "mujoco model: sliding friction coefficient"),
      schema::numbers<O>("mujoco_solref", &O::solref, 2, "s, –",
                         "mujoco model: contact [time constant, damping ratio]"),
      schema::numbers<O>("mujoco_solimp", &O::solimp, 3, "–, –, m",
                         "mujoco model: contact impedance [d_min, d_max, width]")};
  return keys;
}

const schema::Section<SweepAxis>& sweep_axis_keys() {
  using A = SweepAxis;
  static const schema::Section<A> keys{
      schema::code_read_key<A>("param", &A::param, "the swept parameter (Parameter names below)", true),
      schema::code_read_key<A>("values", &A::values, "the values, in the parameter's unit"),
      schema::code_key<A>("scale", "", "factors times the nominal value (instead of values)"),
      schema::code_key<A>("range", "", "[low, high], evenly spaced with count (instead of values)"),
      schema::code_key<A>("count", "", "number of range values, 2 to 1000000")};
  return keys;
}

const schema::Section<SamplingKeys>& sampling_keys() {
  using S = SamplingKeys;
  static const schema::Section<S> keys{
      schema::code_key<S>("mode", "", "grid (the product of the axes) or random", true),
      schema::code_key<S>("count", "", "mode random: number of uniform draws in the axes' span")};
  return keys;
}

const schema::Section<Animation>& animation_keys() {
  using A = Animation;
  static const schema::Section<A> keys{
      schema::code_read_key<A>("scenario", &A::scenario, "a scenario's name; default the first"),
      schema::code_read_key<A>("controller", &A::controller, "a controller's name", true),
      schema::code_read_key<A>("models", &A::models, "one or two of the experiment's models, side by side", true),
      schema::code_read_key<A>("file", &A::file, "NAME.gif, written in the output folder", true)};
  return keys;
}

const schema::Section<Bisection>& bisection_keys() {
  using B = Bisection;
  static const schema::Section<B> keys{
      {"param", "", "a scenario.* or controller.* parameter", true,
       [](const Field& f, B& b) {
         b.param = f.string();
         if (b.param.rfind("scenario.", 0) != 0 && b.param.rfind("controller.", 0) != 0)
           f.fail("bisection searches a scenario.* or controller.* parameter (sweep the robot)");
       },
       [](const B& b) { return json(b.param); }},
      {"low", "param's", "a value the robot recovers from", true,
       [](const Field& f, B& b) { b.low = f.number(); }, [](const B& b) { return json(b.low); }},
      {"high", "param's", "a value it does not recover from, > low", true,
       [](const Field& f, B& b) {
         b.high = f.number();
         if (!(b.high > b.low)) f.fail("must be > low");
       },
       [](const B& b) { return json(b.high); }},
      schema::number<B>("tolerance", &B::relative_tolerance, "",
                        "relative width of the final bracket, in (0, 1)",
                        [](const Field& f, double v) {
                          if (!(v > 0 && v < 1))
                            f.fail("must be in (0, 1): relative width of the final bracket");
                        }),
      {"max_iterations", "", "at most this many bisection steps, 1 to 200", false,
       [](const Field& f, B& b) { b.max_iterations = static_cast<int>(f.integer(1, 200)); },
       [](const B& b) { return json(b.max_iterations); }},
      {"scenarios", "", "names of the scenarios bisected; default every scenario", false, nullptr,
       [](const B& b) { return json(b.scenarios); }},
  };
  return keys;
}

}  // namespace twip::experiment_schema
