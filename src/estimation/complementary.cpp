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

ComplementaryDesign design_complementary(const LinearModel& model, const GainMatrix& K,
                                         double time_constant_s, bool compensate_motion,
                                         const SensorSet& sensors,
                                         const EstimatorGeometry& geometry, double period_s) {
  if (!(time_constant_s > 0.0) || !std::isfinite(time_constant_s))
    throw std::invalid_argument("the complementary filter's time constant must be > 0");
  ComplementaryDesign d;
  d.K = K;
  d.time_constant_s = time_constant_s;
  d.compensate_motion = compensate_motion;
  d.sensors = linearize_sensors(model, sensors, geometry.wheel_radius_m, geometry.wheel_track_m,
                                geometry.gravity_mps2);
  d.geometry = geometry;
  d.schedule = sensor_schedule(sensors, period_s);
  return d;
}

ComplementaryController::ComplementaryController(std::string label, ComplementaryDesign design,
                                                 SensorSet sensors, ControllerOptions options)
    : Controller(std::move(options)), label_(std::move(label)), design_(std::move(design)),
      sensor_set_(sensors) {}

Input ComplementaryController::law(double, const State& error, const Eigen::VectorXd&) const {
  return -design_.K * error;
}

double ComplementaryController::motion(const State& x, const Input& previous_u) const {
  if (!design_.compensate_motion) return 0.0;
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
    const double a = design_.time_constant_s / (design_.time_constant_s + Ta);
    const double from_accel =
        accelerometer_pitch(m[kAccelX], m[kAccelZ], motion(x, z.segment<2>(kZInput)));
    x[kPitch] = a * x[kPitch] + (1.0 - a) * from_accel;
    x[kHeadingRate] = m[kGyroYaw] / std::cos(x[kPitch]);
  }
  const Odometry odo = odometry(m[kEncoderR], m[kEncoderL], x[kPitch], design_.geometry);
  x[kS] = odo.s_m;
  x[kHeading] = odo.heading_rad;
  if (fresh[kEncoderR])  // the difference over one encoder period
    x[kV] = (odo.s_m - z[kZSampledS]) / (T * static_cast<double>(design_.schedule.encoder));
  return x;
}

Input ComplementaryController::law_from_readings(double t_s, const Eigen::VectorXd& readings,
                                                 const Eigen::VectorXd& z) const {
  return -design_.K * (estimate(t_s, readings, z) - options().reference.at(t_s));
}

Eigen::VectorXd ComplementaryController::start_from_readings(const Eigen::VectorXd& m,
                                                             const Eigen::VectorXd& z) const {
  Eigen::VectorXd start = z;
  start[kZPitch] = accelerometer_pitch(m[kAccelX], m[kAccelZ], 0.0);
  start[kZSampledS] = odometry(m[kEncoderR], m[kEncoderL], start[kZPitch], design_.geometry).s_m;
  start[kZV] = 0.0;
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
  Eigen::VectorXd next(5);
  next << x[kPitch], encoder_sampled ? x[kS] : z[kZSampledS], x[kV], applied_V;
  return next;
}

}  // namespace twip
