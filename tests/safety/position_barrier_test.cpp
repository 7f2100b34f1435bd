// PlanarTipHalfPlaneBarrier: hand values, gradient and curvature against finite differences
// (2-link and 3-link arms), configuration errors; ReferenceConstraintSet validation.

#include "safetwist/safety/position_barrier.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"

#include "support/random.hpp"

namespace safetwist::safety {
namespace {

using Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;

TEST(PlanarTipHalfPlaneBarrier, TwoLinkHandValues) {
  // l = (1, 1), wall x <= 1.5 (n = (1, 0), d = 1.5).
  const PlanarTipHalfPlaneBarrier wall(Vector2d(1, 1), Vector2d(1, 0), 1.5);
  Vector g(2);
  // q = (0, 0): p = (2, 0), h = 1.5 - 2 = -0.5; g_j = sum_{i>=j} l_i sin(theta_i) = 0.
  EXPECT_NEAR(wall.value(Vector2d(0, 0)), -0.5, 1e-15);
  wall.gradient(Vector2d(0, 0), g);
  EXPECT_NEAR(g(0), 0.0, 1e-15);
  EXPECT_NEAR(g(1), 0.0, 1e-15);
  // Along q = (s, 0): h = 1.5 - 2 cos s, h'' = 2 cos s = 2 at s = 0; the formula:
  // c = sum_i l_i theta_i'^2 cos theta_i = 1 + 1 with theta' = (1, 1).
  EXPECT_NEAR(wall.curvature(Vector2d(0, 0), Vector2d(1, 0)), 2.0, 1e-15);
  // q = (pi/2, 0): p = (0, 2), h = 1.5; g = (l1 + l2, l2) = (2, 1) (raising q1 further moves
  // the tip towards -x, away from the wall).
  EXPECT_NEAR(wall.value(Vector2d(kPi / 2, 0)), 1.5, 1e-15);
  wall.gradient(Vector2d(kPi / 2, 0), g);
  EXPECT_NEAR(g(0), 2.0, 1e-15);
  EXPECT_NEAR(g(1), 1.0, 1e-15);
  // There cos theta_i = 0: no curvature along any velocity.
  EXPECT_NEAR(wall.curvature(Vector2d(kPi / 2, 0), Vector2d(0.7, -1.3)), 0.0, 1e-15);
}

TEST(PlanarTipHalfPlaneBarrier, ThreeLinkHandValuesAndScaledNormal) {
  // l = (1, 0.5, 0.25), q = (0, pi/2, pi/2): theta = (0, pi/2, pi), p = (1 - 0.25, 0.5).
  // Table below the tip kept at y <= 1 - 0.1: h = 0.9 - 0.5 = 0.4. The same plane given as
  // n = (0, 2), d = 2, margin 0.2 is the same constraint.
  const Vector lengths = Eigen::Vector3d(1, 0.5, 0.25);
  const Eigen::Vector3d q(0, kPi / 2, kPi / 2);
  const PlanarTipHalfPlaneBarrier plane(lengths, Vector2d(0, 1), 1.0, 0.1);
  const PlanarTipHalfPlaneBarrier scaled(lengths, Vector2d(0, 2), 2.0, 0.2);
  EXPECT_NEAR(plane.tip(q).x(), 0.75, 1e-15);
  EXPECT_NEAR(plane.tip(q).y(), 0.5, 1e-15);
  EXPECT_NEAR(plane.value(q), 0.4, 1e-15);
  EXPECT_NEAR(scaled.value(q), 0.4, 1e-15);
  // g_j = -sum_{i>=j} l_i cos theta_i (n = (0, 1)): terms (-1, 0, 0.25) -> g = (-0.75, 0.25, 0.25).
  Vector g(3);
  plane.gradient(q, g);
  EXPECT_NEAR(g(0), -0.75, 1e-15);
  EXPECT_NEAR(g(1), 0.25, 1e-15);
  EXPECT_NEAR(g(2), 0.25, 1e-15);
  // c = sum_i l_i theta_i'^2 sin theta_i; q' = (0, 1, 0): theta' = (0, 1, 1): 0.5 * 1 + 0.
  EXPECT_NEAR(plane.curvature(q, Eigen::Vector3d(0, 1, 0)), 0.5, 1e-15);
}

// Gradient by central differences (tolerance ~ sqrt(eps) scale) and curvature as the second
// difference of h(q + s q') at s = 0, on random configurations of 2- and 3-link arms.
TEST(PlanarTipHalfPlaneBarrier, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(11);
  for (int n = 2; n <= 3; ++n) {
    for (int trial = 0; trial < 50; ++trial) {
      const Vector lengths = testing::uniform(rng, n, 0.2, 1.5);
      const Vector2d normal = testing::uniform(rng, 2, -1.0, 1.0);
      const PlanarTipHalfPlaneBarrier barrier(lengths, normal, testing::uniform(rng, -1, 1),
                                              testing::uniform(rng, 0, 0.1));
      const Vector q = testing::uniform(rng, n, -kPi, kPi);
      const Vector v = testing::uniform(rng, n, -3.0, 3.0);
      Vector g(n);
      barrier.gradient(q, g);
      const double step = 1e-6;
      for (int j = 0; j < n; ++j) {
        Vector plus = q, minus = q;
        plus(j) += step;
        minus(j) -= step;
        const double fd = (barrier.value(plus) - barrier.value(minus)) / (2 * step);
        EXPECT_NEAR(g(j), fd, 1e-8) << "n " << n << " trial " << trial << " joint " << j;
      }
      const double s = 1e-4;
      const double second =
          (barrier.value(q + s * v) - 2 * barrier.value(q) + barrier.value(q - s * v)) / (s * s);
      EXPECT_NEAR(barrier.curvature(q, v), second, 1e-5 * (1 + v.squaredNorm()))
          << "n " << n << " trial " << trial;
    }
  }
}

TEST(PlanarTipHalfPlaneBarrier, RejectsInvalidConfiguration) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(PlanarTipHalfPlaneBarrier(Vector(0), Vector2d(1, 0), 1.0), ConfigError);
  EXPECT_THROW(PlanarTipHalfPlaneBarrier(Vector2d(1, -1), Vector2d(1, 0), 1.0), ConfigError);
  EXPECT_THROW(PlanarTipHalfPlaneBarrier(Vector2d(0, 0), Vector2d(1, 0), 1.0), ConfigError);
  EXPECT_THROW(PlanarTipHalfPlaneBarrier(Vector2d(1, nan), Vector2d(1, 0), 1.0), ConfigError);
  EXPECT_THROW(PlanarTipHalfPlaneBarrier(Vector2d(1, 1), Vector2d(0, 0), 1.0), ConfigError);
  EXPECT_THROW(PlanarTipHalfPlaneBarrier(Vector2d(1, 1), Vector2d(nan, 1), 1.0), ConfigError);
  EXPECT_THROW(PlanarTipHalfPlaneBarrier(Vector2d(1, 1), Vector2d(1, 0), nan), ConfigError);
  EXPECT_THROW(PlanarTipHalfPlaneBarrier(Vector2d(1, 1), Vector2d(1, 0), 1.0, -0.1), ConfigError);
  // The bad link is named 1-based, as in the scenario file's lengths.
  try {
    PlanarTipHalfPlaneBarrier(Vector2d(1, -1), Vector2d(1, 0), 1.0);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("link length 2: expected a finite value >= 0, got -1"),
              std::string::npos)
        << e.what();
  }
}

TEST(PlanarTipHalfPlaneBarrier, CloneIsIndependentCopy) {
  const PlanarTipHalfPlaneBarrier wall(Vector2d(1, 0.5), Vector2d(1, 1), 1.0, 0.05);
  const auto copy = wall.clone();
  const Vector2d q(0.3, -0.4);
  EXPECT_EQ(copy->value(q), wall.value(q));
  EXPECT_EQ(copy->dof(), 2);
}

TEST(ReferenceConstraintSet, ValidatesLimitsAndBarriers) {
  ReferenceConstraintSet set(3);
  EXPECT_EQ(set.positionCount(), 0);
  EXPECT_TRUE(std::isinf(set.velocityLimits()(2)));
  EXPECT_THROW(set.setVelocityLimits(Eigen::Vector2d(1, 1)), ConfigError);
  EXPECT_THROW(set.setVelocityLimits(Eigen::Vector3d(1, 0, 1)), ConfigError);
  EXPECT_THROW(
      set.setAccelerationLimits(Eigen::Vector3d(1, std::numeric_limits<double>::quiet_NaN(), 1)),
      ConfigError);
  EXPECT_THROW(set.addBarrier(PlanarTipHalfPlaneBarrier(Vector2d(1, 1), Vector2d(1, 0), 1)),
               ConfigError);
  EXPECT_THROW(ReferenceConstraintSet(0), ConfigError);
  set.setVelocityLimits(Eigen::Vector3d(1, std::numeric_limits<double>::infinity(), 2));
  set.addBarrier(PlanarTipHalfPlaneBarrier(Eigen::Vector3d(1, 1, 1), Vector2d(1, 0), 1));
  const ReferenceConstraintSet copy = set;  // deep copy of the barriers
  EXPECT_EQ(copy.barrierCount(), 1);
  EXPECT_NE(&copy.barrier(0), &set.barrier(0));
  EXPECT_EQ(copy.velocityLimits(), set.velocityLimits());
}

}  // namespace
}  // namespace safetwist::safety
