// Controller kind "pp": state feedback by pole placement (also the K inside pismc).
#include <cmath>

#include "kind.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"

namespace twip {
namespace {

Eigen::VectorXcd as_poles(const std::vector<double>& values, size_t count,
                          const std::string& source, const std::string& key) {
  std::string text = "[";
  for (size_t i = 0; i < values.size(); ++i) text += (i ? "," : "") + format_number(values[i]);
  text += "]";
  if (values.size() != count)
    throw input_error(source, key, text, "needs " + std::to_string(count) + " poles");
  Eigen::VectorXcd poles(count);
  for (size_t i = 0; i < count; ++i) {
    if (!(values[i] < 0.0) || !std::isfinite(values[i]))
      throw input_error(source, key, text, "poles must be finite and negative (real)");
    poles[i] = values[i];
  }
  return poles;
}

const std::vector<std::string>& placement_names() {
  static const std::vector<std::string> names{"decoupled", "slicot"};
  return names;
}

/// A pole list of one placement (`placement` is read first): a value other than the default
/// under the other placement would do nothing, so it is refused (the default is what
/// experiment.json writes, and reads back).
schema::Key<PolePlacementOptions> poles_of(const std::string& placement, std::string name,
                                           std::vector<double> PolePlacementOptions::*member,
                                           size_t count, std::string doc) {
  schema::Key<PolePlacementOptions> key =
      schema::numbers<PolePlacementOptions>(std::move(name), member, count, "1/s", std::move(doc));
  key.read = [read = key.read, placement, member](const schema::Field& f, PolePlacementOptions& o) {
    const std::string used = o.placement;
    read(f, o);
    if (used != placement && o.*member != PolePlacementOptions{}.*member)
      f.fail("applies to placement " + placement + ", not " + used +
             (placement == "slicot" ? " (which takes balance_poles and heading_poles)"
                                    : " (which takes poles)"));
  };
  return key;
}

}  // namespace

schema::Section<PolePlacementOptions> pole_placement_keys() {
  using O = PolePlacementOptions;
  return {schema::choice<O>(
              "placement", &O::placement, placement_names(),
              "`decoupled` (balance and heading poles on the sum and difference voltages) or "
              "`slicot` (SB01BD multi-input placement of `poles`)"),
          poles_of("decoupled", "balance_poles", &O::balance_poles, 4,
                   "decoupled: poles of (s, v, pitch, pitch_rate), negative"),
          poles_of("decoupled", "heading_poles", &O::heading_poles, 2,
                   "decoupled: poles of (heading, heading_rate), negative"),
          poles_of("slicot", "poles", &O::poles, 6, "slicot: the six poles, negative")};
}

void validate_pole_placement(const PolePlacementOptions& o, const ControllerSpec& spec,
                             const std::string& source) {
  as_poles(o.poles, 6, source, key_of(spec, "poles"));
  as_poles(o.balance_poles, 4, source, key_of(spec, "balance_poles"));
  as_poles(o.heading_poles, 2, source, key_of(spec, "heading_poles"));
}

GainMatrix place_poles(const PolePlacementOptions& o, const ControllerSpec& spec,
                       const LinearModel& design, const std::string& source) {
  if (o.placement == "slicot")
    return place(design.A, design.B, as_poles(o.poles, 6, source, key_of(spec, "poles")));
  if (o.placement != "decoupled")
    throw input_error(source, key_of(spec, "placement"), o.placement, "expected decoupled or slicot");
  return place_decoupled(design.A, design.B,
                         as_poles(o.balance_poles, 4, source, key_of(spec, "balance_poles")),
                         as_poles(o.heading_poles, 2, source, key_of(spec, "heading_poles")));
}

ControllerKind pole_placement_kind() {
  ControllerKind kind = make_kind<PolePlacementOptions>(
      "pp", "state feedback u = -K e with K from pole placement",
      "{name: pp, type: pp, placement: decoupled, balance_poles: [-1, -9, -50, -80], "
      "heading_poles: [-100, -150]}",
      pole_placement_keys());
  kind.design_gain = [](const ControllerSpec& spec, const LinearModel& design,
                        const std::string& source) {
    return place_poles(spec.kind<PolePlacementOptions>(), spec, design, source);
  };
  kind.build = [](const ControllerSpec& spec, const GainMatrix& K, const LinearModel&,
                  const std::string&) -> std::unique_ptr<Controller> {
    return std::make_unique<StateFeedback>(spec.label, K, spec.options);
  };

  kind.validate = [](const ControllerSpec& spec, const std::string& source) {
    validate_pole_placement(spec.kind<PolePlacementOptions>(), spec, source);
  };
  return kind;
}

}  // namespace twip
