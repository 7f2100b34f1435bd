// ReferenceClamp: q_r is the projection (the shaper's, bit for bit), the derivatives pass
// through unchanged, so q_r' is not tangent to an active face where the shaper's is; the
// held-reference fallbacks; both reference stages through the ReferenceStage interface.

#include "safetwist/safety/reference_clamp.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <ostream>
#include <random>

#include <gtest/gtest.h>

#include "safetwist/safety/reference_shaper.hpp"

#include "safety/safety_test_support.hpp"
#include "support/random.hpp"

namespace safetwist::safety {
namespace {

using testing::paperConstraints;

using Eigen::Vector3d;

TEST(ReferenceClamp, PositionIsTheProjectionAndDerivativesPassThrough) {
  ReferenceClamp clamp(paperConstraints());
  ReferenceShaper shaper(paperConstraints());
  EXPECT_STREQ(clamp.typeName(), "clamp");
  EXPECT_STREQ(shaper.typeName(), "reference_shaping");
  std::mt19937 rng(99);
  int active = 0;
  for (int k = 0; k < 500; ++k) {
    const Vector qd = testing::uniform(rng, 3, -3.0, 3.0);
    const Vector qd_dot = testing::uniform(rng, 3, -1.0, 1.0);
    const Vector qd_ddot = testing::uniform(rng, 3, -1.0, 1.0);
    Vector qr(3), qr_dot(3), qr_ddot(3), sr(3), sr_dot(3), sr_ddot(3);
    ASSERT_EQ(clamp.shape(qd, qd_dot, qd_ddot, qr, qr_dot, qr_ddot), Status::kOk);
    ASSERT_EQ(shaper.shape(qd, qd_dot, qd_ddot, sr, sr_dot, sr_ddot), Status::kOk);
    EXPECT_EQ(qr, sr);  // the same projection
    EXPECT_EQ(qr_dot, qd_dot);
    EXPECT_EQ(qr_ddot, qd_ddot);
    EXPECT_EQ(clamp.activeCount(), shaper.activeCount());
    if (clamp.activeCount() > 0) ++active;
  }
  EXPECT_GT(active, 100);
}

TEST(ReferenceClamp, VelocityIsNotTangentWhileActiveUnlikeTheShaper) {
  // q_d = (2, 2, 2) is outside S (sum 6 > 2.9); constraint 0 (w = (1,1,1)) is active. With
  // q_d' = (1, 0, 0): the clamp gives w^T q_r' = 1 (pointing out of S); the shaper gives
  // P q_d' = (2/3, -1/3, -1/3), w^T q_r' = 0.
  ReferenceClamp clamp(paperConstraints());
  ReferenceShaper shaper(paperConstraints());
  const Vector qd = Vector3d(2, 2, 2), qd_dot = Vector3d(1, 0, 0), qd_ddot = Vector3d(0, 0, 1);
  Vector qr(3), qr_dot(3), qr_ddot(3);
  ASSERT_EQ(clamp.shape(qd, qd_dot, qd_ddot, qr, qr_dot, qr_ddot), Status::kOk);
  ASSERT_EQ(clamp.activeCount(), 1);
  const Vector w = Vector3d(1, 1, 1);
  EXPECT_NEAR(w.dot(qr), 2.9, 1e-12);  // on the face
  EXPECT_EQ(w.dot(qr_dot), 1.0);
  EXPECT_EQ(w.dot(qr_ddot), 1.0);
  ASSERT_EQ(shaper.shape(qd, qd_dot, qd_ddot, qr, qr_dot, qr_ddot), Status::kOk);
  EXPECT_NEAR(w.dot(qr_dot), 0.0, 1e-15);
  EXPECT_NEAR(w.dot(qr_ddot), 0.0, 1e-15);
}

TEST(ReferenceClamp, FallbacksHoldTheReferenceAndOutputsMayAliasInputs) {
  ReferenceClamp clamp(paperConstraints());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Vector qr(3), qr_dot(3), qr_ddot(3);
  // A first good call sets the held reference to q_r = (2.9/3, 2.9/3, 2.9/3).
  ASSERT_EQ(
      clamp.shape(Vector3d(2, 2, 2), Vector3d(1, 1, 1), Vector3d(1, 1, 1), qr, qr_dot, qr_ddot),
      Status::kOk);
  const Vector held = qr;
  EXPECT_EQ(clamp.projection().heldReference(), held);
  for (int which = 0; which < 3; ++which) {
    Vector in[3] = {Vector3d(0.1, 0.2, 0.3), Vector3d(1, 2, 3), Vector3d(4, 5, 6)};
    in[which](1) = nan;
    ASSERT_EQ(clamp.shape(in[0], in[1], in[2], qr, qr_dot, qr_ddot), Status::kNonFiniteInput);
    EXPECT_EQ(qr, held);
    EXPECT_EQ(qr_dot, Vector::Zero(3));
    EXPECT_EQ(qr_ddot, Vector::Zero(3));
  }
  Vector short_output(2);
  EXPECT_EQ(clamp.shape(Vector3d(0, 0, 0), Vector3d(0, 0, 0), Vector3d(0, 0, 0), qr, short_output,
                        qr_ddot),
            Status::kSizeMismatch);
  EXPECT_EQ(qr, held);
  EXPECT_EQ(clamp.shape(Vector3d(1e308, 1e308, 1e308), Vector3d(0, 0, 0), Vector3d(0, 0, 0), qr,
                        qr_dot, qr_ddot),
            Status::kNonFiniteOutput);  // w^T q_d overflows
  EXPECT_EQ(qr, held);
  EXPECT_TRUE(qr_dot.allFinite() && qr_ddot.allFinite());

  // In place: outputs are the inputs.
  Vector q = Vector3d(2, 2, 2), q_dot = Vector3d(1, 0, 0), q_ddot = Vector3d(0, 1, 0);
  ASSERT_EQ(clamp.shape(q, q_dot, q_ddot, q, q_dot, q_ddot), Status::kOk);
  EXPECT_EQ(q, held);
  EXPECT_EQ(q_dot, Vector3d(1, 0, 0));
  EXPECT_EQ(q_ddot, Vector3d(0, 1, 0));
}

TEST(ReferenceStages, BothWorkThroughTheInterfaceAndClone) {
  std::unique_ptr<ReferenceStage> stages[2] = {
      std::make_unique<ReferenceShaper>(paperConstraints()),
      std::make_unique<ReferenceClamp>(paperConstraints())};
  for (const auto& stage : stages) {
    const std::unique_ptr<ReferenceStage> copy = stage->clone();
    EXPECT_STREQ(copy->typeName(), stage->typeName());
    EXPECT_EQ(copy->dof(), 3);
    Vector a(3), a_dot(3), a_ddot(3), b(3), b_dot(3), b_ddot(3);
    const Vector qd = Vector3d(-3, -1, 0), v = Vector3d(0.5, 0.5, 0.5), acc = Vector3d(0, 0, 1);
    ASSERT_EQ(stage->shape(qd, v, acc, a, a_dot, a_ddot), Status::kOk);
    ASSERT_EQ(copy->shape(qd, v, acc, b, b_dot, b_ddot), Status::kOk);
    EXPECT_EQ(a, b);
    EXPECT_EQ(a_dot, b_dot);
    EXPECT_EQ(a_ddot, b_ddot);
    EXPECT_EQ(stage->activeCount(), 1);  // constraint 1: q1 + q2 + q3 >= -2.9
  }
}

}  // namespace
}  // namespace safetwist::safety
