// Controller kind "none": zero volts (shorted motors) plus the loop's voltage offset.
#include "kind.hpp"
#include "twip/controllers/state_feedback.hpp"

namespace twip {

ControllerKind none_kind() {
  ControllerKind kind = make_kind<NoOptions>("none", "zero volts (shorted motors)",
                                             "{name: off, type: none}", {});
  kind.design_gain = [](const ControllerSpec&, const LinearModel&, const std::string&) {
    return GainMatrix(GainMatrix::Zero());
  };
  kind.build = [](const ControllerSpec& spec, const GainMatrix&, const LinearModel&,
                  const std::string&) -> std::unique_ptr<Controller> {
    return std::make_unique<ZeroVoltage>(spec.options);
  };
  return kind;
}

}  // namespace twip
