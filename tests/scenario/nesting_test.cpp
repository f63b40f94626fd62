// How deep a scenario may nest: the scanner of src/scenario/nesting.hpp against the depth of
// the tree toml++ parses from the same text, the limit at every entry point of the text
// (a file, a --set key, a --set value), and --set keys read as TOML reads dotted keys.
#include "scenario/nesting.hpp"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "scenario/overrides.hpp"
#include "scenario/scenario.hpp"
#include "support/files.hpp"
#include "support/scenarios.hpp"
#include "support/temp_dir.hpp"

namespace adrcsm::scenario {
namespace {

using adrcsm_test::TempDir;

// The depth the scanner finds in `text`: the smallest base it refuses is 65 - depth
// (nesting_problem refuses iff base + depth > kMaxNesting), found with the public call alone.
std::size_t scanned_depth(const std::string& text) {
  for (std::size_t base = 0; base <= kMaxNesting + 1; ++base)
    if (nesting_problem(text, base)) return kMaxNesting + 1 - base;
  return 0;
}

// The depth of a parsed tree: a table or array is one more than its deepest child, a value
// 0 (so a root table with values only is 1, and the text's depth is one less).
std::size_t tree_depth(const toml::node& n) {
  std::size_t deepest = 0;
  if (const auto* t = n.as_table())
    for (const auto& [k, v] : *t) deepest = std::max(deepest, tree_depth(v));
  else if (const auto* a = n.as_array())
    for (const auto& v : *a) deepest = std::max(deepest, tree_depth(v));
  else
    return 0;
  return deepest + 1;
}

// A random TOML document: table headers of several parts, dotted keys, inline tables with
// dotted keys, arrays spread over lines with comments, and strings and comments full of
// the characters that nest ([ { . ] }) that must not count. Every key is unique.
class RandomToml {
 public:
  explicit RandomToml(unsigned seed) : rng_(seed) {}
  std::string document() {
    std::string out = "# a comment with [brackets.and.dots] {x = [1]}\n";
    const int tables = pick(0, 3);
    out += lines(pick(0, 2));
    for (int t = 0; t < tables; ++t) {
      out += "[" + dotted(pick(1, 12)) + "]  # [a.b.c]\n";
      out += lines(pick(0, 3));
    }
    return out;
  }

 private:
  int pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  std::string name() {
    static const std::vector<std::string> quoted = {"\"q.[x]\"", "'l.{y}'", "\"e\\\"[\""};
    ++count_;
    if (pick(0, 4) == 0)
      return quoted[count_ % quoted.size()].substr(0, 2) + std::to_string(count_) +
             quoted[count_ % quoted.size()].substr(2);
    return "k" + std::to_string(count_);
  }
  std::string dotted(int parts) {
    std::string k = name();
    for (int i = 1; i < parts; ++i) k += (pick(0, 1) ? " . " : ".") + name();
    return k;
  }
  std::string scalar() {
    switch (pick(0, 5)) {
      case 0:
        return "1.5e3";
      case 1:
        return "\"a [string] {with} .dots.\"";
      case 2:
        return "'''multi\n[line] { literal\n'''";
      case 3:
        return "\"\"\"multi\n[basic] \\\"\"\" {\n\"\"\"";
      case 4:
        return "2026-12-20T16:54:32Z";
      default:
        return "true";
    }
  }
  std::string value(int depth) {
    if (depth == 0) return scalar();
    if (pick(0, 1) == 0) {  // an array, maybe over lines with comments
      const bool lines = pick(0, 1);
      std::string out = "[";
      const int n = pick(1, 3);
      for (int i = 0; i < n; ++i) {
        if (lines) out += "  # ] } [\n  ";
        out += value(i == 0 ? depth - 1 : pick(0, depth - 1)) + ", ";
      }
      return out + (lines ? "\n]" : "]");
    }
    // An inline table whose first key carries the depth: parts - 1 tables and a value.
    const int parts = pick(1, std::max(1, depth));
    std::string out = "{ " + dotted(parts) + " = " + value(depth - parts);
    if (pick(0, 1)) out += ", " + name() + " = " + scalar();
    return out + " }";
  }
  std::string lines(int n) {
    std::string out;
    for (int i = 0; i < n; ++i) {
      const int parts = pick(1, 6);
      out += dotted(parts) + " = " + value(pick(0, 12)) + "  # x = [[\n";
    }
    return out;
  }
  std::mt19937 rng_;
  int count_ = 0;
};

// The scanner's depth is the parsed tree's, for 400 random documents (depth 1 to 20 and more:
// the scanner's definition for every construct but arrays of tables, tested below).
TEST(Nesting, TheScannersDepthIsTheParsedTreesDepth) {
  std::size_t deepest = 0;
  for (unsigned seed = 1; seed <= 400; ++seed) {
    const std::string text = RandomToml(seed).document();
    toml::table t;
    try {
      t = toml::parse(text);
    } catch (const toml::parse_error& e) {
      FAIL() << "seed " << seed << ": the generator wrote no TOML: " << e.description() << "\n"
             << text;
    }
    ASSERT_EQ(scanned_depth(text), tree_depth(t) - 1) << "seed " << seed << "\n" << text;
    deepest = std::max(deepest, scanned_depth(text));
  }
  EXPECT_GE(deepest, 20u);  // the documents reach deep
}

// An array of tables is the scanner's one approximation: [[a.b]] is 2 deep to it, 3 in the
// tree (b's element table). The tree is never more than twice the limit deep.
TEST(Nesting, AnArrayOfTablesCountsItsPartsOnly) {
  const std::string text = "[[a.b]]\nx = 1\n[[a.b]]\nx = 2\n";
  EXPECT_EQ(scanned_depth(text), 2u);
  EXPECT_EQ(tree_depth(toml::parse(text)) - 1, 3u);
}

std::string header(std::size_t parts) {
  std::string h = "[a";
  for (std::size_t i = 1; i < parts; ++i) h += ".a";
  return h + "]\n";
}

// 64 levels are read; 65 are refused at their line, by header, dotted key, inline table or
// array, whatever the characters strings and comments hold.
TEST(Nesting, SixtyFourLevelsAreReadAndSixtyFiveRefusedAtTheirLine) {
  EXPECT_FALSE(nesting_problem(header(64)));
  EXPECT_EQ(nesting_problem("x = 1\n\n" + header(65)).value().line, 3u);
  EXPECT_FALSE(nesting_problem(header(63) + "k.x = 1\n"));
  EXPECT_EQ(nesting_problem(header(63) + "k.y.x = 1\n").value().line, 2u);
  const std::string arrays = std::string(64, '[') + std::string(64, ']');
  EXPECT_FALSE(nesting_problem("x = " + arrays));
  EXPECT_EQ(nesting_problem("#\nx = [" + arrays + "]").value().line, 2u);
  EXPECT_FALSE(nesting_problem(header(63) + "x = { y = 1 }\n"));
  EXPECT_EQ(nesting_problem(header(63) + "x = { y = {} }\n").value().line, 2u);
  EXPECT_FALSE(nesting_problem(header(63) + "x = 1\n"));
  // Not nesting: brackets in strings, multi-line strings and comments.
  const std::string deep_text = std::string(200, '[') + std::string(200, '{') + ".....";
  EXPECT_FALSE(nesting_problem("x = \"" + deep_text + "\"\n# " + deep_text + "\ny = '''\n" +
                               deep_text + "\n'''\nz = \"\"\"\\\"\"\"" + deep_text + "\"\"\"\n[\"" +
                               deep_text + "\"]\n"));
  EXPECT_EQ(nesting_problem("x = \"\"\"\n\n\"\"\"\n" + header(65)).value().line, 4u);
  // A byte order mark before a header is skipped, as toml++ skips it: the header is read.
  EXPECT_EQ(nesting_problem("\xEF\xBB\xBF" + header(65)).value().line, 1u);
  EXPECT_FALSE(nesting_problem("\xEF\xBB\xBF" + header(64)));
  EXPECT_EQ(nesting_problem("\xEF\xBB\xBF" + header(63) + "a.b.c = 1\n").value().line, 2u);
  // The limit's own depth is reported: the scan stops there, however deep the text goes.
  EXPECT_EQ(nesting_problem(header(100000)).value().depth, kMaxNesting + 1);
}

// A file nested deeper than the limit is one error at its line, before toml++ parses it:
// a 62 KB header of 31,000 parts, which overflowed the parser's stack, among them.
TEST(Nesting, ADeepFileIsAnErrorAtItsLine) {
  TempDir dir;
  const std::string good = adrcsm_test::nominal_pair("deep", "a deep file");
  const std::string message =
      ": nested more than 64 levels deep; allowed: at most 64 levels of tables and arrays (each "
      "part of a dotted key or header is one)";
  const int lines = static_cast<int>(std::count(good.begin(), good.end(), '\n'));
  for (const std::size_t parts : {65ul, 3000ul, 31000ul}) {
    const auto file = dir.write("deep.toml", good + header(parts));
    try {
      (void)load(file);
      ADD_FAILURE() << parts << " parts loaded";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(std::string(e.what()), file.string() + ":" + std::to_string(lines + 1) + message);
    }
  }
  const std::string arrays = std::string(40000, '[') + std::string(40000, ']');
  const auto file = dir.write("arrays.toml", good + "x = " + arrays + "\n");
  EXPECT_THROW((void)load(file), ScenarioError);
}

std::string override_error(const std::string& text, const std::string& arg) {
  toml::table root = toml::parse(text);
  try {
    apply_override(root, arg);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::string dotted_key(std::size_t parts) {
  std::string k = "a";
  for (std::size_t i = 1; i < parts; ++i) k += ".a";
  return k;
}

// A --set key of more than 64 parts is refused before a table is made; its value may nest
// as deep as the key leaves room for.
TEST(Nesting, ASetKeyAndItsValueShareTheLimit) {
  EXPECT_EQ(override_error("", dotted_key(64) + "=1"), "");
  EXPECT_EQ(
      override_error("", dotted_key(65) + "=1"),
      "--set " + dotted_key(65) + "=1: the key has more than 64 dotted parts; allowed: at most 64");
  EXPECT_EQ(override_error("", dotted_key(60) + "=" + std::string(5, '[') + std::string(5, ']')),
            "");
  const std::string arg = dotted_key(60) + "=" + std::string(6, '[') + std::string(6, ']');
  EXPECT_EQ(override_error("", arg),
            "--set " + arg +
                ": nested more than 64 levels deep; allowed: at most 64 levels of tables and "
                "arrays (each part of a dotted key or header is one)");
  // 40,000 parts, which took 54 s and 3 GB: refused at once, the echo shortened.
  const std::string huge = override_error("", dotted_key(40000) + "=1");
  EXPECT_LT(huge.size(), 600u) << huge.substr(0, 600);
  EXPECT_NE(huge.find("...[80002 bytes]..."), std::string::npos) << huge.substr(0, 600);
}

// The tables a --set creates all name the argument as their source, from one parse.
TEST(Nesting, TheTablesASetCreatesNameTheArgument) {
  toml::table root;
  apply_override(root, "x.y.z=1");
  const toml::node* y = root.at_path("x.y").node();
  ASSERT_NE(y, nullptr);
  ASSERT_TRUE(y->source().path);
  EXPECT_EQ(*y->source().path, "--set x.y.z=1");
  EXPECT_EQ(root.at_path("x").node()->source().path, y->source().path);  // one copy
}

// --set keys are read as TOML reads a dotted key: quoted parts unquoted (a dot or a bracket
// inside them is theirs), spaces around the dots dropped.
TEST(Nesting, QuotedKeysInASetAreUnquoted) {
  TempDir dir;
  const std::string text = adrcsm_test::nominal_pair("quoted", "quoted keys");
  const auto file = dir.write("quoted.toml", text);
  const double c1 = load(file, {"controller.\"BRL\".c1=5"}).controllers.at(0).params.c1;
  EXPECT_EQ(c1, 5.0);
  EXPECT_EQ(load(file, {"controller.'BRL' . c1 = 6"}).controllers.at(0).params.c1, 6.0);
  EXPECT_EQ(load(file, {"\"simulation\".duration=2"}).simulation.duration, 2.0);
  toml::table root;
  apply_override(root, R"(a."b.c"."d[0]"='x=y')");
  EXPECT_EQ(root["a"]["b.c"]["d[0]"].value<std::string>(), "x=y");
  EXPECT_EQ(override_error(text, "controller.\"BR.L\".c1=5"),
            "--set controller.\"BR.L\".c1=5: no controller named \"BR.L\"; the scenario has: "
            "BRL, RESO");
  // A key part is one quoted string: no multi-line string, nothing after it.
  for (const std::string part : {"\'\'\'dur\'\'\'", "\"\"\"d\"\"\"", "\"dur\" # c"})
    EXPECT_EQ(
        override_error(text, "simulation." + part + "=5"),
        "--set simulation." + part + "=5: " + part + ": expected a key part or one quoted string");
  EXPECT_EQ(override_error(text, "simulation.\"dur\"x.y=5"),
            "--set simulation.\"dur\"x.y=5: \"dur\"x: expected a key part or one quoted string");
}

// An error that echoes a long key keeps its first 240 and last 60 bytes around the length.
TEST(Nesting, ALongKeyIsShownShortened) {
  const std::string key(4'000'000, 'k');
  const std::string e = one_line("--set " + key + "=1: unknown key");
  EXPECT_EQ(e, "--set " + std::string(240, 'k') + "...[4000003 bytes]..." + std::string(57, 'k') +
                   "=1: unknown key");
  // A cut never splits a UTF-8 character: after "x", each 'é' (two bytes) starts at an odd
  // byte, so the head ends one byte short of 240.
  std::string accents;
  for (int i = 0; i < 1000; ++i) accents += "\xC3\xA9";
  EXPECT_EQ(shortened("x" + accents),
            "x" + accents.substr(0, 238) + "...[2001 bytes]..." + accents.substr(0, 60));
  EXPECT_EQ(shortened(std::string(1024, 'x')), std::string(1024, 'x'));
  // A run of continuation bytes alone has no character boundary: cut at its own bytes, never
  // before the run (the message was doubled).
  const std::string bytes(1100, '\x80');
  EXPECT_EQ(shortened("ab " + bytes),
            "ab " + bytes.substr(0, 240) + "...[1100 bytes]..." + bytes.substr(0, 60));
}

// The fuzzers start from seeds of each deep shape, and the seeds reach the limit through the
// harnesses' own calls (fuzz_scenario: load_text; fuzz_overrides: apply_override), within
// scripts/fuzz.sh's -max_len of 8192 bytes: a mutation of them explores the limit's edge.
TEST(Nesting, TheFuzzSeedsReachTheLimitThroughTheHarnessesCalls) {
  const std::filesystem::path fuzz = ADRCSM_FUZZ_DIR;
  const std::string message = "nested more than 64 levels deep";
  for (const char* name : {"nesting-deep-header.toml", "nesting-bom-deep-header.toml",
                           "nesting-deep-arrays.toml", "nesting-deep-inline.toml"}) {
    SCOPED_TRACE(name);
    const std::string text = adrcsm_test::read_file(fuzz / "corpus" / "scenario" / name);
    ASSERT_FALSE(text.empty());
    EXPECT_LE(text.size(), 8192u);
    try {
      (void)load_text(text, "fuzz-scenario.toml");
      ADD_FAILURE() << "loaded";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  const std::string pair = adrcsm_test::nominal_pair("fuzz", "the harness's two controllers");
  for (const char* name : {"nesting-deep-set-key.txt", "nesting-deep-set-value.txt"}) {
    SCOPED_TRACE(name);
    const std::string text = adrcsm_test::read_file(fuzz / "corpus" / "overrides" / name);
    EXPECT_LE(text.size(), 8192u);
    const std::string first = text.substr(6, text.find('\n') - 6);  // after "--set "
    const std::string e = override_error(pair, first);
    EXPECT_TRUE(e.find(message) != std::string::npos ||
                e.find("more than 64 dotted parts") != std::string::npos)
        << e;
  }
  const std::string quoted =
      adrcsm_test::read_file(fuzz / "corpus" / "overrides" / "quoted-key.txt");
  EXPECT_EQ(override_error(pair, quoted.substr(6, quoted.find('\n') - 6)), "");
}

}  // namespace
}  // namespace adrcsm::scenario
