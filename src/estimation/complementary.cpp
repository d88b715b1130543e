#include "twip/estimation/complementary.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace twip {
namespace {

/// z layout of the complementary controller.
enum : int { kZPitch = 0, kZSampledS = 1, kZV = 2, kZInput = 3 };

long step_of(double t_s, double period_s) { return std::lround(t_s / period_s); }

}  // namespace

Odometry odometry(double encoder_R_rad, double encoder_L_rad, double pitch_rad,
                  const EstimatorGeometry& geometry) {
  const double r = geometry.wheel_radius_m;
  return {r * (0.5 * (encoder_R_rad + encoder_L_rad) + pitch_rad),
          r * (encoder_R_rad - encoder_L_rad) / geometry.wheel_track_m};
}

double accelerometer_pitch(double accel_x_mps2, double accel_z_mps2, double motion_mps2) {
  return std::atan2(-(accel_x_mps2 - motion_mps2), accel_z_mps2);
}

ComplementaryDesign design_complementary(const LinearModel& model,
                                         const ComplementaryTuning& tuning,
                                         const SensorSet& sensors,
                                         const EstimatorGeometry& geometry, double period_s) {
  if (!(tuning.time_constant_s > 0.0) || !std::isfinite(tuning.time_constant_s))
    throw std::invalid_argument("the complementary filter's time constant must be > 0");
  if (!(tuning.velocity_filter_s >= 0.0) || !std::isfinite(tuning.velocity_filter_s))
    throw std::invalid_argument("the velocity filter's time constant must be >= 0");
  ComplementaryDesign d;
  d.tuning = tuning;
  d.sensors = linearize_sensors(model, sensors, geometry.wheel_radius_m, geometry.wheel_track_m,
                                geometry.gravity_mps2);
  d.geometry = geometry;
  d.schedule = sensor_schedule(sensors, period_s);
  return d;
}

ComplementaryController::ComplementaryController(std::string label, ComplementaryDesign design,
                                                 std::shared_ptr<const Controller> state_law,
                                                 SensorSet sensors, ControllerOptions options)
    : Controller(std::move(options)), label_(std::move(label)), design_(std::move(design)),
      state_law_(std::move(state_law)), sensor_set_(sensors) {}

Input ComplementaryController::law(double t_s, const State& error,
                                   const Eigen::VectorXd& z) const {
  return state_law_->law(t_s, error, z.tail(state_law_->state_dim()));
}

double ComplementaryController::motion(const State& x, const Input& previous_u) const {
  if (!design_.tuning.compensate_motion) return 0.0;
  // Row accel_x of the linearization is v' + h pitch'' - g pitch: add the gravity part back.
  return design_.sensors.C.row(kAccelX) * x + design_.geometry.gravity_mps2 * x[kPitch] +
         design_.sensors.D.row(kAccelX).dot(previous_u);
}

State ComplementaryController::estimate(double t_s, const Eigen::VectorXd& m,
                                        const Eigen::VectorXd& z) const {
  const double T = options().sample_period_s;
  const FreshChannels fresh = design_.schedule.fresh(step_of(t_s, T));
  State x = State::Zero();
  x[kV] = z[kZV];
  x[kPitch] = z[kZPitch] + T * m[kGyroPitch];  // the gyro integrated over the step
  x[kPitchRate] = m[kGyroPitch];
  x[kHeadingRate] = m[kGyroYaw] / std::cos(x[kPitch]);
  if (fresh[kAccelX]) {
    const double Ta = T * static_cast<double>(design_.schedule.accel);
    const double a = design_.tuning.time_constant_s / (design_.tuning.time_constant_s + Ta);
    const double from_accel =
        accelerometer_pitch(m[kAccelX], m[kAccelZ], motion(x, z.segment<2>(kZInput)));
    x[kPitch] = a * x[kPitch] + (1.0 - a) * from_accel;
    x[kHeadingRate] = m[kGyroYaw] / std::cos(x[kPitch]);
  }
  const Odometry odo = odometry(m[kEncoderR], m[kEncoderL], x[kPitch], design_.geometry);
  x[kS] = odo.s_m;
  x[kHeading] = odo.heading_rad;
  if (fresh[kEncoderR]) {  // the difference over one encoder period, low-passed
    const double Te = T * static_cast<double>(design_.schedule.encoder);
    const double b = Te / (design_.tuning.velocity_filter_s + Te);
    x[kV] += b * ((odo.s_m - z[kZSampledS]) / Te - x[kV]);
  }
  return x;
}

Input ComplementaryController::law_from_readings(double t_s, const Eigen::VectorXd& readings,
                                                 const Eigen::VectorXd& z) const {
  return law(t_s, estimate(t_s, readings, z) - options().reference.at(t_s), z);
}

Eigen::VectorXd ComplementaryController::start_from_readings(const Eigen::VectorXd& m,
                                                             const Eigen::VectorXd& z) const {
  Eigen::VectorXd start = z;
  start[kZPitch] = accelerometer_pitch(m[kAccelX], m[kAccelZ], 0.0);
  start[kZSampledS] = odometry(m[kEncoderR], m[kEncoderL], start[kZPitch], design_.geometry).s_m;
  start[kZV] = options().reference.at(0.0)[kV];  // the motion it is told of (LqgController)
  return start;
}

Eigen::VectorXd ComplementaryController::update_from_readings(double t_s,
                                                              const Eigen::VectorXd& readings,
                                                              const Eigen::VectorXd& z,
                                                              const Input& applied_V,
                                                              double) const {
  const State x = estimate(t_s, readings, z);
  const bool encoder_sampled =
      design_.schedule.fresh(step_of(t_s, options().sample_period_s))[kEncoderR];
  const int law_dim = state_law_->state_dim();
  Eigen::VectorXd next(5 + law_dim);
  next.head<5>() << x[kPitch], encoder_sampled ? x[kS] : z[kZSampledS], x[kV], applied_V;
  if (law_dim > 0)
    next.tail(law_dim) = state_law_->update(t_s, x - options().reference.at(t_s),
                                            z.tail(law_dim), options().sample_period_s);
  return next;
}

}  // namespace twip
