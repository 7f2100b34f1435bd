#pragma once
/// \file
/// The constraints the reference governor (reference_governor.hpp) keeps on the reference
/// (q_r, q_r', q_r''): the general constraints of the paper's Problem 2 (eq. 26-28) of the
/// kinds that can be expressed per tick as conditions linear in q_r'':
///
///     linear position   s_i(q_r) = w_i^T q_r + b_i + delta_i <= 0     (LinearConstraintSet;
///                       h_i = -s_i, relative degree two; the tolerance delta_i is the margin)
///     nonlinear position h_j(q_r) >= 0                                  (PositionBarrier;
///                       relative degree two, with gradient and curvature term)
///     time-varying       h_j(q_r, t) >= 0, in groups evaluated together (BarrierGroup: the
///                       task-space and self-collision barriers; h' = g^T q' + h_t)
///     joint velocity    |q_r,i'| <= v_max,i                             (relative degree one)
///     joint acceleration |q_r,i''| <= a_max,i                           (relative degree zero)
///
/// Limits are in rad/s and rad/s^2 per joint; +inf means "no limit" for that joint (the
/// default). All n entries, n = dof().
///
/// Real-time status: configuration only (construction, setters and copies allocate and may
/// throw ConfigError); the accessors are noexcept and allocation-free.

#include <memory>
#include <vector>

#include "safetwist/common/types.hpp"
#include "safetwist/safety/barrier_group.hpp"
#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/safety/position_barrier.hpp"

namespace safetwist::safety {

class ReferenceConstraintSet {
 public:
  /// No constraint at all on n >= 1 joints (throws ConfigError if n < 1).
  explicit ReferenceConstraintSet(int dof);
  /// The linear position constraints (may be empty); no velocity, acceleration or
  /// nonlinear constraint yet.
  explicit ReferenceConstraintSet(LinearConstraintSet linear);

  ReferenceConstraintSet(const ReferenceConstraintSet& other);
  ReferenceConstraintSet& operator=(const ReferenceConstraintSet& other);
  ReferenceConstraintSet(ReferenceConstraintSet&&) noexcept = default;
  ReferenceConstraintSet& operator=(ReferenceConstraintSet&&) noexcept = default;
  ~ReferenceConstraintSet() = default;

  /// v_max: n entries, each > 0 (NaN rejected; +inf = no limit). Throws ConfigError.
  void setVelocityLimits(Vector v_max);
  /// a_max: n entries, each > 0 (NaN rejected; +inf = no limit). Throws ConfigError.
  void setAccelerationLimits(Vector a_max);
  /// Keeps, per joint, the tighter of the current limits and the given ones (n entries each,
  /// > 0; an empty vector changes nothing). Throws ConfigError as the setters do.
  void tightenLimits(const Vector& v_max, const Vector& a_max);
  /// Adds a copy (clone()) of a nonlinear barrier with dof() == n. Throws ConfigError.
  void addBarrier(const PositionBarrier& barrier);

  int dof() const noexcept { return linear_.dof(); }
  const LinearConstraintSet& linear() const noexcept { return linear_; }
  const Vector& velocityLimits() const noexcept { return velocity_limits_; }
  const Vector& accelerationLimits() const noexcept { return acceleration_limits_; }
  int barrierCount() const noexcept { return static_cast<int>(barriers_.size()); }
  /// Barrier j, 0 <= j < barrierCount() (precondition).
  const PositionBarrier& barrier(int j) const noexcept { return *barriers_[j]; }
  /// Adds a copy (clone()) of a barrier group with dof() == n. Throws ConfigError.
  void addGroup(const BarrierGroup& group);
  int groupCount() const noexcept { return static_cast<int>(groups_.size()); }
  const BarrierGroup& group(int k) const noexcept { return *groups_[k]; }
  /// Number of position constraints: linear().size() + barrierCount() + the groups' sizes.
  int positionCount() const noexcept { return linear_.size() + barrierCount() + group_rows_; }

  /// Every position constraint at (q, q', t) as h, g, h_t and c (barrier_group.hpp), in the
  /// order linear (h = -(w^T q + b + delta), g = -w, h_t = c = 0), barriers (h_t = 0), then
  /// the groups. `terms` must be sized positionCount() x n (BarrierTerms::resize). Real-time
  /// safe (non-const: the groups evaluate in their own workspace).
  void evaluatePositions(ConstVectorRef q, ConstVectorRef q_dot, double t,
                         BarrierTerms& terms) noexcept;

 private:
  LinearConstraintSet linear_;
  Vector velocity_limits_;      // n, +inf = none
  Vector acceleration_limits_;  // n, +inf = none
  std::vector<std::unique_ptr<PositionBarrier>> barriers_;
  std::vector<std::unique_ptr<BarrierGroup>> groups_;
  std::vector<BarrierTerms> group_terms_;  // one workspace per group
  int group_rows_ = 0;
  Vector gradient_;  // n, a PositionBarrier's gradient
};

}  // namespace safetwist::safety
