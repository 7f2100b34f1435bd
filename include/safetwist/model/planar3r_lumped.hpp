#pragma once
/// \file
/// The paper's planar 3R arm in a horizontal plane (no gravity), written with six lumped
/// inertial parameters th1..th6 and per-joint viscous friction f_v. n = 3.
///
/// With c2 = cos q2, c3 = cos q3, c23 = cos(q2 + q3):
///   m11 = th1 + 2 th4 c2 + 2 th5 c3 + 2 th6 c23    m12 = th2 + th4 c2 + 2 th5 c3 + th6 c23
///   m13 = th3 + th5 c3 + th6 c23                   m22 = th2 + 2 th5 c3
///   m23 = th3 + th5 c3                             m33 = th3
/// C(q,v) from the Christoffel symbols of M (so M' - 2C is skew-symmetric), G = 0 and
/// F(v) = f_v .* v. Every evaluation uses fixed-size 3 x 3 arithmetic and one sine and
/// cosine of q2 and of q3 (those of q2 + q3 follow from the angle sums).
///
/// The lumped parameters of a physical arm (PlanarArm conventions: relative angles, COM at
/// lc_i along link i, I_i about the COM) follow from the kinetic energy
/// T = sum_i (m_i |p_ci'|^2 + I_i phi_i'^2) / 2:
///   th1 = I1 + I2 + I3 + m1 lc1^2 + m2 (l1^2 + lc2^2) + m3 (l1^2 + l2^2 + lc3^2)
///   th2 = I2 + I3 + m2 lc2^2 + m3 (l2^2 + lc3^2)
///   th3 = I3 + m3 lc3^2
///   th4 = m2 l1 lc2 + m3 l1 l2,   th5 = m3 l2 lc3,   th6 = m3 l1 lc3
/// (lumpedFromPlanarArm); planarArmFromLumped inverts this map for chosen free parameters.
///
/// When is M(q) positive definite for every q? With the absolute link rates
/// w = (v1, v1 + v2, v1 + v2 + v3) = S v (S lower triangular of ones, invertible),
/// M(q) = S^T K(q) S with
///   K(q) = [[th1 - th2, th4 c2, th6 c23], [th4 c2, th2 - th3, th5 c3], [th6 c23, th5 c3, th3]],
/// and K(0) =: K. For the absolute link angles phi_i, c2 = cos(phi2 - phi1), c3 =
/// cos(phi3 - phi2), c23 = cos(phi3 - phi1), so w^T K(q) w = sum_ij K_ij x_i . x_j with the
/// plane vectors x_i = w_i (cos phi_i, sin phi_i): the sum of x^T K x over the two columns
/// of X = [x_1; x_2; x_3] (3 x 2). As (w, q) range over all values, X ranges over all 3 x 2
/// matrices, hence
///   M(q) positive definite for every q  <=>  K positive definite  <=>  M(0) positive definite,
/// and lambda_min(K(q)) >= lambda_min(K). By Sylvester's criterion on the nested minors:
///   th3 > 0,  th3 (th2 - th3) - th5^2 > 0,  det K > 0
/// (which imply th1 > th2 > th3 > 0). The constructor checks exactly this.
///
/// Physical parameters (parameterNames()): theta_1..theta_6 (= th1..th6) then
/// viscous_friction_1..viscous_friction_3 (spelt theta1, viscous_friction1 before; a
/// scenario's uncertainty.controller_model.parameters still accepts those spellings).
///
/// Real-time status: every method except the constructor, withScaledInertia(), clone() and
/// the parameter interface is allocation-free and noexcept. One instance per thread.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/model/model_entry.hpp"
#include "safetwist/model/planar_arm.hpp"

namespace safetwist::model {

/// The registry entry of `robot.type: planar3r_lumped` (keys theta, viscous_friction).
ModelEntry planar3rLumpedEntry();

class Planar3rLumped final : public DynamicsModel {
 public:
  /// The paper's lumped parameters th1..th6 [kg m^2].
  static constexpr std::array<double, 6> kPaperTheta = {1.0425, 0.4398,  0.1788,
                                                        0.1742, 0.02809, 0.04047};
  /// The paper's viscous friction, the same on every joint [N m s/rad].
  static constexpr double kPaperViscousFriction = 2.6e-4;

  /// (kPaperViscousFriction, kPaperViscousFriction, kPaperViscousFriction).
  static Eigen::Vector3d paperViscousFriction() {
    return Eigen::Vector3d::Constant(kPaperViscousFriction);
  }
  /// Planar3rLumped(kPaperTheta, paperViscousFriction()).
  static Planar3rLumped paper();

  /// theta = (th1..th6): all finite, th1, th2, th3 > 0, and K positive definite (the exact
  /// condition for M(q) positive definite at every q, file comment; physically realisable
  /// theta satisfy it). viscous_friction: finite, >= 0. Throws ConfigError otherwise.
  Planar3rLumped(const std::array<double, 6>& theta, const Eigen::Vector3d& viscous_friction);

  std::string name() const override { return "planar3r_lumped"; }

  /// tau = M(q) a + C(q,v) v + f_v .* v. Inputs 3, output 3.
  void inverseDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                       VectorRef tau) noexcept override;

  /// M(q), 3 x 3, from the closed-form entries above.
  void massMatrix(ConstVectorRef q, MatrixRef mass) noexcept override;

  /// C(q,v) v + f_v .* v, in closed form: M' v - (1/2) d(v^T M v)/dq + f_v .* v.
  void bias(ConstVectorRef q, ConstVectorRef v, VectorRef bias) noexcept override;
  /// a = M(q)^-1 (tau - bias(q, v)) by a 3 x 3 L D L^T factorisation, with M and the bias
  /// sharing one evaluation of the sines and cosines. kSingularMatrix (a = 0) unless M is
  /// positive definite.
  Status forwardDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau,
                         VectorRef a) noexcept override;

  std::unique_ptr<DynamicsModel> clone() const override;

  /// "theta_1".."theta_6", "viscous_friction_1".."viscous_friction_3" (9). Not real-time.
  std::vector<std::string> parameterNames() const override;
  /// (th1..th6, f_v1..f_v3), 9 values. Not real-time.
  Vector parameters() const override;
  /// A Planar3rLumped with th = p(0..5) and f_v = p(6..8). Throws ConfigError on a size
  /// other than 9, a non-finite value, theta_1..theta_3 <= 0, a viscous friction < 0, or theta
  /// for which M(q) is not positive definite at some q (K not positive definite, file
  /// comment). Not real-time.
  std::unique_ptr<DynamicsModel> withParameters(ConstVectorRef p) const override;

  /// C(q,v), 3 x 3: C_ij = sum_k Gamma_ijk v_k with the Christoffel symbols
  /// Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2 of the analytic dM/dq.
  void coriolisMatrix(ConstVectorRef q, ConstVectorRef v, MatrixRef coriolis) noexcept;

  /// A copy with every mass and inertia scaled by k > 0: each th is linear in the masses
  /// and inertias, so th -> k th; the friction is unchanged. Throws ConfigError unless k is
  /// finite and positive.
  Planar3rLumped withScaledInertia(double k) const;

  const std::array<double, 6>& theta() const noexcept { return theta_; }
  const Eigen::Vector3d& viscousFriction() const noexcept { return viscous_friction_; }

 private:
  // The trigonometric terms of M(q) (q1 does not enter).
  struct Trig {
    double c2, s2, c3, s3, c23, s23;
  };
  static Trig trig(double q2, double q3) noexcept;
  void computeMass(const Trig& t, Eigen::Matrix3d& mass) const noexcept;
  // h = C(q,v) v in closed form (without friction).
  Eigen::Vector3d computeBias(const Trig& t, ConstVectorRef v) const noexcept;
  // dmass_[k] = dM/dq_k (dM/dq_1 = 0), for coriolisMatrix().
  void computeMassDerivatives(const Trig& t) noexcept;
  void computeCoriolis(ConstVectorRef v, Eigen::Matrix3d& coriolis) const noexcept;
  std::array<double, 6> theta_;
  Eigen::Vector3d viscous_friction_;
  // Workspace.
  Eigen::Matrix3d mass_;
  std::array<Eigen::Matrix3d, 3> dmass_;
  Eigen::Matrix3d coriolis_;
};

/// Free choices for inverting the lumped map (6 equations, 11 physical unknowns).
struct LumpedToPhysicalChoices {
  /// m1, m2, m3 > 0 [kg].
  Eigen::Vector3d masses = Eigen::Vector3d(2.0, 1.0, 0.5);
  /// l2 > 0 [m]; then l1 = l2 th6 / th5.
  double length2 = 0.3;
  /// lc1 = com_fraction1 * l1, in (0, 1].
  double com_fraction1 = 0.5;
  /// l3 > 0 [m]; does not enter theta (only the tip position).
  double length3 = 0.4;
};

/// Physical parameters of a 3-link PlanarArm (horizontal plane: gravity = 0, no Coulomb
/// friction) whose M(q) and C(q,v) equal those of Planar3rLumped(theta, viscous_friction):
///   l1 = l2 th6 / th5,  lc3 = th5 / (m3 l2),  I3 = th3 - m3 lc3^2,
///   lc2 = (th4 - m3 l1 l2) / (m2 l1),  I2 = th2 - I3 - m2 lc2^2 - m3 (l2^2 + lc3^2),
///   lc1 = com_fraction1 l1,
///   I1 = th1 - I2 - I3 - m1 lc1^2 - m2 (l1^2 + lc2^2) - m3 (l1^2 + l2^2 + lc3^2).
/// Throws ConfigError when th5 or th6 is not positive or a derived lc_i or I_i is not
/// positive (then choose other masses or length2). Allocates.
PlanarArmParameters planarArmFromLumped(const std::array<double, 6>& theta,
                                        const Eigen::Vector3d& viscous_friction,
                                        const LumpedToPhysicalChoices& choices = {});

/// th1..th6 of a 3-link arm (formulas in the file comment). Throws ConfigError unless the
/// parameters describe 3 links.
std::array<double, 6> lumpedFromPlanarArm(const PlanarArmParameters& parameters);

}  // namespace safetwist::model
