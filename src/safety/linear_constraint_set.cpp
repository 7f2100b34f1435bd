#include "safetwist/safety/linear_constraint_set.hpp"

#include <cmath>
#include <span>
#include <sstream>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"
#include "safetwist/common/status.hpp"
#include "safetwist/safety/polyhedral_projector.hpp"

namespace safetwist::safety {

namespace {

std::string constraintPrefix(int i) {
  return "LinearConstraintSet: constraint " + std::to_string(i + 1);  // 1-based, as in files
}

// "1 and 3", "1, 2 and 5": the 1-based numbers of the constraints at 0-based `indices`.
std::string formatIndexList(std::span<const int> indices) {
  std::string text;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (k > 0) text += (k + 1 == indices.size()) ? " and " : ", ";
    text += std::to_string(indices[k] + 1);
  }
  return text;
}

void validateConstraint(int i, int dof, const LinearConstraint& constraint) {
  const std::string prefix = constraintPrefix(i);
  checkSize(prefix + ": w", constraint.w.size(), dof, "one per joint");
  for (int j = 0; j < dof; ++j) {
    if (!std::isfinite(constraint.w(j))) {
      throw ConfigError(prefix + ": w[" + std::to_string(j + 1) +
                        "] = " + formatNumber(constraint.w(j)) + "; expected finite values");
    }
  }
  if ((constraint.w.array() == 0.0).all()) {
    throw ConfigError(prefix +
                      ": w is the zero vector; expected a nonzero normal (w^T q + b <= 0 "
                      "would not depend on q). Hint: remove the constraint or fix its w");
  }
  const double norm = constraint.w.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    throw ConfigError(prefix + ": ||w|| evaluates to " + formatNumber(norm) +
                      "; expected a normal whose norm is a finite positive double. Hint: "
                      "rescale w, b and tolerance by the same positive factor");
  }
  if (!std::isfinite(constraint.b)) {
    throw ConfigError(prefix + ": b = " + formatNumber(constraint.b) + "; expected a finite value");
  }
  if (!std::isfinite(constraint.tolerance) || constraint.tolerance < 0.0) {
    throw ConfigError(prefix + ": tolerance = " + formatNumber(constraint.tolerance) +
                      "; expected a finite value >= 0 (the margin delta by which the safe set "
                      "S is tightened inside the hard constraint)");
  }
}

// Explains a Farkas certificate y >= 0, sum_i y_i w_i = 0, sum_i y_i (b_i + delta_i) > 0.
std::string describeConflict(const std::vector<LinearConstraint>& constraints,
                             std::span<const int> indices, std::span<const double> weights) {
  double hard_sum = 0.0;
  double tolerance_sum = 0.0;
  double tightened_sum = 0.0;  // sum_i y_i (b_i + tolerance_i), term by term
  std::string weight_text;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const LinearConstraint& constraint = constraints[indices[k]];
    hard_sum += weights[k] * constraint.b;
    tolerance_sum += weights[k] * constraint.tolerance;
    tightened_sum += weights[k] * (constraint.b + constraint.tolerance);
    if (k > 0) weight_text += ", ";
    weight_text += formatNumber(weights[k]);
  }
  const std::string list = formatIndexList(indices);
  std::string message =
      "LinearConstraintSet: the tightened constraints s_i(q) = w_i^T q + b_i + tolerance_i "
      "<= 0 have no common point (the safe set S is empty): constraints " +
      list + " conflict. With weights y = (" + weight_text +
      "), sum_i y_i w_i = 0, so sum_i y_i s_i(q) = " + formatNumber(tightened_sum) +
      " > 0 for every q. Hint: ";
  if (hard_sum > 0.0) {
    message += "the hard constraints " + list +
               " already conflict (sum_i y_i b_i = " + formatNumber(hard_sum) +
               " > 0); check the signs of their w and b";
  } else {
    message +=
        "the hard constraints " + list +
        " are compatible (sum_i y_i b_i = " + formatNumber(hard_sum) +
        " <= 0) but their tolerances (sum_i y_i tolerance_i = " + formatNumber(tolerance_sum) +
        ") leave no room between them; reduce the tolerances";
  }
  return message;
}

}  // namespace

LinearConstraintSet::LinearConstraintSet(int dof, std::vector<LinearConstraint> constraints)
    : dof_(dof), constraints_(std::move(constraints)) {
  if (dof_ < 1) {
    throw ConfigError("LinearConstraintSet: expected dof >= 1 (number of joints), got " +
                      std::to_string(dof_));
  }
  const int r = size();
  normals_.resize(r, dof_);
  hard_offsets_.resize(r);
  tightened_offsets_.resize(r);
  for (int i = 0; i < r; ++i) {
    const LinearConstraint& constraint = constraints_[i];
    validateConstraint(i, dof_, constraint);
    normals_.row(i) = constraint.w.transpose();
    hard_offsets_(i) = constraint.b;
    tightened_offsets_(i) = constraint.b + constraint.tolerance;
  }

  // S is empty iff projecting any point (here the origin) onto it fails with a certificate.
  PolyhedralProjector projector(normals_, tightened_offsets_);
  const Status status = projector.solve(Vector::Zero(dof_));
  switch (status) {
    case Status::kOk:
      return;
    case Status::kInfeasible:
      throw ConfigError(describeConflict(constraints_, projector.conflictingConstraints(),
                                         projector.conflictWeights()));
    case Status::kNonFiniteOutput:
      throw ConfigError(
          "LinearConstraintSet: the feasibility check of the tightened set overflowed; "
          "expected constraints whose w, b and tolerance are of moderate magnitude. Hint: "
          "rescale the constraints");
    default:
      throw ConfigError(
          "LinearConstraintSet: could not decide whether the tightened set is empty: the "
          "projection solver stopped with status '" +
          std::string(toString(status)) + "' after " + std::to_string(projector.iterations()) +
          " iterations. Hint: the constraints may be badly conditioned (nearly parallel "
          "normals); remove near-duplicates");
  }
}

void LinearConstraintSet::hardValues(ConstVectorRef q, VectorRef phi) const noexcept {
  eigen_assert(q.size() == dof_ && phi.size() == size());
  for (int i = 0; i < size(); ++i) phi(i) = normals_.row(i).dot(q) + hard_offsets_(i);
}

void LinearConstraintSet::tightenedValues(ConstVectorRef q, VectorRef s) const noexcept {
  eigen_assert(q.size() == dof_ && s.size() == size());
  for (int i = 0; i < size(); ++i) s(i) = normals_.row(i).dot(q) + tightened_offsets_(i);
}

}  // namespace safetwist::safety
