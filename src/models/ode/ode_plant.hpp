#pragma once
// A Plant over any reduced dynamics (y, u, load) => y', integrated with Boost.Odeint's
// adaptive Dormand-Prince 5(4) stepper. One integrator serves both ODE models.
//
// Integrated vector: [y (6 canonical), x_m, y_m (ground position of O), gaps (2, with gear
// backlash only: g_R, g_L, rad), z (controller)].
#include <cmath>
#include <sstream>
#include <type_traits>
#include <utility>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "twip/models/actuator.hpp"
#include "twip/models/models.hpp"
#include "twip/models/plant.hpp"

namespace twip::ode {

/// Dynamics with closed-form contact forces (ExactDynamics::contact_forces).
template <class Dynamics, class = void>
struct HasContactForces : std::false_type {};
template <class Dynamics>
struct HasContactForces<Dynamics, std::void_t<decltype(std::declval<const Dynamics&>().contact_forces(
                                      State(), Input(), ExternalLoad()))>> : std::true_type {};

/// Dynamics whose derivative takes the gears' engagement (backlash: reduced, exact).
template <class Dynamics, class = void>
struct HasPlay : std::false_type {};
template <class Dynamics>
struct HasPlay<Dynamics, std::void_t<decltype(std::declval<const Dynamics&>().derivative(
                             State(), Input(), ExternalLoad(), kEngaged))>> : std::true_type {};

template <class Dynamics>
class OdePlant final : public Plant {
 public:
  OdePlant(std::string name, Dynamics dynamics, const ModelOptions& options)
      : name_(std::move(name)),
        dynamics_(std::move(dynamics)),
        options_(options),
        actuator_(actuator_of(dynamics_.params)),
        gaps_(actuator_.backlash > 0.0 ? 2 : 0),
        stepper_(make_stepper(options)) {
    if (gaps_ > 0 && !HasPlay<Dynamics>::value)
      throw std::logic_error(name_ + ": these dynamics have no gear backlash");
    reset(State::Zero(), 0.0, Eigen::VectorXd());
  }

  std::string name() const override { return name_; }
  const RobotParams& params() const override { return dynamics_.params; }

  void reset(const State& y0, double t0_s, const Eigen::VectorXd& z0) override {
    if (!y0.allFinite() || !z0.allFinite() || !std::isfinite(t0_s))
      throw SimulationError(name_ + ": reset with a non-finite state");
    t_ = t0_s;
    // Odeint's initially_resizer sizes the stepper's buffers at its first step only: a reset
    // to another controller-state size (lqg sampled, then lqi continuous on one plant) needs
    // a new stepper, or it integrates the old size (read past the state: a crash or garbage).
    if (x_.size() != static_cast<size_t>(z_start() + z0.size())) stepper_ = make_stepper(options_);
    x_.assign(z_start() + z0.size(), 0.0);  // the gears' teeth centred in their play
    for (int i = 0; i < 6; ++i) x_[i] = y0[i];
    for (int i = 0; i < z0.size(); ++i) x_[z_start() + i] = z0[i];
    heading0_ = y0[kHeading];
    s0_ = y0[kS];
    feedback_ = FeedbackLaw{};
    held_ = Input::Zero();
    load_ = ExternalLoad{};
    stats_ = IntegratorStats{};
    dt_ = initial_step();
    stepper_.reset();
  }

  void set_voltages(const Input& u) override {
    held_ = u;
    feedback_ = FeedbackLaw{};
    stepper_.reset();  // the FSAL derivative is stale after an input jump
  }
  void set_feedback(FeedbackLaw law) override {
    if (law.state_dim != static_cast<int>(x_.size()) - z_start())
      throw SimulationError(name_ + ": feedback law state dimension does not match reset()");
    feedback_ = std::move(law);
    stepper_.reset();
  }
  void set_external_load(const ExternalLoad& load) override {
    load_ = load;
    stepper_.reset();
  }

  void advance_to(double t_target) override {
    namespace odeint = boost::numeric::odeint;
    if (!(t_target >= t_)) {
      std::ostringstream m;
      m << name_ << ": advance_to(" << t_target << ") is before the current time " << t_;
      throw SimulationError(m.str());
    }
    auto system = [this](const std::vector<double>& x, std::vector<double>& dxdt, double t) {
      rhs(x, dxdt, t);
    };
    long failures_in_a_row = 0;
    // A step budget per call bounds the work of a runaway (stiff or exploding) solution.
    const long step_budget = stats_.steps + kMaxStepsPerAdvance;
    while (t_ < t_target) {
      if (stats_.steps > step_budget)
        fail("more than " + std::to_string(kMaxStepsPerAdvance) + " steps in one interval");
      if (stats_.steps + stats_.failed_steps >= options_.max_steps_per_run) fail(work_budget_used_up());
      if (stop_ && (stats_.steps + stats_.failed_steps) % 1000 == 0 && stop_->load())
        throw Interrupted(name_ + ": interrupted at t = " + std::to_string(t_) + " s");
      const double remaining = t_target - t_;
      // A step within 1e-12 relative of the target lands on it exactly.
      const bool last = dt_ >= remaining * (1.0 - 1e-12);
      double dt = last ? remaining : dt_;
      const std::vector<double> x_before = gaps_ > 0 ? x_ : std::vector<double>();
      const double t_before = t_;
      const odeint::controlled_step_result result = stepper_.try_step(system, x_, t_, dt);
      if (result == odeint::success && gaps_ > 0 && !meet_play_ends(x_before, t_before)) {
        ++stats_.failed_steps;  // a gap went past an end of its play: shorter, from before
        continue;
      }
      if (result == odeint::success) {
        ++stats_.steps;
        failures_in_a_row = 0;
        if (last) t_ = t_target;  // no round-off drift at sample instants
        // try_step proposes the next step in dt; a truncated last step must not shrink it.
        if (!last || dt > dt_) dt_ = dt;
        if (!state_finite()) fail("the state became non-finite");
      } else {
        ++stats_.failed_steps;
        dt_ = dt;
        if (++failures_in_a_row > 200 || dt_ < 1e-14 * std::max(1.0, std::abs(t_)))
          fail("step size underflow (dt = " + std::to_string(dt_) + " s)");
      }
    }
  }

  Observation observe() const override {
    Observation obs;
    obs.t_s = t_;
    obs.y = canonical(x_);
    obs.z = controller_state(x_);
    obs.x_m = x_[6];
    obs.y_m = x_[7];
    obs.voltages = voltages(t_, obs.y, obs.z);
    const double D = dynamics_.params.wheel_track, r = dynamics_.params.wheel_radius;
    // Wheel angles from rolling, relative to their values at reset (zero there).
    const double ds = obs.y[kS] - s0_, dheading = obs.y[kHeading] - heading0_;
    obs.wheel_angle_R_rad = (ds + 0.5 * D * dheading) / r;
    obs.wheel_angle_L_rad = (ds - 0.5 * D * dheading) / r;
    if constexpr (HasContactForces<Dynamics>::value)
      obs.contact = dynamics_.contact_forces(obs.y, obs.voltages, load_, engagement(x_, obs.voltages));
    return obs;
  }

  LinearModel linearize() const override { return dynamics_.linearization(); }
  LinearModel linearize_about(const State& y, const Input& u,
                              const ExternalLoad& load) const override {
    return dynamics_.linearization_about(y, u, load);  // analytic
  }
  State derivative_at(const State& y, const Input& u, const ExternalLoad& load) const override {
    return dynamics_.derivative(y, u, load);
  }
  long max_steps_per_run() const override { return options_.max_steps_per_run; }
  IntegratorStats stats() const override { return stats_; }
  void set_stop_flag(const std::atomic<bool>* stop) override { stop_ = stop; }
  const Dynamics& dynamics() const { return dynamics_; }

 private:
  static State canonical(const std::vector<double>& x) {
    State y;
    for (int i = 0; i < 6; ++i) y[i] = x[i];
    return y;
  }
  Eigen::VectorXd controller_state(const std::vector<double>& x) const {
    Eigen::VectorXd z(static_cast<Eigen::Index>(x.size()) - z_start());
    for (int i = 0; i < z.size(); ++i) z[i] = x[z_start() + i];
    return z;
  }
  int z_start() const { return 8 + gaps_; }
  /// The wheels' rates relative to the chassis, phi_i' - pitch', from rolling: rad/s.
  std::array<double, 2> shaft_rates(const State& y) const {
    const double r = dynamics_.params.wheel_radius, D = dynamics_.params.wheel_track;
    return {(y[kV] + 0.5 * D * y[kHeadingRate]) / r - y[kPitchRate],
            (y[kV] - 0.5 * D * y[kHeadingRate]) / r - y[kPitchRate]};
  }
  std::array<GearPlay, 2> plays(const std::vector<double>& x, const Input& u) const {
    const std::array<double, 2> w = shaft_rates(canonical(x));
    return {gear_play(actuator_, u[kVR], w[0], x[8]), gear_play(actuator_, u[kVL], w[1], x[9])};
  }
  Engagement engagement(const std::vector<double>& x, const Input& u) const {
    if (gaps_ == 0) return kEngaged;
    const std::array<GearPlay, 2> p = plays(x, u);
    return {p[0].engaged, p[1].engaged};
  }
  /// After an accepted step from (x_before, t_before): true to keep it, false when it was
  /// undone to be retried shorter, because a gap met an end of its play inside it (the event
  /// location of actuator.hpp, play_meeting_fraction and snapped_gap).
  bool meet_play_ends(const std::vector<double>& x_before, double t_before) {
    const double fraction = play_meeting_fraction(actuator_, {x_before[8], x_before[9]}, {x_[8], x_[9]});
    if (fraction < 1.0) {
      const double taken = t_ - t_before;
      x_ = x_before;
      t_ = t_before;
      dt_ = std::max(taken * fraction, 1e-14 * std::max(1.0, std::abs(t_)));
      stepper_.reset();
      return false;
    }
    const std::array<GearPlay, 2> p = plays(x_, voltages(t_, canonical(x_), controller_state(x_)));
    for (int i = 0; i < 2; ++i) {
      const double g = snapped_gap(actuator_, x_[8 + i], p[static_cast<size_t>(i)]);
      if (g == x_[8 + i]) continue;
      x_[8 + i] = g;
      stepper_.reset();
    }
    return true;
  }
  Input voltages(double t, const State& y, const Eigen::VectorXd& z) const {
    return feedback_.voltages ? feedback_.voltages(t, y, z) : held_;
  }
  void rhs(const std::vector<double>& x, std::vector<double>& dxdt, double t) {
    ++stats_.rhs_evaluations;
    const State y = canonical(x);
    const Eigen::VectorXd z = controller_state(x);
    const Input u = voltages(t, y, z);
    State dy;
    if constexpr (HasPlay<Dynamics>::value) {
      if (gaps_ > 0) {
        const std::array<GearPlay, 2> p = plays(x, u);
        dy = dynamics_.derivative(y, u, load_, {p[0].engaged, p[1].engaged});
        dxdt[8] = p[0].gap_rate;
        dxdt[9] = p[1].gap_rate;
      } else {
        dy = dynamics_.derivative(y, u, load_);
      }
    } else {
      dy = dynamics_.derivative(y, u, load_);
    }
    for (int i = 0; i < 6; ++i) dxdt[i] = dy[i];
    dxdt[6] = y[kV] * std::cos(y[kHeading]);
    dxdt[7] = y[kV] * std::sin(y[kHeading]);
    if (z.size() > 0) {
      const Eigen::VectorXd dz = feedback_.state_rate ? feedback_.state_rate(t, y, z)
                                                      : Eigen::VectorXd::Zero(z.size());
      for (int i = 0; i < z.size(); ++i) dxdt[z_start() + i] = dz[i];
    }
  }
  bool state_finite() const {
    for (double v : x_)
      if (!std::isfinite(v)) return false;
    return true;
  }
  std::string work_budget_used_up() const {
    return "the run's work budget of " + std::to_string(options_.max_steps_per_run) +
           " integration steps is used up (a stiff or runaway solution)";
  }
  [[noreturn]] void fail(const std::string& what) const {
    std::ostringstream m;
    m << name_ << ": integration failed at t = " << t_ << " s: " << what;
    throw SimulationError(m.str());
  }
  double initial_step() const {
    const double guess = 1e-4;
    return options_.max_step_s > 0 ? std::min(guess, options_.max_step_s) : guess;
  }

  static constexpr long kMaxStepsPerAdvance = 200000;
  using Stepper = decltype(boost::numeric::odeint::make_controlled(
      1.0, 1.0, 0.0, boost::numeric::odeint::runge_kutta_dopri5<std::vector<double>>()));
  static Stepper make_stepper(const ModelOptions& options) {
    return boost::numeric::odeint::make_controlled(
        options.accuracy, options.accuracy, options.max_step_s,
        boost::numeric::odeint::runge_kutta_dopri5<std::vector<double>>());
  }

  std::string name_;
  Dynamics dynamics_;
  ModelOptions options_;
  Actuator actuator_;
  int gaps_;  ///< 2 gap states with gear backlash, else 0
  Stepper stepper_;
  std::vector<double> x_;
  double t_ = 0.0;
  double dt_ = 1e-4;
  double heading0_ = 0.0, s0_ = 0.0;
  Input held_ = Input::Zero();
  FeedbackLaw feedback_;
  ExternalLoad load_;
  IntegratorStats stats_;
  const std::atomic<bool>* stop_ = nullptr;
};

}  // namespace twip::ode
