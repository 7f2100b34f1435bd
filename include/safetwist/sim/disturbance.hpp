#pragma once
/// \file
/// Additive joint-torque disturbances tau_d(t) of the plant (method.md eq. 1).
/// Every tau_d is n joint torques [N m] at time t [s]. Constructors validate and throw
/// ConfigError; the random ones are deterministic in their seed.
/// Real-time status: evaluate() is noexcept and allocation-free. One instance may be
/// evaluated from several threads at once, except a SumDisturbance and anything holding one
/// (its work vector is mutable): clone() one per thread.

#include <cstdint>
#include <memory>
#include <vector>

#include "safetwist/common/types.hpp"

namespace safetwist::sim {

class Disturbance {
 public:
  virtual ~Disturbance() = default;
  virtual int dof() const noexcept = 0;
  /// Writes tau_d(t) (n). A function of t alone: the simulator reuses the value for an
  /// equal t.
  virtual void evaluate(double t, VectorRef tau_d) const noexcept = 0;
  virtual std::unique_ptr<Disturbance> clone() const = 0;
};

/// One per-joint sinusoid: tau_d,i(t) = amplitude_i sin(omega_i t + phase_i).
struct SineTerm {
  Vector amplitude;  ///< n, torque [N m]
  Vector omega;      ///< n, angular frequency [rad/s]
  Vector phase;      ///< n, [rad]
};

/// A sum of per-joint sinusoids. The authors' simulation used one term,
/// tau_d = [0.3 sin 2t, 0.2 sin 4t, 0.1 sin 3t].
class SineDisturbance final : public Disturbance {
 public:
  /// Validates sizes (each vector n) and finiteness; throws ConfigError.
  SineDisturbance(int dof, std::vector<SineTerm> terms);
  int dof() const noexcept override { return dof_; }
  void evaluate(double t, VectorRef tau_d) const noexcept override;
  std::unique_ptr<Disturbance> clone() const override;
  const std::vector<SineTerm>& terms() const noexcept { return terms_; }

 private:
  int dof_;
  std::vector<SineTerm> terms_;
};

/// One step: from `time` on, `amplitude` is added.
struct StepTerm {
  double time = 0.0;  ///< [s], finite
  Vector amplitude;   ///< n, torque [N m]
};

/// A sum of steps: tau_d(t) = sum over the terms with t >= time of amplitude (piecewise
/// constant, right-continuous; an RK4 stage exactly at a step time sees the step).
class StepDisturbance final : public Disturbance {
 public:
  /// Validates sizes (n per amplitude) and finiteness; throws ConfigError
  /// ("disturbance.steps[k].amplitude ...", "disturbance.steps[k].time ...").
  StepDisturbance(int dof, std::vector<StepTerm> terms);
  int dof() const noexcept override { return dof_; }
  void evaluate(double t, VectorRef tau_d) const noexcept override;
  std::unique_ptr<Disturbance> clone() const override;
  const std::vector<StepTerm>& terms() const noexcept { return terms_; }

 private:
  int dof_;
  std::vector<StepTerm> terms_;
};

/// Band-limited random torque: per joint i, a sum of `components` sinusoids
///   tau_d,i(t) = a_i sum_c sin(2 pi f_ic t + phi_ic),  a_i = sqrt(2 / components) rms_i,
/// with f_ic drawn uniformly in (0, bandwidth_hz] and phi_ic uniformly in [0, 2 pi), once,
/// at construction, from seededEngine(seed, kRandomTorqueStream) (seed.hpp; portable: no
/// std distribution is used). "Band-limited" in that sense: its spectrum consists of
/// lines at the f_ic only, none above the bandwidth. The long-time mean of tau_d,i^2 is
/// components * a_i^2 / 2 = rms_i^2 (for distinct frequencies, which holds with
/// probability 1); the mean is 0. Smooth in t, so RK4 stage times are fine.
class RandomTorqueDisturbance final : public Disturbance {
 public:
  /// rms: n values >= 0 [N m]; bandwidth_hz finite > 0; components >= 1. Throws
  /// ConfigError ("disturbance.random.rms", ".bandwidth", ".components").
  RandomTorqueDisturbance(int dof, Vector rms, double bandwidth_hz, std::uint64_t seed,
                          int components = 32);
  int dof() const noexcept override { return dof_; }
  void evaluate(double t, VectorRef tau_d) const noexcept override;
  std::unique_ptr<Disturbance> clone() const override;
  const Vector& rms() const noexcept { return rms_; }
  double bandwidth() const noexcept { return bandwidth_; }  ///< [Hz]
  std::uint64_t seed() const noexcept { return seed_; }
  int components() const noexcept { return components_; }
  /// n x components: f_ic [Hz], phi_ic [rad]; a_i (n) [N m].
  const Matrix& frequencies() const noexcept { return frequency_; }
  const Matrix& phases() const noexcept { return phase_; }
  const Vector& amplitudes() const noexcept { return amplitude_; }

 private:
  int dof_;
  Vector rms_;
  double bandwidth_;
  std::uint64_t seed_;
  int components_;
  Matrix frequency_, omega_, phase_;  // omega = 2 pi f
  Vector amplitude_;
};

/// The bounded disturbance of eq. (1): tau_d = s(t) inner(t), s = min(1, bound / ||inner||_2),
/// i.e. inner scaled down radially so that ||tau_d||_2 <= bound = eps_d, and inner itself
/// when it is inside the ball. Continuous in t when inner is.
class NormBoundedDisturbance final : public Disturbance {
 public:
  /// inner not null; bound finite > 0 [N m]. Throws ConfigError ("disturbance.bound").
  NormBoundedDisturbance(std::unique_ptr<Disturbance> inner, double bound);
  int dof() const noexcept override { return inner_->dof(); }
  void evaluate(double t, VectorRef tau_d) const noexcept override;
  std::unique_ptr<Disturbance> clone() const override;
  const Disturbance& inner() const noexcept { return *inner_; }
  double bound() const noexcept { return bound_; }

 private:
  std::unique_ptr<Disturbance> inner_;
  double bound_;
};

/// The sum of its terms (none: tau_d = 0). evaluate() accumulates through a preallocated
/// mutable work vector: one instance is not thread-safe (clone() one per thread; clone()
/// deep-copies the terms).
class SumDisturbance final : public Disturbance {
 public:
  /// Every term not null with dof() == dof; throws ConfigError ("disturbance.terms[k]").
  SumDisturbance(int dof, std::vector<std::unique_ptr<Disturbance>> terms);
  int dof() const noexcept override { return dof_; }
  void evaluate(double t, VectorRef tau_d) const noexcept override;
  std::unique_ptr<Disturbance> clone() const override;
  int size() const noexcept { return static_cast<int>(terms_.size()); }
  const Disturbance& term(int k) const noexcept { return *terms_[static_cast<std::size_t>(k)]; }

 private:
  int dof_;
  std::vector<std::unique_ptr<Disturbance>> terms_;
  mutable Vector work_;  // n
};

}  // namespace safetwist::sim
