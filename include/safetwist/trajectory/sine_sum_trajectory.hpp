#pragma once
/// \file
/// A sum of sines in R^n, with its exact first and second derivatives:
///
///     p(t)   = sum_k a_k sin(2 pi f_k t + phi_k)
///     p'(t)  = sum_k 2 pi f_k a_k cos(2 pi f_k t + phi_k)
///     p''(t) = -sum_k (2 pi f_k)^2 a_k sin(2 pi f_k t + phi_k)
///
/// (a_k in R^n, f_k in Hz, phi_k in rad). The path of a moving obstacle (an offset added to
/// its position: mujoco/task_space_barriers.hpp). Real-time status: sample() as Trajectory.

#include <vector>

#include "safetwist/trajectory/trajectory.hpp"

namespace safetwist::trajectory {

struct SineTerm {
  Vector amplitude;        ///< a_k, n entries, finite
  double frequency = 0.0;  ///< f_k (Hz), finite, >= 0
  double phase = 0.0;      ///< phi_k (rad), finite
};

class SineSumTrajectory final : public Trajectory {
 public:
  /// n >= 1 and every term's amplitude with n finite entries, frequency finite >= 0, phase
  /// finite (throws ConfigError naming the term, 1-based). No term: p = 0.
  SineSumTrajectory(int dof, std::vector<SineTerm> terms);
  int dof() const noexcept override { return dof_; }
  void sample(double t, VectorRef q, VectorRef v, VectorRef a) const noexcept override;
  std::unique_ptr<Trajectory> clone() const override;
  const std::vector<SineTerm>& terms() const noexcept { return terms_; }

 private:
  int dof_;
  std::vector<SineTerm> terms_;
};

}  // namespace safetwist::trajectory
