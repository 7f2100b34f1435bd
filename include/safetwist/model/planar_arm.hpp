#pragma once
/// \file
/// An n-link planar revolute arm built from physical link parameters.
///
/// Joint i (i = 1..n) rotates about the z axis, normal to the arm's plane. q_i is relative
/// (the angle of link i measured from link i-1), so the absolute angle of link i is
/// phi_i = q_1 + ... + q_i, and phi_i = 0 points link i along the world x axis. Link i has
/// mass m_i, length l_i (joint i to joint i+1), its centre of mass (COM) at distance lc_i
/// along the link from joint i, and inertia I_i about its COM (z axis). Joint 1 is at the
/// world origin.
///
/// Dynamics (method.md section 1): M(q) q'' + C(q,q') q' + G(q) + F(q') = tau with
///   F_i(v) = f_v,i v_i + f_c,i sgn(v_i),  sgn(0) = 0.
/// inverseDynamics and bias use a 2-D recursive Newton-Euler pass (O(n)); massMatrix runs
/// the same pass once per column (O(n^2)).
///
/// Physical parameters (parameterNames()), 5 n of them, grouped by kind, link i = 1..n:
///   mass_1..mass_n, com_distance_1..com_distance_n, inertia_1..inertia_n,
///   viscous_friction_1..viscous_friction_n, coulomb_friction_1..coulomb_friction_n.
/// The lengths (kinematics) and the gravity (environment) are not parameters: they are
/// kept fixed by withParameters().
///
/// Real-time status: every method except the constructor, withScaledInertia(), clone() and
/// the parameter interface is allocation-free and noexcept. The model owns its workspace:
/// one instance per thread.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/model/model_entry.hpp"

namespace safetwist::model {

/// Physical parameters of a PlanarArm with n links (n = masses.size() >= 1). SI units.
struct PlanarArmParameters {
  Vector masses;   ///< m_i > 0 [kg], n values.
  Vector lengths;  ///< l_i > 0 [m], joint i to joint i+1, n values.
  /// lc_i [m], distance of the COM from joint i along link i, n finite values. Negative
  /// means behind the joint (a counterweight).
  Vector com_distances;
  Vector inertias;  ///< I_i > 0 [kg m^2], about the COM, z axis, n values.
  /// Gravitational acceleration in the arm's plane, world frame [m/s^2]: (0, -9.81) for a
  /// vertical plane with y up, (0, 0) for a horizontal plane.
  Eigen::Vector2d gravity = Eigen::Vector2d::Zero();
  Vector viscous_friction;  ///< f_v,i >= 0 [N m s/rad], n values or empty (= zero).
  Vector coulomb_friction;  ///< f_c,i >= 0 [N m], n values or empty (= zero).
};

/// The registry entry of `robot.type: planar_arm` (n = the length of `masses`, at most 64).
ModelEntry planarArmEntry();

class PlanarArm final : public DynamicsModel {
 public:
  /// Validates the parameters (sizes, finiteness, positivity) and sizes the workspace.
  /// Throws ConfigError, e.g. "planar_arm.masses: expected 3 values (one per link), got 2".
  explicit PlanarArm(const PlanarArmParameters& parameters);

  std::string name() const override { return "planar_arm"; }

  /// tau = M a + C v + G + F by recursive Newton-Euler. Inputs n, output n.
  void inverseDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                       VectorRef tau) noexcept override;

  /// M(q), n x n: column j is the Newton-Euler torque for v = 0, a = e_j, no gravity and
  /// no friction.
  void massMatrix(ConstVectorRef q, MatrixRef mass) noexcept override;

  /// C(q,v) v + G(q) + F(v) = inverseDynamics(q, v, 0).
  void bias(ConstVectorRef q, ConstVectorRef v, VectorRef bias) noexcept override;

  std::unique_ptr<DynamicsModel> clone() const override;

  /// The 5 n names of the file comment ("mass_1", ..., "coulomb_friction_n"). Not real-time.
  std::vector<std::string> parameterNames() const override;
  /// (m, lc, I, f_v, f_c), 5 n values in parameterNames() order. Not real-time.
  Vector parameters() const override;
  /// A PlanarArm with these masses, COM distances, inertias and friction, and this arm's
  /// lengths and gravity. Throws ConfigError on a size other than 5 n or an invalid value,
  /// naming it: mass_i, inertia_i > 0; com_distance_i finite; friction >= 0. Not real-time.
  std::unique_ptr<DynamicsModel> withParameters(ConstVectorRef p) const override;

  /// T = sum_i (m_i |p_ci'|^2 + I_i phi_i'^2) / 2 [J], computed from the COM velocities
  /// directly (not from M), so that T = v^T M v / 2 is a check of massMatrix.
  double kineticEnergy(ConstVectorRef q, ConstVectorRef v) const noexcept;

  /// Gravity potential V(q) = -sum_i m_i gravity^T p_ci(q) [J], with p_ci the COM
  /// positions relative to joint 1. So V = 0 when every COM lies on the line through
  /// joint 1 normal to gravity (for gravity (0, -g): the arm stretched along x at q = 0),
  /// and G(q) = dV/dq. V = 0 everywhere when gravity = 0.
  double potentialEnergy(ConstVectorRef q) const noexcept;

  /// Position of the tip of link n, sum_i l_i (cos phi_i, sin phi_i), world frame [m].
  Eigen::Vector2d endEffectorPosition(ConstVectorRef q) const noexcept;

  /// A copy with every mass and inertia multiplied by k > 0 (lengths, COM distances,
  /// gravity and friction unchanged), so M -> k M and C v + G -> k (C v + G). Allocates;
  /// throws ConfigError unless k is finite and positive.
  PlanarArm withScaledInertia(double k) const;

  /// The validated parameters; friction vectors are always n long (zeros when given empty).
  /// (Named so as not to hide DynamicsModel::parameters(), the flat parameter vector.)
  const PlanarArmParameters& armParameters() const noexcept { return parameters_; }

 private:
  struct ValidatedTag {};
  PlanarArm(PlanarArmParameters validated_parameters, ValidatedTag);

  // Absolute link directions e_i = (cos phi_i, sin phi_i) for q.
  void computeDirections(ConstVectorRef q) noexcept;
  // Newton-Euler pass on the current directions_. base_acceleration = -gravity (or 0).
  // Writes the joint moments n_i (no friction) into tau.
  void newtonEuler(ConstVectorRef v, ConstVectorRef a, const Eigen::Vector2d& base_acceleration,
                   VectorRef tau) noexcept;
  // tau += f_v .* v + f_c .* sgn(v).
  void addFriction(ConstVectorRef v, VectorRef tau) const noexcept;

  PlanarArmParameters parameters_;
  // Workspace, sized n at construction.
  Eigen::Matrix2Xd directions_;         // e_i, 2 x n
  Eigen::Matrix2Xd com_accelerations_;  // a_ci, 2 x n
  Vector angular_accelerations_;        // alpha_i, n
  Vector zero_;                         // n zeros
  Vector unit_;                         // e_j for massMatrix
};

}  // namespace safetwist::model
