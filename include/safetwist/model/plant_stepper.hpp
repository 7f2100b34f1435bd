#pragma once
/// \file
/// A plant that advances itself (issue 6): a physics engine stepping its own model, such as
/// MuJoCo's mj_step (mujoco/mujoco_plant.hpp), in place of the simulator's RK4 / Euler
/// integration of a DynamicsModel. The simulator calls step() `substeps` times per control
/// period with the joint torque (controller torque + disturbance) held over each call.
///
/// Real-time status: step() is noexcept and allocation-free.

#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"

namespace safetwist::model {

class PlantStepper {
 public:
  virtual ~PlantStepper() = default;
  virtual int dof() const noexcept = 0;
  /// Advances the state (q, q') (n each, in and out) by h > 0 [s] under the joint torque
  /// tau (n) [N m] held over the step. kNonFiniteOutput if the state became non-finite;
  /// kEngineError if the engine reported an internal error (engineError() says which).
  virtual Status step(double h, ConstVectorRef tau, VectorRef q, VectorRef q_dot) noexcept = 0;
  /// The warnings the engine reported since construction, or -1 if the stepper reports none
  /// (the default). summary.json has them as "mujoco_warnings" for a MuJoCo plant.
  virtual long engineWarnings() const noexcept { return -1; }
  /// The engine's message after a step returned kEngineError (a string the stepper owns,
  /// valid while it lives), else "".
  virtual const char* engineError() const noexcept { return ""; }
};

}  // namespace safetwist::model
