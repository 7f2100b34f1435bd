#pragma once
/// \file
/// The two places a safety stage can sit in the loop (simulator.hpp):
///
///     q_d --[ReferenceStage]--> q_r --controller--> tau_nom --[TorqueStage]--> tau --> plant
///
/// A ReferenceStage changes what the controller is asked to track (the paper's reference
/// shaping, the naive clamp); a TorqueStage changes the torque the controller computed (the
/// control-barrier-function QP filter). A scenario uses at most one stage of each kind; the
/// methods shipped use one in total.
///
/// Real-time status: shape() and filter() are noexcept, allocation-free, and always write
/// finite outputs; construction and clone() allocate.
///
/// Non-finite input or output (issue 7). A stage that sees NaN/Inf in an input, or computes
/// a non-finite value (overflow, a model or barrier returning NaN), returns kNonFiniteInput
/// or kNonFiniteOutput, writes its documented safe output and counts the call in
/// nonFiniteEvents(), like TrackingController::step(). The safe outputs:
///   ReferenceShaper, ReferenceClamp: q_r = the held reference (the last valid q_r), q_r' =
///     q_r'' = 0;
///   ReferenceGovernor: non-finite input: the reference brakes (a_r = -Kd q_r' under the
///     same constraint rows, the state keeps integrating); non-finite output: it holds
///     (q_r unchanged, q_r' = q_r'' = 0); before its first valid input: zeros;
///   CbfQpFilter: tau = tau_nominal if that is finite, else 0 (a non-finite mass matrix is
///     kSingularMatrix instead: the last positive-definite factor of M is used, counted in
///     singularCount()).
/// Each header says how the stage goes on from there (recovery).

#include <memory>

#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"

namespace safetwist::safety {

class ReferenceStage {
 public:
  virtual ~ReferenceStage() = default;
  virtual int dof() const noexcept = 0;
  /// The scenario file's `safety.method`, e.g. "reference_shaping".
  virtual const char* typeName() const noexcept = 0;
  /// (q_d, q_d', q_d'') -> (q_r, q_r', q_r''), all n entries; outputs may alias inputs.
  /// kOk, or a warning (kIterationLimit, kInfeasible) with finite outputs, or an error
  /// (kSizeMismatch, kNonFiniteInput, kNonFiniteOutput) with a held safe reference.
  virtual Status shape(ConstVectorRef qd, ConstVectorRef qd_dot, ConstVectorRef qd_ddot,
                       VectorRef qr, VectorRef qr_dot, VectorRef qr_ddot) noexcept = 0;
  /// The time (s) of the next shape(), for constraints that depend on time (a moving
  /// obstacle: BarrierGroup). The simulator calls it before every shape(); the default
  /// ignores it. Real-time safe.
  virtual void setTime(double /*t*/) noexcept {}
  /// Number of constraints active in the last shape() (for the log).
  virtual int activeCount() const noexcept = 0;
  /// shape() calls that returned kNonFiniteInput or kNonFiniteOutput since construction
  /// (the governor: since its last reset()).
  virtual long nonFiniteEvents() const noexcept = 0;
  virtual std::unique_ptr<ReferenceStage> clone() const = 0;
};

class TorqueStage {
 public:
  virtual ~TorqueStage() = default;
  virtual int dof() const noexcept = 0;
  /// The scenario file's `safety.method`, e.g. "cbf_qp".
  virtual const char* typeName() const noexcept = 0;
  /// Measured state (q, q') and the controller's torque tau_nominal -> tau (all n; tau may
  /// alias tau_nominal). kOk; kInfeasible when the safety conditions cannot all be met (tau
  /// is then the documented fallback, finite); kIterationLimit (tau finite, may violate a
  /// condition); kNonFiniteInput / kNonFiniteOutput (tau = tau_nominal if that is finite,
  /// else 0); kSizeMismatch.
  virtual Status filter(ConstVectorRef q, ConstVectorRef q_dot, ConstVectorRef tau_nominal,
                        VectorRef tau) noexcept = 0;
  /// The time (s) of the next filter() (see ReferenceStage::setTime). Real-time safe.
  virtual void setTime(double /*t*/) noexcept {}
  /// Number of safety conditions active (binding) in the last filter().
  virtual int activeCount() const noexcept = 0;
  /// filter() calls that returned kNonFiniteInput or kNonFiniteOutput since construction.
  virtual long nonFiniteEvents() const noexcept = 0;
  virtual std::unique_ptr<TorqueStage> clone() const = 0;
};

}  // namespace safetwist::safety
