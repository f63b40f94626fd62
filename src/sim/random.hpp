// adrcsm simulator: the one portable random stream of the project.
//
// SplitMix64 (Steele, Lea and Flood, OOPSLA 2014) gives the same numbers on every
// platform and standard library, which std::normal_distribution does not: the sweep's
// Monte Carlo draws and the joint pair's noise seeds come from it, so their files are the
// same everywhere.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace adrcsm::sim {

struct SplitMix64 {
  std::uint64_t state;

  std::uint64_t next() noexcept {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1), 53 random bits.
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Standard normal, by Box-Muller (one of the pair).
  double normal() noexcept {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
};

/// The stream of item `index` of a seeded family: independent of how items are split
/// across threads or ranks.
inline SplitMix64 stream_for(std::uint64_t seed, std::uint64_t index) noexcept {
  SplitMix64 s{seed};
  return SplitMix64{s.next() ^ (index * 0xD1B54A32D192ED03ull)};
}

/// The noise seed (simulation.seed) of run `index` of a sweep or of draw `index` of a tune
/// seeded `sweep_seed`, on a scenario whose own simulation.seed is `seed`: every run its own
/// stream, the same on any number of threads or ranks, and another for another scenario seed.
/// 53 bits, as simulation.seed takes: `adrcsm run --set simulation.seed=N` repeats the run.
inline std::uint64_t run_noise_seed(std::uint64_t seed, std::uint64_t sweep_seed,
                                    std::uint64_t index) noexcept {
  constexpr std::uint64_t kNoise = 0x6E6F697365ull;  // "noise": not the draws' own stream
  return (stream_for(sweep_seed ^ kNoise, index).next() >> 11) ^ (seed & ((1ull << 53) - 1));
}

}  // namespace adrcsm::sim
