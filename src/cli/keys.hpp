// adrcsm keys: the scenario key tables of docs/scenarios.md from the descriptors.
#pragma once

#include <string>

namespace adrcsm::cli {

/// Prints the key tables of `section` (all, under ### headings, when null), or the libFuzzer
/// dictionary (`dictionary`), or rewrites the generated tables of the Markdown file `update`
/// whole or not at all. The exit code: 0 done, 1 an output failed, 2 bad input (printed).
int keys(const std::string* section, bool dictionary, const std::string* update);

}  // namespace adrcsm::cli
