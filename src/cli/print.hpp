// The adrcsm command's printing of what a library entry point returned (run::Outcome).
#pragma once

#include "run/outcome.hpp"

namespace adrcsm::cli {

/// Prints out's warnings on stderr, each as "COMMAND: WARNING_WORDWARNING", then, where it
/// is not ok, its message ("COMMAND: MESSAGE", or the message alone when it names its file),
/// and its output on stdout; returns its exit code.
int print(const char* command, const run::Outcome& out, const char* warning_word = "warning: ");

}  // namespace adrcsm::cli
