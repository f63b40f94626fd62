#include "report/figures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;
using adrcsm::report::draw;
using adrcsm::report::draw_trace_figures;
using adrcsm::report::kEnvelopeColumns;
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
  EXPECT_EQ(result.files, (std::vector<fs::path>{out_ / "two.svg", out_ / "two.png",
                                                 out_ / "two.gp", out_ / "two.data.csv"}));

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
  EXPECT_EQ(entries(out_).size(), 4u);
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
  EXPECT_EQ(result.files.size(), 24u);
  for (const char* figure : {"output", "e1", "e1-log", "u", "phase", "e3"}) {
    for (const char* ext : {".svg", ".png", ".gp", ".data.csv"}) {
      const fs::path file = out_ / (std::string("step-") + figure + ext);
      EXPECT_TRUE(fs::is_regular_file(file)) << file;
    }
    const std::string svg = read_file(out_ / (std::string("step-") + figure + ".svg"));
    for (const char* label : {"BRL_law", "CRL", "ERL"}) EXPECT_NE(svg.find(label), svg.npos);
  }
  EXPECT_NE(read_file(out_ / "step-output.svg").find("reference xd"), std::string::npos);

  // One sliding line per distinct c1 (in the SVG's plot command; the PNG's repeats it).
  const std::string script = read_file(out_ / "step-phase.gp");
  const std::string phase = script.substr(0, script.find("set output\n"));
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
  EXPECT_NE(e3.find("CRL: e3_hat"), std::string::npos);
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

// The blocks of a figure's data file (gnuplot's `index`): each a list of (x, y) rows.
std::vector<std::vector<std::pair<double, double>>> data_blocks(const fs::path& file) {
  std::vector<std::vector<std::pair<double, double>>> blocks(1);
  std::ifstream in(file);
  int blank = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) {
      if (++blank == 2 && !blocks.back().empty()) blocks.emplace_back();
      continue;
    }
    blank = 0;
    if (line[0] == '#') continue;
    const auto comma = line.find(',');
    blocks.back().emplace_back(std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1)));
  }
  if (blocks.back().empty()) blocks.pop_back();
  return blocks;
}

// The column of x in kEnvelopeColumns columns over [lo, hi].
std::size_t column_of(double x, double lo, double hi) {
  const auto j = static_cast<std::size_t>((x - lo) / (hi - lo) * kEnvelopeColumns);
  return std::min(j, kEnvelopeColumns - 1);
}

// Per column: the least and the largest y of the rows in it.
struct Extremes {
  std::vector<double> min = std::vector<double>(kEnvelopeColumns, INFINITY),
                      max = std::vector<double>(kEnvelopeColumns, -INFINITY);
  void add(double x, double y, double lo, double hi) {
    const std::size_t j = column_of(x, lo, hi);
    min[j] = std::min(min[j], y);
    max[j] = std::max(max[j], y);
  }
};

TEST_F(FiguresTest, ChatteringCommandKeepsBothExtremesInEveryColumn) {
  // u alternates sign every sample, as a constant-rate law's command does, on a slow
  // sine: 20000 samples, 20 to a column. Decimation by `every 2` would keep one sign.
  constexpr std::size_t kRows = 20000;
  const double T = 1e-3;
  {
    std::FILE* f = std::fopen((in_ / "chatter.csv").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("t,x1,x2,xd,e1,e2,s,u,e3_hat,e3\n", f);
    for (std::size_t k = 0; k < kRows; ++k) {
      const double t = T * static_cast<double>(k), u = (k % 2 ? -100.0 : 99.0) + std::sin(t);
      std::fprintf(f, "%.17g,0,0,0,1e-3,0,0,%.17g,0,0\n", t, u);
    }
    ASSERT_EQ(std::fclose(f), 0);
  }
  const auto result = draw_trace_figures(out_, "c", {{"CRL", in_ / "chatter.csv", 10.0}});
  ASSERT_TRUE(result.ok) << result.message;

  const double lo = 0.0, hi = T * static_cast<double>(kRows - 1);
  Extremes truth, drawn;
  for (std::size_t k = 0; k < kRows; ++k) {
    const double t = T * static_cast<double>(k);
    truth.add(t, (k % 2 ? -100.0 : 99.0) + std::sin(t), lo, hi);
  }
  // The u figure plots its data file: one block, the only series.
  EXPECT_NE(read_file(out_ / "c-u.gp").find("'c-u.data.csv' index 0 using 1:2 with lines"),
            std::string::npos);
  const auto blocks = data_blocks(out_ / "c-u.data.csv");
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_LE(blocks[0].size(), 6 * kEnvelopeColumns);  // reduced: at most 6 rows a column
  for (const auto& [t, u] : blocks[0]) drawn.add(t, u, lo, hi);
  for (std::size_t j = 0; j < kEnvelopeColumns; ++j) {
    ASSERT_EQ(drawn.min[j], truth.min[j]) << "column " << j;
    ASSERT_EQ(drawn.max[j], truth.max[j]) << "column " << j;
    ASSERT_LT(drawn.min[j], -98.0) << "column " << j;  // both signs in every column
    ASSERT_GT(drawn.max[j], 98.0) << "column " << j;
  }
}

TEST_F(FiguresTest, SeriesWithFewerRowsThanColumnsIsDrawnSampleForSample) {
  const auto result = draw(out_, two_series());
  ASSERT_TRUE(result.ok) << result.message;
  const auto blocks = data_blocks(out_ / "two.data.csv");
  ASSERT_EQ(blocks.size(), 2u);
  // 101 rows of sine; the cosine's row 50 is -nan (a missing point).
  ASSERT_EQ(blocks[0].size(), 101u);
  ASSERT_EQ(blocks[1].size(), 100u);
  for (std::size_t k = 0; k <= 100; ++k) {
    const double t = 0.1 * static_cast<double>(k);
    EXPECT_NEAR(blocks[0][k].first, t, 1e-12);
    EXPECT_NEAR(blocks[0][k].second, std::sin(t), 1e-5);  // written by ostream, 6 digits
  }
}

TEST_F(FiguresTest, FewRowsBunchedIntoOneColumnAreAllDrawn) {
  // Log-spaced x, as a sweep over sample times has: 1e-6 .. 1e-2, the first dozen rows in
  // the first of 1000 linear columns. With fewer rows than columns, every row is drawn.
  {
    std::ofstream csv(in_ / "log.csv");
    csv << "T,band\n";
    for (int k = 0; k <= 40; ++k) csv << std::pow(10.0, -6.0 + 0.1 * k) << ',' << (k % 3) << '\n';
  }
  const auto result =
      draw(out_, {.name = "log", .series = {{"band", in_ / "log.csv", "T", "band"}}});
  ASSERT_TRUE(result.ok) << result.message;
  const auto blocks = data_blocks(out_ / "log.data.csv");
  ASSERT_EQ(blocks.size(), 1u);
  ASSERT_EQ(blocks[0].size(), 41u);
  for (int k = 0; k <= 40; ++k) EXPECT_EQ(blocks[0][k].second, k % 3) << k;
}

TEST_F(FiguresTest, LogErrorFigureDrawsAbsoluteValuesAboveZeroWithTheBand) {
  write_trace(in_ / "a.csv", 3000, 10.0, true);
  const auto result =
      draw_trace_figures(out_, "log", {{"BRL", in_ / "a.csv", 10.0}}, {.band = 0.02});
  ASSERT_TRUE(result.ok) << result.message;
  const std::string gp = read_file(out_ / "log-e1-log.gp");
  EXPECT_NE(gp.find("set logscale y"), std::string::npos);
  EXPECT_NE(gp.find("band 0.02 of settling_time"), std::string::npos);
  const auto blocks = data_blocks(out_ / "log-e1-log.data.csv");
  ASSERT_EQ(blocks.size(), 1u);
  // e1 = exp(-3 t) in write_trace (x1 is nan on every 7th row): |e1| > 0 on each row kept.
  for (const auto& [t, y] : blocks[0]) {
    EXPECT_GT(y, 0.0);
    EXPECT_NEAR(y, std::exp(-3.0 * t), 1e-12);
  }
  // The band is not drawn on the linear figure, where it would set the y range.
  EXPECT_EQ(read_file(out_ / "log-e1.gp").find("settling_time"), std::string::npos);
}

TEST_F(FiguresTest, EstimateFigureShowsWhatTheObserverEstimatesWithAGainGap) {
  write_trace(in_ / "a.csv", 500, 10.0, true);
  const auto result = draw_trace_figures(out_, "gap",
                                         {{.label = "RESO",
                                           .csv = in_ / "a.csv",
                                           .c1 = 10.0,
                                           .estimate = "e3_hat, RESO's estimate",
                                           .estimates_with_gain_gap = true,
                                           .b0_minus_b = 0.25},
                                          {.label = "MODEL",
                                           .csv = in_ / "a.csv",
                                           .c1 = 10.0,
                                           .estimate = "e3_hat, the model's e3",
                                           .b0_minus_b = 0.25}});
  ASSERT_TRUE(result.ok) << result.message;
  const std::string svg = read_file(out_ / "gap-e3.svg");
  EXPECT_NE(svg.find("RESO: e3_hat, RESO's estimate"), std::string::npos);
  EXPECT_NE(svg.find("RESO: e3 + (b0 - b) u, b0 - b = 0.25: what it estimates"), std::string::npos);
  EXPECT_NE(svg.find("RESO: true e3"), std::string::npos);
  // The model observer reads the true e3: no gain gap in what it gives.
  EXPECT_NE(svg.find("MODEL: e3_hat, the model's e3"), std::string::npos);
  EXPECT_EQ(svg.find("MODEL: e3 + (b0 - b) u"), std::string::npos);
  // Blocks: RESO's estimate, target, truth; MODEL's estimate, truth. The target is
  // e3 + 0.25 u = cos(2t) + 0.25 sin(3t) in write_trace.
  const auto blocks = data_blocks(out_ / "gap-e3.data.csv");
  ASSERT_EQ(blocks.size(), 5u);
  ASSERT_EQ(blocks[1].size(), 500u);
  for (const auto& [t, y] : blocks[1])
    ASSERT_NEAR(y, std::cos(2.0 * t) + 0.25 * std::sin(3.0 * t), 1e-12);
}

TEST_F(FiguresTest, OutputFigureDrawsTheReferenceFirstDashedAndAZoomPanel) {
  write_trace(in_ / "a.csv", 20000, 10.0, true);
  write_trace(in_ / "b.csv", 20000, 5.0, true);
  const auto result =
      draw_trace_figures(out_, "z", {{"A", in_ / "a.csv", 10.0}, {"B", in_ / "b.csv", 5.0}},
                         {.zoom_from = 1.5, .zoom_to = 1.6, .zoom_note = "a test window"});
  ASSERT_TRUE(result.ok) << result.message;
  const std::string gp = read_file(out_ / "z-output.gp");
  EXPECT_NE(gp.find("set multiplot layout 2,1"), std::string::npos);
  const auto first_plot = gp.find("\nplot ") + 1;
  ASSERT_NE(first_plot, 0u);
  // The first element of the first plot is the reference, dashed.
  const std::string first = gp.substr(first_plot, gp.find('\n', first_plot) - first_plot);
  EXPECT_NE(first.find("dt 2"), std::string::npos) << first;
  EXPECT_NE(first.find("'reference xd'"), std::string::npos) << first;
  EXPECT_NE(read_file(out_ / "z-output.svg").find("t = 1.5 to 1.6 s, a test window"),
            std::string::npos);
  // Blocks: whole run and zoom for xd, A and B; the zoom blocks lie in [1.5, 1.6] and,
  // with 1000 rows there, hold every one of them.
  const auto blocks = data_blocks(out_ / "z-output.data.csv");
  ASSERT_EQ(blocks.size(), 6u);
  for (std::size_t b = 1; b < 6; b += 2) {
    for (const auto& [t, x] : blocks[b]) {
      EXPECT_GE(t, 1.5 - 1e-12);
      EXPECT_LE(t, 1.6 + 1e-12);
    }
  }
  EXPECT_EQ(blocks[1].size(), 1001u);  // xd: rows 15000 .. 16000
  const std::string png = read_file(out_ / "z-output.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(be32(png, 16), 800u);
  EXPECT_EQ(be32(png, 20), 800u);
}

// A panel of values that differ past gnuplot's sixth digit (a settled output zoomed: 1 +-
// 1e-11) once had every tic labelled "1". Its tics are now linear_axis's, and the labels
// gnuplot writes with them differ; the coarse panel keeps gnuplot's own.
TEST_F(FiguresTest, APanelOfValuesThatDifferPastTheSixthDigitHasDistinctTicLabels) {
  {
    std::ofstream csv(in_ / "settled.csv");
    csv << "t,y\n" << std::setprecision(17);
    for (int k = 0; k <= 400; ++k)
      csv << 0.01 * k << ',' << (k < 200 ? 0.005 * k : 1 + 1e-11 * ((k % 2) ? 1 : -1)) << '\n';
  }
  LinePlot plot{.name = "settled",
                .series = {{"y", in_ / "settled.csv", "t", "y"}},
                .panels = {{.title = "all"}, {.title = "settled", .from = 2.5, .to = 4.0}}};
  const auto result = draw(out_, plot);
  ASSERT_TRUE(result.ok) << result.message;
  const std::string gp = read_file(out_ / "settled.gp");
  const auto zoom = gp.find("set title 'settled'");
  ASSERT_NE(zoom, std::string::npos);
  const std::string panel = gp.substr(zoom, gp.find("\nplot ", zoom) - zoom);
  const std::string whole = gp.substr(0, zoom);
  EXPECT_EQ(whole.find("set format y '%"), std::string::npos) << whole;
  double step = 0;
  std::string format;
  std::istringstream lines(panel);
  for (std::string line; std::getline(lines, line);) {
    std::sscanf(line.c_str(), "set ytics %lf", &step);
    if (line.starts_with("set format y '")) format = line.substr(14, line.size() - 15);
  }
  ASSERT_GT(step, 0.0) << panel;
  ASSERT_FALSE(format.empty()) << panel;
  std::set<std::string> labels;
  int tics = 0;
  for (double t = std::floor((1 - 1e-11) / step) * step; t <= 1 + 1e-11 + step; t += step, ++tics) {
    char text[64];
    std::snprintf(text, sizeof text, format.c_str(), t);
    labels.insert(text);
  }
  EXPECT_EQ(static_cast<int>(labels.size()), tics) << format;
  EXPECT_GE(tics, 3);
  // The format is reset for whatever comes after the panel.
  EXPECT_NE(gp.find("set format y '% h'", zoom), std::string::npos);
}

}  // namespace
