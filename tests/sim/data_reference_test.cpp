// The data reference: its columns linear between the rows; its prefilter against RK4 of
// (d/dt + w)^3 x = w^3 xd with the same input, the lag 3 / w on a ramp, continuity at the
// rows; what it holds outside the data; every bad file's line and the scenario's errors.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "scenario/error.hpp"
#include "scenario/factories.hpp"
#include "scenario/scenario.hpp"
#include "sim/reference.hpp"

namespace adrcsm::sim {
namespace {

std::shared_ptr<const ReferenceData> table(std::vector<double> t, std::vector<double> xd,
                                           std::vector<double> xd_dot = {},
                                           std::vector<double> xd_ddot = {}) {
  return std::make_shared<const ReferenceData>(
      ReferenceData{std::move(t), std::move(xd), std::move(xd_dot), std::move(xd_ddot)});
}

TEST(DataReference, ColumnsAreLinearBetweenTheRowsAndHeldOutside) {
  const DataReference r(
      {.file = "",
       .derivatives = DataDerivatives::kColumns,
       .data = table({0.5, 1.0, 3.0}, {1.0, 2.0, -2.0}, {0.0, 4.0, 8.0}, {-1.0, 1.0, 3.0})});
  const Reference<double> mid = r.at(2.0);  // halfway from t = 1 to 3
  EXPECT_DOUBLE_EQ(mid.xd, 0.0);
  EXPECT_DOUBLE_EQ(mid.xd_dot, 6.0);
  EXPECT_DOUBLE_EQ(mid.xd_ddot, 2.0);
  EXPECT_EQ(r.at(1.0).xd, 2.0);
  EXPECT_DOUBLE_EQ(r.at(0.75).xd, 1.5);
  EXPECT_EQ(r.at(0.0).xd, 1.0);  // before the first row: the first row
  EXPECT_EQ(r.at(0.0).xd_ddot, -1.0);
  EXPECT_EQ(r.at(9.0).xd, -2.0);  // after the last: the last
  EXPECT_EQ(r.at(9.0).xd_dot, 8.0);
}

// x''' = w^3 (u - x) - 3 w^2 x' - 3 w x'' with u the data, linear between the rows, by RK4
// with steps of 1e-5 s from rest at u(t_0).
std::array<double, 3> rk4_prefilter(const ReferenceData& d, double w, double t_end) {
  auto u = [&](double t) {
    if (t <= d.t.front()) return d.xd.front();
    for (std::size_t i = 0; i + 1 < d.t.size(); ++i)
      if (t <= d.t[i + 1])
        return d.xd[i] + (d.xd[i + 1] - d.xd[i]) * (t - d.t[i]) / (d.t[i + 1] - d.t[i]);
    return d.xd.back();
  };
  auto f = [&](double t, const std::array<double, 3>& x) {
    return std::array<double, 3>{x[1], x[2],
                                 w * w * w * (u(t) - x[0]) - 3 * w * w * x[1] - 3 * w * x[2]};
  };
  std::array<double, 3> x{d.xd.front(), 0.0, 0.0};
  const int n = static_cast<int>(std::lround((t_end - d.t.front()) / 1e-5));
  const double h = (t_end - d.t.front()) / n;
  for (int k = 0; k < n; ++k) {
    const double t = d.t.front() + k * h;
    auto add = [&](const std::array<double, 3>& k1, double c) {
      return std::array<double, 3>{x[0] + c * k1[0], x[1] + c * k1[1], x[2] + c * k1[2]};
    };
    const auto k1 = f(t, x), k2 = f(t + h / 2, add(k1, h / 2)), k3 = f(t + h / 2, add(k2, h / 2)),
               k4 = f(t + h, add(k3, h));
    for (int i = 0; i < 3; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return x;
}

TEST(DataReference, PrefilterIsTheFiltersExactResponse) {
  // Rows 0.2 s apart and a last one far from the rest, so that times fall on segments of
  // every kind, in the transients and after the end.
  const auto d = table({0.0, 0.2, 0.4, 0.45, 1.0}, {0.0, 1.0, 1.0, -0.5, 2.0});
  const double w = 30.0;
  const DataReference r({.file = "", .bandwidth = w, .data = d});
  for (const double t : {0.05, 0.2, 0.31, 0.42, 0.45, 0.7, 1.0, 1.3}) {
    const auto x = rk4_prefilter(*d, w, t);
    const Reference<double> got = r.at(t);
    EXPECT_NEAR(got.xd, x[0], 1e-10) << "t " << t;
    EXPECT_NEAR(got.xd_dot, x[1], 1e-9 * w) << "t " << t;
    EXPECT_NEAR(got.xd_ddot, x[2], 1e-9 * w * w) << "t " << t;
  }
}

TEST(DataReference, PrefilterLagsARampByThreeOverItsBandwidth) {
  const double w = 20.0, m = 0.5;
  const DataReference r({.file = "", .bandwidth = w, .data = table({0.0, 10.0}, {0.0, m * 10.0})});
  const Reference<double> late = r.at(5.0);  // 100 / w after the start: the transient is gone
  EXPECT_NEAR(late.xd, m * (5.0 - 3.0 / w), 1e-12);
  EXPECT_NEAR(late.xd_dot, m, 1e-12);
  EXPECT_NEAR(late.xd_ddot, 0.0, 1e-12);
  // After the last row the input is held: the filter settles at it.
  EXPECT_NEAR(r.at(20.0).xd, m * 10.0, 1e-12);
  EXPECT_EQ(r.at(-1.0).xd, 0.0);  // at rest before the first row
  EXPECT_EQ(r.at(-1.0).xd_dot, 0.0);
}

TEST(DataReference, PrefilterIsContinuousAcrossTheRows) {
  const DataReference r(
      {.file = "", .bandwidth = 50.0, .data = table({0.0, 0.1, 0.3}, {0.0, 2.0, -1.0})});
  for (const double t : {0.1, 0.3}) {
    const Reference<double> a = r.at(t - 1e-9), b = r.at(t + 1e-9);
    EXPECT_NEAR(a.xd, b.xd, 1e-7);
    EXPECT_NEAR(a.xd_dot, b.xd_dot, 1e-5);
    EXPECT_NEAR(a.xd_ddot, b.xd_ddot, 1e-3);  // x''' jumps with the input's slope, not x''
  }
}

class DataFile : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = std::filesystem::path(::testing::TempDir()) / "adrcsm-data-ref";
  void SetUp() override { std::filesystem::create_directories(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  std::string error_of(const std::string& text) {
    try {
      read_reference_data(write("bad.csv", text));
    } catch (const ReferenceDataError& e) {
      return std::to_string(e.line) + ": " + e.what();
    }
    return "no error";
  }
};

TEST_F(DataFile, ReadsCommentsBlankLinesAndCarriageReturns) {
  const ReferenceData d = read_reference_data(
      write("ok.csv", "# a move\n\nt, xd\r\n0, 1\r\n0.5,2e-1\n1,1e-310\n# end\n"));
  EXPECT_EQ(d.t, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(d.xd, (std::vector<double>{1.0, 0.2, 1e-310}));  // a subnormal is a number
  // A spreadsheet's byte order mark before the header is not part of it.
  EXPECT_EQ(read_reference_data(write("bom.csv", "\xEF\xBB\xBFt,xd\n0,1\n1,2\n")).xd.size(), 2u);
  EXPECT_TRUE(d.xd_dot.empty());
}

TEST_F(DataFile, EveryBadLineIsNamed) {
  EXPECT_EQ(error_of("# c\ntime,xd\n0,1\n"),
            "2: the header must be \"t,xd\" or \"t,xd,xd_dot,xd_ddot\", not \"time,xd\"");
  EXPECT_EQ(error_of("t,xd\n0,1\n1,2,3\n"), "3: 3 fields; the header (line 1) has 2");
  EXPECT_EQ(error_of("t,xd\n0,1\n1,abc\n"), "3: field 2 (\"abc\") is not a finite number");
  EXPECT_EQ(error_of("t,xd\n0,1\n1,inf\n"), "3: field 2 (\"inf\") is not a finite number");
  EXPECT_EQ(error_of("t,xd\n0,1\n1,1e400\n"), "3: field 2 (\"1e400\") is not a finite number");
  EXPECT_EQ(error_of("t,xd\n0,1\n1,\n"), "3: field 2 (\"\") is not a finite number");
  EXPECT_EQ(error_of("t,xd\n0,1\n0.5,1\n0.5,2\n"),
            "4: t = 0.5 does not increase from the row before");
  EXPECT_EQ(error_of("t,xd\n0,1\n"), "0: 2 rows at least; the file has 1");
  EXPECT_EQ(error_of("# nothing\n"), "0: no header \"t,xd\" or \"t,xd,xd_dot,xd_ddot\"");
  try {
    read_reference_data((dir_ / "absent.csv").string());
    FAIL();
  } catch (const ReferenceDataError& e) {
    EXPECT_EQ(e.line, 0);
    EXPECT_EQ(std::string(e.what()), "cannot be read: No such file or directory");
  }
  try {  // a device may never end: /dev/zero has no newline to stop a line
    read_reference_data("/dev/zero");
    FAIL();
  } catch (const ReferenceDataError& e) {
    EXPECT_EQ(std::string(e.what()), "is not a regular file");
  }
}

std::string scenario_text(const std::string& reference) {
  return "name = \"data\"\n[simulation]\nduration = 0.5\nsample_time = 0.001\n[plant]\nmodel = "
         "\"paper-nominal\"\n[reference]\n" +
         reference +
         "\n[[controller]]\nname = \"A\"\nc1 = 10\nlaw = { type = \"sprl\", epsilon = 20 }\n"
         "observer = { type = \"reso\", omega0 = 20 }\n";
}

TEST_F(DataFile, AScenarioReadsItsFileBesideItselfAndRunsIt) {
  write("move.csv", "t,xd\n0,0\n0.2,0\n0.4,0.5\n");
  const scenario::Scenario sc = scenario::load_text(
      scenario_text("signal = \"data\"\nfile = \"move.csv\"\nbandwidth = 40"), dir_ / "s.toml");
  const auto ref = scenario::make_reference(sc.reference);
  const DataReference direct(
      {.file = "", .bandwidth = 40.0, .data = table({0, 0.2, 0.4}, {0, 0, 0.5})});
  for (const double t : {0.1, 0.3, 0.45}) {
    EXPECT_EQ(ref->at(t).xd, direct.at(t).xd);
    EXPECT_EQ(ref->at(t).xd_ddot, direct.at(t).xd_ddot);
  }
}

TEST_F(DataFile, AScenarioNamesTheFilesLineAndTheColumnsItNeeds) {
  write("two.csv", "t,xd\n0,0\n1,x\n");
  write("cols.csv", "t,xd\n0,0\n1,1\n");
  write("four.csv", "t,xd,xd_dot,xd_ddot\n0,0,0,0\n1,1,1,0\n");
  auto error = [&](const std::string& reference) {
    try {
      scenario::load_text(scenario_text(reference), dir_ / "s.toml");
    } catch (const scenario::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string at = (dir_ / "s.toml").string() + ":9: reference.file: ";
  EXPECT_EQ(error("signal = \"data\"\nfile = \"two.csv\""),
            at + (dir_ / "two.csv").string() + ":3: field 2 (\"x\") is not a finite number");
  EXPECT_EQ(error("signal = \"data\"\nfile = \"cols.csv\"\nderivatives = \"columns\""),
            at + (dir_ / "cols.csv").string() +
                " has the columns t,xd; derivatives = \"columns\" needs t,xd,xd_dot,xd_ddot (or "
                "derivatives = \"prefilter\")");
  EXPECT_EQ(error("signal = \"data\"\nfile = \"four.csv\""),
            at + (dir_ / "four.csv").string() +
                " has xd_dot and xd_ddot columns, which derivatives = \"prefilter\" would ignore: "
                "set derivatives = \"columns\", or drop them");
  EXPECT_NE(
      error("signal = \"data\"\nfile = \"four.csv\"\nbandwidth = 0").find("reference.bandwidth"),
      std::string::npos);
}

}  // namespace
}  // namespace adrcsm::sim
