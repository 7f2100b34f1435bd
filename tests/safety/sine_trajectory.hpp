#pragma once
// Desired trajectories for the reference-governor tests: sums of sines with analytic
// derivatives,
//
//     q_d(t) = q0 + sum_m A_m (sin(omega_m t + phi_m) - sin(phi_m))
//
// so that q_d(0) = q0 exactly; phi_m = -pi/2 gives A_m (1 - cos(omega_m t)) (q_d'(0) = 0).

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "safetwist/common/types.hpp"

#include "support/random.hpp"

namespace safetwist::testing {

struct SineSum {
  Vector q0;
  std::vector<Vector> amplitude;  // n entries each
  std::vector<double> omega;
  std::vector<double> phase;

  void evaluate(double t, Vector& q, Vector& v, Vector& a) const {
    q = q0;
    v.setZero(q0.size());
    a.setZero(q0.size());
    for (std::size_t m = 0; m < omega.size(); ++m) {
      const double angle = omega[m] * t + phase[m];
      q += amplitude[m] * (std::sin(angle) - std::sin(phase[m]));
      v += amplitude[m] * (omega[m] * std::cos(angle));
      a -= amplitude[m] * (omega[m] * omega[m] * std::sin(angle));
    }
  }
};

/// `terms` sines with amplitudes in [-amplitude, amplitude] per joint and frequencies in
/// [0.5, 4] rad/s; random phases, or all -pi/2 (start at rest) if at_rest.
inline SineSum randomSineSum(std::mt19937& rng, const Vector& q0, int terms, double amplitude,
                             bool at_rest) {
  SineSum s{q0, {}, {}, {}};
  for (int m = 0; m < terms; ++m) {
    s.amplitude.push_back(uniform(rng, static_cast<int>(q0.size()), -amplitude, amplitude));
    s.omega.push_back(uniform(rng, 0.5, 4.0));
    s.phase.push_back(at_rest ? -std::numbers::pi / 2
                              : uniform(rng, -std::numbers::pi, std::numbers::pi));
  }
  return s;
}

}  // namespace safetwist::testing
