// The experiment-file schema: the key reference is generated from the declarations the reader
// and the experiment.json writer use, and the checked-in docs/experiment_files.md is that text.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <set>

#include "test_support.hpp"
#include "twip/experiment/disturbance_kinds.hpp"
#include "twip/experiment/experiment.hpp"

namespace {

using twip::testing::source_file;

TEST(ExperimentSchema, CheckedInKeyReferenceIsTheGeneratedOne) {
  const std::string path = source_file("docs/experiment_files.md");
  const std::string generated = twip::experiment_file_reference();
  if (std::getenv("TWIP_UPDATE_DOCS")) std::ofstream(path, std::ios::binary) << generated;
  EXPECT_EQ(twip::testing::slurp(path), generated)
      << "docs/experiment_files.md is stale: regenerate it with\n  TWIP_UPDATE_DOCS=1 "
         "build/twip_tests --gtest_filter=ExperimentSchema.CheckedInKeyReferenceIsTheGeneratedOne";
}

TEST(ExperimentSchema, KeyReferenceListsEveryKindAndKey) {
  const std::string doc = twip::experiment_file_reference();
  for (const std::string& kind : twip::controller_kind_names())
    EXPECT_NE(doc.find("### type: " + kind + "\n"), std::string::npos) << kind;
  for (const twip::DisturbanceKind& kind : twip::disturbance_kinds())
    EXPECT_NE(doc.find("### type: " + kind.name + "\n"), std::string::npos) << kind.name;
  for (const char* key : {"| `boundary_layer` | `0.0` |", "| `eta` | `100.0` | 1/s |",
                          "| `duration` | `10.0` | s |", "| `width` | `0.001` | s |",
                          "| `low` | required |", "| `mass` | `0.0` | kg |"})
    EXPECT_NE(doc.find(key), std::string::npos) << key;
}

TEST(ExperimentSchema, DisturbanceTableNamesAreTheSimulatorsNames) {
  std::set<twip::Disturbance::Kind> kinds;
  for (const twip::DisturbanceKind& row : twip::disturbance_kinds()) {
    EXPECT_EQ(row.name, twip::to_string(row.kind));
    EXPECT_TRUE(kinds.insert(row.kind).second) << row.name << " listed twice";
    EXPECT_EQ(&twip::disturbance_kind(row.kind), &row);
  }
  EXPECT_EQ(kinds.size(), 4u);
}

using ExperimentSchemaFile = twip::testing::ScratchDirTest;

TEST_F(ExperimentSchemaFile, DeclaredDefaultsAreWhatTheDumpShows) {
  // A file giving no optional key dumps each part's declared default (the documented one).
  write("exp.yaml", "name: d\nrobot: " + source_file("models/paper.yaml") +
                        "\nmodels: [reduced]\ncontrollers: [{type: lqr}]\n"
                        "scenario: {disturbances: [{type: impulse, t: 1, impulse: 0.5}]}\n");
  const nlohmann::json j =
      nlohmann::json::parse(twip::dump_experiment(twip::load_experiment(path("exp.yaml").string())));
  const nlohmann::json& s = j.at("scenarios").at(0);
  EXPECT_EQ(s.at("duration"), 10.0);
  EXPECT_EQ(s.at("sample_dt"), 0.01);
  EXPECT_EQ(s.at("stop_pitch"), 1.2);
  EXPECT_TRUE(s.at("reference").is_null());
  const nlohmann::json& d = s.at("disturbances").at(0);
  EXPECT_EQ(d.at("type"), "impulse");
  EXPECT_EQ(d.at("duration"), 0.001);  // the impulse's width, by default 1 ms
  EXPECT_EQ(j.at("payload"), (nlohmann::json{{"mass", 0.0}, {"height", 0.0}}));
  EXPECT_EQ(j.at("controllers").at(0).at("name"), "lqr");
  EXPECT_EQ(j.at("controllers").at(0).at("design_model"), "(run model)");
}

}  // namespace

namespace {

// Sweep axes, sampling and animations are declared in the schema too: the reader's allowed
// keys and the reference come from the same declaration.
TEST_F(ExperimentSchemaFile, SweepSamplingAndAnimationKeysComeFromTheirDeclarations) {
  const std::string doc = twip::experiment_file_reference();
  for (const char* row : {"## Sweep axes", "| `scale` | – |", "## Sampling", "| `mode` | required |",
                          "## Animations", "| `file` | required |"})
    EXPECT_NE(doc.find(row), std::string::npos) << row;
  const std::string head = "name: e\nrobot: " + source_file("models/paper.yaml") +
                           "\nmodels: [reduced]\ncontrollers: [{name: c, type: lqr}]\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"sweeps: [{param: robot.chassis_mass, valuse: [1]}]\n", "sweeps[0].valuse"},
      {"sweeps: [{param: robot.chassis_mass, values: [1]}]\nsampling: {mode: random, cont: 3}\n",
       "sampling.cont"},
      {"animations: [{controller: c, models: [reduced], fille: a.gif}]\n", "animations[0].fille"}};
  for (const auto& [tail, key] : cases) {
    write("e.yaml", head + tail);
    twip::testing::expect_input_error([&] { twip::load_experiment(path("e.yaml").string()); },
                                      {key, "unknown key"});
  }
}

}  // namespace
