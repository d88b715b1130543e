// Controller kind "complementary": the lqr kind's gain on a complementary pitch filter (gyro +
// accelerometer) with wheel odometry (twip/estimation/complementary.hpp).
#include <stdexcept>

#include "integral_keys.hpp"
#include "sensing_keys.hpp"
#include "twip/errors.hpp"
#include "twip/controllers/lqi.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/estimation/complementary.hpp"
#include "twip/format.hpp"

namespace twip {
namespace {

struct ComplementaryOptions : KindOptions<ComplementaryOptions> {
  LqrWeights lqr;
  SensingOptions sensing;
  double time_constant_s = ComplementaryTuning{}.time_constant_s;      ///< s
  double velocity_filter_s = ComplementaryTuning{}.velocity_filter_s;  ///< s
  std::string motion_terms = "compensate";  ///< "compensate" or "ignore"
  double integral_weight = 0.0;  ///< 0: the LQR gain; > 0: LQI (lqi kind) on the estimate
};
using O = ComplementaryOptions;

const std::vector<std::string>& motion_terms_names() {
  static const std::vector<std::string> names{"compensate", "ignore"};
  return names;
}

schema::Section<O> complementary_keys() {
  schema::Section<O> keys = lqr_and_sensing_keys<O>();
  keys.push_back(schema::number<O>(
      "time_constant", &O::time_constant_s, "s",
      "crossover of the pitch filter: the gyro above 1/tau, the accelerometer below, > 0",
      [](const schema::Field& f, double v) {
        if (!(v > 0)) f.fail("must be > 0");
      }));
  keys.push_back(schema::number<O>(
      "velocity_filter", &O::velocity_filter_s, "s",
      "time constant of the low-pass on the encoders' differenced velocity, >= 0 (0 = raw)",
      [](const schema::Field& f, double v) {
        if (!(v >= 0)) f.fail("must be >= 0");
      }));
  keys.push_back(schema::number<O>(
      "integral_weight", &O::integral_weight, "1/(m s)^2",
      "0: the lqr gain on the estimate; > 0: the lqi kind's gain and conditional anti-windup "
      "with this weight of int (s - s_ref) dt",
      [](const schema::Field& f, double v) {
        if (!(v >= 0)) f.fail("must be >= 0");
      }));
  keys.push_back(schema::choice<O>("motion_terms", &O::motion_terms, motion_terms_names(),
                               "\"compensate\" (subtract the linear model's v' + h pitch'' "
                               "from accel_x) or \"ignore\" (take accel_x as gravity alone)"));
  return keys;
}

/// The full-state law on the estimate: the lqr gain K, or LQI with anti-windup.
std::shared_ptr<const Controller> state_law(const ControllerSpec& spec, const GainMatrix& K,
                                            const LinearModel& design) {
  const O& o = spec.kind<O>();
  if (!(o.integral_weight > 0.0)) return std::make_shared<StateFeedback>(spec.label, K, spec.options);
  return std::make_shared<Lqi>(spec.label, lqi_gain_of(o.lqr, o.integral_weight, design), true, spec.options);
}

std::unique_ptr<Controller> build(const ControllerSpec& spec, const GainMatrix& K,
                                  const LinearModel& design, const std::string& source) {
  require_sampled(spec, source);
  const O& o = spec.kind<O>();
  try {
    const ComplementaryTuning tuning{o.time_constant_s, o.motion_terms == "compensate",
                                     o.velocity_filter_s};
    ComplementaryDesign d = design_complementary(design, tuning, o.sensing.sensor_set(),
                                                 estimator_geometry(spec), spec.options.sample_period_s);
    return std::make_unique<ComplementaryController>(spec.label, std::move(d),
                                                     state_law(spec, K, design),
                                                     o.sensing.sensor_set(), spec.options);
  } catch (const std::invalid_argument& e) {
    throw input_error(source, key_of(spec, "type"), spec.type, e.what());
  }
}

}  // namespace

namespace {

/// The filter constants as `twip design` prints them (docs/estimation.md): tau and the
/// accelerometer's weight a = tau / (tau + T_a), the velocity filter and b = T_e / (filter +
/// T_e), the motion terms, the geometry; and the LQI gain of an integrating state law.
nlohmann::json complementary_design_json(const Controller& controller) {
  const auto& c = dynamic_cast<const ComplementaryController&>(controller);
  const ComplementaryDesign& d = c.design();
  const double T = c.options().sample_period_s;
  const double Ta = T * static_cast<double>(d.schedule.accel);
  const double Te = T * static_cast<double>(d.schedule.encoder);
  nlohmann::json out = integral_design_json(c.state_law());
  out["complementary"] = {
      {"time_constant_s", d.tuning.time_constant_s},
      {"accel_weight_a", d.tuning.time_constant_s / (d.tuning.time_constant_s + Ta)},
      {"accel_period_s", Ta},
      {"velocity_filter_s", d.tuning.velocity_filter_s},
      {"velocity_weight_b", Te / (d.tuning.velocity_filter_s + Te)},
      {"encoder_period_s", Te},
      {"motion_terms", d.tuning.compensate_motion ? "compensate" : "ignore"},
      {"geometry", {{"wheel_radius", d.geometry.wheel_radius_m},
                    {"wheel_track", d.geometry.wheel_track_m},
                    {"gravity", d.geometry.gravity_mps2}}}};
  return out;
}

}  // namespace

ControllerKind complementary_kind() {
  ControllerKind kind = make_kind<O>(
      "complementary",
      "the lqr gain on a complementary pitch filter (gyro + accelerometer) and wheel odometry",
      "{name: complementary, type: complementary, control_dt: 0.005, time_constant: 0.5, "
      "motion_terms: ignore, gyro_noise: 0.005, accel_noise: 0.05, encoder_counts: 1024}",
      complementary_keys());
  kind.design_gain = [](const ControllerSpec& spec, const LinearModel& design,
                        const std::string&) {
    const O& o = spec.kind<O>();
    return o.integral_weight > 0.0 ? lqi_gain_of(o.lqr, o.integral_weight, design).K
                                   : lqr_gain(o.lqr, design);
  };
  kind.build = build;
  kind.design_json = complementary_design_json;

  kind.validate = [](const ControllerSpec& spec, const std::string& source) {
    const O& o = spec.kind<O>();
    validate_lqr_and_sensing(o.lqr, o.sensing, spec, source);
    if (!(o.time_constant_s > 0.0) || !std::isfinite(o.time_constant_s))
      throw input_error(source, key_of(spec, "time_constant"), format_number(o.time_constant_s),
                        "must be > 0");
    if (!(o.integral_weight >= 0.0) || !std::isfinite(o.integral_weight))
      throw input_error(source, key_of(spec, "integral_weight"), format_number(o.integral_weight),
                        "must be >= 0");
    if (!(o.velocity_filter_s >= 0.0) || !std::isfinite(o.velocity_filter_s))
      throw input_error(source, key_of(spec, "velocity_filter"),
                        format_number(o.velocity_filter_s), "must be >= 0");
  };
  kind.default_control_dt = [](const schema::Field&) { return 0.005; };
  return kind;
}

}  // namespace twip
