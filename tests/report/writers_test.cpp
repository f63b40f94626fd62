// The trace writer: numbers that read back exactly, one spelling of NaN, the header.
#include "report/writers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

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

}  // namespace
}  // namespace adrcsm::report
