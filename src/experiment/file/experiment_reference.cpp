// docs/experiment_files.md, generated from the declarations of experiment_schema.hpp, the
// controller-kind table and the disturbance table (tests/test_experiment_schema.cpp compares).
#include "../controller_kinds/kind.hpp"
#include "experiment_schema.hpp"
#include "twip/experiment/disturbance_kinds.hpp"

namespace twip {
namespace {

constexpr const char* kTableHead = "| key | default | unit | meaning |\n|---|---|---|---|\n";

template <class S>
std::string section(const std::string& title, const std::string& intro,
                    const schema::Section<S>& keys, const S& defaults = S{}) {
  return "## " + title + "\n\n" + intro + "\n\n" + kTableHead + schema::doc_rows(keys, defaults) + "\n";
}

std::string top_level() {
  std::string text = "## Top level\n\n| key | meaning |\n|---|---|\n";
  for (const experiment_schema::TopLevelKey& k : experiment_schema::top_level_keys())
    text += "| `" + k.name + "` | " + k.doc + " |\n";
  return text + "\n";
}

std::string controllers() {
  std::string text = section("Controllers", "Every entry of `controllers:` takes these keys "
                             "and those of its `type`; its entry in experiment.json holds the "
                             "same, every default filled in (format version 2, docs/io.md).",
                             experiment_schema::controller_keys());
  for (const ControllerKind& kind : controller_kinds()) {
    text += "### type: " + kind.name + "\n\n" + kind.doc + ". Example: `" + kind.example + "`\n\n";
    if (!kind.doc_rows.empty()) text += std::string(kTableHead) + kind.doc_rows + "\n";
  }
  return text;
}

std::string disturbances() {
  std::string text = "## Disturbances\n\nEvery entry of `disturbances:` has `type` and `" +
                     disturbance_start_key().name + "` (" + disturbance_start_key().unit + ", " +
                     disturbance_start_key().doc + ", required).\n\n";
  const Disturbance defaults;
  for (const DisturbanceKind& kind : disturbance_kinds()) {
    text += "### type: " + kind.name + "\n\n" + kind.doc + ".\n\n" + kTableHead;
    for (const DisturbanceKey& k : kind.keys)
      text += "| `" + k.name + "` | " +
              (k.required ? "required" : "`" + nlohmann::json(defaults.*k.member).dump() + "`") + " | " +
              k.unit + " | " + k.doc + " |\n";
    text += "\n";
  }
  return text;
}

constexpr const char* kReferenceIntro =
    "Each item of `scenario.reference`. Between points, v and heading_rate are constant (they "
    "step at a point's t) or, on the segment ending at a point with `ramp: true`, linear in t; "
    "s and heading are their exact integrals (linear, or quadratic on a ramp) and continue "
    "across a point unless it gives `s` or `heading` (then they step to it). Before the first "
    "point the reference is rest at the origin. Example: `[{t: 0}, {t: 1, v: 0.5, ramp: true}, "
    "{t: 4, v: 0}]` accelerates at 0.5 m/s^2 to 0.5 m/s at t = 1 s, drives 1.5 m and stops "
    "(a speed step) at s = 1.75 m, where it stays.";

constexpr const char* kParameters = R"(## Parameter names (sweeps, bisection)

- `robot.<robot-file key>`, `payload.mass`, `payload.height`
- `scenario.x0.<state>`, `scenario.duration`, `scenario.slope`, `scenario.voltage_offset.R`, `scenario.voltage_offset.L`
- `scenario.disturbances[i].<key of its type>` (`t` and the keys of the table above)
- `scenario.measurement.noise.<state>`, `scenario.measurement.delay`
- `scenario.reference[i].t|s|v|heading|heading_rate|ramp` (of the reference the controllers follow;
  `ramp` takes 0 or 1; an unset `s` or `heading` has its continuation as nominal value)
- `controller.control_dt`, `controller.saturation` (every controller); the kinds' own (their
  numeric keys; `[i]`: an item of a list key) change only the controllers of that kind (at least
  one must have it), and a point that changes one re-designs that controller there (on its
  design model, nominal robot; each point's robot with `redesign: per_point`):
)";

constexpr const char* kParametersAfterKinds = R"(- `controller.design_point.v|heading_rate|slope` (controllers with a `design_point`; an unset
  key swept starts from 0): each point re-trims and re-designs the controller there

A `scale` axis multiplies the nominal value; `range: [low, high]` with `count` spaces values
evenly. Bisection searches a `scenario.*` or `controller.*` parameter.

## On the command line

`twip run FILE --set KEY=VALUE` (repeatable, applied in order) sets any key path of the file
before it is read: `controllers[0].Q[0]=100`, `controllers[1].integral_weight=2000`,
`scenarios[1].duration=2`, `scenario.x0.pitch=0.2`, `model_options.accuracy=1e-9`,
`payload.mass=0.1`, `seed=7`. VALUE is a YAML value (`100`, `[1, 2]`, `{pitch: 0.1}`; a list
may drop its brackets: `controllers[0].Q=400,4,100,1,100,1`); the file's checks apply and
messages name the key path, the value and the `--set`. A missing mapping key on the way is
added (an unknown one is refused with a did-you-mean); an index names an item of the file's
list, or of the kind's default list for a controller key the entry does not give
(`controllers[0].Q[0]=100` on `{type: lqr}`: the default Q with Q[0] = 100). A robot parameter
is `robot.KEY=VALUE` (the sweeps' spelling) or a bare `KEY=VALUE` (`chassis_mass=1.5`), applied
after the file's `set:`; `twip simulate`, `trim`, `linearize`, `design`, `margins` and `export`
take only these.

`twip simulate`, `design` and `margins` take every key of the controller's kind as a flag,
`key_name` spelled `--key-name` (`--integral-weight 1000`, `--Q 400,4,100,1,100,1`,
`--anti-windup none`, `--C "[[..6..], [..6..]]"`), and `--control-dt`, `--saturation`,
`--design-model`. Each value is read as the YAML value of its key by the same reader (same
checks; messages name the flag); a flag of another kind is refused. `twip COMMAND --help` lists
each kind's flags.
)";

/// "  - pismc: `controller.balance_poles[i]`, ..." per kind with sweep parameters, from the kind table.
std::string kind_parameters() {
  std::string text;
  for (const ControllerKind& kind : controller_kinds()) {
    if (kind.parameter_names.empty()) continue;
    text += "  - " + kind.name + ":";
    for (size_t i = 0; i < kind.parameter_names.size(); ++i)
      text += std::string(i ? ", " : " ") + "`controller." + kind.parameter_names[i] + "`";
    text += "\n";
  }
  return text;
}

}  // namespace

std::string experiment_file_reference() {
  namespace keys = experiment_schema;
  return "# Experiment file keys\n\n"
         "Generated from the schema declarations (src/experiment/file/experiment_schema*.cpp, "
         "src/experiment/controller_kinds/, src/experiment/file/disturbance_kinds.cpp); "
         "tests/test_experiment_schema.cpp fails when this file differs. README.md has a worked example; every key is optional unless "
         "marked required.\n\n" +
         top_level() +
         section("Scenario", "`scenario:` or each item of `scenarios:`.", keys::scenario_keys()) +
         section("Measurement", "`scenario.measurement`.", keys::measurement_keys()) +
         section("Excitation", "`scenario.excitation` (docs/identification.md, \"Excitation\").",
                 keys::excitation_keys()) +
         section("Reference points", kReferenceIntro,
                 keys::reference_point_keys()) +
         disturbances() + controllers() +
         section("Payload", "`payload:`.", keys::payload_keys()) +
         section("Model options", "`model_options:`.", keys::model_options_keys()) +
         section("Bisection", "`bisection:` one search, or a list of searches (e.g. the largest push "
                 "on one scenario and the largest tilt on another). Each scenario is bisected by "
                 "at most one search; a search without `scenarios` takes every scenario, so it "
                 "must then be the only one. bisection.csv has a `param` column.",
                 keys::bisection_keys()) +
         section("Sweep axes", "Each item of `sweeps:`: `param` and exactly one of `values`, "
                 "`scale` or `range` (with `count`). The grid is their product, first axis slowest.",
                 keys::sweep_axis_keys()) +
         section("Sampling", "`sampling:`.", keys::sampling_keys()) +
         section("Animations", "Each item of `animations:` (needs `trajectories: all`).",
                 keys::animation_keys()) +
         section("Regions of attraction", "`roa:` (docs/robustness.md): for every controller on "
                 "each of `models`, what `twip roa` prints with these settings, in roa.json; "
                 "the report tabulates the ray limits, the certified extents and the volume, "
                 "and draws the slices.", keys::roa_keys()) +
         section("Recovery criterion", "`roa.criterion`.", keys::recovery_criterion_keys()) +
         section("Recovery maps", "Each item of `roa.slices` (`twip roa --slice`).",
                 keys::roa_slice_keys()) +
         section("Region volume", "`roa.volume` (`twip roa --box`).", keys::roa_volume_keys()) +
         section("Parametric robustness", "`robustness:` (docs/robustness.md): for every "
                 "controller, what `twip robustness --model exact --vary VARY` prints, in "
                 "robustness.json; the report tabulates the bounds and the destabilising points.",
                 keys::robustness_keys()) +
         kParameters + kind_parameters() + kParametersAfterKinds;
}

}  // namespace twip
