#include "safetwist/model/planar_arm.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"

#include "support/random.hpp"

namespace safetwist::model {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81;

using safetwist::testing::uniform;

// A random but physically sensible arm: COMs inside the links, I_i of the order of a rod's
// m l^2 / 12, vertical plane.
PlanarArmParameters randomArm(std::mt19937& rng, int n, bool friction) {
  PlanarArmParameters p;
  p.masses = uniform(rng, n, 0.5, 3.0);
  p.lengths = uniform(rng, n, 0.2, 1.0);
  p.com_distances = p.lengths.cwiseProduct(uniform(rng, n, 0.1, 0.9));
  p.inertias =
      p.masses.cwiseProduct(p.lengths.cwiseAbs2()).cwiseProduct(uniform(rng, n, 0.02, 0.1));
  p.gravity = Eigen::Vector2d(0.0, -kG);
  if (friction) {
    p.viscous_friction = uniform(rng, n, 0.0, 0.5);
    p.coulomb_friction = uniform(rng, n, 0.0, 0.3);
  }
  return p;
}

PlanarArmParameters withoutGravityAndFriction(PlanarArmParameters p) {
  p.gravity.setZero();
  p.viscous_friction.resize(0);
  p.coulomb_friction.resize(0);
  return p;
}

Matrix massAt(DynamicsModel& model, const Vector& q) {
  Matrix mass(model.dof(), model.dof());
  model.massMatrix(q, mass);
  return mass;
}

Vector biasAt(DynamicsModel& model, const Vector& q, const Vector& v) {
  Vector bias(model.dof());
  model.bias(q, v, bias);
  return bias;
}

// dM/dt along v by central differences, h = 1e-5. Error: h^2/6 |d^3 M/ds^3| + eps |M| / h,
// both ~1e-10 |M| |v|; the identities below are therefore checked to 1e-8 |M|max |v|^2
// (measured worst case over these samples: 7e-10), while a wrong velocity term gives O(1)
// relative errors.
Matrix massDerivative(DynamicsModel& model, const Vector& q, const Vector& v) {
  const double h = 1e-5;
  return (massAt(model, q + h * v) - massAt(model, q - h * v)) / (2 * h);
}

constexpr int kSamplesPerDof = 40;

TEST(PlanarArm, MassMatrixSymmetricPositiveDefiniteForOneToSixLinks) {
  std::mt19937 rng(11);
  for (int n = 1; n <= 6; ++n) {
    PlanarArm arm(randomArm(rng, n, true));
    ASSERT_EQ(arm.dof(), n);
    for (int s = 0; s < kSamplesPerDof; ++s) {
      const Matrix mass = massAt(arm, uniform(rng, n, -kPi, kPi));
      EXPECT_EQ((mass - mass.transpose()).cwiseAbs().maxCoeff(), 0.0);
      const Vector eigenvalues = Eigen::SelfAdjointEigenSolver<Matrix>(mass).eigenvalues();
      // Positive by a margin far above rounding (eps * |M| ~ 1e-14): the rotational part
      // alone gives v^T M v >= min_i I_i * min_{|v|=1} sum_i (v_1+..+v_i)^2 > 0.
      EXPECT_GT(eigenvalues[0], 1e-6 * eigenvalues[n - 1]) << "n = " << n;
    }
  }
}

TEST(PlanarArm, KineticEnergyIsHalfVelocityMassVelocity) {
  // kineticEnergy sums m |p_c'|^2 / 2 + I w^2 / 2 from the COM velocities, independently
  // of the Newton-Euler code; a quadratic form that agrees for random v fixes every entry
  // of the symmetric M, including the off-diagonal ones that massMatrix mirrors.
  std::mt19937 rng(12);
  for (int n = 1; n <= 6; ++n) {
    PlanarArm arm(randomArm(rng, n, true));
    for (int s = 0; s < kSamplesPerDof; ++s) {
      const Vector q = uniform(rng, n, -kPi, kPi), v = uniform(rng, n, -2, 2);
      const double energy = arm.kineticEnergy(q, v);
      EXPECT_NEAR(energy, 0.5 * v.dot(massAt(arm, q) * v), 1e-12 * (1 + energy));
    }
  }
}

TEST(PlanarArm, InverseDynamicsIsMassTimesAccelerationPlusBias) {
  std::mt19937 rng(13);
  for (int n = 1; n <= 6; ++n) {
    PlanarArm arm(randomArm(rng, n, true));
    Vector tau(n);
    for (int s = 0; s < kSamplesPerDof; ++s) {
      const Vector q = uniform(rng, n, -kPi, kPi), v = uniform(rng, n, -2, 2),
                   a = uniform(rng, n, -5, 5);
      arm.inverseDynamics(q, v, a, tau);
      const Vector expected = massAt(arm, q) * a + biasAt(arm, q, v);
      // Sums of O(n) terms of size |tau| ~ 1e2: rounding ~1e-13.
      EXPECT_LT((tau - expected).cwiseAbs().maxCoeff(), 1e-12 * (1 + tau.cwiseAbs().maxCoeff()));
    }
  }
}

TEST(PlanarArm, ForwardDynamicsInvertsInverseDynamics) {
  std::mt19937 rng(14);
  for (int n = 1; n <= 6; ++n) {
    PlanarArm arm(randomArm(rng, n, true));
    Vector tau(n), a_back(n);
    for (int s = 0; s < kSamplesPerDof; ++s) {
      const Vector q = uniform(rng, n, -kPi, kPi), v = uniform(rng, n, -2, 2),
                   a = uniform(rng, n, -5, 5);
      arm.inverseDynamics(q, v, a, tau);
      ASSERT_EQ(arm.forwardDynamics(q, v, tau, a_back), Status::kOk);
      // Error ~ eps * cond(M) * |a|; cond(M) stays below ~1e4 for these arms.
      EXPECT_LT((a_back - a).cwiseAbs().maxCoeff(), 1e-9) << "n = " << n;
    }
  }
}

TEST(PlanarArm, VelocityTermsSatisfyEnergyIdentity) {
  // C from Christoffel symbols makes M' - 2C skew, so v^T M' v = 2 v^T C v, and v^T C v
  // only depends on C v = bias(q, v) without gravity and friction.
  std::mt19937 rng(15);
  for (int n = 1; n <= 6; ++n) {
    PlanarArm arm(withoutGravityAndFriction(randomArm(rng, n, false)));
    for (int s = 0; s < kSamplesPerDof; ++s) {
      const Vector q = uniform(rng, n, -kPi, kPi), v = uniform(rng, n, -2, 2);
      const double lhs = v.dot(massDerivative(arm, q, v) * v);
      const double rhs = 2 * v.dot(biasAt(arm, q, v));
      const double scale = massAt(arm, q).cwiseAbs().maxCoeff() * v.squaredNorm();
      EXPECT_NEAR(lhs, rhs, 1e-8 * scale) << "n = " << n;
    }
  }
}

TEST(PlanarArm, VelocityTermsMatchLagrangeEquations) {
  // Lagrange with T = v^T M v / 2: C v = M'[v] v - dT/dq. The energy identity above only
  // sees the component of C v along v; this checks every component. dT/dq by central
  // differences of kineticEnergy (h = 1e-6), same error budget as massDerivative.
  std::mt19937 rng(16);
  for (int n = 1; n <= 6; ++n) {
    PlanarArm arm(withoutGravityAndFriction(randomArm(rng, n, false)));
    for (int s = 0; s < kSamplesPerDof; ++s) {
      const Vector q = uniform(rng, n, -kPi, kPi), v = uniform(rng, n, -2, 2);
      Vector gradient(n);
      for (int k = 0; k < n; ++k) {
        Vector dq = Vector::Zero(n);
        dq[k] = 1e-6;
        gradient[k] = (arm.kineticEnergy(q + dq, v) - arm.kineticEnergy(q - dq, v)) / 2e-6;
      }
      const Vector expected = massDerivative(arm, q, v) * v - gradient;
      const double scale = massAt(arm, q).cwiseAbs().maxCoeff() * v.squaredNorm();
      EXPECT_LT((biasAt(arm, q, v) - expected).cwiseAbs().maxCoeff(), 1e-8 * scale) << "n = " << n;
    }
  }
}

TEST(PlanarArm, GravityIsGradientOfPotentialEnergy) {
  std::mt19937 rng(17);
  for (int n = 1; n <= 6; ++n) {
    PlanarArmParameters p = randomArm(rng, n, true);  // friction must vanish at v = 0
    p.gravity = Eigen::Vector2d(3.0, -kG);            // a tilted gravity, both components
    PlanarArm arm(p);
    const Vector zero = Vector::Zero(n);
    for (int s = 0; s < kSamplesPerDof; ++s) {
      const Vector q = uniform(rng, n, -kPi, kPi);
      Vector gradient(n);
      for (int k = 0; k < n; ++k) {
        Vector dq = Vector::Zero(n);
        dq[k] = 1e-6;
        gradient[k] = (arm.potentialEnergy(q + dq) - arm.potentialEnergy(q - dq)) / 2e-6;
      }
      // |V| <= sum m g l ~ 1e2: rounding eps |V| / h ~ 1e-8, truncation h^2 |V'''| ~ 1e-10
      // (measured worst case 5e-8); a wrong gravity term is off by O(m g l) ~ 1.
      EXPECT_LT((biasAt(arm, q, zero) - gradient).cwiseAbs().maxCoeff(), 1e-6) << "n = " << n;
    }
  }
}

TEST(PlanarArm, PotentialEnergyReference) {
  // V = 0 at q = 0 for gravity (0, -g) (arm along x); pointing up, V = sum_i m_i g y_ci.
  PlanarArmParameters p;
  p.masses = Eigen::Vector2d(2.0, 1.0);
  p.lengths = Eigen::Vector2d(1.0, 0.5);
  p.com_distances = Eigen::Vector2d(0.4, 0.2);
  p.inertias = Eigen::Vector2d(0.1, 0.05);
  p.gravity = Eigen::Vector2d(0.0, -kG);
  PlanarArm arm(p);
  EXPECT_NEAR(arm.potentialEnergy(Eigen::Vector2d::Zero()), 0.0, 1e-15);
  // Pointing straight up: heights 0.4 and 1.0 + 0.2.
  EXPECT_NEAR(arm.potentialEnergy(Eigen::Vector2d(kPi / 2, 0.0)), 2.0 * kG * 0.4 + 1.0 * kG * 1.2,
              1e-12);
}

TEST(PlanarArm, SinglePendulumMatchesHandDerivation) {
  // One link, COM at lc, gravity (0, -g). p_c = lc (cos q, sin q), so
  //   T = (I + m lc^2) q'^2 / 2,  V = m g lc sin q,
  //   tau = d/dt dT/dq' - dT/dq + dV/dq + F = (I + m lc^2) q'' + m g lc cos q + F(q'),
  // with no velocity term (C = 0 for one joint).
  const double m = 1.3, l = 0.8, lc = 0.35, inertia = 0.07, fv = 0.2, fc = 0.15;
  PlanarArmParameters p;
  p.masses = Vector::Constant(1, m);
  p.lengths = Vector::Constant(1, l);
  p.com_distances = Vector::Constant(1, lc);
  p.inertias = Vector::Constant(1, inertia);
  p.gravity = Eigen::Vector2d(0.0, -kG);
  p.viscous_friction = Vector::Constant(1, fv);
  p.coulomb_friction = Vector::Constant(1, fc);
  PlanarArm arm(p);
  std::mt19937 rng(18);
  Vector tau(1);
  for (int s = 0; s < 50; ++s) {
    const Vector q = uniform(rng, 1, -kPi, kPi), v = uniform(rng, 1, -3, 3),
                 a = uniform(rng, 1, -10, 10);
    arm.inverseDynamics(q, v, a, tau);
    const double expected =
        (inertia + m * lc * lc) * a[0] + m * kG * lc * std::cos(q[0]) + fv * v[0] + fc * sgn(v[0]);
    EXPECT_NEAR(tau[0], expected, 1e-13);
  }
  // sgn(0) = 0: no Coulomb torque at rest.
  const Vector q = Vector::Constant(1, 0.4), zero = Vector::Zero(1);
  EXPECT_NEAR(biasAt(arm, q, zero)[0], m * kG * lc * std::cos(0.4), 1e-14);
}

TEST(PlanarArm, TwoLinkMatchesHandDerivation) {
  // Standard two-link result (e.g. Spong, Robot Modeling and Control, 7.4.2) with relative
  // angles: p_c1 = lc1 e(q1), p_c2 = l1 e(q1) + lc2 e(q1+q2), so
  //   M11 = I1 + I2 + m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 c2)
  //   M12 = I2 + m2 (lc2^2 + l1 lc2 c2),     M22 = I2 + m2 lc2^2
  //   C v = (-h (2 v1 v2 + v2^2), h v1^2) with h = m2 l1 lc2 s2
  //   G = ((m1 lc1 + m2 l1) g c1 + m2 lc2 g c12, m2 lc2 g c12)   for gravity (0, -g).
  const double m1 = 2.0, m2 = 1.2, l1 = 0.9, l2 = 0.7, lc1 = 0.45, lc2 = 0.3;
  const double i1 = 0.15, i2 = 0.06;
  PlanarArmParameters p;
  p.masses = Eigen::Vector2d(m1, m2);
  p.lengths = Eigen::Vector2d(l1, l2);
  p.com_distances = Eigen::Vector2d(lc1, lc2);
  p.inertias = Eigen::Vector2d(i1, i2);
  p.gravity = Eigen::Vector2d(0.0, -kG);
  PlanarArm arm(p);
  std::mt19937 rng(19);
  for (int s = 0; s < 50; ++s) {
    const Vector q = uniform(rng, 2, -kPi, kPi), v = uniform(rng, 2, -3, 3);
    const double c1 = std::cos(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double c12 = std::cos(q[0] + q[1]);
    Matrix expected_mass(2, 2);
    expected_mass(0, 0) = i1 + i2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2);
    expected_mass(0, 1) = expected_mass(1, 0) = i2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
    expected_mass(1, 1) = i2 + m2 * lc2 * lc2;
    EXPECT_LT((massAt(arm, q) - expected_mass).cwiseAbs().maxCoeff(), 1e-14);
    const double h = m2 * l1 * lc2 * s2;
    const Eigen::Vector2d expected_bias(
        -h * (2 * v[0] * v[1] + v[1] * v[1]) + (m1 * lc1 + m2 * l1) * kG * c1 + m2 * lc2 * kG * c12,
        h * v[0] * v[0] + m2 * lc2 * kG * c12);
    EXPECT_LT((biasAt(arm, q, v) - Vector(expected_bias)).cwiseAbs().maxCoeff(), 1e-13);
    const Eigen::Vector2d tip = arm.endEffectorPosition(q);
    EXPECT_NEAR(tip.x(), l1 * c1 + l2 * c12, 1e-15);
    EXPECT_NEAR(tip.y(), l1 * std::sin(q[0]) + l2 * std::sin(q[0] + q[1]), 1e-15);
  }
}

TEST(PlanarArm, HorizontalPlaneHasNoGravityTorque) {
  std::mt19937 rng(20);
  PlanarArmParameters p = randomArm(rng, 4, false);
  p.gravity.setZero();
  PlanarArm arm(p);
  const Vector zero = Vector::Zero(4);
  for (int s = 0; s < 20; ++s) {
    const Vector q = uniform(rng, 4, -kPi, kPi);
    EXPECT_EQ(biasAt(arm, q, zero), zero);
    EXPECT_EQ(arm.potentialEnergy(q), 0.0);
  }
}

TEST(PlanarArm, FrictionPerJoint) {
  std::mt19937 rng(21);
  PlanarArmParameters p = randomArm(rng, 3, false);
  PlanarArm plain(p);
  p.viscous_friction = Eigen::Vector3d(0.1, 0.2, 0.3);
  p.coulomb_friction = Eigen::Vector3d(1.0, 2.0, 3.0);
  PlanarArm rough(p);
  const Vector q = Eigen::Vector3d(0.2, -0.3, 0.4);
  const Vector v = Eigen::Vector3d(-2.0, 0.0, 0.5);  // joint 2 at rest: sgn(0) = 0
  const Vector difference = biasAt(rough, q, v) - biasAt(plain, q, v);
  EXPECT_LT(
      (difference - Vector(Eigen::Vector3d(-0.2 - 1.0, 0.0, 0.15 + 3.0))).cwiseAbs().maxCoeff(),
      1e-13);
}

TEST(PlanarArm, WithScaledInertiaScalesMassAndGravityButNotFriction) {
  std::mt19937 rng(22);
  PlanarArmParameters p = randomArm(rng, 3, true);
  PlanarArm arm(p);
  PlanarArm scaled = arm.withScaledInertia(0.6);
  EXPECT_EQ(scaled.armParameters().masses, 0.6 * p.masses);
  EXPECT_EQ(scaled.armParameters().inertias, 0.6 * p.inertias);
  EXPECT_EQ(scaled.armParameters().lengths, p.lengths);
  EXPECT_EQ(scaled.armParameters().viscous_friction, p.viscous_friction);
  const Vector q = uniform(rng, 3, -kPi, kPi), v = uniform(rng, 3, -2, 2);
  EXPECT_LT((massAt(scaled, q) - 0.6 * massAt(arm, q)).cwiseAbs().maxCoeff(), 1e-13);
  // Without friction, C v + G scales by k.
  PlanarArm smooth(withoutGravityAndFriction(p));
  PlanarArm smooth_scaled = smooth.withScaledInertia(0.6);
  EXPECT_LT((biasAt(smooth_scaled, q, v) - 0.6 * biasAt(smooth, q, v)).cwiseAbs().maxCoeff(),
            1e-13);
  EXPECT_THROW(arm.withScaledInertia(0.0), ConfigError);
  EXPECT_THROW(arm.withScaledInertia(INFINITY), ConfigError);
}

TEST(PlanarArm, CloneGivesIdenticalOutputs) {
  std::mt19937 rng(23);
  PlanarArm arm(randomArm(rng, 4, true));
  std::unique_ptr<DynamicsModel> copy = arm.clone();
  EXPECT_EQ(copy->name(), "planar_arm");
  Vector t1(4), t2(4), a1(4), a2(4);
  for (int s = 0; s < 20; ++s) {
    const Vector q = uniform(rng, 4, -kPi, kPi), v = uniform(rng, 4, -2, 2),
                 a = uniform(rng, 4, -5, 5);
    arm.inverseDynamics(q, v, a, t1);
    copy->inverseDynamics(q, v, a, t2);
    EXPECT_EQ(t1, t2);
    EXPECT_EQ(massAt(arm, q), massAt(*copy, q));
    EXPECT_EQ(biasAt(arm, q, v), biasAt(*copy, q, v));
    arm.forwardDynamics(q, v, t1, a1);
    copy->forwardDynamics(q, v, t1, a2);
    EXPECT_EQ(a1, a2);
  }
}

PlanarArmParameters validThreeLink() {
  PlanarArmParameters p;
  p.masses = Eigen::Vector3d(1.0, 1.0, 1.0);
  p.lengths = Eigen::Vector3d(0.5, 0.5, 0.5);
  p.com_distances = Eigen::Vector3d(0.25, 0.25, 0.25);
  p.inertias = Eigen::Vector3d(0.02, 0.02, 0.02);
  p.gravity = Eigen::Vector2d(0.0, -kG);
  return p;
}

void expectConfigError(const PlanarArmParameters& p, const std::string& fragment) {
  try {
    PlanarArm arm(p);
    ADD_FAILURE() << "expected ConfigError containing '" << fragment << "'";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(PlanarArm, ConstructorRejectsInvalidParameters) {
  EXPECT_NO_THROW(PlanarArm{validThreeLink()});
  PlanarArmParameters p = validThreeLink();
  p.masses = Eigen::Vector2d(1.0, 1.0);
  expectConfigError(p, "planar_arm.lengths: expected 2 values (one per link), got 3");
  p = validThreeLink();
  p.masses.resize(0);
  expectConfigError(p, "planar_arm.masses: expected at least one link");
  p = validThreeLink();
  p.com_distances = Eigen::Vector2d(0.1, 0.1);
  expectConfigError(p, "planar_arm.com_distances: expected 3 values (one per link), got 2");
  p = validThreeLink();
  p.inertias = Eigen::Vector4d(1, 1, 1, 1);
  expectConfigError(p, "planar_arm.inertias: expected 3 values (one per link), got 4");
  p = validThreeLink();
  p.masses[1] = -1.0;
  expectConfigError(p, "planar_arm.masses[2]: expected a finite value > 0, got -1");
  p = validThreeLink();
  p.masses[0] = 0.0;
  expectConfigError(p, "planar_arm.masses[1]: expected a finite value > 0, got 0");
  p = validThreeLink();
  p.lengths[2] = 0.0;
  expectConfigError(p, "planar_arm.lengths[3]:");
  p = validThreeLink();
  p.com_distances[0] = NAN;
  expectConfigError(p, "planar_arm.com_distances[1]:");
  p = validThreeLink();
  p.inertias[1] = 0.0;
  expectConfigError(p, "planar_arm.inertias[2]:");
  p = validThreeLink();
  p.gravity.x() = INFINITY;
  expectConfigError(p, "planar_arm.gravity");
  p = validThreeLink();
  p.viscous_friction = Eigen::Vector2d(0.1, 0.1);
  expectConfigError(p, "planar_arm.viscous_friction: expected 3 values (one per link), got 2");
  p = validThreeLink();
  p.coulomb_friction = Eigen::Vector3d(0.1, -0.1, 0.1);
  expectConfigError(p, "planar_arm.coulomb_friction[2]: expected a finite value >= 0");
  // A counterweighted link (COM behind the joint) is allowed.
  p = validThreeLink();
  p.com_distances[0] = -0.1;
  EXPECT_NO_THROW(PlanarArm{p});
}

TEST(PlanarArm, EmptyFrictionMeansZero) {
  PlanarArm arm(validThreeLink());
  EXPECT_EQ(arm.armParameters().viscous_friction, Vector::Zero(3));
  EXPECT_EQ(arm.armParameters().coulomb_friction, Vector::Zero(3));
}

}  // namespace
}  // namespace safetwist::model
