/// @file The Kalman predictor (kalman.hpp).
#include "kalman.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "prediction.hpp"
#include "twip/errors.hpp"

namespace twip::identification {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
// The filter's channel-sized matrices, stored inline (at most kChannelCount rows).
using ChannelBy6 = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kChannelCount, 6>;
using SixByChannel = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kChannelCount>;
using ChannelSquare = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kChannelCount, kChannelCount>;

bool is_accel(int channel) { return channel >= 6 + kAccelX && channel <= 6 + kAccelZ; }

Matrix6 prior_covariance() {
  Matrix6 P = Matrix6::Zero();
  for (int i = 0; i < 6; ++i) P(i, i) = kPriorStd[static_cast<size_t>(i)] * kPriorStd[static_cast<size_t>(i)];
  return P;
}

/// exp(A dt) as the product of n fourth-order Taylor steps of h = dt / n <= kMaxSubstep_s,
/// the substeps predict_interval takes: with |lambda| h <= ~0.01 each step's truncation is
/// ~1e-12, far below what the covariance needs (it sets the gain, not the prediction).
Matrix6 transition(const Matrix6& A, double dt_s) {
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / kMaxSubstep_s - 1e-9)));
  const Matrix6 Ah = A * (dt_s / n);
  const Matrix6 step =
      Matrix6::Identity() + Ah * (Matrix6::Identity() + Ah * (Matrix6::Identity() / 2 + Ah * (Matrix6::Identity() / 6 + Ah / 24)));
  Matrix6 F = Matrix6::Identity();
  for (int i = 0; i < n; ++i) F = step * F;
  return F;
}

/// d derivative / d state by forward differences, step 1e-7 max(1, |x_j|): the covariance
/// needs a few digits, and forward differences cost 6 evaluations (central: 12).
Matrix6 state_jacobian(const Plant& plant, const State& x, const Input& u, const ExternalLoad& load) {
  const State f0 = plant.derivative_at(x, u, load);
  Matrix6 A;
  for (int j = 0; j < 6; ++j) {
    State xp = x;
    const double h = 1e-7 * std::max(1.0, std::abs(x[j]));
    xp[j] += h;
    A.col(j) = (plant.derivative_at(xp, u, load) - f0) / h;
  }
  return A;
}

/// The dynamic states (v, pitch, pitch_rate, heading_rate) that `measure` leaves undetermined,
/// comma-separated ("" for none), from the observability of the linearization about upright
/// rest, states scaled by the prior and rows normalised: the null space of
/// [H; H A; ...; H A^5] must not touch them (s and heading only integrate them and do not enter
/// the dynamics on flat ground).
std::string undetermined_states(const Plant& plant, const std::function<ChannelVector(const State&)>& measure) {
  const LinearModel lin = plant.linearize();
  const Matrix6 S = prior_covariance().cwiseSqrt();
  const Matrix6 As = S.inverse() * lin.A * S;
  const ChannelVector h0 = measure(State::Zero());
  Eigen::MatrixXd H(h0.size(), 6);
  for (int j = 0; j < 6; ++j) {
    State e = State::Zero();
    e[j] = 1e-6;
    H.col(j) = (measure(e) - h0) / 1e-6 * S(j, j);
  }
  Eigen::MatrixXd O(6 * H.rows(), 6);
  Eigen::MatrixXd block = H;
  for (int i = 0; i < 6; ++i, block = block * As) {
    Eigen::MatrixXd normalised = block;
    for (Eigen::Index r = 0; r < block.rows(); ++r)
      if (block.row(r).norm() > 0) normalised.row(r) /= block.row(r).norm();
    O.middleRows(i * H.rows(), H.rows()) = normalised;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(O, Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  std::string undetermined;
  for (int i : {kV, kPitch, kPitchRate, kHeadingRate}) {
    double weight = 0.0;  // the state's share of the (numerically) unobservable directions
    for (Eigen::Index k = 0; k < 6; ++k)
      if (k >= sv.size() || sv[k] < 1e-8 * sv[0]) weight += std::pow(svd.matrixV()(i, k), 2);
    if (weight > 1e-6) undetermined += (undetermined.empty() ? "" : ", ") + state_names()[static_cast<size_t>(i)];
  }
  return undetermined;
}

}  // namespace

const char* channel_name(int channel) {
  return channel < 6 ? state_names()[static_cast<size_t>(channel)].c_str()
                     : log_reading_columns()[static_cast<size_t>(channel - 6)].name;
}

double logged_value(const IdentificationLog& log, size_t row, int channel) {
  return channel < 6 ? log.y[row][channel] : log.readings[row][channel - 6];
}

KalmanLog::KalmanLog(const IdentificationLog& log, const Plant& plant, double imu_height_m, long first_entry)
    : log_(log), imu_height_m_(imu_height_m), first_entry_(first_entry) {
  for (int c = 0; c < 6; ++c)
    if (log.measured[static_cast<size_t>(c)]) channels_.push_back(c);
  for (int c = 0; c < kReadingCount; ++c)
    if (log.reading_logged[static_cast<size_t>(c)]) channels_.push_back(6 + c);
  require_imu_height(log, imu_height_m);
  // The initial state: the logged states at the first row; unlogged s and heading where the
  // encoders put them (their zero is arbitrary); the rest upright rest.
  for (int c = 0; c < 6; ++c)
    if (log.measured[static_cast<size_t>(c)]) x0_guess_[c] = log.y[0][c];
  const RobotParams& p = plant.params();
  const bool encoders = log.reading_logged[kEncoderR] && log.reading_logged[kEncoderL];
  if (encoders) {
    const Readings& first = log.readings.front();
    if (!log.measured[kS]) x0_guess_[kS] = p.wheel_radius * (0.5 * (first[kEncoderR] + first[kEncoderL]) + x0_guess_[kPitch]);
    if (!log.measured[kHeading]) x0_guess_[kHeading] = p.wheel_radius * (first[kEncoderR] - first[kEncoderL]) / p.wheel_track;
  }
  const bool any_encoder = log.reading_logged[kEncoderR] || log.reading_logged[kEncoderL];
  for (int c = 0; c < 6; ++c)
    if ((c != kS && c != kHeading) || log.measured[static_cast<size_t>(c)] || any_encoder) initial_states_.push_back(c);
  const std::string undetermined = undetermined_states(
      plant, [&](const State& x) { return measure(plant, x, Input::Zero(), {}, true); });
  if (!undetermined.empty())
    throw input_error(header_location(log), "columns", "<logged>",
                      "the logged channels do not determine " + undetermined +
                          ", on which the dynamics depend: log more of the state or of the sensors "
                          "(docs/identification.md, \"The Kalman predictor\")");
  // Residual rows: every row but those within kSettle_s after a gap.
  double settle_from = -std::numeric_limits<double>::infinity();
  residual_row_.assign(log.t_s.size(), false);
  for (size_t k = 0; k < log.t_s.size(); ++k) {
    if (k > 0 && log.gap_after[k - 1]) settle_from = log.t_s[k];
    residual_row_[k] = log.t_s[k] - settle_from >= kSettle_s;
    if (!residual_row_[k]) continue;
    row_start_.push_back(first_entry_ + entries());
    for (int c : channels_) entry_channel_.push_back(c);
  }
}

std::vector<double> KalmanLog::initial_guess() const {
  std::vector<double> out;
  for (int i : initial_states_) out.push_back(x0_guess_[i] / kPriorStd[static_cast<size_t>(i)]);
  return out;
}

State KalmanLog::initial_state(const double* scaled_x0) const {
  State x = x0_guess_;
  for (size_t i = 0; i < initial_states_.size(); ++i)
    x[initial_states_[i]] = scaled_x0[i] * kPriorStd[static_cast<size_t>(initial_states_[i])];
  return x;
}

ChannelVector KalmanLog::measure(const Plant& plant, const State& x, const Input& u_before,
                                   const ExternalLoad& load_before, bool with_accel) const {
  const RobotParams& p = plant.params();
  ChannelVector m(static_cast<Eigen::Index>(channels_.size()));
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  if (with_accel && std::any_of(channels_.begin(), channels_.end(), is_accel))
    accel = specific_force(x, plant.derivative_at(x, u_before, load_before), imu_height_m_, p.gravity, 0.0);
  for (size_t i = 0; i < channels_.size(); ++i) {
    const int c = channels_[i];
    const double side = c == 6 + kEncoderR ? 1.0 : -1.0;  // right wheel: + D/2 heading
    double& out = m[static_cast<Eigen::Index>(i)];
    if (c < 6) out = x[c];
    else if (c == 6 + kGyroPitch) out = x[kPitchRate];
    else if (c == 6 + kGyroYaw) out = x[kHeadingRate] * std::cos(x[kPitch]);
    else if (is_accel(c)) out = accel[c - 6 - kAccelX];
    else out = (x[kS] + side * 0.5 * p.wheel_track * x[kHeading]) / p.wheel_radius - x[kPitch];
  }
  return m;
}

bool KalmanLog::residuals(const Plant& plant, const ChannelWeights& weight, const double* scaled_x0,
                          double* residual) const {
  const auto m = static_cast<Eigen::Index>(channels_.size());
  ChannelVector R(m);
  for (Eigen::Index i = 0; i < m; ++i) R[i] = std::pow(weight[static_cast<size_t>(channels_[static_cast<size_t>(i)])], 2);
  State x = initial_state(scaled_x0);
  // The initial state is a parameter, known exactly to the filter: at the truth of a
  // noise-free log every innovation is 0 from the first row.
  Matrix6 P = Matrix6::Zero();
  long e = first_entry_;
  // One filter step at row k: innovation, gain, update (the first row has no accelerometer:
  // it was sampled under voltages the log does not have).
  const auto update = [&](size_t k, const Input& u_before, const ExternalLoad& load_before, bool with_accel) {
    ChannelVector z(m), h = measure(plant, x, u_before, load_before, with_accel);
    for (Eigen::Index i = 0; i < m; ++i) z[i] = logged_value(log_, k, channels_[static_cast<size_t>(i)]);
    ChannelBy6 H(m, 6);
    for (int j = 0; j < 6; ++j) {
      State xp = x;
      const double step = 1e-7 * std::max(1.0, std::abs(x[j]));
      xp[j] += step;
      H.col(j) = (measure(plant, xp, u_before, load_before, with_accel) - h) / step;
    }
    ChannelVector innovation = z - h;
    ChannelVector r = R;
    if (!with_accel)
      for (Eigen::Index i = 0; i < m; ++i)
        if (is_accel(channels_[static_cast<size_t>(i)])) innovation[i] = 0, H.row(i).setZero(), r[i] = 1.0;
    const SixByChannel PHt = P * H.transpose();
    ChannelSquare S = H * PHt;
    S.diagonal() += r;
    const SixByChannel K = S.ldlt().solve(PHt.transpose()).transpose();
    x += K * innovation;
    const Matrix6 IKH = Matrix6::Identity() - K * H;
    P = IKH * P * IKH.transpose() + K * r.asDiagonal() * K.transpose();  // Joseph form
    if (residual_row_[k])
      for (Eigen::Index i = 0; i < m; ++i)
        residual[e++] = innovation[i] / weight[static_cast<size_t>(channels_[static_cast<size_t>(i)])];
  };
  update(0, log_.voltages[0], load_of_row(log_, 0), false);
  for (size_t k = 0; k + 1 < log_.t_s.size(); ++k) {
    const double dt = log_.t_s[k + 1] - log_.t_s[k];
    const Input& u = log_.voltages[k];
    const ExternalLoad load = load_of_row(log_, k);
    const Matrix6 F = transition(state_jacobian(plant, x, u, load), dt);
    x = predict_log_interval(plant, log_, k, x);
    P = F * P * F.transpose();
    for (int i = 0; i < 3; ++i) P(2 * i + 1, 2 * i + 1) += std::pow(kProcessNoiseDensity[static_cast<size_t>(i)], 2) * dt;
    if (log_.gap_after[k]) P += prior_covariance();  // the hold is not trusted across a gap
    if (!x.allFinite() || !P.allFinite()) return false;
    update(k + 1, interval_end_voltages(log_, k), load, true);
  }
  return x.allFinite();
}

void KalmanLog::add_changes(ChannelWeights& sum, ChannelWeights& count) const {
  for (size_t k = 1; k < log_.t_s.size(); ++k)
    if (residual_row_[k])
      for (int c : channels_) {
        const double d = logged_value(log_, k, c) - logged_value(log_, k - 1, c);
        sum[static_cast<size_t>(c)] += d * d;
        count[static_cast<size_t>(c)] += 1;
      }
}

}  // namespace twip::identification
