#pragma once
/// \file
/// An MJCF / URDF robot stepped by MuJoCo itself (issue 6): mj_step with the file's
/// integrator (Euler, RK4 or implicit, `<option integrator=...>`), the step h the simulator
/// asks for (opt.timestep is set to it), and everything the engine models that the
/// closed-form models do not: joint damping and armature (as in MujocoModel), and also
/// friction loss, joint limits and contacts when the file has them. The torque is applied
/// through qfrc_applied, held over the step.
///
/// The file's actuators. Published arm files carry their own actuators, often position
/// servos (force kp (ctrl - q) - kv q'), which with ctrl = 0 would pull the arm towards
/// q = 0 beside the controller's torque. By default (FileActuators::kDisable) the plant sets
/// mjDSBL_ACTUATION in its model's opt.disableflags: MuJoCo then computes no actuator force
/// at all (qfrc_actuator = 0: no gain term, no bias term such as -kp q or -kv q', no
/// actuator gravity compensation), integrates no actuator activation and leaves the
/// actuators out of the implicit integrators' derivatives. An actuator's own armature and
/// damping attributes (the drive's rotor inertia and friction) are joint properties in
/// MuJoCo and stay, as in MujocoModel. With FileActuators::kKeep the actuators stay in,
/// with ctrl = 0 at every step. fileActuators() names them.
///
/// Errors and warnings of the engine. An error MuJoCo reports inside mj_step (mju_error, e.g.
/// "Stack overflow" when the contacts need more than the file's `<size nstack>`) ends the
/// step with kEngineError and MuJoCo's message in engineError(); the plant then refuses every
/// later step (kEngineError), since MuJoCo left its mjData mid-step (src/mujoco/engine_guard.hpp
/// says how the error gets out of MuJoCo). MuJoCo's warnings (contact or constraint buffer
/// full, singular inertia, ...) are counted in engineWarnings(); a bad number in the state or
/// its acceleration (MuJoCo's BADQPOS / BADQVEL / BADQACC warnings, after which MuJoCo
/// resets the state to the model's initial one) ends the step with kNonFiniteOutput. Nothing
/// is printed and no MUJOCO_LOG.TXT is written.
///
/// Real-time status: the constructor allocates (mj_loadXML, mj_makeData); step() is
/// noexcept and allocation-free (MuJoCo works in the stack preallocated by mj_makeData).

#include <string>
#include <vector>

#include "safetwist/model/plant_stepper.hpp"
#include "safetwist/mujoco/mujoco_model.hpp"

namespace safetwist::mujoco {

class MujocoPlant final : public model::PlantStepper {
 public:
  /// Loads the file; the same checks, limits and messages as MujocoModel (hinge and slide
  /// joints only). `options.file_actuators`: what becomes of the file's actuators (above).
  /// Throws ConfigError.
  explicit MujocoPlant(const std::string& file, const model::PlantOptions& options = {});
  int dof() const noexcept override { return static_cast<int>(model_->nv); }
  /// qpos = q, qvel = q', qfrc_applied = tau, mj_step with opt.timestep = h, then q, q'
  /// from qpos, qvel. kEngineError after a MuJoCo error (in this step or an earlier one);
  /// kNonFiniteOutput for a non-finite state or a bad number MuJoCo found (see above).
  /// Real-time safe.
  Status step(double h, ConstVectorRef tau, VectorRef q, VectorRef q_dot) noexcept override;
  /// MuJoCo's warnings since construction: the sum over warning types of the times MuJoCo
  /// raised each (mjData::warning[type].number, accumulated across MuJoCo's resets).
  long engineWarnings() const noexcept override { return warnings_; }
  /// "MuJoCo: <MuJoCo's message>" after kEngineError ("MuJoCo: Stack overflow"), else "".
  const char* engineError() const noexcept override { return error_; }
  /// The file's actuators by name ("actuator K" for an unnamed one), in the file's order.
  std::vector<std::string> fileActuators() const override;
  const mjModel& mjModelRef() const noexcept { return *model_; }

 private:
  MjModelPtr model_;
  MjDataPtr data_;
  bool failed_ = false;
  long warnings_ = 0;
  int warnings_seen_[mjNWARNING] = {};  // mjData::warning[].number after the last step
  char error_[600] = {};                // "MuJoCo: " and MuJoCo's message
};

}  // namespace safetwist::mujoco
