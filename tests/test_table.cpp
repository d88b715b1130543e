// CSV tables of text cells (runs.csv, bisection.csv, pole_splits.csv): number round trip,
// quoting, refused shapes.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "twip/io/table.hpp"

namespace {

using twip::testing::expect_input_error;

TEST(Table, NumbersRoundTripBitForBit) {
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> exponent(-300, 300);
  for (int i = 0; i < 10000; ++i) {
    const double v = std::ldexp(static_cast<double>(random()) / 1.8446744073709552e19,
                                static_cast<int>(exponent(random))) *
                     (i % 2 ? -1 : 1);
    twip::Table t{{"x"}, {{twip::format_number(v)}}};
    EXPECT_EQ(*t.number(0, "x"), v) << twip::format_number(v);
  }
  EXPECT_EQ(twip::format_number(0.1), "0.1");  // shortest form, not 0.10000000000000001
}

TEST(Table, QuotedCellsSurviveWriteAndRead) {
  twip::Table t{{"a", "reason"},
                {{"1", "fell: |pitch| = 1.3 rad, at t = 0.2 s"}, {"2", "say \"hi\"\nnext"}, {"", ""}}};
  const std::string csv = twip::to_csv(t);
  const twip::Table back = twip::parse_csv(csv, "test");
  EXPECT_EQ(back.header, t.header);
  EXPECT_EQ(back.rows, t.rows);
  EXPECT_EQ(twip::to_csv(back), csv);
}

TEST(Table, RaggedAndUnterminatedTablesAreRefused) {
  expect_input_error([] { twip::parse_csv("a,b\n1,2,3\n", "t.csv"); }, {"t.csv", "line 2", "3 cells"});
  expect_input_error([] { twip::parse_csv("a,b\n\"1,2\n", "t.csv"); }, {"t.csv", "unterminated"});
  expect_input_error([] { twip::parse_csv("", "t.csv"); }, {"t.csv", "empty"});
}

}  // namespace
