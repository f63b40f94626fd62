// A run's output folder holds one complete run: killed mid-write, a rerun leaves no mix.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "support/cli.hpp"
#include "support/files.hpp"
#include "support/scenarios.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using adrcsm_test::read_file;
using adrcsm_test::run_cli;
using adrcsm_test::TempDir;

std::set<std::string> names(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// The largest file below `dir` whose folder name starts with ".out.staging-", 0 if none.
std::uintmax_t staged_bytes(const fs::path& dir) {
  std::uintmax_t most = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.path().filename().string().starts_with(".out.staging-")) continue;
    for (const auto& f : fs::directory_iterator(e.path(), ec))
      most = std::max(most, fs::file_size(f.path(), ec));
  }
  return most;
}

// Starts `adrcsm run s.toml -o out` in `dir` for 10000 s of simulated time (10^7 samples, a
// trace of gigabytes) and waits (60 s at most) until its staging folder holds a 1 MB trace;
// returns its pid and whether it got there. The run first sizes its settling band over the
// whole reference, a pass of 10^7 samples: a longer run would only wait longer for its trace.
std::pair<pid_t, bool> start_a_long_run(const TempDir& dir) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir.path().c_str()) != 0) ::_exit(127);
    ::execl(ADRCSM_CLI, ADRCSM_CLI, "-q", "run", "s.toml", "-o", "out", "--no-figures", "--set",
            "simulation.duration=10000", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (pid > 0 && staged_bytes(dir.path()) < (1u << 20) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return {pid, pid > 0 && staged_bytes(dir.path()) >= (1u << 20)};
}

TEST(OutputFolder, ARunKilledMidWriteLeavesThePreviousRunWholeAndTheNextRunCleansUp) {
  TempDir dir;
  dir.write("s.toml", adrcsm_test::nominal_pair("kill", "two controllers"));
  // A complete first run.
  const auto first = run_cli({"-q", "run", "s.toml", "-o", "out", "--no-figures"}, dir.path());
  ASSERT_EQ(first.code, 0) << first.err;
  const std::set<std::string> files = names(dir / "out");
  const std::string metrics = read_file(dir / "out" / "metrics.json");
  const std::string trace = read_file(dir / "out" / "trace-BRL.csv");
  ASSERT_FALSE(metrics.empty());

  // A long second run, killed with SIGKILL once it has written 1 MB of a trace.
  const auto [pid, reached] = start_a_long_run(dir);
  ASSERT_GT(pid, 0);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(reached) << "the second run wrote no 1 MB trace within 60 s";
  ASSERT_TRUE(WIFSIGNALED(status));

  // The final folder is the first run, byte for byte; the killed run's staging is beside it.
  EXPECT_EQ(names(dir / "out"), files);
  EXPECT_EQ(read_file(dir / "out" / "metrics.json"), metrics);
  EXPECT_EQ(read_file(dir / "out" / "trace-BRL.csv"), trace);
  EXPECT_GT(staged_bytes(dir.path()), 0u);

  // A third run of a scenario without the RESO controller: its folder holds its own files
  // only (no trace-RESO.csv of the first run), and the stale staging is gone.
  dir.write("one.toml", adrcsm_test::kNominalBrl);
  const auto third = run_cli({"-q", "run", "one.toml", "-o", "out", "--no-figures"}, dir.path());
  ASSERT_EQ(third.code, 0) << third.err;
  EXPECT_EQ(names(dir.path()), (std::set<std::string>{"out", "s.toml", "one.toml"}));
  EXPECT_EQ(names(dir / "out"), (std::set<std::string>{".adrcsm-output", "metrics.json",
                                                       "summary.md", "trace-BRL.csv"}));
}

TEST(OutputFolder, ARunRefusesAFolderWithFilesItDidNotWrite) {
  TempDir dir;
  dir.write("s.toml", adrcsm_test::nominal_pair("mine", "two controllers"));
  fs::create_directory(dir / "out");
  dir.write("out/thesis.tex", "years of work\n");
  const auto r = run_cli({"-q", "run", "s.toml", "-o", "out", "--no-figures"}, dir.path());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err,
            "adrcsm: output folder 'out' holds files adrcsm did not write (it has no "
            ".adrcsm-output file); name a new or empty folder, or remove this one\n");
  EXPECT_EQ(names(dir / "out"), (std::set<std::string>{"thesis.tex"}));
  EXPECT_EQ(read_file(dir / "out" / "thesis.tex"), "years of work\n");
}

// SIGINT (Ctrl-C) and SIGTERM end a run as they would, and take its staging folder with
// them: nothing is left beside the folder of the last complete run.
TEST(OutputFolder, SigintAndSigtermRemoveTheStagingFolder) {
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig == SIGINT ? "SIGINT" : "SIGTERM");
    TempDir dir;
    dir.write("s.toml", adrcsm_test::nominal_pair("signal", "two controllers"));
    const auto [pid, reached] = start_a_long_run(dir);
    ASSERT_GT(pid, 0);
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(reached) << "the run wrote no 1 MB trace within 60 s";
    ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << WEXITSTATUS(status);
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_EQ(names(dir.path()), (std::set<std::string>{"s.toml"}));
  }
}

// A write that fails (files limited to 64 KiB, as a full disk) names the file in the folder
// the user asked for, not in the staging folder, and the run publishes nothing.
TEST(OutputFolder, AWriteErrorNamesTheUsersFolder) {
  TempDir dir;
  dir.write("s.toml", adrcsm_test::kNominalBrl);
  const auto r = adrcsm_test::run_cli_with_file_limit(
      {"-q", "run", "s.toml", "-o", "out", "--no-figures", "--set", "simulation.duration=20"}, 64,
      dir.path());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "adrcsm: error writing '" + (dir / "out" / "trace-BRL.csv").string() +
                       "': File too large\n");
  EXPECT_EQ(names(dir.path()), (std::set<std::string>{"s.toml"}));
}

}  // namespace
