// Regions of attraction by simulation (twip/analysis/region_of_attraction.hpp): the ray search
// against a closed-form region, the rays against the run pipeline `twip simulate` uses, slices
// against rays, the Monte-Carlo volume's interval and its independence of the thread count,
// and the command line.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "twip/analysis/region_of_attraction.hpp"

namespace twip {
namespace {

RunSpecification paper_lqr_on_exact(double saturation_V = 12.0) {
  RunSpecification run;
  run.model = "exact";
  run.robot = paper_robot_params();
  run.controller.type = run.controller.label = "lqr";
  run.controller.options.saturation_V = saturation_V;
  return run;
}

// x' = a x + b sat_U(-k x) with a, b > 0, k > a / b: saturated, x' = a x - b U sign(x) falls
// back iff |x| < b U / a, and inside the linear zone it decays: the region is |x| < b U / a
// exactly. Its verdict is written in closed form (no integration), so the test isolates
// the ray search.
TEST(RoaRays, RayLimitOfASaturatedScalarLoopIsItsClosedFormBoundary) {
  const double a = 9.0, b = 3.0, U = 12.0, boundary = b * U / a;  // 4
  const RecoveryOracle oracle = [&](const State& x0) {
    RecoveryVerdict v;
    v.recovered = std::abs(x0[kPitch]) < boundary;
    return v;
  };
  RaySearch search;
  for (const double sign : {1.0, -1.0}) {
    State d = State::Zero();
    d[kPitch] = 2.0 * sign;  // the limit is the scale a with |a d| = boundary: 2
    const RayLimit r = ray_limit(oracle, d, search);
    EXPECT_LE(r.largest_recovered, 2.0);
    EXPECT_GE(r.smallest_failed, 2.0);
    // The bisection stops once the bracket is within relative_tolerance of its upper end.
    EXPECT_LE(r.smallest_failed - r.largest_recovered,
              search.relative_tolerance * r.smallest_failed);
  }
  // A region with no boundary below max_scale: recovered up to it, no failed point.
  const RayLimit open = ray_limit(
      [](const State&) {
        return RecoveryVerdict{true, RunStatus::ok, ""};
      },
      State::Unit(kV), search);
  EXPECT_EQ(open.largest_recovered, search.max_scale);
  EXPECT_TRUE(std::isinf(open.smallest_failed));
}

// The ray limits are those of the pipeline `twip simulate` runs: at the limit state the run
// through run_pipeline recovers, at the failed end it does not.
TEST(RoaRays, LimitsAgreeWithTheRunPipeline) {
  const RecoverySimulator sim(paper_lqr_on_exact(), RecoveryCriterion{});
  State d = State::Zero();
  d[kPitch] = 1.0;
  d[kPitchRate] = -3.0;
  const RayLimit r = ray_limit(sim, d, RaySearch{});
  ASSERT_GT(r.largest_recovered, 0.0);
  ASSERT_TRUE(std::isfinite(r.smallest_failed));
  for (const auto& [scale, recovers] :
       {std::pair{r.largest_recovered, true}, {r.smallest_failed, false}}) {
    RunSpecification run = paper_lqr_on_exact();
    run.scenario.scenario.initial_state = scale * d;
    run.scenario.scenario.duration_s = 10.0;
    run.scenario.scenario.max_saturated_s = 0.0;
    const PipelineRun done = run_pipeline(run);
    EXPECT_EQ(judge_recovery(done.run.trajectory, RecoveryCriterion{}).recovered, recovers)
        << scale;
  }
  // Without saturation the same controller recovers from further out: the limit is the
  // actuator's (12 V is reached at a small fraction of the saturated limit's tilt).
  const RecoverySimulator unsaturated(paper_lqr_on_exact(0.0), RecoveryCriterion{});
  EXPECT_GT(ray_limit(unsaturated, d, RaySearch{}).largest_recovered, 1.5 * r.largest_recovered);
}

// Along the grid's axis the map and the rays at angles 0 and pi agree: grid points below the
// ray's recovered limit recovered, those beyond its failed end fell (this region is
// star-shaped along pitch; a point inside the bisection bracket may go either way).
TEST(RoaSlices, MapsAgreeWithTheirBoundaryRays) {
  const RecoverySimulator sim(paper_lqr_on_exact(), RecoveryCriterion{});
  SliceRequest request;
  request.x_min = -0.3, request.x_max = 0.3, request.y_min = -3, request.y_max = 3;
  request.nx = 13, request.ny = 5;  // odd: the row y = 0 is on the grid
  request.boundary_rays = 4;        // angles 0, pi/2, pi, 3 pi/2
  const Slice s = recovery_slice(sim, request, RaySearch{}, 2);
  ASSERT_EQ(s.boundary.size(), 4u);
  const int row = 2;
  ASSERT_EQ(s.ys[row], 0.0);
  int checked = 0;
  for (int i = 0; i < request.nx; ++i) {
    const double x = s.xs[i];
    const RayLimit& ray = s.boundary[x >= 0 ? 0 : 2];
    const double scale = std::abs(x / ray.direction[kPitch]);
    if (scale <= ray.largest_recovered) {
      EXPECT_EQ(s.recovered[row * request.nx + i], 1) << x;
      ++checked;
    }
    if (scale >= ray.smallest_failed) {
      EXPECT_EQ(s.recovered[row * request.nx + i], 0) << x;
      ++checked;
    }
  }
  EXPECT_EQ(checked, request.nx);  // no grid point fell inside a bracket of 1e-3
  // The same map on one thread: identical.
  EXPECT_EQ(recovery_slice(sim, request, RaySearch{}, 1).recovered, s.recovered);
}

TEST(RoaVolume, WilsonIntervalMatchesItsClosedForm) {
  // k = 50, n = 100, z = 1.959964: centre 0.5, half-width z/(1 + z^2/n) sqrt(1/400 + z^2/40000)
  // = 0.09617 (Wilson 1927); 1e-4 covers the printed digits.
  const auto ci = wilson_interval(50, 100, 0.95);
  EXPECT_NEAR(ci[0], 0.40383, 1e-4);
  EXPECT_NEAR(ci[1], 0.59617, 1e-4);
  const auto none = wilson_interval(0, 20, 0.95);
  EXPECT_EQ(none[0], 0.0);
  EXPECT_NEAR(none[1], 0.16113, 1e-4);  // z^2/(n + z^2)
}

TEST(RoaVolume, EstimateIsTheSameOnAnyThreadCountAndBracketsTheSampledFraction) {
  const RecoverySimulator sim(paper_lqr_on_exact(), RecoveryCriterion{});
  VolumeRequest r;
  r.low[kPitch] = -0.3, r.high[kPitch] = 0.3;
  r.low[kPitchRate] = -2, r.high[kPitchRate] = 2;
  r.samples = 40;
  const VolumeEstimate one = roa_volume(sim, r, 1), two = roa_volume(sim, r, 2);
  EXPECT_EQ(one.recovered, two.recovered);
  EXPECT_EQ(one.volume, two.volume);
  EXPECT_DOUBLE_EQ(one.box_volume, 0.6 * 4.0);
  // The box reaches past the pitch ray's limit (about 0.14 rad) and holds the origin: some
  // samples recover and some fall.
  EXPECT_GT(one.recovered, 0);
  EXPECT_LT(one.recovered, one.samples);
  EXPECT_LE(one.fraction_low, one.fraction);
  EXPECT_GE(one.fraction_high, one.fraction);
}

TEST(RoaCli, PrintsTheLibrarysRayLimitsAndRefusesBadInput) {
  using testing::run_cli;
  const auto dir = std::filesystem::temp_directory_path();
  const auto r =
      run_cli({"roa", "--model", "exact", "--controller", "lqr", "--saturation", "12", "--ray",
               "pitch=1,pitch_rate=-3", "--ray", "v=1", "--json", "--jobs", "2"},
              dir);
  ASSERT_EQ(r.exit_code, 0) << testing::describe(r);
  const auto j = nlohmann::json::parse(r.out);
  const RecoverySimulator sim(paper_lqr_on_exact(), RecoveryCriterion{});
  State d = State::Zero();
  d[kPitch] = 1.0, d[kPitchRate] = -3.0;
  EXPECT_EQ(j["rays"][0]["largest_recovered"].get<double>(),
            ray_limit(sim, d, RaySearch{}).largest_recovered);
  EXPECT_EQ(j["rays"].size(), 2u);
  for (const auto& [flag, value] :
       std::vector<std::pair<std::string, std::string>>{{"--ray", "yaw=1"},
                                                        {"--ray", "pitch=0"},
                                                        {"--slice", "pitch,pitch"},
                                                        {"--settle", "pitch=-1"},
                                                        {"--box", "pitch=-1"}}) {
    const auto bad = run_cli({"roa", "--model", "exact", "--controller", "lqr", flag, value}, dir);
    EXPECT_EQ(bad.exit_code, 2) << flag << " " << value << testing::describe(bad);
    EXPECT_NE(bad.err.find(flag), std::string::npos) << bad.err;
  }
}

}  // namespace
}  // namespace twip
