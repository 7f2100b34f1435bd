#pragma once
/// \file
/// Euclidean projection onto a polyhedron, the numerical core of the safety layer
/// (method.md section 5, paper eq. 30-32):
///
///     q* = argmin_q 1/2 ||q - q_t||^2   subject to   s_i(q) = w_i^T q + c_i <= 0,  i = 0..r-1
///
/// with q, q_t, w_i in R^n. For the reference shaper c_i = b_i + delta_i (eq. 31), q_t = q_d
/// and q* = q_r.
///
/// Method: the dual active-set method of Goldfarb and Idnani (1983, "A numerically stable
/// dual method for solving strictly convex quadratic programs") specialised to the identity
/// Hessian, so that their J = L^-T Q is just the orthogonal factor Q of the active normals.
/// The iterate is always dual feasible: with A the working set and lambda_j >= 0,
///
///     q = q_t - sum_{j in A} lambda_j w_j,      s_j(q) = 0 for j in A.
///
/// Starting from q = q_t, A = {}, each iteration takes the most violated constraint p
/// (largest s_p / ||w_p||) and, with N = [w_j]_{j in A} (n x |A|) = Q_1 R,
///
///     z = (I - N N^+) w_p = w_p - Q_1 Q_1^T w_p    (primal step direction)
///     r = N^+ w_p         = R^-1 Q_1^T w_p        (dual step direction)
///     t1 = min_{j in A, r_j > 0} lambda_j / r_j    (partial step: blocking constraint l)
///     t2 = s_p(q) / (w_p^T z)                      (full step: p becomes active)
///     q <- q - t z,  lambda_A <- lambda_A - t r,  lambda_p <- lambda_p + t,  t = min(t1, t2)
///
/// and then adds p (t = t2) or drops l (t = t1) and repeats with the same p. When w_p is
/// linearly dependent on the active normals (z = 0: duplicate, scaled duplicate or
/// combination), t2 = inf and the step is purely dual (q does not move) and drops l; this is
/// what makes dependent constraints work without ever forming a singular (N^T N)^-1. If
/// also no r_j > 0, no t makes p feasible: the set is empty, and w_p = N r with r <= 0 is a
/// Farkas certificate that names the conflicting constraints (see conflictingConstraints()),
/// unless (a) s_p is within the rounding of the certificate's combination s_p + sum_j (-r_j)
/// s_j (p touches the current face from outside, e.g. a zero-width slab or a combination row
/// through a corner): then p counts as satisfied for this solve; or (b) the certificate's
/// constant part c_p + sum_j (-r_j) c_j is not positive, so that s_p > 0 comes from the tiny
/// residual z (nearly parallel normals): then the ordinary full step is taken.
/// The working-set normals stay linearly independent, so |A| <= n. In exact arithmetic the
/// dual objective increases strictly at each step, so the method terminates; the iteration
/// count is still bounded by maxIterations() for real-time use.
///
/// The factorisation Q_1 R of the working-set normals is kept in preallocated n x n buffers
/// by modified Gram-Schmidt with one re-orthogonalisation pass: a column is appended when a
/// constraint is added and the factor is rebuilt (O(n |A|^2)) when one is dropped.
///
/// Refinement. Many steps in an ill-conditioned working set (nearly parallel normals) let
/// rounding drift q away from the projection of q_t onto the working set's affine hull. When
/// no constraint is violated, q is therefore recomputed once from the factorisation,
/// q = q_t - Q_1 (Q_1^T q_t - y), R^T y = -c_A, with lambda = R^-1 (Q_1^T q_t - y); the result
/// is accepted if lambda >= 0 (to tolerance) and the working set stays tight, and the
/// violation check is repeated.
///
/// Working set and tight set. The working set A (workingSet()) is independent and carries
/// the multipliers. The set T of constraints tight at q* (tightIndices()) contains A and is
/// larger when redundant constraints pass through q* (e.g. q1 <= 1, q2 <= 1, q1 + q2 <= 2 at
/// q* = (1,1), where the solver may stop with A = {q1 + q2 <= 2} alone). The derivative of
/// the projection map is the orthogonal projector onto the tangent space of the face q* lies
/// on, P = I - W_T^+ W_T (eq. 32 with the active set taken as T), which differs from
/// I - W_A^+ W_A in that case; projectOntoActiveTangent() therefore uses an orthonormal
/// basis of span{w_i : i in T}. T is empty when the target is feasible (q* = q_t, P = I).
/// Where q_t - q* lies on the relative boundary of the normal cone the projection is not
/// differentiable and P is one of its one-sided derivatives.
///
/// Tolerances (relative, see the constants below):
///   - constraint i counts as violated when s_i(q) > kViolationTolerance * (|w_i|^T |q| +
///     |c_i|), i.e. beyond the rounding error of evaluating s_i itself (and, for a p that
///     depends on A with r <= 0, beyond kViolationTolerance times the same scale summed
///     over the certificate's combination);
///   - a refined multiplier counts as nonnegative when lambda_j ||w_j|| >=
///     -kDependenceTolerance ||q_t - q||;
///   - constraint i counts as tight at q* when s_i(q*) >= -kTightTolerance * (|w_i|^T |q*| +
///     |c_i|);
///   - w_p counts as dependent on the active normals when ||z|| <= kDependenceTolerance *
///     ||w_p|| (the same test decides which tight normals extend the tangent basis), and in
///     that case only r_j with r_j ||w_j|| > kDependenceTolerance ||w_p|| count as blocking
///     (and only r_j with -r_j ||w_j|| > kDependenceTolerance ||w_p|| enter the
///     infeasibility certificate).
///
/// Real-time status: the constructor allocates every workspace (sized by n and r); solve()
/// and every accessor are noexcept and allocation-free. One instance must not be used from
/// two threads at once (copy it: copies are independent).

#include <span>
#include <vector>

#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"

namespace safetwist::safety {

class PolyhedralProjector {
 public:
  /// Relative tolerance on s_i(q) for "violated" (see the file comment).
  static constexpr double kViolationTolerance = 1e-12;
  /// Relative tolerance on s_i(q*) for "tight at the solution" (see the file comment).
  static constexpr double kTightTolerance = 1e-10;
  /// Relative tolerance on ||z|| / ||w_p|| for "linearly dependent on the active normals".
  static constexpr double kDependenceTolerance = 1e-9;
  /// maxIterations() = kIterationsPerConstraint * (r + n + 1).
  static constexpr int kIterationsPerConstraint = 10;

  /// normals: r x n, row i = w_i^T; offsets: r entries c_i. r = 0 is allowed (q* = q_t).
  /// Throws ConfigError if n < 1, the sizes disagree, an entry is not finite or a row is
  /// zero. Does not check that the set is nonempty (LinearConstraintSet does, with solve()).
  PolyhedralProjector(Matrix normals, Vector offsets);

  int dof() const noexcept { return dof_; }
  int size() const noexcept { return static_cast<int>(offsets_.size()); }
  int maxIterations() const noexcept { return max_iterations_; }

  /// Replaces the normals (r x n, row i = w_i^T) and offsets (r entries c_i) in place, for
  /// problems whose rows change every tick (the CBF-QP filter). The sizes r and n are fixed
  /// at construction. Real-time safe (noexcept, allocation-free). Returns
  ///   kOk              the new rows are used by the next solve();
  ///   kSizeMismatch    normals is not r x n or offsets not r; nothing is changed;
  ///   kNonFiniteInput  an entry, or a row norm ||w_i|| (overflow), is not finite; nothing
  ///                    is changed.
  /// Unlike the constructor, a zero row (||w_i|| evaluates to 0, including underflow) is
  /// accepted: 0^T q + c_i <= 0 does not depend on q, so for c_i <= 0 the row is satisfied
  /// everywhere and is skipped by solve() (never in A or T, multiplier 0); for c_i > 0 the
  /// set is empty and solve() returns kInfeasible with solution() = target and the
  /// certificate {i} with weight 1. The results of the previous solve() (solution(),
  /// multipliers, A, T) are kept until the next solve().
  Status setConstraints(ConstMatrixRef normals, ConstVectorRef offsets) noexcept;

  /// Projects target (n) onto the polyhedron; the result is solution(). Real-time safe.
  ///   kOk              solution() is the projection (solution() == target exactly if the
  ///                    target is feasible).
  ///   kSizeMismatch    target does not have n entries; nothing is computed.
  ///   kNonFiniteInput  target holds NaN/Inf; solution() = target, A = T = {}.
  ///   kNonFiniteOutput a computed value (the iterate or a multiplier) overflowed; solution()
  ///                    may be non-finite, T = {}. Every other status has a finite solution()
  ///                    and finite multipliers.
  ///   kInfeasible      the set is empty (or numerically so); solution() is the last iterate
  ///                    and conflictingConstraints() holds the certificate.
  ///   kIterationLimit  stopped after maxIterations(); solution() is the last iterate (finite,
  ///                    satisfies the working-set constraints, may violate others).
  Status solve(ConstVectorRef target) noexcept;

  /// solve(target), then projection = solution(); kSizeMismatch (nothing computed) unless
  /// projection has n entries. Real-time safe.
  Status solve(ConstVectorRef target, VectorRef projection) noexcept;

  /// The last iterate of the last solve() (n entries).
  const Vector& solution() const noexcept { return q_; }

  /// out = P v with P = I - W_T^+ W_T = I - U U^T, U an orthonormal basis of the normals
  /// tight at solution(): the orthogonal projector onto the tangent space of the active
  /// constraints (eq. 32). v and out have n entries and may be the same vector (otherwise
  /// nothing is written). Real-time safe.
  void projectOntoActiveTangent(ConstVectorRef v, VectorRef out) const noexcept;

  /// The working set A after the last solve(): linearly independent normals (|A| <= n), in
  /// order of addition; the constraints that carry the multipliers.
  int workingSetSize() const noexcept { return active_count_; }
  std::span<const int> workingSet() const noexcept {
    return {active_.data(), static_cast<std::size_t>(active_count_)};
  }
  /// T: the constraints tight at solution() (ascending). Contains A; may exceed n when
  /// redundant constraints pass through the solution; empty when A is (target feasible).
  int tightCount() const noexcept { return tight_count_; }
  std::span<const int> tightIndices() const noexcept {
    return {tight_.data(), static_cast<std::size_t>(tight_count_)};
  }
  /// rank(W_T) = n - rank(P).
  int tangentCodimension() const noexcept { return tangent_rank_; }

  /// Lagrange multiplier lambda_i >= 0 of constraint i (0 if not in the working set or i out
  /// of range): target - solution() = sum_i lambda_i w_i.
  double multiplier(int i) const noexcept { return (i >= 0 && i < size()) ? multipliers_(i) : 0.0; }
  /// All r multipliers.
  const Vector& multipliers() const noexcept { return multipliers_; }
  /// Add/drop steps taken by the last solve().
  int iterations() const noexcept { return iterations_; }

  /// After solve() returned kInfeasible: the indices (ascending) of an irreducible
  /// conflicting subset and weights y_i > 0 with sum_i y_i w_i = 0 (to rounding) and
  /// sum_i y_i c_i > 0, so that sum_i y_i s_i(q) = sum_i y_i c_i > 0 for every q. Empty
  /// otherwise.
  std::span<const int> conflictingConstraints() const noexcept {
    return {conflict_indices_.data(), static_cast<std::size_t>(conflict_count_)};
  }
  std::span<const double> conflictWeights() const noexcept {
    return {conflict_weights_.data(), static_cast<std::size_t>(conflict_count_)};
  }

 private:
  // s_i(q) = w_i^T q + c_i, and its rounding scale |w_i|^T|q| + |c_i|.
  double constraintValue(int i, const Vector& q) const noexcept;
  double constraintScale(int i, const Vector& q) const noexcept;
  // For p dependent on A with no blocking constraint: is s_p(q) > 0 rounding of the
  // combination s_p + sum_j (-r_j) s_j, a valid certificate (its constant part > 0), or due
  // to the residual z^T q of nearly parallel normals?
  enum class CombinationTest { kRounding, kCertificate, kResidual };
  CombinationTest testCombination(int p) const noexcept;
  // Re-projects q_t onto the affine hull of the working set (see the .cpp); false if that
  // point is rejected (negative multiplier, or the working set would not stay tight).
  bool refine() noexcept;
  // The most violated inactive constraint, -1 if none, -2 if a value was not finite.
  int mostViolatedConstraint() const noexcept;
  // z_ = w_p - Q_1 Q_1^T w_p and d_ = Q_1^T w_p (two Gram-Schmidt passes).
  void orthogonalize(int p) noexcept;
  // r_ = R^-1 d_ (back substitution on the first active_count_ entries).
  void solveDualDirection() noexcept;
  // Appends p to A with multiplier lambda, using z_ and d_ from orthogonalize(p).
  void addActive(int p, double lambda) noexcept;
  // Removes the constraint at position `position` of A and rebuilds Q_1 R.
  void dropActive(int position) noexcept;
  // Fills the certificate from p and r_ (p dependent on A, no r_j > 0).
  void recordConflict(int p) noexcept;
  // Copies the working-set multipliers into multipliers_.
  void publishMultipliers() noexcept;
  // Finds T and an orthonormal basis U of span{w_i : i in T} at the current iterate.
  void computeTangentSpace() noexcept;
  // The iteration proper, from q_ = target and A = {}.
  Status iterate() noexcept;

  int dof_;
  int max_iterations_;
  Matrix normals_transposed_;  // n x r, column i = w_i (contiguous)
  Vector offsets_;             // r, c_i
  Vector normal_norms_;        // r, ||w_i||

  // Workspace and results of the last solve(), all sized in the constructor.
  Vector target_;                         // n, q_t
  Vector q_;                              // n, current iterate
  Vector refined_;                        // n, candidate of refine()
  Vector refinement_work_;                // n, y then g of refine()
  Matrix orthogonal_;                     // n x n, first |A| columns = Q_1
  Matrix triangular_;                     // n x n, leading |A| x |A| block = R (upper)
  Vector step_direction_;                 // n, z
  Vector projected_normal_;               // n, d = Q_1^T w_p (first |A| entries)
  Vector dual_direction_;                 // n, r (first |A| entries)
  std::vector<int> active_;               // n, working-set indices
  Vector active_multipliers_;             // n, lambda of the working set
  std::vector<char> is_active_;           // r
  std::vector<char> is_ignored_;          // r, violated by rounding only (this solve)
  std::vector<char> is_zero_row_;         // r, w_i = 0 (setConstraints only)
  Vector multipliers_;                    // r
  std::vector<int> tight_;                // r, T
  Matrix tangent_basis_;                  // n x n, first tangent_rank_ columns = U
  std::vector<int> conflict_indices_;     // n + 1
  std::vector<double> conflict_weights_;  // n + 1
  int active_count_ = 0;
  int tight_count_ = 0;
  int tangent_rank_ = 0;
  int conflict_count_ = 0;
  int iterations_ = 0;
};

}  // namespace safetwist::safety
