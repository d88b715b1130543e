// `twip view` and the viewer page (docs/viewer.md), without a browser (the browser checks are
// web/tests/viewer_browser_test.mjs, ctest label browser): the CLI writes the library's bytes;
// the page's data are the CSV's numbers exactly, named by trajectory_columns() with the
// sidecar's units; bad input exits 2 naming the file and field and writes nothing; the size
// of a 10 s run at 100 Hz; report.html holds report.md's text.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "twip/io/results.hpp"
#include "twip/io/table.hpp"
#include "twip/io/viewer_page.hpp"
#include "twip/io/viewer_report.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using twip::testing::describe;
using twip::testing::run_cli;
using twip::testing::slurp;

namespace {

class Viewer : public twip::testing::ScratchDirTest {
 protected:
  /// A `twip simulate` trajectory (with its sidecar) named `name` in the scratch folder.
  std::string simulate(const std::string& model, const std::string& name,
                       const std::string& duration = "1") {
    const auto r = run_cli({"simulate", "--quiet", "--model", model, "--controller", "lqr", "--x0",
                            "pitch=0.2,heading_rate=2", "--duration", duration, "-o", name},
                           dir_);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    return path(name).string();
  }
  /// `twip view ARGS` in the scratch folder: exit 2, the message holding `expected`, no output.
  void expect_refused(const std::vector<std::string>& args, const std::string& expected) {
    std::vector<std::string> all{"view"};
    all.insert(all.end(), args.begin(), args.end());
    all.insert(all.end(), {"-o", "v.html"});
    const auto r = run_cli(all, dir_);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_NE(r.err.find(expected), std::string::npos) << "expected: " << expected << "\n"
                                                       << describe(r);
    EXPECT_FALSE(fs::exists(path("v.html")));
  }
};

/// The JSON in the page's <script id="twip-data"> element.
json page_data(const std::string& page) {
  const std::string open = "<script id=\"twip-data\" type=\"application/json\">";
  const std::size_t from = page.find(open) + open.size();
  return json::parse(page.substr(from, page.find("</script>", from) - from));
}

TEST_F(Viewer, TheCliWritesTheLibrarysBytes) {
  const std::string a = simulate("reduced", "a.csv"), b = simulate("full", "b.csv");
  const auto r = run_cli({"view", a, b, "-o", "v.html"}, dir_);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(slurp(path("v.html")), twip::viewer_page(std::vector<std::string>{a, b}));
}

TEST_F(Viewer, ThePageHoldsTheCsvNumbersByDeclaredNameWithTheSidecarsUnits) {
  const std::string csv = simulate("full", "full.csv");
  const json data = page_data(twip::viewer_page(std::vector<std::string>{csv}));
  ASSERT_EQ(data.size(), 1u);
  const json& t = data[0];
  EXPECT_EQ(t.at("label"), "full / lqr");
  EXPECT_EQ(t.at("status"), "ok");
  const twip::Table table = twip::read_csv_file(csv);
  const json sidecar = json::parse(slurp(csv + ".json"));
  ASSERT_EQ(t.at("columns").size(), table.header.size());
  for (const json& c : sidecar.at("columns"))
    EXPECT_EQ(t.at("units").at(c.at("name").get<std::string>()), c.at("unit"));
  // Every cell: the page's number is the double the CSV's text reads as (strtod), exactly.
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    const json& values = t.at("columns").at(table.header[c]);
    ASSERT_EQ(values.size(), table.rows.size());
    for (std::size_t r = 0; r < table.rows.size(); ++r)
      ASSERT_EQ(values[r].get<double>(), std::strtod(table.rows[r][c].c_str(), nullptr))
          << table.header[c] << " row " << r;
  }
  // Only declared names: the contact columns of the full model, none invented.
  for (const auto& [name, values] : t.at("columns").items()) {
    bool declared = false;
    for (const twip::TrajectoryColumn& c : twip::trajectory_columns())
      declared = declared || c.name == name;
    EXPECT_TRUE(declared) << name;
  }
}

TEST_F(Viewer, ATenSecondRunAt100HzGivesAPageUnder3MB) {
  const std::string csv = simulate("full", "ten.csv", "10");
  const std::string page = twip::viewer_page(std::vector<std::string>{csv});
  std::cout << "[ measured ] 10 s at 100 Hz (full, 21 columns): " << page.size() << " bytes\n";
  EXPECT_LT(page.size(), 3u << 20);
}

TEST_F(Viewer, BadInputExits2NamingTheFileAndFieldAndWritesNothing) {
  const std::string a = simulate("reduced", "a.csv"), b = simulate("full", "b.csv");
  expect_refused({"missing.csv"}, "missing.csv");
  expect_refused({}, "trajectories: 0 given");
  fs::copy_file(path("a.csv"), path("lone.csv"));
  expect_refused({"lone.csv"}, "lone.csv.json");
  write("bad.csv", slurp(path("a.csv")));
  write("bad.csv.json", "{not json");
  expect_refused({"bad.csv"}, "bad.csv.json: not JSON");
  // The sidecar of another trajectory (full's contact columns, reduced's CSV).
  write("mixed.csv", slurp(path("a.csv")));
  write("mixed.csv.json", slurp(path("b.csv.json")));
  expect_refused({"mixed.csv"}, "mixed.csv: header");
  json sidecar = json::parse(slurp(path("a.csv.json")));
  sidecar["columns"][3]["name"] = "tilt";
  write("unknown.csv", slurp(path("a.csv")));
  write("unknown.csv.json", sidecar.dump());
  expect_refused({"unknown.csv"},
                 "unknown.csv.json: columns[3].name: tilt: not a trajectory column");
  sidecar = json::parse(slurp(path("a.csv.json")));
  sidecar["robot"].erase("wheel_radius");
  write("norobot.csv", slurp(path("a.csv")));
  write("norobot.csv.json", sidecar.dump());
  expect_refused({"norobot.csv"}, "norobot.csv.json: robot.wheel_radius: <empty>: missing");
  sidecar = json::parse(slurp(path("a.csv.json")));
  sidecar["format_version"] = 1;
  write("old.csv", slurp(path("a.csv")));
  write("old.csv.json", sidecar.dump());
  expect_refused({"old.csv"}, "old.csv.json: format_version: 1");
  std::string text = slurp(path("a.csv"));
  text.replace(text.find('\n') + 1, 1, "x");  // the first cell of the first row
  write("cell.csv", text);
  write("cell.csv.json", slurp(path("a.csv.json")));
  expect_refused({"cell.csv"}, "cell.csv: line 2: t: x: expected a finite number");
  const auto r = run_cli({"view", "a.csv", "-o", "v.txt"}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("-o: v.txt: the output must end in .html"), std::string::npos)
      << describe(r);
}

TEST_F(Viewer, ARefusedInputLeavesTheOldPageUntouched) {
  simulate("reduced", "a.csv");
  write("v.html", "old page");
  const auto r = run_cli({"view", "a.csv", "missing.csv", "-o", "v.html"}, dir_);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_EQ(slurp(path("v.html")), "old page");
}

TEST(ViewerReport, ReportHtmlHoldsTheMarkdownTextItself) {
  const std::string markdown = "# A study\n\n| a | b |\n|---|---|\n| 1 | </script><!-- |\n";
  const std::string page = twip::report_html(markdown, "A study: report");
  const std::string open = "<script id=\"twip-markdown\" type=\"application/json\">";
  const std::size_t from = page.find(open) + open.size();
  const std::string embedded = page.substr(from, page.find("</script>", from) - from);
  EXPECT_EQ(json::parse(embedded).get<std::string>(), markdown);
  EXPECT_EQ(embedded.find('<'), std::string::npos) << "a '<' could end the script element";
}

}  // namespace
