#include "report/figures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "support/files.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;
using adrcsm::report::draw;
using adrcsm::report::draw_trace_figures;
using adrcsm::report::LinePlot;
using adrcsm::report::TraceSeries;
using adrcsm_test::read_file;
using adrcsm_test::TempDir;
using adrcsm_test::write_file;

namespace {

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename());
  return names;
}

// Big-endian 32-bit integer at byte offset `at`.
std::uint32_t be32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(bytes[at + k]);
  return v;
}

// A trace CSV in the simulator's format, %.17g like the simulator. e3 is nan throughout if
// !known_e3; x1 is nan on every 7th row.
void write_trace(const fs::path& path, std::size_t rows, double c1, bool known_e3) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("t,x1,x2,xd,e1,e2,s,u,e3_hat,e3\n", f);
  for (std::size_t k = 0; k < rows; ++k) {
    const double t = 1e-4 * static_cast<double>(k), xd = std::sin(t);
    const double x1 = (k % 7 == 3) ? NAN : xd - std::exp(-3 * t), e1 = xd - x1;
    const double e2 = std::cos(t) - 3 * std::exp(-3 * t), e3 = known_e3 ? std::cos(2 * t) : NAN;
    std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, x1, e2, xd,
                 e1, e2, c1 * e1 + e2, std::sin(3 * t), 0.9 * std::cos(2 * t), e3);
  }
  ASSERT_EQ(std::fclose(f), 0);
}

class FiguresTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(in_);
    std::ofstream csv(in_ / "two.csv");
    csv << "time,sine_wave,all_nan,cosine\n";
    for (int k = 0; k <= 100; ++k) {
      const double t = 0.1 * k;
      csv << t << ',' << std::sin(t) << ",nan," << (k == 50 ? "-nan" : std::to_string(std::cos(t)))
          << '\n';
    }
  }

  LinePlot two_series() const {
    return {.name = "two",
            .title = "Two series",
            .x_label = "time t [s]",
            .y_label = "value",
            .series = {{"sine curve", in_ / "two.csv", "time", "sine_wave"},
                       {"cosine curve", in_ / "two.csv", "time", "cosine"}}};
  }

  TempDir root_;
  fs::path in_ = root_ / "in", out_ = root_ / "out";
};

// Sets PATH for the lifetime of the guard.
class PathGuard {
 public:
  explicit PathGuard(const std::string& value) {
    if (const char* p = std::getenv("PATH")) old_ = p;
    ::setenv("PATH", value.c_str(), 1);
  }
  ~PathGuard() {
    if (old_) {
      ::setenv("PATH", old_->c_str(), 1);
    } else {
      ::unsetenv("PATH");
    }
  }
  PathGuard(const PathGuard&) = delete;
  PathGuard& operator=(const PathGuard&) = delete;

 private:
  std::optional<std::string> old_;
};

TEST_F(FiguresTest, WritesSvgWithLabelsAndPngOf800By500) {
  const auto result = draw(out_, two_series());
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_EQ(result.files,
            (std::vector<fs::path>{out_ / "two.svg", out_ / "two.png", out_ / "two.gp"}));

  const std::string svg = read_file(out_ / "two.svg");
  EXPECT_TRUE(svg.starts_with("<?xml")) << svg.substr(0, 80);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  for (const char* text : {"sine curve", "cosine curve", "Two series", "time t [s]"})
    EXPECT_NE(svg.find(text), std::string::npos) << text;

  const std::string png = read_file(out_ / "two.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(png, 16), 800u);
  EXPECT_EQ(be32(png, 20), 500u);

  // Only the outputs are left: no temporaries.
  EXPECT_EQ(entries(out_).size(), 3u);
}

TEST_F(FiguresTest, LeavesOutASeriesWhoseColumnIsAllNan) {
  LinePlot plot = two_series();
  plot.series.push_back({"ghost series", in_ / "two.csv", "time", "all_nan"});
  const auto result = draw(out_, plot);
  ASSERT_TRUE(result.ok) << result.message;
  const std::string svg = read_file(out_ / "two.svg");
  EXPECT_NE(svg.find("sine curve"), std::string::npos);
  EXPECT_EQ(svg.find("ghost series"), std::string::npos);
  EXPECT_EQ(read_file(out_ / "two.gp").find("ghost series"), std::string::npos);
  EXPECT_NE(result.message.find("ghost series"), std::string::npos) << result.message;
}

TEST_F(FiguresTest, MissingColumnNamesTheColumnAndTheFile) {
  LinePlot plot = two_series();
  plot.series.push_back({"bad", in_ / "two.csv", "time", "no_such_column"});
  const auto result = draw(out_, plot);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.message.find("'no_such_column'"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find((in_ / "two.csv").string()), std::string::npos) << result.message;
  EXPECT_TRUE(result.files.empty());
  EXPECT_TRUE(entries(out_).empty());
}

TEST_F(FiguresTest, MissingCsvFileIsAnError) {
  LinePlot plot = two_series();
  plot.series[1].csv = in_ / "absent.csv";
  const auto result = draw(out_, plot);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.message.find((in_ / "absent.csv").string()), std::string::npos)
      << result.message;
  EXPECT_TRUE(entries(out_).empty());
}

TEST_F(FiguresTest, GnuplotNotOnPathFailsAndLeavesNoFiles) {
  fs::create_directories(root_ / "empty-bin");
  {
    PathGuard path((root_ / "empty-bin").string());
    const auto result = draw(out_, two_series());
    EXPECT_FALSE(result.ok);
    EXPECT_NE(result.message.find("gnuplot"), std::string::npos) << result.message;
    EXPECT_TRUE(result.files.empty());

    write_trace(in_ / "trace.csv", 100, 10.0, true);
    const auto traces = draw_trace_figures(out_, "s", {{"BRL", in_ / "trace.csv", 10.0}});
    EXPECT_FALSE(traces.ok);
    EXPECT_NE(traces.message.find("gnuplot"), std::string::npos) << traces.message;
    EXPECT_TRUE(traces.files.empty());
  }
  EXPECT_TRUE(entries(out_).empty());
  // PATH is restored: gnuplot runs again.
  EXPECT_TRUE(draw(out_, two_series()).ok);
}

TEST_F(FiguresTest, GnuplotErrorReportsItsStderrAndLeavesNoFiles) {
  LinePlot plot = two_series();
  plot.extra_gnuplot.push_back("no_such_function(x) title 'broken'");
  const auto result = draw(out_, plot);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.message.find("gnuplot"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("no_such_function"), std::string::npos) << result.message;
  EXPECT_TRUE(result.files.empty());
  EXPECT_TRUE(entries(out_).empty());
}

TEST_F(FiguresTest, QuotesAndUnderscoresInLabelsAreLiteral) {
  LinePlot plot = two_series();
  plot.name = "odd_name's";
  plot.title = "it's \"quoted\" x_1 \\ back";
  plot.x_label = "t_k [s]";
  plot.series[0].label = "e3_hat 'estimate'";
  plot.series[1].label = "it's \"x_2\" a<b & c";
  const auto result = draw(out_, plot);
  ASSERT_TRUE(result.ok) << result.message;
  const std::string svg = read_file(out_ / "odd_name's.svg");
  // noenhanced: underscores stay text instead of becoming subscripts; quotes and
  // backslashes arrive as written (gnuplot escapes only XML's < and &).
  for (const char* text : {"e3_hat 'estimate'", "it's \"x_2\" a&lt;b &amp; c", "t_k [s]",
                           "it's \"quoted\" x_1 \\ back"})
    EXPECT_NE(svg.find(text), std::string::npos) << text;
}

TEST_F(FiguresTest, TraceFiguresOverlayTracesWithSlidingLines) {
  write_trace(in_ / "a.csv", 3000, 10.0, true);
  write_trace(in_ / "b.csv", 2000, 5.0, false);
  write_trace(in_ / "c.csv", 1000, 10.0, false);
  const auto result = draw_trace_figures(out_, "step",
                                         {{"BRL_law", in_ / "a.csv", 10.0},
                                          {"CRL", in_ / "b.csv", 5.0},
                                          {"ERL", in_ / "c.csv", 10.0}});
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_EQ(result.files.size(), 15u);
  for (const char* figure : {"output", "e1", "u", "phase", "e3"}) {
    for (const char* ext : {".svg", ".png", ".gp"}) {
      const fs::path file = out_ / (std::string("step-") + figure + ext);
      EXPECT_TRUE(fs::is_regular_file(file)) << file;
    }
    const std::string svg = read_file(out_ / (std::string("step-") + figure + ".svg"));
    for (const char* label : {"BRL_law", "CRL", "ERL"}) EXPECT_NE(svg.find(label), svg.npos);
  }
  EXPECT_NE(read_file(out_ / "step-output.svg").find("reference xd"), std::string::npos);

  // One sliding line per distinct c1.
  const std::string phase = read_file(out_ / "step-phase.gp");
  const std::regex line("sliding line c1 = ([0-9.]+)");
  std::vector<std::string> slopes;
  for (std::sregex_iterator it(phase.begin(), phase.end(), line), end; it != end; ++it)
    slopes.push_back((*it)[1]);
  EXPECT_EQ(slopes, (std::vector<std::string>{"10", "5"}));
  EXPECT_NE(read_file(out_ / "step-phase.svg").find("sliding line c1 = 5"), std::string::npos);

  // The true e3 only of the trace that knows it.
  const std::string e3 = read_file(out_ / "step-e3.svg");
  EXPECT_NE(e3.find("BRL_law: true e3"), std::string::npos);
  EXPECT_EQ(e3.find("CRL: true e3"), std::string::npos);
  EXPECT_EQ(e3.find("ERL: true e3"), std::string::npos);
  EXPECT_NE(e3.find("CRL: estimate e3_hat"), std::string::npos);
}

TEST_F(FiguresTest, TraceWithoutAColumnDrawsNothing) {
  write_file(in_ / "short.csv", "t,x1,x2,xd,e1,e2,s,u\n0,1,2,3,4,5,6,7\n");
  write_trace(in_ / "a.csv", 10, 10.0, true);
  const auto result =
      draw_trace_figures(out_, "bad", {{"A", in_ / "a.csv", 10.0}, {"B", in_ / "short.csv", 1}});
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.message.find("'e3_hat'"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("short.csv"), std::string::npos) << result.message;
  EXPECT_TRUE(entries(out_).empty());
}

TEST_F(FiguresTest, LongTraceIsThinnedToAbout5000PointsPerSeries) {
  constexpr std::size_t kRows = 200000;
  write_trace(in_ / "long.csv", kRows, 10.0, true);
  const auto result = draw_trace_figures(out_, "long", {{"BRL", in_ / "long.csv", 10.0}});
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_EQ(result.files.size(), 15u);
  for (const char* figure : {"output", "e1", "u", "phase", "e3"}) {
    const std::string script = read_file(out_ / (std::string("long-") + figure + ".gp"));
    const std::regex every(" every ([0-9]+) ");
    std::size_t uses = 0;
    for (std::sregex_iterator it(script.begin(), script.end(), every), end; it != end; ++it) {
      const std::size_t step = std::stoul((*it)[1]);
      const std::size_t points = (kRows + step - 1) / step;
      EXPECT_LE(points, 5000u) << figure;
      EXPECT_GE(points, 2500u) << figure;  // thinned, not starved
      ++uses;
    }
    // Every data series is thinned (output: x1 and xd; e3: estimate and truth).
    const bool two = std::string(figure) == "output" || std::string(figure) == "e3";
    EXPECT_EQ(uses, two ? 2u : 1u) << figure;
  }
  const std::string png = read_file(out_ / "long-phase.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(be32(png, 16), 800u);
  EXPECT_EQ(be32(png, 20), 500u);
}

}  // namespace
