// Controller kind "complementary": the lqr kind's gain on a complementary pitch filter (gyro +
// accelerometer) with wheel odometry (twip/estimation/complementary.hpp).
#include <stdexcept>

#include "sensing_keys.hpp"
#include "twip/errors.hpp"
#include "twip/estimation/complementary.hpp"
#include "twip/format.hpp"

namespace twip {
namespace {

struct ComplementaryOptions : KindOptions<ComplementaryOptions> {
  LqrWeights lqr;
  SensingOptions sensing;
  double time_constant_s = 0.5;            ///< crossover tau of the pitch filter, s
  std::string motion_terms = "compensate";  ///< "compensate" or "ignore"
};
using O = ComplementaryOptions;

const std::vector<std::string>& motion_terms_names() {
  static const std::vector<std::string> names{"compensate", "ignore"};
  return names;
}

schema::Section<O> complementary_keys() {
  schema::Section<O> keys = schema::nested<O>(lqr_weight_keys(), &O::lqr);
  for (auto& key : schema::nested<O>(sensing_keys(), &O::sensing)) keys.push_back(key);
  keys.push_back(schema::number<O>(
      "time_constant", &O::time_constant_s, "s",
      "crossover of the pitch filter: the gyro above 1/tau, the accelerometer below, > 0",
      [](const schema::Field& f, double v) {
        if (!(v > 0)) f.fail("must be > 0");
      }));
  keys.push_back({"motion_terms", "",
                  "\"compensate\" (subtract the linear model's v' + h pitch'' from accel_x) or "
                  "\"ignore\" (take accel_x as gravity alone)",
                  false,
                  [](const schema::Field& f, O& o) {
                    o.motion_terms = f.string();
                    bool known = false;
                    for (const std::string& name : motion_terms_names())
                      known |= name == o.motion_terms;
                    if (!known) f.fail("expected " + one_of(motion_terms_names()));
                  },
                  [](const O& o) { return nlohmann::json(o.motion_terms); }});
  return keys;
}

std::unique_ptr<Controller> build(const ControllerSpec& spec, const GainMatrix& K,
                                  const LinearModel& design, const std::string& source) {
  require_sampled(spec, source);
  const O& o = spec.kind<O>();
  try {
    ComplementaryDesign d = design_complementary(
        design, K, o.time_constant_s, o.motion_terms == "compensate", o.sensing.sensor_set(),
        o.sensing.geometry, spec.options.sample_period_s);
    return std::make_unique<ComplementaryController>(spec.label, std::move(d),
                                                     o.sensing.sensor_set(), spec.options);
  } catch (const std::invalid_argument& e) {
    throw input_error(source, key_of(spec, "type"), spec.type, e.what());
  }
}

}  // namespace

ControllerKind complementary_kind() {
  ControllerKind kind = make_kind<O>(
      "complementary",
      "the lqr gain on a complementary pitch filter (gyro + accelerometer) and wheel odometry",
      "{name: cf, type: complementary, control_dt: 0.005, time_constant: 0.5, "
      "motion_terms: ignore, gyro_noise: 0.005, accel_noise: 0.05, encoder_counts: 1024}",
      complementary_keys());
  kind.design_gain = [](const ControllerSpec& spec, const LinearModel& design,
                        const std::string&) { return lqr_gain(spec.kind<O>().lqr, design); };
  kind.build = build;
  kind.parameter = [](ControllerKindOptions& options, const std::string& name) -> double* {
    O& o = dynamic_cast<O&>(options);
    if (name == "time_constant") return &o.time_constant_s;
    if (double* sensing = sensing_parameter(o.sensing, name)) return sensing;
    return indexed_option(name, {{"Q", &o.lqr.Q}, {"R", &o.lqr.R}});
  };
  kind.validate = [](const ControllerSpec& spec, const std::string& source) {
    const O& o = spec.kind<O>();
    validate_lqr_weights(o.lqr, spec, source);
    validate_sensing(o.sensing, spec, source);
    if (!(o.time_constant_s > 0.0) || !std::isfinite(o.time_constant_s))
      throw input_error(source, key_of(spec, "time_constant"), format_number(o.time_constant_s),
                        "must be > 0");
  };
  kind.default_control_dt = [](const CommandLineFlags&) { return 0.005; };
  return kind;
}

}  // namespace twip
