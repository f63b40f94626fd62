// The trace writer: numbers that read back exactly, one spelling of NaN, the header.
#include "report/writers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

#include "report/mat.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

namespace adrcsm::report {
namespace {

TEST(AppendNumber, EveryNanIsNanAndNumbersReadBackExactly) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(std::signbit(-nan));
  for (const double v : {nan, -nan}) {
    std::string s;
    append_number(s, v);
    EXPECT_EQ(s, "nan");
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (const double v :
       {0.1, -1.0 / 3.0, 1e-300, 5e-324, 1.7976931348623157e308, -0.0, inf, -inf}) {
    std::string s;
    append_number(s, v);
    const double back = std::strtod(s.c_str(), nullptr);
    EXPECT_EQ(std::memcmp(&back, &v, sizeof v), 0) << s;  // the same bits, -0 included
  }
}

TEST(MetricHeading, NamesTheThresholdEachTimeIsMeasuredAgainst) {
  EXPECT_EQ(metric_heading("settling_time", 1e-5, 1e-3), "settling_time (\\|e1\\| <= 1e-05)");
  EXPECT_EQ(metric_heading("first_entry_time", 0.02, 1e-3), "first_entry_time (\\|e1\\| <= 0.02)");
  EXPECT_EQ(metric_heading("reaching_time", 1e-5, 1e-3),
            "reaching_time (\\|s\\| <= max(0.001, 2 x steady max \\|s\\|))");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(metric_heading("settling_time", nan, 1e-3), "settling_time");
  EXPECT_EQ(metric_heading("reaching_time", 1e-5, nan), "reaching_time");
  EXPECT_EQ(metric_heading("tv_u", 1e-5, 1e-3), "tv_u");
}

TEST(TraceWriter, WritesTheHeaderAndANegativeNanAsNan) {
  adrcsm_test::TempDir tmp;
  {
    TraceWriter w(tmp / "trace.csv");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    w.write({0.0, 1.0, -nan, 0.5, 0.25, -nan, 2.0, -3.0, nan, -nan, 1.0, -nan, -2.5});
    w.commit();
  }
  EXPECT_EQ(adrcsm_test::read_file(tmp / "trace.csv"),
            trace_header() + "\n0,1,nan,0.5,0.25,nan,2,-3,nan,nan,1,nan,-2.5\n");
  EXPECT_EQ(trace_header(), "t,x1,x2,xd,e1,e2,s,u,e3_hat,e3,y_meas,y_dot_meas,u_applied");
}

// Names that become one MATLAB name are numbered in order, a taken name included, and every
// one stays within namelengthmax (63) with its suffix: matio refused the second before.
TEST(MatNames, NamesOfOneMatlabNameAreNumberedInOrder) {
  EXPECT_EQ(mat_names({"controller.a-b.c1", "controller.a_b.c1", "controller.a.b.c1", "x"}),
            (std::vector<std::string>{"controller_a_b_c1", "controller_a_b_c1_2",
                                      "controller_a_b_c1_3", "x"}));
  EXPECT_EQ(mat_names({"scenario", "1st"}, {"scenario"}),
            (std::vector<std::string>{"scenario_2", "x1st"}));
  const std::string long_name(80, 'k');
  const auto names = mat_names({long_name, long_name + "-", long_name + "+"});
  EXPECT_EQ(names[0], std::string(63, 'k'));
  EXPECT_EQ(names[1], std::string(61, 'k') + "_2");
  EXPECT_EQ(names[2], std::string(61, 'k') + "_3");
}

}  // namespace
}  // namespace adrcsm::report
