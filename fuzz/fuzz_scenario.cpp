// libFuzzer harness: a scenario file's text -> adrcsm::scenario::load.
//
// load() reads files only, so each input is written to a file of a private scratch
// directory and loaded with no overrides. load() documents one exception, ScenarioError
// (src/scenario/scenario.hpp); anything else escaping it, a crash or a sanitizer report is
// a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = adrcsm_fuzz::as_text(data, size);
  if (adrcsm_fuzz::has_toml_whitespace_gap(text)) return -1;  // known finding 2
  const auto file = adrcsm_fuzz::write_scratch("scenario.toml", text);
  try {
    const adrcsm::scenario::Scenario sc = adrcsm::scenario::load(file);
    (void)sc;
  } catch (const adrcsm::scenario::ScenarioError&) {
  }
  return 0;
}
