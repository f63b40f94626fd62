// adrcsm simulator: a reference from data, a CSV time series t, xd (and its derivatives).
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "adrcsm/controller.hpp"
#include "adrcsm/describe.hpp"

namespace adrcsm::sim {

/// Where the data reference's xd' and xd'' come from.
enum class DataDerivatives {
  kPrefilter,  ///< xd through (omega / (s + omega))^3: the filtered xd and its exact derivatives
  kColumns,    ///< the file's xd_dot and xd_ddot columns, interpolated as xd is
};

/// A CSV file's rows: t strictly increasing, xd, and with `derivatives` xd_dot and xd_ddot.
struct ReferenceData {
  std::vector<double> t, xd, xd_dot, xd_ddot;  ///< the columns (the last two may be empty)
};

/// A bad CSV file: its 1-based line (0: the file as a whole) and what is wrong.
struct ReferenceDataError : std::runtime_error {
  ReferenceDataError(int line_, const std::string& message)
      : std::runtime_error(message), line(line_) {}
  int line;  ///< 1-based line of the file, 0 for the file as a whole
};

/// Reads `path`, a regular file of at most 1 GiB: a header `t,xd` or `t,xd,xd_dot,xd_ddot`,
/// then 2 to 10^7 rows of that many finite numbers with t strictly increasing; blank lines
/// and lines starting with '#' are skipped. Throws ReferenceDataError naming the line.
ReferenceData read_reference_data(const std::string& path);

/// The data reference's parameters (a scenario's [reference] signal = "data").
struct DataReferenceParams {
  std::string file;  ///< the CSV file, relative to the scenario's directory
  DataDerivatives derivatives = DataDerivatives::kPrefilter;  ///< prefilter or columns
  double bandwidth = 50.0;                    ///< the prefilter's poles [rad/s], (0, inf)
  std::shared_ptr<const ReferenceData> data;  ///< the file's rows, read with the scenario
  /// The prefilter's state (x, x', x'') at each row's t, computed once with the scenario
  /// (prefilter_states()); null: DataReference computes it.
  std::shared_ptr<const std::vector<std::array<double, 3>>> states{};
};

/// The prefilter's state (x, x', x'') at each row of `data` for poles at -bandwidth
/// (DataReference, reference.hpp).
std::vector<std::array<double, 3>> prefilter_states(const ReferenceData& data, double bandwidth);

/// The prefilter's state tau after `from`, its input a + m tau over that time (reference.hpp).
std::array<double, 3> prefilter_advance(const std::array<double, 3>& from, double a, double m,
                                        double tau, double bandwidth);

}  // namespace adrcsm::sim

namespace adrcsm {
template <>
struct Describe<sim::DataReferenceParams>
    : Names<"data", "data",
            "file (required): a CSV t,xd or t,xd,xd_dot,xd_ddot, linear between its rows and "
            "held outside them; xd' and xd'' from the prefilter (omega / (s + omega))^3, lag "
            "3 / omega, or the file's columns"> {
  using P = sim::DataReferenceParams;  ///< the described struct
  static constexpr auto kFields = std::tuple{
      choice_field("derivatives", &P::derivatives,
                   {{"prefilter", sim::DataDerivatives::kPrefilter},
                    {"columns", sim::DataDerivatives::kColumns}},
                   "prefilter: xd filtered, with its exact derivatives; columns: the file's"),
      number_field("bandwidth", &P::bandwidth, Domain::kPositive, "rad/s",
                   "the prefilter's triple pole (derivatives = prefilter)")};
};
}  // namespace adrcsm
