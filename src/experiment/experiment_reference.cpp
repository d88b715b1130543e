// docs/experiment_files.md, generated from the declarations of experiment_schema.hpp, the
// controller-kind table and the disturbance table (tests/test_experiment_schema.cpp compares).
#include "controller_kinds/kind.hpp"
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
                             "and those of its `type`.", experiment_schema::controller_keys());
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

constexpr const char* kParameters = R"(## Parameter names (sweeps, bisection)

- `robot.<robot-file key>`, `payload.mass`, `payload.height`
- `scenario.x0.<state>`, `scenario.duration`, `scenario.slope`, `scenario.voltage_offset.R`, `scenario.voltage_offset.L`
- `scenario.disturbances[i].<key of its type>` (`t` and the keys of the table above)
- `scenario.measurement.noise.<state>`, `scenario.measurement.delay`
- `controller.control_dt`, `controller.saturation` (every controller), `controller.boundary_layer` (pismc
  controllers; on the others the value is checked but changes nothing)

A `scale` axis multiplies the nominal value; `range: [low, high]` with `count` spaces values
evenly. Bisection searches a `scenario.*` or `controller.*` parameter.
)";

}  // namespace

std::string experiment_file_reference() {
  namespace keys = experiment_schema;
  return "# Experiment file keys\n\n"
         "Generated from the schema declarations (src/experiment/experiment_schema*.cpp, "
         "controller_kinds/, disturbance_kinds.cpp); tests/test_experiment_schema.cpp fails "
         "when this file differs. README.md has a worked example; every key is optional unless "
         "marked required.\n\n" +
         top_level() +
         section("Scenario", "`scenario:` or each item of `scenarios:`.", keys::scenario_keys()) +
         section("Measurement", "`scenario.measurement`.", keys::measurement_keys()) +
         section("Reference points", "Each item of `scenario.reference`: piecewise linear.",
                 keys::reference_point_keys()) +
         disturbances() + controllers() +
         section("Payload", "`payload:`.", keys::payload_keys()) +
         section("Model options", "`model_options:`.", keys::model_options_keys()) +
         section("Bisection", "`bisection:`.", keys::bisection_keys()) +
         section("Sweep axes", "Each item of `sweeps:`: `param` and exactly one of `values`, "
                 "`scale` or `range` (with `count`). The grid is their product, first axis slowest.",
                 keys::sweep_axis_keys()) +
         section("Sampling", "`sampling:`.", keys::sampling_keys()) +
         section("Animations", "Each item of `animations:` (needs `trajectories: all`).",
                 keys::animation_keys()) +
         kParameters;
}

}  // namespace twip
