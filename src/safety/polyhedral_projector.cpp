#include "safetwist/safety/polyhedral_projector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"

namespace safetwist::safety {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kNoViolation = -1;
constexpr int kNonFiniteValue = -2;
// ||z|| / ||w_p|| below this is rounding noise of orthogonalize() (two Gram-Schmidt passes).
constexpr double kRoundingLevel = 64.0 * std::numeric_limits<double>::epsilon();

}  // namespace

PolyhedralProjector::PolyhedralProjector(Matrix normals, Vector offsets)
    : dof_(static_cast<int>(normals.cols())), offsets_(std::move(offsets)) {
  if (dof_ < 1) {
    throw ConfigError("PolyhedralProjector: expected normals with n >= 1 columns (one per " +
                      std::string("joint), got ") + std::to_string(normals.cols()));
  }
  checkSize("PolyhedralProjector offsets (one per constraint row)", offsets_.size(),
            normals.rows());
  const int r = static_cast<int>(normals.rows());
  normals_transposed_ = normals.transpose();
  normal_norms_.resize(r);
  for (int i = 0; i < r; ++i) {
    const double norm = normals_transposed_.col(i).norm();
    if (!normals_transposed_.col(i).allFinite() || !std::isfinite(offsets_(i))) {
      throw ConfigError("PolyhedralProjector: constraint " + std::to_string(i + 1) +
                        ": expected finite w and c, found a NaN or Inf");
    }
    if (!(norm > 0.0) || !std::isfinite(norm)) {
      throw ConfigError("PolyhedralProjector: constraint " + std::to_string(i + 1) +
                        ": expected a normal w with nonzero, finite norm, got norm " +
                        formatNumber(norm));
    }
    normal_norms_(i) = norm;
  }
  max_iterations_ = kIterationsPerConstraint * (r + dof_ + 1);

  q_ = Vector::Zero(dof_);
  orthogonal_ = Matrix::Zero(dof_, dof_);
  triangular_ = Matrix::Zero(dof_, dof_);
  step_direction_ = Vector::Zero(dof_);
  projected_normal_ = Vector::Zero(dof_);
  dual_direction_ = Vector::Zero(dof_);
  active_.assign(dof_, -1);
  active_multipliers_ = Vector::Zero(dof_);
  is_active_.assign(r, 0);
  multipliers_ = Vector::Zero(r);
  tight_.assign(r, -1);
  is_ignored_.assign(r, 0);
  is_zero_row_.assign(r, 0);
  target_ = Vector::Zero(dof_);
  refined_ = Vector::Zero(dof_);
  refinement_work_ = Vector::Zero(dof_);
  tangent_basis_ = Matrix::Zero(dof_, dof_);
  conflict_indices_.assign(dof_ + 1, -1);
  conflict_weights_.assign(dof_ + 1, 0.0);
}

Status PolyhedralProjector::setConstraints(ConstMatrixRef normals,
                                           ConstVectorRef offsets) noexcept {
  const int r = size();
  if (normals.rows() != r || normals.cols() != dof_ || offsets.size() != r) {
    return Status::kSizeMismatch;
  }
  // Check everything first, so that a rejected call changes nothing.
  for (int i = 0; i < r; ++i) {
    if (!std::isfinite(offsets(i)) || !std::isfinite(normals.row(i).norm())) {
      return Status::kNonFiniteInput;  // a NaN/Inf entry makes the norm non-finite, too
    }
  }
  for (int i = 0; i < r; ++i) {
    normals_transposed_.col(i) = normals.row(i).transpose();
    offsets_(i) = offsets(i);
    normal_norms_(i) = normals_transposed_.col(i).norm();
    is_zero_row_[i] = normal_norms_(i) == 0.0;
  }
  return Status::kOk;
}

Status PolyhedralProjector::solve(ConstVectorRef target, VectorRef projection) noexcept {
  if (projection.size() != dof_) return Status::kSizeMismatch;
  const Status status = solve(target);
  if (status != Status::kSizeMismatch) projection = q_;
  return status;
}

Status PolyhedralProjector::solve(ConstVectorRef target) noexcept {
  if (target.size() != dof_) return Status::kSizeMismatch;
  // Start of the dual method: q = q_t (unconstrained minimum), A = {}.
  for (int i = 0; i < active_count_; ++i) is_active_[active_[i]] = 0;
  active_count_ = 0;
  conflict_count_ = 0;
  tight_count_ = 0;
  tangent_rank_ = 0;
  iterations_ = 0;
  for (int i = 0; i < size(); ++i) is_ignored_[i] = 0;
  target_ = target;
  q_ = target;
  for (int j = 0; j < dof_; ++j) {
    if (!std::isfinite(q_(j))) {
      publishMultipliers();
      return Status::kNonFiniteInput;
    }
  }
  // A zero row with c_i > 0 (setConstraints) is a one-row certificate: 0^T q + c_i > 0.
  for (int i = 0; i < size(); ++i) {
    if (is_zero_row_[i] && offsets_(i) > 0.0) {
      conflict_indices_[0] = i;
      conflict_weights_[0] = 1.0;
      conflict_count_ = 1;
      publishMultipliers();
      return Status::kInfeasible;
    }
  }
  const Status status = iterate();
  publishMultipliers();
  // An iterate or multiplier beyond the range of double (targets near DBL_MAX, a huge target
  // pressed on a tiny row) overflowed, whatever the iteration concluded.
  if (status != Status::kNonFiniteOutput && (!q_.allFinite() || !multipliers_.allFinite())) {
    return Status::kNonFiniteOutput;
  }
  if (status != Status::kNonFiniteOutput) computeTangentSpace();
  return status;
}

Status PolyhedralProjector::iterate() noexcept {
  int steps_since_refinement = 0;
  while (true) {
    // Step 1: choose the most violated constraint p. None: q is the projection, up to the
    // rounding accumulated by the steps, which one refinement removes (see refine()).
    const int p = mostViolatedConstraint();
    if (p == kNonFiniteValue) return Status::kNonFiniteOutput;
    if (p == kNoViolation) {
      if (steps_since_refinement > 0 && refine()) {
        steps_since_refinement = 0;
        continue;  // the refined point may (rarely) violate another constraint
      }
      return Status::kOk;
    }
    const auto w_p = normals_transposed_.col(p);
    const double norm_p = normal_norms_(p);
    double lambda_p = 0.0;  // multiplier of p while it is being added

    // Step 2: move towards s_p = 0, dropping blocking constraints, until p is added.
    bool p_done = false;
    while (!p_done) {
      if (iterations_ >= max_iterations_) return Status::kIterationLimit;
      ++iterations_;
      ++steps_since_refinement;
      orthogonalize(p);
      solveDualDirection();
      const bool dependent = step_direction_.norm() <= kDependenceTolerance * norm_p;

      // Partial step t1: the active constraint whose multiplier reaches 0 first. When z = 0
      // the r_j are only meaningful relative to ||w_p||, so tiny ones do not block.
      int blocking = -1;
      double t1 = kInfinity;
      for (int j = 0; j < active_count_; ++j) {
        const double r_j = dual_direction_(j);
        const bool blocks =
            dependent ? r_j * normal_norms_(active_[j]) > kDependenceTolerance * norm_p : r_j > 0.0;
        // A blocking step lambda_j / r_j that overflows (huge lambda, tiny r_j) must not be
        // mistaken for "nothing blocks" (that would certify an empty set wrongly).
        if (blocks && !std::isfinite(active_multipliers_(j) / r_j)) {
          return Status::kNonFiniteOutput;
        }
        if (blocks && active_multipliers_(j) / r_j < t1) {
          t1 = active_multipliers_(j) / r_j;
          blocking = j;
        }
      }

      if (dependent && blocking < 0) {
        // w_p = N r + z with r <= 0 and z ~ 0: y = (1, -r) gives sum_i y_i s_i(q) = z^T q +
        // sum_i y_i c_i, and s_j(q) = 0 on A, so s_p(q) cannot be reduced without violating
        // A unless z matters. Three cases:
        const CombinationTest test = testCombination(p);
        // z below the rounding of two Gram-Schmidt passes is no direction (exactly dependent
        // normals, e.g. w and -w with entries 1e150 apart): never step along it.
        const bool z_is_zero = step_direction_.norm() <= kRoundingLevel * norm_p;
        if (test == CombinationTest::kRounding ||
            (test == CombinationTest::kResidual && z_is_zero)) {
          // s_p is rounding of the combination (p touches the face from outside): keep q,
          // fold lambda_p w_p = lambda_p N r into A and ignore p for this solve.
          for (int j = 0; j < active_count_; ++j) {
            active_multipliers_(j) =
                std::max(0.0, active_multipliers_(j) + lambda_p * dual_direction_(j));
          }
          is_ignored_[p] = 1;
          p_done = true;
          continue;
        }
        if (test == CombinationTest::kCertificate) {
          // sum_i y_i c_i > 0: the certificate proves the set empty.
          recordConflict(p);
          return Status::kInfeasible;
        }
        // Otherwise the violation is z^T q with z != 0 (nearly parallel normals, e.g. a thin
        // wedge; |A| < n here): take the ordinary full step below; it moves q by about
        // |z^T q| / ||z|| <= ||q||.
      } else if (dependent) {
        // Pure dual step: q does not move, the multipliers shift from the blocking
        // constraint to p.
        for (int j = 0; j < active_count_; ++j) {
          active_multipliers_(j) = std::max(0.0, active_multipliers_(j) - t1 * dual_direction_(j));
        }
        lambda_p += t1;
        dropActive(blocking);
        continue;
      }

      // Full step t2 makes s_p(q - t2 z) = s_p(q) - t2 w_p^T z = 0.
      const double t2 = constraintValue(p, q_) / w_p.dot(step_direction_);
      if (!std::isfinite(t2)) return Status::kNonFiniteOutput;
      const double t = std::min(t1, t2);
      q_ -= t * step_direction_;
      for (int j = 0; j < active_count_; ++j) {
        active_multipliers_(j) = std::max(0.0, active_multipliers_(j) - t * dual_direction_(j));
      }
      lambda_p += t;
      if (t2 <= t1) {
        addActive(p, lambda_p);
        p_done = true;
      } else {
        dropActive(blocking);
      }
    }
  }
}

PolyhedralProjector::CombinationTest PolyhedralProjector::testCombination(int p) const noexcept {
  // Rounding scale of s_p + sum_j (-r_j) s_j, and the certificate's constant part
  // c_p + sum_j (-r_j) c_j (only r_j < 0 enter, as in recordConflict()).
  double scale = constraintScale(p, q_);
  double constant = offsets_(p);
  for (int j = 0; j < active_count_; ++j) {
    if (dual_direction_(j) < 0.0) {
      scale -= dual_direction_(j) * constraintScale(active_[j], q_);
      // Only the weights recordConflict() keeps: a rounding-level r_j is not part of the
      // certificate, and its r_j c_j must not make a zero constant look positive.
      if (-dual_direction_(j) * normal_norms_(active_[j]) >
          kDependenceTolerance * normal_norms_(p)) {
        constant -= dual_direction_(j) * offsets_(active_[j]);
      }
    }
  }
  const double noise = kViolationTolerance * scale;
  if (constraintValue(p, q_) <= noise) return CombinationTest::kRounding;
  if (constant > noise) return CombinationTest::kCertificate;
  return CombinationTest::kResidual;
}

bool PolyhedralProjector::refine() noexcept {
  // With N = Q_1 R the working-set normals, the affine hull {q : N^T q + c_A = 0} is
  // {q : Q_1^T q = y} with R^T y = -c_A. The projection of q_t onto it is q = q_t - Q_1 g,
  // g = Q_1^T q_t - y, with multipliers R lambda = g (eq. 32 for the working set). This
  // removes the drift that many steps leave in ill-conditioned working sets; it is accepted
  // only if lambda >= 0 and the working set stays tight.
  const int k = active_count_;
  if (k == 0) return false;
  for (int a = 0; a < k; ++a) {  // forward substitution R^T y = -c_A
    double value = -offsets_(active_[a]);
    for (int b = 0; b < a; ++b) value -= triangular_(b, a) * refinement_work_(b);
    refinement_work_(a) = value / triangular_(a, a);
  }
  for (int a = 0; a < k; ++a) {
    refinement_work_(a) = orthogonal_.col(a).dot(target_) - refinement_work_(a);
  }
  refined_ = target_;
  for (int a = 0; a < k; ++a) refined_ -= refinement_work_(a) * orthogonal_.col(a);
  for (int a = k - 1; a >= 0; --a) {  // back substitution R lambda = g
    double value = refinement_work_(a);
    for (int b = a + 1; b < k; ++b) value -= triangular_(a, b) * dual_direction_(b);
    dual_direction_(a) = value / triangular_(a, a);
  }
  const double distance = refinement_work_.head(k).norm();  // ||q_t - q|| (Q_1 orthonormal)
  if (!std::isfinite(distance)) return false;
  for (int a = 0; a < k; ++a) {
    const int i = active_[a];
    if (!std::isfinite(dual_direction_(a)) ||
        dual_direction_(a) * normal_norms_(i) < -kDependenceTolerance * distance) {
      return false;
    }
    if (std::abs(constraintValue(i, refined_)) > kTightTolerance * constraintScale(i, refined_)) {
      return false;
    }
  }
  for (int j = 0; j < dof_; ++j) {
    if (!std::isfinite(refined_(j))) return false;
  }
  q_ = refined_;
  for (int a = 0; a < k; ++a) active_multipliers_(a) = std::max(0.0, dual_direction_(a));
  return true;
}

double PolyhedralProjector::constraintValue(int i, const Vector& q) const noexcept {
  return normals_transposed_.col(i).dot(q) + offsets_(i);
}

double PolyhedralProjector::constraintScale(int i, const Vector& q) const noexcept {
  double scale = std::abs(offsets_(i));
  for (int j = 0; j < dof_; ++j) scale += std::abs(normals_transposed_(j, i) * q(j));
  return scale;
}

int PolyhedralProjector::mostViolatedConstraint() const noexcept {
  int most_violated = kNoViolation;
  double largest_distance = 0.0;
  const int r = size();
  for (int i = 0; i < r; ++i) {
    if (is_active_[i] || is_ignored_[i] || is_zero_row_[i]) continue;
    double value = offsets_(i);
    double magnitude = std::abs(offsets_(i));  // |w_i|^T |q| + |c_i|: rounding scale of s_i
    for (int j = 0; j < dof_; ++j) {
      const double term = normals_transposed_(j, i) * q_(j);
      value += term;
      magnitude += std::abs(term);
    }
    if (!std::isfinite(value) || !std::isfinite(magnitude)) return kNonFiniteValue;
    if (value > kViolationTolerance * magnitude) {
      const double distance = value / normal_norms_(i);  // signed distance to the boundary
      if (distance > largest_distance) {
        largest_distance = distance;
        most_violated = i;
      }
    }
  }
  return most_violated;
}

void PolyhedralProjector::orthogonalize(int p) noexcept {
  step_direction_ = normals_transposed_.col(p);
  for (int j = 0; j < active_count_; ++j) projected_normal_(j) = 0.0;
  if (active_count_ == dof_) {  // Q_1 spans R^n: z = 0 exactly, d = Q_1^T w_p
    for (int j = 0; j < dof_; ++j) projected_normal_(j) = orthogonal_.col(j).dot(step_direction_);
    step_direction_.setZero();
    return;
  }
  // Modified Gram-Schmidt, twice ("twice is enough"): z = w_p - Q_1 Q_1^T w_p, d = Q_1^T w_p.
  for (int pass = 0; pass < 2; ++pass) {
    for (int j = 0; j < active_count_; ++j) {
      const double coefficient = orthogonal_.col(j).dot(step_direction_);
      projected_normal_(j) += coefficient;
      step_direction_ -= coefficient * orthogonal_.col(j);
    }
  }
}

void PolyhedralProjector::solveDualDirection() noexcept {
  // R r = d, R upper triangular with positive diagonal.
  for (int j = active_count_ - 1; j >= 0; --j) {
    double value = projected_normal_(j);
    for (int k = j + 1; k < active_count_; ++k) value -= triangular_(j, k) * dual_direction_(k);
    dual_direction_(j) = value / triangular_(j, j);
  }
}

void PolyhedralProjector::addActive(int p, double lambda) noexcept {
  const int k = active_count_;
  if (k >= dof_) return;  // unreachable: a full working set makes every w_p dependent
  const double norm_z = step_direction_.norm();
  orthogonal_.col(k) = step_direction_ / norm_z;
  for (int j = 0; j < k; ++j) triangular_(j, k) = projected_normal_(j);
  triangular_(k, k) = norm_z;
  active_[k] = p;
  active_multipliers_(k) = lambda;
  is_active_[p] = 1;
  ++active_count_;
}

void PolyhedralProjector::dropActive(int position) noexcept {
  is_active_[active_[position]] = 0;
  for (int j = position; j + 1 < active_count_; ++j) {
    active_[j] = active_[j + 1];
    active_multipliers_(j) = active_multipliers_(j + 1);
  }
  const int remaining = active_count_ - 1;
  // Rebuild Q_1 R for the remaining (still linearly independent) normals.
  active_count_ = 0;
  for (int j = 0; j < remaining; ++j) {
    orthogonalize(active_[j]);
    addActive(active_[j], active_multipliers_(j));
  }
}

void PolyhedralProjector::recordConflict(int p) noexcept {
  // w_p = sum_j r_j w_j with r_j <= 0, so 1 * w_p + sum_j (-r_j) w_j = 0, and at the
  // current q (s_j = 0 on A, s_p > 0): 1 * c_p + sum_j (-r_j) c_j = s_p(q) > 0.
  const double norm_p = normal_norms_(p);
  conflict_count_ = 0;
  conflict_indices_[conflict_count_] = p;
  conflict_weights_[conflict_count_] = 1.0;
  ++conflict_count_;
  for (int j = 0; j < active_count_; ++j) {
    const double weight = -dual_direction_(j);
    if (weight * normal_norms_(active_[j]) > kDependenceTolerance * norm_p) {
      conflict_indices_[conflict_count_] = active_[j];
      conflict_weights_[conflict_count_] = weight;
      ++conflict_count_;
    }
  }
  // Insertion sort by index (at most n + 1 entries).
  for (int a = 1; a < conflict_count_; ++a) {
    for (int b = a; b > 0 && conflict_indices_[b - 1] > conflict_indices_[b]; --b) {
      std::swap(conflict_indices_[b - 1], conflict_indices_[b]);
      std::swap(conflict_weights_[b - 1], conflict_weights_[b]);
    }
  }
}

void PolyhedralProjector::publishMultipliers() noexcept {
  multipliers_.setZero();
  for (int j = 0; j < active_count_; ++j) multipliers_(active_[j]) = active_multipliers_(j);
}

void PolyhedralProjector::computeTangentSpace() noexcept {
  tight_count_ = 0;
  tangent_rank_ = 0;
  if (active_count_ == 0) return;  // target feasible: P = I
  // U starts as Q_1 (the working set is tight by construction) ...
  for (int j = 0; j < active_count_; ++j) tangent_basis_.col(j) = orthogonal_.col(j);
  tangent_rank_ = active_count_;
  // ... and is extended by the other tight normals that are independent of it.
  const int r = size();
  for (int i = 0; i < r; ++i) {
    if (is_zero_row_[i]) continue;  // satisfied everywhere: not part of any face
    if (!is_active_[i]) {
      const double value = constraintValue(i, q_);
      if (!(value >= -kTightTolerance * constraintScale(i, q_))) continue;
      if (tangent_rank_ < dof_) {
        step_direction_ = normals_transposed_.col(i);
        for (int pass = 0; pass < 2; ++pass) {
          for (int j = 0; j < tangent_rank_; ++j) {
            step_direction_ -= tangent_basis_.col(j).dot(step_direction_) * tangent_basis_.col(j);
          }
        }
        const double norm_z = step_direction_.norm();
        if (norm_z > kDependenceTolerance * normal_norms_(i)) {
          tangent_basis_.col(tangent_rank_) = step_direction_ / norm_z;
          ++tangent_rank_;
        }
      }
    }
    tight_[tight_count_] = i;
    ++tight_count_;
  }
}

void PolyhedralProjector::projectOntoActiveTangent(ConstVectorRef v, VectorRef out) const noexcept {
  if (v.size() != dof_ || out.size() != dof_) return;
  out = v;
  // P v = v - U U^T v, applied column by column (modified Gram-Schmidt order).
  for (int j = 0; j < tangent_rank_; ++j) {
    const double coefficient = tangent_basis_.col(j).dot(out);
    out -= coefficient * tangent_basis_.col(j);
  }
}

}  // namespace safetwist::safety
