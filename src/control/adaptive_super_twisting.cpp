#include "safetwist/control/adaptive_super_twisting.hpp"

#include <cmath>
#include <string>

#include "safetwist/common/error.hpp"

namespace safetwist::control {
namespace {

void requireFinite(const std::string& name, double value) {
  if (!std::isfinite(value)) throw ConfigError(name + ": expected a finite number, got " +
                                               std::to_string(value));
}

void requireVector(const std::string& name, const Vector& v, int n, double min_value,
                   bool strict) {
  checkSize("controller." + name + " (one per joint)", v.size(), n);
  for (int i = 0; i < n; ++i) {
    requireFinite("controller." + name, v[i]);
    if (strict ? !(v[i] > min_value) : !(v[i] >= min_value)) {
      throw ConfigError("controller." + name + "[" + std::to_string(i + 1) + "]: expected " +
                        (strict ? "> " : ">= ") + std::to_string(min_value) + ", got " +
                        std::to_string(v[i]));
    }
  }
}

bool allFinite(ConstVectorRef v) noexcept {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

AdaptiveSuperTwistingGains AdaptiveSuperTwistingGains::paper(int dof) {
  AdaptiveSuperTwistingGains g;
  g.c = 50.0;
  g.alpha = Vector::Constant(dof, 2.0);
  g.rho = Vector::Constant(dof, 50.0);
  g.kappa = 0.01;
  g.sigma0 = 0.2;
  g.gamma0 = Vector::Zero(dof);
  return g;
}

AdaptiveSuperTwisting::AdaptiveSuperTwisting(std::unique_ptr<model::DynamicsModel> model,
                                             AdaptiveSuperTwistingGains gains)
    : model_(std::move(model)), gains_(std::move(gains)) {
  if (!model_) throw ConfigError("controller: no model given");
  const int n = model_->dof();
  requireFinite("controller.c", gains_.c);
  if (!(gains_.c > 0.0)) throw ConfigError("controller.c: expected > 0, got " +
                                           std::to_string(gains_.c));
  requireVector("alpha", gains_.alpha, n, 0.0, true);
  requireVector("rho", gains_.rho, n, 0.0, false);
  requireFinite("controller.kappa", gains_.kappa);
  if (gains_.kappa < 0.0) throw ConfigError("controller.kappa: expected >= 0, got " +
                                            std::to_string(gains_.kappa));
  requireFinite("controller.sigma0", gains_.sigma0);
  if (gains_.sigma0 < 0.0) throw ConfigError("controller.sigma0: expected >= 0, got " +
                                             std::to_string(gains_.sigma0));
  checkSize("controller.gamma0 (one per joint)", gains_.gamma0.size(), n);
  for (int i = 0; i < n; ++i) requireFinite("controller.gamma0", gains_.gamma0[i]);
  if (gains_.gamma_min) {
    requireFinite("controller.gamma_min", *gains_.gamma_min);
    for (int i = 0; i < n; ++i) {
      if (gains_.gamma0[i] < *gains_.gamma_min) {
        throw ConfigError("controller.gamma0[" + std::to_string(i + 1) +
                          "]: expected >= gamma_min = " + std::to_string(*gains_.gamma_min) +
                          ", got " + std::to_string(gains_.gamma0[i]));
      }
    }
  }
  e_ = e_dot_ = sigma_ = u_ = xi_ = acceleration_ = Vector::Zero(n);
  gamma_ = gamma_used_ = gains_.gamma0;
}

void AdaptiveSuperTwisting::reset() noexcept {
  xi_.setZero();
  gamma_ = gains_.gamma0;
  gamma_used_ = gains_.gamma0;
  non_finite_events_ = 0;
}

Status AdaptiveSuperTwisting::step(const TrackingInput& in, double dt, VectorRef tau) noexcept {
  const int n = dof();
  if (in.q.size() != n || in.q_dot.size() != n || in.qr.size() != n || in.qr_dot.size() != n ||
      in.qr_ddot.size() != n || tau.size() != n) {
    return Status::kSizeMismatch;
  }
  if (!allFinite(in.q) || !allFinite(in.q_dot) || !allFinite(in.qr) || !allFinite(in.qr_dot) ||
      !allFinite(in.qr_ddot) || !std::isfinite(dt) || !(dt > 0.0)) {
    tau.setZero();
    ++non_finite_events_;
    return Status::kNonFiniteInput;
  }
  const double c = gains_.c;
  double sigma_norm_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    e_[i] = in.q[i] - in.qr[i];
    e_dot_[i] = in.q_dot[i] - in.qr_dot[i];
    sigma_[i] = e_dot_[i] + c * e_[i];                                        // eq. (5)
    sigma_norm_sq += sigma_[i] * sigma_[i];
    const double s = sgn(sigma_[i]);
    u_[i] = -gains_.alpha[i] * std::sqrt(std::abs(sigma_[i])) * s - gamma_[i] * xi_[i];  // (4)
    acceleration_[i] = in.qr_ddot[i] - c * e_dot_[i] + u_[i];                 // eq. (29)
  }
  model_->inverseDynamics(in.q, in.q_dot, acceleration_, tau);
  if (!allFinite(tau)) {
    tau.setZero();
    ++non_finite_events_;
    return Status::kNonFiniteOutput;
  }

  // Advance xi and gamma by forward Euler with the derivatives at tick k (eq. 9 / 22).
  gamma_used_ = gamma_;
  const bool outside_boundary_layer = std::sqrt(sigma_norm_sq) >= gains_.sigma0;
  for (int i = 0; i < n; ++i) {
    const double s = sgn(sigma_[i]);
    if (gains_.adapt) {
      const double gamma_rate =
          outside_boundary_layer ? gains_.rho[i] * s * xi_[i] : -gains_.kappa * gamma_[i];
      gamma_[i] += dt * gamma_rate;
      if (gains_.gamma_min && gamma_[i] < *gains_.gamma_min) gamma_[i] = *gains_.gamma_min;
    }
    xi_[i] += dt * s;
  }
  return Status::kOk;
}

}  // namespace safetwist::control
