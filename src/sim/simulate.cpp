#include "twip/sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "twip/errors.hpp"

namespace twip {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::ok: return "ok";
    case RunStatus::fell: return "fell";
    case RunStatus::diverged: return "diverged";
  }
  return "unknown";
}

void validate_scenario(const Scenario& s, const std::string& source,
                       const std::string& key_prefix) {
  auto text = [](double v) {
    std::ostringstream o;
    o.precision(17);
    o << v;
    return o.str();
  };
  auto input_error = [&](const std::string& field, const std::string& value,
                         const std::string& problem) {
    std::string key = field;
    if (key_prefix == "--") std::replace(key.begin(), key.end(), '_', '-');
    return twip::input_error(source, key_prefix + key, value, problem);
  };
  if (!s.initial_state.allFinite())
    throw input_error("x0", "non-finite", "every initial state must be finite");
  if (!(s.duration_s > 0.0 && std::isfinite(s.duration_s)))
    throw input_error("duration", text(s.duration_s), "must be > 0 s and finite");
  if (!(s.output_period_s > 0.0 && std::isfinite(s.output_period_s)))
    throw input_error("sample_dt", text(s.output_period_s), "must be > 0 s");
  if (s.duration_s / s.output_period_s > 1e7)
    throw input_error("sample_dt", text(s.output_period_s),
                      "more than 1e7 output samples; choose a larger output period");
  if (!(s.stop_pitch_rad > 0.0 && s.stop_pitch_rad < M_PI))
    throw input_error("stop_pitch", text(s.stop_pitch_rad), "must be in (0, pi) rad");
  if (!(s.divergence_rate_limit > 0.0))
    throw input_error("divergence_rate_limit", text(s.divergence_rate_limit), "must be > 0");
  if (!s.voltage_offset_V.allFinite() || !std::isfinite(s.voltage_offset_from_s))
    throw input_error("voltage_offset", "non-finite", "must be finite");
}

namespace {

/// Event grid on integer multiples, so sample instants never drift by round-off.
struct Clock {
  double period;
  long next = 1;
  double time() const { return period > 0 ? next * period : INFINITY; }
  bool due(double t) const { return period > 0 && std::abs(t - time()) <= 1e-12 * (1 + t); }
};

}  // namespace

Trajectory simulate(Plant& plant, const Controller& controller, const Scenario& scenario,
                    const std::string& source) {
  validate_scenario(scenario, source);
  const double T = scenario.duration_s;
  const double control_period = controller.options().sample_period_s;
  const bool sampled = control_period > 0.0;
  const int nz = controller.state_dim();
  auto offset = [&](double t) -> Input {
    return t >= scenario.voltage_offset_from_s ? scenario.voltage_offset_V : Input::Zero();
  };

  Trajectory traj;
  traj.model = plant.name();
  traj.controller = controller.name();
  traj.samples.reserve(static_cast<size_t>(T / scenario.output_period_s) + 2);

  Eigen::VectorXd z = Eigen::VectorXd::Zero(nz);  // controller state, sampled mode
  Clock output{scenario.output_period_s}, control{control_period};
  bool offset_pending = scenario.voltage_offset_from_s > 0.0 && scenario.voltage_offset_from_s < T;

  auto control_update = [&](double t, const State& y) {
    const Input u = controller.voltages(t, y, z, offset(t));
    if (nz > 0) z += control_period * controller.rate(t, y, z);  // digital integrator
    plant.set_voltages(u);
  };
  auto record = [&]() {
    Observation obs = plant.observe();
    if (sampled) obs.z = z;
    traj.samples.push_back(obs);
    return obs;
  };

  try {
    if (sampled) {
      plant.reset(scenario.initial_state, 0.0, Eigen::VectorXd());
      control_update(0.0, scenario.initial_state);
    } else {
      plant.reset(scenario.initial_state, 0.0, Eigen::VectorXd::Zero(nz));
      FeedbackLaw law;
      law.state_dim = nz;
      law.voltages = [&](double t, const State& y, const Eigen::VectorXd& zc) {
        return controller.voltages(t, y, zc, offset(t));
      };
      if (nz > 0)
        law.state_rate = [&](double t, const State& y, const Eigen::VectorXd& zc) {
          return controller.rate(t, y, zc);
        };
      plant.set_feedback(std::move(law));
    }
    record();
    double t = 0.0;
    while (t < T) {
      double t_next = std::min({output.time(), control.time(), T});
      if (offset_pending) t_next = std::min(t_next, scenario.voltage_offset_from_s);
      plant.advance_to(t_next);
      t = t_next;
      const Observation now = plant.observe();
      if (!now.y.allFinite()) throw SimulationError("the state became non-finite");
      const double fastest = std::max({std::abs(now.y[kV]), std::abs(now.y[kPitchRate]),
                                       std::abs(now.y[kHeadingRate])});
      if (fastest > scenario.divergence_rate_limit) {
        std::ostringstream m;
        m << "the state left the physical range at t = " << t << " s (|v| or a rate = " << fastest
          << " > " << scenario.divergence_rate_limit << ")";
        throw SimulationError(m.str());
      }
      if (offset_pending && t >= scenario.voltage_offset_from_s) {
        offset_pending = false;
        if (sampled) control_update(t, now.y);  // the offset steps in at once
      }
      const bool control_due = control.due(t);
      if (control_due) {
        ++control.next;
        control_update(t, now.y);
      }
      const bool output_due = output.due(t) || t >= T;
      if (output.due(t)) ++output.next;
      if (std::abs(now.y[kPitch]) > scenario.stop_pitch_rad) {
        record();
        std::ostringstream m;
        m << "|pitch| = " << std::abs(now.y[kPitch]) << " rad exceeded the fall limit "
          << scenario.stop_pitch_rad << " rad at t = " << t << " s";
        traj.status = RunStatus::fell;
        traj.reason = m.str();
        break;
      }
      if (output_due) {
        const Observation obs = record();
        if (!obs.voltages.allFinite()) throw SimulationError("the voltages became non-finite");
      }
    }
  } catch (const SimulationError& e) {
    traj.status = RunStatus::diverged;
    traj.reason = e.what();
  }
  traj.stats = plant.stats();
  return traj;
}

}  // namespace twip
