// Gain files (twip::read_gain_file, twip/io/gain_file.hpp): exactly 2 rows of 6 finite
// numbers under the one key K, every rejection naming the file, the key path and the value.
#include <gtest/gtest.h>

#include <string>

#include "test_support.hpp"
#include "twip/errors.hpp"
#include "twip/io/gain_file.hpp"

namespace {

using twip::testing::expect_input_error;

class GainFile : public twip::testing::ScratchDirTest {
 protected:
  /// Writes `text` as `name` in the scratch directory and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    ScratchDirTest::write(name, text);
    return path(name).string();
  }
};

TEST_F(GainFile, ReadsTwoRowsOfSixExactly) {
  const std::string path =
      write("K.json", R"({"K": [[-1.5, 2, 3e-3, -40, 5.25, 6], [7, -8, 9.125, 10, -11e2, 0]]})");
  const twip::GainMatrix K = twip::read_gain_file(path);
  const double expected[2][6] = {{-1.5, 2, 3e-3, -40, 5.25, 6}, {7, -8, 9.125, 10, -11e2, 0}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 6; ++j) EXPECT_EQ(K(i, j), expected[i][j]) << i << "," << j;
}

TEST_F(GainFile, RowOfFiveNumbers) {
  const std::string path = write("K.json", R"({"K": [[1,2,3,4,5,6], [1,2,3,4,5]]})");
  expect_input_error([&] { twip::read_gain_file(path); },
                     {path, "K[1]", "[1,2,3,4,5]", "6 numbers"});
}

TEST_F(GainFile, NonNumberEntry) {
  const std::string path = write("K.json", R"({"K": [[1,2,3,4,5,6], [1,2,3,"x",5,6]]})");
  expect_input_error([&] { twip::read_gain_file(path); }, {path, "K[1][3]", "\"x\""});
}

TEST_F(GainFile, NullEntry) {
  const std::string path = write("K.json", R"({"K": [[1,2,null,4,5,6], [1,2,3,4,5,6]]})");
  expect_input_error([&] { twip::read_gain_file(path); }, {path, "K[0][2]", "null"});
}

TEST_F(GainFile, MissingK) {
  const std::string path = write("K.json", R"({"G": [[1,2,3,4,5,6], [1,2,3,4,5,6]]})");
  expect_input_error([&] { twip::read_gain_file(path); }, {path, ": K:", "\"G\""});
}

TEST_F(GainFile, TopLevelNotAnObject) {
  const std::string path = write("K.json", R"([[1,2,3,4,5,6], [1,2,3,4,5,6]])");
  expect_input_error([&] { twip::read_gain_file(path); }, {path, ": K:", "object"});
}

TEST_F(GainFile, ThreeRows) {
  const std::string path =
      write("K.json", R"({"K": [[1,2,3,4,5,6], [1,2,3,4,5,6], [1,2,3,4,5,6]]})");
  expect_input_error([&] { twip::read_gain_file(path); }, {path, ": K:", "2 rows"});
}

TEST_F(GainFile, MalformedJson) {
  const std::string path = write("K.json", R"({"K": [[1,2,3,4,5,6], [1,2,3,4,5,6])");
  expect_input_error([&] { twip::read_gain_file(path); }, {path, "malformed JSON"});
}

TEST_F(GainFile, EmptyFile) {
  const std::string path = write("K.json", "");
  expect_input_error([&] { twip::read_gain_file(path); }, {path});
}

TEST_F(GainFile, NonexistentFile) {
  const std::string path = (dir_ / "absent.json").string();
  expect_input_error([&] { twip::read_gain_file(path); }, {path, "cannot open"});
}

// The shared key checks (twip/io/input_keys.hpp) as the gain file words them.
TEST_F(GainFile, KeyGivenTwice) {
  const std::string path = write(
      "K.json", R"({"K": [[1,2,3,4,5,6], [1,2,3,4,5,6]], "K": [[0,0,0,0,0,0], [0,0,0,0,0,0]]})");
  expect_input_error([&] { twip::read_gain_file(path); },
                     {path + ": K: <given twice>: duplicated key; give each key once"});
}

TEST_F(GainFile, KeyGivenTwiceInANestedObjectOnly) {
  // Each object has its own keys: x at the top and x inside it are no duplicate, so the file
  // is refused for its unknown key instead.
  const std::string path =
      write("K.json", R"({"x": {"x": 1}, "K": [[1,2,3,4,5,6], [1,2,3,4,5,6]]})");
  expect_input_error([&] { twip::read_gain_file(path); },
                     {path + ": x: {\"x\":1}: unknown key; a gain file holds only K"});
}

}  // namespace
