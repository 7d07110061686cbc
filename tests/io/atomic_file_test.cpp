// Atomic writes: the file is replaced whole or not at all, and no temporary file stays behind.

#include "loftsman/io/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "loftsman/core/errors.h"

namespace loftsman {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("loftsman_atomic_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Every name in the directory, so that a leftover temporary shows up.
  std::set<std::string> listing() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }

  fs::path dir_;
};

TEST_F(AtomicFile, WritesAndReadsBackExactly) {
  std::string contents = "first line\nsecond\0line\n";
  contents.push_back('\0');
  for (int i = 0; i < 200000; ++i) contents.push_back(static_cast<char>(i * 7919 % 256));
  const fs::path file = dir_ / "model.tspline.json";
  write_file_atomic(file, contents);
  EXPECT_EQ(read_file(file), contents);
  EXPECT_EQ(listing(), std::set<std::string>{"model.tspline.json"});
}

TEST_F(AtomicFile, EmptyContents) {
  const fs::path file = dir_ / "empty";
  write_file_atomic(file, "");
  EXPECT_TRUE(fs::exists(file));
  EXPECT_EQ(read_file(file), "");
}

TEST_F(AtomicFile, ReplacesTheWholeFile) {
  const fs::path file = dir_ / "a.json";
  write_file_atomic(file, std::string(10000, 'x'));
  write_file_atomic(file, "short");
  EXPECT_EQ(read_file(file), "short");
  EXPECT_EQ(listing(), std::set<std::string>{"a.json"});
}

TEST_F(AtomicFile, MissingDirectoryThrowsAndCreatesNothing) {
  const fs::path file = dir_ / "no" / "such" / "dir" / "a.json";
  try {
    write_file_atomic(file, "x");
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_EQ(e.where().file, file.string());
    EXPECT_NE(e.reason().find("does not exist"), std::string::npos) << e.reason();
    EXPECT_NE(e.reason().find("No such file or directory"), std::string::npos) << e.reason();
  }
  EXPECT_TRUE(listing().empty());
}

TEST_F(AtomicFile, AFailedWriteKeepsThePreviousFileAndLeavesNoTemporary) {
  const fs::path file = dir_ / "hull.tspline.json";
  const std::string previous = "previous contents\n";
  write_file_atomic(file, previous);

  // A file size limit makes write() fail part way (EFBIG), as a full disk would; SIGXFSZ would
  // otherwise kill the process.
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 4096;
  auto* old_handler = ::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  std::string reason;
  try {
    write_file_atomic(file, std::string(100000, 'y'));
  } catch (const IoError& e) {
    threw = true;
    reason = e.reason();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::signal(SIGXFSZ, old_handler);

  ASSERT_TRUE(threw);
  EXPECT_NE(reason.find("previous contents are kept"), std::string::npos) << reason;
  EXPECT_NE(reason.find("File too large"), std::string::npos) << reason;
  EXPECT_EQ(read_file(file), previous);
  EXPECT_EQ(listing(), std::set<std::string>{"hull.tspline.json"});
}

TEST_F(AtomicFile, ADirectoryInTheWayThrowsAndLeavesNoTemporary) {
  const fs::path target = dir_ / "taken";
  fs::create_directories(target / "inside");
  try {
    write_file_atomic(target, "x");
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_EQ(e.where().file, target.string());
    EXPECT_NE(e.reason().find("cannot replace the file"), std::string::npos) << e.reason();
  }
  EXPECT_EQ(listing(), std::set<std::string>{"taken"});
  EXPECT_TRUE(fs::is_directory(target / "inside"));
}

TEST_F(AtomicFile, KeepsThePermissionsOfTheFileItReplaces) {
  const fs::path file = dir_ / "shared.json";
  write_file_atomic(file, "one");
  fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  write_file_atomic(file, "two");
  EXPECT_EQ(fs::status(file).permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(read_file(file), "two");
}

TEST_F(AtomicFile, NewFilesGetTheUsualPermissions) {
  const mode_t mask = ::umask(022);
  const fs::path file = dir_ / "new.json";
  write_file_atomic(file, "x");
  ::umask(mask);
  using fs::perms;
  EXPECT_EQ(fs::status(file).permissions(),
            perms::owner_read | perms::owner_write | perms::group_read | perms::others_read);
}

TEST_F(AtomicFile, WritingThroughASymlinkReplacesItsTarget) {
  const fs::path real = dir_ / "real.json", link = dir_ / "link.json";
  write_file_atomic(real, "old");
  fs::create_symlink(real, link);
  write_file_atomic(link, "new");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(read_file(real), "new");
  EXPECT_EQ(listing(), (std::set<std::string>{"link.json", "real.json"}));
}

// A dangling link (its target not there yet) and a relative one: the target is made where the
// link points, and the link stays a link.
TEST_F(AtomicFile, WritingThroughADanglingRelativeSymlinkMakesItsTarget) {
  fs::create_directories(dir_ / "sub");
  const fs::path link = dir_ / "link.json";
  fs::create_symlink("sub/real.json", link);
  ASSERT_FALSE(fs::exists(link));
  write_file_atomic(link, "new");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(read_file(dir_ / "sub" / "real.json"), "new");
  EXPECT_EQ(listing(), (std::set<std::string>{"link.json", "sub"}));
}

// A writer killed outright (kill -9) leaves its temporary; the next write of the same file
// removes it when its process is gone, and leaves a live process's and other files' alone.
TEST_F(AtomicFile, TheNextWriteRemovesTemporariesOfKilledWriters) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);  // reaped: its pid is free
  const std::string dead = ".model.json.tmp." + std::to_string(child) + ".0.0",
                    live = ".model.json.tmp." + std::to_string(::getppid()) + ".0.0",
                    other = ".other.json.tmp." + std::to_string(child) + ".0.0";
  for (const std::string& f : {dead, live, other}) write_file_atomic(dir_ / f, "partial");
  write_file_atomic(dir_ / "model.json", "whole");
  EXPECT_EQ(read_file(dir_ / "model.json"), "whole");
  EXPECT_EQ(listing(), (std::set<std::string>{"model.json", live, other}));
}

// A device or a directory is not read (validate /dev/zero grew past 1.8 GB before).
TEST_F(AtomicFile, ReadsOnlyRegularFiles) {
  for (const fs::path& p : {fs::path("/dev/zero"), dir_}) {
    try {
      read_file(p);
      FAIL() << p;
    } catch (const IoError& e) {
      EXPECT_EQ(e.where().file, p.string());
      EXPECT_NE(e.reason().find(p == dir_ ? "is a directory" : "not a regular file"),
                std::string::npos)
          << e.reason();
    }
  }
}

TEST_F(AtomicFile, RelativePathInTheCurrentDirectory) {
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  write_file_atomic("plain.json", "here");
  fs::current_path(cwd);
  EXPECT_EQ(read_file(dir_ / "plain.json"), "here");
}

TEST_F(AtomicFile, ConcurrentWritersNeverInterleave) {
  // Readers must always see one writer's complete contents, never a mix or a partial file.
  const fs::path file = dir_ / "race.json";
  std::vector<std::string> versions;
  for (char c : {'a', 'b', 'c', 'd'}) versions.emplace_back(50000, c);
  write_file_atomic(file, versions[0]);
  std::vector<std::thread> writers;
  for (const auto& v : versions)
    writers.emplace_back([&file, &v] {
      for (int i = 0; i < 20; ++i) write_file_atomic(file, v);
    });
  for (int i = 0; i < 200; ++i) {
    const std::string seen = read_file(file);
    EXPECT_NE(std::find(versions.begin(), versions.end(), seen), versions.end())
        << "size " << seen.size();
  }
  for (auto& t : writers) t.join();
  EXPECT_EQ(listing(), std::set<std::string>{"race.json"});
}

TEST_F(AtomicFile, ReadErrorsNameTheFileAndTheReason) {
  try {
    read_file(dir_ / "absent.json");
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_EQ(e.where().file, (dir_ / "absent.json").string());
    EXPECT_NE(e.reason().find("No such file or directory"), std::string::npos) << e.reason();
  }
  try {
    read_file(dir_);
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(e.reason().find("is a directory, not a file"), std::string::npos) << e.reason();
  }
}

TEST_F(AtomicFile, AnEmptyPathIsRefused) {
  EXPECT_THROW(write_file_atomic("", "x"), IoError);
  EXPECT_THROW(write_file_atomic(dir_ / "", "x"), IoError);
}

}  // namespace
}  // namespace loftsman
