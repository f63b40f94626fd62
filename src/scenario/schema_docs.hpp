// adrcsm scenario files: the key tables of docs/scenarios.md, generated from the
// descriptors (adrcsm/describe.hpp) so that they cannot drift from the code.
//
//   adrcsm keys laws        prints schema_markdown("laws")
//   adrcsm keys --dictionary prints schema_dictionary()
//
//   adrcsm keys --update docs/scenarios.md   rewrites the tables there (schema_update)
//
// The test tests/scenario/schema_docs_test.cpp checks that the text between the markers
// <!-- adrcsm keys SECTION: generated, do not edit --> and <!-- end adrcsm keys SECTION -->
// of docs/scenarios.md is exactly schema_markdown(SECTION).
#pragma once

#include <string>
#include <vector>

namespace adrcsm::scenario {

/// The sections schema_markdown() knows, in document order:
/// "laws", "observers", "controller", "reference", "joint-pair", "sensor", "actuator".
std::vector<std::string> schema_sections();

/// The Markdown table of one section, every line ending in '\n'. laws, observers and
/// reference have a row per type (key, description, keys with defaults, ranges and units);
/// controller and joint-pair a row per field (key, unit, allowed, default, meaning).
/// Defaults are those of a value-initialised parameter struct, written as the shortest text
/// that reads back as the same double. Throws std::invalid_argument naming the allowed
/// sections if section is not one of them.
std::string schema_markdown(const std::string& section);

/// doc with the text between each section's markers replaced by schema_markdown(SECTION):
/// `adrcsm keys --update docs/scenarios.md` writes it back. Throws std::invalid_argument
/// naming the first marker that is missing.
std::string schema_update(const std::string& doc);

/// A libFuzzer dictionary of every described name, one sorted entry a line: each type's
/// key and each choice's text as a quoted TOML string ("\"brl\""), each field's name
/// ("epsilon"). `adrcsm keys --dictionary` prints it; scripts/fuzz.sh adds it to the
/// hand-written dictionaries of fuzz/ (TOML syntax, table names, undescribed keys).
std::string schema_dictionary();

}  // namespace adrcsm::scenario
