#include "twip/experiment/controller_spec.hpp"

#include <cmath>
#include <memory>
#include <set>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "twip/controllers/pismc.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/input_file.hpp"

namespace twip {

ControllerSpec::ControllerSpec() : sliding_surface(paper_sliding_surface()) {}

namespace {

std::string key_of(const ControllerSpec& spec, const std::string& key) {
  return spec.key_path.empty() ? key : spec.key_path + "." + key;
}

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

}  // namespace

GainMatrix design_gain(const ControllerSpec& spec, const LinearModel& design,
                       const std::string& source) {
  if (spec.type == "none") return GainMatrix::Zero();
  if (spec.type == "gains") return read_gain_file(spec.gains_file);
  try {
    if (spec.type == "lqr") {
      if (spec.lqr_q.size() != 6 || spec.lqr_r.size() != 2)
        throw input_error(source, key_of(spec, "Q"), spec.label, "Q needs 6 and R 2 diagonal weights");
      Eigen::VectorXd q(6), r(2);
      for (int i = 0; i < 6; ++i) q[i] = spec.lqr_q[i];
      for (int i = 0; i < 2; ++i) r[i] = spec.lqr_r[i];
      for (int i = 0; i < 6; ++i)
        if (!(q[i] >= 0.0) || !std::isfinite(q[i]))
          throw input_error(source, key_of(spec, "Q[" + std::to_string(i) + "]"), format_number(q[i]),
                            "LQR state weights must be finite and >= 0");
      for (int i = 0; i < 2; ++i)
        if (!(r[i] > 0.0) || !std::isfinite(r[i]))
          throw input_error(source, key_of(spec, "R[" + std::to_string(i) + "]"), format_number(r[i]),
                            "LQR input weights must be finite and > 0");
      return lqr(design.A, design.B, q.asDiagonal().toDenseMatrix(),
                 r.asDiagonal().toDenseMatrix())
          .K;
    }
    if (spec.placement == "decoupled")
      return place_decoupled(design.A, design.B,
                             as_poles(spec.balance_poles, 4, source, key_of(spec, "balance_poles")),
                             as_poles(spec.heading_poles, 2, source, key_of(spec, "heading_poles")));
    if (spec.placement == "slicot")
      return place(design.A, design.B, as_poles(spec.poles, 6, source, key_of(spec, "poles")));
    throw input_error(source, key_of(spec, "placement"), spec.placement,
                      "expected decoupled or slicot");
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
  if (!(o.boundary_layer >= 0.0) || !std::isfinite(o.boundary_layer))
    throw input_error(source, key_of(spec, "boundary_layer"), format_number(o.boundary_layer),
                      "must be >= 0");
}

std::unique_ptr<Controller> build_controller_with_gain(const ControllerSpec& spec,
                                                       const GainMatrix& K,
                                                       const LinearModel& design,
                                                       const std::string& source) {
  validate_controller_options(spec, source);
  const ControllerOptions& o = spec.options;
  if (spec.type == "none") return std::make_unique<ZeroVoltage>(o);
  if (spec.type == "gains" || spec.type == "pp" || spec.type == "lqr")
    return std::make_unique<StateFeedback>(spec.label, K, o);
  if (spec.type == "pismc") {
    PismcDesign d{design.A, design.B, K, spec.sliding_surface, spec.eta};
    try {
      return std::make_unique<Pismc>(d, o);
    } catch (const std::invalid_argument& e) {
      std::string c;
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 6; ++j)
          c += (j == 0 ? (i == 0 ? "[[" : "], [") : ", ") + format_number(spec.sliding_surface(i, j));
      throw input_error(source, key_of(spec, "C"), c + "]]",
                        std::string(e.what()) + " (controller " + spec.label + ")");
    }
  }
  throw input_error(source, key_of(spec, "type"), spec.type,
                    "unknown controller; expected none, pp, pismc, lqr or gains:FILE");
}

}  // namespace twip
