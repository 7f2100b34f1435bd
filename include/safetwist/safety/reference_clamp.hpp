#pragma once
/// \file
/// The naive reference saturation many stacks use, a baseline for the paper's reference
/// shaping (issue 3, `safety.method: clamp`):
///
///     q_r   = argmin_{q in S} ||q - q_d||     (the same projection as ReferenceShaper)
///     q_r'  = q_d',   q_r'' = q_d''           (no derivative handling)
///
/// S = {q : w_i^T q + b_i + delta_i <= 0} from a LinearConstraintSet. While a constraint is
/// active q_r stays on its face but q_r' is in general not tangent to it (w_i^T q_r' != 0,
/// where ReferenceShaper gives P q_d' with w_i^T P q_d' = 0), so the controller is asked to
/// track a reference whose velocity points out of S, and q_r' and q_r'' are inconsistent
/// with q_r (q_r is not the integral of q_r'). This is what the comparison is meant to show.
///
/// The projection, the held reference and its fallbacks are those of ReferenceShaper (this
/// class wraps one): on kSizeMismatch, kNonFiniteInput (q_d, q_d' or q_d'' not finite) and
/// kNonFiniteOutput the outputs are the held reference with zero q_r', q_r''; on the
/// warnings kIterationLimit and kInfeasible q_r is the solver's last finite iterate and the
/// derivatives pass through. Outputs are always finite. The non-finite calls are counted
/// (nonFiniteEvents()); as for the shaper, the first valid call after one gives exactly
/// what a fresh clamp gives.
///
/// Real-time status: the constructor and clone() allocate; shape() and every accessor are
/// noexcept and allocation-free. One instance must not be used from two threads at once.

#include <memory>

#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/safety/reference_shaper.hpp"
#include "safetwist/safety/safety_stage.hpp"
#include "safetwist/safety/stage_entry.hpp"

namespace safetwist::safety {

/// The registry entry of `clamp`.
SafetyStageEntry clampEntry();

class ReferenceClamp final : public ReferenceStage {
 public:
  /// Takes the (already validated, nonempty) constraint set; throws ConfigError as
  /// ReferenceShaper does.
  explicit ReferenceClamp(LinearConstraintSet constraints);

  /// (q_d, q_d', q_d'') -> (q_r, q_r', q_r''), all n entries; outputs may alias inputs.
  /// Statuses and fallbacks as in the file comment. Real-time safe.
  Status shape(ConstVectorRef qd, ConstVectorRef qd_dot, ConstVectorRef qd_ddot, VectorRef qr,
               VectorRef qr_dot, VectorRef qr_ddot) noexcept override;

  int dof() const noexcept override { return shaper_.dof(); }
  /// "clamp".
  const char* methodName() const noexcept override { return "clamp"; }
  /// Constraints tight at q_r in the last shape() (0 when q_d was in S).
  int activeCount() const noexcept override { return shaper_.activeCount(); }
  /// shape() calls that returned kNonFiniteInput or kNonFiniteOutput since construction.
  long nonFiniteEvents() const noexcept override { return non_finite_events_; }
  std::unique_ptr<ReferenceStage> clone() const override;

  /// The projection machinery: active indices, multipliers, held reference, constraints.
  const ReferenceShaper& projection() const noexcept { return shaper_; }

 private:
  ReferenceShaper shaper_;
  long non_finite_events_ = 0;
};

}  // namespace safetwist::safety
