// The Plant interface's defaults: derivative evaluation refused, linearization by central
// differences of it.
#include "twip/models/plant.hpp"

#include <algorithm>
#include <cmath>

namespace twip {

State Plant::derivative_at(const State&, const Input&, const ExternalLoad&) const {
  throw SimulationError(name() + " model: cannot evaluate its equations of motion at a given "
                        "state (its state is more than the canonical six)");
}

LinearModel Plant::linearize_about(const State& y_eq, const Input& u_eq,
                                   const ExternalLoad& load) const {
  return central_difference_linearization(
      [&](const State& y, const Input& u) { return derivative_at(y, u, load); }, y_eq, u_eq);
}

LinearModel central_difference_linearization(
    const std::function<State(const State&, const Input&)>& derivative, const State& y_eq,
    const Input& u_eq) {
  const auto step = [](double value) { return 1e-5 * std::max(1.0, std::abs(value)); };
  LinearModel lin;
  for (int j = 0; j < 6; ++j) {
    State plus = y_eq, minus = y_eq;
    const double h = step(y_eq[j]);
    plus[j] += h;
    minus[j] -= h;
    lin.A.col(j) = (derivative(plus, u_eq) - derivative(minus, u_eq)) / (2.0 * h);
  }
  for (int j = 0; j < 2; ++j) {
    Input plus = u_eq, minus = u_eq;
    const double h = step(u_eq[j]);
    plus[j] += h;
    minus[j] -= h;
    lin.B.col(j) = (derivative(y_eq, plus) - derivative(y_eq, minus)) / (2.0 * h);
  }
  return lin;
}

}  // namespace twip
