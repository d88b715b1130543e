/// @file One-step prediction over log intervals (prediction.hpp).
#include "prediction.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace twip::identification {

State predict_interval(const Plant& plant, const State& y0, const Input& u, double dt_s) {
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / kMaxSubstep_s - 1e-9)));
  const double h = dt_s / n;
  State y = y0;
  for (int i = 0; i < n; ++i) {
    const State k1 = plant.derivative_at(y, u);
    const State k2 = plant.derivative_at(y + 0.5 * h * k1, u);
    const State k3 = plant.derivative_at(y + 0.5 * h * k2, u);
    const State k4 = plant.derivative_at(y + h * k3, u);
    y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return y;
}

OneStepPredictor::OneStepPredictor(std::string model, ModelOptions options,
                                   const std::vector<const IdentificationLog*>& logs)
    : model_(std::move(model)), options_(std::move(options)) {
  std::array<bool, 6> any{};
  for (const IdentificationLog* log : logs) {
    for (size_t k = 0; k + 1 < log->t_s.size(); ++k) {
      if (log->gap_after[k]) continue;
      intervals_.push_back({log, k, static_cast<long>(entries_.size())});
      for (int c = 0; c < 6; ++c)
        if (log->measured[static_cast<size_t>(c)]) entries_.push_back({c});
    }
    for (size_t c = 0; c < 6; ++c) any[c] = any[c] || log->measured[c];
  }
  for (int c = 0; c < 6; ++c)
    if (any[static_cast<size_t>(c)]) channels_.push_back(c);
}

void OneStepPredictor::predict_range(const RobotParams& robot, const std::array<double, 6>& weight,
                                     size_t begin, size_t end, double* residual,
                                     bool& finite) const {
  const std::unique_ptr<Plant> plant = make_plant(model_, robot, options_, "identification");
  for (size_t i = begin; i < end; ++i) {
    const Interval& in = intervals_[i];
    const IdentificationLog& log = *in.log;
    const State y = predict_interval(*plant, log.y[in.k], log.voltages[in.k],
                                     log.t_s[in.k + 1] - log.t_s[in.k]);
    long e = in.first_entry;
    for (size_t c = 0; c < 6; ++c)
      if (log.measured[c]) residual[e++] = (log.y[in.k + 1][c] - y[c]) / weight[c];
    if (!y.allFinite()) finite = false;
  }
}

bool OneStepPredictor::residuals(const RobotParams& robot, const std::array<double, 6>& weight,
                                 int threads, double* residual) const {
  const size_t n = intervals_.size();
  const size_t workers = std::clamp<size_t>(static_cast<size_t>(std::max(threads, 1)), 1, n);
  std::vector<char> finite(workers, 1);
  std::vector<std::thread> pool;
  const auto run = [&](size_t w) {
    bool ok = true;
    try {  // a trial step outside the physical range: a failed evaluation, not a crash
      predict_range(robot, weight, n * w / workers, n * (w + 1) / workers, residual, ok);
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

std::vector<long> OneStepPredictor::interval_starts() const {
  std::vector<long> starts;
  for (const Interval& in : intervals_) starts.push_back(in.first_entry);
  starts.push_back(size());
  return starts;
}

std::array<double, 6> OneStepPredictor::change_rms() const {
  std::array<double, 6> sum{}, count{};
  for (const Interval& in : intervals_)
    for (size_t c = 0; c < 6; ++c)
      if (in.log->measured[c]) {
        const double d = in.log->y[in.k + 1][c] - in.log->y[in.k][c];
        sum[c] += d * d;
        count[c] += 1;
      }
  for (size_t c = 0; c < 6; ++c) sum[c] = count[c] > 0 ? std::sqrt(sum[c] / count[c]) : 0.0;
  return sum;
}

}  // namespace twip::identification
