#include "safetwist/control/shtessel_adaptive_super_twisting.hpp"

#include <cmath>

#include "safetwist/control/gain_checks.hpp"

namespace safetwist::control {

ShtesselAdaptiveSuperTwistingGains ShtesselAdaptiveSuperTwistingGains::suggested(int dof) {
  requireJointCount("ShtesselAdaptiveSuperTwistingGains::suggested", dof);
  ShtesselAdaptiveSuperTwistingGains g;
  g.c = Vector::Constant(dof, 50.0);
  g.alpha0 = Vector::Constant(dof, 2.0);
  return g;
}

ShtesselAdaptiveSuperTwisting::ShtesselAdaptiveSuperTwisting(
    std::unique_ptr<model::DynamicsModel> model, ShtesselAdaptiveSuperTwistingGains gains)
    : ComputedTorqueController(std::move(model)), gains_(std::move(gains)) {
  const int n = dof();
  setSurfaceSlope(gains_.c);
  requireJointGains("controller.alpha0", gains_.alpha0, n, GainBound::kAny);
  requireGain("controller.omega1", gains_.omega1, GainBound::kPositive);
  requireGain("controller.gamma1", gains_.gamma1, GainBound::kPositive);
  requireGain("controller.mu", gains_.mu, GainBound::kPositive);
  requireGain("controller.epsilon", gains_.epsilon, GainBound::kPositive);
  requireGain("controller.alpha_m", gains_.alpha_m, GainBound::kPositive);
  requireGain("controller.eta", gains_.eta, GainBound::kPositive);
  requireJointGainsAtLeast("controller.alpha0", gains_.alpha0, gains_.alpha_m, "alpha_m");
  // NOLINTNEXTLINE(cppcoreguidelines-prefer-member-initializer): after the gains are checked
  alpha_rate_ = gains_.omega1 * std::sqrt(gains_.gamma1 / 2.0);
  u_ = v_ = alpha_ = beta_used_ = next_v_ = next_alpha_ = next_beta_ = Vector::Zero(n);
  resetLaw();
}

void ShtesselAdaptiveSuperTwisting::resetLaw() noexcept {
  u_.setZero();
  v_.setZero();
  alpha_ = gains_.alpha0;
  beta_used_ = 2.0 * gains_.epsilon * gains_.alpha0;
}

void ShtesselAdaptiveSuperTwisting::computeAcceleration(ConstVectorRef qr_ddot,
                                                        VectorRef a) noexcept {
  const Vector& c = surfaceSlope();
  const Vector& e_dot = trackingErrorRate();
  const Vector& sigma = slidingVariable();
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    u_[i] = -alpha_[i] * std::sqrt(std::abs(sigma[i])) * sgn(sigma[i]) + v_[i];
    a[i] = qr_ddot[i] - c[i] * e_dot[i] + u_[i];
  }
}

bool ShtesselAdaptiveSuperTwisting::advance(double dt) noexcept {
  // Into the candidates first: the state changes only if every new v_i, alpha_i and the
  // next advance's beta_i = 2 epsilon alpha_i are finite.
  const Vector& sigma = slidingVariable();
  bool finite = true;
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    const double beta = 2.0 * gains_.epsilon * alpha_[i];
    next_beta_[i] = beta;
    next_v_[i] = v_[i] - dt * beta * sgn(sigma[i]);
    const double alpha_rate =
        alpha_[i] > gains_.alpha_m ? alpha_rate_ * sgn(std::abs(sigma[i]) - gains_.mu) : gains_.eta;
    next_alpha_[i] = alpha_[i] + dt * alpha_rate;
    finite = finite && std::isfinite(next_v_[i]) && std::isfinite(next_alpha_[i]) &&
             std::isfinite(2.0 * gains_.epsilon * next_alpha_[i]);
  }
  if (!finite) return false;
  beta_used_.swap(next_beta_);
  v_.swap(next_v_);
  alpha_.swap(next_alpha_);
  return true;
}

}  // namespace safetwist::control
