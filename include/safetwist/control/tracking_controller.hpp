#pragma once
/// \file
/// The interface every tracking controller implements, and the computed-torque structure
/// they share (method.md section 2, paper eq. 29):
///
///     e      = q - q_r,     e' = q' - q_r'
///     sigma  = e' + c e                        (sliding variable, eq. 5; c per joint)
///     tau    = RNEA^(q, q', q_r'' + v)         (inverse dynamics of the controller's model)
///
/// where v (n) is the feedback acceleration of the law: the paper's v = -c e' + u with the
/// adaptive super-twisting u; PD's v = -K_d e' - K_p e; and so on (see each law's header).
/// Every law thus sees the same model, the same reference and the same error definitions,
/// and differs only in v, which is what makes the comparison of issue 3 fair.
///
/// Real-time status: step() is noexcept, allocation-free and never outputs NaN or Inf: on a
/// non-finite input or output it writes tau = 0 (the defined safe torque: the controller
/// models need not have gravity), leaves the law's state unchanged, counts the event and
/// returns kNonFiniteInput / kNonFiniteOutput. Likewise (tau = 0, state unchanged, counted)
/// for a period dt that is not finite, <= 0 or above kMaxControlPeriod (kInvalidPeriod),
/// and for a tick whose state update would not be finite (kNonFiniteState). So a bad tick
/// never leaves the law in a state that a later, clean tick cannot use: the next clean tick
/// gives what it would have given without the bad one. reset() and the accessors are
/// real-time safe; construction and clone() allocate.

#include <memory>

#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/model/dynamics_model.hpp"

namespace safetwist::control {

/// The longest control period step() accepts [s]. A longer one is refused (kInvalidPeriod):
/// it is not a control loop, and one such tick would move the law's integrators by orders of
/// magnitude (dt = 1e308 turns the adaptive gain into 5e306, after which every output
/// overflows).
inline constexpr double kMaxControlPeriod = 1.0;

/// The inputs of one control tick: measured state and reference, each n.
struct TrackingInput {
  using Ref = Eigen::Ref<const Eigen::VectorXd>;  // a view, never a copy
  Ref q;                                          ///< measured joint positions
  Ref q_dot;                                      ///< measured joint velocities
  Ref qr;                                         ///< reference position q_r
  Ref qr_dot;                                     ///< reference velocity q_r'
  Ref qr_ddot;                                    ///< reference acceleration q_r''
};

class TrackingController {
 public:
  virtual ~TrackingController() = default;

  virtual int dof() const noexcept = 0;
  /// The scenario file's `controller.type` of this law, e.g. "adaptive_super_twisting".
  virtual const char* typeName() const noexcept = 0;
  /// Back to the initial state (integrators, adapted gains, event counter):
  /// ros2_control's on_activate.
  virtual void reset() noexcept = 0;
  /// One control tick of period 0 < dt <= kMaxControlPeriod [s]: writes tau (n) [N m]. See
  /// the file comment for the non-finite contract; kSizeMismatch if a vector does not have
  /// n entries.
  virtual Status step(const TrackingInput& in, double dt, VectorRef tau) noexcept = 0;

  /// After the last step (each n): e = q - q_r [rad] and sigma = e' + c e [rad/s].
  virtual const Vector& trackingError() const noexcept = 0;
  virtual const Vector& slidingVariable() const noexcept = 0;
  /// The gain of the law's discontinuous or integral term used in the last step (n), logged
  /// as the `gamma` columns: the paper's gamma; the fixed gamma of super_twisting; Shtessel's
  /// beta = 2 epsilon alpha; the k of first-order sliding mode; zero for PD.
  virtual const Vector& gainUsed() const noexcept = 0;
  /// Steps that returned kNonFiniteInput, kInvalidPeriod, kNonFiniteOutput or
  /// kNonFiniteState since the last reset().
  virtual long nonFiniteEvents() const noexcept = 0;
  /// The controller's model (M^, C^, G^, F^).
  virtual const model::DynamicsModel& model() const noexcept = 0;
  /// An independent copy (own model copy), in the state reset() gives. Allocates.
  virtual std::unique_ptr<TrackingController> clone() const = 0;
};

/// The shared computed-torque structure: validates sizes and finiteness, computes e, e',
/// sigma, asks the law for the commanded acceleration a, applies the model's inverse
/// dynamics, checks tau, then lets the law advance its internal state. A law implements
/// computeAcceleration(), gainUsed(), typeName() and clone(), and, if it has state,
/// advance() and resetLaw().
///
/// Step order (tick k): sizes (kSizeMismatch, tau untouched) -> finiteness of q, q', q_r,
/// q_r', q_r'' (kNonFiniteInput) -> 0 < dt <= kMaxControlPeriod (kInvalidPeriod) -> e, e',
/// sigma -> computeAcceleration() -> tau = RNEA^(q, q', a) -> finiteness of tau
/// (kNonFiniteOutput) -> advance(dt), which refuses a non-finite new state
/// (kNonFiniteState) -> kOk. On any of these statuses tau = 0, the event is counted, the
/// law's state is unchanged, and e, e', sigma and a keep their last values (input, period)
/// or show this tick's (output, state).
class ComputedTorqueController : public TrackingController {
 public:
  ComputedTorqueController& operator=(const ComputedTorqueController&) = delete;
  int dof() const noexcept final { return model_->dof(); }
  /// Zeroes e, e', sigma, a and the event counter, then calls resetLaw().
  void reset() noexcept final;
  Status step(const TrackingInput& in, double dt, VectorRef tau) noexcept final;
  const Vector& trackingError() const noexcept final { return e_; }
  /// e' = q' - q_r' after the last step (n).
  const Vector& trackingErrorRate() const noexcept { return e_dot_; }
  const Vector& slidingVariable() const noexcept final { return sigma_; }
  /// The commanded acceleration a = q_r'' + v of the last step (n), the input of RNEA^.
  const Vector& commandedAcceleration() const noexcept { return acceleration_; }
  long nonFiniteEvents() const noexcept final { return non_finite_events_; }
  const model::DynamicsModel& model() const noexcept final { return *model_; }
  /// The slope c of the sliding surface (n), c_i > 0.
  const Vector& surfaceSlope() const noexcept { return c_; }

 protected:
  /// Throws ConfigError("controller: no model given") if model is null. The law's
  /// constructor then validates its gains and calls setSurfaceSlope() once.
  explicit ComputedTorqueController(std::unique_ptr<model::DynamicsModel> model);
  /// Copies the state and clones the model (for clone()).
  ComputedTorqueController(const ComputedTorqueController& other);

  /// Sets c (n). Throws ConfigError naming `controller.c[i]` unless c has dof() finite
  /// entries > 0. Allocates; constructors only.
  void setSurfaceSlope(const Vector& c);

  /// clone() for a law: a copy of law (own model copy) in the state reset() gives.
  template <class Law>
  static std::unique_ptr<TrackingController> resetCopy(const Law& law) {
    auto copy = std::make_unique<Law>(law);
    copy->reset();
    return copy;
  }

  /// Writes the commanded acceleration a = q_r'' + v (n) from qr_ddot (n) and
  /// trackingError(), trackingErrorRate(), slidingVariable(), which are already set for
  /// this tick. Must not change the law's state (a non-finite tau discards the tick).
  /// (The law writes a whole, not v, so that it controls the order of the floating-point
  /// sums, e.g. the paper's q_r'' - c e' + u.)
  virtual void computeAcceleration(ConstVectorRef qr_ddot, VectorRef a) noexcept = 0;
  /// Advances the law's state over one period dt (forward Euler with the derivatives of
  /// this tick), after tau was found finite. Returns false, and leaves the state as it was,
  /// if the new state would not be finite or would make the law's next output overflow
  /// (each law says which products it checks). Default: no state (true).
  virtual bool advance(double /*dt*/) noexcept { return true; }
  /// Resets the law's own state (integrators, adapted gains). Default: no state.
  virtual void resetLaw() noexcept {}

 private:
  std::unique_ptr<model::DynamicsModel> model_;
  Vector c_;
  Vector e_, e_dot_, sigma_, acceleration_;
  long non_finite_events_ = 0;
};

}  // namespace safetwist::control
