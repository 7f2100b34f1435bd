#include "safetwist/safety/reference_governor.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"

namespace safetwist::safety {

namespace {

// ||a - b||_inf <= tolerance (false for non-finite differences).
bool isWithin(const Vector& a, const Vector& b, double tolerance) noexcept {
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    if (!(std::abs(a(j) - b(j)) <= tolerance)) return false;
  }
  return true;
}

// Kp or Kd: 1 entry (broadcast) or n entries, finite, >= 0.
Vector jointGains(const std::string& what, const Vector& gains, int n) {
  if (gains.size() != 1 && gains.size() != n) {
    throw ConfigError("ReferenceGovernor: " + what + ": expected 1 or " + std::to_string(n) +
                      " values (one per joint), got " + std::to_string(gains.size()));
  }
  for (Eigen::Index j = 0; j < gains.size(); ++j) {
    if (!std::isfinite(gains(j)) || gains(j) < 0.0) {
      throw ConfigError("ReferenceGovernor: " + what + ": expected finite values >= 0, got " +
                        formatNumber(gains(j)));
    }
  }
  return gains.size() == n ? gains : Vector::Constant(n, gains(0));
}

void requireRate(const std::string& what, double rate, double max_rate_times_dt, double dt) {
  if (!std::isfinite(rate) || !(rate > 0.0) || rate * dt > max_rate_times_dt) {
    throw ConfigError("ReferenceGovernor: " + what + ": expected a finite value > 0 with " + what +
                      " * control_period <= " + formatNumber(max_rate_times_dt) + ", got " +
                      formatNumber(rate) + " (control_period " + formatNumber(dt) + ")");
  }
}

void requireTolerance(const std::string& what, double tolerance) {
  if (!std::isfinite(tolerance) || tolerance < 0.0) {
    throw ConfigError("ReferenceGovernor: " + what + ": expected a finite value >= 0, got " +
                      formatNumber(tolerance));
  }
}

std::vector<int> limitedJoints(const Vector& limits) {
  std::vector<int> joints;
  for (Eigen::Index j = 0; j < limits.size(); ++j) {
    if (std::isfinite(limits(j))) joints.push_back(static_cast<int>(j));
  }
  return joints;
}

double validPeriod(double dt) {
  if (!std::isfinite(dt) || !(dt > 0.0)) {
    throw ConfigError("ReferenceGovernor: control_period: expected a finite value > 0 (s), got " +
                      formatNumber(dt));
  }
  return dt;
}

int rowCount(const ReferenceConstraintSet& constraints) {
  return constraints.positionCount() +
         2 * static_cast<int>(limitedJoints(constraints.velocityLimits()).size()) +
         2 * static_cast<int>(limitedJoints(constraints.accelerationLimits()).size());
}

}  // namespace

ReferenceGovernor::ReferenceGovernor(ReferenceConstraintSet constraints,
                                     const ReferenceGovernorSettings& settings)
    : constraints_(std::move(constraints)),
      settings_(settings),
      dt_(validPeriod(settings.control_period)),
      stiffness_(jointGains("stiffness", settings.stiffness, constraints_.dof())),
      damping_(jointGains("damping", settings.damping, constraints_.dof())),
      velocity_joints_(limitedJoints(constraints_.velocityLimits())),
      acceleration_joints_(limitedJoints(constraints_.accelerationLimits())),
      qp_(constraints_.dof(), rowCount(constraints_), settings.relaxation_weight),
      rows_(Matrix::Zero(rowCount(constraints_), constraints_.dof())),
      bounds_(Vector::Zero(rowCount(constraints_))) {
  requireRate("position_rate", settings.position_rate, 2.0, dt_);
  requireRate("braking_rate", settings.braking_rate, 1.0, dt_);
  const double gamma = settings.velocity_recovery;
  if (!std::isfinite(gamma) || !(gamma > 0.0) || gamma > 1.0) {
    throw ConfigError("ReferenceGovernor: velocity_recovery: expected a value in (0, 1], got " +
                      formatNumber(gamma));
  }
  requireTolerance("sync_position_tolerance", settings.sync_position_tolerance);
  requireTolerance("sync_velocity_tolerance", settings.sync_velocity_tolerance);
  const int n = constraints_.dof();
  for (Vector* v :
       {&gradient_, &qd_, &qd_dot_, &qd_ddot_, &q_, &v_, &a_, &q_next_, &v_next_, &a_nominal_}) {
    *v = Vector::Zero(n);
  }
  // Linear rows do not depend on the state: G_i = w_i^T (-g^T with g = -w_i).
  const int r_linear = constraints_.linear().size();
  rows_.topRows(r_linear) = constraints_.linear().normals();
  int row = constraints_.positionCount();
  for (int j : velocity_joints_) {
    rows_(row++, j) = 1.0;
    rows_(row++, j) = -1.0;
  }
  for (int j : acceleration_joints_) {
    rows_(row++, j) = 1.0;
    rows_(row++, j) = -1.0;
  }
}

void ReferenceGovernor::reset() noexcept {
  initialized_ = false;
  synchronized_ = false;
  relaxed_ = false;
  active_count_ = 0;
  non_finite_events_ = 0;
  q_.setZero();
  v_.setZero();
  a_.setZero();
  a_nominal_.setZero();
}

double ReferenceGovernor::positionValue(int i, const Vector& q) const noexcept {
  const LinearConstraintSet& linear = constraints_.linear();
  if (i < linear.size()) {
    return -(linear.normals().row(i).dot(q) + linear.tightenedOffsets()(i));
  }
  return constraints_.barrier(i - linear.size()).value(q);
}

void ReferenceGovernor::positionGradient(int i, const Vector& q) noexcept {
  const LinearConstraintSet& linear = constraints_.linear();
  if (i < linear.size()) {
    gradient_ = -linear.normals().row(i).transpose();
  } else {
    constraints_.barrier(i - linear.size()).gradient(q, gradient_);
  }
}

double ReferenceGovernor::positionCurvature(int i, const Vector& q,
                                            const Vector& v) const noexcept {
  const LinearConstraintSet& linear = constraints_.linear();
  if (i < linear.size()) return 0.0;
  return constraints_.barrier(i - linear.size()).curvature(q, v);
}

bool ReferenceGovernor::isSafeState(const Vector& q, const Vector& v) noexcept {
  const double lambda = settings_.position_rate;
  for (int i = 0; i < constraints_.positionCount(); ++i) {
    const double h = positionValue(i, q);
    positionGradient(i, q);
    const double h_dot = gradient_.dot(v);
    if (!(h >= 0.0) || !(h_dot + lambda * h >= 0.0)) return false;
  }
  const Vector& v_max = constraints_.velocityLimits();
  for (int j : velocity_joints_) {
    if (!(std::abs(v(j)) <= v_max(j))) return false;
  }
  return true;
}

bool ReferenceGovernor::buildRows() noexcept {
  const double lambda = settings_.position_rate;
  const double mu = settings_.braking_rate;
  const double scale = 1.0 / (1.0 + 0.5 * lambda * dt_);
  const int r_linear = constraints_.linear().size();
  for (int i = 0; i < constraints_.positionCount(); ++i) {
    const double h = positionValue(i, q_);
    positionGradient(i, q_);
    const double h_dot = gradient_.dot(v_);
    const double c = positionCurvature(i, q_, v_);
    const double psi = h_dot + lambda * h;
    // (G3a) and (G3b) as bounds on -g^T a (u = g^T a + c).
    const double braking = (mu * psi + lambda * h_dot) * scale;
    const double position = (2.0 / dt_) * (lambda * h * scale + h_dot);
    bounds_(i) = std::min(braking, position) + c;
    if (i >= r_linear) rows_.row(i) = -gradient_.transpose();
  }
  int row = constraints_.positionCount();
  const double recovery = settings_.velocity_recovery / dt_;
  const Vector& v_max = constraints_.velocityLimits();
  for (int j : velocity_joints_) {
    bounds_(row++) = recovery * (v_max(j) - v_(j));  // (G4)
    bounds_(row++) = recovery * (v_max(j) + v_(j));
  }
  const Vector& a_max = constraints_.accelerationLimits();
  for (int j : acceleration_joints_) {
    bounds_(row++) = a_max(j);  // (G5)
    bounds_(row++) = a_max(j);
  }
  return bounds_.allFinite() && rows_.allFinite();
}

Status ReferenceGovernor::shape(ConstVectorRef qd, ConstVectorRef qd_dot, ConstVectorRef qd_ddot,
                                VectorRef qr, VectorRef qr_dot, VectorRef qr_ddot) noexcept {
  const int n = dof();
  if (qd.size() != n || qd_dot.size() != n || qd_ddot.size() != n || qr.size() != n ||
      qr_dot.size() != n || qr_ddot.size() != n) {
    if (qr.size() == n) qr = q_;
    if (qr_dot.size() == n) qr_dot = v_;
    if (qr_ddot.size() == n) qr_ddot.setZero();
    return Status::kSizeMismatch;
  }
  // Copies first: each output may be the same vector as its input.
  qd_ = qd;
  qd_dot_ = qd_dot;
  qd_ddot_ = qd_ddot;
  const bool finite_input = qd_.allFinite() && qd_dot_.allFinite() && qd_ddot_.allFinite();
  synchronized_ = false;
  relaxed_ = false;
  if (!initialized_) {
    if (!finite_input) {
      active_count_ = 0;
      qr.setZero();
      qr_dot.setZero();
      qr_ddot.setZero();
      ++non_finite_events_;
      return Status::kNonFiniteInput;
    }
    q_ = qd_;
    v_ = qd_dot_;
    initialized_ = true;
    synchronized_ = true;
  } else {
    // (G1), then the snap (G6).
    const double half_dt_squared = 0.5 * dt_ * dt_;
    q_next_ = q_ + dt_ * v_ + half_dt_squared * a_;
    v_next_ = v_ + dt_ * a_;
    if (finite_input && isWithin(qd_, q_next_, settings_.sync_position_tolerance) &&
        isWithin(qd_dot_, v_next_, settings_.sync_velocity_tolerance) &&
        isSafeState(qd_, qd_dot_)) {
      q_ = qd_;
      v_ = qd_dot_;
      synchronized_ = true;
    } else if (q_next_.allFinite() && v_next_.allFinite()) {
      q_ = q_next_;
      v_ = v_next_;
    } else {
      v_.setZero();  // hold at the last finite q_r
      a_.setZero();
      active_count_ = 0;
      writeState(qr, qr_dot, qr_ddot);
      ++non_finite_events_;
      return Status::kNonFiniteOutput;
    }
  }
  // (G2); when synchronized the differences are exactly 0 and a_nom = q_d''. Without a
  // valid input: brake.
  if (finite_input) {
    a_nominal_ = qd_ddot_ + stiffness_.cwiseProduct(qd_ - q_) + damping_.cwiseProduct(qd_dot_ - v_);
  } else {
    a_nominal_ = -damping_.cwiseProduct(v_);
  }
  Status status = Status::kNonFiniteOutput;
  if (a_nominal_.allFinite() && buildRows()) status = qp_.solve(rows_, bounds_, a_nominal_);
  if (status == Status::kOk || status == Status::kInfeasible || status == Status::kIterationLimit) {
    a_ = qp_.solution();
    relaxed_ = qp_.relaxed();
    if (relaxed_) {
      const Vector& a_max = constraints_.accelerationLimits();
      for (int j : acceleration_joints_) a_(j) = std::clamp(a_(j), -a_max(j), a_max(j));
    }
    active_count_ = qp_.activeCount();
  }
  if (status != Status::kOk && status != Status::kInfeasible && status != Status::kIterationLimit) {
    status = Status::kNonFiniteOutput;
  }
  if (status == Status::kNonFiniteOutput || !a_.allFinite()) {
    v_.setZero();  // hold: q_r is the state of this tick (finite), at rest
    a_.setZero();
    active_count_ = 0;
    status = Status::kNonFiniteOutput;
  } else if (!finite_input) {
    status = Status::kNonFiniteInput;
  }
  writeState(qr, qr_dot, qr_ddot);
  if (status == Status::kNonFiniteInput || status == Status::kNonFiniteOutput) {
    ++non_finite_events_;
  }
  return status;
}

void ReferenceGovernor::writeState(VectorRef qr, VectorRef qr_dot,
                                   VectorRef qr_ddot) const noexcept {
  qr = q_;
  qr_dot = v_;
  qr_ddot = a_;
}

std::unique_ptr<ReferenceStage> ReferenceGovernor::clone() const {
  return std::make_unique<ReferenceGovernor>(*this);
}

}  // namespace safetwist::safety
