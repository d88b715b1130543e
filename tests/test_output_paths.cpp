// Output paths (issue 11): only regular files are ever written. A symlink is written through
// to its regular target; device nodes, FIFOs, sockets, directories and dangling symlinks are
// refused before any data is written, and what stood there is left exactly as it was.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "test_support.hpp"
#include "twip/errors.hpp"
#include "twip/io/atomic_file.hpp"
#include "twip/io/folder_lock.hpp"

namespace {

namespace fs = std::filesystem;
using twip::testing::describe;
using twip::testing::expect_input_error;
using twip::testing::run_cli;
using twip::testing::slurp_existing;

class OutputPath : public twip::testing::ScratchDirTest {
 protected:
  /// The kind of file at `p` without following a symlink (S_IFMT bits).
  static mode_t kind(const fs::path& p) {
    struct stat info {};
    EXPECT_EQ(::lstat(p.c_str(), &info), 0) << p;
    return info.st_mode & S_IFMT;
  }
  /// A character device with /dev/null's numbers (1, 3): writing it is harmless, replacing it
  /// by a regular file is what must never happen. Needs root (CI runs as root).
  /// Entry names of the scratch directory, symlinks by their own names (the fixture's
  /// listing() resolves them through fs::relative).
  std::set<std::string> names() const {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.insert(e.path().filename().string());
    return out;
  }
  bool make_char_device(const fs::path& p) const { return ::mknod(p.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0; }
};

TEST_F(OutputPath, ASymlinkIsWrittenThroughToItsRegularTarget) {
  write("target.csv", "old");
  fs::create_symlink(path("target.csv"), path("link.csv"));
  twip::write_file_atomically(path("link.csv").string(), "new");
  EXPECT_EQ(kind(path("link.csv")), S_IFLNK);  // the link stays a link
  EXPECT_EQ(slurp_existing(path("target.csv")), "new");
  EXPECT_EQ(names(), (std::set<std::string>{"link.csv", "target.csv"}));  // no temp file left
}

TEST_F(OutputPath, ACharacterDeviceIsRefusedAndLeftAlone) {
  if (!make_char_device(path("node"))) GTEST_SKIP() << "mknod needs root";
  expect_input_error([&] { twip::write_file_atomically(path("node").string(), "x"); },
                     {path("node").string(), "a character device", "only regular files"});
  EXPECT_EQ(kind(path("node")), S_IFCHR);
  EXPECT_EQ(names(), std::set<std::string>{"node"});
}

TEST_F(OutputPath, ASymlinkToADeviceIsRefusedNamingTheTarget) {
  if (!make_char_device(path("node"))) GTEST_SKIP() << "mknod needs root";
  fs::create_symlink(path("node"), path("link"));
  expect_input_error([&] { twip::AtomicFile file(path("link").string()); },
                     {path("link").string(), "its target", "a character device"});
  EXPECT_EQ(kind(path("node")), S_IFCHR);
  EXPECT_EQ(kind(path("link")), S_IFLNK);
}

TEST_F(OutputPath, AFifoAndASocketAreRefused) {
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0666), 0);
  expect_input_error([&] { twip::AtomicFile file(path("fifo").string()); }, {"fifo", "a FIFO"});
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string socket_path = path("sock").string();
  ASSERT_LT(socket_path.size(), sizeof address.sun_path);
  std::copy(socket_path.begin(), socket_path.end(), address.sun_path);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  expect_input_error([&] { twip::AtomicFile file(socket_path); }, {"sock", "a socket"});
  ::close(fd);
  EXPECT_EQ(kind(path("fifo")), S_IFIFO);
  EXPECT_EQ(kind(path("sock")), S_IFSOCK);
}

TEST_F(OutputPath, ADanglingSymlinkIsRefused) {
  fs::create_symlink(path("missing.csv"), path("link.csv"));
  expect_input_error([&] { twip::write_file_atomically(path("link.csv").string(), "x"); },
                     {"link.csv", "a symlink whose target does not exist"});
  EXPECT_EQ(names(), std::set<std::string>{"link.csv"});
}

TEST_F(OutputPath, SimulateRefusesADeviceNodeAsItsOutputWithExitTwo) {
  if (!make_char_device(path("node"))) GTEST_SKIP() << "mknod needs root";
  const auto r = run_cli({"simulate", "--model", "reduced", "--controller", "lqr", "--x0",
                          "pitch=0.1", "--duration", "0.1", "-o", "node"},
                         dir_);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("node: cannot write: a character device"), std::string::npos) << r.err;
  EXPECT_EQ(kind(path("node")), S_IFCHR);
}

TEST_F(OutputPath, AnEmptyOutputFolderIsRefusedByRunAndMerge) {
  write("e.yaml", "name: e\nrobot: " + twip::testing::source_file("models/paper.yaml") +
                      "\nmodels: [reduced]\ncontrollers: [{type: lqr}]\nscenario: {duration: 0.1}\n");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"run", "e.yaml", "-o", ""}, {"merge", "-o", "", "somewhere"}}) {
    const auto r = run_cli(args, dir_);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_NE(r.err.find("-o: <empty>: the output folder must not be empty"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists("/runs.csv"));
}

// Issue 23, items 4 and 7: a study's animation goes through the same check (the script's
// rename would replace a FIFO), and the folder lock leaves a non-regular .twip.lock alone.
TEST_F(OutputPath, AStudyAnimationOntoAFifoIsRefusedAndTheFifoKept) {
  write("e.yaml", "name: e\nrobot: " + twip::testing::source_file("models/paper.yaml") +
                      "\nmodels: [reduced]\ncontrollers: [{name: lqr, type: lqr}]\ntrajectories: all\n"
                      "scenarios:\n  - {name: s, x0: {pitch: 0.1}, duration: 0.2}\n"
                      "animations:\n  - {controller: lqr, models: [reduced], file: a.gif}\n");
  fs::create_directory(path("out"));
  ASSERT_EQ(::mkfifo(path("out/a.gif").c_str(), 0666), 0);
  const auto r = run_cli({"run", "e.yaml", "-o", "out", "--quiet"}, dir_);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("a.gif: cannot write: a FIFO"), std::string::npos) << r.err;
  EXPECT_EQ(kind(path("out/a.gif")), S_IFIFO);
  EXPECT_FALSE(fs::exists(path("out/.twip.lock")));
}

TEST_F(OutputPath, TheFolderLockNeverRemovesWhatItDidNotCreate) {
  fs::create_directory(path("out"));
  ASSERT_EQ(::mkfifo(path("out/.twip.lock").c_str(), 0666), 0);
  expect_input_error([&] { twip::FolderLock lock(path("out").string()); },
                     {".twip.lock", "is a FIFO", "not twip's lock file"});
  EXPECT_EQ(kind(path("out/.twip.lock")), S_IFIFO);
  fs::remove(path("out/.twip.lock"));
  write("target", "keep");
  fs::create_symlink(path("target"), path("out/.twip.lock"));
  expect_input_error([&] { twip::FolderLock lock(path("out").string()); }, {"is a symlink"});
  EXPECT_EQ(slurp_existing(path("target")), "keep");
  EXPECT_EQ(kind(path("out/.twip.lock")), S_IFLNK);
  fs::remove(path("out/.twip.lock"));
  { twip::FolderLock lock(path("out").string()); }  // a regular lock file: taken and removed
  EXPECT_FALSE(fs::exists(path("out/.twip.lock")));
}

// Issue 23 (minor): `run -o` and `merge -o` into another study's folder say that its
// trajectories stay (they were kept silently).
TEST_F(OutputPath, AnotherStudysTrajectoriesInTheFolderAreNamedNotSilentlyKept) {
  const std::string robot = twip::testing::source_file("models/paper.yaml");
  const auto study = [&](const std::string& controller) {
    return "name: e\nrobot: " + robot + "\nmodels: [reduced]\ncontrollers: [{name: " + controller +
           ", type: lqr}]\ntrajectories: all\nscenarios:\n  - {name: s, duration: 0.1}\n";
  };
  write("a.yaml", study("first"));
  write("b.yaml", study("second"));
  ASSERT_EQ(run_cli({"run", "a.yaml", "-o", "out", "--quiet", "--no-report"}, dir_).exit_code, 0);
  const auto r = run_cli({"run", "b.yaml", "-o", "out", "--no-report"}, dir_);
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.err.find("twip: warning: out holds 2 trajectory file(s) this study does not write"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("trajectories/reduced_first.csv"), std::string::npos) << r.err;
  ASSERT_EQ(run_cli({"run", "a.yaml", "-o", "shard", "--quiet", "--no-report"}, dir_).exit_code, 0);
  const auto m = run_cli({"merge", "-o", "out", "shard"}, dir_);
  EXPECT_EQ(m.exit_code, 0) << describe(m);
  EXPECT_NE(m.err.find("trajectories/reduced_second.csv"), std::string::npos) << m.err;
}

}  // namespace
