#pragma once
/// \file
/// Computed-torque control with the paper's adaptive super-twisting term
/// (method.md sections 2-4; paper eq. 3-5, 9, 22 and 29).
///
/// With the reference (q_r, q_r', q_r'') from the safety layer (or q_d when it is off):
///
///     e      = q - q_r,     e' = q' - q_r'
///     sigma  = e' + c e                                        (eq. 5)
///     xi_i   = integral of sgn(sigma_i) dt
///     u_i    = -alpha_i |sigma_i|^(1/2) sgn(sigma_i) - gamma_i xi_i        (eq. 4)
///     tau    = RNEA^(q, q', q_r'' - c e' + u)                  (eq. 29)
///            = M^(q) (q_r'' - c e' + u) + C^(q,q') q' + G^(q) + F^(q')
///
/// Adaptive gain, with boundary layer sigma0 (eq. 22; sigma0 = 0 gives the pure law 9):
///
///     gamma_i' =  rho_i sgn(sigma_i) xi_i     if ||sigma||_2 >= sigma0
///     gamma_i' = -kappa gamma_i               otherwise
///
/// Discrete time (method.md section 4): at each tick k the output uses xi_k and gamma_k;
/// then xi and gamma advance by forward Euler over the control period with the derivatives
/// evaluated at tick k. sgn(0) = 0.
///
/// Options the paper does not have (each off by default, so the default is the law as printed):
/// - `gamma_min`: parameter projection gamma_i >= gamma_min after each update;
/// - `adapt = false`: fixed-gain super-twisting, gamma_i stays gamma0_i.
///
/// Real-time status: step() is noexcept, allocation-free, and never outputs NaN or Inf (the
/// contract of ComputedTorqueController: on non-finite input or output, an invalid period
/// or a state update that would not be finite, tau = 0 and xi and gamma keep their values).
/// The state update is refused (kNonFiniteState) when a new xi_i, gamma_i or the product
/// gamma_i xi_i (the next output's integral term) would not be finite. reset() and the
/// accessors are real-time safe.

#include <memory>
#include <optional>

#include "safetwist/common/parameters.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/control/law_entry.hpp"
#include "safetwist/control/tracking_controller.hpp"
#include "safetwist/model/dynamics_model.hpp"

namespace safetwist::control {

/// Gains of the controller, each declared once in schema() (the scenario's `controller.*`
/// keys, their bounds and defaults). Vectors have one entry per joint (n); a vector of one
/// entry stands for every joint. A default-constructed struct is empty: start from
/// defaults(n), the paper's Section 5 gains.
struct AdaptiveSuperTwistingGains {
  Vector c;                         ///< sliding-surface slopes c_i > 0 [1/s]
  Vector alpha;                     ///< super-twisting proportional gains alpha_i > 0
  Vector rho;                       ///< adaptation rates rho_i >= 0
  double kappa = 0.0;               ///< decay factor inside the boundary layer, >= 0 [1/s]
  double sigma0 = 0.0;              ///< boundary layer on ||sigma||_2, >= 0 [rad/s]
  Vector gamma0;                    ///< initial integral gains gamma_i(0) >= 0
  std::optional<double> gamma_min;  ///< if set: keep gamma_i >= gamma_min (not in the paper)
  bool adapt = true;                ///< false: fixed-gain super-twisting (gamma_i = gamma0_i)

  /// The adaptive law's keys (`type: adaptive_super_twisting`), with the paper's Section 5
  /// gains as defaults: c = 50, alpha = 2, rho = 50, kappa = 0.01, sigma0 = 0.2, gamma0 = 0
  /// (the paper is silent on gamma0), gamma_min absent.
  static const StructSchema<AdaptiveSuperTwistingGains>& schema();
  /// The fixed-gain law's keys (`type: super_twisting`): c, alpha and gamma (= gamma0).
  static const StructSchema<AdaptiveSuperTwistingGains>& fixedGainSchema();
  /// The paper's Section 5 gains for n joints (schema()'s defaults). Throws ConfigError
  /// unless 1 <= dof <= kMaxJoints.
  static AdaptiveSuperTwistingGains defaults(int dof);
};

/// The registry entries of `adaptive_super_twisting` and `super_twisting`.
TrackingLawEntry adaptiveSuperTwistingEntry();
TrackingLawEntry superTwistingEntry();

/// The paper's law (typeName() "adaptive_super_twisting"), or fixed-gain super-twisting
/// (typeName() "super_twisting") when gains.adapt is false. gainUsed() = gammaUsed().
class AdaptiveSuperTwisting final : public ComputedTorqueController {
 public:
  /// Validates the gains against model->dof() with the type's schema (throws ParameterError
  /// naming the `controller.*` key); one-entry vectors are broadcast to every joint.
  AdaptiveSuperTwisting(std::unique_ptr<model::DynamicsModel> model,
                        AdaptiveSuperTwistingGains gains);
  /// Copies the state too (clone() gives the reset state); own model copy.
  AdaptiveSuperTwisting(const AdaptiveSuperTwisting&) = default;

  const char* typeName() const noexcept override;
  const AdaptiveSuperTwistingGains& gains() const noexcept { return gains_; }
  const Vector& gainUsed() const noexcept override { return gamma_used_; }
  std::unique_ptr<TrackingController> clone() const override { return resetCopy(*this); }

  // State after the last step (each n): the sliding-mode term u used in that step, and the
  // integrator xi and gain gamma that the next step will use. reset() gives xi = 0,
  // gamma = gamma0, u = 0.
  const Vector& slidingModeTerm() const noexcept { return u_; }
  const Vector& signIntegral() const noexcept { return xi_; }
  const Vector& gamma() const noexcept { return gamma_; }
  /// gamma used in the last step's output (before it advanced).
  const Vector& gammaUsed() const noexcept { return gamma_used_; }

 private:
  void computeAcceleration(ConstVectorRef qr_ddot, VectorRef a) noexcept override;
  bool advance(double dt) noexcept override;
  void resetLaw() noexcept override;

  AdaptiveSuperTwistingGains gains_;
  Vector u_, xi_, gamma_, gamma_used_;
  Vector next_xi_, next_gamma_;  // advance()'s candidates (n each, preallocated)
};

}  // namespace safetwist::control
