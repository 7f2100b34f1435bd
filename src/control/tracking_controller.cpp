#include "safetwist/control/tracking_controller.hpp"

#include <cmath>

#include "safetwist/common/error.hpp"
#include "safetwist/common/parameters.hpp"

namespace safetwist::control {
namespace {

bool allFinite(ConstVectorRef v) noexcept {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

ComputedTorqueController::ComputedTorqueController(std::unique_ptr<model::DynamicsModel> model)
    : model_(std::move(model)) {
  if (!model_) throw ConfigError("controller: no model given");
  const int n = model_->dof();
  e_ = e_dot_ = sigma_ = acceleration_ = Vector::Zero(n);
}

ComputedTorqueController::ComputedTorqueController(const ComputedTorqueController& other)
    : TrackingController(other),
      model_(other.model_->clone()),
      c_(other.c_),
      e_(other.e_),
      e_dot_(other.e_dot_),
      sigma_(other.sigma_),
      acceleration_(other.acceleration_),
      non_finite_events_(other.non_finite_events_) {}

void ComputedTorqueController::setSurfaceSlope(const Vector& c) {
  // The laws' schemas have checked their gains; c of PD is kp / kd, which may still overflow.
  checkSize("controller.c", c.size(), dof(), "one per joint");
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    if (!(std::isfinite(c[i]) && c[i] > 0.0)) {
      throw ParameterError("controller.c", static_cast<int>(i + 1),
                           "expected a finite slope > 0, got " + formatNumber(c[i]));
    }
  }
  c_ = c;
}

void ComputedTorqueController::reset() noexcept {
  e_.setZero();
  e_dot_.setZero();
  sigma_.setZero();
  acceleration_.setZero();
  non_finite_events_ = 0;
  resetLaw();
}

Status ComputedTorqueController::step(const TrackingInput& in, double dt, VectorRef tau) noexcept {
  const int n = dof();
  if (in.q.size() != n || in.q_dot.size() != n || in.qr.size() != n || in.qr_dot.size() != n ||
      in.qr_ddot.size() != n || tau.size() != n) {
    return Status::kSizeMismatch;
  }
  if (!allFinite(in.q) || !allFinite(in.q_dot) || !allFinite(in.qr) || !allFinite(in.qr_dot) ||
      !allFinite(in.qr_ddot)) {
    tau.setZero();
    ++non_finite_events_;
    return Status::kNonFiniteInput;
  }
  if (!(dt > 0.0 && dt <= kMaxControlPeriod)) {  // false for NaN too
    tau.setZero();
    ++non_finite_events_;
    return Status::kInvalidPeriod;
  }
  for (int i = 0; i < n; ++i) {
    e_[i] = in.q[i] - in.qr[i];
    e_dot_[i] = in.q_dot[i] - in.qr_dot[i];
    sigma_[i] = e_dot_[i] + c_[i] * e_[i];  // eq. (5)
  }
  computeAcceleration(in.qr_ddot, acceleration_);
  model_->inverseDynamics(in.q, in.q_dot, acceleration_, tau);  // eq. (29)
  if (!allFinite(tau)) {
    tau.setZero();
    ++non_finite_events_;
    return Status::kNonFiniteOutput;
  }
  if (!advance(dt)) {
    tau.setZero();
    ++non_finite_events_;
    return Status::kNonFiniteState;
  }
  return Status::kOk;
}

}  // namespace safetwist::control
