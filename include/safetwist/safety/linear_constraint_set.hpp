#pragma once
/// \file
/// Linear holonomic joint-space constraints (method.md section 5, paper eq. 30-31):
///
///     hard (the admissible set Phi):  phi_i(q) = w_i^T q + b_i            <= 0
///     tightened (the CPI set S):      s_i(q)   = w_i^T q + b_i + delta_i  <= 0
///
/// i = 0..r-1 (indices in this API and in its error messages are 0-based), q and w_i in R^n.
/// delta_i >= 0 ("tolerance") is the margin the sliding-mode transients may use.
///
/// Real-time status: the constructor validates and allocates; every other method is
/// noexcept and allocation-free.

#include <vector>

#include "safetwist/common/types.hpp"

namespace safetwist::safety {

/// One constraint: hard w^T q + b <= 0; tightened w^T q + b + tolerance <= 0.
struct LinearConstraint {
  Vector w;                ///< normal, n entries, nonzero
  double b = 0.0;          ///< offset
  double tolerance = 0.0;  ///< delta >= 0 (eq. 31)
};

class LinearConstraintSet {
 public:
  /// Validates and stores the constraints. Throws ConfigError, naming the constraint index,
  /// unless dof >= 1 and every constraint has: w with dof finite entries and nonzero norm,
  /// finite b, finite tolerance >= 0. Also throws if the tightened set S is empty; the
  /// message names an irreducible subset of constraints that conflict (found from the
  /// Farkas certificate of PolyhedralProjector). Zero constraints, duplicate and linearly
  /// dependent constraints are accepted.
  LinearConstraintSet(int dof, std::vector<LinearConstraint> constraints);

  /// Number of joints n.
  int dof() const noexcept { return dof_; }
  /// Number of constraints r.
  int size() const noexcept { return static_cast<int>(constraints_.size()); }
  const std::vector<LinearConstraint>& constraints() const noexcept { return constraints_; }
  /// W, r x n, row i = w_i^T.
  const Matrix& normals() const noexcept { return normals_; }
  /// b, r entries.
  const Vector& hardOffsets() const noexcept { return hard_offsets_; }
  /// b_i + delta_i, r entries (the c_i of PolyhedralProjector).
  const Vector& tightenedOffsets() const noexcept { return tightened_offsets_; }

  /// phi_i = w_i^T q + b_i. q: n entries, phi: r entries (sizes are the caller's
  /// precondition, checked by eigen_assert only). Real-time safe.
  void hardValues(ConstVectorRef q, VectorRef phi) const noexcept;
  /// s_i = w_i^T q + b_i + delta_i. q: n entries, s: r entries. Real-time safe.
  void tightenedValues(ConstVectorRef q, VectorRef s) const noexcept;

 private:
  int dof_;
  std::vector<LinearConstraint> constraints_;
  Matrix normals_;
  Vector hard_offsets_;
  Vector tightened_offsets_;
};

}  // namespace safetwist::safety
