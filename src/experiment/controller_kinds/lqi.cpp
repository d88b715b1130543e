// Controller kind "lqi": LQR with integral action on s and anti-windup (twip/controllers/lqi.hpp).

#include "integral_keys.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip {
namespace {

struct LqiOptions : KindOptions<LqiOptions> {
  LqrWeights lqr;
  /// Bryson's rule for xi = int (s - s_ref) dt: 1 / (0.03 m s)^2.
  double integral_weight = 1000.0;
  std::string anti_windup = "conditional";  ///< "conditional" or "none"
};
using O = LqiOptions;

}  // namespace

const std::vector<std::string>& anti_windup_names() {
  static const std::vector<std::string> names{"conditional", "none"};
  return names;
}

nlohmann::json integral_design_json(const Controller& state_law) {
  const auto* lqi = dynamic_cast<const Lqi*>(&state_law);
  if (!lqi) return nlohmann::json::object();
  const Eigen::Vector2d& k = lqi->gain().integral_gain;
  return {{"integral_gain", {k[0], k[1]}}};
}

LqiGain lqi_gain_of(const LqrWeights& w, double integral_weight, const LinearModel& model) {
  const Eigen::Matrix<double, 6, 1> q = Eigen::Map<const Eigen::VectorXd>(w.Q.data(), 6);
  const Eigen::Vector2d r = Eigen::Map<const Eigen::VectorXd>(w.R.data(), 2);
  return lqi_gain(model, q.asDiagonal().toDenseMatrix(), integral_weight,
                  r.asDiagonal().toDenseMatrix());
}

namespace {

schema::Section<O> lqi_keys() {
  schema::Section<O> keys = schema::nested<O>(lqr_weight_keys(), &O::lqr);
  keys.push_back(schema::number<O>("integral_weight", &O::integral_weight, "1/(m s)^2",
                                   "weight of xi = int (s - s_ref) dt in the augmented LQR, > 0",
                                   [](const schema::Field& f, double v) {
                                     if (!(v > 0)) f.fail("must be > 0");
                                   }));
  keys.push_back(schema::choice<O>("anti_windup", &O::anti_windup, anti_windup_names(),
                               "\"conditional\" (hold xi while integrating would deepen "
                               "saturation) or \"none\""));
  return keys;
}

LqiGain design(const O& o, const LinearModel& model) {
  return lqi_gain_of(o.lqr, o.integral_weight, model);
}

}  // namespace

ControllerKind lqi_kind() {
  ControllerKind kind = make_kind<O>(
      "lqi", "LQR on the state and int (s - s_ref) dt, with conditional-integration anti-windup",
      "{name: lqi, type: lqi, integral_weight: 1000, anti_windup: conditional}", lqi_keys());
  kind.design_gain = [](const ControllerSpec& spec, const LinearModel& model,
                        const std::string&) { return design(spec.kind<O>(), model).K; };
  kind.build = [](const ControllerSpec& spec, const GainMatrix&, const LinearModel& model,
                  const std::string&) -> std::unique_ptr<Controller> {
    const O& o = spec.kind<O>();
    return std::make_unique<Lqi>(spec.label, design(o, model), o.anti_windup == "conditional",
                                 spec.options);
  };
  kind.design_json = integral_design_json;

  kind.validate = [](const ControllerSpec& spec, const std::string& source) {
    const O& o = spec.kind<O>();
    validate_lqr_weights(o.lqr, spec, source);
    if (!(o.integral_weight > 0.0) || !std::isfinite(o.integral_weight))
      throw input_error(source, key_of(spec, "integral_weight"), format_number(o.integral_weight),
                        "must be > 0");
  };
  return kind;
}

}  // namespace twip
