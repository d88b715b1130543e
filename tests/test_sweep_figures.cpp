// Reports under sweeps (issue 13 part 8): per figure kind, on studies with 1, 2 and 3 sweep
// axes, the figure files exist and figures/figures.json (the plot script's description) says
// what they plot: the bisection limit against the first axis with units, maps with one row
// drawn as lines, no empty figure.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "test_support.hpp"

namespace twip {
namespace {

using testing::describe;
using testing::source_file;

class SweepFigures : public testing::ScratchDirTest {
 protected:
  /// A tiny study: reduced only, a tilt, the given sweep axes and an x0.pitch bisection.
  nlohmann::json figures_of(const std::string& sweeps,
                            const std::string& bisection = "{low: 0.05, high: 1.2, tolerance: 0.3}") {
    write("s.yaml", "name: s\nrobot: " + source_file("models/paper.yaml") +
                        "\nmodels: [reduced]\ncontrollers: [{name: lqr, type: lqr}]\n"
                        "scenarios: [{name: tilt, x0: {pitch: 0.1}, duration: 1.5, sample_dt: 0.01}]\n"
                        "sweeps: " + sweeps + "\n"
                        "bisection: " + bisection.substr(0, bisection.size() - 1) +
                        ", param: scenario.x0.pitch}\n");
    const testing::RunResult r = testing::run_cli({"run", "s.yaml", "-o", "out", "--quiet"}, dir_);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    // The script's own description (what `plot_results.py --describe out` prints).
    nlohmann::json j = nlohmann::json::parse(testing::slurp_existing(path("out/figures/figures.json")),
                                             nullptr, false);
    for (const auto& f : j["figures"])
      EXPECT_TRUE(std::filesystem::exists(path("out/figures") / f["file"].get<std::string>())) << f;
    return j;
  }
  static nlohmann::json figure(const nlohmann::json& j, const std::string& file) {
    for (const auto& f : j["figures"])
      if (f["file"] == file) return f;
    ADD_FAILURE() << file << " not described: " << j.dump();
    return nlohmann::json::object();
  }
};

TEST_F(SweepFigures, OneTwoAndThreeAxes) {
  // One axis: the map degenerates to a line plot; the bisection limit is a line against it.
  const nlohmann::json one = figures_of("[{param: payload.mass, values: [0, 0.5]}]");
  EXPECT_EQ(figure(one, "map_tilt_lqr.png")["kind"], "lines");
  EXPECT_EQ(figure(one, "map_tilt_lqr.png")["x"], "payload.mass (kg)");
  const nlohmann::json b1 = figure(one, "bisection_tilt.png");
  EXPECT_EQ(b1["kind"], "lines");
  EXPECT_EQ(b1["x"], "payload.mass (kg)");
  EXPECT_EQ(b1["y"], "largest recovered scenario.x0.pitch (rad)");
  EXPECT_EQ(b1["lines"], 1);  // one controller x model
  EXPECT_EQ(b1["xscale"], "linear");  // 0 .. 0.5: no 10x span of positive values
  // Two axes of two values: a real map; the bisection has a line per second-axis value.
  const nlohmann::json two = figures_of("[{param: payload.mass, values: [0, 0.5]}, "
                                        "{param: \"controller.R[0]\", values: [0.005, 0.01]}]");
  EXPECT_EQ(figure(two, "map_tilt_lqr.png")["kind"], "map");
  EXPECT_EQ(figure(two, "bisection_tilt.png")["lines"], 2);
  // Three axes, the second of one value: lines again, a panel's worth per third-axis value.
  const nlohmann::json three = figures_of(
      "[{param: payload.mass, values: [0, 0.5]}, {param: scenario.duration, values: [1.5]}, "
      "{param: \"controller.Q[2]\", values: [100, 2000]}]");
  EXPECT_EQ(figure(three, "map_tilt_lqr.png")["kind"], "lines");
  EXPECT_EQ(figure(three, "map_tilt_lqr.png")["lines"], 2);
  EXPECT_EQ(figure(three, "bisection_tilt.png")["lines"], 2);
  EXPECT_EQ(figure(two, "map_tilt_lqr.png")["y"], "controller.R[0]");  // a weight: no unit
  for (const nlohmann::json* j : {&one, &two, &three})  // no full model: no mismatch figure
    for (const auto& f : (*j)["figures"]) EXPECT_NE(f["file"], "mismatch.png");
  EXPECT_FALSE(std::filesystem::exists(path("out/figures/mismatch.png")));
}

// A figure the script does not draw is named in report.md with the script's reason, not
// silently missing: a bisection whose low end (1.4 rad, beyond any recovery of this robot:
// the wheels cannot accelerate it back) already fails has no limit to plot.
TEST_F(SweepFigures, ASkippedFigureIsNamedInTheReportWithItsReason) {
  const nlohmann::json j = figures_of("[{param: payload.mass, values: [0, 0.5]}]",
                                      "{low: 1.4, high: 1.5, tolerance: 0.05}");
  ASSERT_TRUE(j.contains("skipped")) << j.dump();
  bool listed = false;
  for (const auto& s : j["skipped"]) listed = listed || s["file"] == "bisection_tilt.png";
  EXPECT_TRUE(listed) << j.dump();
  const std::string report = testing::slurp_existing(path("out/report.md"));
  EXPECT_NE(report.find("Not drawn:\n\n- bisection_tilt.png: no search recovered even at the low "
                        "end: nothing to plot\n"),
            std::string::npos)
      << report;
}

}  // namespace
}  // namespace twip
