// The adrcsm command as a user runs it: check, run (trace, metrics.json, summary.md,
// figures, --set, --decimate, an early stop) and reaching-time against a quadrature
// written here.
#include "support/cli.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "adrcsm/reaching_laws.hpp"
#include "support/files.hpp"
#include "support/scenarios.hpp"
#include "support/temp_dir.hpp"
#include "support/type_lists.hpp"

namespace {

namespace fs = std::filesystem;
using adrcsm_test::CliResult;
using adrcsm_test::csv_cells;
using adrcsm_test::kBlowUp;
using adrcsm_test::lines;
using adrcsm_test::read_file;
using adrcsm_test::run_cli;
using adrcsm_test::TempDir;
using nlohmann::json;

// The numbers of one CSV row.
std::vector<double> fields(const std::string& line) {
  std::vector<double> out;
  for (const std::string& f : csv_cells(line)) out.push_back(std::strtod(f.c_str(), nullptr));
  return out;
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::istringstream in(path);
  for (std::string dir; std::getline(in, dir, ':');)
    if (!dir.empty() && ::access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
  return false;
}

const std::string kScenario =
    adrcsm_test::nominal_pair("clitest", "two controllers on the nominal plant");

const char* kHeader = "t,x1,x2,xd,e1,e2,s,u,e3_hat,e3,y_meas,y_dot_meas,u_applied";
const std::vector<std::string> kMetricKeys{"steady_error",
                                           "settling_time",
                                           "first_entry_time",
                                           "iau",
                                           "tv_u",
                                           "chattering_index",
                                           "u_max_abs",
                                           "e_ave",
                                           "e_max",
                                           "ise",
                                           "reaching_time",
                                           "itae",
                                           "reaching_level",
                                           "samples"};
const std::vector<std::string> kFigures{"output", "e1", "e1-log", "u", "phase", "e3"};

// --- check -------------------------------------------------------------------------------

TEST(CliCheck, GoodFilePrintsOkAndExitsZero) {
  TempDir dir;
  dir.write("s.toml", kScenario);
  const CliResult r = run_cli({"check", "s.toml"}, dir.path());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "s.toml: ok (2 controllers)\n");
  EXPECT_EQ(r.err, "");
  EXPECT_FALSE(fs::exists(dir.path() / "out"));  // check writes nothing
}

TEST(CliCheck, BadFileExitsTwoWithTheLocatedErrorOnStderr) {
  TempDir dir;
  std::string text = kScenario;
  text.replace(text.find("epsilon = 30"), 12, "epsilno = 30");
  dir.write("s.toml", text);
  const CliResult r = run_cli({"check", "s.toml"}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  // The law of the second controller is on line 22.
  EXPECT_EQ(r.err.rfind("s.toml:22: controller[1].law.epsilno: unknown key (did you mean "
                        "\"epsilon\"?)",
                        0),
            0u)
      << r.err;
  EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
}

TEST(CliCheck, BadSetValueExitsTwoNamingTheArgument) {
  TempDir dir;
  dir.write("s.toml", kScenario);
  const CliResult r =
      run_cli({"check", "s.toml", "--set", "simulation.sample_time=-1"}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "--set simulation.sample_time=-1: simulation.sample_time: -1 is outside the allowed "
            "range (0, inf)\n");
}

TEST(CliCheck, MissingFileExitsTwo) {
  TempDir dir;
  const CliResult r = run_cli({"check", "nope.toml"}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("nope.toml: cannot read", 0), 0u) << r.err;
}

// --- the command word --------------------------------------------------------------------

constexpr const char* kCommands = "run, check, reaching-time, band, reproduce, sweep, tune, keys";

// --version prints the project's version (CMake's PROJECT_VERSION) and exits 0.
TEST(CliCommand, VersionIsTheProjectsVersion) {
  const CliResult r = run_cli({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, std::string("adrcsm ") + ADRCSM_PROJECT_VERSION + "\n");
}

// A mistyped command gets the nearest one and the list (CLI11 said "A subcommand is
// required"); a word near none gets the list alone; no word lists them too. Exit 2.
TEST(CliCommand, AMistypedCommandGetsTheNearestOne) {
  const CliResult runn = run_cli({"runn", "s.toml"});
  EXPECT_EQ(runn.code, 2);
  EXPECT_EQ(runn.err, std::string("adrcsm: no command 'runn' (did you mean 'run'?); commands: ") +
                          kCommands + " (adrcsm help COMMAND for its options)\n");
  // An abbreviation gets the one command it begins, over a short one near in edits; one
  // that begins two gets none.
  EXPECT_NE(run_cli({"tun"}).err.find("(did you mean 'tune'?)"), std::string::npos);
  EXPECT_NE(run_cli({"rea"}).err.find("(did you mean 'reaching-time'?)"), std::string::npos);
  EXPECT_EQ(run_cli({"re"}).err.find("did you mean"), std::string::npos);
  const CliResult far = run_cli({"-q", "frobnicate"});
  EXPECT_EQ(far.code, 2);
  EXPECT_EQ(far.err, std::string("adrcsm: no command 'frobnicate'; commands: ") + kCommands +
                         " (adrcsm help COMMAND for its options)\n");
  const CliResult none = run_cli({"-q"});
  EXPECT_EQ(none.code, 2);
  EXPECT_EQ(none.err, std::string("adrcsm: a command is required: ") + kCommands +
                          " (adrcsm help COMMAND for its options)\n");
}

// `adrcsm help` prints what --help prints; `adrcsm help CMD` what `adrcsm CMD --help` prints.
TEST(CliCommand, HelpCommandIsTheHelpOfTheCommand) {
  const CliResult all = run_cli({"help"});
  EXPECT_EQ(all.code, 0);
  EXPECT_EQ(all.out, run_cli({"--help"}).out);
  for (const char* cmd : {"run", "band", "sweep", "keys"}) {
    const CliResult one = run_cli({"help", cmd});
    EXPECT_EQ(one.code, 0) << cmd;
    EXPECT_EQ(one.out, run_cli({cmd, "--help"}).out) << cmd;
    EXPECT_NE(one.out.find(std::string("Usage: adrcsm ") + cmd), std::string::npos) << one.out;
  }
  const CliResult typo = run_cli({"help", "bnd"});
  EXPECT_EQ(typo.code, 2);
  EXPECT_EQ(typo.err, std::string("adrcsm help: no command 'bnd' (did you mean 'band'?); "
                                  "commands: ") +
                          kCommands + "\n");
}

// --- reproduce ---------------------------------------------------------------------------

// Two scenarios of one name would write one folder: refused before any run, naming both
// files, and nothing is written (the second overwrote the first's folder before).
TEST(CliReproduce, TwoScenariosOfOneNameAreRefusedBeforeAnyRun) {
  TempDir dir;
  const std::string text = adrcsm_test::nominal_pair("same", "one name twice");
  fs::create_directory(dir / "scenarios");
  dir.write("scenarios/a.toml", text);
  dir.write("scenarios/b.toml", text);
  const CliResult r =
      run_cli({"-q", "reproduce", "--scenarios", "scenarios", "-o", "out"}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "reproduce: scenarios/b.toml: name = \"same\" is the name of scenarios/a.toml "
            "too; each scenario writes into the folder of its name, so names must differ\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
  // A folder that cannot be read is named with the reason.
  const CliResult missing =
      run_cli({"-q", "reproduce", "--scenarios", "nope", "-o", "out"}, dir.path());
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(missing.err,
            "reproduce: cannot read the scenario folder nope: No such file or directory\n");
}

// --- run ---------------------------------------------------------------------------------

// Metrics recomputed from a trace with the documented definitions.
struct FromTrace {
  double iau = 0, tv_u = 0, e_max = 0, ise = 0, itae = 0, sum_e1 = 0, u_max_abs = 0;
  double t_first = 0, t_last = 0;
  double xd_min = INFINITY, xd_max = -INFINITY;
  long samples = 0;
};
FromTrace recompute(const std::vector<std::string>& trace, double T) {
  FromTrace m;
  double last_u = 0.0;
  for (std::size_t i = 1; i < trace.size(); ++i) {
    const auto f = fields(trace[i]);
    const double t = f[0], xd = f[3], e1 = f[4], u = f[7];
    m.iau += std::abs(u) * T;
    if (i > 1) m.tv_u += std::abs(u - last_u);
    m.e_max = std::max(m.e_max, std::abs(e1));
    m.u_max_abs = std::max(m.u_max_abs, std::abs(u));
    m.ise += e1 * e1 * T;
    m.itae += t * std::abs(e1) * T;
    m.sum_e1 += e1;
    m.xd_min = std::min(m.xd_min, xd);
    m.xd_max = std::max(m.xd_max, xd);
    if (i == 1) m.t_first = t;
    m.t_last = t;
    last_u = u;
    ++m.samples;
  }
  return m;
}

// The settling time by its definition, from the trace: the last sample with |e1| > band,
// and where |e1| crosses the band on the way to the next one; NaN if that is the last.
double settling_from_trace(const std::vector<std::string>& trace, double band) {
  std::size_t last_out = 0;
  for (std::size_t i = 1; i < trace.size(); ++i)
    if (std::abs(fields(trace[i])[4]) > band) last_out = i;
  if (last_out == 0) return fields(trace[1])[0];
  if (last_out + 1 == trace.size()) return NAN;
  const auto a = fields(trace[last_out]), b = fields(trace[last_out + 1]);
  const double ea = std::abs(a[4]), eb = std::abs(b[4]);
  return a[0] + (b[0] - a[0]) * (ea - band) / (ea - eb);
}

TEST(CliRun, WritesTracesMetricsAndSummary) {
  TempDir dir;
  dir.write("s.toml", kScenario);
  const CliResult r = run_cli({"-q", "run", "s.toml", "-o", "out", "--no-figures"}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path out = dir.path() / "out";
  const double T = 1e-3;
  for (const std::string name : {"BRL", "RESO"}) {
    const auto trace = lines(read_file(out / ("trace-" + name + ".csv")));
    ASSERT_EQ(trace.size(), 1u + 1000u) << name;  // N = round(1.0 / 1e-3)
    EXPECT_EQ(trace[0], kHeader);
    for (std::size_t k = 1; k < trace.size(); ++k) {
      const auto f = fields(trace[k]);
      ASSERT_EQ(f.size(), 13u) << trace[k];
      ASSERT_NEAR(f[0], static_cast<double>(k - 1) * T, 1e-12);
      // xd = sin(t), e1 = xd - x1, s = c1 e1 + e2.
      ASSERT_NEAR(f[3], std::sin(f[0]), 1e-15);
      ASSERT_EQ(f[4], f[3] - f[1]);
      ASSERT_NEAR(f[6], (name == "BRL" ? 30.0 : 10.0) * f[4] + f[5], 1e-12 * (1 + std::abs(f[6])));
      // Without sensors and actuator the controller reads the output, the plant gets u.
      ASSERT_EQ(f[10], f[1]);
      ASSERT_EQ(f[12], f[7]);
    }
  }
  const json m = json::parse(read_file(out / "metrics.json"));
  EXPECT_EQ(m.at("scenario"), "clitest");
  ASSERT_EQ(m.at("controllers").size(), 2u);
  for (const json& c : m.at("controllers")) {
    const std::string name = c.at("name");
    EXPECT_EQ(c.at("law"), "brl");
    EXPECT_EQ(c.at("observer"), name == "BRL" ? "none" : "reso");
    EXPECT_EQ(c.at("completed"), true);
    EXPECT_FALSE(c.contains("stopped"));
    for (const auto& k : kMetricKeys) EXPECT_TRUE(c.at("metrics").contains(k)) << k;
    // The metrics agree with the same definitions applied to the trace written.
    const json& mm = c.at("metrics");
    const FromTrace ft = recompute(lines(read_file(out / ("trace-" + name + ".csv"))), T);
    EXPECT_EQ(mm.at("samples"), ft.samples);
    EXPECT_NEAR(mm.at("iau").get<double>(), ft.iau, 1e-9 * ft.iau);
    EXPECT_NEAR(mm.at("tv_u").get<double>(), ft.tv_u, 1e-9 * ft.tv_u);
    EXPECT_EQ(mm.at("e_max").get<double>(), ft.e_max);
    EXPECT_NEAR(mm.at("ise").get<double>(), ft.ise, 1e-9 * ft.ise);
    EXPECT_NEAR(mm.at("itae").get<double>(), ft.itae, 1e-9 * ft.itae);
    EXPECT_NEAR(mm.at("e_ave").get<double>(), ft.sum_e1 / static_cast<double>(ft.samples), 1e-12);
    EXPECT_EQ(mm.at("u_max_abs").get<double>(), ft.u_max_abs);
    EXPECT_NEAR(mm.at("chattering_index").get<double>(), ft.tv_u / (ft.t_last - ft.t_first),
                1e-9 * ft.tv_u);
    // The default band: 2 % of the peak-to-peak of xd = sin(t) over the run's samples.
    const double band = 0.02 * (ft.xd_max - ft.xd_min);
    EXPECT_NEAR(m.at("band").get<double>(), band, 1e-15);
    EXPECT_NEAR(mm.at("settling_time").get<double>(),
                settling_from_trace(lines(read_file(out / ("trace-" + name + ".csv"))), band),
                1e-12);
  }
  const std::string summary = read_file(out / "summary.md");
  EXPECT_EQ(summary.rfind("# clitest\n", 0), 0u) << summary;
  EXPECT_NE(summary.find("two controllers on the nominal plant"), std::string::npos);
  EXPECT_NE(summary.find("| BRL | brl | none |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| RESO | brl | reso |"), std::string::npos) << summary;
  // No temporaries left behind: the marker is the one dot file, and no staging folder
  // remains beside the output folder.
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename() != ".adrcsm-output") {
      EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
    }
  EXPECT_TRUE(fs::exists(out / ".adrcsm-output"));
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".out."), std::string::npos) << e.path();
}

TEST(CliRun, NoFiguresWritesNoFigureFiles) {
  TempDir dir;
  dir.write("s.toml", kScenario);
  const CliResult r = run_cli({"-q", "run", "s.toml", "-o", "out", "--no-figures"}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const auto& e : fs::directory_iterator(dir.path() / "out")) {
    const std::string ext = e.path().extension().string();
    EXPECT_TRUE(ext != ".svg" && ext != ".png" && ext != ".gp") << e.path();
    EXPECT_FALSE(e.path().string().ends_with(".data.csv")) << e.path();
  }
}

TEST(CliRun, FiguresAreWrittenWithGnuplot) {
  if (!on_path("gnuplot")) GTEST_SKIP() << "gnuplot is not on PATH; figures cannot be drawn";
  TempDir dir;
  dir.write("s.toml", kScenario);
  const CliResult r = run_cli({"-q", "run", "s.toml", "-o", "out"}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const auto& f : kFigures) {
    for (const std::string ext : {".svg", ".png", ".gp", ".data.csv"}) {
      const fs::path p = dir.path() / "out" / ("clitest-" + f + ext);
      ASSERT_TRUE(fs::exists(p)) << p;
      EXPECT_GT(fs::file_size(p), 0u) << p;
    }
    EXPECT_NE(read_file(dir.path() / "out" / ("clitest-" + f + ".svg")).find("<svg"),
              std::string::npos);
    const std::string png = read_file(dir.path() / "out" / ("clitest-" + f + ".png"));
    EXPECT_EQ(png.substr(0, 4), "\x89PNG");
  }
}

TEST(CliRun, PlotUnitsLabelTheAxesAndTheBandIsDrawnOnTheLogFigure) {
  if (!on_path("gnuplot")) GTEST_SKIP() << "gnuplot is not on PATH; figures cannot be drawn";
  TempDir dir;
  dir.write("s.toml", kScenario +
                          "\n[metrics]\nband = 0.003\n\n[plot]\noutput_unit = \"rad\"\n"
                          "input_unit = \"N m\"\ntime_unit = \"s\"\n");
  const CliResult r = run_cli({"-q", "run", "s.toml", "-o", "out"}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  auto svg = [&](const std::string& f) { return read_file(dir.path() / "out" / (f + ".svg")); };
  EXPECT_NE(svg("clitest-output").find("x1, xd [rad]"), std::string::npos);
  EXPECT_NE(svg("clitest-u").find("u [N m]"), std::string::npos);
  EXPECT_NE(svg("clitest-phase").find("e2 = xd' - x1' [rad / s]"), std::string::npos);
  EXPECT_NE(svg("clitest-e3").find("e3 [rad / s^2]"), std::string::npos);
  EXPECT_NE(svg("clitest-e1-log").find("band 0.003 of settling_time"), std::string::npos);
  const json m = json::parse(read_file(dir.path() / "out" / "metrics.json"));
  EXPECT_EQ(m.at("band").get<double>(), 0.003);
}

TEST(CliRun, DefaultOutputDirectoryIsOutSlashName) {
  TempDir dir;
  dir.write("s.toml", kScenario);
  const CliResult r = run_cli({"-q", "run", "s.toml", "--no-figures"}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "clitest" / "metrics.json"));
}

TEST(CliRun, SetDurationChangesTheRowCount) {
  TempDir dir;
  dir.write("s.toml", kScenario);
  const CliResult r = run_cli(
      {"-q", "run", "s.toml", "-o", "out", "--no-figures", "--set", "simulation.duration=0.5"},
      dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines(read_file(dir.path() / "out" / "trace-BRL.csv")).size(), 1u + 500u);
  const json m = json::parse(read_file(dir.path() / "out" / "metrics.json"));
  EXPECT_EQ(m.at("controllers")[0].at("metrics").at("samples"), 500);
}

TEST(CliRun, DecimateKeepsEveryTenthRowAndTheSameMetrics) {
  TempDir dir;
  dir.write("s.toml", kScenario);
  ASSERT_EQ(run_cli({"-q", "run", "s.toml", "-o", "full", "--no-figures"}, dir.path()).code, 0);
  const CliResult r =
      run_cli({"-q", "run", "s.toml", "-o", "dec", "--no-figures", "--decimate", "10"}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto full = lines(read_file(dir.path() / "full" / "trace-RESO.csv"));
  const auto dec = lines(read_file(dir.path() / "dec" / "trace-RESO.csv"));
  ASSERT_EQ(dec.size(), 1u + 100u);
  EXPECT_EQ(dec[0], kHeader);
  for (std::size_t j = 0; j < 100; ++j) ASSERT_EQ(dec[1 + j], full[1 + 10 * j]) << "row " << j;
  // Metrics use every sample, decimated or not.
  EXPECT_EQ(json::parse(read_file(dir.path() / "dec" / "metrics.json")),
            json::parse(read_file(dir.path() / "full" / "metrics.json")));
}

TEST(CliRun, DivergingRunExitsOneAndKeepsItsTraceAndMetrics) {
  TempDir dir;
  dir.write("s.toml", kBlowUp);
  const CliResult r = run_cli({"-q", "run", "s.toml", "-o", "out", "--no-figures"}, dir.path());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("blowup: controller CRL: stopped at t = "), std::string::npos) << r.err;
  const json m = json::parse(read_file(dir.path() / "out" / "metrics.json"));
  const json& c = m.at("controllers")[0];
  EXPECT_EQ(c.at("completed"), false);
  const std::string stopped = c.at("stopped");
  ASSERT_EQ(stopped.rfind("stopped at t = ", 0), 0u) << stopped;
  EXPECT_TRUE(stopped.find("not finite") != std::string::npos ||
              stopped.find("exceeds the bound") != std::string::npos)
      << stopped;
  const double t_stop = std::strtod(stopped.c_str() + 15, nullptr);
  EXPECT_GT(t_stop, 0.3);
  EXPECT_LT(t_stop, 0.7);
  // Rows at t = 0 .. t_stop - T: the state after the last one is what was rejected.
  const auto trace = lines(read_file(dir.path() / "out" / "trace-CRL.csv"));
  EXPECT_EQ(trace[0], kHeader);
  const long rows = static_cast<long>(trace.size()) - 1;
  EXPECT_EQ(rows, std::lround(t_stop / 1e-3));
  EXPECT_NEAR(fields(trace.back())[0], t_stop - 1e-3, 1e-9);
  EXPECT_EQ(c.at("metrics").at("samples"), rows);
  // The steady window lies at the planned end, never reached, and whether |e1| would have
  // stayed in the band is not known: those two are undefined.
  EXPECT_TRUE(c.at("metrics").at("steady_error").is_null());
  EXPECT_TRUE(c.at("metrics").at("settling_time").is_null());
  EXPECT_FALSE(c.at("metrics").at("e_max").is_null());
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "summary.md"));
  EXPECT_NE(read_file(dir.path() / "out" / "summary.md").find("**CRL** stopped at t = "),
            std::string::npos);
}

// --- reaching-time -----------------------------------------------------------------------

// Composite Simpson on [lo, hi] with n (even) intervals.
double simpson(const std::function<double(double)>& f, double lo, double hi, int n) {
  const double h = (hi - lo) / n;
  double sum = f(lo) + f(hi);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(lo + i * h);
  return sum * h / 3.0;
}

// The integrand of Theorem 1, sin u / (sin u - u + pi), with its limit 1/2 at u = pi.
double cycloid(double u) {
  const double v = std::numbers::pi - u;
  if (v < 1e-6) return 0.5 - v * v / 24.0;  // sin v / (sin v + v) = 1/2 - v^2/24 + ...
  return std::sin(u) / (std::sin(u) - u + std::numbers::pi);
}

double brl_c() {
  const double c = simpson(cycloid, 0.0, std::numbers::pi, 20000);
  EXPECT_NEAR(c, simpson(cycloid, 0.0, std::numbers::pi, 10000), 1e-12);
  return c;
}

json reaching(const TempDir& dir, const std::vector<std::string>& args, int expect_code = 0) {
  std::vector<std::string> full{"reaching-time"};
  full.insert(full.end(), args.begin(), args.end());
  const CliResult r = run_cli(full, dir.path());
  EXPECT_EQ(r.code, expect_code) << r.err;
  return r.code == 0 ? json::parse(r.out) : json();
}

TEST(CliReachingTime, BrlAboveTwoAMatchesTheoremOne) {
  TempDir dir;
  const json j =
      reaching(dir, {"--law", "brl", "--epsilon", "5", "--a", "0.5", "--s0", "6", "--json"});
  const double C = brl_c();
  const double expected = 2.0 / (std::numbers::pi * 5.0) * std::log(6.0 / 1.0) + C / 5.0;
  EXPECT_EQ(j.at("kind"), "finite");
  EXPECT_NEAR(j.at("brl_constant").get<double>(), C, 1e-10);
  EXPECT_NEAR(j.at("analytic").get<double>(), expected, 1e-10);
  EXPECT_NEAR(j.at("numeric").get<double>(), j.at("analytic").get<double>(), 1e-8);
  EXPECT_EQ(j.at("s0").get<double>(), 6.0);
}

TEST(CliReachingTime, AndBandRefuseAMissingLaw) {
  // No law is chosen for whoever forgot --law; band with a scenario takes the scenario's.
  TempDir dir;
  const std::string laws = "the laws are: " + adrcsm_test::keys_text(adrcsm::AllLaws<double>{});
  const CliResult r = run_cli({"reaching-time", "--s0", "6"}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "reaching-time: --law is required; " + laws + "\n");
  const CliResult b = run_cli({"band", "--sample-time", "1e-3"}, dir.path());
  EXPECT_EQ(b.code, 2);
  EXPECT_EQ(b.err, "band: --law is required; " + laws + " (or give a SCENARIO)\n");
}

TEST(CliReachingTime, TheoremOnesConstantIsPrintedForBrlAlone) {
  // C is the cycloid's constant of BRL's reaching time (Theorem 1): no other law has it.
  TempDir dir;
  adrcsm::for_each_type(adrcsm::AllLaws<double>{}, [&]<class L>(std::type_identity<L>) {
    const std::string law = adrcsm::Describe<typename L::Params>::kKey;
    if (law == "brl") return;
    const json j = reaching(dir, {"--law", law, "--s0", "6", "--json"});
    EXPECT_FALSE(j.contains("brl_constant")) << law;
    const CliResult r = run_cli({"reaching-time", "--law", law, "--s0", "6"}, dir.path());
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out.find("Theorem 1"), std::string::npos) << law << ": " << r.out;
  });
  const CliResult brl = run_cli({"reaching-time", "--law", "brl", "--s0", "6"}, dir.path());
  EXPECT_NE(brl.out.find("Theorem 1 C = 1.07178"), std::string::npos) << brl.out;
}

TEST(CliReachingTime, BrlBelowTwoAMatchesTheoremOne) {
  TempDir dir;
  const json j =
      reaching(dir, {"--law", "brl", "--epsilon", "5", "--a", "0.5", "--s0", "0.3", "--json"});
  const double u0 = std::acos((0.3 - 0.5) / 0.5);
  const double expected = simpson(cycloid, u0, std::numbers::pi, 20000) / 5.0;
  EXPECT_LT(expected, brl_c() / 5.0);
  EXPECT_NEAR(j.at("analytic").get<double>(), expected, 1e-10);
  EXPECT_NEAR(j.at("numeric").get<double>(), j.at("analytic").get<double>(), 1e-8);
}

TEST(CliReachingTime, SprlHasNoClosedForm) {
  TempDir dir;
  const json j = reaching(dir, {"--law", "sprl", "--s0", "6", "--json"});
  EXPECT_TRUE(j.at("analytic").is_null()) << j.dump();
  EXPECT_EQ(j.at("kind"), "asymptotic");
}

TEST(CliReachingTime, CrlIsSZeroOverEpsilon) {
  TempDir dir;
  const json j = reaching(dir, {"--law", "crl", "--epsilon", "4", "--s0", "-3", "--json"});
  EXPECT_NEAR(j.at("analytic").get<double>(), 0.75, 1e-15);
  EXPECT_NEAR(j.at("numeric").get<double>(), 0.75, 1e-8);
}

TEST(CliReachingTime, NegativeEpsilonExitsTwoNamingTheFlagAndRange) {
  TempDir dir;
  const CliResult r =
      run_cli({"reaching-time", "--law", "brl", "--epsilon", "-1", "--json"}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("--epsilon"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(0, inf)"), std::string::npos) << r.err;
}

TEST(CliReachingTime, UnknownLawExitsTwo) {
  TempDir dir;
  const CliResult r = run_cli({"reaching-time", "--law", "xyz"}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--law"), std::string::npos) << r.err;
}

// --- band ----------------------------------------------------------------------------------

// `band --json` for PRL (eps = 100, alpha = 0.5) from s0 = 1 at the sample time T.
json prl_band_json(const char* sample_time) {
  TempDir dir;
  const CliResult r = run_cli({"band", "--law", "prl", "--epsilon", "100", "--alpha", "0.5",
                               "--sample-time", sample_time, "--s0", "1", "--json"},
                              dir.path());
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? json::parse(r.out) : json::object();
}

TEST(CliBand, PrintsTheIssueKeysAndThePrlClosedForm) {
  const json j = prl_band_json("0.001");
  for (const char* key : {"law", "sample_time", "disturbance", "band", "cycle", "samples_to_band",
                          "method", "sampled_safe", "settling"})
    EXPECT_TRUE(j.contains(key)) << key << " in " << j.dump();
  EXPECT_EQ(j.at("method"), "closed-form");
  EXPECT_EQ(j.at("cycle"), 2);
  EXPECT_NEAR(j.at("band").get<double>(), std::pow(100 * 0.001 / 2, 2.0), 1e-15);  // (eps T/2)^2
}

TEST(CliBand, ALawsOwnCycleNoteIsPrintedWithItsNumbers) {
  // The note comes from the law (Crl::euler_cycle_note), its numbers filled in; a disturbed
  // CRL and a law without a note get none.
  TempDir dir;
  auto note = [&](std::vector<std::string> args) {
    args.insert(args.begin(), "band");
    args.insert(args.end(), {"--sample-time", "0.001", "--s0", "1.03", "--json"});
    const CliResult r = run_cli(args, dir.path());
    EXPECT_EQ(r.code, 0) << r.err;
    const json j = json::parse(r.out);
    return j.contains("note") ? j.at("note").get<std::string>() : std::string();
  };
  EXPECT_EQ(note({"--law", "crl", "--epsilon", "100"}),
            "CRL's 2-cycle depends on the phase at which s arrives: its band lies between eps T / "
            "2 = 0.05 and eps T = 0.1; this s0 gives the value above");
  EXPECT_EQ(note({"--law", "crl", "--epsilon", "100", "--disturbance", "10"}).find("2-cycle"),
            std::string::npos);
  EXPECT_EQ(note({"--law", "erl", "--epsilon", "100"}), "");
  EXPECT_EQ(note({"--law", "gao", "--epsilon", "100", "--q", "10"}),
            "samples_to_band is the first sample inside the band; the orbit approaches the cycle "
            "by a factor (1 - q T)^2 every two samples");
}

TEST(CliBand, TheSampledSafeLawUnderALoadRestsAtTD) {
  TempDir dir;
  const CliResult r =
      run_cli({"band", "--law", "brl", "--epsilon", "100", "--a", "0.5", "--sample-time", "0.001",
               "--disturbance", "5", "--sampled-safe", "--json"},
              dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("settling"), "point");
  EXPECT_TRUE(j.at("cycle").is_null());
  EXPECT_NEAR(j.at("band").get<double>(), 0.005, 1e-15);
}

TEST(CliBand, TheZohMapTendsToTheEulerMapAsC1GoesToZero) {
  TempDir dir;
  const std::vector<std::string> brl{"band", "--law", "brl",    "--epsilon", "100", "--a", "0.5",
                                     "--s0", "1",     "--json", "--e2",      "0.5", "--c1"};
  auto band = [&](const std::string& c1) {
    std::vector<std::string> args = brl;
    args.push_back(c1);
    const CliResult r = run_cli(args, dir.path());
    EXPECT_EQ(r.code, 0) << r.err;
    return json::parse(r.out);
  };
  const CliResult euler =
      run_cli({"band", "--law", "brl", "--epsilon", "100", "--a", "0.5", "--s0", "1", "--json"},
              dir.path());
  ASSERT_EQ(euler.code, 0) << euler.err;
  const double e = json::parse(euler.out).at("band").get<double>();
  const json tiny = band("1e-9");
  EXPECT_EQ(tiny.at("model"), "zoh");
  EXPECT_NEAR(tiny.at("band").get<double>(), e, 1e-8 * e);
  // At c1 = 30 the e2 term widens BRL's 2-cycle (0.0103 against 0.00997 at 1 ms).
  EXPECT_GT(band("30").at("band").get<double>(), 1.02 * e);
}

TEST(CliBand, UnderALoadTheCapRestsAtGDAndTheSlopeLimitAtGDOverKappaT) {
  // Fixed points of the zoh map with e2 = 0 and s' = v + D: the deadbeat cap lands p on 0,
  // so s rests at G D (G = T (1 + c1 T / 2)); the slope limit takes p to (1 - kappa T) p, so
  // s = (1 - kappa T) s + G D, s = G D / (kappa T): the band grows as D / kappa.
  TempDir dir;
  const std::vector<std::string> base{
      "band", "--law",         "brl", "--epsilon",      "100",   "--a", "0.5", "--c1",
      "30",   "--disturbance", "5",   "--sampled-safe", "--json"};
  const double G = 1e-3 * (1 + 30 * 1e-3 / 2);
  const CliResult deadbeat = run_cli(base, dir.path());
  ASSERT_EQ(deadbeat.code, 0) << deadbeat.err;
  const json d = json::parse(deadbeat.out);
  EXPECT_EQ(d.at("settling"), "point");
  EXPECT_EQ(d.at("kappa"), 150.0) << "the rule: 5 c1";
  EXPECT_EQ(d.at("layer"), 0.0) << "no noise: the deadbeat cap";
  EXPECT_NEAR(d.at("band").get<double>(), G * 5, 1e-12);
  std::vector<std::string> limited = base;
  limited.insert(limited.end(), {"--kappa", "200"});
  const CliResult k = run_cli(limited, dir.path());
  ASSERT_EQ(k.code, 0) << k.err;
  const json kj = json::parse(k.out);
  EXPECT_FALSE(kj.contains("layer")) << "inf: the slope limit everywhere";
  EXPECT_NEAR(kj.at("band").get<double>(), G * 5 / (200 * 1e-3), 1e-9);
}

TEST(CliBand, NoiseShowsTheSlopeLimitsGainOnTheCommand) {
  // With sd 1e-4 on y': the deadbeat cap passes the noise to the command with gain 1/T, the
  // rule's cap (kappa 5 c1 within a layer of 3 sd) with gain kappa, about 1/7 of it.
  TempDir dir;
  auto noisy = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"band", "--law",   "brl",  "--epsilon",      "100",   "--a",
                                  "0.5",  "--s0",    "1",    "--c1",           "30",    "--e2",
                                  "1",    "--noise", "1e-4", "--sampled-safe", "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = run_cli(args, dir.path());
    EXPECT_EQ(r.code, 0) << r.err;
    return json::parse(r.out);
  };
  const json rule = noisy({}), deadbeat = noisy({"--layer", "0"});
  EXPECT_NEAR(rule.at("layer").get<double>(), 3e-4, 1e-15);
  const json& n = rule.at("noise");
  EXPECT_GT(n.at("p50").get<double>(), 0.0);
  EXPECT_GE(n.at("p95").get<double>(), n.at("p50").get<double>());
  EXPECT_EQ(n.at("samples"), 100000);
  const double ratio =
      deadbeat.at("noise").at("mean_du").get<double>() / n.at("mean_du").get<double>();
  EXPECT_GT(ratio, 5.0);
  EXPECT_LT(ratio, 10.0);
  EXPECT_EQ(noisy({}).dump(), rule.dump()) << "seeded: the same numbers again";
  EXPECT_NE(noisy({"--seed", "2"}).at("noise").at("p50"), n.at("p50"));
}

TEST(CliBand, TheMapFlagsAreCheckedTogether) {
  TempDir dir;
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--model", "zoh"}, "band: --model zoh needs --c1\n"},
      {{"--e2", "1"}, "band: --e2 is the zoh map's e2(0): give --c1 (and not --model euler)\n"},
      {{"--c1", "-1"}, "band: --c1 = -1 is outside the allowed range (0, inf)\n"},
      {{"--kappa", "100"},
       "band: --kappa belongs to the sampled-safe cap: give --sampled-safe "
       "with it\n"},
      {{"--sampled-safe", "--discretization", "implicit"},
       "band: choose one: --sampled-safe (the cap) or --discretization implicit, which never "
       "crosses the surface by itself\n"},
      {{"--c1", "30", "--noise", "-1"},
       "band: --noise = -1 is outside the allowed range [0, inf)\n"},
      {{"--sampled-safe", "--c1", "30", "--layer", "-1"},
       "band: --layer = -1 is outside the allowed range [0, inf]\n"},
      {{"--sampled-safe", "--layer", "1"},
       "band: --layer bounds where a finite kappa acts: give --kappa, or --c1 for the rule's "
       "kappa = 5 c1\n"},
      {{"--c1", "30", "--model", "euler"},
       "band: --c1 is the zoh map's surface slope: not with --model euler\n"},
      {{"--seed", "2"}, "band: --seed is the seed of --noise: give --noise with it\n"},
      {{"--noise", "1e-4", "--seed", "-1"},
       "band: --seed = -1 is outside the allowed range integer in [0, 9007199254740992]\n"}};
  for (const auto& [extra, err] : cases) {
    std::vector<std::string> args{"band", "--law", "brl"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = run_cli(args, dir.path());
    EXPECT_EQ(r.code, 2) << extra.front();
    EXPECT_EQ(r.err, err);
  }
}

// A scenario through an encoder and a noisy rate sensor: the rule resolves kappa and layer.
const std::string kNoisyBand =
    "name = \"nb\"\n" +
    adrcsm_test::nominal_tables("1.0", "signal = \"sine\"\n",
                                adrcsm_test::encoder_and_noisy_rate("1e-4")) +
    adrcsm_test::kSprlAndSafeBrl;

TEST(CliBand, AScenariosControllerIsTheSameRequestAsItsFlags) {
  // From the scenario: the law, the rule's kappa and layer, c1, T, s0 = e2(0) = 1 on the sine
  // from rest, and the rate noise; the same request spelt in flags gives the same JSON.
  TempDir dir;
  dir.write("nb.toml", kNoisyBand);
  const CliResult from =
      run_cli({"band", "nb.toml", "--controller", "BRL-safe", "--json"}, dir.path());
  ASSERT_EQ(from.code, 0) << from.err;
  const json f = json::parse(from.out);
  EXPECT_EQ(f.at("kappa"), 150.0);
  EXPECT_EQ(f.at("s0"), 1.0);
  EXPECT_EQ(f.at("e2"), 1.0);
  EXPECT_EQ(f.at("noise").at("sd"), 1e-4);
  const std::string layer = f.at("layer").dump();
  const CliResult flags =
      run_cli({"band",    "--law", "brl",     "--epsilon", "100",     "--a",  "0.5",
               "--c1",    "30",    "--e2",    "1",         "--s0",    "1",    "--sampled-safe",
               "--kappa", "150",   "--layer", layer,       "--noise", "1e-4", "--json"},
              dir.path());
  ASSERT_EQ(flags.code, 0) << flags.err;
  EXPECT_EQ(json::parse(flags.out), f);
  // The first controller by default; what the scenario gives is not a flag too.
  const CliResult first = run_cli({"band", "nb.toml", "--json"}, dir.path());
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_EQ(json::parse(first.out).at("law"), "sprl");
  const std::vector<std::pair<std::vector<std::string>, std::string>> refused{
      {{"--controller", "BRL"}, "band: --controller BRL: not in nb.toml (SPRL, BRL-safe)\n"},
      {{"--epsilon", "5"}, "band: --epsilon is given by the scenario (nb.toml)\n"},
      {{"--c1", "5"}, "band: --c1 is given by the scenario (nb.toml)\n"},
      {{"--channel", "joint5"}, "band: --channel joint5: the plant's channels are one, unnamed\n"}};
  for (const auto& [extra, err] : refused) {
    std::vector<std::string> args{"band", "nb.toml"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = run_cli(args, dir.path());
    EXPECT_EQ(r.code, 2) << extra.front();
    EXPECT_EQ(r.err, err);
  }
}

TEST(CliBand, GaoWithQTNotBelowOneIsAnalysedWithTheWarningCheckGives) {
  // The same sentence as `check` on a scenario (SamplingWarnings), and the map analysed.
  TempDir dir;
  const CliResult r = run_cli({"band", "--law", "gao", "--epsilon", "100", "--q", "1000",
                               "--sample-time", "0.001", "--json"},
                              dir.path());
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.err,
            "band: warning: q * sample_time = 1 is not below 1: Gao's law needs 1 - q T > 0\n");
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("warnings"),
            json::array({"q * sample_time = 1 is not below 1: Gao's law needs 1 - q T > 0"}));
  // q T = 1: s[k+1] = -eps T sgn(s[k]), a 2-cycle of band eps T from the first sample on.
  EXPECT_EQ(j.at("settling"), "cycle");
  EXPECT_NEAR(j.at("band").get<double>(), 0.1, 1e-15);
}

TEST(CliBand, AKnifeEdgeIsFlaggedWithTheGenericOrbitsBand) {
  const json j = prl_band_json("0.01");
  EXPECT_EQ(j.at("knife_edge"), true);
  EXPECT_EQ(j.at("band"), 0.25);
  EXPECT_NE(j.at("note").get<std::string>().find("a knife edge"), std::string::npos);
}

TEST(CliReachingTime, SampledSafeNeedsASampleTime) {
  TempDir dir;
  const CliResult r = run_cli({"reaching-time", "--law", "brl", "--sampled-safe"}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "reaching-time: --sampled-safe and --discretization act over one sample: give "
            "--sample-time\n");
}

}  // namespace

TEST(CliKeys, UpdateRewritesTheTablesOfAFileAndDictionaryListsTheKeys) {
  TempDir dir;
  const std::string doc =
      "intro\n<!-- adrcsm keys laws: generated, do not edit -->\n| old |\n"
      "<!-- end adrcsm keys laws -->\n";
  std::string all;
  for (const char* s :
       {"observers", "controller", "reference", "plants", "joint-pair", "sensor", "actuator"})
    all += std::string("<!-- adrcsm keys ") + s +
           ": generated, do not edit -->\n<!-- end adrcsm keys " + s + " -->\n";
  const auto path = dir.path() / "keys.md";
  adrcsm_test::write_file(path, doc + all);
  const CliResult r = run_cli({"keys", "--update", path.string()}, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string laws = run_cli({"keys", "laws"}, dir.path()).out;
  const std::string now = adrcsm_test::read_file(path);
  EXPECT_EQ(now.substr(0, now.find("<!-- end adrcsm keys laws")),
            "intro\n<!-- adrcsm keys laws: generated, do not edit -->\n" + laws);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".update-tmp"));
  // The file keeps its permissions; --update with --dictionary is refused, the file untouched.
  std::filesystem::permissions(
      path, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  adrcsm_test::write_file(path, doc + all);
  ASSERT_EQ(run_cli({"keys", "--update", path.string()}, dir.path()).code, 0);
  EXPECT_EQ(std::filesystem::status(path).permissions() & std::filesystem::perms::all,
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  const CliResult both = run_cli({"keys", "--update", path.string(), "--dictionary"}, dir.path());
  EXPECT_EQ(both.code, 2);
  EXPECT_EQ(both.err, "keys: choose one: --update or --dictionary\n");
  // What stands at the temporary name is not the command's to remove when it cannot write.
  adrcsm_test::write_file(path, doc + all);
  std::filesystem::create_directory(path.string() + ".update-tmp");
  const CliResult blocked = run_cli({"keys", "--update", path.string()}, dir.path());
  EXPECT_EQ(blocked.code, 1) << blocked.err;  // an output that failed
  EXPECT_TRUE(std::filesystem::is_directory(path.string() + ".update-tmp"));
  EXPECT_EQ(adrcsm_test::read_file(path), doc + all);
  // Without the markers the file is left as it was, and the error names the missing one.
  adrcsm_test::write_file(path, "no markers\n");
  const CliResult bad = run_cli({"keys", "--update", path.string()}, dir.path());
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "keys: no line <!-- adrcsm keys laws: generated, do not edit -->\n");
  EXPECT_EQ(adrcsm_test::read_file(path), "no markers\n");
  const std::string dict = run_cli({"keys", "--dictionary"}, dir.path()).out;
  EXPECT_NE(dict.find("\n\"\\\"brl\\\"\"\n"), std::string::npos) << dict;
  EXPECT_NE(dict.find("\n\"epsilon\"\n"), std::string::npos) << dict;
}
