#pragma once
/// \file
/// The desired trajectory q_d(t) the tracking loop follows (method.md section 6), with its
/// first and second time derivatives q_d'(t) and q_d''(t). One tick of the loop starts here:
/// trajectory gives q_d -> safety layer gives q_r -> controller gives tau.
///
/// Real-time status: sample() is noexcept, allocation-free and const (it reads only data
/// fixed at construction), so one instance may be sampled from several threads at once.
/// Construction and clone() allocate and may throw.

#include <cmath>
#include <limits>
#include <memory>

#include "safetwist/common/types.hpp"

namespace safetwist::trajectory {

/// A desired joint trajectory q_d: R -> R^n, n = dof(), defined for every time t.
class Trajectory {
 public:
  virtual ~Trajectory() = default;

  /// Number of joints n (>= 1).
  virtual int dof() const noexcept = 0;

  /// Writes q = q_d(t), v = q_d'(t), a = q_d''(t); each output must have dof() entries.
  ///
  /// Real-time safe: noexcept, no allocation, no locking. Defensive behaviour instead of
  /// undefined behaviour: if t is NaN, or an output does not have dof() entries, every entry
  /// of all three outputs is set to quiet NaN, so a downstream non-finite check (the safety
  /// layer, the controller) reports "no valid reference" instead of using stale values.
  virtual void sample(double t, VectorRef q, VectorRef v, VectorRef a) const noexcept = 0;

  /// A deep copy. Allocates.
  virtual std::unique_ptr<Trajectory> clone() const = 0;

 protected:
  Trajectory() = default;
  // Copying is for the derived classes (clone()); through a base reference it would slice.
  Trajectory(const Trajectory&) = default;
  Trajectory& operator=(const Trajectory&) = default;

  /// For sample() implementations: returns true when t is not NaN and q, v, a all have dof
  /// entries; otherwise fills all three outputs with quiet NaN and returns false.
  static bool outputsValid(double t, int dof, VectorRef q, VectorRef v, VectorRef a) noexcept {
    if (!std::isnan(t) && q.size() == dof && v.size() == dof && a.size() == dof) return true;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    q.setConstant(nan);
    v.setConstant(nan);
    a.setConstant(nan);
    return false;
  }
};

}  // namespace safetwist::trajectory
