// adrcsm: simulate ADRC-SM controllers on scenario files and reproduce the paper.
//
//   adrcsm run SCENARIO [-o DIR] [--set key=value ...] [--no-figures] [--decimate N] [--strict]
//   adrcsm check SCENARIO [--set key=value ...] [--strict]
//   adrcsm reaching-time --law brl --epsilon 5 --a 0.5 --s0 6 [--sampled-safe --sample-time T]
//                [--json]
//   adrcsm band --law brl --epsilon 100 --a 0.5 --sample-time 0.001 [--disturbance D]
//                [--s0 S] [--sampled-safe] [--json]
//   adrcsm reproduce [-o DIR] [--scenarios DIR]
//   adrcsm sweep SCENARIO --grid KEY=START:STOP:COUNT ... [--samples N --vary KEY=uniform(A,B)
//                [--seed S]] [--jobs J] [-o DIR] [--metric NAME[,NAME]] [--controllers NAME]
//                [--log] [--trace-run K]
//   adrcsm tune SCENARIO --free KEY=LO:HI ... --objective EXPR [--constraint EXPR ...]
//                [--controller NAME] [--vary KEY=DIST ... --samples N [--statistic p95]]
//                [--budget N] [--seed S] [--jobs J] [-o DIR]
//   adrcsm keys [SECTION]  (adrcsm help keys lists the sections)
//                the scenario key tables of docs/scenarios.md, from the descriptors
//   adrcsm keys --update docs/scenarios.md   rewrites those tables in place
//   adrcsm keys --dictionary                  every described name, as a libFuzzer dictionary
// Exit codes: 0 done, 1 a run stopped early or an output failed, 2 bad input.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/command_word.hpp"
#include "cli/keys.hpp"
#include "commands.hpp"
#include "report/output_dir.hpp"
#include "scenario/schema_docs.hpp"
#include "sweep/parallel.hpp"
#include "sweep/sweep.hpp"
#include "tune/tune.hpp"

#ifndef ADRCSM_SCENARIO_DIR
#define ADRCSM_SCENARIO_DIR "scenarios/paper"
#endif

namespace adrcsm::cli {
namespace {

// run SCENARIO and check SCENARIO.
Command run_command(CLI::App& app, const bool& quiet, bool check_only) {
  struct Flags {
    std::string scenario, out_dir, formats = "csv";
    std::vector<std::string> sets;
    bool no_figures = false, strict = false;
    long decimate = 1;
  };
  auto f = std::make_shared<Flags>();
  auto* cmd = check_only ? app.add_subcommand("check", "validate a scenario file")
                         : app.add_subcommand("run", "simulate a scenario and write its outputs");
  cmd->add_option("scenario", f->scenario, "scenario file (TOML)")->required();
  if (!check_only)
    cmd->add_option("-o,--output", f->out_dir, "output directory (default out/<scenario name>)");
  cmd->add_option("--set", f->sets, "override a scenario key: key=value")->take_all();
  if (!check_only) cmd->add_flag("--no-figures", f->no_figures, "skip the gnuplot figures");
  cmd->add_flag("--strict", f->strict, "sampling warnings are errors (exit status 2)");
  if (!check_only) {
    cmd->add_option("--decimate", f->decimate, "keep every N-th trace row")
        ->check(CLI::Range(1L, 1000000000L));
    cmd->add_option("--format", f->formats, "trace files: csv, mat or csv,mat (default csv)");
  }
  return {cmd, [f, &quiet, check_only] {
            const scenario::Scenario sc = scenario::load(f->scenario, f->sets);
            if (!sampling_ok(f->scenario, sc, f->strict)) return 2;
            if (check_only) {
              const std::size_t n = sc.reaching ? sc.reaching->laws.size() : sc.controllers.size();
              std::printf("%s: ok (%zu %s%s)\n", f->scenario.c_str(), n,
                          sc.reaching ? "reaching law" : "controller", n == 1 ? "" : "s");
              return 0;
            }
            run::RunOptions opt{f->out_dir.empty() ? std::filesystem::path("out") / sc.name
                                                   : std::filesystem::path(f->out_dir),
                                !f->no_figures, quiet, f->decimate};
            if (!trace_formats(f->formats, opt)) return 2;
            const run::RunOutcome outcome = run::run_scenario(sc, opt);
            if (!quiet)
              std::fprintf(stderr, "%s: outputs in %s\n", sc.name.c_str(), opt.out_dir.c_str());
            return outcome.ok ? 0 : 1;
          }};
}

Command reproduce_command(CLI::App& app, const bool& quiet) {
  struct Flags {
    std::string scenarios = ADRCSM_SCENARIO_DIR, out = "out/reproduction";
  };
  auto f = std::make_shared<Flags>();
  auto* cmd = app.add_subcommand("reproduce", "run every paper scenario and write report.md");
  cmd->add_option("-o,--output", f->out, "output directory");
  cmd->add_option("--scenarios", f->scenarios, "directory of scenario files");
  return {cmd, [f, &quiet] { return run::reproduce(f->scenarios, f->out, quiet); }};
}

Command sweep_command(CLI::App& app, const bool& quiet) {
  struct Flags {
    sweep::SweepOptions sw;
    std::string seed, out, formats = "csv";
    bool no_figures = false;
  };
  auto f = std::make_shared<Flags>();
  sweep::SweepOptions& sw = f->sw;
  auto* cmd = app.add_subcommand(
      "sweep", "run a scenario over a grid and/or Monte Carlo draws, at most " +
                   std::to_string(sweep::kMaxSweepRuns) +
                   " runs in all (the product of the --grid COUNTs and --samples)");
  cmd->add_option("scenario", sw.scenario, "scenario file (TOML)")->required();
  cmd->add_option(
         "--grid", sw.grids,
         "KEY=START:STOP:COUNT (inclusive, COUNT in [1, 1000000]); several make the product")
      ->take_all();
  cmd->add_option("--vary", sw.varies, "KEY=uniform(A,B) or KEY=normal(MEAN,SD)")->take_all();
  cmd->add_option("--samples", sw.samples,
                  "Monte Carlo draws per grid point; grid points x samples at most " +
                      std::to_string(sweep::kMaxSweepRuns))
      ->check(CLI::Range(1L, sweep::kMaxSweepRuns));
  cmd->add_option("--seed", f->seed,
                  "seed of the Monte Carlo streams, an integer in [0, 18446744073709551615] "
                  "(default 1)");
  cmd->add_option("--jobs", sw.jobs, "threads")->check(CLI::Range(1, sweep::kMaxJobs));
  cmd->add_option("--set", sw.sets, "override a scenario key in every run")->take_all();
  cmd->add_option("-o,--output", f->out, "output directory (default out/<scenario>-sweep)");
  cmd->add_option("--format", f->formats, "csv (default) or csv,mat: sweep.mat as well");
  cmd->add_option("--metric", sw.metrics,
                  "the metrics of summary.md, stats.json and the figures: names, several times "
                  "or comma-separated, or all (default steady_error,settling_time,"
                  "chattering_index)")
      ->take_all();
  cmd->add_option("--controllers", sw.controllers,
                  "the controllers that run (names, several times or comma-separated; default: "
                  "the one whose keys are swept when all are one controller's, else all)")
      ->take_all();
  cmd->add_flag("--log", sw.log, "log scales in the figures wherever the values are positive");
  cmd->add_option("--trace-run", sw.trace_run, "also write traces and figures of this run")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-figures", f->no_figures, "skip the figure");
  return {cmd, [f, cmd, &quiet] {
            sweep::SweepOptions& o = f->sw;
            if (cmd->count("--seed") > 0 && !parse_seed("sweep", f->seed, o.seed)) return 2;
            o.figures = !f->no_figures;
            run::RunOptions files;
            if (!trace_formats(f->formats, files)) return 2;
            if (!files.csv) {
              std::fprintf(stderr,
                           "sweep: --format %s: sweep.csv is always written; csv,mat adds "
                           "sweep.mat\n",
                           scenario::one_line(f->formats).c_str());
              return 2;
            }
            o.mat = files.mat;
            o.quiet = quiet || sweep::mpi_rank() != 0;
            o.out_dir = f->out.empty()
                            ? std::filesystem::path("out") / (o.scenario.stem().string() + "-sweep")
                            : std::filesystem::path(f->out);
            // The sweep's warnings are its own lines ("sweep: 3 of 20 runs stopped early").
            return print("sweep", sweep::run(o), "");
          }};
}

Command tune_command(CLI::App& app, const bool& quiet) {
  struct Flags {
    tune::TuneOptions tn;
    std::string seed, out;
    bool no_figures = false;
  };
  auto f = std::make_shared<Flags>();
  tune::TuneOptions& tn = f->tn;
  auto* cmd = app.add_subcommand(
      "tune",
      "find gains that minimise a formula in the metrics, under constraints (docs/tuning.md)");
  cmd->add_option("scenario", tn.scenario, "scenario file (TOML)")->required();
  cmd->add_option("--controller", tn.controller,
                  "the controller to tune (default: the scenario's only one)");
  cmd->add_option("--free", tn.frees,
                  "KEY=LO:HI[:log|:linear], a key to search in [LO, HI] (log by default when "
                  "LO > 0 and HI >= 100 LO); several")
      ->take_all();
  cmd->add_option("--objective", tn.objective,
                  "the formula to minimise in the metric names, e.g. \"itae + 1e-4*tv_u\"");
  cmd->add_option("--constraint", tn.constraints,
                  "\"LHS <= RHS\" or \"LHS >= RHS\" in the metric names, e.g. \"u_max_abs <= 50\"; "
                  "several")
      ->take_all();
  cmd->add_option("--vary", tn.varies, "KEY=uniform(A,B) or KEY=normal(MEAN,SD): robust tuning")
      ->take_all();
  cmd->add_option("--samples", tn.samples, "Monte Carlo draws per evaluation (the same for each)")
      ->check(CLI::Range(1L, sweep::kMaxSweepRuns));
  cmd->add_option("--statistic", tn.statistic,
                  "mean, p95 or max: how an evaluation's draws are reduced (default p95)");
  cmd->add_option("--budget", tn.budget, "evaluations in all (default 100)")
      ->check(CLI::Range(1L, sweep::kMaxSweepRuns));
  cmd->add_option("--seed", f->seed,
                  "seed of the Monte Carlo draws, an integer in [0, 18446744073709551615] "
                  "(default 1)");
  cmd->add_option("--jobs", tn.jobs, "threads for the draws of an evaluation")
      ->check(CLI::Range(1, sweep::kMaxJobs));
  cmd->add_option("--set", tn.sets, "override a scenario key in every run")->take_all();
  cmd->add_option("-o,--output", f->out, "output directory (default out/<scenario>-tune)");
  cmd->add_flag("--no-figures", f->no_figures, "skip the figures");
  return {cmd, [f, cmd, &quiet] {
            tune::TuneOptions& o = f->tn;
            if (cmd->count("--seed") > 0 && !parse_seed("tune", f->seed, o.seed)) return 2;
            o.figures = !f->no_figures;
            o.quiet = quiet;
            o.out_dir = f->out.empty()
                            ? std::filesystem::path("out") / (o.scenario.stem().string() + "-tune")
                            : std::filesystem::path(f->out);
            return print("tune", tune::run(o), "");
          }};
}

Command keys_command(CLI::App& app) {
  struct Flags {
    std::string section, update;
    bool dictionary = false;
  };
  auto f = std::make_shared<Flags>();
  auto* cmd = app.add_subcommand("keys", "print the scenario key tables (Markdown)");
  cmd->add_option("section", f->section,
                  scenario::join(scenario::schema_sections()) + " (default: all)");
  cmd->add_flag("--dictionary", f->dictionary,
                "print every key, type and choice as a libFuzzer dictionary instead");
  cmd->add_option("--update", f->update,
                  "rewrite the generated tables of this Markdown file (docs/scenarios.md)");
  return {cmd, [f, cmd] {
            return keys(cmd->count("section") > 0 ? &f->section : nullptr, f->dictionary,
                        cmd->count("--update") > 0 ? &f->update : nullptr);
          }};
}

}  // namespace
}  // namespace adrcsm::cli

int main(int argc, char** argv) {
  using namespace adrcsm;
  using namespace adrcsm::cli;
  // First, before any thread: Ctrl-C and SIGTERM take this process's staging folders along.
  report::remove_staging_on_signals();
  sweep::MpiSession mpi(&argc, &argv);
  CLI::App app{"adrcsm: active disturbance rejection control with sliding modes", "adrcsm"};
  app.require_subcommand(1);
  app.fallthrough();  // --quiet works before or after the subcommand
  app.set_version_flag("--version", std::string("adrcsm ") + ADRCSM_VERSION,
                       "print the version and exit");
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "no progress lines on stderr");
  const Command commands[] = {run_command(app, quiet, false), run_command(app, quiet, true),
                              reaching_time_command(app),     band_command(app),
                              reproduce_command(app, quiet),  sweep_command(app, quiet),
                              tune_command(app, quiet),       keys_command(app)};

  if (const auto early = command_word(app, argc, argv)) return *early;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (const Command& c : commands)
      if (c.app->parsed()) return c.action();
    return 2;  // require_subcommand(1): not reached
  } catch (const scenario::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adrcsm: %s\n", e.what());
    return 1;
  }
}
