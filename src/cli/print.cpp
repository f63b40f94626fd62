// The adrcsm command's printing of an Outcome (print.hpp).
#include "print.hpp"

#include <cstdio>
#include <iostream>

namespace adrcsm::cli {

int print(const char* command, const run::Outcome& out, const char* warning_word) {
  for (const std::string& w : out.warnings)
    std::fprintf(stderr, "%s: %s%s\n", command, warning_word, w.c_str());
  if (!out.ok() && !out.message.empty()) {
    if (out.message_names_file)
      std::fprintf(stderr, "%s\n", out.message.c_str());
    else
      std::fprintf(stderr, "%s: %s\n", command, out.message.c_str());
  }
  std::cout << out.output;
  return out.exit_code();
}

}  // namespace adrcsm::cli
