/// @file One-step prediction over log intervals (prediction.hpp).
#include "prediction.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "twip/errors.hpp"

namespace twip::identification {

State predict_log_interval(const Plant& plant, const IdentificationLog& log, size_t k, const State& y0) {
  const Input& u0 = log.voltages[k];
  const Input& u1 = interval_end_voltages(log, k);
  const ExternalLoad load = load_of_row(log, k);
  const double dt_s = log.t_s[k + 1] - log.t_s[k];
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / kMaxSubstep_s - 1e-9)));
  const double h = dt_s / n;
  const auto u = [&](double i) { return Input(u0 + (u1 - u0) * (i / n)); };  // at substep i (fractional)
  State y = y0;
  for (int i = 0; i < n; ++i) {
    const State k1 = plant.derivative_at(y, u(i), load);
    const State k2 = plant.derivative_at(y + 0.5 * h * k1, u(i + 0.5), load);
    const State k3 = plant.derivative_at(y + 0.5 * h * k2, u(i + 0.5), load);
    const State k4 = plant.derivative_at(y + h * k3, u(i + 1), load);
    y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return y;
}

Predictor::Predictor(std::string model, ModelOptions options, const RobotParams& nominal,
                     const std::vector<const IdentificationLog*>& logs, PredictorChoice choice,
                     double imu_height_m)
    : model_(std::move(model)), options_(std::move(options)) {
  std::vector<const IdentificationLog*> filtered;
  for (const IdentificationLog* log : logs) {
    const bool one_step = choice == PredictorChoice::one_step ||
                          (choice == PredictorChoice::automatic && has_prediction_channels(*log));
    if (!one_step) {
      filtered.push_back(log);
      continue;
    }
    if (!has_prediction_channels(*log))
      throw input_error(header_location(*log), "columns", "<missing>",
                        "the one-step predictor starts from the measured state: the log needs v, "
                        "pitch, pitch_rate and heading_rate (without them, the Kalman predictor)");
    for (size_t k = 0; k + 1 < log->t_s.size(); ++k) {
      if (log->gap_after[k]) continue;
      intervals_.push_back({log, k, size()});
      cluster_start_.push_back(size());
      for (int c = 0; c < 6; ++c)
        if (log->measured[static_cast<size_t>(c)]) entry_channel_.push_back(c);
    }
  }
  if (!filtered.empty()) {
    const std::unique_ptr<Plant> plant = make_plant(model_, nominal, options_, "identification");
    for (const IdentificationLog* log : filtered) {
      kalman_.emplace_back(*log, *plant, imu_height_m, size());
      const KalmanLog& k = kalman_.back();
      cluster_start_.insert(cluster_start_.end(), k.row_starts().begin(), k.row_starts().end());
      entry_channel_.insert(entry_channel_.end(), k.entry_channels().begin(), k.entry_channels().end());
    }
  }
  std::array<bool, kChannelCount> any{};
  for (int c : entry_channel_) any[static_cast<size_t>(c)] = true;
  for (int c = 0; c < kChannelCount; ++c)
    if (any[static_cast<size_t>(c)]) channels_.push_back(c);
}

void Predictor::predict_range(const Plant& plant, const ChannelWeights& weight, size_t begin,
                              size_t end, double* residual, bool& finite) const {
  for (size_t i = begin; i < end; ++i) {
    const Interval& in = intervals_[i];
    const IdentificationLog& log = *in.log;
    const State y = predict_log_interval(plant, log, in.k, log.y[in.k]);
    long e = in.first_entry;
    for (size_t c = 0; c < 6; ++c)
      if (log.measured[c]) residual[e++] = (log.y[in.k + 1][c] - y[c]) / weight[c];
    if (!y.allFinite()) finite = false;
  }
}

std::vector<double> Predictor::initial_guess() const {
  std::vector<double> out;
  for (const KalmanLog& k : kalman_) {
    const std::vector<double> guess = k.initial_guess();
    out.insert(out.end(), guess.begin(), guess.end());
  }
  return out;
}

bool Predictor::residuals(const RobotParams& robot, const ChannelWeights& weight, const double* scaled_x0,
                          int threads, double* residual) const {
  // Worker w: its share of the one-step intervals, and the Kalman logs w, w + W, ... (a filter
  // runs through its log in order).
  const size_t n = intervals_.size();
  const size_t units = std::max<size_t>(1, std::max(n, kalman_.size()));
  const size_t workers = std::clamp<size_t>(static_cast<size_t>(std::max(threads, 1)), 1, units);
  std::vector<char> finite(workers, 1);
  std::vector<std::thread> pool;
  const auto run = [&](size_t w) {
    bool ok = true;
    try {  // a trial step outside the physical range: a failed evaluation, not a crash
      const std::unique_ptr<Plant> plant = make_plant(model_, robot, options_, "identification");
      predict_range(*plant, weight, n * w / workers, n * (w + 1) / workers, residual, ok);
      const double* x0 = scaled_x0;
      for (size_t k = 0; k < kalman_.size(); x0 += kalman_[k].initial_states().size(), ++k)
        if (k % workers == w) ok = kalman_[k].residuals(*plant, weight, x0, residual) && ok;
    } catch (const std::exception&) {
      ok = false;
    }
    finite[w] = ok;
  };
  for (size_t w = 1; w < workers; ++w) pool.emplace_back(run, w);
  run(0);
  for (std::thread& t : pool) t.join();
  return std::all_of(finite.begin(), finite.end(), [](char f) { return f != 0; });
}

std::vector<long> Predictor::interval_starts() const {
  std::vector<long> starts = cluster_start_;
  starts.push_back(size());
  return starts;
}

ChannelWeights Predictor::change_rms() const {
  ChannelWeights sum{}, count{};
  for (const Interval& in : intervals_)
    for (size_t c = 0; c < 6; ++c)
      if (in.log->measured[c]) {
        const double d = in.log->y[in.k + 1][c] - in.log->y[in.k][c];
        sum[c] += d * d;
        count[c] += 1;
      }
  for (const KalmanLog& k : kalman_) k.add_changes(sum, count);
  for (size_t c = 0; c < sum.size(); ++c) sum[c] = count[c] > 0 ? std::sqrt(sum[c] / count[c]) : 0.0;
  return sum;
}

std::string Predictor::method() const {
  if (kalman_.empty()) return "one-step";
  return intervals_.empty() ? "kalman" : "one-step and kalman";
}

}  // namespace twip::identification
