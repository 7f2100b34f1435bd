// The lumped planar 3R model equals a PlanarArm whose physical parameters give the same th.
//
// Derivation of th (relative angles, phi_i = q1 + .. + qi, e(phi) = (cos phi, sin phi)):
//   p_c1 = lc1 e(phi1),  p_c2 = l1 e(phi1) + lc2 e(phi2),
//   p_c3 = l1 e(phi1) + l2 e(phi2) + lc3 e(phi3),
// and with w_i = phi_i' and e(a) . e(b) = cos(a - b):
//   |p_c3'|^2 = l1^2 w1^2 + l2^2 w2^2 + lc3^2 w3^2 + 2 l1 l2 c2 w1 w2 + 2 l2 lc3 c3 w2 w3
//               + 2 l1 lc3 c23 w1 w3,
//   |p_c2'|^2 = l1^2 w1^2 + lc2^2 w2^2 + 2 l1 lc2 c2 w1 w2,   |p_c1'|^2 = lc1^2 w1^2.
// T = sum_i (m_i |p_ci'|^2 + I_i w_i^2) / 2 with w1 = v1, w2 = v1 + v2, w3 = v1 + v2 + v3.
// Reading off M33 = dT^2/dv3^2 = I3 + m3 lc3^2 = th3, M23 = th3 + m3 l2 lc3 c3, M13 = th3 +
// m3 l2 lc3 c3 + m3 l1 lc3 c23, M22 = I2 + I3 + m2 lc2^2 + m3 (l2^2 + lc3^2) + 2 m3 l2 lc3 c3,
// etc., and matching the lumped form gives
//   th1 = I1 + I2 + I3 + m1 lc1^2 + m2 (l1^2 + lc2^2) + m3 (l1^2 + l2^2 + lc3^2)
//   th2 = I2 + I3 + m2 lc2^2 + m3 (l2^2 + lc3^2),   th3 = I3 + m3 lc3^2
//   th4 = m2 l1 lc2 + m3 l1 l2,   th5 = m3 l2 lc3,   th6 = m3 l1 lc3.
// The tests check this numerically both ways: random physical parameters -> th, and the
// paper's th -> physical parameters (planarArmFromLumped) -> same M and bias.

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/model/planar_arm.hpp"

#include "support/random.hpp"

namespace safetwist::model {
namespace {

using safetwist::testing::uniform;

double maxAbs(const Matrix& x) { return x.cwiseAbs().maxCoeff(); }

// Compares M and bias of the two models over random states, relative to 1e-12: both are
// sums of a few O(1) products, so they agree to ~10 eps unless a formula differs.
void expectSameDynamics(DynamicsModel& lumped, DynamicsModel& arm, std::mt19937& rng) {
  Matrix m_lumped(3, 3), m_arm(3, 3);
  Vector b_lumped(3), b_arm(3), t_lumped(3), t_arm(3);
  for (int s = 0; s < 200; ++s) {
    const Vector q = uniform(rng, 3, -std::numbers::pi, std::numbers::pi);
    const Vector v = uniform(rng, 3, -3, 3), a = uniform(rng, 3, -10, 10);
    lumped.massMatrix(q, m_lumped);
    arm.massMatrix(q, m_arm);
    EXPECT_LE(maxAbs(m_lumped - m_arm), 1e-12 * maxAbs(m_lumped));
    lumped.bias(q, v, b_lumped);
    arm.bias(q, v, b_arm);
    EXPECT_LE(maxAbs(b_lumped - b_arm), 1e-12 * std::max(1e-3, maxAbs(b_lumped)));
    lumped.inverseDynamics(q, v, a, t_lumped);
    arm.inverseDynamics(q, v, a, t_arm);
    EXPECT_LE(maxAbs(t_lumped - t_arm), 1e-12 * maxAbs(t_lumped));
  }
}

TEST(LumpedEquivalence, RandomPhysicalArmMatchesItsLumpedParameters) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 5; ++trial) {
    PlanarArmParameters p;
    p.masses = uniform(rng, 3, 0.5, 3.0);
    p.lengths = uniform(rng, 3, 0.2, 1.0);
    p.com_distances = p.lengths.cwiseProduct(uniform(rng, 3, 0.1, 0.9));
    p.inertias = uniform(rng, 3, 0.01, 0.2);
    p.viscous_friction = uniform(rng, 3, 0.0, 0.1);
    PlanarArm arm(p);
    Planar3rLumped lumped(lumpedFromPlanarArm(p), Eigen::Vector3d(p.viscous_friction));
    expectSameDynamics(lumped, arm, rng);
  }
}

TEST(LumpedEquivalence, PaperArmFromLumpedParameters) {
  const auto& theta = Planar3rLumped::kPaperTheta;
  const Eigen::Vector3d friction = Planar3rLumped::paperViscousFriction();
  const PlanarArmParameters p = planarArmFromLumped(theta, friction);

  // Every physical parameter is positive (a realisable arm), gravity off, same friction.
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(p.masses[i], 0.0);
    EXPECT_GT(p.lengths[i], 0.0);
    EXPECT_GT(p.com_distances[i], 0.0);
    EXPECT_GT(p.inertias[i], 0.0);
  }
  EXPECT_EQ(p.gravity, Eigen::Vector2d::Zero());
  EXPECT_EQ(Eigen::Vector3d(p.viscous_friction), friction);
  // The free choice l1 / l2 = th6 / th5 and the default masses.
  EXPECT_NEAR(p.lengths[0] / p.lengths[1], theta[5] / theta[4], 1e-15);
  EXPECT_EQ(Eigen::Vector3d(p.masses), LumpedToPhysicalChoices{}.masses);

  // Round trip: the forward map gives back th.
  const std::array<double, 6> back = lumpedFromPlanarArm(p);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(back[i], theta[i], 1e-15) << "th" << i + 1;

  Planar3rLumped lumped(theta, friction);
  PlanarArm arm(p);
  std::mt19937 rng(32);
  expectSameDynamics(lumped, arm, rng);
}

TEST(LumpedEquivalence, OtherChoicesGiveTheSameDynamics) {
  LumpedToPhysicalChoices choices;
  choices.masses = Eigen::Vector3d(3.0, 1.5, 0.8);
  choices.length2 = 0.25;
  choices.com_fraction1 = 0.3;
  const PlanarArmParameters p = planarArmFromLumped(
      Planar3rLumped::kPaperTheta, Planar3rLumped::paperViscousFriction(), choices);
  PlanarArm arm(p);
  Planar3rLumped lumped = Planar3rLumped::paper();
  std::mt19937 rng(33);
  expectSameDynamics(lumped, arm, rng);
}

TEST(LumpedEquivalence, ScalingCommutesWithTheConversion) {
  // withScaledInertia on either side describes the same scaled arm.
  const PlanarArmParameters p =
      planarArmFromLumped(Planar3rLumped::kPaperTheta, Planar3rLumped::paperViscousFriction());
  PlanarArm arm = PlanarArm(p).withScaledInertia(1.3);
  Planar3rLumped lumped = Planar3rLumped::paper().withScaledInertia(1.3);
  std::mt19937 rng(34);
  expectSameDynamics(lumped, arm, rng);
}

TEST(LumpedEquivalence, ImpossibleChoicesAreRejected) {
  const auto& theta = Planar3rLumped::kPaperTheta;
  const Eigen::Vector3d friction = Planar3rLumped::paperViscousFriction();
  LumpedToPhysicalChoices choices;
  // m3 so small that lc3 = th5 / (m3 l2) is huge and I3 = th3 - m3 lc3^2 < 0.
  choices.masses[2] = 0.001;
  EXPECT_THROW(planarArmFromLumped(theta, friction, choices), ConfigError);
  // m3 l1 l2 > th4 makes lc2 negative.
  choices = {};
  choices.masses[2] = 5.0;
  EXPECT_THROW(planarArmFromLumped(theta, friction, choices), ConfigError);
  choices = {};
  choices.length2 = -1.0;
  EXPECT_THROW(planarArmFromLumped(theta, friction, choices), ConfigError);
  auto bad_theta = theta;
  bad_theta[4] = 0.0;
  EXPECT_THROW(planarArmFromLumped(bad_theta, friction), ConfigError);
  PlanarArmParameters two_links;
  two_links.masses = Eigen::Vector2d(1, 1);
  EXPECT_THROW(lumpedFromPlanarArm(two_links), ConfigError);
}

}  // namespace
}  // namespace safetwist::model
