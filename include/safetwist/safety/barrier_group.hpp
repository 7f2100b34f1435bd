#pragma once
/// \file
/// A group of m position barriers h_j(q, t) >= 0 evaluated together (one kinematics pass for
/// all of them): the task-space and self-collision barriers of a robot file
/// (mujoco/task_space_barriers.hpp), kept by the reference governor and the CBF filter beside
/// the linear constraints and the single PositionBarriers (reference_constraint_set.hpp).
///
/// Unlike PositionBarrier a barrier of a group may depend on time (an obstacle that moves):
///
///     h' = g^T q' + h_t,    h'' = g^T q'' + c,     g = grad_q h  (n entries)
///
/// where h_t = dh/dt at fixed q, and c holds every term of h'' but g^T q'': q'^T Hess h q',
/// the terms in J' q' and in the rate of the normal, 2 q'^T grad h_t and h_tt. A static
/// barrier has h_t = 0 and c = q'^T Hess h q'.
///
/// Real-time status: evaluate() and values() are noexcept and allocation-free; they use the
/// group's own workspace, so one instance must not be used from two threads at once (clone()
/// gives each its own). Construction and clone() allocate.

#include <memory>
#include <string>

#include "safetwist/common/types.hpp"

namespace safetwist::safety {

/// h, g, h_t and c of every barrier of a group (see the file comment); sized m, m x n.
struct BarrierTerms {
  Vector value;      ///< h_j (m)
  Matrix gradient;   ///< row j = g_j^T (m x n)
  Vector time_rate;  ///< h_t,j
  Vector curvature;  ///< c_j
  void resize(int m, int n) {
    value.setZero(m);
    gradient.setZero(m, n);
    time_rate.setZero(m);
    curvature.setZero(m);
  }
};

class BarrierGroup {
 public:
  virtual ~BarrierGroup() = default;
  /// Number of joints n.
  virtual int dof() const noexcept = 0;
  /// Number of barriers m.
  virtual int size() const noexcept = 0;
  /// Barrier j's name (for the log's columns and the messages), 0 <= j < size().
  virtual const std::string& name(int j) const noexcept = 0;
  /// The terms at (q, q', t) into `out` (already sized m, m x n: BarrierTerms::resize). A
  /// non-finite value means the barrier could not be evaluated (the stages then act as on a
  /// non-finite input).
  virtual void evaluate(ConstVectorRef q, ConstVectorRef q_dot, double t,
                        BarrierTerms& out) noexcept = 0;
  /// h_j(q, t) only, into h (m entries): the cheaper pass for measuring.
  virtual void values(ConstVectorRef q, double t, VectorRef h) noexcept = 0;
  /// An independent copy (its own workspace). Allocates.
  virtual std::unique_ptr<BarrierGroup> clone() const = 0;
};

}  // namespace safetwist::safety
