#include "safetwist/control/adaptive_super_twisting.hpp"

#include <cmath>

#include "safetwist/control/gain_checks.hpp"

namespace safetwist::control {

AdaptiveSuperTwistingGains AdaptiveSuperTwistingGains::paper(int dof) {
  requireJointCount("AdaptiveSuperTwistingGains::paper", dof);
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
    : ComputedTorqueController(std::move(model)), gains_(std::move(gains)) {
  const int n = dof();
  requireGain("controller.c", gains_.c, GainBound::kPositive);
  requireJointGains("controller.alpha", gains_.alpha, n, GainBound::kPositive);
  requireJointGains("controller.rho", gains_.rho, n, GainBound::kNonNegative);
  requireGain("controller.kappa", gains_.kappa, GainBound::kNonNegative);
  requireGain("controller.sigma0", gains_.sigma0, GainBound::kNonNegative);
  requireJointGains("controller.gamma0", gains_.gamma0, n, GainBound::kNonNegative);
  if (gains_.gamma_min) {
    requireGain("controller.gamma_min", *gains_.gamma_min, GainBound::kAny);
    requireJointGainsAtLeast("controller.gamma0", gains_.gamma0, *gains_.gamma_min,
                             "gamma_min");
  }
  setSurfaceSlope(Vector::Constant(n, gains_.c));
  u_ = xi_ = next_xi_ = next_gamma_ = Vector::Zero(n);
  resetLaw();
}

const char* AdaptiveSuperTwisting::typeName() const noexcept {
  return gains_.adapt ? "adaptive_super_twisting" : "super_twisting";
}

void AdaptiveSuperTwisting::resetLaw() noexcept {
  u_.setZero();
  xi_.setZero();
  gamma_ = gains_.gamma0;
  gamma_used_ = gains_.gamma0;
}

void AdaptiveSuperTwisting::computeAcceleration(ConstVectorRef qr_ddot, VectorRef a) noexcept {
  const Vector& e_dot = trackingErrorRate();
  const Vector& sigma = slidingVariable();
  const double c = gains_.c;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double s = sgn(sigma[i]);
    u_[i] = -gains_.alpha[i] * std::sqrt(std::abs(sigma[i])) * s - gamma_[i] * xi_[i];  // (4)
    a[i] = qr_ddot[i] - c * e_dot[i] + u_[i];                                          // (29)
  }
}

bool AdaptiveSuperTwisting::advance(double dt) noexcept {
  // Advance xi and gamma by forward Euler with the derivatives at tick k (eq. 9 / 22), into
  // the candidates first: the state changes only if every new xi_i, gamma_i and the next
  // output's integral term gamma_i xi_i are finite.
  const Vector& sigma = slidingVariable();
  const Eigen::Index n = sigma.size();
  double sigma_norm_sq = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) sigma_norm_sq += sigma[i] * sigma[i];
  const bool outside_boundary_layer = std::sqrt(sigma_norm_sq) >= gains_.sigma0;
  bool finite = true;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = sgn(sigma[i]);
    double gamma = gamma_[i];
    if (gains_.adapt) {
      const double gamma_rate =
          outside_boundary_layer ? gains_.rho[i] * s * xi_[i] : -gains_.kappa * gamma_[i];
      gamma += dt * gamma_rate;
      if (gains_.gamma_min && gamma < *gains_.gamma_min) gamma = *gains_.gamma_min;
    }
    next_gamma_[i] = gamma;
    next_xi_[i] = xi_[i] + dt * s;
    finite = finite && std::isfinite(next_gamma_[i]) && std::isfinite(next_xi_[i]) &&
             std::isfinite(next_gamma_[i] * next_xi_[i]);
  }
  if (!finite) return false;
  gamma_used_ = gamma_;
  gamma_.swap(next_gamma_);
  xi_.swap(next_xi_);
  return true;
}

}  // namespace safetwist::control
