#pragma once
/// \file
/// The quadratic program of the CBF safety filter (cbf_qp_filter.hpp), with rows that
/// change every call:
///
///     x = argmin ||x - x_t||^2   subject to   G x <= g                           (4)
///
/// x, x_t in R^n, G r x n, g in R^r. (4) is the Euclidean projection of x_t onto a
/// polyhedron, solved exactly by PolyhedralProjector (Goldfarb-Idnani dual active set,
/// H = I) after replacing its rows in place (setConstraints: c_i = -g_i). The multipliers
/// lambda_i >= 0 satisfy x_t - x = G^T lambda, lambda_i (G_i x - g_i) = 0. If x_t is
/// feasible, x == x_t bit for bit.
///
/// Relaxation. When (4) is infeasible (rows that conflict) or its solver stops at the
/// iteration limit, the relaxed problem
///
///     min ||x - x_t||^2 + rho ||s||^2   subject to   G x - s <= g                 (5)
///
/// is solved instead. It is always feasible; at its optimum s = max(0, G x - g) >= 0 is
/// the violation of each row. With y = (x, sqrt(rho) s) it is the projection of (x_t, 0)
/// onto {y : [G, -I / sqrt(rho)] y <= g} in n + r variables, whose rows are linearly
/// independent for any G, solved by a second preallocated projector. Its KKT conditions:
/// x - x_t + G^T lambda = 0, s = lambda / rho, lambda >= 0, G x - s <= g,
/// lambda_i (G_i x - s_i - g_i) = 0.
///
/// Real-time status: the constructor allocates both projectors; solve() and every accessor
/// are noexcept and allocation-free. One instance must not be used from two threads at once.

#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/safety/polyhedral_projector.hpp"

namespace safetwist::safety {

class CbfQp {
 public:
  /// n >= 1 variables, r >= 0 rows, rho = relaxation_weight finite and > 0. Throws
  /// ConfigError ("safety.relaxation_weight", or the sizes) otherwise.
  CbfQp(int n, int r, double relaxation_weight);

  int dof() const noexcept { return dof_; }
  int size() const noexcept { return projector_.size(); }
  double relaxationWeight() const noexcept { return relaxation_weight_; }

  /// Solves (4), or (5) if (4) is infeasible. G: r x n, g and target: r and n entries.
  /// Real-time safe. Returns
  ///   kOk              solution() solves (4) (== target if target is feasible);
  ///   kInfeasible      (4) has no solution; solution() solves (5), relaxation() = s;
  ///   kIterationLimit  (4) stopped at its iteration limit; solution() solves (5) (or is
  ///                    the last iterate of (5) if that too stopped: finite);
  ///   kSizeMismatch    wrong sizes; nothing is computed;
  ///   kNonFiniteInput  G, g or target holds NaN/Inf (or a row norm overflows): nothing is
  ///                    computed, solution() = the last one;
  ///   kNonFiniteOutput a solver value overflowed; solution() is not meaningful.
  Status solve(ConstMatrixRef G, ConstVectorRef g, ConstVectorRef target) noexcept;

  /// x after the last solve(), n entries.
  const Vector& solution() const noexcept { return solution_; }
  /// lambda, r entries, of (4) or (5) (whichever gave solution()).
  const Vector& multipliers() const noexcept { return multipliers_; }
  /// s of (5), r entries (>= 0); zero after an exact solve of (4).
  const Vector& relaxation() const noexcept { return relaxation_; }
  /// Rows tight at solution() (of (4), or of (5) when relaxed); 0 when x = x_t.
  int activeCount() const noexcept { return active_count_; }
  /// Whether the last solve() fell back to (5).
  bool relaxed() const noexcept { return relaxed_; }

  /// The solvers of (4) and (5) (working sets, certificates) after the last solve().
  const PolyhedralProjector& projector() const noexcept { return projector_; }
  const PolyhedralProjector& relaxedProjector() const noexcept { return relaxed_projector_; }

 private:
  // Solves (5) from the rows already in projector_ form (offsets_ = -g).
  Status solveRelaxed(ConstMatrixRef G, ConstVectorRef target) noexcept;

  int dof_;
  double relaxation_weight_;
  double relaxation_scale_;                // 1 / sqrt(rho)
  PolyhedralProjector projector_;          // n variables, r rows: (4)
  PolyhedralProjector relaxed_projector_;  // n + r variables, r rows: (5)
  Vector offsets_;                         // r, -g
  Matrix relaxed_rows_;                    // r x (n + r), [G, -I / sqrt(rho)]
  Vector relaxed_target_;                  // n + r, (x_t, 0)
  Vector solution_;                        // n
  Vector multipliers_;                     // r
  Vector relaxation_;                      // r
  int active_count_ = 0;
  bool relaxed_ = false;
};

}  // namespace safetwist::safety
