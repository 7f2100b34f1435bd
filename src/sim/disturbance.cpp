#include "safetwist/sim/disturbance.hpp"

#include <cmath>
#include <string>

#include "safetwist/common/error.hpp"

namespace safetwist::sim {

SineDisturbance::SineDisturbance(int dof, std::vector<SineTerm> terms)
    : dof_(dof), terms_(std::move(terms)) {
  for (std::size_t k = 0; k < terms_.size(); ++k) {
    const std::string where = "disturbance.sines[" + std::to_string(k + 1) + "]";
    SineTerm& term = terms_[k];
    if (term.phase.size() == 0) term.phase = Vector::Zero(dof);
    checkSize(where + ".amplitude (one per joint)", term.amplitude.size(), dof);
    checkSize(where + ".omega (one per joint)", term.omega.size(), dof);
    checkSize(where + ".phase (one per joint)", term.phase.size(), dof);
    if (!term.amplitude.allFinite() || !term.omega.allFinite() || !term.phase.allFinite()) {
      throw ConfigError(where + ": expected finite numbers");
    }
  }
}

void SineDisturbance::evaluate(double t, VectorRef tau_d) const noexcept {
  tau_d.setZero();
  for (const SineTerm& term : terms_) {
    for (int i = 0; i < dof_; ++i) {
      tau_d[i] += term.amplitude[i] * std::sin(term.omega[i] * t + term.phase[i]);
    }
  }
}

std::unique_ptr<Disturbance> SineDisturbance::clone() const {
  return std::make_unique<SineDisturbance>(*this);
}

}  // namespace safetwist::sim
