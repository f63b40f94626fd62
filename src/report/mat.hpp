// adrcsm outputs: MATLAB/Octave .mat files (MAT v5, through libmatio), beside the CSVs.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sim/metrics.hpp"
#include "sim/run_types.hpp"
#include "sim/trace_columns.hpp"

namespace adrcsm::report {

/// Whether this build writes .mat files (ADRCSM_WITH_MATLAB).
bool mat_available();

using sim::TraceColumns;

/// trace-NAME.mat: one double column vector per trace column, named as the CSV's columns;
/// `metrics`, a 1x1 struct with metrics.json's keys (NaN where metrics.json has null;
/// samples as a double); and the char arrays `scenario` and `controller` (its channel too
/// on a multi-channel plant: "BRL (joint4)"). Written to a temporary file in the same
/// folder, then renamed: whole or not at all. Throws std::runtime_error naming `path`.
void write_trace_mat(const std::filesystem::path& path, const TraceColumns& trace,
                     const sim::Metrics& metrics, const std::string& scenario,
                     const std::string& controller);

/// A table of named columns for a .mat file: numbers as double column vectors, texts as
/// cell column vectors of char arrays.
struct MatTable {
  struct Column {
    std::string name;
    std::vector<double> numbers;     ///< used when texts is empty
    std::vector<std::string> texts;  ///< a text column
    bool is_text = false;
  };
  std::vector<Column> columns;
};

/// Writes every column of `table` as a variable of its name (a name MATLAB cannot take,
/// e.g. "controller.BRL.law.epsilon", is written with each character that is not a letter,
/// a digit or '_' replaced by '_', made unique by mat_names), plus the char array
/// `scenario`. Atomic as above.
void write_table_mat(const std::filesystem::path& path, const MatTable& table,
                     const std::string& scenario);

/// The MATLAB names of `names`, all different and none in `taken`: names that become one
/// MATLAB name ("a-b.c1", "a_b.c1") get _2, _3, ... in order, within namelengthmax (63).
std::vector<std::string> mat_names(const std::vector<std::string>& names,
                                   const std::vector<std::string>& taken = {});

}  // namespace adrcsm::report
