// The linear parts of the estimating controllers (LqgController, ComplementaryController):
// their discrete updates written as z[k+1] = A z[k] + B m[k], u[k] = -(D m[k] + C z[k]) on the
// linearized readings m (SensorLinearization rows), exactly the updates of lqg.cpp and
// complementary.cpp without saturation (docs/estimation.md; twip/controllers/linear_part.hpp).
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "twip/controllers/forwarding_controller.hpp"
#include "twip/estimation/complementary.hpp"
#include "twip/estimation/lqg.hpp"
#include "twip/estimation/periodic_linear_part.hpp"

namespace twip {
namespace {

constexpr int kRows = 5;  ///< SensorLinearization rows: gyro pitch, gyro yaw, accel_x, enc R, L

/// Both filters run only sampled, at their own period, with one gain per step. With sensors at
/// different rates the update depends on the phase k mod N: linear_part refuses (its one
/// compensator would be phase 0's), periodic_linear_part gives the phases.
bool analysable(const Controller& c, const SensorSchedule& schedule, double period_s,
                const std::string& what) {
  if (!(period_s > 0.0) || period_s != c.options().sample_period_s) return false;
  if (!schedule.every_instant())
    throw std::invalid_argument(
        what + ": sensors at different rates make the loop periodic over the hyperperiod " +
        std::to_string(schedule.hyperperiod()) +
        " control periods; its linear part is periodic_linear_part's phases");
  return true;
}

/// A sensor delay that is not a whole number of hyperperiods would shift the readings' fresh
/// pattern against the step's (the filters take the phase of the control step, SampledSensors
/// refreshes by the sample's step): a held reading taken for a fresh one, which no phase
/// sequence on fresh readings represents. Refused with that reason.
void require_whole_hyperperiod_delay(const SensorSchedule& schedule, const std::string& what) {
  if (schedule.delay % schedule.hyperperiod() != 0)
    throw std::invalid_argument(
        what + ": a sensor delay of " + std::to_string(schedule.delay) +
        " control periods with sensors at different rates (hyperperiod " +
        std::to_string(schedule.hyperperiod()) +
        ") makes the filter take held readings for fresh ones; loop analysis covers delays of "
        "whole hyperperiods only");
}

/// The rows of an affine-in-(z, m) signal: value = Z z + M m.
struct Rows {
  Eigen::MatrixXd Z;
  Eigen::MatrixXd M;
};

/// z = [x_k|k-1 (6), u_{k-1} (2), xi_k (integral)] at the update gain M of one phase:
/// x_k|k = F z + M m with F = [I - M C, -M D, 0]; u = G z + H m, G = -(K F + k_i e_xi^T),
/// H = -K M; x_k+1|k = Phi x_k|k + Gamma u, the stored input u, xi_k+1 = xi + T e_s^T x_k|k.
/// A stale row's column of M is zero: a held reading does not enter.
LinearCompensator lqg_phase(const LqgDesign& d, const Eigen::MatrixXd& M, int nz, double T) {
  const Eigen::MatrixXd C = d.sensors.C, D = d.sensors.D;
  const Eigen::MatrixXd K = d.K;
  Rows filtered{Eigen::MatrixXd::Zero(6, nz), M};
  filtered.Z.leftCols(6) = Eigen::MatrixXd::Identity(6, 6) - M * C;
  filtered.Z.middleCols(6, 2) = -M * D;
  Rows u{-K * filtered.Z, -K * M};
  if (d.integral) u.Z.col(8) -= d.integral->gain;
  LinearCompensator c;
  c.A = Eigen::MatrixXd::Zero(nz, nz);
  c.B = Eigen::MatrixXd::Zero(nz, kRows);
  c.A.topRows(6) = d.plant.Phi * filtered.Z + d.plant.Gamma * u.Z;
  c.B.topRows(6) = d.plant.Phi * filtered.M + d.plant.Gamma * u.M;
  c.A.middleRows(6, 2) = u.Z;
  c.B.middleRows(6, 2) = u.M;
  if (d.integral) {
    c.A.row(8) = T * filtered.Z.row(kS);
    c.A(8, 8) += 1.0;
    c.B.row(8) = T * filtered.M.row(kS);
  }
  c.C = -u.Z;
  c.D = -u.M;
  return c;
}

}  // namespace

std::optional<LinearPart> LqgController::linear_part(double period_s) const {
  if (!analysable(*this, design_.schedule, period_s, "lqg")) return std::nullopt;
  return LinearPart{lqg_phase(design_, design_.phase_gains.front(), state_dim(), period_s),
                    sensor_set_, sensor_set_.delay_s};
}

namespace {

/// Where the complementary compensator keeps what it reads over w = [z; m]: z = [pitch_{k-1},
/// s at the last encoder sample, v_{k-1}, u_{k-1} (2), the law's z (nl), the gyro's held
/// sample (2, when the gyro is slower than the loop), the encoders' (2, likewise)]. The
/// controller uses a held gyro or encoder reading at every step (the gyro integrated, the
/// odometry), so the linear part holds the last fresh one; the accelerometer and the encoder
/// velocity enter only when fresh.
struct ComplementaryLayout {
  int nl = 0, gyro_hold = -1, encoder_hold = -1, nz = 5;
  Eigen::RowVectorXd unit(int i) const { return Eigen::RowVectorXd::Unit(nz + kRows, i); }
  Eigen::RowVectorXd reading(int row, const FreshChannels& fresh) const {
    if (row < 2 && gyro_hold >= 0 && !fresh[kGyroPitch]) return unit(gyro_hold + row);
    if (row > 2 && encoder_hold >= 0 && !fresh[kEncoderR]) return unit(encoder_hold + row - 3);
    return unit(nz + row);
  }
};

/// The estimate x_k (6 rows over w) of ComplementaryController::estimate at one phase,
/// linearized about upright rest: atan2(-(a_x - motion), a_z) ~ -(a_x - motion) / g,
/// gyro_yaw / cos(pitch) ~ gyro_yaw.
Eigen::MatrixXd complementary_estimate(const ComplementaryDesign& d, const ComplementaryLayout& z,
                                       const FreshChannels& fresh, double T) {
  const double g = d.geometry.gravity_mps2, r = d.geometry.wheel_radius_m;
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(6, z.nz + kRows);
  x.row(kV) = z.unit(2);
  x.row(kPitch) = z.unit(0) + T * z.reading(0, fresh);  // the gyro integrated over the step
  x.row(kPitchRate) = z.reading(0, fresh);
  x.row(kHeadingRate) = z.reading(1, fresh);
  if (fresh[kAccelX]) {
    const double Ta = T * static_cast<double>(d.schedule.accel);
    const double a = d.tuning.time_constant_s / (d.tuning.time_constant_s + Ta);
    Eigen::RowVectorXd motion = Eigen::RowVectorXd::Zero(z.nz + kRows);
    if (d.tuning.compensate_motion)  // at the state so far (s, heading 0) and u_{k-1}
      motion = (d.sensors.C.row(kAccelX) + g * Eigen::RowVectorXd::Unit(6, kPitch)) * x +
               d.sensors.D(kAccelX, 0) * z.unit(3) + d.sensors.D(kAccelX, 1) * z.unit(4);
    x.row(kPitch) = a * x.row(kPitch) + (1.0 - a) * (motion - z.reading(2, fresh)) / g;
  }
  const Eigen::RowVectorXd right = z.reading(3, fresh), left = z.reading(4, fresh);
  x.row(kS) = r * (0.5 * (right + left) + x.row(kPitch));
  x.row(kHeading) = r / d.geometry.wheel_track_m * (right - left);
  if (fresh[kEncoderR]) {  // v += b ((s - s_sampled) / T_e - v)
    const double Te = T * static_cast<double>(d.schedule.encoder);
    const double b = Te / (d.tuning.velocity_filter_s + Te);
    x.row(kV) = z.unit(2) + b * ((x.row(kS) - z.unit(1)) / Te - z.unit(2));
  }
  return x;
}

/// One phase's update z' = A z + B m, u = -(C z + D m), composed with the state law l.
LinearCompensator complementary_phase(const ComplementaryDesign& d, const ComplementaryLayout& z,
                                      const LinearCompensator& l, const FreshChannels& fresh,
                                      double T) {
  const Eigen::MatrixXd x = complementary_estimate(d, z, fresh, T);
  Eigen::MatrixXd law_z = Eigen::MatrixXd::Zero(z.nl, z.nz + kRows);
  law_z.middleCols(5, z.nl).setIdentity();
  const Eigen::MatrixXd u = -(l.D * x + l.C * law_z);
  Eigen::MatrixXd next(z.nz, z.nz + kRows);
  next.row(0) = x.row(kPitch);
  next.row(1) = fresh[kEncoderR] ? Eigen::RowVectorXd(x.row(kS)) : z.unit(1);
  next.row(2) = x.row(kV);
  next.middleRows(3, 2) = u;
  next.middleRows(5, z.nl) = l.B * x + l.A * law_z;
  for (int row = 0; row < 2 && z.gyro_hold >= 0; ++row)
    next.row(z.gyro_hold + row) = z.reading(row, fresh);
  for (int row = 3; row < 5 && z.encoder_hold >= 0; ++row)
    next.row(z.encoder_hold + row - 3) = z.reading(row, fresh);
  return {next.leftCols(z.nz), next.rightCols(kRows), -u.leftCols(z.nz), -u.rightCols(kRows)};
}

}  // namespace

namespace {

/// The layout of a complementary compensator on a state law with nl states.
ComplementaryLayout complementary_layout(const SensorSchedule& schedule, int nl) {
  ComplementaryLayout z;
  z.nl = nl;
  z.nz = 5 + nl;
  if (schedule.gyro > 1) z.gyro_hold = z.nz, z.nz += 2;
  if (schedule.encoder > 1) z.encoder_hold = z.nz, z.nz += 2;
  return z;
}

/// Phase k's update of ComplementaryController::estimate and update_from_readings for
/// k = 0..N-1 (N the hyperperiod), or unset when the state law has no linear part.
std::optional<std::vector<LinearCompensator>> complementary_phases(const ComplementaryController& c,
                                                                   double period_s) {
  const std::optional<LinearPart> law = c.state_law().linear_part(period_s);
  if (!law || law->sensors) return std::nullopt;
  const ComplementaryDesign& d = c.design();
  const ComplementaryLayout z =
      complementary_layout(d.schedule, static_cast<int>(law->compensator.A.rows()));
  std::vector<LinearCompensator> phases;
  for (long k = 0; k < d.schedule.hyperperiod(); ++k)
    phases.push_back(complementary_phase(d, z, law->compensator, d.schedule.fresh(k), period_s));
  return phases;
}

}  // namespace

/// Every sensor fresh at every step: one phase (time invariant).
std::optional<LinearPart> ComplementaryController::linear_part(double period_s) const {
  if (!analysable(*this, design_.schedule, period_s, "complementary")) return std::nullopt;
  const auto phases = complementary_phases(*this, period_s);
  if (!phases) return std::nullopt;
  return LinearPart{phases->front(), sensor_set_, sensor_set_.delay_s};
}

std::vector<LinearCompensator> periodic_linear_part(const Controller& controller, double period_s) {
  if (const auto* wrapper = dynamic_cast<const ForwardingController*>(&controller))
    return periodic_linear_part(wrapper->inner(), period_s);  // TrimOffset: a constant offset
  if (!(period_s > 0.0) || period_s != controller.options().sample_period_s) return {};
  if (const auto* lqg = dynamic_cast<const LqgController*>(&controller)) {
    const LqgDesign& d = lqg->design();
    if (d.schedule.every_instant()) return {};
    require_whole_hyperperiod_delay(d.schedule, "lqg");
    std::vector<LinearCompensator> phases;
    for (const Eigen::MatrixXd& M : d.phase_gains)
      phases.push_back(lqg_phase(d, M, lqg->state_dim(), period_s));
    return phases;
  }
  if (const auto* c = dynamic_cast<const ComplementaryController*>(&controller)) {
    if (c->design().schedule.every_instant()) return {};
    require_whole_hyperperiod_delay(c->design().schedule, "complementary");
    return complementary_phases(*c, period_s).value_or(std::vector<LinearCompensator>{});
  }
  return {};
}

}  // namespace twip
