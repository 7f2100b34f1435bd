#pragma once
/// \file
/// Computed-torque control with a first-order sliding-mode term (the classical baseline),
/// on the same structure as the paper's law (tracking_controller.hpp):
///
///     sigma_i = e_i' + c_i e_i
///     a_i     = q_r,i'' - c_i e_i' - k_i sgn(sigma_i)               (phi_i = 0)
///     a_i     = q_r,i'' - c_i e_i' - k_i sat(sigma_i / phi_i)       (phi_i > 0)
///     tau     = RNEA^(q, q', a)
///
/// so sigma_i' = -k_i sgn(sigma_i) + perturbation: sigma reaches 0 in finite time when k_i
/// exceeds the perturbation, at the price of a discontinuous torque (chattering). The
/// boundary layer phi_i replaces sgn by sat(x) = clamp(x, -1, 1): continuous torque, sigma
/// kept within about phi_i instead of 0. sgn(0) = 0. The law has no state.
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

/// Gains of SlidingModeController, each declared once in schema() (keys controller.<name>).
/// Each n entries, or one entry standing for every joint.
struct SlidingModeGains {
  Vector c;  ///< sliding-surface slopes c_i > 0 [1/s]
  Vector k;  ///< switching gains k_i > 0 [rad/s^2]
  /// Boundary-layer widths phi_i >= 0 [rad/s]; phi_i = 0 is the pure sgn law on joint i.
  Vector phi = Vector::Zero(1);

  static const StructSchema<SlidingModeGains>& schema();
};

/// The registry entry of `sliding_mode`.
TrackingLawEntry slidingModeEntry();

/// typeName() "sliding_mode"; gainUsed() = k.
class SlidingModeController final : public ComputedTorqueController {
 public:
  /// Validates the gains against model->dof() with schema() (throws ParameterError naming
  /// the key); one-entry vectors are broadcast to every joint.
  SlidingModeController(std::unique_ptr<model::DynamicsModel> model, SlidingModeGains gains);
  SlidingModeController(const SlidingModeController&) = default;

  const char* typeName() const noexcept override { return "sliding_mode"; }
  const SlidingModeGains& gains() const noexcept { return gains_; }
  const Vector& gainUsed() const noexcept override { return gains_.k; }
  std::unique_ptr<TrackingController> clone() const override { return resetCopy(*this); }

 private:
  void computeAcceleration(ConstVectorRef qr_ddot, VectorRef a) noexcept override;

  SlidingModeGains gains_;
};

}  // namespace safetwist::control
