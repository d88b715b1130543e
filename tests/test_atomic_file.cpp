// Atomic output: whole files or nothing, no temp files left behind.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "twip/errors.hpp"
#include "twip/io/atomic_file.hpp"

namespace fs = std::filesystem;
using twip::AtomicFile;
using twip::InputError;

namespace {

using twip::testing::expect_input_error;
using twip::testing::source_file;

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// A scratch directory per test, removed afterwards.
class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("twip_atomic_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }

  /// Names of everything in the scratch directory, to prove no temp file is left.
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};


std::string big_content() {
  std::ostringstream out;
  for (int i = 0; i < 100000; ++i) out << i << ',' << i * 0.5 << '\n';  // ~1.3 MB, > the buffer
  return out.str();
}

}  // namespace

TEST_F(AtomicFileTest, ContentLandsWhole) {
  const std::string content = big_content();
  twip::write_file_atomically(path("out.csv"), content);
  EXPECT_EQ(read_all(path("out.csv")), content);
  EXPECT_EQ(listing(), std::vector<std::string>{"out.csv"});
}

TEST_F(AtomicFileTest, EmptyContentGivesEmptyFile) {
  twip::write_file_atomically(path("empty.txt"), "");
  EXPECT_TRUE(fs::exists(path("empty.txt")));
  EXPECT_EQ(fs::file_size(path("empty.txt")), 0u);
}

TEST_F(AtomicFileTest, StreamingCommitLandsWhole) {
  const std::string content = big_content();
  AtomicFile file(path("stream.csv"));
  file.stream() << content;
  EXPECT_FALSE(fs::exists(path("stream.csv")));  // nothing visible before commit
  EXPECT_TRUE(fs::exists(file.temp_path()));
  file.commit();
  EXPECT_EQ(read_all(path("stream.csv")), content);
  EXPECT_EQ(listing(), std::vector<std::string>{"stream.csv"});
}

TEST_F(AtomicFileTest, TempFileIsInSameDirectoryWithPidAndCounter) {
  AtomicFile a(path("x.csv"));
  AtomicFile b(path("x.csv"));
  const std::string prefix = path("x.csv") + ".tmp." + std::to_string(::getpid()) + ".";
  EXPECT_EQ(a.temp_path().rfind(prefix, 0), 0u) << a.temp_path();
  EXPECT_NE(a.temp_path(), b.temp_path());
}

TEST_F(AtomicFileTest, UncommittedLeavesNoFileAndNoTempFile) {
  {
    AtomicFile file(path("never.csv"));
    file.stream() << big_content();
  }
  EXPECT_TRUE(listing().empty());
}

TEST_F(AtomicFileTest, UncommittedDuringExceptionKeepsOldFile) {
  twip::write_file_atomically(path("keep.csv"), "old\n");
  try {
    AtomicFile file(path("keep.csv"));
    file.stream() << "half of the new";
    throw std::runtime_error("simulated failure mid-write");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(read_all(path("keep.csv")), "old\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"keep.csv"});
}

TEST_F(AtomicFileTest, NonexistentDirectoryThrowsNamingPathAndLeavesNothing) {
  const std::string target = path("missing/sub/out.csv");
  expect_input_error([&] { twip::write_file_atomically(target, "data"); },
                     {target, "No such file or directory"});
  expect_input_error([&] { AtomicFile file(target); }, {target, "No such file or directory"});
  EXPECT_TRUE(listing().empty());
}

TEST_F(AtomicFileTest, PathIsADirectoryThrows) {
  fs::create_directory(path("adir"));
  expect_input_error([&] { twip::write_file_atomically(path("adir"), "data"); },
                     {path("adir"), "Is a directory"});
  EXPECT_EQ(listing(), std::vector<std::string>{"adir"});
  EXPECT_TRUE(fs::is_empty(path("adir")));
}

TEST_F(AtomicFileTest, UnwritableDirectoryThrows) {
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(dir_.c_str(), W_OK) == 0)
    GTEST_SKIP() << "running with privileges that ignore permissions";
  expect_input_error([&] { twip::write_file_atomically(path("out.csv"), "data"); },
                     {path("out.csv"), "Permission denied"});
  fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
  EXPECT_TRUE(listing().empty());
}

TEST_F(AtomicFileTest, EmptyPathThrows) {
  expect_input_error([] { twip::write_file_atomically("", "data"); }, {"output path is empty"});
}

TEST_F(AtomicFileTest, WriteErrorThrowsAndRemovesTempFile) {
  // RLIMIT_FSIZE makes write() fail with EFBIG once the file would exceed 4 KiB: a portable
  // stand-in for a full disk. SIGXFSZ is ignored so the failure is an errno, not a signal.
  struct Restore {
    rlimit old{};
    void (*old_handler)(int) = nullptr;
    ~Restore() {
      ::setrlimit(RLIMIT_FSIZE, &old);
      std::signal(SIGXFSZ, old_handler);
    }
  } restore;
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &restore.old), 0);
  restore.old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = restore.old;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);

  twip::write_file_atomically(path("small.csv"), "old\n");
  expect_input_error([&] { twip::write_file_atomically(path("small.csv"), big_content()); },
                     {path("small.csv"), "File too large"});
  EXPECT_EQ(read_all(path("small.csv")), "old\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"small.csv"});
}

TEST_F(AtomicFileTest, OverwriteReplacesAtomically) {
  twip::write_file_atomically(path("r.csv"), "old content\n");
  std::ifstream reader_of_old(path("r.csv"));  // opened before the replacement

  AtomicFile file(path("r.csv"));
  file.stream() << "new content, longer than the old one\n";
  file.stream().flush();
  EXPECT_EQ(read_all(path("r.csv")), "old content\n");  // readers see the old file until commit
  file.commit();

  EXPECT_EQ(read_all(path("r.csv")), "new content, longer than the old one\n");
  // The old inode was replaced, not truncated and rewritten: an open reader still sees it whole.
  std::string old_line;
  std::getline(reader_of_old, old_line);
  EXPECT_EQ(old_line, "old content");
  EXPECT_EQ(listing(), std::vector<std::string>{"r.csv"});
}

TEST_F(AtomicFileTest, MovedFileCommitsOnce) {
  AtomicFile a(path("m.csv"));
  a.stream() << "moved\n";
  AtomicFile b(std::move(a));
  EXPECT_THROW(a.commit(),
               std::logic_error);  // NOLINT(bugprone-use-after-move): the point of the test
  b.commit();
  EXPECT_THROW(b.commit(), std::logic_error);
  EXPECT_EQ(read_all(path("m.csv")), "moved\n");
}

TEST_F(AtomicFileTest, MoveAssignmentDiscardsTheOverwrittenTempFile) {
  AtomicFile a(path("a.csv"));
  AtomicFile b(path("b.csv"));
  const std::string a_temp = a.temp_path();
  a = std::move(b);
  EXPECT_FALSE(fs::exists(a_temp));
  a.stream() << "b\n";
  a.commit();
  EXPECT_EQ(listing(), std::vector<std::string>{"b.csv"});
}

TEST_F(AtomicFileTest, EnsureDirectoryCreatesParents) {
  const std::string nested = path("a/b/c");
  twip::ensure_directory(nested);
  EXPECT_TRUE(fs::is_directory(nested));
  EXPECT_NO_THROW(twip::ensure_directory(nested));  // already there
  EXPECT_NO_THROW(twip::ensure_directory(""));
  twip::write_file_atomically(nested + "/f.txt", "x");
  EXPECT_EQ(read_all(nested + "/f.txt"), "x");
}

TEST_F(AtomicFileTest, EnsureDirectoryFailsOnFileInTheWay) {
  twip::write_file_atomically(path("file"), "x");
  expect_input_error([&] { twip::ensure_directory(path("file")); },
                     {path("file"), "cannot create directory"});
  expect_input_error([&] { twip::ensure_directory(path("file/sub")); },
                     {path("file/sub"), "cannot create directory"});
}
