#include "safetwist/trajectory/sine_sum_trajectory.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"

namespace safetwist::trajectory {

SineSumTrajectory::SineSumTrajectory(int dof, std::vector<SineTerm> terms)
    : dof_(dof), terms_(std::move(terms)) {
  if (dof_ < 1)
    throw ConfigError("sines: expected at least 1 channel, got " + std::to_string(dof_));
  for (std::size_t k = 0; k < terms_.size(); ++k) {
    const SineTerm& term = terms_[k];
    const std::string which = "sines[" + std::to_string(k + 1) + "]";
    if (term.amplitude.size() != dof_ || !term.amplitude.allFinite()) {
      throw ConfigError(which + ".amplitude: expected " + std::to_string(dof_) + " finite numbers");
    }
    if (!std::isfinite(term.frequency) || term.frequency < 0.0) {
      throw ConfigError(which + ".frequency: expected a finite number >= 0 (Hz), got " +
                        formatNumber(term.frequency));
    }
    if (!std::isfinite(term.phase)) {
      throw ConfigError(which + ".phase: expected a finite number (rad), got " +
                        formatNumber(term.phase));
    }
  }
}

void SineSumTrajectory::sample(double t, VectorRef q, VectorRef v, VectorRef a) const noexcept {
  if (!outputsValid(t, dof_, q, v, a)) return;
  q.setZero();
  v.setZero();
  a.setZero();
  for (const SineTerm& term : terms_) {
    const double omega = 2.0 * std::numbers::pi * term.frequency;
    const double angle = omega * t + term.phase;
    const double s = std::sin(angle);
    const double c = std::cos(angle);
    q += s * term.amplitude;
    v += (omega * c) * term.amplitude;
    a -= (omega * omega * s) * term.amplitude;
  }
}

std::unique_ptr<Trajectory> SineSumTrajectory::clone() const {
  return std::make_unique<SineSumTrajectory>(*this);
}

}  // namespace safetwist::trajectory
