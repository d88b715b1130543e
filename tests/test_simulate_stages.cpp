// The stages of simulate() one at a time (twip/sim/simulate_stages.hpp), and the discrete
// controller update (Controller::update) in a sampled run.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "twip/controllers/controller.hpp"
#include "twip/models/models.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/sim/noise.hpp"
#include "twip/sim/simulate.hpp"
#include "twip/sim/simulate_stages.hpp"

namespace twip {
namespace {

// ------------------------------------------------------------------ event schedule

struct Stop {
  double t;
  DueEvents due;
};

/// Every stop of a schedule from t = 0 to the end, as simulate() reaches them.
std::vector<Stop> all_stops(EventSchedule schedule, double end) {
  std::vector<Stop> stops;
  for (double t = 0.0; t < end && stops.size() < 1000;) {
    t = schedule.next_stop();
    stops.push_back({t, schedule.reach(t)});
  }
  return stops;
}

std::vector<double> times_of(const std::vector<Stop>& stops) {
  std::vector<double> t;
  for (const Stop& s : stops) t.push_back(s.t);
  return t;
}

TEST(EventSchedule, StopsAtEveryClockBreakpointAndTheOffsetOnIntegerMultiples) {
  Scenario s;
  s.duration_s = 0.1;
  s.output_period_s = 0.025;
  s.voltage_offset_from_s = 0.045;
  Disturbance d;
  d.kind = Disturbance::Kind::torque_pulse;
  d.t_s = 0.033;
  d.duration_s = 0.017;  // ends at 0.033 + 0.017, within round-off of 0.05 (not bitwise)
  s.disturbances = {d};
  const std::vector<Stop> stops = all_stops(EventSchedule(s, 0.01, false), s.duration_s);
  // Clock instants are k * period exactly (EXPECT_EQ: no accumulated sums), breakpoints and
  // the offset start their own values; 0.05 is one stop for output, control and the end of
  // the pulse, so the list has no 1e-17 s step beside it.
  const std::vector<double> expected = {1 * 0.01, 2 * 0.01, 1 * 0.025, 3 * 0.01, 0.033,
                                        4 * 0.01, 0.045,    2 * 0.025, 6 * 0.01, 7 * 0.01,
                                        3 * 0.025, 8 * 0.01, 9 * 0.01, 0.1};
  ASSERT_EQ(stops.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    if (i == 7) continue;  // the merged stop: checked below
    EXPECT_EQ(stops[i].t, expected[i]) << i;
  }
  const Stop& merged = stops[7];
  EXPECT_LE(std::abs(merged.t - 0.05), event_tolerance(0.05));
  EXPECT_TRUE(merged.due.output && merged.due.control && merged.due.load_changes);
  // The load is evaluated at the breakpoint itself (the later of it and the stop).
  EXPECT_EQ(merged.due.load_time_s, std::max(merged.t, d.t_s + d.duration_s));
  EXPECT_TRUE(stops[4].due.load_changes && !stops[4].due.control && !stops[4].due.output);
  EXPECT_EQ(stops[4].due.load_time_s, 0.033);
  EXPECT_TRUE(stops[6].due.offset_starts && !stops[6].due.control);
  int offsets = 0, controls = 0, outputs = 0;
  for (const Stop& stop : stops) {
    offsets += stop.due.offset_starts;
    controls += stop.due.control;
    outputs += stop.due.output;
    EXPECT_FALSE(stop.due.measurement);  // not measuring
  }
  EXPECT_EQ(offsets, 1);
  EXPECT_EQ(controls, 10);  // 0.01 ... 0.1
  EXPECT_EQ(outputs, 4);    // 0.025 ... 0.1, the end among them
  EXPECT_TRUE(stops.back().due.output && stops.back().due.control);
}

TEST(EventSchedule, TheEndIsAlwaysAStopAndAnOutputEvenOffTheGrid) {
  Scenario s;
  s.duration_s = 0.055;
  s.output_period_s = 0.02;
  const std::vector<double> expected = {1 * 0.02, 2 * 0.02, 0.055};
  const std::vector<Stop> stops = all_stops(EventSchedule(s, 0.0, false), s.duration_s);
  EXPECT_EQ(times_of(stops), expected);
  for (const Stop& stop : stops) EXPECT_TRUE(stop.due.output && !stop.due.control);
}

TEST(EventSchedule, MeasurementsComeDelayBeforeEachControlInstantInsideTheRun) {
  Scenario s;
  s.duration_s = 0.05;
  s.output_period_s = 0.05;
  s.measurement.delay_s = 0.004;
  std::vector<double> measured, dated;
  for (const Stop& stop : all_stops(EventSchedule(s, 0.01, true), s.duration_s))
    if (stop.due.measurement) measured.push_back(stop.t), dated.push_back(stop.due.measurement_time_s);
  // k T - delay for k = 1 ... 5 (the control instants <= 0.05), exact: not rounded to a grid.
  const std::vector<double> expected = {1 * 0.01 - 0.004, 2 * 0.01 - 0.004, 3 * 0.01 - 0.004,
                                        4 * 0.01 - 0.004, 5 * 0.01 - 0.004};
  EXPECT_EQ(measured, expected);
  EXPECT_EQ(dated, expected);
}

TEST(EventSchedule, ADelayOfWholePeriodsPutsMeasurementsOnTheControlGridBitForBit) {
  Scenario s;
  s.duration_s = 0.05;
  s.output_period_s = 0.05;
  s.measurement.delay_s = 0.02;
  const std::vector<Stop> stops = all_stops(EventSchedule(s, 0.01, true), s.duration_s);
  // k T - 2 T for k = 3, 4, 5 is (k - 2) T to the bit, so measurement and control instants
  // share one stop (k = 1, 2 would be <= 0: the control instants use the t = 0 measurement).
  const std::vector<double> expected = {1 * 0.01, 2 * 0.01, 3 * 0.01, 4 * 0.01, 5 * 0.01};
  EXPECT_EQ(times_of(stops), expected);
  for (size_t i = 0; i < stops.size(); ++i) {
    EXPECT_EQ(stops[i].due.measurement, i < 3) << i;
    if (i < 3) EXPECT_EQ(stops[i].due.measurement_time_s, expected[i]);
    EXPECT_TRUE(stops[i].due.control);
  }
  // A delay of the whole run or more: no measurement but the one at t = 0.
  s.measurement.delay_s = 0.05;
  for (const Stop& stop : all_stops(EventSchedule(s, 0.01, true), s.duration_s))
    EXPECT_FALSE(stop.due.measurement) << stop.t;
}

// ------------------------------------------------------------------ sensor

State state_with(double s_m, double pitch) {
  State y = State::Zero();
  y[kS] = s_m;
  y[kPitch] = pitch;
  return y;
}

TEST(Sensor, ReturnsTheMeasurementTakenAtTMinusDelayAndTheFirstOneBeforeTheDelay) {
  Measurement m;
  m.delay_s = 0.003;
  Sensor sensor(m);
  sensor.take(0.0, state_with(0.0, 0.1));
  EXPECT_EQ(sensor.seen_at(0.0), state_with(0.0, 0.1));
  EXPECT_EQ(sensor.seen_at(0.002), state_with(0.0, 0.1));  // t < delay: the t = 0 one
  sensor.take(0.007, state_with(1.0, 0.2));
  sensor.take(0.017, state_with(2.0, 0.3));
  EXPECT_EQ(sensor.seen_at(0.009), state_with(0.0, 0.1));  // t - delay = 0.006 < 0.007
  EXPECT_EQ(sensor.seen_at(0.01), state_with(1.0, 0.2));   // t - delay = 0.007 (round-off)
  EXPECT_EQ(sensor.seen_at(0.015), state_with(1.0, 0.2));
  EXPECT_EQ(sensor.seen_at(0.02), state_with(2.0, 0.3));
  EXPECT_EQ(sensor.seen_at(0.5), state_with(2.0, 0.3));  // the latest one is kept
}

TEST(Sensor, AddsTheSeededNoiseOfEachDrawInTheOrderTaken) {
  Measurement m;
  m.noise_std[kPitch] = 0.01;
  m.noise_std[kHeadingRate] = 0.2;
  m.seed = 7;
  Sensor sensor(m);
  const State y = state_with(0.5, 0.1);
  for (std::uint64_t j = 0; j < 3; ++j) {
    sensor.take(0.001 * j, y);
    State expected = y;  // the same operations as the documented formula: bitwise equal
    expected[kPitch] += 0.01 * standard_normal(7, j, kPitch);
    expected[kHeadingRate] += 0.2 * standard_normal(7, j, kHeadingRate);
    EXPECT_EQ(sensor.seen_at(0.001 * j), expected) << "draw " << j;
  }
}

// ------------------------------------------------------------------ saturation watch

TEST(SaturationWatch, FiresAfterExactlyMaxSaturatedAtOneRail) {
  SaturationWatch watch(12.0, 0.5);
  EXPECT_EQ(watch.check(0.125, Input(3.0, 12.0)), "");  // V_L reaches +12 V at 0.125
  EXPECT_EQ(watch.check(0.5, Input(12.0, 12.0)), "");   // V_R from 0.5
  // 0.625 - 0.125 = 0.5 exactly in binary: the first instant the stretch is long enough.
  EXPECT_EQ(watch.check(std::nextafter(0.625, 0.0), Input(12.0, 12.0)), "");
  EXPECT_EQ(watch.check(0.625, Input(12.0, 12.0)),
            "the V_L command stayed at the +12 V supply limit from t = 0.125 s to t = 0.625 s "
            "(max_saturated 0.5 s)");
}

TEST(SaturationWatch, SwitchingRailsOrLeavingTheRailRestartsTheStretch) {
  SaturationWatch watch(12.0, 0.5);
  EXPECT_EQ(watch.check(0.0, Input(-12.0, 0.0)), "");
  EXPECT_EQ(watch.check(0.25, Input(12.0, 0.0)), "");  // the other rail: still controlling
  EXPECT_EQ(watch.check(0.5, Input(12.0, 0.0)), "");   // 0.25 s at +12 V, not 0.5
  EXPECT_EQ(watch.check(0.625, Input(11.99, 0.0)), "");  // off the rail
  EXPECT_EQ(watch.check(1.0, Input(12.0, 0.0)), "");
  // Within the 1e-12 relative rail tolerance counts as at the rail.
  EXPECT_EQ(watch.check(1.5, Input(-12.0 * (1 - 1e-13), 0.0)), "");  // switched at 1.5
  EXPECT_EQ(watch.check(2.0, Input(-12.0, 0.0)),
            "the V_R command stayed at the -12 V supply limit from t = 1.5 s to t = 2 s "
            "(max_saturated 0.5 s)");
}

TEST(SaturationWatch, IsOffWithoutASupplyLimitOrWithMaxSaturatedZero) {
  SaturationWatch no_limit(0.0, 0.5), never_stop(12.0, 0.0);
  for (double t : {0.0, 1.0, 10.0}) {
    EXPECT_EQ(no_limit.check(t, Input(12.0, 12.0)), "");
    EXPECT_EQ(never_stop.check(t, Input(12.0, 12.0)), "");
  }
}

// ------------------------------------------------------------------ state checks, recording

TEST(StateChecks, NonFiniteOrFasterThanTheLimitDivergesAndPastTheFallLimitFell) {
  State y = State::Zero();
  y[kPitchRate] = 1000.0;  // at the limit is still in range: the check is strict
  EXPECT_NO_THROW(check_state(0.5, y, 1000.0));
  y[kHeadingRate] = -1000.5;
  try {
    check_state(0.5, y, 1000.0);
    ADD_FAILURE() << "no SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_EQ(std::string(e.what()),
              "the state left the physical range at t = 0.5 s (|v| or a rate = 1000.5 > 1000)");
  }
  y = State::Zero();
  y[kS] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(check_state(0.5, y, 1000.0), SimulationError);

  y = State::Zero();
  y[kPitch] = -1.2;
  EXPECT_EQ(fall_reason(0.25, y, 1.2), "");  // |pitch| must exceed the limit
  y[kPitch] = -1.25;
  EXPECT_EQ(fall_reason(0.25, y, 1.2), "|pitch| = 1.25 rad exceeded the fall limit 1.2 rad at t = 0.25 s");
}

TEST(Recording, StoresTheSampleWithTheSampledStateAndRefusesNonFiniteVoltages) {
  std::vector<Observation> samples;
  Observation o;
  o.t_s = 0.25;
  o.voltages = Input(1.0, -2.0);
  const Eigen::VectorXd z = Eigen::VectorXd::Constant(2, 3.0);
  store_sample(o, &z, samples);
  store_sample(o, nullptr, samples);  // continuous: the plant's own z is kept (empty here)
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0].z, z);
  EXPECT_EQ(samples[1].z.size(), 0);
  EXPECT_EQ(samples[0].voltages, Input(1.0, -2.0));
  o.voltages[kVL] = INFINITY;
  EXPECT_THROW(store_sample(o, &z, samples), SimulationError);
  o.voltages[kVL] = NAN;
  EXPECT_THROW(store_sample(o, nullptr, samples), SimulationError);
  EXPECT_EQ(samples.size(), 2u);  // nothing non-finite was stored
}

// ------------------------------------------------------------------ discrete update

/// A controller with one state whose rate depends on t, e and z nonlinearly: the default
/// update must be the Euler step of exactly this rate.
class NonlinearRate : public Controller {
 public:
  using Controller::Controller;
  std::string name() const override { return "nonlinear-rate"; }
  int state_dim() const override { return 2; }
  Input law(double, const State&, const Eigen::VectorXd&) const override { return Input::Zero(); }
  Eigen::VectorXd state_rate(double t, const State& e, const Eigen::VectorXd& z) const override {
    Eigen::VectorXd rate(2);
    rate << std::sin(e[kPitch] * z[1]) + t, e[kS] / 3.0 - z[0] * z[0];
    return rate;
  }
};

TEST(DiscreteUpdate, TheDefaultIsTheEulerStepOfTheRateBitForBit) {
  ControllerOptions options;
  ReferencePoint ramp;
  ramp.v_mps = 0.3;
  options.reference.points = {ramp};
  const NonlinearRate controller(options);
  Eigen::VectorXd z(2);
  z << 0.1, -0.7;
  const State y = state_with(0.37, 0.05);
  for (double T : {1e-3, 0.01, 0.1}) {
    for (double t : {0.0, 0.123, 4.5}) {
      Eigen::VectorXd euler = z;
      euler += T * controller.rate(t, y, z);  // what the sampled loop computed before update()
      EXPECT_EQ(controller.next_state(t, y, z, T), euler) << "T " << T << " t " << t;
      EXPECT_EQ(controller.update(t, y - options.reference.at(t), z, T), euler);
    }
  }
}

/// z[k+1] = a z_k + (1 - a) e_s(t_k): a first-order low-pass of the position error, written
/// directly as a discrete law (no fake rate). Its voltages are zero, so the plant stays at rest.
class PositionFilter : public Controller {
 public:
  PositionFilter(ControllerOptions options, double a) : Controller(std::move(options)), a_(a) {}
  std::string name() const override { return "position-filter"; }
  int state_dim() const override { return 1; }
  Input law(double, const State&, const Eigen::VectorXd&) const override { return Input::Zero(); }
  Eigen::VectorXd update(double, const State& e, const Eigen::VectorXd& z, double) const override {
    return a_ * z + Eigen::VectorXd::Constant(1, (1 - a_) * e[kS]);
  }

 private:
  double a_;
};

/// z[k+1] = z_k + T e_s(t_k): the exact discrete integrator (rectangle rule) of the error.
class PositionSum : public Controller {
 public:
  using Controller::Controller;
  std::string name() const override { return "position-sum"; }
  int state_dim() const override { return 1; }
  Input law(double, const State&, const Eigen::VectorXd&) const override { return Input::Zero(); }
  Eigen::VectorXd update(double, const State& e, const Eigen::VectorXd& z, double T) const override {
    return z + Eigen::VectorXd::Constant(1, T * e[kS]);
  }
};

constexpr double kControlPeriod = 0.01;  // s

/// Sampled at kControlPeriod, tracking the reference of one point.
ControllerOptions sampled_towards(const ReferencePoint& point) {
  ControllerOptions options;
  options.sample_period_s = kControlPeriod;
  options.reference.points = {point};
  return options;
}

/// A 0.2 s sampled run at rest (x0 = 0, zero volts), output instants on the control instants:
/// samples at t = 0, 0.01, ..., 0.2.
Trajectory run_at_rest(const Controller& controller) {
  std::unique_ptr<Plant> plant = make_plant("reduced", paper_robot_params(), ModelOptions{}, "test");
  Scenario s;
  s.duration_s = 0.2;
  s.output_period_s = kControlPeriod;
  Trajectory traj = simulate(*plant, controller, s);
  EXPECT_EQ(traj.status, RunStatus::ok) << traj.reason;
  EXPECT_EQ(traj.samples.size(), 21u);
  for (const Observation& o : traj.samples) EXPECT_EQ(o.y, State::Zero()) << o.t_s;  // at rest
  return traj;
}

TEST(DiscreteUpdate, ASampledRunAdvancesAnOverriddenUpdateAsItsDiscreteLaw) {
  // Reference s = 0.5 m from t = 0, robot at rest at s = 0: e_s = -0.5 at every instant, so
  // the filter gives z_k = -0.5 (1 - a^k). The sample at t_j = j T is stored after the update
  // at t_j: it holds z_{j+1}. Tolerance: each step rounds twice (<= 1 ulp of |z| <= 0.5) and
  // the recursion damps old errors by a, so |error| <= 2 * 2^-53 * 0.5 / (1 - a) = 2.2e-15;
  // std::pow adds ~1 ulp. 1e-14 is well above that and far below the 0.5 a^k(1-a) ~ 1e-2
  // step between consecutive values any off-by-one in k would show.
  ReferencePoint target;
  target.s_m = 0.5;
  const double a = 0.9;
  const Trajectory traj = run_at_rest(PositionFilter(sampled_towards(target), a));
  for (size_t j = 0; j < traj.samples.size(); ++j) {
    ASSERT_EQ(traj.samples[j].z.size(), 1) << j;
    EXPECT_NEAR(traj.samples[j].z[0], -0.5 * (1 - std::pow(a, j + 1.0)), 1e-14) << j;
  }
}

TEST(DiscreteUpdate, TheUpdateSeesEachControlInstantAndThePeriod) {
  // Ramp reference s = v t: e_s(t_k) = -v k T, so the rectangle-rule sum after the update at
  // t_j is z_{j+1} = -v T^2 (0 + 1 + ... + j) = -v T^2 j (j + 1) / 2. Relative tolerance
  // 1e-13: ~40 rounded additions of values of one sign (<= 40 ulp), versus the T^2 scaling or
  // a shifted index that would change the value by >= 1/(j+1) relative.
  ReferencePoint ramp;
  ramp.v_mps = 0.3;
  const Trajectory traj = run_at_rest(PositionSum(sampled_towards(ramp)));
  const double T = kControlPeriod;
  for (size_t j = 0; j < traj.samples.size(); ++j) {
    ASSERT_EQ(traj.samples[j].z.size(), 1) << j;
    const double expected = -0.3 * T * T * j * (j + 1.0) / 2;
    EXPECT_NEAR(traj.samples[j].z[0], expected, 1e-13 * std::abs(expected)) << j;
  }
}

}  // namespace
}  // namespace twip
