#pragma once
/// \file
/// Computed-torque control with the adaptive-gain super-twisting law of Shtessel, Taleb and
/// Plestan, "A novel adaptive-gain supertwisting sliding mode controller: methodology and
/// application", Automatica 48 (2012) 759-769, applied per joint on the same computed-torque
/// structure as the paper's law (tracking_controller.hpp), so sigma_i' = u_i + perturbation:
///
///     sigma_i = e_i' + c_i e_i
///     u_i     = -alpha_i |sigma_i|^(1/2) sgn(sigma_i) + v_i
///     v_i'    = -beta_i sgn(sigma_i),            beta_i = 2 epsilon alpha_i
///     alpha_i' = omega1 sqrt(gamma1 / 2) sgn(|sigma_i| - mu)   if alpha_i > alpha_m
///     alpha_i' = eta                                            otherwise
///     a       = q_r'' - c e' + u,    tau = RNEA^(q, q', a)
///
/// alpha grows while |sigma_i| > mu (sliding lost), shrinks while |sigma_i| < mu (so the gain
/// is not over-estimated), and is pushed back up at the rate eta once it reaches alpha_m.
///
/// Discrete time (method.md section 4): the output of tick k uses alpha_k and v_k; then
/// v_{k+1} = v_k - dt beta_k sgn(sigma_k) and alpha_{k+1} = alpha_k + dt alpha'_k, with
/// beta_k = 2 epsilon alpha_k and alpha'_k evaluated at tick k. sgn(0) = 0, so
/// |sigma_i| = mu exactly leaves alpha_i unchanged. As in the continuous law, nothing
/// clamps alpha_i at alpha_m: one Euler step from alpha_i > alpha_m may end below it (by at
/// most dt omega1 sqrt(gamma1/2)), after which eta drives it back.
///
/// What was checked against the source: the stored copy reachable here (fdocuments.us)
/// gives only the title, authors, journal reference and abstract ("dynamically adapted
/// control gains ... non-overestimating the values of the control gains"), which agree;
/// the equations above could not be read from the paper's body, so they follow issue 3's
/// summary and a recollection of the paper's Theorem, not a verified reading of it.
/// Known variant: the earlier CDC 2010 Lyapunov design of Shtessel, Moreno, Plestan, Fridman
/// and Poznyak uses beta = 2 epsilon alpha + lambda + 4 epsilon^2; this class implements
/// the simpler beta = 2 epsilon alpha of issue 3.
///
/// Per-joint gains are Vectors of n entries; the adaptation constants are scalars shared by
/// every joint (the paper's law is single-input).
///
/// Real-time status: step() is noexcept, allocation-free and never outputs NaN or Inf (the
/// ComputedTorqueController contract). The state update is refused (kNonFiniteState, state
/// unchanged) when a new v_i, alpha_i or the next beta_i = 2 epsilon alpha_i would not be
/// finite. reset() and the accessors are real-time safe.

#include <memory>

#include "safetwist/common/parameters.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/control/law_entry.hpp"
#include "safetwist/control/tracking_controller.hpp"
#include "safetwist/model/dynamics_model.hpp"

namespace safetwist::control {

/// Gains of ShtesselAdaptiveSuperTwisting, each declared once in schema() (keys
/// controller.<name>, bounds, defaults). A default-constructed struct has empty vectors and
/// zero constants: start from defaults(n).
struct ShtesselAdaptiveSuperTwistingGains {
  Vector c;              ///< sliding-surface slopes c_i > 0 [1/s], n
  Vector alpha0;         ///< initial gains alpha_i(0) >= alpha_m, n
  double omega1 = 0.0;   ///< adaptation speed omega1 > 0
  double gamma1 = 0.0;   ///< adaptation constant gamma1 > 0 (rate = omega1 sqrt(gamma1/2))
  double mu = 0.0;       ///< sliding accuracy threshold on |sigma_i|, mu > 0 [rad/s]
  double epsilon = 0.0;  ///< beta_i = 2 epsilon alpha_i, epsilon > 0
  double alpha_m = 0.0;  ///< lower gain threshold alpha_m > 0
  double eta = 0.0;      ///< rate of alpha_i at or below alpha_m, eta > 0

  /// The keys with their defaults (not tuned by the paper, which has no such baseline):
  /// c = 50 and alpha0 = 2 as the paper's law, omega1 = 20, gamma1 = 2, mu = 0.05,
  /// epsilon = 1, alpha_m = 1, eta = 1.
  static const StructSchema<ShtesselAdaptiveSuperTwistingGains>& schema();
  /// schema()'s defaults for n joints. Throws ConfigError unless 1 <= dof <= kMaxJoints.
  static ShtesselAdaptiveSuperTwistingGains defaults(int dof);
};

/// The registry entry of `shtessel_adaptive_super_twisting`.
TrackingLawEntry shtesselAdaptiveSuperTwistingEntry();

/// typeName() "shtessel_adaptive_super_twisting"; gainUsed() = beta of the last step.
class ShtesselAdaptiveSuperTwisting final : public ComputedTorqueController {
 public:
  /// Validates the gains against model->dof() with schema() (throws ParameterError naming the
  /// key); one-entry vectors are broadcast to every joint.
  ShtesselAdaptiveSuperTwisting(std::unique_ptr<model::DynamicsModel> model,
                                ShtesselAdaptiveSuperTwistingGains gains);
  /// Copies the state too (clone() gives the reset state); own model copy.
  ShtesselAdaptiveSuperTwisting(const ShtesselAdaptiveSuperTwisting&) = default;

  const char* typeName() const noexcept override { return "shtessel_adaptive_super_twisting"; }
  const ShtesselAdaptiveSuperTwistingGains& gains() const noexcept { return gains_; }
  /// beta = 2 epsilon alpha used by the last step (n); 2 epsilon alpha0 after reset().
  const Vector& gainUsed() const noexcept override { return beta_used_; }
  std::unique_ptr<TrackingController> clone() const override { return resetCopy(*this); }

  // State (each n): u of the last step, and the alpha and v that the next step will use.
  // reset() gives alpha = alpha0, v = 0, u = 0.
  const Vector& slidingModeTerm() const noexcept { return u_; }
  const Vector& adaptiveGain() const noexcept { return alpha_; }
  const Vector& integralTerm() const noexcept { return v_; }

 private:
  void computeAcceleration(ConstVectorRef qr_ddot, VectorRef a) noexcept override;
  bool advance(double dt) noexcept override;
  void resetLaw() noexcept override;

  ShtesselAdaptiveSuperTwistingGains gains_;
  double alpha_rate_;  // omega1 sqrt(gamma1 / 2)
  Vector u_, v_, alpha_, beta_used_;
  Vector next_v_, next_alpha_, next_beta_;  // advance()'s candidates (n each, preallocated)
};

}  // namespace safetwist::control
