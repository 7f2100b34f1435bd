#pragma once
/// \file
/// Seeds and draws of sweeps (issue 4). Every run of a sweep has a seed that depends only on
/// the sweep's seed and the run's index, so the same sweep gives the same runs whatever the
/// number of threads or shards. Each kind of randomness has its own stream, derived from the
/// run's seed, so that turning one on does not change the others. The draws are written
/// those of sim/seed.hpp (not std::uniform_real_distribution / std::normal_distribution, whose
/// results differ between standard libraries) so that runs.csv is the same on every platform.
/// Real-time safe (no allocation).

#include <cstdint>
#include <random>

#include "safetwist/sim/seed.hpp"

namespace safetwist::scenario {

/// SplitMix64 (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t splitMix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// The seed of run `index` (0-based) of a sweep with seed `sweep_seed`.
constexpr std::uint64_t runSeed(std::uint64_t sweep_seed, std::uint64_t index) noexcept {
  return splitMix64(splitMix64(sweep_seed) ^ splitMix64(index + 1));
}

/// The independent streams of one run.
enum class SeedStream : std::uint64_t {
  kMeasurement = 1,       ///< measurement noise
  kDisturbance = 2,       ///< the random disturbance
  kModel = 3,             ///< the controller model's drawn parameter errors
  kDisturbanceScale = 4,  ///< the drawn disturbance scale
};

constexpr std::uint64_t subSeed(std::uint64_t run_seed, SeedStream stream) noexcept {
  return splitMix64(run_seed ^
                    splitMix64(0xD1B54A32D192ED03ULL * static_cast<std::uint64_t>(stream)));
}

/// Uniform in [lo, hi) (sim/seed.hpp's portable draw).
inline double uniformDraw(std::mt19937_64& rng, double lo, double hi) noexcept {
  return lo + (hi - lo) * sim::uniform01(rng);
}

}  // namespace safetwist::scenario
