// Command-line hardening (issue 11): no non-finite number printed as data, no argument echoed
// whole into an error line.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "test_support.hpp"

namespace {

using twip::testing::describe;
using twip::testing::run_cli;

const std::filesystem::path kHere = std::filesystem::temp_directory_path();

TEST(CliHardening, LinearizeRefusesANonFiniteLinearizationLikeSimulate) {
  // chassis_mass = 1e300 makes the mass matrix overflow; gravity = 1e300 the full model's
  // finite differences. Before, linearize --json printed null entries with exit 0.
  for (const auto& [model, set] : {std::pair<std::string, std::string>{"reduced", "chassis_mass=1e300"},
                                   {"reduced", "wheel_radius=1e-300"},
                                   {"full", "gravity=1e300"}}) {
    const auto r = run_cli({"linearize", "--model", model, "--set", set, "--json"}, kHere);
    EXPECT_EQ(r.exit_code, 2) << model << " " << set << "\n" << describe(r);
    EXPECT_EQ(r.out, "") << model << " " << set;
    EXPECT_NE(r.err.find("linearization is not finite for this robot"), std::string::npos) << r.err;
  }
  const auto fine = run_cli({"linearize", "--model", "reduced", "--json"}, kHere);
  EXPECT_EQ(fine.exit_code, 0) << describe(fine);
  EXPECT_EQ(fine.out.find("null"), std::string::npos) << fine.out;
}

TEST(CliHardening, AHugeArgumentIsShortenedInItsErrorLine) {
  const std::string huge(100000, 'x');
  // shorten_for_message keeps 77 characters and names the length; the rest of the line is a
  // fixed text well under 200 characters.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"simulate", "--" + huge, "1"},
        {"simulate", "--model", "reduced", "--controller", huge, "-o", "/tmp/twip_never.csv"},
        {"simulate", "--model", "reduced", "--x0", huge + "=1", "-o", "/tmp/twip_never.csv"},
        // issue 23, item 12: --model and a --set key went whole into the line (100 / 200 KB)
        {"linearize", "--model", huge, "--json"},
        {"linearize", "--model", "reduced", "--set", huge + "=1", "--json"},
        {"simulate", "--model", "reduced", "--set", "chassis_mass=" + huge, "-o", "/tmp/twip_never.csv"},
        {huge}}) {
    const auto r = run_cli(args, kHere);
    EXPECT_EQ(r.exit_code, 2) << describe(r).substr(0, 400);
    EXPECT_LT(r.err.size(), 400u) << r.err.substr(0, 400);
    EXPECT_NE(r.err.find(" characters)"), std::string::npos) << r.err.substr(0, 400);  // "... (N characters)"
  }
}

// Issue 23, item 1: the frequency search and the critical-delay scan are bounded in work,
// not in seconds of delay: a tiny --control-dt costs about what 1e-3 costs.
TEST(CliHardening, MarginsWorkIsBoundedForATinyControlPeriod) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"margins", "--model", "paper", "--controller", "lqr", "--control-dt", "1e-5", "--json"},
        {"margins", "--model", "paper", "--controller", "pismc", "--control-dt", "1e-9", "--json"},
        {"margins", "--model", "paper", "--controller", "lqr", "--control-dt", "1e-6", "--bode",
         (kHere / "twip_margins_bode_never_kept.csv").string(), "--json"}}) {
    // Before: past 60 s (1e-5) or std::bad_alloc. The work bound is the searches' own (a
    // fixed frequency grid, the critical-delay scan capped at 40 periods): the run ends, with
    // margins, inside ctest's timeout. How long it takes is measured, not asserted (2.5-2.9 s in
    // Release, issue 23's note): a timed assertion fails on a loaded or
    // sanitized build (46-64 s under ASan with two jobs) without any change in the bound.
    const auto r = run_cli(args, kHere);
    EXPECT_EQ(r.exit_code, 0) << describe(r).substr(0, 2000);
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("\"sampled\""), std::string::npos) << args[5] << ": " << r.out.substr(0, 500);
  }
  std::filesystem::remove(kHere / "twip_margins_bode_never_kept.csv");
}

}  // namespace
