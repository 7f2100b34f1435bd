#include "safetwist/sim/disturbance.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "safetwist/common/error.hpp"
#include "safetwist/sim/seed.hpp"

namespace safetwist::sim {

SineDisturbance::SineDisturbance(int dof, std::vector<SineTerm> terms)
    : dof_(dof), terms_(std::move(terms)) {
  for (std::size_t k = 0; k < terms_.size(); ++k) {
    const std::string where = "disturbance.sines[" + std::to_string(k + 1) + "]";
    SineTerm& term = terms_[k];
    if (term.phase.size() == 0) term.phase = Vector::Zero(dof);
    checkSize(where + ".amplitude", term.amplitude.size(), dof, "one per joint");
    checkSize(where + ".omega", term.omega.size(), dof, "one per joint");
    checkSize(where + ".phase", term.phase.size(), dof, "one per joint");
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

// ---- StepDisturbance -------------------------------------------------------------------

StepDisturbance::StepDisturbance(int dof, std::vector<StepTerm> terms)
    : dof_(dof), terms_(std::move(terms)) {
  for (std::size_t k = 0; k < terms_.size(); ++k) {
    const std::string where = "disturbance.steps[" + std::to_string(k + 1) + "]";
    checkSize(where + ".amplitude", terms_[k].amplitude.size(), dof, "one per joint");
    if (!terms_[k].amplitude.allFinite()) {
      throw ConfigError(where + ".amplitude: expected finite numbers");
    }
    if (!std::isfinite(terms_[k].time)) {
      throw ConfigError(where + ".time: expected a finite number, got " +
                        formatNumber(terms_[k].time));
    }
  }
}

void StepDisturbance::evaluate(double t, VectorRef tau_d) const noexcept {
  tau_d.setZero();
  for (const StepTerm& term : terms_) {
    if (t >= term.time) tau_d += term.amplitude;
  }
}

std::unique_ptr<Disturbance> StepDisturbance::clone() const {
  return std::make_unique<StepDisturbance>(*this);
}

// ---- RandomTorqueDisturbance -----------------------------------------------------------

RandomTorqueDisturbance::RandomTorqueDisturbance(int dof, Vector rms, double bandwidth_hz,
                                                 std::uint64_t seed, int components)
    : dof_(dof),
      rms_(std::move(rms)),
      bandwidth_(bandwidth_hz),
      seed_(seed),
      components_(components) {
  checkSize("disturbance.random.rms", rms_.size(), dof, "one per joint");
  if (!rms_.allFinite() || (rms_.array() < 0.0).any()) {
    throw ConfigError("disturbance.random.rms: expected finite numbers >= 0");
  }
  if (!std::isfinite(bandwidth_) || !(bandwidth_ > 0.0)) {
    throw ConfigError("disturbance.random.bandwidth: expected a finite number > 0 [Hz], got " +
                      formatNumber(bandwidth_));
  }
  if (components_ < 1) {
    throw ConfigError("disturbance.random.components: expected >= 1, got " +
                      std::to_string(components_));
  }
  std::mt19937_64 engine = seededEngine(seed_, kRandomTorqueStream);
  frequency_.resize(dof, components_);
  phase_.resize(dof, components_);
  for (int i = 0; i < dof; ++i) {
    for (int c = 0; c < components_; ++c) {
      frequency_(i, c) = bandwidth_ * (1.0 - uniform01(engine));  // in (0, bandwidth]
      phase_(i, c) = 2.0 * std::numbers::pi * uniform01(engine);  // in [0, 2 pi)
    }
  }
  omega_ = 2.0 * std::numbers::pi * frequency_;
  // sum of `components` unit sinusoids of distinct frequencies: mean square components / 2
  amplitude_ = std::sqrt(2.0 / components_) * rms_;
}

void RandomTorqueDisturbance::evaluate(double t, VectorRef tau_d) const noexcept {
  for (int i = 0; i < dof_; ++i) {
    double sum = 0.0;
    for (int c = 0; c < components_; ++c) sum += std::sin(omega_(i, c) * t + phase_(i, c));
    tau_d[i] = amplitude_[i] * sum;
  }
}

std::unique_ptr<Disturbance> RandomTorqueDisturbance::clone() const {
  return std::make_unique<RandomTorqueDisturbance>(*this);
}

// ---- NormBoundedDisturbance ------------------------------------------------------------

NormBoundedDisturbance::NormBoundedDisturbance(std::unique_ptr<Disturbance> inner, double bound)
    : inner_(std::move(inner)), bound_(bound) {
  if (!inner_) throw ConfigError("disturbance.bound: no disturbance to bound given");
  if (!std::isfinite(bound_) || !(bound_ > 0.0)) {
    throw ConfigError("disturbance.bound: expected a finite number > 0 [N m], got " +
                      formatNumber(bound_));
  }
}

void NormBoundedDisturbance::evaluate(double t, VectorRef tau_d) const noexcept {
  inner_->evaluate(t, tau_d);
  // eq. (1): ||tau_d|| <= eps_d, by radial scaling (continuous in the inner value)
  const double norm = tau_d.norm();
  if (norm > bound_) tau_d *= bound_ / norm;
}

std::unique_ptr<Disturbance> NormBoundedDisturbance::clone() const {
  return std::make_unique<NormBoundedDisturbance>(inner_->clone(), bound_);
}

// ---- SumDisturbance --------------------------------------------------------------------

SumDisturbance::SumDisturbance(int dof, std::vector<std::unique_ptr<Disturbance>> terms)
    : dof_(dof), terms_(std::move(terms)), work_(Vector::Zero(dof)) {
  for (std::size_t k = 0; k < terms_.size(); ++k) {
    const std::string where = "disturbance.terms[" + std::to_string(k + 1) + "]";
    if (!terms_[k]) throw ConfigError(where + ": no disturbance given");
    checkSize(where + " (joints)", terms_[k]->dof(), dof);
  }
}

void SumDisturbance::evaluate(double t, VectorRef tau_d) const noexcept {
  tau_d.setZero();
  for (const auto& term : terms_) {
    term->evaluate(t, work_);
    tau_d += work_;
  }
}

std::unique_ptr<Disturbance> SumDisturbance::clone() const {
  std::vector<std::unique_ptr<Disturbance>> copies;
  copies.reserve(terms_.size());
  for (const auto& term : terms_) copies.push_back(term->clone());
  return std::make_unique<SumDisturbance>(dof_, std::move(copies));
}

}  // namespace safetwist::sim
