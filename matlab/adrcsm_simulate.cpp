// adrcsm_simulate: the simulator in MATLAB and Octave (docs/matlab.md). Written to the MEX
// API; the build makes it for Octave.
//
//   r = adrcsm_simulate(scenario)
//   r = adrcsm_simulate(scenario, {'key=value', ...})
//   r = adrcsm_simulate(scenario, ..., 'decimate', N)
//
// scenario: a scenario file's path, or a struct with the file's structure (controllers as a
// struct array in `controller`; a 1x1 struct there is one controller). r has one field per
// controller (its name made a MATLAB name), each a struct with name, law, observer,
// completed, stopped (the reason, '' when completed), trace (a struct of column vectors, the
// trace CSV's columns; with 'decimate', N every N-th row from the first, as adrcsm run
// --decimate N) and metrics (metrics.json's keys, NaN where undefined, from every sample);
// on a multi-channel plant `channels`, a struct array of name, trace and metrics (trace and
// metrics are then the first channel's). Scenario errors are MATLAB errors with the
// FILE:LINE text of `adrcsm check`. A struct nested more than kMaxNesting levels, a sparse
// or complex number and a char array of more than one row are errors naming the field.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "mex.h"
#include "report/mat.hpp"
#include "report/writers.hpp"
#include "run/run.hpp"
#include "scenario/error.hpp"
#include "scenario/nesting.hpp"
#include "scenario/scenario.hpp"
#include "sim/trace_columns.hpp"

namespace {

using adrcsm::sim::TraceColumns;

/// A bad input: its message becomes the MATLAB error, raised after every C++ object is gone.
struct BadInput : std::exception {
  explicit BadInput(std::string m) : message(std::move(m)) {}
  const char* what() const noexcept override { return message.c_str(); }
  std::string message;
};

/// Refuses what the MEX API would read as another value: a sparse array (its data are the
/// nonzeros alone), a complex number (the real part) and a char array of more than one row
/// (read column by column). `what` names the argument or field.
void check_plain(const mxArray* a, const std::string& what) {
  if (mxIsSparse(a)) throw BadInput(what + " must be a full array, not sparse");
  if (mxIsComplex(a)) throw BadInput(what + " must be real, not complex");
  if (mxIsChar(a) && (mxGetNumberOfDimensions(a) > 2 || mxGetM(a) > 1))
    throw BadInput(what + " must be a text of one row, not a char array of " +
                   std::to_string(mxGetM(a)) + " rows");
}

/// The text of a char row (`what` names it in the error).
std::string text_of(const mxArray* a, const std::string& what) {
  check_plain(a, what);
  char* c = mxIsChar(a) ? mxArrayToString(a) : nullptr;
  if (!c) throw BadInput(what + " must be a text (a char row)");
  std::string s(c);
  mxFree(c);
  return s;
}

/// A field path for an error, cut in the middle when it is very long.
std::string shown_path(const std::string& where) {
  constexpr std::size_t kKeep = 60;
  if (where.size() <= 2 * kKeep + 5) return where;
  return where.substr(0, kKeep) + " ... " + where.substr(where.size() - kKeep);
}

/// A value nested `depth` levels below the scenario struct (each struct and each array, cell
/// or struct array is one) is refused past kMaxNesting, before it is read further.
void check_depth(std::size_t depth, const std::string& where) {
  using adrcsm::scenario::kMaxNesting;
  if (depth > kMaxNesting)
    throw BadInput("scenario struct: " + shown_path(where) + ": nested more than " +
                   std::to_string(kMaxNesting) + " levels deep; allowed: at most " +
                   std::to_string(kMaxNesting) +
                   " levels of structs and arrays (a struct array or cell is one, each of its "
                   "structs one more)");
}

/// The keys whose value the scenario wants as an array of tables ([[controller]]): a 1x1
/// struct there is an array of one.
bool array_of_tables(const std::string& where) {
  return where == "controller" || where == "target" || where == "reaching.laws";
}

toml::table to_table(const mxArray* s, std::size_t index, const std::string& where,
                     std::size_t depth);
toml::array cell_array(const mxArray* a, const std::string& where, std::size_t depth);

/// A MATLAB number as TOML: an integer where it is one (|v| <= 2^53), else a float.
template <class Add>
void add_number(double v, Add&& add) {
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) <= 9007199254740992.0)
    add(static_cast<std::int64_t>(v));
  else
    add(v);
}

/// Hands the TOML value of the MATLAB value a (at key path `where`, in a table `depth` levels
/// below the scenario struct) to add.
template <class Add>
void add_value(const mxArray* a, const std::string& where, std::size_t depth, Add&& add) {
  check_plain(a, "scenario struct: " + shown_path(where));
  if (mxIsChar(a)) {
    add(text_of(a, "scenario struct: " + shown_path(where)));
  } else if (mxIsStruct(a)) {
    const std::size_t n = mxGetNumberOfElements(a);
    if (n == 1 && !array_of_tables(where)) {
      check_depth(depth + 1, where);
      add(to_table(a, 0, where, depth + 1));
    } else {
      check_depth(depth + 2, where);
      toml::array arr;
      for (std::size_t i = 0; i < n; ++i)
        arr.push_back(to_table(a, i, where + "(" + std::to_string(i + 1) + ")", depth + 2));
      add(std::move(arr));
    }
  } else if (mxIsLogical(a) && mxGetNumberOfElements(a) == 1) {
    add(mxIsLogicalScalarTrue(a));
  } else if (mxIsDouble(a)) {
    const std::size_t n = mxGetNumberOfElements(a);
    const double* v = mxGetPr(a);
    if (n == 1) {
      add_number(v[0], add);
    } else {
      check_depth(depth + 1, where);
      toml::array arr;
      for (std::size_t i = 0; i < n; ++i) add_number(v[i], [&](auto x) { arr.push_back(x); });
      add(std::move(arr));
    }
  } else if (mxIsCell(a)) {
    check_depth(depth + 1, where);
    add(cell_array(a, where, depth + 1));
  } else {
    throw BadInput("scenario struct: " + where + ": a " + mxGetClassName(a) +
                   " is not a scenario value (use char, double, logical, struct or cell)");
  }
}

// Not a template (nor is to_table): add_value's instantiations stay two, whatever the nesting.
// `depth`: the array's (cell_array) or the table's (to_table) levels below the scenario
// struct, which add_value checked before the call.
toml::array cell_array(const mxArray* a, const std::string& where, std::size_t depth) {
  toml::array arr;
  for (std::size_t i = 0; i < mxGetNumberOfElements(a); ++i)
    add_value(mxGetCell(a, i), where + "{" + std::to_string(i + 1) + "}", depth,
              [&](auto&& x) { arr.push_back(std::forward<decltype(x)>(x)); });
  return arr;
}

toml::table to_table(const mxArray* s, std::size_t index, const std::string& where,
                     std::size_t depth) {
  toml::table t;
  for (int f = 0; f < mxGetNumberOfFields(s); ++f) {
    const std::string key = mxGetFieldNameByNumber(s, f);
    const mxArray* v = mxGetFieldByNumber(s, index, f);
    if (!v) continue;
    add_value(v, where.empty() ? key : where + "." + key, depth,
              [&](auto&& x) { t.insert_or_assign(key, std::forward<decltype(x)>(x)); });
  }
  return t;
}

adrcsm::scenario::Scenario load(const mxArray* scenario, const std::vector<std::string>& sets) {
  try {
    if (mxIsStruct(scenario)) {
      if (mxGetNumberOfElements(scenario) != 1)
        throw BadInput("adrcsm_simulate(scenario): the scenario struct must be 1x1");
      std::ostringstream os;
      os << to_table(scenario, 0, "", 0) << '\n';
      return adrcsm::scenario::load_text(os.str(), "<struct>", sets);
    }
    if (!mxIsChar(scenario)) throw BadInput("adrcsm_simulate(scenario): a file name or a struct");
    return adrcsm::scenario::load(text_of(scenario, "adrcsm_simulate(scenario): the file name"),
                                  sets);
  } catch (const adrcsm::scenario::ScenarioError& e) {
    throw BadInput(e.what());
  }
}

mxArray* column(const std::vector<double>& v) {
  mxArray* a = mxCreateDoubleMatrix(v.size(), 1, mxREAL);
  std::copy(v.begin(), v.end(), mxGetPr(a));
  return a;
}

mxArray* trace_struct(const TraceColumns& t) {
  std::vector<const char*> names;
  for (const auto& c : adrcsm::sim::kTraceColumns) names.push_back(c.name);
  mxArray* s = mxCreateStructMatrix(1, 1, static_cast<int>(names.size()), names.data());
  for (std::size_t i = 0; i < names.size(); ++i)
    mxSetFieldByNumber(s, 0, static_cast<int>(i), column(t.column[i]));
  return s;
}

mxArray* metrics_struct(const adrcsm::sim::Metrics& m) {
  std::vector<std::string> keys = adrcsm::report::metric_names();
  keys.push_back("samples");
  std::vector<const char*> names;
  for (const auto& k : keys) names.push_back(k.c_str());
  mxArray* s = mxCreateStructMatrix(1, 1, static_cast<int>(names.size()), names.data());
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    const double v = adrcsm::report::metric_value(m, keys[i]);
    mxSetFieldByNumber(s, 0, static_cast<int>(i), mxCreateDoubleScalar(std::isfinite(v) ? v : NAN));
  }
  mxSetFieldByNumber(s, 0, static_cast<int>(keys.size() - 1),
                     mxCreateDoubleScalar(static_cast<double>(m.samples)));
  return s;
}

/// The largest 'decimate', as adrcsm run --decimate.
constexpr double kMaxDecimate = 1e9;

/// N of 'decimate', N: an integer in [1, kMaxDecimate].
long decimate_of(const mxArray* a) {
  const std::string allowed = "an integer in [1, 1000000000]";
  check_plain(a, "adrcsm_simulate: decimate");
  if (!mxIsNumeric(a) || mxGetNumberOfElements(a) != 1)
    throw BadInput("adrcsm_simulate: decimate must be " + allowed);
  const double v = mxGetScalar(a);
  if (!(v >= 1 && v <= kMaxDecimate) || v != std::floor(v)) {
    char got[32];
    std::snprintf(got, sizeof got, "%.17g", v);
    throw BadInput("adrcsm_simulate: decimate = " + std::string(got) + " is not " + allowed);
  }
  return static_cast<long>(v);
}

mxArray* simulate(int nrhs, const mxArray* prhs[]) {
  const char* usage = "r = adrcsm_simulate(scenario [, {'key=value', ...}] [, 'decimate', N])";
  if (nrhs < 1) throw BadInput(usage);
  std::vector<std::string> sets;
  int next = 1;
  if (nrhs > 1 && mxIsCell(prhs[1])) {
    for (std::size_t i = 0; i < mxGetNumberOfElements(prhs[1]); ++i)
      sets.push_back(text_of(mxGetCell(prhs[1], i), "adrcsm_simulate: override " +
                                                        std::to_string(i + 1) + " ('key=value')"));
    next = 2;
  }
  long decimate = 1;
  for (; next < nrhs; next += 2) {
    const std::string option = text_of(
        prhs[next],
        "adrcsm_simulate: argument " + std::to_string(next + 1) +
            (next == 1 ? " (a cell of 'key=value' or an option name)" : " (an option name)"));
    if (option != "decimate")
      throw BadInput("adrcsm_simulate: no option '" + option + "'; the options are: decimate");
    if (next + 1 == nrhs) throw BadInput("adrcsm_simulate: 'decimate' needs a value (N)");
    decimate = decimate_of(prhs[next + 1]);
  }
  const adrcsm::scenario::Scenario sc = load(prhs[0], sets);
  if (sc.reaching)
    throw BadInput(sc.file.string() + ": a [reaching] scenario; adrcsm_simulate runs closed loops");
  adrcsm::sim::ScenarioTraces traces(sc.controllers.size(),
                                     adrcsm::sim::sample_count(sc.simulation), decimate);
  const auto results = adrcsm::run::simulate_scenario(
      sc, nullptr, 1, true, [&](std::size_t c, int channel, const adrcsm::sim::TraceRow& row) {
        traces.add(c, channel, row);
      });
  // Names that become the same MATLAB name ("BRL-1", "BRL_1") get _2, _3, ...
  std::vector<std::string> names;
  for (const auto& r : results) names.push_back(r.name);
  const std::vector<std::string> fields = adrcsm::report::mat_names(names);
  std::vector<const char*> field_names;
  for (const auto& f : fields) field_names.push_back(f.c_str());
  mxArray* out =
      mxCreateStructMatrix(1, 1, static_cast<int>(field_names.size()), field_names.data());
  static const char* ctl_fields[] = {"name",    "law",   "observer", "completed",
                                     "stopped", "trace", "metrics",  "channels"};
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    mxArray* c = mxCreateStructMatrix(1, 1, 8, ctl_fields);
    mxSetField(c, 0, "name", mxCreateString(r.name.c_str()));
    mxSetField(c, 0, "law", mxCreateString(r.law.c_str()));
    mxSetField(c, 0, "observer", mxCreateString(r.observer.c_str()));
    mxSetField(c, 0, "completed", mxCreateLogicalScalar(r.status.ok()));
    mxSetField(c, 0, "stopped", mxCreateString(r.status.ok() ? "" : r.status.message.c_str()));
    mxSetField(c, 0, "trace", trace_struct(traces.at(i, 0)));
    mxSetField(c, 0, "metrics", metrics_struct(r.channels[0].metrics));
    static const char* ch_fields[] = {"name", "trace", "metrics"};
    mxArray* chs = mxCreateStructMatrix(1, r.channels.size(), 3, ch_fields);
    for (std::size_t k = 0; k < r.channels.size(); ++k) {
      mxSetField(chs, k, "name", mxCreateString(r.channels[k].channel.c_str()));
      mxSetField(chs, k, "trace", trace_struct(traces.at(i, k)));
      mxSetField(chs, k, "metrics", metrics_struct(r.channels[k].metrics));
    }
    mxSetField(c, 0, "channels", chs);
    mxSetFieldByNumber(out, 0, static_cast<int>(i), c);
  }
  return out;
}

}  // namespace

void mexFunction(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  (void)nlhs;
  std::string error;
  try {
    plhs[0] = simulate(nrhs, prhs);
    return;
  } catch (const std::exception& e) {
    error = e.what();
  }
  // Every C++ object of the call is destroyed; a MATLAB error leaves by a jump.
  static char message[4096];
  std::snprintf(message, sizeof message, "%s", error.c_str());
  error.clear();
  error.shrink_to_fit();
  mexErrMsgIdAndTxt("adrcsm:simulate", "%s", message);
}
