// adrcsm report: running the plotting program (gnuplot) as a child process, internal to
// src/report.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace adrcsm::report::detail {

/// The executable `name` in a folder of $PATH, or none.
std::optional<std::filesystem::path> find_on_path(const std::string& name);
/// argv as a shell would need it typed (for messages).
std::string shell_words(const std::vector<std::string>& argv);

struct RunResult {
  std::string failure;  // empty on exit status 0
  std::string errors;   // what the program wrote to stderr
};

/// Runs argv[0] (an absolute path) in folder `cwd` with stdin and stdout on /dev/null,
/// capturing stderr.
RunResult run(const std::vector<std::string>& argv, const std::filesystem::path& cwd);
/// Writes text to path whole; false on any failure.
bool write_file(const std::filesystem::path& path, const std::string& text);

}  // namespace adrcsm::report::detail
