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
      acceleration_limits_(Vector::Constant(linear_.dof(), kInfinity)) {}

ReferenceConstraintSet::ReferenceConstraintSet(const ReferenceConstraintSet& other)
    : linear_(other.linear_),
      velocity_limits_(other.velocity_limits_),
      acceleration_limits_(other.acceleration_limits_) {
  barriers_.reserve(other.barriers_.size());
  for (const auto& barrier : other.barriers_) barriers_.push_back(barrier->clone());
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

}  // namespace safetwist::safety
