#include "twip/estimation/lqg.hpp"

#include <utility>

#include <Eigen/Dense>

namespace twip {
namespace {

/// The filter's channels of a Readings vector, as deviations from upright rest on flat
/// ground (where only accel_z is nonzero, and it is not among them).
Eigen::Matrix<double, 5, 1> used_channels(const Eigen::VectorXd& readings) {
  Eigen::Matrix<double, 5, 1> m;
  for (int row = 0; row < 5; ++row) m[row] = readings[SensorLinearization::channels[row]];
  return m;
}

}  // namespace

LqgDesign design_lqg(const LinearModel& model, const GainMatrix& K, double period_s,
                     const SensorSet& sensors, const EstimatorGeometry& geometry,
                     const ProcessNoise& noise) {
  LqgDesign d;
  d.K = K;
  d.plant = discretize_zoh(model.A, model.B, period_s);
  d.sensors = linearize_sensors(model, sensors, geometry.wheel_radius_m, geometry.wheel_track_m,
                                geometry.gravity_mps2);
  const Eigen::MatrixXd W = noise.input_V * noise.input_V * d.plant.Gamma *
                                d.plant.Gamma.transpose() +
                            Eigen::MatrixXd(noise.state.cwiseAbs2().asDiagonal());
  const Eigen::MatrixXd V = reading_variances(sensors).asDiagonal();
  d.filter = discrete_kalman(d.plant.Phi, d.sensors.C, W, V);
  const Eigen::MatrixXd P0 = noise.prior.cwiseAbs2().asDiagonal();
  const Eigen::MatrixXd C = d.sensors.C;
  const Eigen::MatrixXd S = C * P0 * C.transpose() + V;
  d.initial_gain = S.ldlt().solve(C * P0).transpose();  // S symmetric: (S^-1 C P0)^T
  return d;
}

LqgController::LqgController(std::string label, LqgDesign design, SensorSet sensors,
                             ControllerOptions options)
    : Controller(std::move(options)), label_(std::move(label)), design_(std::move(design)),
      sensor_set_(sensors) {}

Input LqgController::law(double, const State& error, const Eigen::VectorXd&) const {
  return -design_.K * error;
}

State LqgController::filtered(const Eigen::VectorXd& readings, const Eigen::VectorXd& z) const {
  return z.head<6>() + design_.filter.M * innovation(readings, z);
}

Eigen::Matrix<double, 5, 1> LqgController::innovation(const Eigen::VectorXd& readings,
                                                      const Eigen::VectorXd& z) const {
  const State predicted = z.head<6>();
  const Input previous_u = z.tail<2>();
  return used_channels(readings) - design_.sensors.C * predicted - design_.sensors.D * previous_u;
}

Input LqgController::law_from_readings(double t_s, const Eigen::VectorXd& readings,
                                       const Eigen::VectorXd& z) const {
  return -design_.K * (filtered(readings, z) - options().reference.at(t_s));
}

Eigen::VectorXd LqgController::start_from_readings(const Eigen::VectorXd& readings,
                                                   const Eigen::VectorXd& z) const {
  Eigen::VectorXd start = z;
  start.head<6>() += design_.initial_gain * innovation(readings, z);
  return start;
}

Eigen::VectorXd LqgController::update_from_readings(double, const Eigen::VectorXd& readings,
                                                    const Eigen::VectorXd& z,
                                                    const Input& applied_V, double) const {
  Eigen::VectorXd next(8);
  next.head<6>() = design_.plant.Phi * filtered(readings, z) + design_.plant.Gamma * applied_V;
  next.tail<2>() = applied_V;
  return next;
}

}  // namespace twip
