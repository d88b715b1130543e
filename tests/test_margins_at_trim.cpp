// The study report's loop analysis compares a fixed (rest-designed) gain and a gain designed
// at the operating point on the same linearization: each rest design is also analysed at every
// scenario trim a design-point controller linearized (margins_report.cpp).
#include <gtest/gtest.h>

#include <string>

#include "test_support.hpp"

namespace twip {
namespace {

using testing::describe;
using testing::source_file;

class MarginsAtTrim : public testing::ScratchDirTest {};

TEST_F(MarginsAtTrim, RestDesignIsAlsoAnalysedAtTheScenarioTrim) {
  write("s.yaml", "name: op\nrobot: " + source_file("models/paper.yaml") +
                      "\nmodels: [reduced]\ncontrollers:\n  - {name: lqr_rest, type: lqr}\n"
                      "  - {name: lqr_op, type: lqr, design_point: {}}\n"
                      "scenarios: [{name: slope3, duration: 1, slope: 0.05235987755982988}]\n");
  const testing::RunResult r = testing::run_cli({"run", "s.yaml", "-o", "out", "--quiet"}, dir_);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const std::string report = testing::slurp_existing(path("out/report.md"));
  // Three pairings: the rest gain at rest, the rest gain at the slope's trim (pitch 0.0925 rad),
  // the operating-point gain at that trim. The trim's linearization differs from rest in the
  // pitch stiffness (cos 0.0925 = 0.9957), so the rest gain's MIMO disk margin moves from
  // 0.846 to 0.842 there, and the gain designed at the trim has 0.845: distinct rows.
  const auto row = [&report](const std::string& label) {
    const size_t at = report.find("| " + label + " | continuous |");
    return at == std::string::npos ? std::string() : report.substr(at, report.find('\n', at) - at);
  };
  const std::string rest = row("lqr_rest / reduced");
  const std::string rest_at_trim = row("lqr_rest / reduced (rest design at slope3's trim)");
  const std::string op = row("lqr_op / reduced (slope3)");
  ASSERT_FALSE(rest.empty() || rest_at_trim.empty() || op.empty()) << report;
  EXPECT_NE(rest.find("| 0.846 (×"), std::string::npos) << rest;
  EXPECT_NE(rest_at_trim.find("| 0.842 (×"), std::string::npos) << rest_at_trim;
  EXPECT_NE(op.find("| 0.845 (×"), std::string::npos) << op;
}

}  // namespace
}  // namespace twip
