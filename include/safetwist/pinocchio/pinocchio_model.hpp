#pragma once
/// \file
/// A DynamicsModel computed by Pinocchio (4.1.0, the libpinocchio wheel) from a URDF file:
/// any fixed-base tree of revolute, continuous and prismatic joints.
///
///     tau = M(q) a + C(q,v) v + G(q) + F(v),  with
///     M       = Pinocchio's joint-space inertia (CRBA, which fills the upper triangle; the
///               lower one is copied from it, so M is exactly symmetric);
///     C v + G = nonLinearEffects (RNEA with a = 0: Coriolis, centrifugal, gravity
///               (0, 0, -9.81), MuJoCo's default);
///     F       = damping .* v, the URDF's <dynamics damping> (viscous, per joint).
///
/// inverseDynamics = RNEA + damping .* v, bias = nonLinearEffects + damping .* v, and
/// forwardDynamics = ABA(q, v, tau - damping .* v), Featherstone's articulated-body
/// algorithm, O(n) without forming M. These are the same equations as MujocoModel on the same
/// URDF: MuJoCo's URDF import turns <dynamics damping> into joint damping, which MujocoModel's
/// bias includes as -qfrc_passive. <dynamics friction> (Coulomb friction) is not part of the
/// model, as MuJoCo's frictionloss (a constraint) is not part of MujocoModel. A URDF has no
/// armature, so none enters M.
///
/// Joints: revolute and prismatic joints are one coordinate each (q in rad or m); a
/// continuous joint, which Pinocchio represents by (cos q, sin q), is one angle q here too:
/// the model maps q to (cos q, sin q) before each call, so every joint has one q and one v
/// and n = the number of moving joints, in the order of Pinocchio's tree (the URDF's, depth
/// first), which is also MuJoCo's order on a chain. Fixed joints are merged into their parent
/// link (Pinocchio's parser does this). Floating and planar joints are rejected at load.
///
/// Real-time status: the constructor parses the file and allocates Pinocchio's Model and
/// Data; inverseDynamics, massMatrix, bias and forwardDynamics call Pinocchio's algorithms on
/// that Data with preallocated vectors and allocate nothing (tests/pinocchio checks it with
/// the allocation counter). They are noexcept: if Pinocchio throws (it checks argument
/// sizes, which are right by construction), the outputs are NaN and engineErrors() counts it.
/// One instance must not be used from two threads at once: clone() one per thread.
///
/// Pinocchio's headers are only in src/pinocchio/pinocchio_model.cpp (Impl).

#include <memory>
#include <string>

#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/model/model_entry.hpp"
#include "safetwist/model/robot_description.hpp"

namespace safetwist::pinocchio {

/// The registry entry of `robot.type: pinocchio` (key file; n = the file's moving joints),
/// with describe() (src/pinocchio/pinocchio_entry.cpp).
model::ModelEntry pinocchioEntry();

/// What a URDF declares, as Pinocchio reads it: its moving joints in the model's order with
/// their limits (position from <limit lower upper>, velocity and effort from <limit velocity
/// effort>; +-kUnlimited where the file gives none: a continuous joint has no position
/// limits, whatever placeholder Pinocchio keeps for its (cos, sin) coordinates), its links as
/// bodies with their own <inertial> mass, and the links without <inertial> that a fixed
/// joint attaches to their parent (tool frames such as tool0) as sites of that parent. A
/// URDF has no actuators in this sense (its <transmission>s are not read). Throws
/// ConfigError as PinocchioModel's constructor.
model::RobotDescription describeUrdf(const std::string& file);

class PinocchioModel final : public model::DynamicsModel {
 public:
  /// Parses a URDF file (Pinocchio's parser, urdfdom). Throws ConfigError:
  ///   "<file>: cannot load: <the parser's message>" (missing, not a regular file, larger
  ///   than 16 MiB, not a URDF);
  ///   "<file>: joint '<name>' is a floating joint; only revolute, continuous and prismatic
  ///   joints are supported (fixed joints are merged)" (likewise "planar");
  ///   "<file>: expected at least one moving joint, got 0";
  ///   "<file>: the mass matrix is not positive definite at q = 0 (a joint that moves no
  ///   mass or inertia?)".
  /// Allocates.
  explicit PinocchioModel(const std::string& file);
  ~PinocchioModel() override;

  /// "pinocchio:<file stem>" ("pinocchio:panda" for .../panda.urdf).
  std::string name() const override;

  /// tau = RNEA(q, v, a) + damping .* v. Real-time safe.
  void inverseDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                       VectorRef tau) noexcept override;

  /// M(q) by CRBA, symmetric. Real-time safe.
  void massMatrix(ConstVectorRef q, MatrixRef mass) noexcept override;

  /// nonLinearEffects(q, v) + damping .* v = inverseDynamics(q, v, 0). Real-time safe.
  void bias(ConstVectorRef q, ConstVectorRef v, VectorRef bias) noexcept override;

  /// a = ABA(q, v, tau - damping .* v) = M^-1 (tau - bias). If that a is not finite, the
  /// base class's Cholesky path decides the status (kSingularMatrix with a = 0 when M is not
  /// positive definite, else kNonFiniteInput / kNonFiniteOutput). Real-time safe.
  Status forwardDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau,
                         VectorRef a) noexcept override;

  /// A copy with its own Pinocchio Model and Data. Allocates.
  std::unique_ptr<model::DynamicsModel> clone() const override;

  /// The file it was loaded from, as given.
  const std::string& file() const noexcept { return file_; }

  /// The URDF's <dynamics damping> per joint (n entries, model order).
  const Vector& damping() const noexcept;

  /// Calls in which Pinocchio threw (outputs NaN).
  long engineErrors() const noexcept { return engine_errors_; }

 private:
  struct Impl;
  PinocchioModel(std::string file, std::unique_ptr<Impl> impl);
  PinocchioModel(const PinocchioModel& other);
  static int dofOf(const Impl& impl) noexcept;
  static std::unique_ptr<Impl> loadImpl(const std::string& file);

  std::string file_;
  std::unique_ptr<Impl> impl_;
  long engine_errors_ = 0;
};

}  // namespace safetwist::pinocchio
