#pragma once
/// \file
/// The paper's safety layer: reference shaping onto the controlled-invariant set S
/// (method.md section 5, paper Sec. 4, eq. 30-33).
///
/// Given the desired q_d, q_d', q_d'' (n entries each) and S = {q : s_i(q) = w_i^T q + b_i +
/// delta_i <= 0, i = 0..r-1} from a LinearConstraintSet, each tick computes
///
///     q_r   = argmin_{q in S} ||q - q_d||                 (Euclidean projection)
///     q_r'  = P q_d',   q_r'' = P q_d'',                   (eq. 32)
///     P     = I - W_A^T (W_A W_A^T)^-1 W_A
///
/// with A the set of constraints active (tight) at q_r when q_d is outside S (W_A = rows
/// w_i^T, i in A). Equivalently q_r = P q_d - W_A^T (W_A W_A^T)^-1 beta_A with beta_i = b_i +
/// delta_i, so w_i^T q_r = -(b_i + delta_i) for i in A. If q_d is in S, q_r = q_d and
/// q_r' = q_d', q_r'' = q_d'' bit for bit (A = {}, P = I). The projection is computed by
/// PolyhedralProjector (Goldfarb-Idnani dual active set with identity Hessian), which
/// handles duplicate and linearly dependent active constraints without NaN. A may hold
/// dependent normals (duplicates, or more than n constraints through a corner), so P is
/// applied as I - U U^T with U an orthonormal basis of span{w_i : i in A}, never through
/// (W_A W_A^T)^-1. The multipliers satisfy q_d - q_r = sum_i lambda_i w_i, lambda_i >= 0,
/// lambda_i s_i(q_r) = 0; with dependent active normals they are not unique, and the solver
/// puts them on an independent subset of A (PolyhedralProjector::workingSet()).
///
/// q_r is continuous in q_d; q_r' and q_r'' jump when A changes (method.md section 5).
///
/// Tolerances and limits (PolyhedralProjector): violated means s_i > 1e-12 (|w_i|^T|q| +
/// |b_i + delta_i|); tight means s_i >= -1e-10 times the same scale; normals within a relative
/// 1e-9 of the span of others are treated as dependent. Feasibility of the returned q_r is
/// to rounding (s_i <= ~1e-12 relative). Sets whose normals are parallel to within that
/// 1e-9 and whose faces meet at such a sliver are at the limit of double precision: there the
/// solver may report kInfeasible (q_r then violates one constraint by about 1e-8 relative).
///
/// The held reference: the last q_r of a call that returned kOk (initially the point of S
/// nearest to the origin, i.e. the origin itself when it is in S). When no valid reference
/// can be computed (non-finite input or output) the outputs are set to the held reference
/// with zero velocity and acceleration: the reference stops at a safe point, never NaN.
/// Such calls are counted (nonFiniteEvents()). Recovery: the projection has no state but
/// the held reference, so the first valid call after a failure gives exactly what a fresh
/// shaper gives for the same input.
///
/// As a ReferenceStage (safety_stage.hpp) its typeName() is "reference_shaping".
///
/// Real-time status: the constructor and clone() allocate; shape(), project() and every
/// accessor are noexcept and allocation-free. One instance must not be used from two
/// threads at once.

#include <span>

#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/safety/polyhedral_projector.hpp"
#include "safetwist/safety/safety_stage.hpp"
#include "safetwist/safety/stage_entry.hpp"

namespace safetwist::safety {

/// The registry entry of `reference_shaping`.
SafetyStageEntry referenceShapingEntry();

class ReferenceShaper final : public ReferenceStage {
 public:
  /// Takes the (already validated, nonempty) constraint set and sizes every workspace.
  /// Throws ConfigError only if the initial held reference cannot be computed.
  explicit ReferenceShaper(LinearConstraintSet constraints);

  /// Shapes (q_d, q_d', q_d'') into (q_r, q_r', q_r''), all n entries; each output may be the
  /// same vector as its own input. Real-time safe. Returns
  ///   kOk              the projection and eq. (32);
  ///   kSizeMismatch    a vector does not have n entries; outputs of the right size are set
  ///                    to the held reference / zero;
  ///   kNonFiniteInput  q_d, q_d' or q_d'' holds NaN/Inf: q_r = held reference, q_r' = q_r''
  ///                    = 0; activeCount()/multiplier() still describe the previous call;
  ///   kNonFiniteOutput a computed value overflowed (huge finite inputs): outputs as for
  ///                    kNonFiniteInput (activeCount() describes the failed solver run);
  ///   kIterationLimit, kInfeasible  (not expected for a validated set) q_r = the solver's
  ///                    last finite iterate, q_r' = P q_d', q_r'' = P q_d'' with its active
  ///                    set; the held reference is not updated.
  /// Outputs are always finite.
  Status shape(ConstVectorRef qd, ConstVectorRef qd_dot, ConstVectorRef qd_ddot, VectorRef qr,
               VectorRef qr_dot, VectorRef qr_ddot) noexcept override;

  /// Position only: q_r = projection of q_d onto S, with the same statuses and fallbacks as
  /// shape(). Real-time safe.
  Status project(ConstVectorRef qd, VectorRef qr) noexcept;

  /// |A| after the last call, and the active constraint indices (ascending): the
  /// constraints tight at q_r, empty when q_d was in S. |A| exceeds n only when redundant
  /// constraints pass through q_r; rank(W_A) <= n always.
  int activeCount() const noexcept override { return projector_.tightCount(); }
  std::span<const int> activeIndices() const noexcept { return projector_.tightIndices(); }
  /// Lagrange multiplier lambda_i >= 0 of constraint i after the last call (0 if inactive or
  /// i out of range): q_d - q_r = sum_i lambda_i w_i.
  double multiplier(int i) const noexcept { return projector_.multiplier(i); }
  /// Add/drop iterations of the last solver run (bounded by the solver's maxIterations()).
  int iterations() const noexcept { return projector_.iterations(); }
  /// shape() and project() calls that returned kNonFiniteInput or kNonFiniteOutput since
  /// construction.
  long nonFiniteEvents() const noexcept override { return non_finite_events_; }

  /// The reference used when no valid q_r can be computed (see the file comment).
  const Vector& heldReference() const noexcept { return held_reference_; }
  const LinearConstraintSet& constraints() const noexcept { return constraints_; }
  /// The solver (working set, tangent rank, infeasibility certificate) of the last call.
  const PolyhedralProjector& projector() const noexcept { return projector_; }
  int dof() const noexcept override { return constraints_.dof(); }
  /// "reference_shaping".
  const char* typeName() const noexcept override { return "reference_shaping"; }
  /// An independent copy (same constraints, held reference and last results). Allocates.
  std::unique_ptr<ReferenceStage> clone() const override;

  /// The fallback output: q_r = heldReference(), q_r' = q_r'' = 0, written into each output
  /// that has n entries (the others are left alone). Real-time safe.
  void writeHeld(VectorRef qr, VectorRef qr_dot, VectorRef qr_ddot) const noexcept;
  void writeHeld(VectorRef qr) const noexcept;

 private:
  LinearConstraintSet constraints_;
  PolyhedralProjector projector_;
  Vector held_reference_;  // n
  long non_finite_events_ = 0;
};

}  // namespace safetwist::safety
