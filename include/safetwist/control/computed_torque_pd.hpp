#pragma once
/// \file
/// Computed-torque PD, the textbook baseline (inverse dynamics control, e.g. Siciliano et al.,
/// "Robotics: Modelling, Planning and Control"),
/// on the same structure as the paper's law (tracking_controller.hpp):
///
///     a   = q_r'' - K_d e' - K_p e,      tau = RNEA^(q, q', a)
///
/// With a perfect model and no disturbance, M (q'' - a) = 0, so each joint follows
/// e_i'' + kd_i e_i' + kp_i e_i = 0: exponentially stable for kp_i, kd_i > 0, critically
/// damped with a double pole at -lambda for kp = lambda^2, kd = 2 lambda. The law has no
/// state and no discontinuous term (gainUsed() = 0). For the log and the comparison, its
/// sliding variable is sigma_i = e_i' + (kp_i / kd_i) e_i, so that a = q_r'' - kd sigma.
///
/// Real-time status: step() is noexcept, allocation-free and never outputs NaN or Inf (the
/// ComputedTorqueController contract). reset() and the accessors are real-time safe.

#include <memory>

#include "safetwist/common/parameters.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/control/law_entry.hpp"
#include "safetwist/control/tracking_controller.hpp"
#include "safetwist/model/dynamics_model.hpp"

namespace safetwist::control {

/// Gains of ComputedTorquePd, declared once in schema() (keys controller.<name>). Each n
/// entries, or one entry standing for every joint.
struct ComputedTorquePdGains {
  Vector kp;  ///< position gains kp_i > 0 [1/s^2]
  Vector kd;  ///< velocity gains kd_i > 0 [1/s]

  static const StructSchema<ComputedTorquePdGains>& schema();
};

/// The registry entry of `pd`.
TrackingLawEntry computedTorquePdEntry();

/// typeName() "pd"; surfaceSlope() = kp ./ kd; gainUsed() = 0 (n).
class ComputedTorquePd final : public ComputedTorqueController {
 public:
  /// Validates the gains against model->dof() with schema() (throws ParameterError naming
  /// the key); one-entry vectors are broadcast to every joint.
  ComputedTorquePd(std::unique_ptr<model::DynamicsModel> model, ComputedTorquePdGains gains);
  ComputedTorquePd(const ComputedTorquePd&) = default;

  const char* typeName() const noexcept override { return "pd"; }
  const ComputedTorquePdGains& gains() const noexcept { return gains_; }
  const Vector& gainUsed() const noexcept override { return zero_; }
  std::unique_ptr<TrackingController> clone() const override { return resetCopy(*this); }

 private:
  void computeAcceleration(ConstVectorRef qr_ddot, VectorRef a) noexcept override;

  ComputedTorquePdGains gains_;
  Vector zero_;
};

}  // namespace safetwist::control
