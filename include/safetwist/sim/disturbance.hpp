#pragma once
/// \file
/// Additive joint-torque disturbances tau_d(t) of the plant (method.md eq. 1).
/// Real-time status: evaluate() is noexcept and allocation-free.

#include <memory>
#include <vector>

#include "safetwist/common/types.hpp"

namespace safetwist::sim {

class Disturbance {
 public:
  virtual ~Disturbance() = default;
  virtual int dof() const noexcept = 0;
  /// Writes tau_d(t) (n).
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

}  // namespace safetwist::sim
