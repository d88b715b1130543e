// Controller kind "pismc": proportional-integral sliding mode control (twip/controllers/pismc.hpp).
#include <stdexcept>

#include "integral_keys.hpp"
#include "twip/controllers/pismc.hpp"
#include "twip/errors.hpp"
#include "twip/io/results.hpp"

namespace twip {

PismcOptions::PismcOptions() : sliding_surface(paper_sliding_surface()) {}

namespace {

using O = PismcOptions;

const std::vector<std::string>& pismc_anti_windup_names() {
  static const std::vector<std::string> names{"none", "back_calculation"};
  return names;
}

Eigen::Matrix<double, 2, 6> read_matrix_2x6(const schema::Field& f) {
  f.require_sequence();
  if (f.node.size() != 2) f.fail("expected 2 rows of 6 numbers");
  Eigen::Matrix<double, 2, 6> m;
  for (size_t i = 0; i < 2; ++i) {
    const std::vector<double> row = f.item(i).numbers();
    if (row.size() != 6) f.item(i).fail("expected 6 numbers");
    for (int j = 0; j < 6; ++j) m(i, j) = row[j];
  }
  return m;
}

std::string matrix_text(const Eigen::Matrix<double, 2, 6>& C) {
  std::string c;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 6; ++j)
      c += (j == 0 ? (i == 0 ? "[[" : "], [") : ", ") + format_number(C(i, j));
  return c + "]]";
}

schema::Section<O> pismc_keys() {
  schema::Section<O> keys = schema::nested<O>(pole_placement_keys(), &O::placement);
  keys.push_back(schema::number<O>("eta", &O::eta, "1/s",
                                   "reaching gain: sigma' = -eta^2 sgn(sigma), > 0",
                                   [](const schema::Field& f, double v) {
                                     if (!(v > 0)) f.fail("must be > 0");
                                   }));
  keys.push_back({"C", "", "sliding surface, 2 rows of 6 numbers (C B nonsingular); default the paper's",
                  false, [](const schema::Field& f, O& o) { o.sliding_surface = read_matrix_2x6(f); },
                  [](const O& o) { return to_json(Eigen::MatrixXd(o.sliding_surface)); }});
  keys.push_back(schema::number<O>("boundary_layer", &O::boundary_layer, "",
                                   "phi: sat(sigma/phi) instead of sgn(sigma); 0 = sgn, >= 0",
                                   [](const schema::Field& f, double v) {
                                     if (v < 0) f.fail("must be >= 0");
                                   }));
  keys.push_back(schema::choice<O>(
      "anti_windup", &O::anti_windup, pismc_anti_windup_names(),
      "of z under saturation: \"none\" (the paper's z' = C (A - B K) e) or "
      "\"back_calculation\" (z' += C B (sat(u) - u), keeps sigma' = -eta^2 sgn(sigma))"));
  return keys;
}

std::unique_ptr<Controller> build(const ControllerSpec& spec, const GainMatrix& K,
                                  const LinearModel& design, const std::string& source) {
  const O& o = spec.kind<O>();
  const PismcDesign d{design.A,         design.B,          K,
                      o.sliding_surface, o.eta,             o.boundary_layer,
                      o.anti_windup == "back_calculation"};
  try {
    return std::make_unique<Pismc>(d, spec.options);
  } catch (const std::invalid_argument& e) {
    throw input_error(source, key_of(spec, "C"), matrix_text(o.sliding_surface),
                      std::string(e.what()) + " (controller " + spec.label + ")");
  }
}

}  // namespace

ControllerKind pismc_kind() {
  ControllerKind kind = make_kind<O>(
      "pismc", "proportional-integral sliding mode control on a pole-placement K",
      "{name: sm, type: pismc, eta: 100, boundary_layer: 0.5, control_dt: 0.001}", pismc_keys());
  kind.design_gain = [](const ControllerSpec& spec, const LinearModel& design,
                        const std::string& source) {
    return place_poles(spec.kind<O>().placement, spec, design, source);
  };
  kind.build = build;

  kind.validate = [](const ControllerSpec& spec, const std::string& source) {
    const O& o = spec.kind<O>();
    if (!(o.boundary_layer >= 0.0) || !std::isfinite(o.boundary_layer))
      throw input_error(source, key_of(spec, "boundary_layer"), format_number(o.boundary_layer),
                        "must be >= 0");
    if (!(o.eta > 0.0) || !std::isfinite(o.eta))
      throw input_error(source, key_of(spec, "eta"), format_number(o.eta), "must be > 0");
    validate_pole_placement(o.placement, spec, source);
  };
  // sgn switching makes a continuous loop's right-hand side discontinuous: unless a boundary
  // layer smooths it, PISMC runs on the command line as a 1 kHz digital controller by default.
  kind.default_control_dt = [](const schema::Field& keys) {
    return keys.has("boundary_layer") ? 0.0 : 0.001;
  };
  return kind;
}

}  // namespace twip
