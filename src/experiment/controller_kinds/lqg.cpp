// Controller kind "lqg": the lqr kind's gain on a steady-state Kalman filter of an IMU and
// wheel encoders (twip/estimation/lqg.hpp).
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "integral_keys.hpp"
#include "sensing_keys.hpp"
#include "twip/errors.hpp"
#include "twip/estimation/lqg.hpp"
#include "twip/format.hpp"
#include "twip/io/results.hpp"

namespace twip {
namespace {

struct LqgOptions : KindOptions<LqgOptions> {
  LqrWeights lqr;
  SensingOptions sensing;
  double process_noise_V = ProcessNoise{}.input_V;  ///< the filter's W (ProcessNoise), V
  /// q_i of xi = int (s_k|k - s_ref) dt in the LQI design; 0 = no integral action (LQG).
  double integral_weight = 0.0;
  std::string anti_windup = "conditional";  ///< of the integral action: "conditional", "none"
};
using O = LqgOptions;

schema::Section<O> lqg_keys() {
  schema::Section<O> keys = lqr_and_sensing_keys<O>();
  keys.push_back(schema::number<O>(
      "process_noise", &O::process_noise_V, "V",
      "the filter's model noise: a random voltage of this std on each motor per sample, > 0",
      [](const schema::Field& f, double v) {
        if (!(v > 0)) f.fail("must be > 0");
      }));
  keys.push_back(schema::number<O>(
      "integral_weight", &O::integral_weight, "1/(m s)^2",
      "integral action (LQG-I): weight of xi = int (s_est - s_ref) dt in the LQI design, "
      ">= 0; 0 = none (the lqr gain)",
      [](const schema::Field& f, double v) {
        if (!(v >= 0)) f.fail("must be >= 0");
      }));
  keys.push_back(schema::choice<O>("anti_windup", &O::anti_windup, anti_windup_names(),
                               "of the integral action: \"conditional\" (hold xi while "
                               "integrating would deepen saturation) or \"none\""));
  return keys;
}

GainMatrix gain_of(const O& o, const LinearModel& design) {
  return o.integral_weight > 0.0 ? lqi_gain_of(o.lqr, o.integral_weight, design).K
                                 : lqr_gain(o.lqr, design);
}

std::unique_ptr<Controller> build(const ControllerSpec& spec, const GainMatrix& K,
                                  const LinearModel& design, const std::string& source) {
  require_sampled(spec, source);
  const O& o = spec.kind<O>();
  ProcessNoise noise;
  noise.input_V = o.process_noise_V;
  try {
    LqgDesign d = design_lqg(design, K, spec.options.sample_period_s, o.sensing.sensor_set(),
                             estimator_geometry(spec), noise);
    if (o.integral_weight > 0.0)
      d.integral = LqgIntegral{lqi_gain_of(o.lqr, o.integral_weight, design).integral_gain,
                               o.anti_windup == "conditional"};
    return std::make_unique<LqgController>(spec.label, std::move(d), o.sensing.sensor_set(),
                                           spec.options);
  } catch (const std::exception& e) {
    const SensorSet& s = o.sensing.sensors;
    const bool silent_channel =
        s.gyro_noise_radps == 0.0 || s.accel_noise_mps2 == 0.0 || s.encoder_counts_per_rev == 0.0;
    throw input_error(source, key_of(spec, "type"), spec.type,
                      std::string("no Kalman filter for these sensors: ") + e.what() +
                          (silent_channel ? " (every gyro, accelerometer and encoder channel needs noise > 0)"
                                          : " (a noise this large or small leaves the filter's Riccati "
                                            "equation without a solution in double precision)"));
  }
}

}  // namespace

namespace {

/// The Kalman filter as `twip design` prints it: the reading rows C, D, the update gain M
/// (6 x 5), L = Phi M, the a-priori covariance P, the estimator eigenvalues eig(Phi - L C), the
/// hyperperiod's phase gains and the eigenvalues of the error's map over one hyperperiod, the
/// first reading's initial gain.
nlohmann::json kalman_json(const LqgDesign& d) {
  const Eigen::MatrixXd L = d.plant.Phi * d.filter.M;
  nlohmann::json phases = nlohmann::json::object();  // matrices by name (npz/mat: one array each)
  for (size_t p = 0; p < d.phase_gains.size(); ++p)
    phases["phase_" + std::to_string(p)] = to_json(d.phase_gains[p]);
  // The estimator's error e_k+1 = (Phi - L C) e_k with every row fresh; with sensors at
  // different rates, the hyperperiod's product of (Phi - Phi M_p C) (eigenvalues per N steps).
  Eigen::MatrixXd error = Eigen::MatrixXd::Identity(6, 6);
  for (const Eigen::MatrixXd& M : d.phase_gains)
    error = (d.plant.Phi - d.plant.Phi * M * d.sensors.C) * error;
  const Eigen::MatrixXd estimator = d.plant.Phi - L * d.sensors.C;
  return {{"rows", {"gyro_pitch", "gyro_yaw", "accel_x", "encoder_R", "encoder_L"}},
          {"C", to_json(Eigen::MatrixXd(d.sensors.C))},
          {"D", to_json(Eigen::MatrixXd(d.sensors.D))},
          {"M", to_json(d.filter.M)},
          {"L", to_json(L)},
          {"P", to_json(d.filter.P)},
          {"estimator_eigenvalues", eigenvalues_json(estimator.eigenvalues())},
          {"hyperperiod", d.schedule.hyperperiod()},
          {"phase_gains", phases},
          {"hyperperiod_error_eigenvalues", eigenvalues_json(error.eigenvalues())},
          {"initial_gain", to_json(d.initial_gain)}};
}

nlohmann::json lqg_design_json(const Controller& controller) {
  const LqgDesign& d = dynamic_cast<const LqgController&>(controller).design();
  nlohmann::json out = {{"kalman", kalman_json(d)}};
  if (d.integral) out["integral_gain"] = {d.integral->gain[0], d.integral->gain[1]};
  return out;
}

}  // namespace

ControllerKind lqg_kind() {
  ControllerKind kind = make_kind<O>(
      "lqg", "the lqr gain on a steady-state Kalman filter of an IMU and two wheel encoders",
      "{name: lqg, type: lqg, control_dt: 0.005, gyro_noise: 0.005, accel_noise: 0.05, "
      "encoder_counts: 1024, imu_height: 0.05}",
      lqg_keys());
  kind.design_gain = [](const ControllerSpec& spec, const LinearModel& design,
                        const std::string&) { return gain_of(spec.kind<O>(), design); };
  kind.build = build;
  kind.design_json = lqg_design_json;

  kind.validate = [](const ControllerSpec& spec, const std::string& source) {
    const O& o = spec.kind<O>();
    validate_lqr_and_sensing(o.lqr, o.sensing, spec, source);
    if (!(o.process_noise_V > 0.0) || !std::isfinite(o.process_noise_V))
      throw input_error(source, key_of(spec, "process_noise"), format_number(o.process_noise_V),
                        "must be > 0");
    if (!(o.integral_weight >= 0.0) || !std::isfinite(o.integral_weight))
      throw input_error(source, key_of(spec, "integral_weight"), format_number(o.integral_weight),
                        "must be >= 0");
  };
  kind.default_control_dt = [](const schema::Field&) { return 0.005; };
  return kind;
}

}  // namespace twip
