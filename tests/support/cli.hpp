// Runs the adrcsm command, or any program, as a user would from a shell, and returns its exit
// code and what it printed. The test target links adrcsm_test_cli, which defines ADRCSM_CLI
// as the path of the adrcsm binary and builds it first.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "support/files.hpp"
#include "support/temp_dir.hpp"

#ifndef ADRCSM_CLI
#error "ADRCSM_CLI must name the adrcsm binary (link the test with adrcsm_test_cli)"
#endif

namespace adrcsm_test {

/// What a command did: its exit code (-1 if it did not exit normally) and its output.
struct CliResult {
  int code = -1;
  std::string out, err;
};

/// `word` quoted for sh, so that it reaches the program as one argument, unchanged.
inline std::string shell_quote(const std::string& word) {
  std::string out = "'";
  for (const char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The words, each quoted, joined by spaces: the line sh runs.
inline std::string command_line(const std::vector<std::string>& words) {
  std::string line;
  for (const auto& w : words) {
    if (!line.empty()) line += ' ';
    line += shell_quote(w);
  }
  return line;
}

/// Runs the program words[0] with the arguments words[1..] in the directory `cwd` (the
/// current one if empty), capturing its stdout and stderr.
inline CliResult run_command(const std::vector<std::string>& words,
                             const std::filesystem::path& cwd = {}) {
  const TempDir capture;
  const std::filesystem::path out = capture / "stdout", err = capture / "stderr";
  std::string cmd =
      command_line(words) + " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  if (!cwd.empty()) cmd = "cd " + shell_quote(cwd.string()) + " && " + cmd;
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out), read_file(err)};
}

/// Runs `adrcsm ARGS...` in the directory `cwd` (the current one if empty).
inline CliResult run_cli(const std::vector<std::string>& args,
                         const std::filesystem::path& cwd = {}) {
  std::vector<std::string> words{ADRCSM_CLI};
  words.insert(words.end(), args.begin(), args.end());
  return run_command(words, cwd);
}

/// Runs `adrcsm ARGS...` as run_cli does, with files limited to `kib` KiB (ulimit -f) and
/// SIGXFSZ ignored: a write past the limit fails with EFBIG, as one to a full disk fails
/// with ENOSPC, and the command sees it as a write error.
inline CliResult run_cli_with_file_limit(const std::vector<std::string>& args, long kib,
                                         const std::filesystem::path& cwd = {}) {
  std::vector<std::string> words{
      "bash", "-c", "trap '' XFSZ; ulimit -f " + std::to_string(kib) + " && exec \"$0\" \"$@\"",
      ADRCSM_CLI};
  words.insert(words.end(), args.begin(), args.end());
  return run_command(words, cwd);
}

}  // namespace adrcsm_test
