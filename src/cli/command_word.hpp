// The adrcsm command's first word, before CLI11 parses it.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>

namespace adrcsm::cli {

/// `adrcsm help [COMMAND]` prints the help of the command or of them all (exit 0); a word
/// that names no subcommand of `app` is refused with the nearest one suggested (exit 2),
/// where CLI11 would say "A subcommand is required"; no word at all lists the commands.
/// nullopt: parse as usual.
std::optional<int> command_word(CLI::App& app, int argc, char** argv);

}  // namespace adrcsm::cli
