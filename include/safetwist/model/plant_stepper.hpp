#pragma once
/// \file
/// A plant that advances itself (issue 6): a physics engine stepping its own model, such as
/// MuJoCo's mj_step (mujoco/mujoco_plant.hpp), in place of the simulator's RK4 / Euler
/// integration of a DynamicsModel. The simulator calls step() `substeps` times per control
/// period with the joint torque (controller torque + disturbance) held over each call.
///
/// The robot file's own actuators (an MJCF <actuator> block: motors, position servos, ...)
/// are not the controller's: by default a stepper disables them, so that the controller's
/// torque is the only actuation (FileActuators).
///
/// Real-time status: step() is noexcept and allocation-free.

#include <string>
#include <vector>

#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"

namespace safetwist::model {

/// What a plant stepper does with the actuators its robot file declares
/// (`integrator.file_actuators`).
enum class FileActuators {
  kDisable,  ///< the default: they apply no force (nor their bias terms, e.g. -kp q)
  kKeep,     ///< they stay in the engine's model, with ctrl = 0
};

/// What a plant stepper is built with besides its robot.
struct PlantOptions {
  FileActuators file_actuators = FileActuators::kDisable;
};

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
  /// The actuators the robot file declares, in the file's order, each by its name (or
  /// "actuator K", 1-based, when it has none), whether disabled or kept; empty for a file
  /// without actuators or a stepper that has no notion of them (the default). Not real-time.
  virtual std::vector<std::string> fileActuators() const { return {}; }
};

}  // namespace safetwist::model
