// The pieces every input reader shares (twip/io/input_keys.hpp, twip/io/strict_yaml.hpp):
// did-you-mean under both rules, duplicate detection, key paths, and the YAML document count
// that replaces yaml-cpp's hanging LoadAll.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_support.hpp"
#include "twip/errors.hpp"
#include "twip/io/input_keys.hpp"
#include "twip/io/strict_yaml.hpp"

namespace {

using twip::testing::expect_input_error;

TEST(InputKeys, EditDistanceCountsSingleCharacterEdits) {
  EXPECT_EQ(twip::edit_distance("", ""), 0u);
  EXPECT_EQ(twip::edit_distance("mass", ""), 4u);
  EXPECT_EQ(twip::edit_distance("kitten", "sitting"), 3u);  // 2 substitutions, 1 insertion
  EXPECT_EQ(twip::edit_distance("chasis_mass", "chassis_mass"), 1u);
  EXPECT_EQ(twip::edit_distance("ab", "ba"), 2u);  // no transpositions
}

TEST(InputKeys, RobotRuleIgnoresCaseAndListsAllWhenFar) {
  const std::vector<std::string> known{"chassis_mass", "wheel_mass"};
  EXPECT_EQ(twip::unknown_key_problem("Chassis_Mass", known, twip::kRobotKeyRule),
            "unknown key; did you mean chassis_mass?");
  EXPECT_EQ(twip::unknown_key_problem("zzz", known, twip::kRobotKeyRule),
            "unknown key; known keys: chassis_mass, wheel_mass");
  // The limit is a third of the suggestion's length: 12 / 3 = 4 edits from chassis_mass.
  EXPECT_EQ(twip::unknown_key_problem("chas_ma", known, twip::kRobotKeyRule),
            "unknown key; known keys: chassis_mass, wheel_mass");  // 5 edits
  EXPECT_EQ(twip::unknown_key_problem("chassimas", known, twip::kRobotKeyRule),
            "unknown key; did you mean chassis_mass?");  // 3 edits
}

TEST(InputKeys, ExperimentRuleIsCaseSensitiveAndSaysOnlyUnknownWhenFar) {
  const std::vector<std::string> known{"duration", "models"};
  EXPECT_EQ(twip::unknown_key_problem("duratoin", known, twip::kExperimentKeyRule),
            "unknown key; did you mean duration?");
  // Two case changes are two edits: within max(2, 6 / 3) of "models".
  EXPECT_EQ(twip::unknown_key_problem("MOdels", known, twip::kExperimentKeyRule),
            "unknown key; did you mean models?");
  EXPECT_EQ(twip::unknown_key_problem("MODELS", known, twip::kExperimentKeyRule), "unknown key");
  EXPECT_EQ(twip::unknown_key_problem("x", {}, twip::kExperimentKeyRule), "unknown key");
}

TEST(InputKeys, FirstOfEquallyCloseKeysWins) {
  EXPECT_EQ(twip::unknown_key_problem("ab", {"aa", "bb"}, twip::kExperimentKeyRule),
            "unknown key; did you mean aa?");
  EXPECT_EQ(twip::unknown_key_problem("ab", {"bb", "aa"}, twip::kExperimentKeyRule),
            "unknown key; did you mean bb?");
}

TEST(InputKeys, SeenKeysReportsTheFirstLine) {
  twip::SeenKeys seen;
  EXPECT_FALSE(seen.add("a", 3).has_value());
  EXPECT_FALSE(seen.add("b", 4).has_value());
  ASSERT_TRUE(seen.add("a", 7).has_value());
  EXPECT_EQ(*seen.add("a", 9), 3);  // the first occurrence stays the reference
  EXPECT_TRUE(seen.contains("b"));
  EXPECT_FALSE(seen.contains("c"));
  EXPECT_EQ(twip::duplicated_key_problem(3, 7), "duplicated key (lines 3 and 7)");
}

TEST(InputKeys, KeyPaths) {
  EXPECT_EQ(twip::child_key_path("", "name"), "name");
  EXPECT_EQ(twip::child_key_path("controllers[1]", "eta"), "controllers[1].eta");
  EXPECT_EQ(twip::item_key_path("K", 1), "K[1]");
  EXPECT_EQ(twip::item_key_path(twip::item_key_path("K", 0), 5), "K[0][5]");
}

TEST(StrictYaml, CountsDocumentsWithoutLoadAll) {
  EXPECT_EQ(twip::yaml::count_documents("", "f"), 0u);
  EXPECT_EQ(twip::yaml::count_documents("a: 1\n", "f"), 1u);
  EXPECT_EQ(twip::yaml::count_documents("a: 1\n---\nb: 2\n", "f"), 2u);
  // yaml-cpp's LoadAll never returns on these (fuzz finding): refused at the stuck token.
  expect_input_error([] { twip::yaml::count_documents(",", "f"); },
                     {"f: malformed YAML at line 1, column 1: unexpected ','"});
  expect_input_error([] { twip::yaml::count_documents("- 1\n,", "f"); },
                     {"f: malformed YAML at line 2", "unexpected ','"});
}

TEST(StrictYaml, WrittenTextKeepsQuotesAndTags) {
  EXPECT_EQ(twip::yaml::written_text(YAML::Load("1.5")), "1.5");
  EXPECT_EQ(twip::yaml::written_text(YAML::Load("\"1.5\"")), "\"1.5\"");
  EXPECT_EQ(twip::yaml::written_text(YAML::Load("!!str 1.5")), "!!str 1.5");
  EXPECT_EQ(twip::yaml::written_text(YAML::Load("[1, 2]")), "[1, 2]");
  EXPECT_EQ(twip::yaml::written_text(YAML::Load("~")), "");
}

}  // namespace
