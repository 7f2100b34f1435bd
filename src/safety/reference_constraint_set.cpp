#include "safetwist/safety/reference_constraint_set.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"

namespace safetwist::safety {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

LinearConstraintSet noLinearConstraints(int dof) {
  if (dof < 1) {
    throw ConfigError("ReferenceConstraintSet: expected at least 1 joint, got " +
                      std::to_string(dof));
  }
  return LinearConstraintSet(dof, {});
}

void checkLimits(const std::string& what, const Vector& limits, int dof) {
  checkSize("ReferenceConstraintSet: " + what, limits.size(), dof);
  for (Eigen::Index i = 0; i < limits.size(); ++i) {
    if (!(limits(i) > 0.0)) {
      throw ConfigError("ReferenceConstraintSet: " + what + " of joint " + std::to_string(i + 1) +
                        ": expected a value > 0 (inf for none), got " + formatNumber(limits(i)));
    }
  }
}

}  // namespace

ReferenceConstraintSet::ReferenceConstraintSet(int dof)
    : ReferenceConstraintSet(noLinearConstraints(dof)) {}

ReferenceConstraintSet::ReferenceConstraintSet(LinearConstraintSet linear)
    : linear_(std::move(linear)),
      velocity_limits_(Vector::Constant(linear_.dof(), kInfinity)),
      acceleration_limits_(Vector::Constant(linear_.dof(), kInfinity)),
      gradient_(Vector::Zero(linear_.dof())) {}

ReferenceConstraintSet::ReferenceConstraintSet(const ReferenceConstraintSet& other)
    : linear_(other.linear_),
      velocity_limits_(other.velocity_limits_),
      acceleration_limits_(other.acceleration_limits_),
      group_terms_(other.group_terms_),
      group_rows_(other.group_rows_),
      gradient_(other.gradient_) {
  barriers_.reserve(other.barriers_.size());
  for (const auto& barrier : other.barriers_) barriers_.push_back(barrier->clone());
  groups_.reserve(other.groups_.size());
  for (const auto& group : other.groups_) groups_.push_back(group->clone());
}

ReferenceConstraintSet& ReferenceConstraintSet::operator=(const ReferenceConstraintSet& other) {
  if (this != &other) {
    ReferenceConstraintSet copy(other);
    *this = std::move(copy);
  }
  return *this;
}

void ReferenceConstraintSet::setVelocityLimits(Vector v_max) {
  checkLimits("velocity limit", v_max, dof());
  velocity_limits_ = std::move(v_max);
}

void ReferenceConstraintSet::setAccelerationLimits(Vector a_max) {
  checkLimits("acceleration limit", a_max, dof());
  acceleration_limits_ = std::move(a_max);
}

void ReferenceConstraintSet::tightenLimits(const Vector& v_max, const Vector& a_max) {
  if (v_max.size() > 0) {
    checkLimits("velocity limit", v_max, dof());
    setVelocityLimits(velocity_limits_.cwiseMin(v_max));
  }
  if (a_max.size() > 0) {
    checkLimits("acceleration limit", a_max, dof());
    setAccelerationLimits(acceleration_limits_.cwiseMin(a_max));
  }
}

void ReferenceConstraintSet::addBarrier(const PositionBarrier& barrier) {
  if (barrier.dof() != dof()) {
    throw ConfigError("ReferenceConstraintSet: barrier " + std::to_string(barriers_.size()) +
                      ": expected " + std::to_string(dof()) + " joints, got " +
                      std::to_string(barrier.dof()));
  }
  barriers_.push_back(barrier.clone());
}

void ReferenceConstraintSet::addGroup(const BarrierGroup& group) {
  if (group.dof() != dof()) {
    throw ConfigError("ReferenceConstraintSet: barrier group " + std::to_string(groups_.size()) +
                      ": expected " + std::to_string(dof()) + " joints, got " +
                      std::to_string(group.dof()));
  }
  groups_.push_back(group.clone());
  group_terms_.emplace_back();
  group_terms_.back().resize(group.size(), dof());
  group_rows_ += group.size();
}

void ReferenceConstraintSet::evaluatePositions(ConstVectorRef q, ConstVectorRef q_dot, double t,
                                               BarrierTerms& terms) noexcept {
  const int r = linear_.size();
  const Matrix& normals = linear_.normals();
  const Vector& offsets = linear_.tightenedOffsets();
  for (int i = 0; i < r; ++i) {
    terms.value(i) = -(normals.row(i).dot(q) + offsets(i));
    terms.gradient.row(i) = -normals.row(i);
    terms.time_rate(i) = 0.0;
    terms.curvature(i) = 0.0;
  }
  int row = r;
  for (const auto& barrier : barriers_) {
    terms.value(row) = barrier->value(q);
    barrier->gradient(q, gradient_);
    terms.gradient.row(row) = gradient_.transpose();
    terms.time_rate(row) = 0.0;
    terms.curvature(row) = barrier->curvature(q, q_dot);
    ++row;
  }
  for (std::size_t k = 0; k < groups_.size(); ++k) {
    BarrierTerms& g = group_terms_[k];
    groups_[k]->evaluate(q, q_dot, t, g);
    const int m = static_cast<int>(g.value.size());
    terms.value.segment(row, m) = g.value;
    terms.gradient.middleRows(row, m) = g.gradient;
    terms.time_rate.segment(row, m) = g.time_rate;
    terms.curvature.segment(row, m) = g.curvature;
    row += m;
  }
}

}  // namespace safetwist::safety
