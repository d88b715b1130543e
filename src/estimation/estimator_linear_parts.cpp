// The linear parts of the estimating controllers (LqgController, ComplementaryController):
// their discrete updates written as z[k+1] = A z[k] + B m[k], u[k] = -(D m[k] + C z[k]) on the
// linearized readings m (SensorLinearization rows), exactly the updates of lqg.cpp and
// complementary.cpp without saturation (docs/estimation.md; twip/controllers/linear_part.hpp).
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "twip/estimation/complementary.hpp"
#include "twip/estimation/lqg.hpp"

namespace twip {
namespace {

constexpr int kRows = 5;  ///< SensorLinearization rows: gyro pitch, gyro yaw, accel_x, enc R, L

/// Both filters run only sampled, at their own period, with one gain per step: a multi-rate
/// schedule makes the loop periodic (N-step), which the LTI loop analysis does not cover.
bool analysable(const Controller& c, const SensorSchedule& schedule, double period_s,
                const std::string& what) {
  if (!(period_s > 0.0) || period_s != c.options().sample_period_s) return false;
  if (!schedule.every_instant())
    throw std::invalid_argument(
        what + ": sensors at different rates make the loop periodic over the hyperperiod " +
        std::to_string(schedule.hyperperiod()) +
        " control periods; loop analysis covers time-invariant loops only (every sensor "
        "sampled at every control instant)");
  return true;
}

/// The rows of an affine-in-(z, m) signal: value = Z z + M m.
struct Rows {
  Eigen::MatrixXd Z;
  Eigen::MatrixXd M;
};

}  // namespace

/// z = [x_k|k-1 (6), u_{k-1} (2), xi_k (integral)]: x_k|k = F z + M m with
/// F = [I - M C, -M D, 0]; u = G z + H m, G = -(K F + k_i e_xi^T), H = -K M;
/// x_k+1|k = Phi x_k|k + Gamma u, the stored input u, xi_k+1 = xi + T e_s^T x_k|k.
std::optional<LinearPart> LqgController::linear_part(double period_s) const {
  if (!analysable(*this, design_.schedule, period_s, "lqg")) return std::nullopt;
  const LqgDesign& d = design_;
  const int nz = state_dim();
  const Eigen::MatrixXd M = d.phase_gains.front(), C = d.sensors.C, D = d.sensors.D;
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
    c.A.row(8) = period_s * filtered.Z.row(kS);
    c.A(8, 8) += 1.0;
    c.B.row(8) = period_s * filtered.M.row(kS);
  }
  c.C = -u.Z;
  c.D = -u.M;
  return LinearPart{c, sensor_set_, sensor_set_.delay_s};
}

/// z = [pitch_{k-1}, s at the last encoder sample, v_{k-1}, u_{k-1} (2), the law's z]; every
/// sensor fresh at every step (T_a = T_e = T). Linearized about upright rest, where
/// accel_z = g: atan2(-(a_x - motion), a_z) ~ -(a_x - motion) / g, heading_rate = gyro_yaw.
std::optional<LinearPart> ComplementaryController::linear_part(double period_s) const {
  if (!analysable(*this, design_.schedule, period_s, "complementary")) return std::nullopt;
  const std::optional<LinearPart> law = state_law_->linear_part(period_s);
  if (!law || law->sensors) return std::nullopt;
  const LinearCompensator& l = law->compensator;
  const int nl = static_cast<int>(l.A.rows()), nz = 5 + nl;
  const double T = period_s, g = design_.geometry.gravity_mps2, r = design_.geometry.wheel_radius_m;
  const double a = design_.tuning.time_constant_s / (design_.tuning.time_constant_s + T);
  const double b = T / (design_.tuning.velocity_filter_s + T);
  Rows x{Eigen::MatrixXd::Zero(6, nz), Eigen::MatrixXd::Zero(6, kRows)};
  // The gyro integrated, and the state the motion term is evaluated at.
  Eigen::RowVectorXd pz = Eigen::RowVectorXd::Unit(nz, 0), pm = T * Eigen::RowVectorXd::Unit(kRows, 0);
  Rows at{Eigen::MatrixXd::Zero(6, nz), Eigen::MatrixXd::Zero(6, kRows)};
  at.Z(kV, 2) = 1.0;
  at.Z.row(kPitch) = pz;
  at.M.row(kPitch) = pm;
  at.M(kPitchRate, 0) = 1.0;
  at.M(kHeadingRate, 1) = 1.0;
  Eigen::RowVectorXd motion_z = Eigen::RowVectorXd::Zero(nz), motion_m = Eigen::RowVectorXd::Zero(kRows);
  if (design_.tuning.compensate_motion) {
    const Eigen::RowVectorXd row = design_.sensors.C.row(kAccelX) + g * Eigen::RowVectorXd::Unit(6, kPitch);
    motion_z = row * at.Z;
    motion_m = row * at.M;
    motion_z.segment(3, 2) += design_.sensors.D.row(kAccelX);
  }
  // pitch = a (gyro-integrated) + (1 - a) (-(accel_x - motion) / g)
  x.Z.row(kPitch) = a * pz + (1.0 - a) * motion_z / g;
  x.M.row(kPitch) = a * pm + (1.0 - a) * (motion_m - Eigen::RowVectorXd::Unit(kRows, 2)) / g;
  x.M(kPitchRate, 0) = 1.0;
  x.M(kHeadingRate, 1) = 1.0;
  x.Z.row(kS) = r * x.Z.row(kPitch);
  x.M.row(kS) = r * x.M.row(kPitch);
  x.M(kS, 3) += r / 2;
  x.M(kS, 4) += r / 2;
  x.M(kHeading, 3) = r / design_.geometry.wheel_track_m;
  x.M(kHeading, 4) = -r / design_.geometry.wheel_track_m;
  // v += b ((s - s_sampled) / T - v)
  x.Z.row(kV) = (1.0 - b) * Eigen::RowVectorXd::Unit(nz, 2) +
                b / T * (x.Z.row(kS) - Eigen::RowVectorXd::Unit(nz, 1));
  x.M.row(kV) = b / T * x.M.row(kS);
  Rows u{-l.D * x.Z, -l.D * x.M};
  u.Z.rightCols(nl) -= l.C;
  LinearCompensator c;
  c.A = Eigen::MatrixXd::Zero(nz, nz);
  c.B = Eigen::MatrixXd::Zero(nz, kRows);
  int row = 0;
  for (int state : {kPitch, kS, kV}) {  // z' = [pitch_k, s_k (every step an encoder sample), v_k]
    c.A.row(row) = x.Z.row(state);
    c.B.row(row++) = x.M.row(state);
  }
  c.A.middleRows(3, 2) = u.Z;
  c.B.middleRows(3, 2) = u.M;
  c.A.bottomRows(nl) = l.B * x.Z;
  c.A.bottomRightCorner(nl, nl) += l.A;
  c.B.bottomRows(nl) = l.B * x.M;
  c.C = -u.Z;
  c.D = -u.M;
  return LinearPart{c, sensor_set_, sensor_set_.delay_s};
}

}  // namespace twip
