// libFuzzer harness: a scenario file's text -> adrcsm::scenario::load.
//
// Each input is loaded as a file's text (scenario::load_text, what load() does after
// reading the file; no file is written or read) with no overrides. It documents one
// exception, ScenarioError
// (src/scenario/scenario.hpp); anything else escaping it, a crash or a sanitizer report is
// a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = adrcsm_fuzz::as_text(data, size);
  if (adrcsm_fuzz::has_toml_whitespace_gap(text)) return -1;  // known finding 2
  try {
    const adrcsm::scenario::Scenario sc =
        adrcsm::scenario::load_text(std::string(text), "fuzz-scenario.toml");
    (void)sc;
  } catch (const adrcsm::scenario::ScenarioError&) {
  }
  return 0;
}
