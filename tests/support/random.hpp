#pragma once
// Seeded random inputs shared by the tests.

#include <random>

#include "safetwist/common/types.hpp"

namespace safetwist::testing {

/// n values drawn uniformly from [low, high).
inline Vector uniform(std::mt19937& rng, int n, double low, double high) {
  std::uniform_real_distribution<double> dist(low, high);
  Vector x(n);
  for (int i = 0; i < n; ++i) x[i] = dist(rng);
  return x;
}

}  // namespace safetwist::testing
