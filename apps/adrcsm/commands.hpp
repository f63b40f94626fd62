// The adrcsm command's subcommands, each its options and its action (main.cpp runs the one
// given); the flags and checks they share are in src/cli/flags.hpp.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "cli/flags.hpp"
#include "cli/print.hpp"

namespace adrcsm::cli {

/// A subcommand: its options, and what it does once they are parsed.
struct Command {
  CLI::App* app;
  std::function<int()> action;
};

Command reaching_time_command(CLI::App& app);  // law_commands.cpp
Command band_command(CLI::App& app);           // law_commands.cpp

}  // namespace adrcsm::cli
