// libFuzzer harness: the expression plant, sim::ExpressionPlant (src/sim/paper_plants.hpp).
//
// The input is lines KEY=VALUE: the keys g, h and g_dot give those expressions (g and h
// default to "0", g_dot to none), b and x0_1/x0_2 the plant's numbers, and any other key
// is a parameter with the value read by strtod (0 where it is no number). A scenario's
// [plant.parameters] allows any name that starts with a letter and is not x1, x2, u, t,
// _pi or _e, so neither does the harness restrict the names. The plant is constructed and
// g, h, g' and the state derivative are evaluated at a few states. The constructor
// documents one exception, ExpressionError; anything else escaping, a crash or a sanitizer
// report is a finding.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>

#include "fuzz_support.hpp"
#include "sim/paper_plants.hpp"

namespace {

double number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end == text.c_str() ? 0.0 : v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  adrcsm::sim::ExpressionPlantConfig config;
  double b = 1.0;
  std::array<double, 2> x0{0.0, 0.0};
  for (const std::string& line : adrcsm_fuzz::lines(adrcsm_fuzz::as_text(data, size))) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    if (key == "g")
      config.g = value;
    else if (key == "h")
      config.h = value;
    else if (key == "g_dot")
      config.g_dot = value;
    else if (key == "b")
      b = number(value);
    else if (key == "x0_1")
      x0[0] = number(value);
    else if (key == "x0_2")
      x0[1] = number(value);
    else
      config.parameters[key] = number(value);
  }
  std::optional<adrcsm::sim::ExpressionPlant> plant;
  try {
    plant.emplace(config, b, x0);
  } catch (const adrcsm::sim::ExpressionError&) {
    return 0;
  }
  // Evaluation documents no exception at all.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr std::array<std::array<double, 4>, 5> kSamples{{
      {0.0, 0.0, 0.0, 0.0},
      {1.0, -1.0, 0.5, 0.1},
      {-3.5, 1e3, -2.0, 10.0},
      {1e300, -1e-300, 1e10, 1e5},
      {kInf, kNaN, -kInf, 0.0},
  }};
  double sink = plant->knows_e3() ? 1.0 : 0.0;
  for (const auto& [x1, x2, u, t] : kSamples) {
    sink += plant->g(x1, x2, t) + plant->h(x1, x2, t) + plant->g_dot(x1, x2, u, t);
    const std::array<double, 2> x{x1, x2};
    const std::array<double, 1> uu{u};
    std::array<double, 2> dx{};
    plant->derivative(t, x, uu, dx);
    sink += dx[0] + dx[1];
  }
  volatile double keep = sink;
  (void)keep;
  return 0;
}
