// `twip animate` as a black box: runs the built CLI (TWIP_CLI) in a fresh temporary directory,
// checks exit status, messages and the GIF it writes (header, frame count by walking the GIF
// block structure), and that bad input exits 2 naming the file and the problem and leaves no
// GIF or temporary file behind.
#include <fcntl.h>
#include <gtest/gtest.h>

#include "test_support.hpp"
#include <poll.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using twip::testing::slurp;

namespace {

using twip::testing::describe;
using twip::testing::run_cli;
using twip::testing::RunResult;

/// Number of images in a GIF, by walking its block structure; -1 if the file is malformed.
int gif_frame_count(const std::string& g) {
  if (g.size() < 13 || (g.compare(0, 6, "GIF89a") != 0 && g.compare(0, 6, "GIF87a") != 0))
    return -1;
  auto byte = [&](size_t i) { return static_cast<unsigned char>(g[i]); };
  size_t i = 13;
  if (byte(10) & 0x80) i += 3u * (1u << ((byte(10) & 7) + 1));  // global colour table
  auto skip_sub_blocks = [&](size_t& k) {
    while (k < g.size() && byte(k) != 0) k += byte(k) + 1u;
    ++k;  // the terminator
  };
  int frames = 0;
  while (i < g.size()) {
    const unsigned char b = byte(i);
    if (b == 0x3B) return frames;  // trailer
    if (b == 0x21) {               // extension: introducer, label, sub-blocks
      i += 2;
      skip_sub_blocks(i);
    } else if (b == 0x2C) {  // image descriptor
      if (i + 10 > g.size()) return -1;
      const unsigned char flags = byte(i + 9);
      i += 10;
      if (flags & 0x80) i += 3u * (1u << ((flags & 7) + 1));  // local colour table
      ++i;                                                    // LZW minimum code size
      skip_sub_blocks(i);
      ++frames;
    } else {
      return -1;
    }
  }
  return -1;  // no trailer
}

int frames_reported(const std::string& out) {
  const auto open = out.rfind('(');
  return open == std::string::npos ? -1 : std::atoi(out.c_str() + open + 1);
}

class CliAnimate : public twip::testing::ScratchDirTest {
 protected:
  /// Trajectories simulated once for the whole suite.
  static fs::path& shared() {
    static fs::path dir;
    return dir;
  }
  static void SetUpTestSuite() {
    std::string pattern = (fs::temp_directory_path() / "twip_anim_shared_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    shared() = pattern;
    const RunResult a = run_cli({"simulate", "--model", "reduced", "--controller", "lqr", "--x0",
                                "pitch=0.2,heading_rate=1", "--duration", "2", "-o", "t.csv"},
                               shared());
    ASSERT_EQ(a.exit_code, 0) << describe(a);
    const RunResult b = run_cli({"simulate", "--model", "reduced", "--controller", "lqr", "--x0",
                                "pitch=-0.1,heading_rate=-1", "--duration", "1", "-o", "u.csv"},
                               shared());
    ASSERT_EQ(b.exit_code, 0) << describe(b);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(shared(), ec);
  }
  RunResult run(const std::vector<std::string>& args) { return run_cli(args, dir_); }
  void copy_shared(const std::string& name) {
    fs::copy_file(shared() / name, dir_ / name, fs::copy_options::overwrite_existing);
  }
  /// Expects exit 2, every fragment in stderr, and the directory to hold exactly `left`.
  void expect_refused(const std::vector<std::string>& args,
                      const std::vector<std::string>& fragments,
                      const std::set<std::string>& left) {
    const RunResult r = run(args);
    std::cout << "[  message ] " << r.err;
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    for (const std::string& f : fragments)
      EXPECT_NE(r.err.find(f), std::string::npos) << "stderr lacks \"" << f << "\"\n" << describe(r);
    EXPECT_EQ(listing(), left) << "a GIF or temporary file was left behind";
  }
};

const std::string kHeader = "t,s,v,pitch,pitch_rate,heading,heading_rate,x,y,V_R,V_L\n";
const std::string kRow1 = "0,0,0,0.1,0,0,0,0,0,0,0\n";
const std::string kRow2 = "0.1,0.01,0.1,0.09,0,0.01,0.1,0.01,0,0.5,0.4\n";

TEST_F(CliAnimate, WritesAnimatedGif) {
  copy_shared("t.csv");
  const RunResult r = run({"animate", "t.csv", "-o", "out.gif"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const std::string gif = slurp(dir_ / "out.gif");
  ASSERT_GE(gif.size(), 6u);
  EXPECT_EQ(gif.substr(0, 6), "GIF89a");
  // 2 s at the default 25 fps and speed 1: 51 frames, as the script reports
  EXPECT_EQ(gif_frame_count(gif), 51);
  EXPECT_EQ(frames_reported(r.out), 51) << r.out;
  EXPECT_EQ(listing(), (std::set<std::string>{"t.csv", "out.gif"}));
}

TEST_F(CliAnimate, AByteOrderMarkIsDroppedLikeInYamlFiles) {
  // A spreadsheet's "CSV UTF-8" starts with EF BB BF; before, the header became "?t,..." and
  // the file was refused for a missing t column, while model files with one were read.
  write("bom.csv", "\xef\xbb\xbf" + kHeader + kRow1 + kRow2);
  const RunResult r = run({"animate", "bom.csv", "-o", "out.gif"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(slurp(dir_ / "out.gif").substr(0, 6), "GIF89a");
}

TEST_F(CliAnimate, MaxFramesFpsAndSpeedSetTheFrameCount) {
  copy_shared("t.csv");
  RunResult r = run({"animate", "t.csv", "--max-frames", "10", "-o", "a.gif"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(gif_frame_count(slurp(dir_ / "a.gif")), 10);
  // 2 s at 5 fps, played 2x fast: 2 * 5 / 2 + 1 = 6 frames
  r = run({"animate", "t.csv", "--fps", "5", "--speed", "2", "-o", "b.gif"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(gif_frame_count(slurp(dir_ / "b.gif")), 6);
}

TEST_F(CliAnimate, ParamsFileGivesTheGeometry) {
  copy_shared("t.csv");
  const std::string paper = std::string(TWIP_SOURCE_DIR) + "/models/paper.yaml";
  RunResult r = run({"animate", "t.csv", "--params", paper, "--max-frames", "3", "-o", "p.gif"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(gif_frame_count(slurp(dir_ / "p.gif")), 3);
  write("bad.yaml", "wheel_radius: 0.05   # r\ncom_height: -1\nwheel_track: 0.2\n");
  expect_refused({"animate", "t.csv", "--params", "bad.yaml", "-o", "q.gif"},
                 {"bad.yaml", "com_height", "-1", "> 0"}, {"t.csv", "p.gif", "bad.yaml"});
  write("short.yaml", "wheel_radius: 0.05\n");
  expect_refused({"animate", "t.csv", "--params", "short.yaml", "-o", "q.gif"},
                 {"short.yaml", "com_height", "wheel_track"},
                 {"t.csv", "p.gif", "bad.yaml", "short.yaml"});
}

TEST_F(CliAnimate, TwoTrajectoriesSideBySide) {
  copy_shared("t.csv");
  copy_shared("u.csv");  // 1 s only: shown at its last sample for the rest of the 2 s
  const RunResult r = run({"animate", "t.csv", "u.csv", "--labels", "reduced,full", "--max-frames",
                         "12", "-o", "two.gif"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const std::string gif = slurp(dir_ / "two.gif");
  EXPECT_EQ(gif.substr(0, 6), "GIF89a");
  EXPECT_EQ(gif_frame_count(gif), 12);
  expect_refused({"animate", "t.csv", "u.csv", "--labels", "reduced", "-o", "x.gif"},
                 {"--labels", "reduced", "2"}, {"t.csv", "u.csv", "two.gif"});
  expect_refused({"animate", "t.csv", "u.csv", "t.csv", "-o", "x.gif"}, {"one or two"},
                 {"t.csv", "u.csv", "two.gif"});
}

TEST_F(CliAnimate, BadTrajectoriesExitTwoAndLeaveNoGif) {
  struct Case {
    std::string name, content;
    std::vector<std::string> fragments;
  };
  const std::vector<Case> cases = {
      {"empty.csv", "", {"empty.csv", "empty file"}},
      {"cols.csv", "t,s,v,pitch,pitch_rate,heading,heading_rate,V_R,V_L\n0,0,0,0,0,0,0,0,0\n",
       {"cols.csv", "missing required column(s) x, y"}},
      {"text.csv", kHeader + kRow1 + "0.1,0.01,abc,0.09,0,0.01,0.1,0.01,0,0.5,0.4\n",
       {"text.csv", "row 3", "column v", "abc", "not a number"}},
      {"nan.csv", kHeader + kRow1 + "0.1,0.01,0.1,nan,0,0.01,0.1,0.01,0,0.5,0.4\n",
       {"nan.csv", "row 3", "column pitch", "nan", "not finite"}},
      {"one.csv", kHeader + kRow1, {"one.csv", "1 data row", "at least 2"}},
      {"time.csv", kHeader + kRow2 + kRow1,
       {"time.csv", "row 3", "column t", "0", "t must increase"}},
      {"ragged.csv", kHeader + kRow1 + "0.1,0.01\n", {"ragged.csv", "row 3", "expected 11"}},
  };
  std::set<std::string> files;
  for (const Case& c : cases) {
    write(c.name, c.content);
    files.insert(c.name);
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    expect_refused({"animate", c.name, "-o", "out.gif"}, c.fragments, files);
  }
  SCOPED_TRACE("missing file");
  expect_refused({"animate", "nope.csv", "-o", "out.gif"}, {"nope.csv", "No such file"}, files);
}

TEST_F(CliAnimate, BadOptionsExitTwo) {
  copy_shared("t.csv");
  const std::set<std::string> only{"t.csv"};
  expect_refused({"animate", "t.csv", "-o", "nodir/out.gif"}, {"nodir/out.gif", "does not exist"},
                 only);
  expect_refused({"animate", "t.csv", "--max-frames", "5001", "-o", "o.gif"},
                 {"--max-frames", "5001"}, only);
  expect_refused({"animate", "t.csv", "--fps", "0", "-o", "o.gif"}, {"--fps", "> 0"}, only);
  expect_refused({"animate", "t.csv", "--speed", "fast", "-o", "o.gif"}, {"--speed", "fast"},
                 only);
  expect_refused({"animate", "t.csv", "-o", "o.png"}, {"o.png", ".gif"}, only);
  expect_refused({"animate", "t.csv"}, {"-o"}, only);
  expect_refused({"animate", "t.csv", "--bogus", "1", "-o", "o.gif"}, {"--bogus"}, only);
}

}  // namespace
