// An experiment file's `roa:` and `robustness:` sections (docs/robustness.md): every kind of
// the kind table gives, in a study, the entry `twip roa` and `twip robustness` print for it
// (the same analysis function on the same specification: the JSON must be equal); the
// sections' keys are refused by file, key and value; shards merge to the same files.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "../src/experiment/controller_kinds/kind.hpp"
#include "../src/experiment/file/experiment_schema.hpp"
#include "twip/experiment/experiment.hpp"

namespace twip {
namespace {

using testing::run_cli;

constexpr const char* kControlDt = "0.005";  // every kind takes it (lqg, complementary: sampled)

class AnalysisSections : public testing::ScratchDirTest {
 protected:
  std::string controller_text(const ControllerKind& kind) {
    return testing::controller_flag_text(kind.flag_form, dir_);
  }

  /// A study of every kind on exact with both sections (short runs, a coarse bisection).
  std::string every_kind_study(const std::string& extra = "") {
    std::string controllers;
    for (const ControllerKind& kind : controller_kinds()) {
      const std::string text = controller_text(kind);
      controllers += "  - {name: " + kind.name + ", type: " + kind.name + ", control_dt: " +
                     kControlDt +
                     (kind.argument_key.empty()
                          ? std::string()
                          : ", " + kind.argument_key + ": " + text.substr(text.find(':') + 1)) +
                     "}\n";
    }
    return "name: sections\nrobot: " + testing::source_file("models/paper.yaml") +
           "\nmodels: [exact]\ncontrollers:\n" + controllers +
           "scenario: {duration: 0.2}\ntrajectories: none\n"
           "roa: {rays: [{pitch: 1}], tolerance: 0.05, criterion: {duration: 2}}\n"
           "robustness: {vary: \"chassis_mass=±20%\"}\n" + extra;
  }
};

TEST_F(AnalysisSections, EveryKindsStudyEntryIsWhatTheCommandsPrint) {
  write("study.yaml", every_kind_study());
  const auto study = run_cli({"run", "study.yaml", "-o", "out", "--quiet", "--jobs", "2"}, dir_);
  ASSERT_EQ(study.exit_code, 0) << testing::describe(study);
  const auto roa = nlohmann::json::parse(testing::slurp(path("out/roa.json")));
  const auto robustness = nlohmann::json::parse(testing::slurp(path("out/robustness.json")));
  ASSERT_EQ(roa.size(), controller_kinds().size());
  ASSERT_EQ(robustness.size(), controller_kinds().size());
  for (size_t i = 0; i < controller_kinds().size(); ++i) {
    const ControllerKind& kind = controller_kinds()[i];
    const std::string text = controller_text(kind);
    const auto cli_roa = run_cli({"roa", "--model", "exact", "--controller", text, "--control-dt",
                                  kControlDt, "--ray", "pitch=1", "--tolerance", "0.05",
                                  "--duration", "2", "--json", "--jobs", "2"},
                                 dir_);
    ASSERT_EQ(cli_roa.exit_code, 0) << kind.name << testing::describe(cli_roa);
    nlohmann::json entry = roa[i], printed = nlohmann::json::parse(cli_roa.out);
    EXPECT_EQ(entry["controller"], kind.name);
    entry.erase("controller"), printed.erase("controller");  // the study's name, the CLI's label
    EXPECT_EQ(entry, printed) << kind.name;

    const auto cli_robust = run_cli({"robustness", "--model", "exact", "--controller", text,
                                     "--control-dt", kControlDt, "--vary", "chassis_mass=±20%",
                                     "--json"},
                                    dir_);
    nlohmann::json margin = robustness[i];
    for (const char* loop : {"continuous", "sampled"})  // the figure's data (the CLI's --plot)
      if (margin.contains(loop)) {
        EXPECT_TRUE(margin[loop].contains("rate_map")) << kind.name << " " << loop;
        margin[loop].erase("rate_map");
      }
    if (margin.contains("note")) {  // no loop, or unstable at the nominal robot: the CLI refuses
      EXPECT_EQ(cli_robust.exit_code, 2) << kind.name << testing::describe(cli_robust);
      continue;
    }
    ASSERT_EQ(cli_robust.exit_code, 0) << kind.name << testing::describe(cli_robust);
    nlohmann::json margin_printed = nlohmann::json::parse(cli_robust.out);
    margin.erase("controller"), margin_printed.erase("controller");
    EXPECT_EQ(margin, margin_printed) << kind.name;
  }
  const std::string report = testing::slurp(path("out/report.md"));
  EXPECT_NE(report.find("## Regions of attraction"), std::string::npos);
  EXPECT_NE(report.find("## Parametric robust stability"), std::string::npos);
}

TEST_F(AnalysisSections, CertifyWhereCoveredSaysWhyALoopIsNotCertified) {
  const std::string study = "name: cert\nrobot: " + testing::source_file("models/paper.yaml") +
                            "\nmodels: [exact, reduced]\ncontrollers:\n"
                            "  - {name: lqg, type: lqg, control_dt: 0.005}\n"
                            "scenario: {duration: 0.2}\ntrajectories: none\n"
                            "roa: {rays: [{pitch: 1}], tolerance: 0.1, certify: true, "
                            "criterion: {duration: 1}}\n";
  write("cert.yaml", study);
  const auto r = run_cli({"run", "cert.yaml", "-o", "out", "--quiet"}, dir_);
  ASSERT_EQ(r.exit_code, 0) << testing::describe(r);
  const auto roa = nlohmann::json::parse(testing::slurp(path("out/roa.json")));
  ASSERT_EQ(roa.size(), 2u);  // lqg on exact, lqg on reduced
  for (const auto& entry : roa) {
    EXPECT_FALSE(entry.contains("certificate"));
    ASSERT_TRUE(entry.contains("certificate_note")) << entry.dump();
    // The reason the command gives for --certify (exit 2) is the note.
    const auto cli = run_cli({"roa", "--model", entry["model"].get<std::string>(), "--controller",
                              "lqg", "--control-dt", "0.005", "--ray", "pitch=1", "--certify"},
                             dir_);
    EXPECT_EQ(cli.exit_code, 2) << testing::describe(cli);
    const std::string note = entry["certificate_note"].get<std::string>();
    ASSERT_EQ(note.rfind("cert.yaml: ", 0), 0u) << note;  // names the file
    const std::string reason = note.substr(note.find(": ") + 2);  // "command line: " there
    EXPECT_NE(cli.err.find(reason), std::string::npos) << cli.err << "\nnote: " << note;
  }
}

TEST_F(AnalysisSections, BadKeysAreRefusedNamingTheFileKeyAndValue) {
  const std::string head = "name: bad\nrobot: " + testing::source_file("models/paper.yaml") +
                           "\nmodels: [exact]\ncontrollers: [{name: lqr, type: lqr}]\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"roa: {rayz: []}", "roa.rayz"},
      {"roa: {rays: [{yaw: 1}]}", "roa.rays[0].yaw"},
      {"roa: {rays: [{pitch: 0}]}", "roa.rays[0]"},
      {"roa: {models: [full]}", "roa.models[0]"},
      {"roa: {map_models: [reduced]}", "roa.map_models[0]"},
      {"roa: {scenario: nope}", "roa.scenario"},
      {"roa: {tolerance: 1.5}", "roa.tolerance"},
      {"roa: {criterion: {pitch: -1}}", "roa.criterion.pitch"},
      {"roa: {slices: [{axes: [pitch, pitch]}]}", "roa.slices[0].axes"},
      {"roa: {slices: [{axes: [pitch, v], box: [1, 0, 0, 1]}]}", "roa.slices[0].box"},
      {"roa: {slices: [{axes: [pitch, v], grid: 1000}]}", "roa.slices[0].grid"},
      {"roa: {volume: {box: {pitch: -0.1}}}", "roa.volume.box"},
      {"roa: {volume: {samples: 10}}", "roa.volume.box"},
      {"robustness: {vary: \"chassis_mas=±20%\"}", "robustness.vary"},
      {"robustness: {vary: \"chassis_mass=±20%\", max_boxes: 0}", "robustness.max_boxes"},
      {"robustness: {}", "robustness.vary"}};
  for (const auto& [section, key] : cases) {
    write("bad.yaml", head + section + "\n");
    const auto r = run_cli({"run", "bad.yaml", "--dump"}, dir_);
    EXPECT_EQ(r.exit_code, 2) << section << testing::describe(r);
    EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << section << ": " << r.err;
    EXPECT_NE(r.err.find(key), std::string::npos) << section << ": " << r.err;
  }
}

// Every declared key is read from the file and written to experiment.json (the declaration
// drives both: a key added to a section and forgotten by either fails here).
TEST_F(AnalysisSections, EveryDeclaredKeyIsReadAndWritten) {
  write("all.yaml", "name: all\nrobot: " + testing::source_file("models/paper.yaml") +
                        "\nmodels: [exact, reduced]\ncontrollers: [{name: lqr, type: lqr}]\n"
                        "scenarios: [{name: a}, {name: b}]\n"
                        "roa: {models: [reduced, exact], map_models: [exact], scenario: b, "
                        "criterion: {pitch: 0.002, pitch_rate: 0.02, v: 0.03, heading_rate: 0.04, "
                        "duration: 5, fall_pitch: 1}, rays: [{v: 2}], tolerance: 0.01, "
                        "certify: true, slices: [{axes: [v, pitch], box: [-1, 1, -0.2, 0.2], "
                        "grid: 5, rays: 3}], volume: {box: {v: 0.4}, samples: 7, seed: 9, "
                        "confidence: 0.9}}\n"
                        "robustness: {vary: \"com_height=+-0.01\", max_boxes: 99}\n");
  const auto j = nlohmann::json::parse(dump_experiment(load_experiment(path("all.yaml").string())));
  namespace keys = experiment_schema;
  auto expect_every_key = [](const auto& section, const nlohmann::json& written, const char* part) {
    for (const auto& k : section) EXPECT_TRUE(written.contains(k.name)) << part << "." << k.name;
    EXPECT_EQ(written.size(), section.size()) << part;
  };
  expect_every_key(keys::roa_keys(), j["roa"], "roa");
  expect_every_key(keys::recovery_criterion_keys(), j["roa"]["criterion"], "roa.criterion");
  expect_every_key(keys::roa_slice_keys(), j["roa"]["slices"][0], "roa.slices[0]");
  expect_every_key(keys::roa_volume_keys(), j["roa"]["volume"], "roa.volume");
  expect_every_key(keys::robustness_keys(), j["robustness"], "robustness");
  const nlohmann::json roa = j["roa"];
  EXPECT_EQ(roa["models"], (nlohmann::json{"reduced", "exact"}));
  EXPECT_EQ(roa["map_models"], nlohmann::json{"exact"});
  EXPECT_EQ(roa["scenario"], "b");
  EXPECT_EQ(roa["criterion"], (nlohmann::json{{"pitch", 0.002}, {"pitch_rate", 0.02}, {"v", 0.03},
                                              {"heading_rate", 0.04}, {"duration", 5.0},
                                              {"fall_pitch", 1.0}}));
  EXPECT_EQ(roa["rays"], nlohmann::json::parse(R"([{"v": 2.0}])"));
  EXPECT_EQ(roa["tolerance"], 0.01);
  EXPECT_EQ(roa["certify"], true);
  EXPECT_EQ(roa["slices"][0], nlohmann::json::parse(
                                  R"({"axes": ["v", "pitch"], "box": [-1.0, 1.0, -0.2, 0.2], "grid": 5, "rays": 3})"));
  EXPECT_EQ(roa["volume"], nlohmann::json::parse(
                               R"({"box": {"v": 0.4}, "samples": 7, "seed": 9, "confidence": 0.9})"));
  EXPECT_EQ(j["robustness"], nlohmann::json::parse(R"({"vary": "com_height=+-0.01", "max_boxes": 99})"));
}

// The first shard computes the sections; the merged folder holds its files and the report
// the unsharded run writes.
TEST_F(AnalysisSections, ShardsMergeToTheUnshardedFiles) {
  const std::string study = "name: shards\nrobot: " + testing::source_file("models/paper.yaml") +
                            "\nmodels: [exact]\ncontrollers:\n  - {name: lqr, type: lqr}\n"
                            "  - {name: pp, type: pp}\nscenario: {duration: 0.2}\n"
                            "trajectories: none\nroa: {rays: [{pitch: 1}], tolerance: 0.1, "
                            "criterion: {duration: 1}}\nrobustness: {vary: \"com_height=±30%\"}\n";
  write("s.yaml", study);
  ASSERT_EQ(run_cli({"run", "s.yaml", "-o", "whole", "--quiet"}, dir_).exit_code, 0);
  ASSERT_EQ(run_cli({"run", "s.yaml", "-o", "a", "--shard", "1/2", "--quiet"}, dir_).exit_code, 0);
  ASSERT_EQ(run_cli({"run", "s.yaml", "-o", "b", "--shard", "2/2", "--quiet"}, dir_).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(path("b/roa.json")));
  // Without the files (the first shard lost them), merge refuses naming one, writing nothing.
  std::filesystem::copy(path("a"), path("a2"), std::filesystem::copy_options::recursive);
  std::filesystem::remove(path("a2/roa.json"));
  const auto missing = run_cli({"merge", "a2", "b", "-o", "m0"}, dir_);
  EXPECT_EQ(missing.exit_code, 2) << testing::describe(missing);
  EXPECT_NE(missing.err.find("roa.json"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(path("m0")));
  const auto merged = run_cli({"merge", "a", "b", "-o", "m"}, dir_);
  ASSERT_EQ(merged.exit_code, 0) << testing::describe(merged);
  for (const char* f : {"roa.json", "robustness.json", "report.md"})
    EXPECT_EQ(testing::slurp(path(std::string("m/") + f)), testing::slurp(path(std::string("whole/") + f))) << f;
}

}  // namespace
}  // namespace twip
