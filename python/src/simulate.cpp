// adrcsm Python module: scenarios from a path or a dict, simulated in memory.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "report/writers.hpp"
#include "run/run.hpp"
#include "scenario/error.hpp"
#include "scenario/nesting.hpp"
#include "scenario/scenario.hpp"
#include "sim/run_types.hpp"
#include "sim/trace_columns.hpp"
#include "sweep/parallel.hpp"
#include "sweep/sweep.hpp"
#include "tune/tune.hpp"

namespace adrcsm::python {
namespace py = pybind11;
namespace {

// --- dict -> TOML ----------------------------------------------------------------------

toml::table to_toml_table(const py::dict& dict, const std::string& where, std::size_t depth);
toml::array to_toml_array(const py::handle& list, const std::string& where, std::size_t depth);

[[noreturn]] void not_a_value(const py::handle& v, const std::string& where, const char* why) {
  throw py::type_error("scenario dict: " + (where.empty() ? std::string("top level") : where) +
                       ": a " + std::string(py::str(v.get_type().attr("__name__"))) + " " + why);
}

/// A dict or list that would nest deeper than scenario::kMaxNesting, the depth every
/// scenario reader allows (one that contains itself would never end): refused before the
/// conversion recurses into it, with its key path.
[[noreturn]] void too_deep(const std::string& where) {
  throw py::value_error(scenario::nesting_message("scenario dict: " + where) +
                        " (does it contain itself?)");
}

std::int64_t to_int64(const py::handle& v, const std::string& where) {
  try {
    return v.cast<std::int64_t>();
  } catch (const py::cast_error&) {
    not_a_value(v, where, "does not fit TOML's 64-bit integers");
  }
}

/// Hands the TOML value of the Python value v (at key path `where`, for errors, in tables
/// and arrays `depth` levels deep) to add: bool, int, float, str, dict, list or tuple, and
/// numpy's scalars and 0-d arrays by their dtype (bool, integer or float). A dict or list is
/// one level more, as a table header's or a dotted key's part is in the text.
template <class Add>
void add_value(const py::handle& v, const std::string& where, std::size_t depth, Add&& add) {
  const bool container =
      py::isinstance<py::dict>(v) || py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v);
  if (container && depth + 1 > scenario::kMaxNesting) too_deep(where);
  if (py::isinstance<py::bool_>(v)) {
    add(v.cast<bool>());
  } else if (py::isinstance<py::int_>(v)) {
    add(to_int64(v, where));
  } else if (py::isinstance<py::float_>(v)) {
    add(v.cast<double>());
  } else if (py::isinstance<py::str>(v)) {
    add(v.cast<std::string>());
  } else if (py::isinstance<py::dict>(v)) {
    add(to_toml_table(v.cast<py::dict>(), where, depth + 1));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    add(to_toml_array(v, where, depth + 1));
  } else if (py::hasattr(v, "dtype") && py::hasattr(v, "ndim") && v.attr("ndim").cast<int>() == 0) {
    const std::string kind = py::str(v.attr("dtype").attr("kind"));
    const py::object item = v.attr("item")();  // the Python bool, int or float
    if (kind == "b" || kind == "i" || kind == "u" || kind == "f")
      add_value(item, where, depth, std::forward<Add>(add));
    else
      not_a_value(v, where, "is not a TOML value (use bool, int, float, str, list or dict)");
  } else {
    not_a_value(v, where, "is not a TOML value (use bool, int, float, str, list or dict)");
  }
}

toml::table to_toml_table(const py::dict& dict, const std::string& where, std::size_t depth) {
  toml::table t;
  for (const auto& item : dict) {
    if (!py::isinstance<py::str>(item.first))
      throw py::type_error("scenario dict: " + (where.empty() ? "top level" : where) +
                           ": keys must be strings");
    const std::string key = item.first.cast<std::string>();
    add_value(item.second, where.empty() ? key : where + "." + key, depth,
              [&](auto&& x) { t.insert_or_assign(key, std::forward<decltype(x)>(x)); });
  }
  return t;
}

toml::array to_toml_array(const py::handle& list, const std::string& where, std::size_t depth) {
  toml::array a;
  std::size_t i = 0;
  for (const auto& item : list)
    add_value(item, where + "[" + std::to_string(i++) + "]", depth,
              [&](auto&& x) { a.push_back(std::forward<decltype(x)>(x)); });
  return a;
}

std::string dict_to_toml(const py::dict& d) {
  std::ostringstream os;
  os << to_toml_table(d, "", 0) << '\n';
  return os.str();
}

/// A Python value as the text of a TOML value, as `--set key=VALUE` reads it: strings
/// quoted, lists as arrays; a dict is refused.
std::string value_text(const py::handle& v, const std::string& key) {
  if (py::isinstance<py::dict>(v))
    throw py::type_error("overrides: " + key + ": a dict is not a value; set its keys one by one");
  if (v.is_none()) throw py::type_error("overrides: " + key + ": None is not a value");
  toml::table t;
  add_value(v, key, 0, [&](auto&& x) { t.insert_or_assign("v", std::forward<decltype(x)>(x)); });
  std::ostringstream os;
  os << t;
  const std::string text = os.str();  // "v = VALUE"
  return text.substr(text.find('=') + 2);
}

/// "key=value" overrides from a list of such strings or a dict {key: value}.
std::vector<std::string> override_list(const py::object& overrides) {
  std::vector<std::string> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& item : overrides.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        throw py::type_error("overrides: keys must be strings");
      const std::string key = item.first.cast<std::string>();
      out.push_back(key + "=" + value_text(item.second, key));
    }
    return out;
  }
  if (py::isinstance<py::str>(overrides) || !py::hasattr(overrides, "__iter__"))
    throw py::type_error("overrides must be a list of 'key=value' strings or a dict");
  for (const auto& item : overrides) {
    if (!py::isinstance<py::str>(item))
      throw py::type_error("overrides: a list of 'key=value' strings, not of " +
                           std::string(py::str(item.get_type().attr("__name__"))));
    out.push_back(item.cast<std::string>());
  }
  return out;
}

scenario::Scenario load(const py::object& scenario, const std::vector<std::string>& overrides) {
  try {
    if (py::isinstance<py::dict>(scenario))
      return scenario::load_text(dict_to_toml(scenario.cast<py::dict>()), "<dict>", overrides);
    const std::string path = py::str(py::module_::import("os").attr("fsdecode")(scenario));
    return scenario::load(path, overrides);
  } catch (const scenario::ScenarioError& e) {
    throw py::value_error(e.what());
  }
}

// --- In-memory traces ----------------------------------------------------------------------

py::array_t<double> to_array(std::vector<double>&& v) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(owned->size())}, {sizeof(double)},
                             owned->data(), free_it);
}

py::object metric_or_none(double v) {
  return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
}

/// metrics.json's metrics object of one channel.
py::dict metrics_dict(const sim::Metrics& m) {
  py::dict d;
  for (const auto& name : report::metric_names())
    d[name.c_str()] = metric_or_none(report::metric_value(m, name));
  d["samples"] = m.samples;
  return d;
}

/// A count as its digits (no exponent), for bytes and samples.
std::string count_text(double v) {
  std::ostringstream os;
  os.precision(0);
  os << std::fixed << v;
  return os.str();
}

/// Refuses, before anything is allocated, traces of sc's run, keeping every decimate-th of
/// `samples` rows, that would take more than max_bytes: each controller's channels hold
/// kTraceColumns doubles a row. The message names the samples, the bytes, and the decimate
/// that fits.
void check_trace_bytes(const scenario::Scenario& sc, long samples, long decimate,
                       double max_bytes) {
  const double channels = static_cast<double>(sc.controllers.size() * sc.channel_names.size());
  const double row_bytes = channels * static_cast<double>(std::size(sim::kTraceColumns)) *
                           static_cast<double>(sizeof(double));
  auto rows = [&](double d) { return std::ceil(static_cast<double>(samples) / d); };
  const double bytes = rows(static_cast<double>(decimate)) * row_bytes;
  if (bytes <= max_bytes) return;
  std::string message = "simulate: the traces would take " + count_text(bytes) + " bytes (" +
                        count_text(rows(static_cast<double>(decimate))) + " rows of " +
                        count_text(static_cast<double>(samples)) +
                        " samples with decimate=" + std::to_string(decimate) + ", x " +
                        std::to_string(std::size(sim::kTraceColumns)) + " columns x 8 bytes x " +
                        count_text(channels) + " controller channel" + (channels == 1 ? "" : "s") +
                        "), more than max_trace_bytes = " + count_text(max_bytes) + "; ";
  const double fit_rows = std::floor(max_bytes / row_bytes);  // the rows that fit
  if (fit_rows >= 1)
    message += "decimate=" + count_text(std::ceil(static_cast<double>(samples) / fit_rows)) +
               " keeps a trace that fits (every sample still goes into the metrics), or ";
  throw py::value_error(message + "raise max_trace_bytes (None: no limit)");
}

py::dict simulate(const py::object& scenario, const py::object& overrides, long decimate,
                  const py::object& max_trace_bytes) {
  if (decimate < 1) throw py::value_error("decimate must be >= 1");
  double max_bytes = std::numeric_limits<double>::infinity();
  if (!max_trace_bytes.is_none()) {
    if (!py::isinstance<py::int_>(max_trace_bytes) || py::isinstance<py::bool_>(max_trace_bytes))
      throw py::type_error("max_trace_bytes must be an int or None");
    max_bytes = max_trace_bytes.cast<double>();
    if (max_bytes < 0) throw py::value_error("max_trace_bytes must be >= 0 (None: no limit)");
  }
  const scenario::Scenario sc = load(scenario, override_list(overrides));
  if (sc.reaching)
    throw py::value_error(sc.file.string() +
                          ": a [reaching] scenario; simulate() runs closed loops (use the laws' "
                          "reaching_time() and numeric_reaching_time())");
  const long samples = sim::sample_count(sc.simulation);
  check_trace_bytes(sc, samples, decimate, max_bytes);
  sim::ScenarioTraces traces(sc.controllers.size(), samples, decimate);
  std::vector<report::ControllerResult> results;
  // Ctrl-C: every kSignalRows rows the GIL is taken back for PyErr_CheckSignals(); a pending
  // KeyboardInterrupt (or a signal handler's exception) ends the run by Interrupted, and is
  // raised once the GIL is held again. Python runs its handlers on the main thread only, so
  // runs on other threads never wait for the GIL.
  struct Interrupted {};
  constexpr long kSignalRows = 1 << 14;
  const py::module_ threading = py::module_::import("threading");
  const bool main_thread = threading.attr("current_thread")().is(threading.attr("main_thread")());
  long rows_seen = 0;
  try {
    py::gil_scoped_release release;
    results = run::simulate_scenario(sc, nullptr, 1, true,
                                     [&](std::size_t ctl, int channel, const sim::TraceRow& row) {
                                       traces.add(ctl, channel, row);
                                       if (main_thread && ++rows_seen % kSignalRows == 0) {
                                         py::gil_scoped_acquire gil;
                                         if (PyErr_CheckSignals() != 0) throw Interrupted{};
                                       }
                                     });
  } catch (const Interrupted&) {
    throw py::error_already_set();
  }
  py::list controllers;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const report::ControllerResult& r = results[i];
    py::dict ctl;
    ctl["name"] = r.name;
    ctl["law"] = r.law;
    ctl["observer"] = r.observer;
    ctl["sampled_safe"] = r.sampled.safe;
    ctl["kappa"] = r.sampled.kappa;
    ctl["layer"] = r.sampled.layer;
    ctl["discretization"] =
        r.sampled.discretization == LawDiscretization::kImplicit ? "implicit" : "explicit";
    ctl["completed"] = r.status.ok();
    ctl["stopped"] = r.status.ok() ? py::object(py::none()) : py::object(py::str(r.status.message));
    ctl["reason"] = sim::reason_key(r.status.reason);
    py::list channels;
    for (std::size_t c = 0; c < r.channels.size(); ++c) {
      py::dict trace;
      sim::TraceColumns& cols = traces.at(i, c);
      for (std::size_t k = 0; k < std::size(sim::kTraceColumns); ++k)
        trace[sim::kTraceColumns[k].name] = to_array(std::move(cols.column[k]));
      py::dict ch;
      ch["name"] = r.channels[c].channel;
      ch["trace"] = trace;
      ch["metrics"] = metrics_dict(r.channels[c].metrics);
      channels.append(ch);
    }
    ctl["channels"] = channels;
    controllers.append(ctl);
  }
  py::dict out;
  out["scenario"] = sc.name;
  out["band"] = results.empty() ? py::object(py::none()) : metric_or_none(results.front().band);
  out["controllers"] = controllers;
  return out;
}

/// command(opt) (sweep::run, tune::run), quiet, without the GIL: bad input or a refused folder
/// raise ValueError, warnings and failures go to sys.stderr as the command prints them; 0 or 1.
template <class Options, class Command>
int run_command(Options& opt, const char* name, Command command) {
  opt.quiet = true;
  run::Outcome out;
  try {
    py::gil_scoped_release release;
    out = command(opt);
  } catch (const std::exception& e) {  // the output folder refused, a write failed
    throw py::value_error(std::string(name) + ": " + e.what());
  }
  if (out.status == run::Outcome::Status::kBadInput)
    throw py::value_error(std::string(name) + ": " + out.message);
  const py::object write = py::module_::import("sys").attr("stderr").attr("write");
  if (!out.ok() && !out.message.empty()) out.warnings.push_back(out.message);
  for (const std::string& w : out.warnings) write(std::string(name) + ": " + w + "\n");
  return out.exit_code();
}

/// The command's refusal of a --jobs outside [1, sweep::kMaxJobs], for `jobs`.
void check_jobs(const char* name, long long jobs) {
  if (jobs < 1 || jobs > sweep::kMaxJobs)
    throw py::value_error(std::string(name) + ": jobs: Value " + std::to_string(jobs) +
                          " not in range 1 to " + std::to_string(sweep::kMaxJobs));
}

/// sweep::run on a scenario file into out_dir; raises ValueError with the sweep's message on
/// bad input; returns the exit code (0 done, 1 a run stopped early).
int sweep(const std::string& scenario_file, const py::object& sets,
          const std::vector<std::string>& grids, const std::vector<std::string>& varies,
          long samples, std::uint64_t seed, int jobs, const std::string& out_dir,
          const std::vector<std::string>& metrics, const std::vector<std::string>& controllers,
          bool figures, bool log) {
  check_jobs("sweep", jobs);
  sweep::SweepOptions opt;
  opt.scenario = scenario_file;
  opt.sets = override_list(sets);
  opt.grids = grids;
  opt.varies = varies;
  opt.samples = samples;
  opt.seed = seed;
  opt.jobs = jobs;
  opt.out_dir = out_dir;
  opt.metrics = metrics;
  opt.controllers = controllers;
  opt.figures = figures;
  opt.log = log;
  return run_command(opt, "sweep", [](const sweep::SweepOptions& o) { return sweep::run(o); });
}

/// tune::run on a scenario file into out_dir; raises ValueError with the tune's message on
/// bad input; returns the exit code (0 done, 1 no evaluation met every constraint).
int tune(const std::string& scenario_file, const std::vector<std::string>& frees,
         const std::string& objective, const std::vector<std::string>& constraints,
         const std::string& controller, const py::object& sets,
         const std::vector<std::string>& varies, long samples, const std::string& statistic,
         long budget, std::uint64_t seed, int jobs, const std::string& out_dir, bool figures) {
  check_jobs("tune", jobs);
  if (budget < 1) throw py::value_error("tune: budget must be >= 1");
  if (samples < 0) throw py::value_error("tune: samples must be >= 0");
  tune::TuneOptions opt;
  opt.scenario = scenario_file;
  opt.frees = frees;
  opt.objective = objective;
  opt.constraints = constraints;
  opt.controller = controller;
  opt.sets = override_list(sets);
  opt.varies = varies;
  opt.samples = samples;
  opt.statistic = statistic;
  opt.budget = budget;
  opt.seed = seed;
  opt.jobs = jobs;
  opt.out_dir = out_dir;
  opt.figures = figures;
  return run_command(opt, "tune", [](const tune::TuneOptions& o) { return tune::run(o); });
}

}  // namespace

void bind_simulator(py::module_& m) {
  m.def(
      "to_toml", [](const py::dict& d) { return dict_to_toml(d); }, py::arg("scenario"),
      "The scenario dict as the TOML text simulate() reads; errors in a dict name lines of it");
  m.def("_simulate", &simulate, py::arg("scenario"), py::arg("overrides") = py::none(),
        py::arg("decimate") = 1, py::arg("max_trace_bytes") = py::none());
  m.attr("_MAX_JOBS") = sweep::kMaxJobs;
  m.def("_sweep", &sweep, py::arg("scenario"), py::arg("sets"), py::arg("grids"), py::arg("varies"),
        py::arg("samples"), py::arg("seed"), py::arg("jobs"), py::arg("out_dir"),
        py::arg("metrics"), py::arg("controllers"), py::arg("figures"), py::arg("log"));
  m.def("_tune", &tune, py::arg("scenario"), py::arg("frees"), py::arg("objective"),
        py::arg("constraints"), py::arg("controller"), py::arg("sets"), py::arg("varies"),
        py::arg("samples"), py::arg("statistic"), py::arg("budget"), py::arg("seed"),
        py::arg("jobs"), py::arg("out_dir"), py::arg("figures"));
}

}  // namespace adrcsm::python
