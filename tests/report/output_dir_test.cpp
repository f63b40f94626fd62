// OutputDir: a run's folder is replaced whole or left as it was; OutputFile names its errors.
#include "report/output_dir.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>

#include "support/files.hpp"
#include "support/temp_dir.hpp"

namespace adrcsm::report {
namespace {

namespace fs = std::filesystem;
using adrcsm_test::read_file;
using adrcsm_test::TempDir;
using adrcsm_test::write_file;

// Writes `text` to `path`, creating its folder.
void put(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  write_file(path, text);
}

// The names in folder `dir`.
std::set<std::string> names(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// A pid no process has (kill(pid, 0) fails with ESRCH).
pid_t dead_pid() {
  for (pid_t pid = 4194000; pid > 1000; --pid)
    if (::kill(pid, 0) != 0 && errno == ESRCH) return pid;
  return 0;
}

void write_in(const OutputDir& dir, const std::string& name, const std::string& text) {
  OutputFile f(dir.path() / name);
  f.stream() << text;
  f.commit();
}

TEST(OutputDir, ANewFolderAppearsWithItsFilesAndTheMarkerOnly) {
  TempDir tmp;
  {
    OutputDir dir(tmp / "out");
    EXPECT_FALSE(fs::exists(tmp / "out"));  // nothing final before publish()
    EXPECT_EQ(dir.path().parent_path(), tmp.path());
    write_in(dir, "a.csv", "1\n");
    dir.publish();
  }
  EXPECT_EQ(names(tmp / "out"), (std::set<std::string>{"a.csv", OutputDir::kMarker}));
  EXPECT_EQ(read_file(tmp / "out" / "a.csv"), "1\n");
  EXPECT_EQ(names(tmp.path()), (std::set<std::string>{"out"}));  // no staging left
}

TEST(OutputDir, ARerunReplacesTheWholeFolderSoOldFilesGo) {
  TempDir tmp;
  {
    OutputDir first(tmp / "out");
    write_in(first, "trace-A.csv", "old A\n");
    write_in(first, "trace-B.csv", "old B\n");
    first.publish();
  }
  OutputDir second(tmp / "out");
  write_in(second, "trace-A.csv", "new A\n");
  // Until publish(), the old run is there, whole.
  EXPECT_EQ(read_file(tmp / "out" / "trace-B.csv"), "old B\n");
  second.publish();
  EXPECT_EQ(names(tmp / "out"), (std::set<std::string>{"trace-A.csv", OutputDir::kMarker}));
  EXPECT_EQ(read_file(tmp / "out" / "trace-A.csv"), "new A\n");
  EXPECT_EQ(names(tmp.path()), (std::set<std::string>{"out"}));
}

TEST(OutputDir, WithoutPublishTheFinalFolderStaysAsItWasAndStagingGoes) {
  TempDir tmp;
  {
    OutputDir first(tmp / "out");
    write_in(first, "a.csv", "kept\n");
    first.publish();
  }
  {
    OutputDir second(tmp / "out");
    write_in(second, "a.csv", "lost\n");
    EXPECT_TRUE(fs::exists(second.path()));
  }  // destroyed, as when a write throws
  EXPECT_EQ(read_file(tmp / "out" / "a.csv"), "kept\n");
  EXPECT_EQ(names(tmp.path()), (std::set<std::string>{"out"}));
}

TEST(OutputDir, RefusesAFolderItDidNotWrite) {
  TempDir tmp;
  put(tmp / "mine" / "notes.txt", "a user's file\n");
  try {
    OutputDir dir(tmp / "mine");
    FAIL() << "accepted a folder without the marker";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "output folder '" + (tmp / "mine").string() +
                                         "' holds files adrcsm did not write (it has no "
                                         ".adrcsm-output file); name a new or empty folder, or "
                                         "remove this one");
  }
  EXPECT_EQ(read_file(tmp / "mine" / "notes.txt"), "a user's file\n");
  EXPECT_EQ(names(tmp.path()), (std::set<std::string>{"mine"}));
}

TEST(OutputDir, AFolderThatCannotBeMadeIsNamedAsAskedWithTheReason) {
  // /proc takes no new folders, even from root.
  const fs::path asked = "/proc/adrcsm-output-test";
  try {
    OutputDir dir(asked);
    FAIL() << "made a folder in /proc";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("cannot create folder '" + asked.string() +
                             "' (its staging folder '/proc/.adrcsm-output-test.staging-",
                         0),
              0u)
        << what;
    EXPECT_NE(what.find("'): "), std::string::npos) << what;
  }
}

TEST(OutputDir, AcceptsAnEmptyFolderAndRefusesAFile) {
  TempDir tmp;
  fs::create_directory(tmp / "empty");
  {
    OutputDir dir(tmp / "empty");
    write_in(dir, "a.csv", "1\n");
    dir.publish();
  }
  EXPECT_TRUE(fs::exists(tmp / "empty" / "a.csv"));
  write_file(tmp / "file", "x");
  EXPECT_THROW(
      {
        try {
          OutputDir dir(tmp / "file");
        } catch (const std::runtime_error& e) {
          EXPECT_EQ(std::string(e.what()),
                    "output path '" + (tmp / "file").string() + "' exists and is not a folder");
          throw;
        }
      },
      std::runtime_error);
}

TEST(OutputDir, RemovesStagingOfProcessesThatAreGoneAndKeepsLiveOnes) {
  TempDir tmp;
  const pid_t dead = dead_pid();
  ASSERT_GT(dead, 0);
  const std::string stale = ".out.staging-" + std::to_string(dead) + "-1";
  const std::string stale_old = ".out.old-" + std::to_string(dead) + "-3";
  const std::string live = ".out.staging-" + std::to_string(::getppid()) + "-1";
  const std::string other = ".other.staging-" + std::to_string(dead) + "-1";
  for (const auto& n : {stale, stale_old, live, other}) put(tmp / n / "trace.csv", "part");
  {
    OutputDir dir(tmp / "out");
    dir.publish();
  }
  EXPECT_EQ(names(tmp.path()), (std::set<std::string>{"out", live, other}));
}

TEST(OutputDir, ATrailingSlashNamesTheSameFolder) {
  TempDir tmp;
  {
    OutputDir dir(tmp.path().string() + "/out/");
    EXPECT_EQ(dir.final_path(), tmp / "out");
    dir.publish();
  }
  EXPECT_TRUE(fs::exists(tmp / "out" / OutputDir::kMarker));
}

// -o naming a symlink writes into its target and keeps the link, for a link to a folder
// that exists (empty, or a run's), to one not made yet, relative or through another link.
TEST(OutputDir, ASymlinkIsFollowedToItsTargetAndStaysALink) {
  TempDir tmp;
  fs::create_directory(tmp / "target");
  fs::create_directory_symlink("target", tmp / "link");       // relative
  fs::create_directory_symlink(tmp / "link", tmp / "link2");  // absolute, to a link
  fs::create_directory_symlink(tmp / "later", tmp / "dangling");
  for (const char* name : {"link", "link", "link2", "dangling"}) {
    {
      OutputDir dir(tmp / name);
      write_in(dir, "a.csv", std::string(name) + "\n");
      dir.publish();
    }
    EXPECT_TRUE(fs::is_symlink(tmp / name)) << name;
    EXPECT_EQ(read_file(tmp / name / "a.csv"), std::string(name) + "\n") << name;
  }
  EXPECT_EQ(read_file(tmp / "target" / "a.csv"), "link2\n");
  EXPECT_EQ(read_file(tmp / "later" / "a.csv"), "dangling\n");
  EXPECT_EQ(names(tmp.path()),
            (std::set<std::string>{"target", "link", "link2", "later", "dangling"}));
  // A loop of links is refused with its name.
  fs::create_directory_symlink(tmp / "loop-b", tmp / "loop-a");
  fs::create_directory_symlink(tmp / "loop-a", tmp / "loop-b");
  try {
    OutputDir dir(tmp / "loop-a");
    FAIL() << "a loop of symlinks was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "output path '" + (tmp / "loop-a").string() + "': too many levels of symbolic links");
  }
}

TEST(OutputFile, NamesTheFileAndTheReasonWhenItCannotBeWritten) {
  TempDir tmp;
  try {
    OutputFile f(tmp / "missing" / "a.csv");
    FAIL() << "opened a file in a folder that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write '" + (tmp / "missing" / "a.csv").string() +
                                         "': No such file or directory");
  }
}

TEST(OutputFile, AFullDeviceIsAnErrorAtCommitAndTheDeviceStays) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  {
    OutputFile f("/dev/full");
    f.stream() << std::string(1 << 16, 'x');
    try {
      f.commit();
      FAIL() << "commit() succeeded on /dev/full";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "error writing '/dev/full': No space left on device");
    }
  }
  EXPECT_TRUE(fs::is_character_file("/dev/full"));  // an uncommitted file goes; a device never
}

// A long writer learns of a failed write as it goes, before commit: the buffer's 64 KiB went
// to the device and failed.
TEST(OutputFile, AFailedWriteIsSeenBeforeCommit) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  OutputFile f("/dev/full");
  f.stream() << std::string(100, 'x');
  EXPECT_EQ(f.write_error(), "");  // still in the buffer
  f.stream() << std::string(1 << 17, 'x');
  EXPECT_EQ(f.write_error(), "error writing '/dev/full': No space left on device");
}

// Errors name the folder the user asked for: a staging folder of OutputDir is shown as its
// final name, and only a staging folder's name (with a pid and a count) is.
TEST(OutputFile, ErrorsNameTheUsersFolderNotTheStagingFolder) {
  EXPECT_EQ(user_path("/a/.out.staging-123-4/trace-BRL.csv"), fs::path("/a/out/trace-BRL.csv"));
  EXPECT_EQ(user_path("rel/.x.y.staging-9-1/s.mat"), fs::path("rel/x.y/s.mat"));
  for (const char* kept : {"/a/.out.staging-x-4/f", "/a/.staging-1-2/f", "/a/out.staging-1-2/f",
                           "/a/.out.old-1-2/f", "/a/.out.staging-12/f"})
    EXPECT_EQ(user_path(kept), fs::path(kept)) << kept;
  TempDir tmp;
  OutputDir dir(tmp / "out");
  const fs::path staged = dir.path() / "missing" / "a.csv";
  try {
    OutputFile f(staged);
    FAIL() << "opened a file in a folder that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write '" +
                                         (tmp / "out" / "missing" / "a.csv").string() +
                                         "': No such file or directory");
  }
}

TEST(OutputFile, IsRemovedWhenNotCommitted) {
  TempDir tmp;
  {
    OutputFile f(tmp / "a.csv");
    f.stream() << "partial";
  }
  EXPECT_FALSE(fs::exists(tmp / "a.csv"));
}

}  // namespace
}  // namespace adrcsm::report
