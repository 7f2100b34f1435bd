#pragma once
/// \file
/// Nonlinear position constraints h(q) >= 0 for the reference governor (issue 5; the
/// holonomic case s(q) <= 0 of the paper's Problem 2, eq. 26-28, with h = -s).
///
/// A PositionBarrier supplies, at a joint position q (n entries) and velocity q' (n):
///
///     value(q)          h(q)                           (>= 0 is safe)
///     gradient(q, g)    g = grad h(q), n entries        (the Jacobian row of h)
///     curvature(q, q')  c = q'^T Hess h(q) q'           (the velocity-dependent part of h'')
///
/// so that along a trajectory h' = g^T q' and h'' = g^T q'' + c. The governor
/// (reference_governor.hpp) uses exactly these three numbers per tick; a function that knows
/// h'' in another form only has to return h'' - g^T q'' as its curvature.
///
/// Real-time status: value(), gradient() and curvature() are noexcept, allocation-free and
/// const (an implementation must not keep per-call state: one barrier may be evaluated at
/// two points in one tick); construction and clone() allocate.

#include <memory>

#include <Eigen/Core>

#include "safetwist/common/types.hpp"

namespace safetwist::safety {

class PositionBarrier {
 public:
  virtual ~PositionBarrier() = default;
  /// Number of joints n.
  virtual int dof() const noexcept = 0;
  /// h(q); q has n entries. May return a non-finite value (the governor then holds).
  virtual double value(ConstVectorRef q) const noexcept = 0;
  /// g = grad h(q); q and g have n entries.
  virtual void gradient(ConstVectorRef q, VectorRef g) const noexcept = 0;
  /// q'^T Hess h(q) q'; q and q_dot have n entries.
  virtual double curvature(ConstVectorRef q, ConstVectorRef q_dot) const noexcept = 0;
  /// An independent copy. Allocates.
  virtual std::unique_ptr<PositionBarrier> clone() const = 0;
};

/// The end-effector (tip) of a planar serial arm kept on one side of a line (a table top,
/// or a wall in front of a person):
///
///     p(q)  = sum_{i=1..n} l_i (cos theta_i, sin theta_i),   theta_i = q_1 + ... + q_i
///     h(q)  = (d - margin) - n^T p(q)          with n the unit normal (n^T p <= d - margin)
///
/// with joint angles in rad, lengths in m, the normal pointing out of the allowed side.
/// Derived by hand, with e_i = (cos theta_i, sin theta_i), e_i^perp = (-sin theta_i,
/// cos theta_i), dp/dtheta_i = l_i e_i^perp and theta_i' = q_1' + ... + q_i':
///
///     dh/dq_j = -sum_{i >= j} l_i n^T e_i^perp = sum_{i >= j} l_i (n_x sin theta_i - n_y cos
///     theta_i) p''     = sum_i l_i (e_i^perp theta_i'' - e_i theta_i'^2) h''     = g^T q'' + c, c
///     = q'^T Hess h q' = sum_i l_i theta_i'^2 n^T e_i
///                                                  = sum_i l_i theta_i'^2 (n_x cos theta_i + n_y
///                                                  sin theta_i)
///
/// The paper's lumped 3-link model has no geometry: the caller supplies the lengths. A
/// length of 0 makes that link (not its joint) contribute nothing. O(n) per call.
class PlanarTipHalfPlaneBarrier final : public PositionBarrier {
 public:
  /// lengths: n >= 1 entries, finite, >= 0, at least one > 0 (m). normal: finite, nonzero
  /// (scaled to unit length; offset and margin are divided by the same norm so that the
  /// constraint normal^T p <= offset - margin is unchanged). offset finite, margin finite
  /// and >= 0 (m, in units of the given normal). Throws ConfigError otherwise.
  PlanarTipHalfPlaneBarrier(Vector lengths, const Eigen::Vector2d& normal, double offset,
                            double margin = 0.0);

  int dof() const noexcept override { return static_cast<int>(lengths_.size()); }
  double value(ConstVectorRef q) const noexcept override;
  void gradient(ConstVectorRef q, VectorRef g) const noexcept override;
  double curvature(ConstVectorRef q, ConstVectorRef q_dot) const noexcept override;
  std::unique_ptr<PositionBarrier> clone() const override;

  /// p(q), the tip position (m). Real-time safe.
  Eigen::Vector2d tip(ConstVectorRef q) const noexcept;
  const Vector& lengths() const noexcept { return lengths_; }
  /// The unit normal, and d - margin after scaling (the line is unit_normal^T p = limit).
  const Eigen::Vector2d& unitNormal() const noexcept { return normal_; }
  double limit() const noexcept { return limit_; }

 private:
  Vector lengths_;
  Eigen::Vector2d normal_;
  double limit_;
};

}  // namespace safetwist::safety
