#include "twip/experiment/controller_spec.hpp"

#include <cmath>
#include <memory>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "kind.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/input_file.hpp"

namespace twip {
namespace {

const ControllerKind& kind_of(const ControllerSpec& spec, const std::string& source) {
  const ControllerKind* kind = find_controller_kind(spec.type);
  if (!kind) unknown_controller_kind(spec, source);
  return *kind;
}

}  // namespace

ControllerSpec::ControllerSpec(const ControllerSpec& other)
    : label(other.label),
      type(other.type),
      design_model(other.design_model),
      options(other.options),
      design_point(other.design_point),
      redesign_per_point(other.redesign_per_point),
      key_path(other.key_path),
      design_robot(other.design_robot),
      kind_options_(other.kind_options_ ? other.kind_options_->clone() : nullptr),
      kind_options_type_(other.kind_options_type_) {}

ControllerSpec& ControllerSpec::operator=(const ControllerSpec& other) {
  if (this != &other) *this = ControllerSpec(other);
  return *this;
}

const ControllerKindOptions& ControllerSpec::kind_options() const {
  if (kind_options_ && kind_options_type_ == type) return *kind_options_;
  return *kind_of(*this, "controller").defaults;
}

ControllerKindOptions& ControllerSpec::kind_options() {
  if (!kind_options_ || kind_options_type_ != type) {
    kind_options_ = kind_of(*this, "controller").defaults->clone();
    kind_options_type_ = type;
  }
  return *kind_options_;
}

GainMatrix design_gain(const ControllerSpec& spec, const LinearModel& design,
                       const std::string& source) {
  const ControllerKind& kind = kind_of(spec, source);
  try {
    return kind.design_gain(spec, design, source);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw input_error(source, key_of(spec, "type"), spec.type,
                      "design of " + spec.label + " failed: " + e.what());
  }
}

std::unique_ptr<Controller> build_controller(const ControllerSpec& spec, const LinearModel& design,
                                             const std::string& source) {
  return build_controller_with_gain(spec, design_gain(spec, design, source), design, source);
}

void validate_controller_options(const ControllerSpec& spec, const std::string& source) {
  const ControllerOptions& o = spec.options;
  if (!(o.saturation_V >= 0.0) || !std::isfinite(o.saturation_V))
    throw input_error(source, key_of(spec, "saturation"), format_number(o.saturation_V), "must be >= 0 V");
  if (!(o.sample_period_s >= 0.0) || !std::isfinite(o.sample_period_s))
    throw input_error(source, key_of(spec, "control_dt"), format_number(o.sample_period_s),
                      "must be >= 0 s (0 = continuous)");
  const ControllerKind& kind = kind_of(spec, source);
  if (kind.validate) kind.validate(spec, source);
}

std::unique_ptr<Controller> build_controller_with_gain(const ControllerSpec& spec,
                                                       const GainMatrix& K,
                                                       const LinearModel& design,
                                                       const std::string& source) {
  validate_controller_options(spec, source);
  return kind_of(spec, source).build(spec, K, design, source);
}

}  // namespace twip
