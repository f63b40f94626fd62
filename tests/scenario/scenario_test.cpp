// Scenario files: every bad input is reported as one line FILE:LINE: KEY: message that
// names the allowed values; valid files get their documented defaults.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "scenario/factories.hpp"
#include "support/scenarios.hpp"
#include "support/temp_dir.hpp"
#include "support/type_lists.hpp"

namespace adrcsm::scenario {
namespace {

namespace fs = std::filesystem;
using adrcsm_test::kReachingPair;
using adrcsm_test::TempDir;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The 1-based line of `text` that contains `marker` (the first one); 0 if none.
int line_of(const std::string& text, const std::string& marker) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(marker) != std::string::npos) return n;
  return 0;
}

// A valid scenario (two controllers on the nominal plant); tests replace or add single lines.
const std::string kGood = adrcsm_test::nominal_pair("good", "a valid scenario");

// kGood with the first line containing `from` replaced by `to` (which may hold newlines).
std::string replace_line(std::string text, const std::string& from, const std::string& to) {
  const int n = line_of(text, from);
  if (n == 0) throw std::logic_error("no line with " + from);
  std::size_t begin = 0;
  for (int i = 1; i < n; ++i) begin = text.find('\n', begin) + 1;
  const std::size_t end = text.find('\n', begin);
  return text.replace(begin, end - begin, to);
}

// The error text load() throws for `text`, or nullopt if it loads.
struct Outcome {
  std::optional<std::string> error;
  fs::path file;
};
Outcome load_error(const TempDir& dir, const std::string& text,
                   const std::vector<std::string>& overrides = {}) {
  Outcome out;
  out.file = dir.write("scenario.toml", text);
  try {
    load(out.file, overrides);
  } catch (const ScenarioError& e) {
    out.error = e.what();
  }
  return out;
}

// Asserts the error is the single line "FILE:LINE: KEY: ..." and returns the message part.
std::string expect_error_at(const Outcome& o, int line, const std::string& key) {
  EXPECT_TRUE(o.error.has_value()) << "expected an error at line " << line << " for " << key;
  if (!o.error) return "";
  const std::string& e = *o.error;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  // A key past 1024 characters is shown shortened (one_line), as every error shows it.
  const std::string prefix =
      shortened(o.file.string() + ":" + std::to_string(line) + ": " + key + ": ");
  EXPECT_EQ(e.rfind(prefix, 0), 0u) << "error: " << e << "\nexpected prefix: " << prefix;
  return e.size() >= prefix.size() ? e.substr(prefix.size()) : e;
}

// kGood on an expression plant defined by `plant_lines`.
std::string expression_plant(const std::string& plant_lines) {
  return replace_line(kGood, "model = \"paper-nominal\"", "model = \"expression\"\n" + plant_lines);
}

// --- One fault, one error line ----------------------------------------------------------------
//
// Each case is a scenario with one fault, which load() reports as the single line
// "FILE:LINE: KEY: MESSAGE", LINE the first line of the text that holds `at`. A case is named
// Suite_Name after the TEST(ScenarioSuite, Name) it was before the cases became parameters.

// load()'s MESSAGE for `text`, once the error is checked to be that line.
std::string message_at(const std::string& text, const std::string& at, const std::string& key) {
  TempDir dir;
  return expect_error_at(load_error(dir, text), line_of(text, at), key);
}

// A case's test name: its `name`.
template <class Case>
std::string case_name(const ::testing::TestParamInfo<Case>& c) {
  return c.param.name;
}

// A fault whose MESSAGE is known exactly.
struct ExactError {
  std::string name, text, at, key, message;
};
void PrintTo(const ExactError& c, std::ostream* os) { *os << c.name; }

std::vector<ExactError> exact_errors() {
  return {
      // Sampled laws, the band study and targets
      {"SampledSafe_MustBeABoolean",
       replace_line(kGood, "epsilon = 100",
                    "law = { type = \"crl\", epsilon = 100, sampled_safe = 1 }"),
       "sampled_safe", "controller[0].law.sampled_safe", "expected true or false, got an integer"},
      {"BandStudy_SampleTimesMustBePositive", kGood + "\n[band_study]\nsample_times = [1e-3, 0]\n",
       "sample_times", "band_study.sample_times",
       "expected an array of 1 to 64 sample times in (0, inf) [s]"},
      {"Target_NamesAnExistingController",
       kGood + "\n[[target]]\nmetric = \"tv_u\"\ncontroller = \"BRLL\"\nreference = \"RESO\"\n"
               "at_most = 2\n",
       "controller = \"BRLL\"", "target[0].controller",
       "\"BRLL\" is not one of \"BRL\", \"RESO\" (did you mean \"BRL\"?)"},
      // Types and missing keys
      {"Type_StringWhereANumberIsExpectedNamesTheRange",
       replace_line(kGood, "duration", "duration = \"10\""), "duration", "simulation.duration",
       "expected a number in (0, inf), got a string"},
      {"Type_FloatWhereAnIntegerIsExpectedNamesTheRange",
       replace_line(kGood, "sample_time", "sample_time = 1e-3\nsubsteps = 2.5"), "substeps",
       "simulation.substeps", "expected an integer in [1, 10000], got a float"},
      {"Missing_DurationIsReportedAtTheSimulationTable", replace_line(kGood, "duration", ""),
       "[simulation]", "simulation.duration", "missing; required, a number in (0, inf)"},
      {"Missing_PlantModelListsTheModels", replace_line(kGood, "model", "b = 1"), "[plant]",
       "plant.model",
       "missing; required, one of " + adrcsm_test::keys_text(sim::AllPlants{}, "\"")},
      {"Missing_LawTypeListsTheLaws",
       replace_line(kGood, "epsilon = 100", "law = { epsilon = 100 }"), "law = { epsilon",
       "controller[0].law.type",
       "missing; required, one of " + adrcsm_test::keys_text(AllLaws<double>{}, "\"")},
      {"Missing_ObserverBandwidthIsRequired",
       replace_line(kGood, "omega0 = 10", "observer = { type = \"reso\", method = \"zoh\" }"),
       "observer =", "controller[1].observer.omega0", "missing; required, a number in (0, inf)"},
      // Sample time and duration
      {"SampleTime_DurationShorterThanOneSampleIsRejected",
       replace_line(kGood, "duration", "duration = 1e-4"), "duration", "simulation.duration",
       "shorter than one sample_time"},
      // Laws and observers
      {"Law_AlphaOutsideTheUnitIntervalIsRejected",
       replace_line(kGood, "epsilon = 100", "law = { type = \"prl\", epsilon = 5, alpha = 1.5 }"),
       "alpha", "controller[0].law.alpha", "1.5 is outside the allowed range (0, 1)"},
      {"Law_NegativeEpsilonIsRejected",
       replace_line(kGood, "epsilon = 30", "law = { type = \"brl\", epsilon = -1, a = 0.5 }"),
       "epsilon = -1", "controller[1].law.epsilon", "-1 is outside the allowed range (0, inf)"},
      {"Law_UnknownTypeSuggestsTheNearest",
       replace_line(kGood, "epsilon = 100", "law = { type = \"sprll\", epsilon = 5 }"), "sprll",
       "controller[0].law.type",
       "\"sprll\" is not one of " + adrcsm_test::keys_text(AllLaws<double>{}, "\"") +
           " (did you mean \"sprl\"?)"},
      {"Observer_UnknownTypeSuggestsTheNearest",
       replace_line(kGood, "omega0 = 10", "observer = { type = \"lesso\", omega0 = 10 }"), "lesso",
       "controller[1].observer.type",
       "\"lesso\" is not one of " + adrcsm_test::keys_text(AllObservers<double>{}, "\"") +
           " (did you mean \"leso\"?)"},
      {"Controller_NameWithADotIsRejectedBecauseSetKeysSplitOnDots",
       replace_line(kGood, "name = \"RESO\"", "name = \"RE.SO\""), "RE.SO", "controller[1].name",
       "\"RE.SO\" is not allowed; start with a letter or digit, then use letters, digits, '_' or "
       "'-'"},
      // Expression plants
      {"ExpressionPlant_MissingHIsRequired", expression_plant("g = \"0\""), "[plant]", "plant.h",
       "missing; required, a string"},
      // Metrics
      {"Metrics_ReversedWindowIsRejected", kGood + "\n[metrics]\nwindow = [0.9, 0.2]\n",
       "window =", "metrics.window", "expected [start, end] with end > start"},
      {"Metrics_SteadyWindowLongerThanTheRunIsRejected",
       kGood + "\n[metrics]\nsteady_window = 3.0\n", "steady_window", "metrics.steady_window",
       "3 is longer than simulation.duration = 1"},
      {"Metrics_NegativeBandIsRejected", kGood + "\n[metrics]\nband = -1\n",
       "band =", "metrics.band", "-1 is outside the allowed range (0, inf)"},
      {"Metrics_BandGivenAsTextNamesItsUnit", kGood + "\n[metrics]\nband = \"2 %\"\n",
       "band =", "metrics.band", "expected a number in (0, inf) [output units], got a string"},
      {"Metrics_ZeroBandRelativeIsRejected", kGood + "\n[metrics]\nband_relative = 0\n",
       "band_relative", "metrics.band_relative", "0 is outside the allowed range (0, inf)"},
      {"Metrics_BandAndBandRelativeTogetherAreRejected",
       kGood + "\n[metrics]\nband = 1e-3\nband_relative = 0.05\n", "band_relative",
       "metrics.band_relative",
       "give either band (absolute) or band_relative (a fraction of the reference's "
       "peak-to-peak), not both"},
      // Figures
      {"Plot_EmptyUnitIsRejected", kGood + "\n[plot]\noutput_unit = \" \"\n", "output_unit",
       "plot.output_unit", "expected a non-empty string (the unit's name on the axes)"},
      {"Plot_UnitMustBeAString", kGood + "\n[plot]\ntime_unit = 1\n", "time_unit", "plot.time_unit",
       "expected a string, got an integer"},
  };
}

class ScenarioFault : public ::testing::TestWithParam<ExactError> {};

TEST_P(ScenarioFault, IsReportedWithItsMessage) {
  const ExactError& c = GetParam();
  EXPECT_EQ(message_at(c.text, c.at, c.key), c.message);
}

INSTANTIATE_TEST_SUITE_P(OneFault, ScenarioFault, ::testing::ValuesIn(exact_errors()),
                         case_name<ExactError>);

// A fault whose MESSAGE holds `parts` and, if `starts` is not empty, starts with it.
struct PartialError {
  std::string name, text, at, key;
  std::vector<std::string> parts;
  std::string starts = "";
};
void PrintTo(const PartialError& c, std::ostream* os) { *os << c.name; }

std::vector<PartialError> partial_errors() {
  return {
      // Unknown keys
      {"UnknownKey_AtTopLevelIsReportedWithItsLineAndTheAllowedKeys",
       replace_line(kGood, "description", "descripton = \"x\""),
       "descripton",
       "descripton",
       {"unknown key", "did you mean \"description\"", "simulation", "plant", "reference",
        "controller", "metrics"}},
      {"UnknownKey_InSimulationSuggestsTheNearestKey",
       replace_line(kGood, "sample_time", "sample_time = 1e-3\nsubstep = 2"),
       "substep =",
       "simulation.substep",
       {"did you mean \"substeps\"",
        "allowed here: duration, mode, sample_time, seed, state_bound, substeps"}},
      {"UnknownKey_InThePlantSuggestsX0EvenWhereNoX0IsGiven",
       replace_line(kGood, "model", "model = \"paper-nominal\"\nx_0 = [0.0, 0.0]"),
       "x_0",
       "plant.x_0",
       {"did you mean \"x0\"", "allowed here: b, model, parameters, x0"}},
      {"Reference_FrequencyAndOmegaTogetherAreRefused",
       replace_line(kGood, "signal", "signal = \"sine\"\nomega = 2.0\nfrequency = 0.5"),
       "frequency",
       "reference.frequency",
       {"give omega [rad/s] or frequency [Hz], not both"}},
      {"UnknownKey_InAControllerNamesTheControllerIndex",
       replace_line(kGood, "c1 = 10", "c1 = 10\numax = 5"),
       "umax",
       "controller[1].umax",
       {"did you mean \"u_max\"", "b0, bandwidth, c1, law, name, observer, u_max"}},
      {"UnknownKey_AnAbbreviationSuggestsTheOneKeyItBegins",
       replace_line(kGood, "epsilon = 100", "law = { type = \"brl\", eps = 100, a = 0.5 }"),
       "eps",
       "controller[0].law.eps",
       {"did you mean \"epsilon\""}},
      {"UnknownKey_AnAbbreviationWinsOverAShortKeyNearInEdits",
       replace_line(kGood, "epsilon = 100",
                    "law = { type = \"erl\", eps = 100, alpha = 0.5, beta = 2.0, p = 1.0 }"),
       "eps",
       "controller[0].law.eps",
       {"did you mean \"epsilon\""}},
      {"UnknownKey_InTheMetricsSuggestsWindowEvenWhereNoWindowIsGiven",
       replace_line(kGood, "signal", "signal = \"sine\"\n\n[metrics]\nwindw = [0.0, 1.0]"),
       "windw",
       "metrics.windw",
       {"did you mean \"window\"", "steady_window, window"}},
      {"UnknownKey_InsideAnInlineLawTableSuggestsTheParameter",
       replace_line(kGood, "epsilon = 100", "law = { type = \"brl\", epsilno = 100, a = 0.5 }"),
       "epsilno",
       "controller[0].law.epsilno",
       {"did you mean \"epsilon\"",
        "a, discretization, epsilon, kappa, layer, sampled_safe, type"}},
      // Laws and observers
      {"Observer_UnknownDiscretisationListsBoth",
       replace_line(kGood, "omega0 = 10",
                    "observer = { type = \"reso\", omega0 = 10, method = \"rk4\" }"),
       "rk4",
       "controller[1].observer.method",
       {"one of \"euler\", \"zoh\""}},
      // Expression plants and references
      {"ExpressionPlant_UnknownVariableNamesTheTokenAndTheKnownNames",
       expression_plant("h = \"sin(x1) + x3\""),
       "h = ",
       "plant.h",
       {"\"x3\"", "known names: x1, x2, t"},
       "expression h = \"sin(x1) + x3\": "},
      {"ExpressionPlant_InputInHIsExplained",
       expression_plant("h = \"x1 + u\""),
       "h = ",
       "plant.h",
       {"u may not appear in h"}},
      {"ExpressionReference_BadXdNamesTheExpression",
       replace_line(kGood, "signal = \"sine\"", "signal = \"expression\"\nxd = \"sin(q)\""),
       "xd = ",
       "reference.xd",
       {"\"q\""},
       "expression xd = \"sin(q)\": "},
      {"ExpressionPlant_GDotMayUseTheInput",
       expression_plant("g = \"x1\"\ng_dot = \"q\"\nh = \"x1\""),
       "g_dot",
       "plant.g_dot",
       {"known names: x1, x2, t, u"}},
      // [reaching] scenarios
      {"Reaching_BadLawParameterNamesItsIndex",
       replace_line(kReachingPair, "alpha = 0.25",
                    "  { name = \"PRL\", type = \"prl\", alhpa = 0.25 },"),
       "alhpa",
       "reaching.laws[1].alhpa",
       {"did you mean \"alpha\""}},
      {"Reaching_SimulationTablesAreNotAllowedBesideIt",
       kReachingPair + "\n[simulation]\nduration = 1\n",
       "[simulation]",
       "simulation",
       {"unknown key"}},
  };
}

class ScenarioFaultParts : public ::testing::TestWithParam<PartialError> {};

TEST_P(ScenarioFaultParts, IsReportedWithTheParts) {
  const PartialError& c = GetParam();
  const std::string msg = message_at(c.text, c.at, c.key);
  if (!c.starts.empty()) {
    EXPECT_EQ(msg.rfind(c.starts, 0), 0u) << msg;
  }
  for (const std::string& part : c.parts)
    EXPECT_NE(msg.find(part), std::string::npos) << part << " not in: " << msg;
}

INSTANTIATE_TEST_SUITE_P(OneFault, ScenarioFaultParts, ::testing::ValuesIn(partial_errors()),
                         case_name<PartialError>);

// --- Unknown keys ---------------------------------------------------------------------------

TEST(ScenarioUnknownKey, FarFromEveryNameGetsNoSuggestion) {
  const std::string text = replace_line(kGood, "sample_time", "sample_time = 1e-3\nxyzzyplugh = 1");
  const std::string msg = message_at(text, "xyzzyplugh", "simulation.xyzzyplugh");
  EXPECT_EQ(msg.find("did you mean"), std::string::npos) << msg;
}

// --- Missing keys -----------------------------------------------------------------------------

TEST(ScenarioMissing, ControllerC1IsReportedAtItsTable) {
  TempDir dir;
  const std::string text = replace_line(kGood, "c1 = 10", "");
  // The second [[controller]] header.
  const int header = line_of(text, "name = \"RESO\"") - 1;
  const std::string msg = expect_error_at(load_error(dir, text), header, "controller[1].c1");
  EXPECT_EQ(msg, "missing; required, a number in (0, inf)");
}

TEST(ScenarioMissing, NoControllerAtAll) {
  TempDir dir;
  const std::string text = kGood.substr(0, kGood.find("[[controller]]"));
  const Outcome o = load_error(dir, text);
  ASSERT_TRUE(o.error);
  EXPECT_NE(o.error->find(": controller: expected one or more [[controller]] tables"),
            std::string::npos)
      << *o.error;
}

// --- Every error of a file ---------------------------------------------------------------------
//
// A file's errors are reported together, one a line, in the order of the file's tables, so
// that the first line is the error a single-fault file gives.

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(ScenarioErrors, TypoOfARequiredKeyIsReportedAtItsLineBeforeTheMissingKey) {
  TempDir dir;
  const std::string text = replace_line(kGood, "sample_time", "sampel_time = 1e-3");
  const Outcome o = load_error(dir, text);
  ASSERT_TRUE(o.error);
  const std::string f = o.file.string();
  EXPECT_EQ(lines(*o.error),
            (std::vector<std::string>{
                f + ":" + std::to_string(line_of(text, "sampel_time")) +
                    ": simulation.sampel_time: unknown key (did you mean \"sample_time\"?); "
                    "allowed here: duration, mode, sample_time, seed, state_bound, substeps",
                f + ":" + std::to_string(line_of(text, "[simulation]")) +
                    ": simulation.sample_time: missing; required, a number in (0, inf)"}));
}

TEST(ScenarioErrors, TypoOfAnObserverKeyIsReportedBeforeTheMissingKey) {
  TempDir dir;
  const std::string text =
      replace_line(kGood, "omega0 = 10", "observer = { type = \"reso\", omega = 10 }");
  const Outcome o = load_error(dir, text);
  ASSERT_TRUE(o.error);
  const std::string at = o.file.string() + ":" + std::to_string(line_of(text, "omega = 10"));
  EXPECT_EQ(lines(*o.error),
            (std::vector<std::string>{
                at + ": controller[1].observer.omega: unknown key (did you mean \"omega0\"?); "
                     "allowed here: e3_hat0, method, omega0, type",
                at + ": controller[1].observer.omega0: missing; required, a number in (0, inf)"}));
}

TEST(ScenarioErrors, EveryFaultOfAFileIsOneLineInTheOrderOfTheFile) {
  TempDir dir;
  std::string text = replace_line(kGood, "duration", "duration = \"10\"");
  text = replace_line(text, "epsilon = 100", "law = { type = \"brl\", epsilon = -1, a = 0.5 }");
  text = replace_line(text, "c1 = 10", "c1 = 10\numax = 5");
  const Outcome o = load_error(dir, text);
  ASSERT_TRUE(o.error);
  const std::string f = o.file.string() + ":";
  const std::vector<std::string> got = lines(*o.error);
  ASSERT_EQ(got.size(), 3u) << *o.error;
  EXPECT_EQ(got[0], f + std::to_string(line_of(text, "duration")) +
                        ": simulation.duration: expected a number in (0, inf), got a string");
  EXPECT_EQ(got[1], f + std::to_string(line_of(text, "epsilon = -1")) +
                        ": controller[0].law.epsilon: -1 is outside the allowed range (0, inf)");
  EXPECT_EQ(got[2].rfind(f + std::to_string(line_of(text, "umax")) +
                             ": controller[1].umax: unknown key (did you mean \"u_max\"?)",
                         0),
            0u)
      << got[2];
  // The first line is what the first fault alone gives.
  const Outcome first = load_error(dir, replace_line(kGood, "duration", "duration = \"10\""));
  EXPECT_EQ(first.error, got[0]);
}

TEST(ScenarioErrors, AtMostTwentyAreShownAndTheRestCounted) {
  TempDir dir;
  std::string text = std::string("name = \"many\"\n") + adrcsm_test::kNominalSineTables;
  for (int i = 0; i < 25; ++i)
    text += "\n[[controller]]\nname = \"C" + std::to_string(i) +
            "\"\nc1 = -1\nlaw = { type = \"crl\", epsilon = 1 }\n";
  const Outcome o = load_error(dir, text);
  ASSERT_TRUE(o.error);
  const std::vector<std::string> got = lines(*o.error);
  ASSERT_EQ(got.size(), 21u) << *o.error;
  for (int i = 0; i < 20; ++i)
    EXPECT_NE(got[i].find(": controller[" + std::to_string(i) +
                          "].c1: -1 is outside the allowed range (0, inf)"),
              std::string::npos)
        << got[i];
  EXPECT_EQ(got[20], o.file.string() + ": 5 more errors not shown");
}

// --- Sample time and duration -----------------------------------------------------------------

TEST(ScenarioSampleTime, NanZeroAndNegativeAreOutsideTheRange) {
  for (const std::string v : {"nan", "0.0", "-1e-3", "inf"}) {
    const std::string text = replace_line(kGood, "sample_time", "sample_time = " + v);
    const std::string msg = message_at(text, "sample_time", "simulation.sample_time");
    EXPECT_NE(msg.find("is outside the allowed range (0, inf)"), std::string::npos)
        << v << ": " << msg;
  }
}

// kGood with sample_time = 1 s and a duration of `samples` s, written exactly.
std::string good_with_samples(double samples) {
  std::ostringstream dur;
  dur.precision(17);
  dur << samples;
  return replace_line(replace_line(kGood, "duration", "duration = " + dur.str()), "sample_time",
                      "sample_time = 1.0");
}

TEST(ScenarioSampleTime, MoreThanTheSampleLimitIsRejected) {
  // duration / sample_time = 2 kMaxSamples, exactly representable.
  const std::string text = good_with_samples(2.0 * kMaxSamples);
  const std::string msg = message_at(text, "sample_time", "simulation.sample_time");
  EXPECT_NE(msg.find("exceeds the limit"), std::string::npos) << msg;
  EXPECT_NE(msg.find("exceeds the limit 1e+09"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2e+09 samples"), std::string::npos) << msg;
}

TEST(ScenarioSampleTime, ExactlyTheSampleLimitIsAccepted) {
  TempDir dir;
  const Outcome o = load_error(dir, good_with_samples(kMaxSamples));
  EXPECT_FALSE(o.error) << *o.error;
}

// --- Controllers and the scenario name --------------------------------------------------------

TEST(ScenarioController, DuplicateNamesAreRejectedAtTheSecond) {
  TempDir dir;
  const std::string text = replace_line(kGood, "name = \"RESO\"", "name = \"BRL\"");
  const std::size_t pos = text.find("name = \"BRL\"", text.find("name = \"BRL\"") + 1);
  const int second = static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n')) + 1;
  const std::string msg = expect_error_at(load_error(dir, text), second, "controller[1].name");
  EXPECT_EQ(msg, "\"BRL\" is used by another controller");
}

TEST(ScenarioName, MustStartWithALetterOrDigit) {
  TempDir dir;
  const std::string text = replace_line(kGood, "name = \"good\"", "name = \"..\"");
  const std::string msg = expect_error_at(load_error(dir, text), 1, "name");
  EXPECT_NE(msg.find("letters, digits"), std::string::npos) << msg;
  EXPECT_FALSE(load_error(dir, replace_line(kGood, "name = \"good\"", "name = \"t2-0.1ms\""))
                   .error.has_value());
}

// --- Expression plants ------------------------------------------------------------------------

TEST(ScenarioExpressionPlant, HThatDoesNotParseNamesTheExpression) {
  std::string text = expression_plant("h = \"sin(x1\"");
  std::string msg = message_at(text, "h = ", "plant.h");
  EXPECT_EQ(msg, "expression h = \"sin(x1\": Missing parenthesis");

  text = expression_plant("h = \"x1 +* 2\"");
  msg = message_at(text, "h = ", "plant.h");
  EXPECT_EQ(msg.rfind("expression h = \"x1 +* 2\": ", 0), 0u) << msg;
  EXPECT_NE(msg.find("\"*\""), std::string::npos) << msg;
}

TEST(ScenarioExpressionPlant, ParametersAreKnownNames) {
  TempDir dir;
  const std::string text = expression_plant("h = \"k*sin(x1)\"\nparameters = { k = 2.0 }");
  const Outcome o = load_error(dir, text);
  ASSERT_FALSE(o.error) << *o.error;
  const Scenario sc = load(o.file);
  EXPECT_EQ(std::get<sim::ExpressionPlantParams>(sc.plant).parameters.at("k"), 2.0);
  // The plant evaluates h with the parameter.
  const auto plant = make_plant(sc.plant);
  auto& two = dynamic_cast<sim::TwoStatePlant&>(*plant);
  EXPECT_DOUBLE_EQ(two.h(0.3, 0.0, 0.0), 2.0 * std::sin(0.3));
}

// The allowed form of a parameter name, as every rejection states it: muParser 2.3's
// identifiers ([A-Za-z_][A-Za-z0-9_]*, at most MaxLenIdentifier = 100 characters) minus the
// names the expressions already use.
const std::string kParameterForm =
    "allowed: a letter or '_', then letters, digits or '_', at most 100 characters; not x1, x2, "
    "u, t, pi or a muParser function or constant (";

// --- Physical parameters in every numeric plant key ---------------------------------------

TEST(ScenarioPlantParameters, BIsEvaluatedFromTheParametersAndFollowsAnOverride) {
  TempDir dir;
  const fs::path file = dir.write("motor.toml", adrcsm_test::kDcMotor);
  const Scenario sc = load(file);
  EXPECT_EQ(std::get<sim::ExpressionPlantParams>(sc.plant).b, 0.5 / 0.01);
  // An override of a parameter is applied before the expression is evaluated.
  const Scenario drawn = load(file, {"plant.parameters.K=0.35"});
  EXPECT_EQ(std::get<sim::ExpressionPlantParams>(drawn.plant).b, 0.35 / 0.01);
  EXPECT_EQ(drawn.plant_parameters.at("K"), 0.35);
}

TEST(ScenarioPlantParameters, EveryPlantModelTakesThemInItsNumbers) {
  TempDir dir;
  // A paper plant: b and the entries of x0.
  std::string text = replace_line(kGood, "model = \"paper-nominal\"",
                                  "model = \"paper-nominal\"\nb = \"2 * g0\"\n"
                                  "x0 = [\"pi / 4\", \"-g0\"]\nparameters = { g0 = 1.5 }");
  Scenario sc = load(dir.write("paper.toml", text));
  const auto& paper = std::get<sim::PaperPlantParams<sim::PaperPlantKind::kNominal>>(sc.plant);
  EXPECT_EQ(paper.b, 3.0);
  EXPECT_EQ(paper.x0[0], std::numbers::pi / 4);
  EXPECT_EQ(paper.x0[1], -1.5);
  // The joint pair: any of its numeric keys.
  text = replace_line(kGood, "model = \"paper-nominal\"",
                      "model = \"joint-pair\"\ngravity_4 = \"(m1 * lc1 + m2 * l1) * 9.81\"\n"
                      "[plant.parameters]\nm1 = 3.0\nlc1 = 0.1\nm2 = 2.0\nl1 = 0.2");
  sc = load(dir.write("joints.toml", text));
  EXPECT_EQ(std::get<sim::JointPairParams>(sc.plant).gravity_4, (3.0 * 0.1 + 2.0 * 0.2) * 9.81);
}

TEST(ScenarioPlantParameters, AParameterNoExpressionUsesIsAnErrorAtItsLine) {
  const std::string text = replace_line(adrcsm_test::kDcMotor, "K = 0.5", "K = 0.5\nL = 2e-3");
  EXPECT_EQ(message_at(text, "L = 2e-3", "plant.parameters.L"),
            "not used by any expression of the plant (used: B, J, K)");
  // Once b is a number, K is used by nothing (J still is, in h).
  const std::string literal = replace_line(adrcsm_test::kDcMotor, "b = \"K / J\"", "b = 50");
  EXPECT_EQ(message_at(literal, "K = 0.5", "plant.parameters.K"),
            "not used by any expression of the plant (used: B, J)");
}

TEST(ScenarioPlantParameters, AnOverrideOfAParameterNoExpressionUsesIsRefused) {
  TempDir dir;
  const Outcome o = load_error(dir, adrcsm_test::kDcMotor, {"plant.parameters.R=2"});
  ASSERT_TRUE(o.error);
  EXPECT_EQ(*o.error,
            "--set plant.parameters.R=2: plant.parameters.R: not used by any expression of the "
            "plant (used: B, J, K)");
}

TEST(ScenarioPlantParameters, BadExpressionsAndValuesNameTheKey) {
  const std::string& m = adrcsm_test::kDcMotor;
  EXPECT_EQ(message_at(replace_line(m, "b = ", "b = \"K - K\""), "b = ", "plant.b"),
            "\"K - K\" = 0 is outside the allowed range finite and nonzero");
  std::string msg = message_at(replace_line(m, "b = ", "b = \"K / Jm\""), "b = ", "plant.b");
  EXPECT_EQ(msg.rfind("\"K / Jm\": ", 0), 0u) << msg;
  EXPECT_NE(msg.find("\"Jm\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("(known names: pi and the [plant.parameters]: B, J, K)"), std::string::npos)
      << msg;
  EXPECT_EQ(message_at(replace_line(m, "b = ", "b = \"K = J\""), "b = ", "plant.b"),
            "\"K = J\": a lone '=' assigns; write the value's expression alone (== compares)");
  EXPECT_EQ(message_at(replace_line(m, "b = ", "b = \"K, J\""), "b = ", "plant.b"),
            "\"K, J\" has 2 results (a comma); expected one value");
  EXPECT_EQ(message_at(replace_line(m, "b = ", "b = true"), "b = ", "plant.b"),
            "expected a number in finite and nonzero or a string: an expression in pi and the "
            "[plant.parameters], got a boolean");
  // pi is a constant of the expressions, not a parameter name.
  msg = message_at(replace_line(m, "K = 0.5", "K = 0.5\npi = 3"), "pi = 3", "plant.parameters.pi");
  EXPECT_EQ(
      msg.rfind(
          "not a usable parameter name (the constant pi of the expressions); " + kParameterForm, 0),
      0u)
      << msg;
}

// --- Sensors, actuator, disturbances ------------------------------------------------------

// kDcMotor with `lines` added after its [plant.parameters].
std::string motor_with(const std::string& lines) {
  return replace_line(adrcsm_test::kDcMotor, "K = 0.5", "K = 0.5\n\n" + lines);
}

TEST(ScenarioInstruments, EveryPartIsReadIntoTheSpec) {
  TempDir dir;
  const Scenario sc = load(dir.write(
      "m.toml", motor_with("[sensor.y]\ncounts_per_rev = 4096\nnoise = 1e-5\ndelay = 2\n"
                           "[sensor.y_dot]\nsource = \"difference\"\nfilter_time_constant = 2e-3\n"
                           "[actuator]\ndelay = 1\nrate_limit = 5e3\ndead_zone = 0.01\n"
                           "time_constant = 2e-3\n[disturbance]\ninput = \"-0.1 / K * (t >= 2)\"\n"
                           "output = \"1e-3 * sin(t)\"")));
  const sim::InstrumentsSpec& i = sc.instruments;
  EXPECT_EQ(i.y.counts_per_rev, 4096);
  EXPECT_EQ(i.y.noise, 1e-5);
  EXPECT_EQ(i.y.delay, 2);
  EXPECT_EQ(i.y_dot.source, sim::RateSource::kDifference);
  EXPECT_EQ(i.y_dot.filter_time_constant, 2e-3);
  EXPECT_EQ(i.actuator.delay, 1);
  EXPECT_EQ(i.actuator.rate_limit, 5e3);
  EXPECT_EQ(i.actuator.dead_zone, 0.01);
  EXPECT_EQ(i.actuator.time_constant, 2e-3);
  EXPECT_EQ(i.disturbance.input, "-0.1 / K * (t >= 2)");
  EXPECT_EQ(i.disturbance.output, "1e-3 * sin(t)");
  EXPECT_TRUE(i.samples_anything());
  EXPECT_TRUE(i.wraps_plant());
  EXPECT_EQ(sc.simulation.seed, 1u);
  // The lag joins the plant's state: one state a channel.
  EXPECT_EQ(make_plant(sc)->state_size(), 3u);
  EXPECT_EQ(make_plant(sc.plant)->state_size(), 2u);
}

TEST(ScenarioInstruments, BadValuesNameTheKeyAndTheRange) {
  struct Case {
    std::string lines, at, key, message;
  };
  const std::vector<Case> cases{
      {"[sensor.y]\nnoise = -1e-3", "noise", "sensor.y.noise",
       "-0.001 is outside the allowed range [0, inf)"},
      {"[sensor.y]\nquantization = 0", "quantization", "sensor.y.quantization",
       "0 is outside the allowed range (0, inf)"},
      {"[sensor.y]\ndelay = -1", "delay", "sensor.y.delay",
       "-1 is outside the allowed range integer in [0, 9007199254740992]"},
      {"[sensor.y]\ndelay = 2.5", "delay", "sensor.y.delay",
       "2.5 is outside the allowed range integer in [0, 9007199254740992]"},
      {"[sensor.y_dot]\ndelay = 200000", "delay", "sensor.y_dot.delay",
       "200000 samples exceeds the limit 100000"},
      {"[sensor.y]\nquantization = 1e-3\ncounts_per_rev = 4096", "counts_per_rev",
       "sensor.y.counts_per_rev",
       "give quantization (a step) or counts_per_rev (an encoder), not both"},
      {"[sensor.y_dot]\nsource = \"difference\"\nnoise = 1e-3", "noise", "sensor.y_dot.noise",
       "applies to source = \"measured\"; the difference of y has y's noise, quantisation, bias "
       "and delay ([sensor.y])"},
      {"[sensor.y_dot]\nsource = \"differance\"", "source", "sensor.y_dot.source",
       "\"differance\" is not one of \"measured\", \"difference\" (did you mean \"difference\"?)"},
      {"[sensor.y]\nnosie = 1e-3", "nosie", "sensor.y.nosie",
       "unknown key (did you mean \"noise\"?); allowed here: bias, counts_per_rev, delay, noise, "
       "quantization"},
      {"[actuator]\nrate_limit = 0", "rate_limit", "actuator.rate_limit",
       "0 is outside the allowed range (0, inf]"},
      {"[actuator]\ntime_constant = -2e-3", "time_constant", "actuator.time_constant",
       "-0.002 is outside the allowed range (0, inf)"},
      {"[disturbance]\ninput = \"\"", "input", "disturbance.input",
       "expected an expression in t (\"0.2 * (t >= 2)\")"},
      {"[disturbance]\ninput = \"Kx * (t >= 2)\"", "input", "disturbance.input", ""},
  };
  for (const Case& c : cases) {
    const std::string text = motor_with(c.lines);
    const std::string msg = message_at(text, c.at + " =", c.key);
    if (c.message.empty())
      EXPECT_NE(msg.find("\"Kx\""), std::string::npos) << msg;
    else
      EXPECT_EQ(msg, c.message) << c.lines;
  }
  // The lag is integrated with the plant: RK4's step limit on it, 2.5 tau, is its key's.
  EXPECT_EQ(message_at(motor_with("[actuator]\ntime_constant = 2e-4"), "time_constant",
                       "actuator.time_constant"),
            "2e-04 s: the lag is integrated with the plant, and its RK4 step sample_time / "
            "substeps = 0.001 s exceeds 2.5 tau = 5e-04 s; use substeps >= 2");
  // A lone '=' would assign to a parameter at every evaluation.
  EXPECT_EQ(message_at(motor_with("[disturbance]\noutput = \"K = K + 1\""),
                       "output =", "disturbance.output"),
            "expression output = \"K = K + 1\": a lone '=' assigns; write the value's expression "
            "alone (== compares)");
  EXPECT_EQ(message_at(motor_with("[disturbance]\noutput_dot = \"0\""), "output_dot",
                       "disturbance.output_dot"),
            "is the rate of output; give output too");
}

// A plant that fails to read leaves the layer's tables unread, not unknown: one error.
TEST(ScenarioInstruments, ABadPlantIsOneErrorBesideTheLayersTables) {
  const std::string text =
      replace_line(motor_with("[sensor.y]\nnoise = 1e-5\n[actuator]\ndelay = 1\n[disturbance]\n"
                              "input = \"0.1\""),
                   "b = ", "b = \"K - K\"");
  TempDir dir;
  const Outcome o = load_error(dir, text);
  ASSERT_TRUE(o.error);
  EXPECT_EQ(*o.error, o.file.string() + ":" + std::to_string(line_of(text, "b = ")) +
                          ": plant.b: \"K - K\" = 0 is outside the allowed range finite and "
                          "nonzero");
}

TEST(ScenarioInstruments, ADisturbanceUsesParametersAndTheContinuousModeRefusesSampledParts) {
  TempDir dir;
  // load is used by the disturbance alone: not an unused parameter.
  const Scenario sc = load(
      dir.write("m.toml", replace_line(motor_with("[disturbance]\ninput = \"load / K * (t >= 2)\""),
                                       "K = 0.5", "K = 0.5\nload = -0.1")));
  EXPECT_EQ(sc.plant_parameters.at("load"), -0.1);
  const std::string continuous =
      replace_line(motor_with("[sensor.y]\nnoise = 1e-5\n[actuator]\ndead_zone = 0.1\n"
                              "time_constant = 0.01\n[disturbance]\noutput = \"0\"\n"
                              "input = \"0.1\""),
                   "sample_time", "sample_time = 1e-3\nmode = \"continuous\"");
  const Outcome o = load_error(dir, continuous);
  ASSERT_TRUE(o.error);
  const std::string why =
      " acts at the samples; simulation.mode = \"continuous\" has none (its controller reads the "
      "true outputs)";
  const std::string f = o.file.string() + ":";
  EXPECT_EQ(*o.error, f + std::to_string(line_of(continuous, "[sensor.y]")) +
                          ": sensor: the sensor layer" + why + "\n" + f +
                          std::to_string(line_of(continuous, "dead_zone")) +
                          ": actuator.dead_zone: the actuator's dead_zone" + why + "\n" + f +
                          std::to_string(line_of(continuous, "output =")) +
                          ": disturbance.output: the output disturbance" + why);
}

TEST(ScenarioInstruments, AnOutputDisturbancesRateIsItsExpressionWhenGiven) {
  TempDir dir;
  const Scenario sc = load(dir.write(
      "m.toml", motor_with("[disturbance]\noutput = \"0.2 * (t >= 0.5)\"\noutput_dot = \"0\"")));
  sim::Instruments io(sc.instruments, 1, 1e-3, 1);
  sim::ChannelSample cs;
  io.measure(0, 0.5, cs);
  EXPECT_EQ(cs.x1, 0.2);
  EXPECT_EQ(cs.x1_dot, 0.0);  // the step's rate as given, not a difference across it
}

TEST(ScenarioInstruments, TheJointPairsOldSensorKeysNameTheirNewPlace) {
  const std::string joints = replace_line(kGood, "model = \"paper-nominal\"",
                                          "model = \"joint-pair\"\nseed = 3\n"
                                          "noise_velocity_4 = 0.002");
  TempDir dir;
  const Outcome o = load_error(dir, joints);
  ASSERT_TRUE(o.error);
  const std::string f = o.file.string() + ":";
  EXPECT_EQ(*o.error,
            f + std::to_string(line_of(joints, "noise_velocity_4")) +
                ": plant.noise_velocity_4: moved to the sensor layer, the same for every plant and "
                "both joints: give [sensor.y_dot] noise (docs/scenarios.md, [sensor])\n" +
                f + std::to_string(line_of(joints, "seed = 3")) +
                ": plant.seed: moved to the sensor layer, the same for every plant and both "
                "joints: give [simulation] seed (docs/scenarios.md, [sensor])");
  // Absent, the old keys are neither allowed nor suggested.
  const Outcome typo = load_error(
      dir, replace_line(kGood, "model = \"paper-nominal\"", "model = \"joint-pair\"\nsed = 3"));
  ASSERT_TRUE(typo.error);
  EXPECT_EQ(typo.error->find("seed"), std::string::npos) << *typo.error;
  EXPECT_EQ(typo.error->find("encoder_counts"), std::string::npos) << *typo.error;
}

struct BadParameterName {
  std::string test, name, problem;
};

TEST(ScenarioExpressionPlant, ParameterNamesMuParserRejectsAreErrorsAtTheirLine) {
  const std::vector<BadParameterName> cases{
      {"space", "a b", "a name with a character other than letters, digits, '_'"},
      {"dot", "a.b", "a name with a character other than letters, digits, '_'"},
      {"dash", "a-b", "a name with a character other than letters, digits, '_'"},
      {"non-ascii", "a\xc3\xa9", "a name with a character other than letters, digits, '_'"},
      {"dollar", "a$", "a name with a character other than letters, digits, '_'"},
      {"digit first", "1a", "a name that does not start with a letter or '_'"},
      {"too long", std::string(5000, 'a'), "a name of 5000 characters, longer than 100"},
      {"state", "x1", "a variable of the expressions"},
      {"time", "t", "a variable of the expressions"},
      {"function", "sin", "a muParser function or constant"},
      {"constant", "_pi", "a muParser function or constant"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.test);
    const std::string text =
        expression_plant("h = \"sin(x1)\"\n[plant.parameters]\n\"" + c.name + "\" = 1.0");
    const std::string msg = message_at(text, "\" = 1.0", "plant.parameters." + c.name);
    EXPECT_EQ(msg.rfind("not a usable parameter name (" + c.problem + "); " + kParameterForm, 0),
              0u)
        << msg;
    EXPECT_NE(msg.find(", sin, "), std::string::npos) << msg;
  }
  // 100 characters is the longest muParser takes, and a leading '_' is allowed.
  TempDir dir;
  const std::string longest(100, 'k');
  const Outcome ok = load_error(
      dir, expression_plant("h = \"" + longest + " * _k * sin(x1)\"\n[plant.parameters]\n" +
                            longest + " = 2.0\n_k = 0.5"));
  EXPECT_FALSE(ok.error) << *ok.error;
}

TEST(ScenarioExpressionPlant, BadParameterNameThroughSetIsReportedAtTheArgument) {
  TempDir dir;
  const std::string text = expression_plant("h = \"k*sin(x1)\"\nparameters = { k = 2.0 }");
  for (const std::string name : {"a b", "a-b", "a$"}) {
    const Outcome o = load_error(dir, text, {"plant.parameters." + name + "=1"});
    ASSERT_TRUE(o.error) << name;
    const std::string prefix = "--set plant.parameters." + name + "=1: plant.parameters." + name +
                               ": not a usable parameter name (a name with a character other "
                               "than letters, digits, '_'); " +
                               kParameterForm;
    EXPECT_EQ(o.error->rfind(prefix, 0), 0u) << *o.error;
  }
}

TEST(ScenarioExpressionPlant, PlantConstructorReportsABadParameterNameAsAnExpressionError) {
  // Past the reader (a program building the plant itself), muParser's own error must not
  // escape as mu::ParserError, which is no std::exception and would end the program.
  sim::ExpressionPlantConfig config;
  config.h = "sin(x1)";
  config.parameters["a b"] = 1.0;
  try {
    sim::ExpressionPlant plant(config, 1.0, {0.0, 0.0});
    FAIL() << "constructed a plant with the parameter \"a b\"";
  } catch (const sim::ExpressionError& e) {
    EXPECT_EQ(e.which, "parameters");
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("parameter name \"a b\": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(kParameterForm), std::string::npos) << msg;
  }
}

TEST(ScenarioExpressionPlant, ModelObserverNeedsGDotWhenGIsNotZero) {
  TempDir dir;
  const std::string plant = "g = \"0.1*sin(x1)\"\nh = \"x1\"";
  std::string text =
      replace_line(expression_plant(plant), "omega0 = 10", "observer = { type = \"model\" }");
  const std::string msg =
      expect_error_at(load_error(dir, text), line_of(text, "\"model\""), "controller[1].observer");
  EXPECT_NE(msg.find("plant.g_dot"), std::string::npos) << msg;

  // With g' given it loads, and the plant then knows e3 = -(g' + h).
  text = replace_line(expression_plant(plant + "\ng_dot = \"0.1*cos(x1)*(x2 + 0.1*sin(x1))\""),
                      "omega0 = 10", "observer = { type = \"model\" }");
  const Outcome ok = load_error(dir, text);
  ASSERT_FALSE(ok.error) << *ok.error;
  const Scenario sc = load(ok.file);
  EXPECT_TRUE(std::holds_alternative<ModelObserverParams>(sc.controllers[1].observer));
  auto plant_obj = make_plant(sc.plant);
  const std::vector<double> x{0.4, -0.2}, u{0.0};
  const sim::ChannelSample cs = plant_obj->sample(0, 0.0, x, u);
  const double g_dot = 0.1 * std::cos(0.4) * (-0.2 + 0.1 * std::sin(0.4));
  EXPECT_NEAR(cs.e3, -(g_dot + 0.4), 1e-15);
}

TEST(ScenarioExpressionPlant, ModelObserverIsFineWhenGIsZero) {
  TempDir dir;
  const std::string text = replace_line(expression_plant("h = \"-x1 - x2\""), "omega0 = 10",
                                        "observer = { type = \"model\" }");
  const Outcome o = load_error(dir, text);
  EXPECT_FALSE(o.error) << *o.error;
}

// --- [reaching] scenarios ----------------------------------------------------------------

TEST(ScenarioReaching, LawsAreRead) {
  TempDir dir;
  const Scenario sc = load(dir.write("r.toml", kReachingPair));
  ASSERT_TRUE(sc.reaching);
  EXPECT_EQ(sc.reaching->s0, 6.0);
  EXPECT_EQ(sc.reaching->sample_time, 1e-3);
  ASSERT_EQ(sc.reaching->laws.size(), 2u);
  EXPECT_EQ(sc.reaching->laws[1].name, "PRL");
  EXPECT_EQ(std::get<PrlParams<double>>(sc.reaching->laws[1].law).alpha, 0.25);
}

// --- --set overrides --------------------------------------------------------------------------

TEST(ScenarioOverride, ValidOverrideChangesTheValue) {
  TempDir dir;
  const Outcome o = load_error(dir, kGood);
  ASSERT_FALSE(o.error);
  const Scenario sc = load(o.file, {"simulation.duration=0.5", "controller.RESO.law.epsilon=50",
                                    "controller.BRL.u_max=inf", "plant.x0=[0.25, -1]"});
  EXPECT_EQ(sc.simulation.duration, 0.5);
  EXPECT_EQ(std::get<BrlParams<double>>(sc.controllers[1].law).epsilon, 50.0);
  EXPECT_EQ(std::get<BrlParams<double>>(sc.controllers[0].law).epsilon, 100.0);
  EXPECT_EQ(sc.controllers[0].params.u_max, kInf);
  EXPECT_EQ(std::get<sim::PaperPlantParams<sim::PaperPlantKind::kNominal>>(sc.plant).x0[0], 0.25);
  EXPECT_EQ(std::get<sim::PaperPlantParams<sim::PaperPlantKind::kNominal>>(sc.plant).x0[1], -1.0);
}

TEST(ScenarioOverride, SampledSafeIsReadPerControllerAndOffByDefault) {
  TempDir dir;
  const Outcome o = load_error(dir, kGood);
  ASSERT_FALSE(o.error);
  EXPECT_FALSE(load(o.file).controllers[1].sampled.safe);
  const Scenario sc = load(o.file, {"controller.RESO.law.sampled_safe=true"});
  EXPECT_FALSE(sc.controllers[0].sampled.safe);
  EXPECT_TRUE(sc.controllers[1].sampled.safe);
}

TEST(ScenarioOverride, TheCapsKappaAndLayerFollowTheRuleWhereNotGiven) {
  // Neither: kappa = 5 c1 and the layer the reach of the sensors' noise in s (0 without).
  TempDir dir;
  const Outcome o = load_error(dir, kGood);
  ASSERT_FALSE(o.error);
  const std::string safe = "controller.BRL.law.sampled_safe=true";
  const Scenario bare = load(o.file, {safe});
  EXPECT_EQ(bare.controllers[0].sampled.kappa, 150.0);
  EXPECT_EQ(bare.controllers[0].sampled.layer, 0.0);
  // y quantised to 1e-4 and y' with noise sd 1e-4: (30 * 1e-4) / 2 + 3 * 1e-4 = 1.8e-3.
  const Scenario noisy =
      load(o.file, {safe, "sensor.y.quantization=1e-4", "sensor.y_dot.noise=1e-4"});
  EXPECT_DOUBLE_EQ(noisy.controllers[0].sampled.layer, 1.8e-3);
  EXPECT_FALSE(noisy.controllers[1].sampled.safe);
  // A differenced rate: two roundings of y over T, within q / T: (30 * 1e-4) / 2 + 1e-4 / 1e-3.
  const Scenario differenced =
      load(o.file, {safe, "sensor.y.quantization=1e-4", "sensor.y_dot.source=\"difference\""});
  EXPECT_DOUBLE_EQ(differenced.controllers[0].sampled.layer, 30 * 1e-4 / 2 + 1e-4 / 1e-3);
  // LESO estimates the rate: the y' noise is not what it reads.
  const Scenario leso = load(o.file, {safe, "sensor.y_dot.noise=1e-4",
                                      "controller.BRL.observer={type=\"leso\", omega0=50}"});
  EXPECT_EQ(leso.controllers[0].sampled.layer, 0.0);
  // kappa given: the slope limit everywhere; the layer given: kappa from the rule.
  const Scenario kappa = load(o.file, {safe, "controller.BRL.law.kappa=300"});
  EXPECT_EQ(kappa.controllers[0].sampled.kappa, 300.0);
  EXPECT_TRUE(std::isinf(kappa.controllers[0].sampled.layer));
  const Scenario layer = load(o.file, {safe, "controller.BRL.law.layer=0.01"});
  EXPECT_EQ(layer.controllers[0].sampled.kappa, 150.0);
  EXPECT_EQ(layer.controllers[0].sampled.layer, 0.01);
}

TEST(ScenarioOverride, TheImplicitStepIsALawOptionAndExcludesTheCap) {
  TempDir dir;
  const Outcome o = load_error(dir, kGood);
  ASSERT_FALSE(o.error);
  const Scenario sc = load(o.file, {"controller.BRL.law.discretization=\"implicit\""});
  EXPECT_EQ(sc.controllers[0].sampled.discretization, LawDiscretization::kImplicit);
  EXPECT_FALSE(sc.controllers[0].sampled.safe);
  const Outcome both = load_error(
      dir, kGood,
      {"controller.BRL.law.discretization=\"implicit\"", "controller.BRL.law.sampled_safe=true"});
  ASSERT_TRUE(both.error);
  EXPECT_NE(both.error->find("controller[0].law.sampled_safe: choose one: the cap"),
            std::string::npos)
      << *both.error;
  for (const char* key : {"kappa", "layer"}) {
    const Outcome alone = load_error(dir, kGood, {std::string("controller.BRL.law.") + key + "=1"});
    ASSERT_TRUE(alone.error) << key;
    EXPECT_NE(
        alone.error->find(std::string("controller[0].law.") + key +
                          ": belongs to the sampled-safe cap: set sampled_safe = true with it"),
        std::string::npos)
        << *alone.error;
  }
  const Outcome bad = load_error(dir, kGood, {"controller.BRL.law.discretization=\"tustin\""});
  ASSERT_TRUE(bad.error);
  EXPECT_NE(bad.error->find("\"tustin\" is not one of \"explicit\", \"implicit\""),
            std::string::npos)
      << *bad.error;
}

TEST(ScenarioOverride, ArrayTablesAreNamedByIndexAsErrorsNameThem) {
  TempDir dir;
  const fs::path file = dir.write("g.toml", kGood);
  const Scenario sc = load(file, {"controller[1].law.epsilon=50", "controller[0].c1=5"});
  EXPECT_EQ(std::get<BrlParams<double>>(sc.controllers[1].law).epsilon, 50.0);
  EXPECT_EQ(std::get<BrlParams<double>>(sc.controllers[0].law).epsilon, 100.0);
  EXPECT_EQ(sc.controllers[0].params.c1, 5.0);
  EXPECT_EQ(sc.controllers[1].params.c1, 10.0);
  // The key an error names is one --set takes.
  const Outcome bad = load_error(dir, kGood, {"controller[1].law.epsilon=-5"});
  EXPECT_EQ(bad.error,
            "--set controller[1].law.epsilon=-5: controller[1].law.epsilon: -5 is "
            "outside the allowed range (0, inf)");
  const Scenario r = load(dir.write("r.toml", kReachingPair), {"reaching.laws[1].alpha=0.5"});
  EXPECT_EQ(std::get<PrlParams<double>>(r.reaching->laws[1].law).alpha, 0.5);
}

TEST(ScenarioOverride, BareStringValueIsAccepted) {
  TempDir dir;
  const Outcome o = load_error(dir, kGood);
  const Scenario sc = load(o.file, {"plant.model=paper-matched", "simulation.mode=continuous"});
  EXPECT_TRUE(
      std::holds_alternative<sim::PaperPlantParams<sim::PaperPlantKind::kMatched>>(sc.plant));
  EXPECT_EQ(sc.simulation.mode, sim::Mode::kContinuous);
}

TEST(ScenarioOverride, ValueThatIsNeitherTomlNorASimpleStringIsTakenVerbatim) {
  TempDir dir;
  for (const std::string v : {"a\"\"\"b", "a\\q", "x = 1"}) {
    const Outcome o = load_error(dir, kGood, {"plant.model=" + v});
    ASSERT_TRUE(o.error) << v;
    EXPECT_EQ(o.error->rfind("--set plant.model=" + v + ": plant.model: \"" + v +
                                 "\" is not one of \"paper-nominal\"",
                             0),
              0u)
        << *o.error;
  }
  // A string key accepts it as text.
  const Scenario sc = load(dir.write("d.toml", kGood), {"description=say \"hi\" \\o/"});
  EXPECT_EQ(sc.description, "say \"hi\" \\o/");
}

// A --set that kGood rejects with `error`: the whole error, or with `prefix` its start.
struct BadOverride {
  std::string name, set, error;
  bool prefix = false;
};
void PrintTo(const BadOverride& c, std::ostream* os) { *os << c.name; }

std::vector<BadOverride> bad_overrides() {
  return {
      {"UnknownControllerNameListsTheExistingNames", "controller.SPRL.law.epsilon=5",
       "--set controller.SPRL.law.epsilon=5: no controller named \"SPRL\"; the scenario has: BRL, "
       "RESO"},
      {"BadValueIsReportedAtTheSetArgument", "controller.RESO.law.epsilon=-5",
       "--set controller.RESO.law.epsilon=-5: controller[1].law.epsilon: -5 is outside the "
       "allowed range (0, inf)"},
      {"BadStringValueIsReportedAtTheSetArgument", "simulation.sample_time=fast",
       "--set simulation.sample_time=fast: simulation.sample_time: expected a number in (0, inf), "
       "got a string"},
      {"UnknownKeyIsReportedAtTheSetArgument", "simulation.duraton=2",
       "--set simulation.duraton=2: simulation.duraton: unknown key (did you mean \"duration\"?)",
       true},
      {"NewTableIsReportedAtTheSetArgument", "simulaton.duration=2",
       "--set simulaton.duration=2: simulaton: unknown key (did you mean \"simulation\"?)", true},
      {"IndexPastTheLastControllerNamesTheRange", "controller[2].c1=5",
       "--set controller[2].c1=5: controller[2]: there are controller[0] to controller[1]"},
      {"IndexThatIsNotANumberShowsTheForm", "controller[x].c1=5",
       "--set controller[x].c1=5: controller[x]: expected NAME[N] with N a non-negative integer"},
      {"IndexIntoATableIsRejected", "plant[0].b=2",
       "--set plant[0].b=2: plant[0]: plant is not an array of tables here"},
      {"WithoutEqualsSignShowsTheForm", "simulation.duration",
       "--set simulation.duration: expected KEY=VALUE, e.g. simulation.duration=5"},
  };
}

class ScenarioOverrideError : public ::testing::TestWithParam<BadOverride> {};

TEST_P(ScenarioOverrideError, IsReportedAtTheSetArgument) {
  const BadOverride& c = GetParam();
  TempDir dir;
  const Outcome o = load_error(dir, kGood, {c.set});
  ASSERT_TRUE(o.error);
  if (c.prefix) {
    EXPECT_EQ(o.error->rfind(c.error, 0), 0u) << *o.error;
  } else {
    EXPECT_EQ(*o.error, c.error);
  }
}

INSTANTIATE_TEST_SUITE_P(Override, ScenarioOverrideError, ::testing::ValuesIn(bad_overrides()),
                         case_name<BadOverride>);

// --- Files ------------------------------------------------------------------------------------

TEST(ScenarioFile, TomlSyntaxErrorNamesFileAndLine) {
  TempDir dir;
  const std::string text = replace_line(kGood, "duration", "duration = = 1.0");
  const Outcome o = load_error(dir, text);
  ASSERT_TRUE(o.error);
  const std::string prefix =
      o.file.string() + ":" + std::to_string(line_of(text, "duration")) + ": ";
  EXPECT_EQ(o.error->rfind(prefix, 0), 0u) << *o.error;
  EXPECT_EQ(o.error->find('\n'), std::string::npos) << *o.error;
}

TEST(ScenarioFile, MissingFileIsReportedAsUnreadable) {
  TempDir dir;
  const fs::path missing = dir.path() / "no-such-file.toml";
  try {
    load(missing);
    FAIL() << "loaded a missing file";
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(missing.string() + ": cannot read", 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(ScenarioFile, DirectoryOrDeviceIsNotARegularFile) {
  TempDir dir;
  for (const fs::path& path : {dir.path(), fs::path("/dev/zero")}) {
    try {
      load(path);
      FAIL() << "loaded " << path;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(std::string(e.what()), path.string() + ": cannot read: not a regular file");
    }
  }
}

// --- Echoed text ------------------------------------------------------------------------------

TEST(ScenarioEcho, ControlCharactersInAnEchoedStringAreEscapedToKeepOneLine) {
  TempDir dir;
  // TOML's escapes put a newline and a U+0001 into the value; the error shows them escaped.
  const std::string text =
      replace_line(kGood, "model = \"paper-nominal\"", "model = \"paper\\nnominal\\u0001\"");
  const std::string msg = message_at(text, "model = ", "plant.model");
  EXPECT_EQ(msg.rfind("\"paper\\nnominal\\x01\" is not one of \"paper-nominal\"", 0), 0u) << msg;
  // Through --set too, in the argument and the value.
  const Outcome o = load_error(dir, kGood, {"plant.model=a\nb"});
  ASSERT_TRUE(o.error);
  EXPECT_EQ(o.error->rfind("--set plant.model=a\\nb: plant.model: \"a\\nb\" is not one of", 0), 0u)
      << *o.error;
  EXPECT_EQ(o.error->find('\n'), std::string::npos) << *o.error;
}

TEST(ScenarioOverride, NumberPastTheRangeOfADoubleIsOutOfRangeNotAString) {
  TempDir dir;
  for (const std::string v : {"1e400", "-1e400", "99999999999999999999"}) {
    const Outcome o = load_error(dir, kGood, {"simulation.duration=" + v});
    EXPECT_EQ(o.error, "--set simulation.duration=" + v + ": simulation.duration: " + v +
                           " is out of range; allowed: a number of magnitude at most "
                           "1.7976931348623157e+308 (an integer: within +-9223372036854775807)");
  }
}

// A decimal too small for a double: toml++ reads 1e-400 as 0, and took it without a word.
TEST(ScenarioOverride, DecimalThatUnderflowsToZeroIsOutOfRange) {
  TempDir dir;
  const std::string allowed =
      " is out of range; allowed: 0 or a number of magnitude at least 4.9406564584124654e-324 "
      "(it would read as 0)";
  for (const std::string v : {"1e-400", "-2.5e-330", "1_0e-4_00"}) {
    const Outcome o = load_error(dir, kGood, {"simulation.duration=" + v});
    EXPECT_EQ(o.error, "--set simulation.duration=" + v + ": simulation.duration: " + v + allowed);
  }
  // Inside an array or an inline table the error names the element.
  const Outcome arr = load_error(dir, kGood, {"plant.x0=[0.1, 1e-999]"});
  EXPECT_EQ(arr.error, "--set plant.x0=[0.1, 1e-999]: plant.x0[1]: 1e-999" + allowed);
  const Outcome table =
      load_error(dir, kGood, {"controller.BRL.law={type = \"brl\", epsilon = 3e-500}"});
  EXPECT_EQ(table.error,
            "--set controller.BRL.law={type = \"brl\", epsilon = 3e-500}: "
            "controller.BRL.law.epsilon: 3e-500" +
                allowed);
  // 0 in any spelling, and the smallest subnormal (left to the key's domain), are no
  // underflow: they load or fail on their domain.
  for (const std::string v : {"0.0", "-0.0", "0e-999", "0.000e+5"}) {
    const Outcome o = load_error(dir, kGood, {"plant.x0=[" + v + ", 0]"});
    EXPECT_FALSE(o.error) << v << ": " << *o.error;
  }
  const Outcome sub = load_error(dir, kGood, {"plant.x0=[5e-324, 0]"});
  EXPECT_FALSE(sub.error) << *sub.error;
}

// The same in the file: FILE:LINE of the number, its key.
TEST(ScenarioNumber, DecimalThatUnderflowsToZeroIsOutOfRangeAtItsLine) {
  TempDir dir;
  const std::string text = replace_line(kGood, "duration = ", "duration = 1e-400");
  const Outcome o = load_error(dir, text);
  EXPECT_EQ(o.error, o.file.string() + ":" + std::to_string(line_of(text, "duration = ")) +
                         ": simulation.duration: 1e-400 is out of range; allowed: 0 or a number "
                         "of magnitude at least 4.9406564584124654e-324 (it would read as 0)");
}

// One key given twice is an error naming both arguments, in whichever spelling: by the
// controller's name or by its index.
TEST(ScenarioOverride, OneKeySetTwiceIsAnErrorNamingBoth) {
  TempDir dir;
  struct Case {
    std::string first, second;
  };
  for (const Case& c : std::vector<Case>{
           {"controller[0].c1=5", "controller.BRL.c1=6"},
           {"controller.BRL.c1=5", "controller[0].c1=6"},
           {"controller.BRL.c1=5", "controller.BRL.c1=6"},
           {"simulation.duration=2", "simulation.duration=3"},
           {"controller.RESO.law.epsilon=2", "controller[1].law.epsilon=3"},
       }) {
    const Outcome o = load_error(dir, kGood, {c.first, c.second});
    const std::string key = c.second.substr(0, c.second.find('='));
    const std::string target =
        key.starts_with("controller.BRL.")    ? "controller[0]." + key.substr(15)
        : key.starts_with("controller.RESO.") ? "controller[1]." + key.substr(16)
                                              : key;
    EXPECT_EQ(o.error, "--set " + c.second + ": " + target + " is set already by --set " + c.first);
  }
  // Two controllers' keys, or two keys of one, are different keys.
  EXPECT_FALSE(load_error(dir, kGood, {"controller.BRL.c1=5", "controller[1].c1=6"}).error);
  EXPECT_FALSE(load_error(dir, kGood, {"controller[0].c1=5", "controller[0].b0=2"}).error);
}

// --- Valid files ------------------------------------------------------------------------------

TEST(ScenarioValid, TheSinesFrequencyInHertzIsOmegaOverTwoPi) {
  TempDir dir;
  const Outcome o =
      load_error(dir, replace_line(kGood, "signal", "signal = \"sine\"\nfrequency = 0.5"));
  ASSERT_FALSE(o.error) << *o.error;
  EXPECT_EQ(std::get<sim::SineParams>(load(o.file).reference).omega, std::numbers::pi);
  // A misspelt key is offered it, as the descriptor's keys are.
  const Outcome typo =
      load_error(dir, replace_line(kGood, "signal", "signal = \"sine\"\nfrequncy = 0.5"));
  ASSERT_TRUE(typo.error);
  EXPECT_NE(typo.error->find("did you mean \"frequency\""), std::string::npos) << *typo.error;
}

TEST(ScenarioValid, DefaultsAreApplied) {
  TempDir dir;
  const Outcome o = load_error(dir, kGood);
  ASSERT_FALSE(o.error) << *o.error;
  const Scenario sc = load(o.file);
  EXPECT_EQ(sc.name, "good");
  EXPECT_EQ(sc.description, "a valid scenario");
  EXPECT_EQ(sc.simulation.substeps, 1);
  EXPECT_EQ(sc.simulation.mode, sim::Mode::kSampled);
  EXPECT_EQ(sc.simulation.state_bound, 1e8);
  EXPECT_EQ(std::get<sim::PaperPlantParams<sim::PaperPlantKind::kNominal>>(sc.plant).b, 1.0);
  EXPECT_EQ(std::get<sim::PaperPlantParams<sim::PaperPlantKind::kNominal>>(sc.plant).x0[0], 0.0);
  EXPECT_EQ(std::get<sim::PaperPlantParams<sim::PaperPlantKind::kNominal>>(sc.plant).x0[1], 0.0);
  EXPECT_EQ(std::get<sim::SineParams>(sc.reference).amplitude, 1.0);
  EXPECT_EQ(std::get<sim::SineParams>(sc.reference).omega, 1.0);
  ASSERT_EQ(sc.controllers.size(), 2u);
  EXPECT_EQ(sc.controllers[0].name, "BRL");
  EXPECT_TRUE(std::holds_alternative<NoObserverParams>(sc.controllers[0].observer));
  EXPECT_EQ(sc.controllers[0].params.b0, 1.0);
  EXPECT_EQ(sc.controllers[0].params.u_max, kInf);
  const auto& reso = std::get<ResoParams<double>>(sc.controllers[1].observer);
  EXPECT_EQ(reso.omega0, 10.0);
  EXPECT_EQ(reso.e3_hat0, 0.0);
  EXPECT_EQ(reso.method, Discretization::kForwardEuler);
  // The last 2 s, or the whole run when it is shorter (kGood runs 1 s).
  EXPECT_EQ(sc.metrics.steady_window, 1.0);
  EXPECT_EQ(sc.metrics.window_start, 0.0);
  EXPECT_EQ(sc.metrics.window_end, kInf);
  // The band: 2 % of the reference's peak-to-peak unless an absolute one is given.
  EXPECT_TRUE(std::isnan(sc.metrics.band));
  EXPECT_EQ(sc.metrics.band_relative, 0.02);
  // The axes' units: today's words.
  EXPECT_EQ(sc.plot.output_unit, "output units");
  EXPECT_EQ(sc.plot.input_unit, "plant input units");
  EXPECT_EQ(sc.plot.time_unit, "s");
  EXPECT_FALSE(sc.reaching);
}

TEST(ScenarioValid, BandAndPlotUnitsAreRead) {
  TempDir dir;
  const Outcome o = load_error(dir, kGood +
                                        "\n[metrics]\nband = 1e-5\n\n[plot]\noutput_unit = "
                                        "\"rad\"\ninput_unit = \"N m\"\ntime_unit = \"ms\"\n");
  ASSERT_FALSE(o.error) << *o.error;
  const Scenario sc = load(o.file);
  EXPECT_EQ(sc.metrics.band, 1e-5);
  EXPECT_EQ(sc.plot.output_unit, "rad");
  EXPECT_EQ(sc.plot.input_unit, "N m");
  EXPECT_EQ(sc.plot.time_unit, "ms");
  const Outcome r = load_error(dir, kGood + "\n[metrics]\nband_relative = 0.05\n");
  ASSERT_FALSE(r.error) << *r.error;
  EXPECT_EQ(load(r.file).metrics.band_relative, 0.05);
  EXPECT_TRUE(std::isnan(load(r.file).metrics.band));
}

TEST(ScenarioValid, InfinityIsAcceptedForUMax) {
  TempDir dir;
  const std::string text = replace_line(kGood, "c1 = 30", "c1 = 30\nu_max = inf");
  const Outcome o = load_error(dir, text);
  ASSERT_FALSE(o.error) << *o.error;
  EXPECT_EQ(load(o.file).controllers[0].params.u_max, kInf);
  // but not -inf or 0
  for (const std::string v : {"-inf", "0"}) {
    const std::string bad = replace_line(kGood, "c1 = 30", "c1 = 30\nu_max = " + v);
    const std::string msg =
        expect_error_at(load_error(dir, bad), line_of(bad, "u_max"), "controller[0].u_max");
    EXPECT_NE(msg.find("(0, inf]"), std::string::npos) << msg;
  }
}

TEST(ScenarioValid, IntegerIsAcceptedWhereAFloatIsExpected) {
  TempDir dir;
  const std::string text = replace_line(kGood, "duration", "duration = 2");
  const Outcome o = load_error(dir, text);
  ASSERT_FALSE(o.error) << *o.error;
  const Scenario sc = load(o.file);
  EXPECT_EQ(sc.simulation.duration, 2.0);
  EXPECT_EQ(sc.controllers[0].params.c1, 30.0);
  EXPECT_EQ(sim::sample_count(sc.simulation), 2000);
}

TEST(ScenarioValid, MetricsWindowAndObserverMethodAreRead) {
  TempDir dir;
  const std::string text =
      replace_line(kGood, "omega0 = 10",
                   "observer = { type = \"usde\", k = 0.1, method = \"zoh\" }") +
      "\n[metrics]\nsteady_window = 0.5\nwindow = [0.2, 0.9]\n";
  const Outcome o = load_error(dir, text);
  ASSERT_FALSE(o.error) << *o.error;
  const Scenario sc = load(o.file);
  const auto& usde = std::get<UsdeParams<double>>(sc.controllers[1].observer);
  EXPECT_EQ(usde.k, 0.1);
  EXPECT_EQ(usde.method, Discretization::kZeroOrderHold);
  EXPECT_EQ(sc.metrics.steady_window, 0.5);
  EXPECT_EQ(sc.metrics.window_start, 0.2);
  EXPECT_EQ(sc.metrics.window_end, 0.9);
}

}  // namespace
}  // namespace adrcsm::scenario
