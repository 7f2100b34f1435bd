#include "safetwist/model/planar3r_lumped.hpp"

#include <cmath>
#include <sstream>

#include "safetwist/common/error.hpp"
#include "safetwist/model/model_entry.hpp"

namespace safetwist::model {
Planar3rLumped Planar3rLumped::paper() {
  return Planar3rLumped(kPaperTheta, paperViscousFriction());
}

Planar3rLumped::Planar3rLumped(const std::array<double, 6>& theta,
                               const Eigen::Vector3d& viscous_friction)
    : DynamicsModel(3), theta_(theta), viscous_friction_(viscous_friction) {
  for (int i = 0; i < 6; ++i) {
    const bool must_be_positive = i < 3;  // th1..th3 are sums of inertias
    if (!std::isfinite(theta[i]) || (must_be_positive && theta[i] <= 0.0)) {
      throw ConfigError("planar3r_lumped.theta[" + std::to_string(i + 1) + "] (th" +
                        std::to_string(i + 1) + "): expected a finite value" +
                        (must_be_positive ? " > 0" : "") + ", got " + formatNumber(theta[i]));
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(viscous_friction[i]) || viscous_friction[i] < 0.0) {
      throw ConfigError("planar3r_lumped.viscous_friction[" + std::to_string(i + 1) +
                        "]: expected a finite value >= 0, got " +
                        formatNumber(viscous_friction[i]));
    }
  }
  // M(q) = S^T K(q) S is positive definite for every q iff K = K(0) is (header): Sylvester's
  // criterion on the nested minors of K, bottom-right first.
  const double k11 = theta[0] - theta[1], k22 = theta[1] - theta[2], k33 = theta[2];
  const double k12 = theta[3], k23 = theta[4], k13 = theta[5];
  const double minor2 = k22 * k33 - k23 * k23;
  const double det = k11 * minor2 - k12 * (k12 * k33 - k23 * k13) + k13 * (k12 * k23 - k22 * k13);
  const auto reject = [&](const std::string& expected, double got) {
    throw ConfigError(
        "planar3r_lumped.theta (theta_1..theta_6): M(q) is not positive definite for every q: "
        "expected K = [[theta_1 - theta_2, theta_4, theta_6], [theta_4, theta_2 - theta_3, "
        "theta_5], [theta_6, theta_5, theta_3]] positive definite, i.e. " +
        expected + ", got " + formatNumber(got) + "; theta does not describe a physical arm");
  };
  if (!(minor2 > 0.0)) reject("theta_3 (theta_2 - theta_3) - theta_5^2 > 0", minor2);
  if (!(det > 0.0)) reject("det K > 0", det);
}

Planar3rLumped::Trig Planar3rLumped::trig(double q2, double q3) noexcept {
  // One sine and one cosine per angle (the compiler pairs them into sincos); the terms of
  // q2 + q3 from the angle-sum identities, which saves a third pair.
  const double c2 = std::cos(q2), s2 = std::sin(q2);
  const double c3 = std::cos(q3), s3 = std::sin(q3);
  return {c2, s2, c3, s3, c2 * c3 - s2 * s3, s2 * c3 + c2 * s3};
}

void Planar3rLumped::computeMass(const Trig& t, Eigen::Matrix3d& mass) const noexcept {
  const auto& th = theta_;
  mass(0, 0) = th[0] + 2.0 * th[3] * t.c2 + 2.0 * th[4] * t.c3 + 2.0 * th[5] * t.c23;
  mass(0, 1) = th[1] + th[3] * t.c2 + 2.0 * th[4] * t.c3 + th[5] * t.c23;
  mass(0, 2) = th[2] + th[4] * t.c3 + th[5] * t.c23;
  mass(1, 1) = th[1] + 2.0 * th[4] * t.c3;
  mass(1, 2) = th[2] + th[4] * t.c3;
  mass(2, 2) = th[2];
  mass(1, 0) = mass(0, 1);
  mass(2, 0) = mass(0, 2);
  mass(2, 1) = mass(1, 2);
}

Eigen::Vector3d Planar3rLumped::computeBias(const Trig& t, ConstVectorRef v) const noexcept {
  // h = C(q,v) v = M'(q,v) v - (1/2) d(v^T M(q) v)/dq   (Lagrange's equations, the same
  // Christoffel C as coriolisMatrix()), with M' = v2 dM/dq2 + v3 dM/dq3 (M is independent
  // of q1). With a2 = th4 s2, a3 = th5 s3, a23 = th6 s23 the nonzero entries are
  //   dM/dq2: (11) -2 (a2 + a23), (12) -(a2 + a23), (13) -a23;
  //   dM/dq3: (11) -2 (a3 + a23), (12) -(2 a3 + a23), (13) -(a3 + a23), (22) -2 a3, (23) -a3.
  const auto& th = theta_;
  const double a2 = th[3] * t.s2, a3 = th[4] * t.s3, a23 = th[5] * t.s23;
  const double v1 = v[0], v2 = v[1], v3 = v[2];
  const double b12 = a2 + a23;         // -dM12/dq2 = -dM11/dq2 / 2
  const double b13 = a3 + a23;         // -dM13/dq3 = -dM11/dq3 / 2
  const double b123 = 2.0 * a3 + a23;  // -dM12/dq3
  // M' entries (symmetric; m33' = 0).
  const double md11 = -2.0 * (b12 * v2 + b13 * v3);
  const double md12 = -(b12 * v2 + b123 * v3);
  const double md13 = -(a23 * v2 + b13 * v3);
  const double md22 = -2.0 * a3 * v3;
  const double md23 = -a3 * v3;
  // (1/2) v^T (dM/dq_k) v for k = 2, 3 (the first is zero).
  const double half_grad2 = -(b12 * v1 * v1 + b12 * v1 * v2 + a23 * v1 * v3);
  const double half_grad3 =
      -(b13 * v1 * v1 + b123 * v1 * v2 + b13 * v1 * v3 + a3 * v2 * v2 + a3 * v2 * v3);
  return {md11 * v1 + md12 * v2 + md13 * v3, md12 * v1 + md22 * v2 + md23 * v3 - half_grad2,
          md13 * v1 + md23 * v2 - half_grad3};
}

void Planar3rLumped::computeMassDerivatives(const Trig& t) noexcept {
  const auto& th = theta_;
  // d/dq2: c2' = -s2, c23' = -s23, c3' = 0.
  Eigen::Matrix3d& d2 = dmass_[1];
  d2(0, 0) = -2.0 * th[3] * t.s2 - 2.0 * th[5] * t.s23;
  d2(0, 1) = -th[3] * t.s2 - th[5] * t.s23;
  d2(0, 2) = -th[5] * t.s23;
  d2(1, 1) = 0.0;
  d2(1, 2) = 0.0;
  d2(2, 2) = 0.0;
  // d/dq3: c3' = -s3, c23' = -s23, c2' = 0.
  Eigen::Matrix3d& d3 = dmass_[2];
  d3(0, 0) = -2.0 * th[4] * t.s3 - 2.0 * th[5] * t.s23;
  d3(0, 1) = -2.0 * th[4] * t.s3 - th[5] * t.s23;
  d3(0, 2) = -th[4] * t.s3 - th[5] * t.s23;
  d3(1, 1) = -2.0 * th[4] * t.s3;
  d3(1, 2) = -th[4] * t.s3;
  d3(2, 2) = 0.0;
  for (int k = 1; k < 3; ++k) {
    Eigen::Matrix3d& d = dmass_[k];
    d(1, 0) = d(0, 1);
    d(2, 0) = d(0, 2);
    d(2, 1) = d(1, 2);
  }
  dmass_[0].setZero();  // M does not depend on q1
}

void Planar3rLumped::computeCoriolis(ConstVectorRef v, Eigen::Matrix3d& coriolis) const noexcept {
  // C_ij = sum_k Gamma_ijk v_k,  Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2.
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k) {
        sum += (dmass_[k](i, j) + dmass_[j](i, k) - dmass_[i](j, k)) * v[k];
      }
      coriolis(i, j) = 0.5 * sum;
    }
  }
}

void Planar3rLumped::inverseDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                                     VectorRef tau) noexcept {
  const Trig t = trig(q[1], q[2]);
  computeMass(t, mass_);
  const Eigen::Vector3d h = computeBias(t, v);
  for (int i = 0; i < 3; ++i) {
    tau[i] = mass_(i, 0) * a[0] + mass_(i, 1) * a[1] + mass_(i, 2) * a[2] + h[i] +
             viscous_friction_[i] * v[i];
  }
}

void Planar3rLumped::massMatrix(ConstVectorRef q, MatrixRef mass) noexcept {
  computeMass(trig(q[1], q[2]), mass_);
  mass = mass_;
}

void Planar3rLumped::bias(ConstVectorRef q, ConstVectorRef v, VectorRef bias) noexcept {
  const Eigen::Vector3d h = computeBias(trig(q[1], q[2]), v);
  for (int i = 0; i < 3; ++i) bias[i] = h[i] + viscous_friction_[i] * v[i];
}

Status Planar3rLumped::forwardDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau,
                                       VectorRef a) noexcept {
  const Trig t = trig(q[1], q[2]);
  computeMass(t, mass_);
  const Eigen::Vector3d h = computeBias(t, v);
  // M a = r by M = L D L^T (L unit lower triangular): no square roots, and d_i > 0 is the
  // positive-definiteness test (a NaN fails it too).
  const Eigen::Matrix3d& m = mass_;
  const double d1 = m(0, 0);
  if (!(d1 > 0.0)) {
    a.setZero();
    return Status::kSingularMatrix;
  }
  const double l21 = m(1, 0) / d1, l31 = m(2, 0) / d1;
  const double d2 = m(1, 1) - l21 * m(1, 0);
  if (!(d2 > 0.0)) {
    a.setZero();
    return Status::kSingularMatrix;
  }
  const double l32 = (m(2, 1) - l31 * m(1, 0)) / d2;
  const double d3 = m(2, 2) - l31 * m(2, 0) - l32 * l32 * d2;
  if (!(d3 > 0.0)) {
    a.setZero();
    return Status::kSingularMatrix;
  }
  const double r1 = tau[0] - (h[0] + viscous_friction_[0] * v[0]);
  const double r2 = tau[1] - (h[1] + viscous_friction_[1] * v[1]);
  const double r3 = tau[2] - (h[2] + viscous_friction_[2] * v[2]);
  const double y2 = r2 - l21 * r1;
  const double y3 = r3 - l31 * r1 - l32 * y2;
  const double x3 = y3 / d3;
  const double x2 = y2 / d2 - l32 * x3;
  const double x1 = r1 / d1 - l21 * x2 - l31 * x3;
  a[0] = x1;
  a[1] = x2;
  a[2] = x3;
  return accelerationStatus(q, v, tau, a);
}

void Planar3rLumped::coriolisMatrix(ConstVectorRef q, ConstVectorRef v,
                                    MatrixRef coriolis) noexcept {
  computeMassDerivatives(trig(q[1], q[2]));
  computeCoriolis(v, coriolis_);
  coriolis = coriolis_;
}

std::unique_ptr<DynamicsModel> Planar3rLumped::clone() const {
  return std::make_unique<Planar3rLumped>(*this);
}

std::vector<std::string> Planar3rLumped::parameterNames() const {
  std::vector<std::string> names;
  for (int i = 1; i <= 6; ++i) names.push_back("theta_" + std::to_string(i));
  for (int i = 1; i <= 3; ++i) names.push_back("viscous_friction_" + std::to_string(i));
  return names;
}

Vector Planar3rLumped::parameters() const {
  Vector p(9);
  for (int i = 0; i < 6; ++i) p[i] = theta_[static_cast<std::size_t>(i)];
  p.tail<3>() = viscous_friction_;
  return p;
}

std::unique_ptr<DynamicsModel> Planar3rLumped::withParameters(ConstVectorRef p) const {
  checkParameterCount(p);
  const std::vector<std::string> names = parameterNames();
  std::array<double, 6> theta{};
  for (int i = 0; i < 6; ++i) {
    // th1..th3 are sums of inertias; th4..th6 may have any sign (K decides).
    checkParameterValue(names[static_cast<std::size_t>(i)], p[i],
                        i < 3 ? ParameterBound::kPositive : ParameterBound::kAny);
    theta[static_cast<std::size_t>(i)] = p[i];
  }
  for (int i = 6; i < 9; ++i) {
    checkParameterValue(names[static_cast<std::size_t>(i)], p[i], ParameterBound::kNonNegative);
  }
  return std::make_unique<Planar3rLumped>(theta, Eigen::Vector3d(p.tail<3>()));
}

Planar3rLumped Planar3rLumped::withScaledInertia(double k) const {
  requirePositiveFactor("planar3r_lumped.withScaledInertia", k);
  std::array<double, 6> scaled = theta_;
  for (double& th : scaled) th *= k;
  return Planar3rLumped(scaled, viscous_friction_);
}

// ---- lumped <-> physical parameters -----------------------------------------------------

std::array<double, 6> lumpedFromPlanarArm(const PlanarArmParameters& p) {
  if (p.masses.size() != 3 || p.lengths.size() != 3 || p.com_distances.size() != 3 ||
      p.inertias.size() != 3) {
    throw ConfigError(
        "lumpedFromPlanarArm: expected 3 values (one per link) in masses, "
        "lengths, com_distances and inertias, got " +
        std::to_string(p.masses.size()) + ", " + std::to_string(p.lengths.size()) + ", " +
        std::to_string(p.com_distances.size()) + ", " + std::to_string(p.inertias.size()));
  }
  const double m1 = p.masses[0], m2 = p.masses[1], m3 = p.masses[2];
  const double l1 = p.lengths[0], l2 = p.lengths[1];
  const double lc1 = p.com_distances[0], lc2 = p.com_distances[1], lc3 = p.com_distances[2];
  const double i1 = p.inertias[0], i2 = p.inertias[1], i3 = p.inertias[2];
  return {
      i1 + i2 + i3 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2) +
          m3 * (l1 * l1 + l2 * l2 + lc3 * lc3),
      i2 + i3 + m2 * lc2 * lc2 + m3 * (l2 * l2 + lc3 * lc3),
      i3 + m3 * lc3 * lc3,
      m2 * l1 * lc2 + m3 * l1 * l2,
      m3 * l2 * lc3,
      m3 * l1 * lc3,
  };
}

PlanarArmParameters planarArmFromLumped(const std::array<double, 6>& theta,
                                        const Eigen::Vector3d& viscous_friction,
                                        const LumpedToPhysicalChoices& choices) {
  const auto require = [](bool ok, const std::string& what, double value, const std::string& hint) {
    if (!ok) {
      throw ConfigError("planarArmFromLumped: " + what + ", got " + formatNumber(value) + hint);
    }
  };
  for (int i = 0; i < 6; ++i) {
    require(std::isfinite(theta[i]) && theta[i] > 0.0,
            "expected th" + std::to_string(i + 1) + " finite and > 0", theta[i], "");
  }
  for (int i = 0; i < 3; ++i) {
    require(std::isfinite(choices.masses[i]) && choices.masses[i] > 0.0,
            "expected choices.masses[" + std::to_string(i + 1) + "] finite and > 0",
            choices.masses[i], "");
  }
  require(std::isfinite(choices.length2) && choices.length2 > 0.0,
          "expected choices.length2 finite and > 0", choices.length2, "");
  require(std::isfinite(choices.length3) && choices.length3 > 0.0,
          "expected choices.length3 finite and > 0", choices.length3, "");
  require(std::isfinite(choices.com_fraction1) && choices.com_fraction1 > 0.0 &&
              choices.com_fraction1 <= 1.0,
          "expected choices.com_fraction1 in (0, 1]", choices.com_fraction1, "");

  const double th1 = theta[0], th2 = theta[1], th3 = theta[2];
  const double th4 = theta[3], th5 = theta[4], th6 = theta[5];
  const double m1 = choices.masses[0], m2 = choices.masses[1], m3 = choices.masses[2];
  const double l2 = choices.length2;
  const double l1 = l2 * th6 / th5;                     // th6 / th5 = l1 / l2
  const double lc3 = th5 / (m3 * l2);                   // th5 = m3 l2 lc3
  const double i3 = th3 - m3 * lc3 * lc3;               // th3 = I3 + m3 lc3^2
  const double lc2 = (th4 - m3 * l1 * l2) / (m2 * l1);  // th4 = m2 l1 lc2 + m3 l1 l2
  const double i2 = th2 - i3 - m2 * lc2 * lc2 - m3 * (l2 * l2 + lc3 * lc3);
  const double lc1 = choices.com_fraction1 * l1;
  const double i1 = th1 - i2 - i3 - m1 * lc1 * lc1 - m2 * (l1 * l1 + lc2 * lc2) -
                    m3 * (l1 * l1 + l2 * l2 + lc3 * lc3);
  const std::string hint = "; choose other masses or length2";
  require(i3 > 0.0, "derived I3 = th3 - m3 lc3^2 must be > 0", i3, hint);
  require(lc2 > 0.0, "derived lc2 = (th4 - m3 l1 l2) / (m2 l1) must be > 0", lc2, hint);
  require(i2 > 0.0, "derived I2 must be > 0", i2, hint);
  require(i1 > 0.0, "derived I1 must be > 0", i1, hint);

  PlanarArmParameters p;
  p.masses = Eigen::Vector3d(m1, m2, m3);
  p.lengths = Eigen::Vector3d(l1, l2, choices.length3);
  p.com_distances = Eigen::Vector3d(lc1, lc2, lc3);
  p.inertias = Eigen::Vector3d(i1, i2, i3);
  p.gravity = Eigen::Vector2d::Zero();
  p.viscous_friction = viscous_friction;
  p.coulomb_friction = Vector::Zero(3);
  return p;
}

ModelEntry planar3rLumpedEntry() {
  ModelEntry e;
  e.name = "planar3r_lumped";
  e.summary = "the paper's planar 3R arm, six lumped inertial parameters (n = 3)";
  e.documentation =
      "The paper's planar 3R arm in a horizontal plane (no gravity), described by six lumped "
      "parameters th1..th6 (n = 3). With c2 = cos q2, c3 = cos q3, c23 = cos(q2 + q3): "
      "m11 = th1 + 2 th4 c2 + 2 th5 c3 + 2 th6 c23, m12 = th2 + th4 c2 + 2 th5 c3 + th6 c23, "
      "m13 = th3 + th5 c3 + th6 c23, m22 = th2 + 2 th5 c3, m23 = th3 + th5 c3, m33 = th3. "
      "C comes from the Christoffel symbols of M; F = f_v q'. theta must make M(q) positive "
      "definite for every q (include/safetwist/model/planar3r_lumped.hpp gives the exact "
      "condition).";
  e.schema = ParameterSchema({
      {.key = "theta",
       .shape = ParameterShape::kFixedList,
       .size = 6,
       .unit = "kg m^2",
       .text = "th1..th6 of the lumped inertia; th1, th2, th3 > 0"},
      {.key = "viscous_friction",
       .shape = ParameterShape::kPerJoint,
       .presence = ParameterPresence::kDefault,
       .default_number = 0.0,
       .range = ParameterRange::nonNegative(),
       .unit = "N m s/rad",
       .text = "f_v: F = f_v q'"},
  });
  e.dof_source = DofSource::kFixed;
  e.planar = true;  // a planar revolute chain: `workspace:` applies
  e.fixed_dof = 3;
  e.example.setVector("theta", Eigen::Map<const Vector>(Planar3rLumped::kPaperTheta.data(), 6));
  e.make = [](const ParameterValues& v, const ModelContext&) -> BuiltModel {
    const Vector& theta = v.vector("theta");
    std::array<double, 6> th{};
    for (int i = 0; i < 6; ++i) {
      // th1..th3 are sums of inertias; th4..th6 may have any sign (the constructor checks K).
      if (i < 3 && !(theta[i] > 0.0)) {
        throw ParameterError(
            "theta", i + 1,
            "expected > 0 (th1..th3 are sums of inertias), got " + formatNumber(theta[i]));
      }
      th[static_cast<std::size_t>(i)] = theta[i];
    }
    return {std::make_unique<Planar3rLumped>(th, Eigen::Vector3d(v.vector("viscous_friction"))),
            "planar3r_lumped"};
  };
  return e;
}

}  // namespace safetwist::model
