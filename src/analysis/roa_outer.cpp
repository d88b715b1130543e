// The outer estimate of a region of attraction by simulation
// (twip/analysis/region_of_attraction.hpp): every run goes through the run pipeline's stages, as
// `twip simulate` runs them.
#include <algorithm>
#include <cmath>
#include <limits>

#include "../experiment/runner/run_units.hpp"
#include "twip/analysis/region_of_attraction.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/bisect.hpp"
#include "twip/format.hpp"
#include "twip/sim/noise.hpp"

namespace twip {

const std::vector<CriterionField>& recovery_criterion_fields() {
  using C = RecoveryCriterion;
  static const std::vector<CriterionField> fields{
      {"pitch", &C::pitch_rad, "rad", "largest pitch magnitude at the end of a run", true},
      {"pitch_rate", &C::pitch_rate_radps, "rad/s", "largest pitch_rate magnitude at the end", true},
      {"v", &C::v_mps, "m/s", "largest v magnitude at the end", true},
      {"heading_rate", &C::heading_rate_radps, "rad/s", "largest heading_rate magnitude at the end", true},
      {"duration", &C::duration_s, "s", "each run's length", false},
      {"fall_pitch", &C::fall_pitch_rad, "rad", "a run fails once the pitch magnitude passes this", false}};
  return fields;
}

void validate_recovery_criterion(const RecoveryCriterion& c, const std::string& source,
                                 const std::string& key_prefix) {
  for (const CriterionField& f : recovery_criterion_fields())
    if (!(std::isfinite(c.*f.member) && c.*f.member > 0.0))
      throw input_error(source, key_prefix + f.name, format_number(c.*f.member),
                        "must be a finite number > 0");
}

RecoveryVerdict judge_recovery(const Trajectory& trajectory, const RecoveryCriterion& c) {
  RecoveryVerdict v;
  v.status = trajectory.status;
  if (trajectory.status != RunStatus::ok) {
    v.reason = std::string(to_string(trajectory.status)) + ": " + trajectory.reason;
    return v;
  }
  if (trajectory.samples.empty()) {
    v.reason = "no samples";
    return v;
  }
  const State& y = trajectory.samples.back().y;
  const std::pair<int, double> limits[] = {{kPitch, c.pitch_rad},
                                           {kPitchRate, c.pitch_rate_radps},
                                           {kV, c.v_mps},
                                           {kHeadingRate, c.heading_rate_radps}};
  for (const auto& [i, limit] : limits)
    if (!(std::abs(y[i]) <= limit)) {
      v.reason = "not back at rest: |" + state_names()[i] + "| = " + format_number(std::abs(y[i])) +
                 " > " + format_number(limit) +
                 " at t = " + format_number(trajectory.samples.back().t_s) + " s";
      return v;
    }
  v.recovered = true;
  return v;
}

RecoverySimulator::RecoverySimulator(RunSpecification spec, RecoveryCriterion criterion,
                                     const std::atomic<bool>* stop)
    : spec_(std::move(spec)), criterion_(criterion), stop_(stop) {
  validate_recovery_criterion(criterion_, spec_.site.source, "criterion.");
  Scenario& s = spec_.scenario.scenario;
  s.duration_s = criterion_.duration_s;
  s.stop_pitch_rad = criterion_.fall_pitch_rad;
  s.max_saturated_s = 0.0;  // only the criterion judges: a long saturated push may still recover
  designed_ = design_controller(spec_.controller, spec_.model, spec_.robot, spec_.options,
                                s.ground_slope_rad, spec_.given_K, spec_.site);
}

Trajectory RecoverySimulator::trajectory(const State& x0) const {
  RunSpecification from_x0 = spec_;
  from_x0.scenario.scenario.initial_state = x0;
  return run_designed(from_x0, designed_, &build_lock_, stop_).run.trajectory;
}

RecoveryVerdict RecoverySimulator::attempt(const State& x0) const {
  return judge_recovery(trajectory(x0), criterion_);
}

RayLimit ray_limit(const RecoverySimulator& sim, const State& direction, const RaySearch& search) {
  return ray_limit([&sim](const State& x0) { return sim.attempt(x0); }, direction, search);
}

RayLimit ray_limit(const RecoveryOracle& attempt, const State& direction, const RaySearch& search) {
  RayLimit r;
  r.direction = direction;
  auto passes = [&](double a) {
    ++r.simulations;
    const RecoveryVerdict v = attempt(a * direction);
    if (!v.recovered) r.failure = v.reason;
    return v.recovered;
  };
  double ok = 0.0, failed = search.initial_scale;
  while (passes(failed)) {
    ok = failed;
    if (failed >= search.max_scale) {
      r.largest_recovered = ok;
      r.smallest_failed = std::numeric_limits<double>::infinity();
      return r;
    }
    failed = std::min(2.0 * failed, search.max_scale);
  }
  // Each failed midpoint is below the last one: r.failure ends as the verdict at smallest_failed.
  const BisectionBracket b =
      bisect_bracket(ok, failed, search.relative_tolerance, search.max_midpoints, passes);
  r.largest_recovered = b.largest_ok;
  r.smallest_failed = b.smallest_failed;
  return r;
}

void parallel_indices(long count, int jobs, const std::function<void(long)>& fn) {
  const RunContext context;  // no experiment: the loop only schedules and joins
  run_units(
      context, count, std::max(1, jobs),
      [&](Worker&, long k) {
        fn(k);
        return UnitOutput{};
      },
      [](const UnitOutput&) {});
}

std::vector<RayLimit> ray_limits(const RecoverySimulator& sim, const std::vector<State>& directions,
                                 const RaySearch& search, int jobs) {
  std::vector<RayLimit> out(directions.size());
  parallel_indices(static_cast<long>(directions.size()), jobs,
                   [&](long k) { out[k] = ray_limit(sim, directions[k], search); });
  return out;
}

}  // namespace twip
