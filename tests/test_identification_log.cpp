// The identification log format (twip/identification/log.hpp): what is read, what is ignored
// with a note, and what is refused naming file, line and column.
#include <gtest/gtest.h>

#include <algorithm>

#include "test_support.hpp"
#include "twip/identification/log.hpp"

namespace twip {
namespace {

const std::string kHeader = "t,V_R,V_L,v,pitch,pitch_rate,heading_rate";

/// `header`, then n rows: t = 0.01 k, every other cell 0.1.
std::string log_text(const std::string& header, int n) {
  const long cells = std::count(header.begin(), header.end(), ',') + 1;
  std::string text = header + "\n";
  for (int k = 0; k < n; ++k) {
    text += std::to_string(0.01 * k);
    for (long c = 1; c < cells; ++c) text += ",0.1";
    text += "\n";
  }
  return text;
}
std::string rows(int n) { return log_text(kHeader, n).substr(kHeader.size() + 1); }

TEST(IdentificationLog, ReadsTheChannelsAndNotesIgnoredColumns) {
  const IdentificationLog log =
      parse_identification_log("t [s],V_R,V_L [V],v,pitch [rad],pitch_rate,heading_rate,x,temperature\n" +
                                   [] {
                                     std::string t;
                                     for (int k = 0; k < 4; ++k) t += std::to_string(0.01 * k) + ",1,2,0.1,0.2,0.3,0.4,5,20\n";
                                     return t;
                                   }(),
                               "robot.csv");
  ASSERT_EQ(log.t_s.size(), 4u);
  EXPECT_EQ(log.voltages[2], Input(1.0, 2.0));
  EXPECT_EQ(log.y[3][kPitch], 0.2);
  EXPECT_FALSE(log.measured[kS]);
  EXPECT_TRUE(log.measured[kHeadingRate]);
  ASSERT_EQ(log.notes.size(), 2u);
  EXPECT_NE(log.notes[0].find("temperature ignored (not a twip column)"), std::string::npos);
  EXPECT_NE(log.notes[1].find("columns x ignored (not used"), std::string::npos);
}

// Sensor and load columns: every declared one is read into its channel, in declaration order.
TEST(IdentificationLog, ReadsSensorAndLoadColumns) {
  std::string header = "t,V_R,V_L";
  for (const LogReadingColumn& c : log_reading_columns()) header += std::string(",") + c.name + " [" + c.unit + "]";
  for (const LogLoadColumn& c : log_load_columns()) header += std::string(",") + c.name + " [" + c.unit + "]";
  std::string text = header + "\n";
  for (int k = 0; k < 3; ++k) {
    text += std::to_string(0.01 * k) + ",0,0";
    for (int c = 0; c < kReadingCount + 3; ++c) text += "," + std::to_string(c + 1);
    text += "\n";
  }
  const IdentificationLog log = parse_identification_log(text, "sensors.csv");
  EXPECT_TRUE(log.notes.empty());
  EXPECT_EQ(std::count(log.measured.begin(), log.measured.end(), true), 0);
  ASSERT_EQ(log.readings.size(), 3u);
  for (int c = 0; c < kReadingCount; ++c) {
    EXPECT_TRUE(log.reading_logged[static_cast<size_t>(c)]);
    EXPECT_EQ(log.readings[2][c], c + 1.0);
  }
  ASSERT_EQ(log.loads.size(), 3u);
  EXPECT_EQ(log.loads[1].force_N, kReadingCount + 1.0);
  EXPECT_EQ(log.loads[1].force_height_m, kReadingCount + 2.0);
  EXPECT_EQ(log.loads[1].pitch_torque_Nm, kReadingCount + 3.0);
  EXPECT_FALSE(has_prediction_channels(log));
}

// Uneven sampling is read as it is; an interval over kGapFactor median intervals is a gap.
TEST(IdentificationLog, MarksGapsButNotJitter) {
  const IdentificationLog log = parse_identification_log(
      kHeader + "\n0,0,0,0,0,0,0\n0.01,0,0,0,0,0,0\n0.021,0,0,0,0,0,0\n0.03,0,0,0,0,0,0\n"
                "0.2,0,0,0,0,0,0\n0.21,0,0,0,0,0,0\n",
      "gappy.csv");
  EXPECT_EQ(log.gap_after, (std::vector<bool>{false, false, false, true, false}));
  ASSERT_EQ(log.notes.size(), 1u);
  EXPECT_NE(log.notes[0].find("gap of 0.17 s after t = 0.03 s"), std::string::npos) << log.notes[0];
}

TEST(IdentificationLog, RefusesBadLogsByFileLineAndColumn) {
  using testing::expect_input_error;
  const auto parse = [](const std::string& text) { return [text] { parse_identification_log(text, "bad.csv"); }; };
  expect_input_error(parse(log_text("t,V_R,v,pitch,pitch_rate,heading_rate", 3)),
                     {"bad.csv: line 1", "column V_L", "a log needs t, V_R, V_L"});
  expect_input_error(parse(log_text("t,V_R,V_L,v,pitch [deg],pitch_rate,heading_rate", 3)),
                     {"bad.csv: line 1", "pitch", "deg", "wrong unit", "in rad"});
  expect_input_error(parse(log_text("t,V_R,V_L,v,pitch_deg,pitch_rate,heading_rate", 3)),
                     {"bad.csv: line 1", "pitch_deg", "did you mean pitch (rad)"});
  expect_input_error(parse(log_text("t,V_r,V_L,v,pitch,pitch_rate,heading_rate", 3)),
                     {"V_r", "did you mean V_R (V)"});
  expect_input_error(parse(kHeader + "\n" + rows(2) + "0.005,0,0,0,0,0,0\n"),
                     {"bad.csv: line 4", "t", "0.005", "must increase strictly"});
  expect_input_error(parse(kHeader + "\n" + rows(2) + "0.3,0,0,0,abc,0,0\n"),
                     {"bad.csv: line 4", "pitch", "abc", "plain decimal"});
  expect_input_error(parse(kHeader + "\n" + rows(2) + "0.3,0,0,0,nan,0,0\n"),
                     {"bad.csv: line 4", "pitch", "nan", "finite"});
  expect_input_error(parse(kHeader + "\n" + rows(2) + "0.3,0,0\n"), {"bad.csv", "line 4"});
  expect_input_error(parse(kHeader + "\n" + rows(2)), {"bad.csv", "rows", "at least 3 rows"});
  expect_input_error(parse(log_text("t,V_R,V_L,gyro_pitch [deg/s]", 3)),
                     {"bad.csv: line 1", "gyro_pitch", "deg/s", "wrong unit", "in rad/s"});
  expect_input_error(parse(log_text("t,V_R,V_L,gyro_pitch,load_pitch_torque_Nm [N]", 3)),
                     {"bad.csv: line 1", "load_pitch_torque_Nm", "wrong unit", "in N m"});
  expect_input_error(parse(log_text("t,V_R,V_L,x", 3)),
                     {"bad.csv: line 1", "a log needs state columns", "or sensor columns"});
  expect_input_error(parse(log_text("t,V_R,V_L,v,pitch,pitch,pitch_rate,heading_rate", 3)),
                     {"bad.csv: line 1", "given twice"});
  expect_input_error([] { read_identification_log("/nonexistent/log.csv"); }, {"/nonexistent/log.csv"});
}

}  // namespace
}  // namespace twip
