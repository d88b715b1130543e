#include "twip/estimation/lqg.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "twip/controllers/lqi.hpp"

namespace twip {
namespace {

/// The filter's channels of a Readings vector, as deviations from upright rest on flat
/// ground (where only accel_z is nonzero, and it is not among them).
Eigen::Matrix<double, 5, 1> used_channels(const Eigen::VectorXd& readings) {
  Eigen::Matrix<double, 5, 1> m;
  for (int row = 0; row < 5; ++row) m[row] = readings[SensorLinearization::channels[row]];
  return m;
}

/// The steady update gain of each phase of the sensors' sampling pattern (LqgDesign).
std::vector<Eigen::MatrixXd> phase_gains(const LqgDesign& d, const Eigen::MatrixXd& W,
                                         const Eigen::MatrixXd& V) {
  if (d.schedule.every_instant()) return {d.filter.M};  // today's SLICOT gain, exactly
  std::vector<std::vector<bool>> fresh;
  for (long p = 0; p < d.schedule.hyperperiod(); ++p) {
    const FreshChannels channels = d.schedule.fresh(p);
    std::vector<bool> rows;
    for (int channel : SensorLinearization::channels) rows.push_back(channels[channel]);
    fresh.push_back(rows);
  }
  return periodic_kalman(d.plant.Phi, d.sensors.C, W, V, d.filter.P, fresh).M;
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
  d.schedule = sensor_schedule(sensors, period_s);
  d.phase_gains = phase_gains(d, W, V);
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

const Eigen::MatrixXd& LqgController::gain_at(double t_s) const {
  const long step = std::lround(t_s / options().sample_period_s);
  return design_.phase_gains[static_cast<std::size_t>(step % design_.schedule.hyperperiod())];
}

State LqgController::filtered(double t_s, const Eigen::VectorXd& readings,
                              const Eigen::VectorXd& z) const {
  return z.head<6>() + gain_at(t_s) * innovation(readings, z);
}

Eigen::Matrix<double, 5, 1> LqgController::innovation(const Eigen::VectorXd& readings,
                                                      const Eigen::VectorXd& z) const {
  const State predicted = z.head<6>();
  const Input previous_u = z.segment<2>(6);
  return used_channels(readings) - design_.sensors.C * predicted - design_.sensors.D * previous_u;
}

Input LqgController::unsaturated(double t_s, const State& filtered_state,
                                 const Eigen::VectorXd& z) const {
  const Input u = -design_.K * (filtered_state - options().reference.at(t_s));
  return design_.integral ? Input(u - design_.integral->gain * z[8]) : u;
}

Input LqgController::law_from_readings(double t_s, const Eigen::VectorXd& readings,
                                       const Eigen::VectorXd& z) const {
  return unsaturated(t_s, filtered(t_s, readings, z), z);
}

double LqgController::next_integral(double t_s, const State& filtered_state,
                                    const Eigen::VectorXd& z, double period_s) const {
  const LqgIntegral& integral = *design_.integral;
  const double error_s = filtered_state[kS] - options().reference.at(t_s)[kS];
  const double rate =
      integral.anti_windup
          ? conditional_integration_rate(error_s, unsaturated(t_s, filtered_state, z),
                                         integral.gain, options().saturation_V)
          : error_s;
  return z[8] + period_s * rate;  // the Euler step of the rate, as Lqi sampled
}

Eigen::VectorXd LqgController::start_from_readings(const Eigen::VectorXd& readings,
                                                   const Eigen::VectorXd& z) const {
  // The prior's mean moves as the controller is told the robot moves: the reference's v and
  // heading_rate at t = 0 (rest, unless it starts in a steady motion, e.g. about a design
  // point, where a prior at rest would be 0.5 m/s off and the slow estimator pole would let
  // the robot fall). Positions come from the readings, as before.
  Eigen::VectorXd start = z;
  const State reference = options().reference.at(0.0);
  start[kV] += reference[kV];
  start[kHeadingRate] += reference[kHeadingRate];
  start.head<6>() += design_.initial_gain * innovation(readings, start);
  return start;
}

Eigen::VectorXd LqgController::update_from_readings(double t_s, const Eigen::VectorXd& readings,
                                                    const Eigen::VectorXd& z,
                                                    const Input& applied_V, double period_s) const {
  Eigen::VectorXd next(state_dim());
  const State x = filtered(t_s, readings, z);
  next.head<6>() = design_.plant.Phi * x + design_.plant.Gamma * applied_V;
  next.segment<2>(6) = applied_V;
  if (design_.integral) next[8] = next_integral(t_s, x, z, period_s);
  return next;
}

}  // namespace twip
