// The key tables of docs/scenarios.md are exactly what the descriptors generate.
#include "scenario/schema_docs.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "adrcsm/describe.hpp"
#include "adrcsm/observers.hpp"
#include "adrcsm/reaching_laws.hpp"
#include "sim/joint_pair.hpp"
#include "sim/reference.hpp"
#include "support/files.hpp"

#ifndef ADRCSM_DOCS_DIR
#error "ADRCSM_DOCS_DIR must name the docs directory"
#endif

namespace {

using adrcsm::scenario::schema_markdown;
using adrcsm::scenario::schema_sections;

std::string scenarios_md() {
  return adrcsm_test::read_file(std::string(ADRCSM_DOCS_DIR) + "/scenarios.md");
}

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1))
    ++n;
  return n;
}

/// Every key and field name of the Params of every type of a list, with the key first.
template <class... Ts>
std::vector<std::vector<std::string>> names_of(adrcsm::TypeList<Ts...>) {
  std::vector<std::vector<std::string>> out;
  auto one = [&]<class P>(std::type_identity<P>) {
    std::vector<std::string> names{adrcsm::Describe<P>::kKey};
    adrcsm::for_each_field<P>([&](const auto& f) { names.emplace_back(f.name); });
    out.push_back(names);
  };
  (one(std::type_identity<typename Ts::Params>{}), ...);
  return out;
}

TEST(SchemaDocs, EverySectionHasItsMarkersOnce) {
  const std::string doc = scenarios_md();
  ASSERT_FALSE(doc.empty()) << "cannot read " << ADRCSM_DOCS_DIR << "/scenarios.md";
  for (const auto& s : schema_sections()) {
    EXPECT_EQ(count_of(doc, "<!-- adrcsm keys " + s + ": generated, do not edit -->\n"), 1u) << s;
    EXPECT_EQ(count_of(doc, "<!-- end adrcsm keys " + s + " -->\n"), 1u) << s;
  }
}

TEST(SchemaDocs, DocumentTablesAreTheGeneratedOnes) {
  const std::string doc = scenarios_md();
  for (const auto& s : schema_sections()) {
    const std::string begin = "<!-- adrcsm keys " + s + ": generated, do not edit -->\n";
    const std::string end = "<!-- end adrcsm keys " + s + " -->\n";
    const auto b = doc.find(begin);
    ASSERT_NE(b, std::string::npos) << "docs/scenarios.md has no line " << begin;
    const auto from = b + begin.size();
    const auto e = doc.find(end, from);
    ASSERT_NE(e, std::string::npos)
        << "docs/scenarios.md has no line " << end << " after " << begin;
    EXPECT_EQ(doc.substr(from, e - from), schema_markdown(s))
        << "the " << s << " table of docs/scenarios.md is out of date: run "
        << "`build/apps/adrcsm/adrcsm keys --update docs/scenarios.md`";
  }
}

TEST(SchemaDocs, UpdateReplacesEveryTableAndKeepsTheRest) {
  // A document with every section's markers around stale text, and text between them.
  std::string stale = "# title\n";
  std::string fresh = stale;
  for (const auto& s : schema_sections()) {
    const std::string begin = "<!-- adrcsm keys " + s + ": generated, do not edit -->\n";
    const std::string end = "<!-- end adrcsm keys " + s + " -->\n";
    stale += begin + "| old |\n" + end + "prose " + s + "\n";
    fresh += begin + schema_markdown(s) + end + "prose " + s + "\n";
  }
  EXPECT_EQ(adrcsm::scenario::schema_update(stale), fresh);
  EXPECT_EQ(adrcsm::scenario::schema_update(fresh), fresh);
  EXPECT_EQ(adrcsm::scenario::schema_update(scenarios_md()), scenarios_md());
  try {
    (void)adrcsm::scenario::schema_update("# no markers\n");
    FAIL() << "no exception without markers";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "no line <!-- adrcsm keys laws: generated, do not edit -->");
  }
}

TEST(SchemaDocs, EveryLawKeyAndFieldIsInTheLawsTable) {
  const std::string table = schema_markdown("laws");
  const auto laws = names_of(adrcsm::AllLaws<double>{});
  ASSERT_EQ(laws.size(), adrcsm::AllLaws<double>::size);
  for (const auto& names : laws) {
    const std::string row_start = "| `" + names[0] + "` |";
    const auto row = table.find(row_start);
    ASSERT_NE(row, std::string::npos) << "no row for law " << names[0];
    const std::string line = table.substr(row, table.find('\n', row) - row);
    for (std::size_t i = 1; i < names.size(); ++i)
      EXPECT_NE(line.find("`" + names[i] + "` ("), std::string::npos)
          << "law " << names[0] << ": field " << names[i] << " missing from " << line;
  }
}

TEST(SchemaDocs, EveryObserverKeyIsInTheObserversTable) {
  const std::string table = schema_markdown("observers");
  for (const auto& names : names_of(adrcsm::AllObservers<double>{}))
    EXPECT_EQ(count_of(table, "| `" + names[0] + "` |"), 1u) << "observer " << names[0];
}

TEST(SchemaDocs, EveryReferenceSignalIsInTheReferenceTable) {
  const std::string table = schema_markdown("reference");
  for (const auto& names : names_of(adrcsm::sim::AllReferences{}))
    EXPECT_EQ(count_of(table, "| `" + names[0] + "` |"), 1u) << "signal " << names[0];
}

TEST(SchemaDocs, JointPairTableHasARowPerField) {
  const std::string table = schema_markdown("joint-pair");
  std::size_t fields = 0;
  adrcsm::for_each_field<adrcsm::sim::JointPairParams>([&](const auto& f) {
    ++fields;
    EXPECT_EQ(count_of(table, std::string("| `") + f.name + "` |"), 1u) << f.name;
  });
  EXPECT_EQ(fields, 21u);
  EXPECT_EQ(count_of(table, "\n"), fields + 2);  // header, rule, a row per field
}

TEST(SchemaDocs, CellsShowDefaultsChoicesAndEscapedPipes) {
  const std::string controller = schema_markdown("controller");
  EXPECT_NE(controller.find("| `c1` | 1/s | (0, inf) | required |"), std::string::npos)
      << controller;
  EXPECT_NE(controller.find("| `u_max` | unit of u | (0, inf] | inf |"), std::string::npos)
      << controller;
  const std::string laws = schema_markdown("laws");
  EXPECT_NE(laws.find("`form` (\"sinh\" or \"s-cosh\", default \"sinh\")"), std::string::npos)
      << laws;
  // A '|' in a description is escaped so that it does not end the cell.
  EXPECT_NE(laws.find("\\|s\\|^alpha"), std::string::npos) << laws;
}

// fuzz/scenario.dict gives the scenario fuzzer every key it would not guess: each law's,
// observer's and reference signal's type (quoted, as a value) and each of their fields.
TEST(SchemaDocs, FuzzDictionaryHasEveryDescribedKeyAndField) {
  // scripts/fuzz.sh gives libFuzzer fuzz/scenario.dict and schema_dictionary() together.
  const std::string generated = "\n" + adrcsm::scenario::schema_dictionary();
  auto check = [&](const std::vector<std::vector<std::string>>& lists) {
    for (const auto& names : lists) {
      EXPECT_NE(generated.find("\n\"\\\"" + names[0] + "\\\"\"\n"), std::string::npos)
          << "no line \"\\\"" << names[0] << "\\\"\"";
      for (std::size_t i = 1; i < names.size(); ++i)
        EXPECT_NE(generated.find("\n\"" + names[i] + "\"\n"), std::string::npos)
            << "no line \"" << names[i] << "\" (" << names[0] << ")";
    }
  };
  check(names_of(adrcsm::AllLaws<double>{}));
  check(names_of(adrcsm::AllObservers<double>{}));
  check(names_of(adrcsm::sim::AllReferences{}));
  // The hand-written part holds only what no descriptor does, so it never needs a new law's
  // keys; every line of both is a quoted entry or a comment.
  const std::string hand = adrcsm_test::read_file(std::string(ADRCSM_FUZZ_DIR) + "/scenario.dict");
  ASSERT_FALSE(hand.empty()) << "cannot read " << ADRCSM_FUZZ_DIR << "/scenario.dict";
  std::istringstream lines(hand);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    EXPECT_TRUE(line.size() >= 2 && line.front() == '"' && line.back() == '"') << line;
    EXPECT_EQ(generated.find("\n" + line + "\n"), std::string::npos)
        << line << " is generated: drop it from fuzz/scenario.dict";
  }
}

TEST(SchemaDocs, UnknownSectionThrowsNamingTheAllowedOnes) {
  try {
    (void)schema_markdown("law");
    FAIL() << "no exception for an unknown section";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("\"law\""), std::string::npos) << what;
    for (const auto& s : schema_sections()) EXPECT_NE(what.find(s), std::string::npos) << what;
  }
}

}  // namespace
