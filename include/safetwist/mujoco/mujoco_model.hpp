#pragma once
/// \file
/// A DynamicsModel computed by MuJoCo (4.1.0, the mujoco-core wheel) from an MJCF or URDF
/// file: any chain of hinge and slide joints.
///
/// The model is MuJoCo's smooth, unconstrained dynamics of the file:
///
///     tau = M(q) a + C(q,v) v + G(q) + F(q,v),  with
///     M       = MuJoCo's joint-space inertia qM (mj_fullM), including the armature: the
///               joint's, and that of an actuator driving it (MuJoCo 4's actuator
///               `armature`, times its gear squared: the drive's rotor inertia);
///     C v + G = qfrc_bias (mj_rne with zero acceleration: Coriolis, centrifugal, gravity);
///     F       = -qfrc_passive (joint damping gives +damping v, joint stiffness
///               +stiffness (q - springref), and tendon damping/stiffness and fluid drag
///               likewise), i.e. the torque the actuators must add to cancel the passive
///               forces, which MuJoCo reports as forces acting on the joints.
///
/// So bias = qfrc_bias - qfrc_passive and inverseDynamics = qM a + bias (mj_mulM), which
/// is what MuJoCo's mj_inverse returns without constraints. Constraint forces are not part
/// of the model: contacts, joint limits, friction loss (a constraint in MuJoCo) and
/// equality constraints are ignored (the owned copy of the model has mjDSBL_CONSTRAINT
/// set). Actuator forces are not part of it either (no gain or bias term of the file's
/// actuators, e.g. a position servo's -kp q - kv q'; an actuator's `damping` is a passive
/// force of its joint, in qfrc_passive): tau is a generalized force on the joints (what the
/// plant applies through qfrc_applied). forwardDynamics is the base
/// class's M^-1 (tau - bias), so it inverts inverseDynamics exactly.
///
/// URDF meshes: the meshes of a URDF that MuJoCo cannot read (a package:// URI, a missing
/// file, a format other than STL, OBJ and MSH such as COLLADA .dae) are dropped with the
/// geoms that use them before the model is compiled, so that a URDF written for ROS loads as
/// published. A URDF's inertias are its <inertial> elements, so the dynamics are unchanged;
/// an MJCF file is compiled as it is (src/mujoco/urdf_meshes.cpp).
///
/// Joints: every joint must be a hinge (q in rad, tau in N m) or a slide (m, N), so
/// nq == nv == njnt and q, v follow MuJoCo's joint order (qpos/qvel). Free and ball joints
/// are rejected at load.
///
/// Real-time status: the constructor loads, compiles and allocates everything (mjModel,
/// and mjData by mj_makeData, whose arena/stack MuJoCo preallocates for all per-step
/// computation); inverseDynamics, massMatrix, bias and forwardDynamics then call only
/// MuJoCo pipeline functions (mj_kinematics, mj_comPos, mj_comVel, mj_passive, mj_rne,
/// mj_crb, mj_fullM; with tendons mj_fwdPosition, mj_fwdVelocity and mj_mulM) on that
/// mjData and allocate nothing. Without tendons, inverseDynamics and bias are one
/// recursive Newton-Euler pass (mj_rne, plus the armature times a) and never form M. MuJoCo's
/// documentation: mj_makeData allocates mjData with a preallocated stack, and the
/// simulation functions use that stack instead of the heap; tests/mujoco checks with the
/// allocation counter (which interposes malloc) that the four calls allocate nothing.
/// They are noexcept; an internal MuJoCo error inside them (mju_error, e.g. a stack overflow
/// on a model with a tiny `<size memory>`) gets out of MuJoCo through safetwist's error
/// handler (src/mujoco/engine_guard.hpp): the call's outputs are then NaN (which the
/// controller reports as kNonFiniteOutput), engineErrors() counts it and engineError() holds
/// MuJoCo's message. Nothing is printed and no MUJOCO_LOG.TXT is written. One instance must
/// not be used from two threads at once: clone() one per thread (each clone owns its own
/// mjModel and mjData).
///
/// Limits, checked before MuJoCo reads the file (and each file it includes), so that a file
/// cannot make the load allocate gigabytes (ConfigError "<file>:<line>:<column>: ..." naming
/// the attribute and its limit): a regular file (not a directory, FIFO or device) of at
/// most 16 MiB; nuser_body, nuser_jnt, nuser_geom, nuser_site, nuser_cam, nuser_tendon,
/// nuser_actuator, nuser_sensor <= 1000; njmax <= 2000 (MuJoCo allocates njmax^2 entries);
/// nconmax <= 10000; nstack <= 2^24 = 16777216 numbers (128 MiB); memory (MuJoCo 3 and
/// later: the arena and stack in bytes, K, M, G, ... suffixes) <= 256 MiB; nuserdata <= 10^6;
/// nkey <= 1000; includes nested at most 8 deep. The shipped models use MuJoCo's defaults.

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/model/model_entry.hpp"

namespace safetwist::mujoco {

/// Deleters for the owning pointers (mj_deleteModel / mj_deleteData).
struct MjModelDeleter {
  void operator()(mjModel* model) const noexcept;
};
struct MjDataDeleter {
  void operator()(mjData* data) const noexcept;
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// The registry entry of `robot.type: mujoco` (key file; n = the file's joints), with the
/// plant stepper MujocoPlant for `integrator: {method: mujoco}` (src/mujoco/mujoco_entry.cpp).
model::ModelEntry mujocoEntry();

class MujocoModel final : public model::DynamicsModel {
 public:
  /// Loads and compiles an MJCF or URDF file (mj_loadXML). Throws ConfigError:
  ///   "<file>: cannot load: <MuJoCo's message>" (XML or compile error);
  ///   "<file>: cannot load: ..." (missing, not a regular file, larger than 16 MiB);
  ///   "<file>:<line>:<column>: nuser_jnt=\"1e8\": expected at most 1000 ..." (the limits
  ///   in the file comment);
  ///   "<file>: joint '<name>' is a ball joint; only hinge and slide joints are supported"
  ///   (likewise "free"; an unnamed joint reads as "joint 2");
  ///   "<file>: expected at least one joint, got 0";
  ///   "<file>: expected nq == nv == number of joints, got nq = .., nv = .., joints = ..".
  /// Allocates.
  explicit MujocoModel(const std::string& file);

  /// "mujoco:<file stem>" ("mujoco:planar3r" for .../planar3r.xml).
  std::string name() const override;

  /// tau = qM a + qfrc_bias - qfrc_passive at (q, v) (mj_fwdPosition, mj_fwdVelocity,
  /// mj_mulM). Inputs n, output n. Real-time safe.
  void inverseDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                       VectorRef tau) noexcept override;

  /// M(q) = qM, dense n x n, armature included (mj_kinematics, mj_comPos, mj_crb,
  /// mj_fullM). Real-time safe.
  void massMatrix(ConstVectorRef q, MatrixRef mass) noexcept override;

  /// qfrc_bias - qfrc_passive at (q, v) = inverseDynamics(q, v, 0). Real-time safe.
  void bias(ConstVectorRef q, ConstVectorRef v, VectorRef bias) noexcept override;

  /// A copy with its own mjModel (mj_copyModel) and mjData (mj_makeData). Allocates.
  std::unique_ptr<model::DynamicsModel> clone() const override;

  /// The file it was loaded from, as given.
  const std::string& file() const noexcept { return file_; }

  /// The owned, compiled model (read-only; constraints disabled, see the file comment).
  const mjModel& mjModelRef() const noexcept { return *model_; }

  /// Calls in which MuJoCo reported an error (outputs NaN), and the last one's message
  /// ("MuJoCo: Stack overflow"; "" if none).
  long engineErrors() const noexcept { return engine_errors_; }
  const char* engineError() const noexcept { return engine_error_; }

 private:
  MujocoModel(std::string file, MjModelPtr checked_model);
  MujocoModel(const MujocoModel& other);

  // Writes q (and v) into qpos (and qvel).
  void setState(ConstVectorRef q, ConstVectorRef v) noexcept;
  // call(model, data, out) through MuJoCo's error guard; false (message kept) on an error.
  bool engineCall(void (*call)(const mjModel*, mjData*, double*), double* out) noexcept;

  std::string file_;
  MjModelPtr model_;
  MjDataPtr data_;
  Matrix dense_mass_;  // n x n, mj_fullM's row-major output (symmetric)
  long engine_errors_ = 0;
  char engine_error_[600] = {};  // "MuJoCo: " and MuJoCo's message
};

}  // namespace safetwist::mujoco
