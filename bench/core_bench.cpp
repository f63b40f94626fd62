// adrcsm benchmarks: the cost of the controller core's building blocks.
//
//   BM_Law<Law>         one evaluation law(s), s taken in turn from a precomputed array of
//                       1024 values spanning both branches of every law (|s| up to 3)
//   BM_Update<Law,Obs>  one SlidingModeController::update() with the BRL, for each observer,
//                       the reference and measurement taken in turn from precomputed arrays
//
// Both in double and float. The inputs vary from call to call so that nothing can be hoisted
// out of the loop; every result goes through benchmark::DoNotOptimize. The evaluations are
// independent of each other (law) or chained only through the observer state (update), so
// the times are throughput costs on an out-of-order core, not latencies.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "adrcsm/adrcsm.hpp"

namespace {

constexpr std::size_t kN = 1024;  // power of two: the index wraps with a mask
constexpr std::size_t kMask = kN - 1;

// s values spread over [-3, 3] in an order that defeats the branch predictor's easy cases
// (a fixed pseudo-random permutation), so both branches of BRL, SPRL and fal are taken.
template <class T>
std::vector<T> sliding_values() {
  std::vector<T> s(kN);
  unsigned state = 12345u;
  for (std::size_t i = 0; i < kN; ++i) {
    state = state * 1664525u + 1013904223u;  // LCG, deterministic
    const double unit = static_cast<double>(state >> 8) / static_cast<double>(1u << 24);
    s[i] = static_cast<T>(6.0 * unit - 3.0);
  }
  return s;
}

template <class Law>
void BM_Law(benchmark::State& state) {
  using T = typename Law::Scalar;
  const Law law{};  // default parameters: all valid (eps 5, alpha 0.5, a 0.5, ...)
  const std::vector<T> s = sliding_values<T>();
  std::size_t i = 0;
  for (auto _ : state) {
    T v = law(s[i++ & kMask]);
    benchmark::DoNotOptimize(v);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// A sampled trajectory near the unmatched plant's closed loop: xd = sin(t) and a measured
// output that lags it, with a model e3. Alternate samples are mirrored (xd -> -xd, y -> -y)
// so that the integrating observers see zero-mean inputs and stay bounded.
template <class T>
struct Samples {
  std::vector<adrcsm::Reference<T>> r;
  std::vector<adrcsm::Measurement<T>> m;
};

template <class T>
Samples<T> controller_samples() {
  Samples<T> out;
  out.r.resize(kN);
  out.m.resize(kN);
  for (std::size_t i = 0; i < kN; i += 2) {
    const double t = 1e-3 * static_cast<double>(i) * 7.0;
    const double y = std::sin(t - 0.05) + 0.2 * std::sin(13.0 * t);
    const double yd = std::cos(t - 0.05) + 2.6 * std::cos(13.0 * t);
    const double e3 = -(10.0 * std::sin(0.5 * y) + std::cos(yd));
    const adrcsm::Reference<T> r{static_cast<T>(std::sin(t)), static_cast<T>(std::cos(t)),
                                 static_cast<T>(-std::sin(t))};
    const adrcsm::Measurement<T> m{static_cast<T>(y), static_cast<T>(yd), static_cast<T>(e3)};
    out.r[i] = r;
    out.m[i] = m;
    out.r[i + 1] = {-r.xd, -r.xd_dot, -r.xd_ddot};
    out.m[i + 1] = {-m.y, -m.y_dot, -m.e3_model};
  }
  return out;
}

template <class T>
struct Obs {
  using None = adrcsm::NoObserver<T>;
  using Model = adrcsm::ModelObserver<T>;
  using Reso = adrcsm::Reso<T>;
  using Usde = adrcsm::Usde<T>;
  using Leso = adrcsm::Leso<T>;
};

// The observer of each benchmark, with the project's parameters (Table 3: w0 = 10; USDE
// k = 0.1 s; LESO w0 = 50, its default).
template <class O>
O make_observer(adrcsm::Discretization method) {
  using T = typename O::Scalar;
  if constexpr (std::is_same_v<O, adrcsm::Reso<T>>) {
    return O({.omega0 = T(10), .e3_hat0 = T(0), .method = method});
  } else if constexpr (std::is_same_v<O, adrcsm::Usde<T>>) {
    return O({.k = T(0.1), .method = method});
  } else if constexpr (std::is_same_v<O, adrcsm::Leso<T>>) {
    return O({.omega0 = T(50), .method = method});
  } else {
    return O{};
  }
}

template <class O>
void BM_Update(benchmark::State& state, adrcsm::Discretization method) {
  using T = typename O::Scalar;
  using Law = adrcsm::Brl<T>;
  adrcsm::SlidingModeController<Law, O> ctl(
      {.c1 = T(10), .b0 = T(1)}, Law({.epsilon = T(30), .a = T(0.5)}), make_observer<O>(method));
  const Samples<T> in = controller_samples<T>();
  const T dt = T(1e-3);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & kMask;
    T u = ctl.update(in.r[k], in.m[k], dt);
    benchmark::DoNotOptimize(u);
  }
  if (ctl.faults() != adrcsm::kFaultNone || !std::isfinite(ctl.state().u)) {
    state.SkipWithError("the controller faulted: the timing would not be of the normal path");
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// One update() of the controller of order N with LESO of order N + 1 (from y alone) or RESO
// (on measured rates): the reference is a sine and its derivatives, the measurement the
// samples' y with rates of a sine lagging it. The law is CRL, whose cost does not depend on
// s (BRL's does: its branch |s| < 2a costs an asin and a sqrt, and each order's surface puts
// a different share of the samples there), so the orders differ by the controller and
// observer alone.
template <class O, int N>
void BM_UpdateOrder(benchmark::State& state, adrcsm::Discretization method) {
  using T = typename O::Scalar;
  using Law = adrcsm::Crl<T>;
  adrcsm::SlidingModeControllerN<Law, O, N> ctl(
      {.surface = adrcsm::SurfaceN<T, N>::from_bandwidth(T(10)), .b0 = T(1)},
      Law({.epsilon = T(30)}), O({.omega0 = T(50), .method = method}));
  std::vector<adrcsm::ReferenceN<T, N>> r(kN);
  std::vector<adrcsm::MeasurementN<T, N>> m(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const double t = 1e-3 * static_cast<double>(i) * 7.0;
    for (int k = 0; k <= N; ++k)  // the k-th derivative of sin: sin(t + k pi / 2)
      r[i].derivatives[static_cast<std::size_t>(k)] =
          static_cast<T>(std::sin(t + k * 1.5707963267948966));
    m[i].y = static_cast<T>(std::sin(t - 0.05));
    for (int k = 1; k < N; ++k)
      m[i].rates[static_cast<std::size_t>(k - 1)] =
          static_cast<T>(std::sin(t - 0.05 + k * 1.5707963267948966));
  }
  const T dt = T(1e-3);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & kMask;
    T u = ctl.update(r[k], m[k], dt);
    benchmark::DoNotOptimize(u);
  }
  if (ctl.faults() != adrcsm::kFaultNone || !std::isfinite(ctl.state().u)) {
    state.SkipWithError("the controller faulted: the timing would not be of the normal path");
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

template <class T>
void register_all(const char* type) {
  const std::string t = type;
  using namespace adrcsm;
  benchmark::RegisterBenchmark(("law/CRL/" + t).c_str(), BM_Law<Crl<T>>);
  benchmark::RegisterBenchmark(("law/PRL/" + t).c_str(), BM_Law<Prl<T>>);
  benchmark::RegisterBenchmark(("law/ERL/" + t).c_str(), BM_Law<Erl<T>>);
  benchmark::RegisterBenchmark(("law/SPRL/" + t).c_str(), BM_Law<Sprl<T>>);
  benchmark::RegisterBenchmark(("law/DHRL/" + t).c_str(), BM_Law<Dhrl<T>>);
  benchmark::RegisterBenchmark(("law/BRL/" + t).c_str(), BM_Law<Brl<T>>);

  const auto euler = Discretization::kForwardEuler;
  const auto zoh = Discretization::kZeroOrderHold;
  using O = Obs<T>;
  benchmark::RegisterBenchmark(("update/CRL+none/" + t).c_str(), BM_Update<typename O::None>,
                               euler);
  benchmark::RegisterBenchmark(("update/CRL+model/" + t).c_str(), BM_Update<typename O::Model>,
                               euler);
  benchmark::RegisterBenchmark(("update/CRL+reso/" + t).c_str(), BM_Update<typename O::Reso>,
                               euler);
  benchmark::RegisterBenchmark(("update/CRL+usde/" + t).c_str(), BM_Update<typename O::Usde>,
                               euler);
  benchmark::RegisterBenchmark(("update/CRL+leso-euler/" + t).c_str(), BM_Update<typename O::Leso>,
                               euler);
  benchmark::RegisterBenchmark(("update/CRL+leso-zoh/" + t).c_str(), BM_Update<typename O::Leso>,
                               zoh);
  benchmark::RegisterBenchmark(("update-n/order-2/CRL+reso/" + t).c_str(),
                               BM_UpdateOrder<adrcsm::Reso<T>, 2>, euler);
  benchmark::RegisterBenchmark(("update-n/order-3/CRL+reso/" + t).c_str(),
                               BM_UpdateOrder<adrcsm::Reso<T>, 3>, euler);
  benchmark::RegisterBenchmark(("update-n/order-4/CRL+reso/" + t).c_str(),
                               BM_UpdateOrder<adrcsm::Reso<T>, 4>, euler);
  benchmark::RegisterBenchmark(("update-n/order-2/CRL+leso-euler/" + t).c_str(),
                               BM_UpdateOrder<adrcsm::LesoN<T, 2>, 2>, euler);
  benchmark::RegisterBenchmark(("update-n/order-3/CRL+leso-euler/" + t).c_str(),
                               BM_UpdateOrder<adrcsm::LesoN<T, 3>, 3>, euler);
  benchmark::RegisterBenchmark(("update-n/order-4/CRL+leso-euler/" + t).c_str(),
                               BM_UpdateOrder<adrcsm::LesoN<T, 4>, 4>, euler);
  benchmark::RegisterBenchmark(("update-n/order-3/CRL+leso-zoh/" + t).c_str(),
                               BM_UpdateOrder<adrcsm::LesoN<T, 3>, 3>, zoh);
  benchmark::RegisterBenchmark(("update-n/order-4/CRL+leso-zoh/" + t).c_str(),
                               BM_UpdateOrder<adrcsm::LesoN<T, 4>, 4>, zoh);
}

}  // namespace

int main(int argc, char** argv) {
  register_all<double>("double");
  register_all<float>("float");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
