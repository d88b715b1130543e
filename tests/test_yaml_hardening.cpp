// Experiment files refused where they used to be misread (issue 11): a second document, a
// non-text tag, invalid UTF-8, nesting past the reader's depth limit.
#include <gtest/gtest.h>

#include <string>

#include "test_support.hpp"
#include "twip/experiment/experiment.hpp"

namespace {

using twip::testing::expect_input_error;

class YamlHardening : public twip::testing::ScratchDirTest {
 protected:
  std::string experiment(const std::string& name, const std::string& text) const {
    write(name, "robot: " + twip::testing::source_file("models/paper.yaml") + "\n" + text);
    return path(name).string();
  }
};

TEST_F(YamlHardening, ASecondDocumentIsRefusedNotIgnored) {
  const std::string file = experiment("two.yaml", "name: a\n---\nname: b\n");
  expect_input_error([&] { twip::load_experiment(file); },
                     {file, "file: 2 YAML documents", "one YAML document"});
}

TEST_F(YamlHardening, ABinaryTagIsNotTakenAsText) {
  const std::string file = experiment("binary.yaml", "name: !!binary aGVsbG8=\n");
  expect_input_error([&] { twip::load_experiment(file); },
                     {file, "name: aGVsbG8=", "the tag !!binary is not supported"});
}

TEST_F(YamlHardening, InvalidUtf8IsRefusedWithItsKeyAndBytePosition) {
  // "ok " then FF FE: neither byte starts a UTF-8 sequence (before: an internal error from
  // the JSON writer of experiment.json, exit 1).
  const std::string file = experiment("utf8.yaml", "name: a\ndescription: ok \xff\xfe\n");
  expect_input_error([&] { twip::load_experiment(file); },
                     {file, "description", "not valid UTF-8 text (byte 3 is not)"});
  // An overlong encoding of '/' (C0 AF) and a UTF-16 surrogate (ED A0 80) are invalid too;
  // real multi-byte text (pitch θ, 30°) is accepted.
  for (const std::string bad : {"\xc0\xaf", "\xed\xa0\x80"}) {
    const std::string f = experiment("bad.yaml", "name: a\ndescription: " + bad + "\n");
    expect_input_error([&] { twip::load_experiment(f); }, {"description", "byte 0 is not"});
  }
  const std::string fine = experiment("fine.yaml",
                                      "name: a\ndescription: pitch \xce\xb8 from 30\xc2\xb0\n"
                                      "models: [reduced]\ncontrollers: [{type: lqr}]\n");
  EXPECT_EQ(twip::load_experiment(fine).description, "pitch \xce\xb8 from 30\xc2\xb0");
}

TEST_F(YamlHardening, DeepNestingNamesTheDepthLimit) {
  const std::string file = experiment("deep.yaml", "name: [" + std::string(3000, '[') +
                                                       std::string(3000, ']') + "]\n");
  expect_input_error([&] { twip::load_experiment(file); }, {file, "nested deeper than", "levels"});
}

}  // namespace
