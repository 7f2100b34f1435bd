// ReferenceShaper: the paper's case derived by hand, dependent active constraints,
// non-finite input, and the derivatives of eq. (32) against finite differences.

#include "safetwist/safety/reference_shaper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <vector>

#include <gtest/gtest.h>

namespace safetwist {
// Readable Status values in gtest failure messages.
inline void PrintTo(Status status, std::ostream* os) { *os << toString(status); }
}  // namespace safetwist

namespace safetwist::safety {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// The paper's constraint -3 <= q1 + q2 + q3 <= 3 tightened by delta = 0.1 (method.md 6):
//   0: w = [1,1,1],    b = -3, delta = 0.1   ->  S: q1 + q2 + q3 <= 2.9
//   1: w = [-1,-1,-1], b = -3, delta = 0.1   ->  S: q1 + q2 + q3 >= -2.9
LinearConstraintSet paperConstraints() {
  return LinearConstraintSet(3,
                             {{Vector3d(1, 1, 1), -3.0, 0.1}, {Vector3d(-1, -1, -1), -3.0, 0.1}});
}

std::vector<int> sortedActive(const ReferenceShaper& shaper) {
  std::vector<int> active(shaper.activeIndices().begin(), shaper.activeIndices().end());
  std::sort(active.begin(), active.end());
  return active;
}

bool isAllFinite(const Vector& v) { return v.allFinite(); }

TEST(ReferenceShaperPaperCase, UpperBoundProjectionDerivedByHand) {
  ReferenceShaper shaper(paperConstraints());
  // q_d = [2,2,2]: s_0 = 6 - 3 + 0.1 = 3.1 > 0, s_1 = -6 - 3 + 0.1 < 0. Projection onto
  // w^T q = 2.9: q_r = q_d - (w^T q_d - 2.9) / (w^T w) w = q_d - (6 - 2.9)/3 [1,1,1];
  // lambda_0 = 3.1 / 3.
  const Vector qd = Vector3d(2, 2, 2);
  // P = I - w w^T / 3. q_d' = [1,0,0]: P q_d' = [1,0,0] - (1/3)[1,1,1] = [2/3,-1/3,-1/3].
  // q_d'' = [1,2,3]: w^T q_d'' = 6, P q_d'' = [1,2,3] - 2 [1,1,1] = [-1,0,1].
  const Vector qd_dot = Vector3d(1, 0, 0);
  const Vector qd_ddot = Vector3d(1, 2, 3);
  Vector qr(3), qr_dot(3), qr_ddot(3);
  ASSERT_EQ(shaper.shape(qd, qd_dot, qd_ddot, qr, qr_dot, qr_ddot), Status::kOk);

  const double step = (6.0 - 2.9) / 3.0;
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(qr(j), 2.0 - step, 1e-15);
  EXPECT_NEAR(qr.sum(), 2.9, 1e-12);  // on the boundary: w^T q_r = -(b + delta)
  EXPECT_NEAR(qr_dot(0), 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(qr_dot(1), -1.0 / 3.0, 1e-15);
  EXPECT_NEAR(qr_dot(2), -1.0 / 3.0, 1e-15);
  EXPECT_NEAR(qr_ddot(0), -1.0, 1e-15);
  EXPECT_NEAR(qr_ddot(1), 0.0, 1e-15);
  EXPECT_NEAR(qr_ddot(2), 1.0, 1e-15);
  ASSERT_EQ(shaper.activeCount(), 1);
  EXPECT_EQ(shaper.activeIndices()[0], 0);
  EXPECT_NEAR(shaper.multiplier(0), 3.1 / 3.0, 1e-15);
  EXPECT_EQ(shaper.multiplier(1), 0.0);
  EXPECT_EQ(shaper.multiplier(7), 0.0);  // out of range
}

TEST(ReferenceShaperPaperCase, LowerBoundAndAsymmetricDesired) {
  ReferenceShaper shaper(paperConstraints());
  Vector qr(3);
  // q_d = [-2,-2,-2]: s_1 = 6 - 3 + 0.1 = 3.1; q_r = q_d + 3.1/3 [1,1,1], sum = -2.9.
  ASSERT_EQ(shaper.project(Vector3d(-2, -2, -2), qr), Status::kOk);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(qr(j), -2.0 + 3.1 / 3.0, 1e-15);
  EXPECT_NEAR(qr.sum(), -2.9, 1e-12);
  ASSERT_EQ(shaper.activeCount(), 1);
  EXPECT_EQ(shaper.activeIndices()[0], 1);
  EXPECT_NEAR(shaper.multiplier(1), 3.1 / 3.0, 1e-15);

  // q_d = [3,0,1]: sum 4, s_0 = 1.1; q_r = q_d - 1.1/3 [1,1,1].
  ASSERT_EQ(shaper.project(Vector3d(3, 0, 1), qr), Status::kOk);
  EXPECT_NEAR(qr(0), 3.0 - 1.1 / 3.0, 1e-15);
  EXPECT_NEAR(qr(1), 0.0 - 1.1 / 3.0, 1e-15);
  EXPECT_NEAR(qr(2), 1.0 - 1.1 / 3.0, 1e-15);
  EXPECT_NEAR(qr.sum(), 2.9, 1e-12);
}

TEST(ReferenceShaperPaperCase, InsideIsUnchangedBitForBit) {
  ReferenceShaper shaper(paperConstraints());
  const Vector qd = Vector3d(0.5, -1.0, 2.0);  // sum 1.5, inside S
  const Vector qd_dot = Vector3d(0.1, 0.2, -0.3);
  const Vector qd_ddot = Vector3d(-4.0, 5.0, 6.0);
  Vector qr(3), qr_dot(3), qr_ddot(3);
  ASSERT_EQ(shaper.shape(qd, qd_dot, qd_ddot, qr, qr_dot, qr_ddot), Status::kOk);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(qr(j), qd(j));
    EXPECT_EQ(qr_dot(j), qd_dot(j));
    EXPECT_EQ(qr_ddot(j), qd_ddot(j));
  }
  EXPECT_EQ(shaper.activeCount(), 0);
  EXPECT_EQ(shaper.multiplier(0), 0.0);

  // Exactly on the boundary of S (sum = 2.9 up to rounding of the data) also counts as inside.
  const Vector on_boundary = Vector3d(1.0, 1.0, 0.9);
  ASSERT_EQ(shaper.project(on_boundary, qr), Status::kOk);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(qr(j), on_boundary(j));
}

TEST(ReferenceShaperPaperCase, OutputsMayAliasInputs) {
  ReferenceShaper shaper(paperConstraints());
  Vector q = Vector3d(2, 2, 2), v = Vector3d(1, 0, 0), a = Vector3d(1, 2, 3);
  ASSERT_EQ(shaper.shape(q, v, a, q, v, a), Status::kOk);
  EXPECT_NEAR(q.sum(), 2.9, 1e-12);
  EXPECT_NEAR(v(0), 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(a(2), 1.0, 1e-15);
}

TEST(ReferenceShaperZeroConstraints, ReturnsDesiredUnchanged) {
  ReferenceShaper shaper(LinearConstraintSet(4, {}));
  const Vector qd = Eigen::Vector4d(1e3, -2.0, 3.0, 0.0);
  const Vector qd_dot = Eigen::Vector4d(1, 2, 3, 4);
  Vector qr(4), qr_dot(4), qr_ddot(4);
  ASSERT_EQ(shaper.shape(qd, qd_dot, qd_dot, qr, qr_dot, qr_ddot), Status::kOk);
  EXPECT_EQ(qr, qd);
  EXPECT_EQ(qr_dot, qd_dot);
  EXPECT_EQ(qr_ddot, qd_dot);
  EXPECT_EQ(shaper.activeCount(), 0);
}

// --- dependent active constraints ---------------------------------------------------

TEST(ReferenceShaperDependent, DuplicateAndScaledDuplicateGiveThePaperPoint) {
  const Vector3d w(1, 1, 1);
  // 0 and 1 identical, 2 = 2.5 x constraint 0 (same half-space), 3 the lower bound.
  ReferenceShaper shaper(LinearConstraintSet(
      3, {{w, -3.0, 0.1}, {w, -3.0, 0.1}, {2.5 * w, -7.5, 0.25}, {-w, -3.0, 0.1}}));
  const Vector qd = Vector3d(2, 2, 2), qd_dot = Vector3d(1, 0, 0), qd_ddot = Vector3d(1, 2, 3);
  Vector qr(3), qr_dot(3), qr_ddot(3);
  ASSERT_EQ(shaper.shape(qd, qd_dot, qd_ddot, qr, qr_dot, qr_ddot), Status::kOk);
  ASSERT_TRUE(isAllFinite(qr) && isAllFinite(qr_dot) && isAllFinite(qr_ddot));
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(qr(j), 2.0 - 3.1 / 3.0, 1e-14);
  EXPECT_NEAR(qr_dot(0), 2.0 / 3.0, 1e-14);
  EXPECT_NEAR(qr_ddot(0), -1.0, 1e-14);
  // The three parallel constraints are all tight (A = {0,1,2}), one of them carries the
  // multiplier; the multipliers still reproduce q_d - q_r = sum_i lambda_i w_i.
  EXPECT_EQ(sortedActive(shaper), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(shaper.projector().workingSetSize(), 1);
  const double weighted = shaper.multiplier(0) + shaper.multiplier(1) + 2.5 * shaper.multiplier(2);
  EXPECT_NEAR(weighted, 3.1 / 3.0, 1e-14);
  EXPECT_EQ(shaper.multiplier(3), 0.0);
}

TEST(ReferenceShaperDependent, ThreeConstraintsThroughOnePointInThePlane) {
  // q1 <= 1, q2 <= 1, q1 + q2 <= 2: all three boundaries pass through (1,1); the third
  // normal is the sum of the first two.
  ReferenceShaper shaper(LinearConstraintSet(
      2, {{Vector2d(1, 0), -1.0, 0.0}, {Vector2d(0, 1), -1.0, 0.0}, {Vector2d(1, 1), -2.0, 0.0}}));
  Vector qr(2), qr_dot(2), qr_ddot(2);
  // The normal cone at (1,1) is the positive quadrant, so every q_d >= (1,1) maps to (1,1).
  for (const Vector2d& qd : {Vector2d(3, 3), Vector2d(3, 2), Vector2d(1.5, 7), Vector2d(2, 2)}) {
    ASSERT_EQ(shaper.shape(qd, Vector2d(1, -2), Vector2d(3, 4), qr, qr_dot, qr_ddot), Status::kOk);
    ASSERT_TRUE(isAllFinite(qr) && isAllFinite(qr_dot) && isAllFinite(qr_ddot));
    EXPECT_NEAR(qr(0), 1.0, 1e-14);
    EXPECT_NEAR(qr(1), 1.0, 1e-14);
    // All three are tight at (1,1) and their normals span R^2, so P = 0 -- even when the
    // solver reaches (1,1) through q1 + q2 <= 2 alone (q_d = (3,3), (2,2)).
    EXPECT_EQ(sortedActive(shaper), (std::vector<int>{0, 1, 2}));
    EXPECT_LE(shaper.projector().workingSetSize(), 2);
    EXPECT_NEAR(qr_dot.norm(), 0.0, 1e-14);
    EXPECT_NEAR(qr_ddot.norm(), 0.0, 1e-14);
    // Stationarity with lambda >= 0.
    Vector2d residual = qd - qr;
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(shaper.multiplier(i), 0.0);
      residual -= shaper.multiplier(i) * shaper.constraints().normals().row(i).transpose();
    }
    EXPECT_NEAR(residual.norm(), 0.0, 1e-13);
  }
  // Beside the corner only q1 <= 1 is active: (3, 0.5) -> (1, 0.5).
  ASSERT_EQ(shaper.project(Vector2d(3, 0.5), qr), Status::kOk);
  EXPECT_NEAR(qr(0), 1.0, 1e-15);
  EXPECT_NEAR(qr(1), 0.5, 1e-15);
}

TEST(ReferenceShaperDependent, PyramidApexWithMoreActiveThanJoints) {
  // Four planes through the apex (0,0,1) of a pyramid in R^3, plus the apex cut
  // q3 <= 1 through the same point: five constraints active at one point, |A| <= 3.
  std::vector<LinearConstraint> constraints = {{Vector3d(1, 0, 1), -1.0, 0.0},
                                               {Vector3d(-1, 0, 1), -1.0, 0.0},
                                               {Vector3d(0, 1, 1), -1.0, 0.0},
                                               {Vector3d(0, -1, 1), -1.0, 0.0},
                                               {Vector3d(0, 0, 1), -1.0, 0.0}};
  ReferenceShaper shaper(LinearConstraintSet(3, constraints));
  Vector qr(3);
  ASSERT_EQ(shaper.project(Vector3d(0.1, -0.2, 5.0), qr), Status::kOk);
  EXPECT_NEAR((qr - Vector3d(0, 0, 1)).norm(), 0.0, 1e-14);
  EXPECT_EQ(shaper.activeCount(), 5);
  EXPECT_LE(shaper.projector().workingSetSize(), 3);
  EXPECT_EQ(shaper.projector().tangentCodimension(), 3);
  Vector qr_dot(3), qr_ddot(3);
  ASSERT_EQ(shaper.shape(Vector3d(0.1, -0.2, 5.0), Vector3d(1, 2, 3), Vector3d(-1, 0, 1), qr,
                         qr_dot, qr_ddot),
            Status::kOk);
  EXPECT_EQ(qr_dot, Vector3d::Zero());  // the apex is a vertex: P = 0
  EXPECT_EQ(qr_ddot, Vector3d::Zero());
}

TEST(ReferenceShaperDependent, ZeroWidthSlabIsAcceptedAndProjectsOntoThePlane) {
  // q1 <= 0 and q1 >= 0: S is the plane q1 = 0 (nonempty, so accepted).
  ReferenceShaper shaper(
      LinearConstraintSet(2, {{Vector2d(1, 0), 0.0, 0.0}, {Vector2d(-1, 0), 0.0, 0.0}}));
  Vector qr(2);
  for (const Vector2d& qd : {Vector2d(2, 3), Vector2d(-2, 3), Vector2d(0, 3)}) {
    ASSERT_EQ(shaper.project(qd, qr), Status::kOk);
    EXPECT_EQ(qr(0), 0.0);
    EXPECT_EQ(qr(1), 3.0);
  }
}

// --- non-finite and mis-sized input ------------------------------------------------

TEST(ReferenceShaperNonFinite, HoldsThePreviousReferenceWithZeroDerivatives) {
  ReferenceShaper shaper(paperConstraints());
  Vector qr(3), qr_dot(3), qr_ddot(3);
  ASSERT_EQ(
      shaper.shape(Vector3d(2, 2, 2), Vector3d(1, 0, 0), Vector3d(0, 0, 1), qr, qr_dot, qr_ddot),
      Status::kOk);
  const Vector previous = qr;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  EXPECT_EQ(
      shaper.shape(Vector3d(nan, 0, 0), Vector3d(1, 1, 1), Vector3d(1, 1, 1), qr, qr_dot, qr_ddot),
      Status::kNonFiniteInput);
  EXPECT_EQ(qr, previous);
  EXPECT_EQ(qr_dot, Vector3d::Zero());
  EXPECT_EQ(qr_ddot, Vector3d::Zero());

  EXPECT_EQ(
      shaper.shape(Vector3d(0, 0, 0), Vector3d(0, inf, 0), Vector3d(0, 0, 0), qr, qr_dot, qr_ddot),
      Status::kNonFiniteInput);
  EXPECT_EQ(qr, previous);
  EXPECT_EQ(
      shaper.shape(Vector3d(0, 0, 0), Vector3d(0, 0, 0), Vector3d(-inf, 0, 0), qr, qr_dot, qr_ddot),
      Status::kNonFiniteInput);
  EXPECT_EQ(qr, previous);
  EXPECT_EQ(shaper.project(Vector3d(0, nan, 0), qr), Status::kNonFiniteInput);
  EXPECT_EQ(qr, previous);
  EXPECT_EQ(shaper.heldReference(), previous);
}

TEST(ReferenceShaperNonFinite, BeforeAnyValidCallHoldsTheSafePointNearestTheOrigin) {
  // S = {q1 >= 1}: the point of S nearest to the origin is (1, 0).
  ReferenceShaper shaper(LinearConstraintSet(2, {{Vector2d(-1, 0), 1.0, 0.0}}));
  Vector qr = Vector2d(7, 7), qr_dot = Vector2d(7, 7), qr_ddot = Vector2d(7, 7);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(shaper.shape(Vector2d(nan, nan), Vector2d(0, 0), Vector2d(0, 0), qr, qr_dot, qr_ddot),
            Status::kNonFiniteInput);
  EXPECT_EQ(qr, Vector2d(1, 0));
  EXPECT_EQ(qr_dot, Vector2d::Zero());
  EXPECT_EQ(qr_ddot, Vector2d::Zero());
}

TEST(ReferenceShaperNonFinite, OverflowingFiniteInputGivesFiniteOutput) {
  ReferenceShaper shaper(paperConstraints());
  Vector qr(3), qr_dot(3), qr_ddot(3);
  const double huge = std::numeric_limits<double>::max();
  // w^T q_d overflows to +inf.
  EXPECT_EQ(shaper.shape(Vector3d(huge, huge, huge), Vector3d(0, 0, 0), Vector3d(0, 0, 0), qr,
                         qr_dot, qr_ddot),
            Status::kNonFiniteOutput);
  EXPECT_TRUE(isAllFinite(qr) && isAllFinite(qr_dot) && isAllFinite(qr_ddot));
  EXPECT_EQ(qr, Vector3d::Zero());  // held: the origin is in S
  // Active constraint, and P q_d' overflows.
  EXPECT_EQ(shaper.shape(Vector3d(2, 2, 2), Vector3d(huge, huge, -huge), Vector3d(0, 0, 0), qr,
                         qr_dot, qr_ddot),
            Status::kNonFiniteOutput);
  EXPECT_TRUE(isAllFinite(qr) && isAllFinite(qr_dot) && isAllFinite(qr_ddot));
}

TEST(ReferenceShaperNonFinite, WrongSizeReturnsSizeMismatch) {
  ReferenceShaper shaper(paperConstraints());
  Vector qr(3), qr_dot(3), qr_ddot(3), small(2);
  small << 1, 2;
  EXPECT_EQ(shaper.shape(small, Vector3d(0, 0, 0), Vector3d(0, 0, 0), qr, qr_dot, qr_ddot),
            Status::kSizeMismatch);
  EXPECT_EQ(qr, Vector3d::Zero());
  EXPECT_EQ(
      shaper.shape(Vector3d(2, 2, 2), Vector3d(0, 0, 0), Vector3d(0, 0, 0), small, qr_dot, qr_ddot),
      Status::kSizeMismatch);
  EXPECT_EQ(shaper.project(Vector3d(2, 2, 2), small), Status::kSizeMismatch);
}

// --- derivatives against finite differences ----------------------------------------

struct DesiredSample {
  Vector q, q_dot, q_ddot;
};

// A smooth q_d(t) of sines and its exact first and second derivatives.
DesiredSample sineTrajectory(double t, const Vector& amplitude, const Vector& frequency,
                             const Vector& phase) {
  const int n = static_cast<int>(amplitude.size());
  DesiredSample s{Vector(n), Vector(n), Vector(n)};
  for (int j = 0; j < n; ++j) {
    const double angle = frequency(j) * t + phase(j);
    s.q(j) = amplitude(j) * std::sin(angle);
    s.q_dot(j) = amplitude(j) * frequency(j) * std::cos(angle);
    s.q_ddot(j) = -amplitude(j) * frequency(j) * frequency(j) * std::sin(angle);
  }
  return s;
}

// Checks q_r' = d/dt q_r and q_r'' = d/dt q_r' by central differences wherever the active
// set is the same at t - h, t and t + h. Returns how many samples had |A| = each count.
std::vector<int> checkDerivativesAlong(ReferenceShaper& shaper, const Vector& amplitude,
                                       const Vector& frequency, const Vector& phase) {
  const int n = shaper.dof();
  const double h = 1e-5;
  std::vector<int> samples_with_active(n + 1, 0);
  Vector qr[3], qr_dot[3], qr_ddot[3];
  std::vector<int> active[3];
  for (double t = 0.0; t < 20.0; t += 0.037) {
    for (int k = 0; k < 3; ++k) {
      const DesiredSample s = sineTrajectory(t + (k - 1) * h, amplitude, frequency, phase);
      qr[k].resize(n);
      qr_dot[k].resize(n);
      qr_ddot[k].resize(n);
      EXPECT_EQ(shaper.shape(s.q, s.q_dot, s.q_ddot, qr[k], qr_dot[k], qr_ddot[k]), Status::kOk);
      active[k] = sortedActive(shaper);
    }
    if (active[0] != active[1] || active[1] != active[2]) continue;
    ++samples_with_active[active[1].size()];
    const Vector velocity_fd = (qr[2] - qr[0]) / (2.0 * h);
    const Vector acceleration_fd = (qr_dot[2] - qr_dot[0]) / (2.0 * h);
    // Truncation O(h^2 q''') ~ 1e-10, rounding ~ eps |q| / h ~ 1e-11.
    EXPECT_LT((velocity_fd - qr_dot[1]).lpNorm<Eigen::Infinity>(), 1e-7) << "t = " << t;
    EXPECT_LT((acceleration_fd - qr_ddot[1]).lpNorm<Eigen::Infinity>(), 1e-7) << "t = " << t;
  }
  return samples_with_active;
}

TEST(ReferenceShaperDerivatives, MatchFiniteDifferencesOnThePaperSet) {
  ReferenceShaper shaper(paperConstraints());
  const Vector amplitude = Vector3d(2.0, 1.5, 1.8), frequency = Vector3d(0.9, 1.3, 0.7),
               phase = Vector3d(0.0, 0.4, 1.1);
  const std::vector<int> counts = checkDerivativesAlong(shaper, amplitude, frequency, phase);
  EXPECT_GT(counts[0], 50);  // the trajectory spends time inside S ...
  EXPECT_GT(counts[1], 50);  // ... and on each bound
}

TEST(ReferenceShaperDerivatives, MatchFiniteDifferencesAtAnEdgeOfTwoConstraints) {
  // q1 <= 0.5, q2 <= 0.5, q1 + q2 + q3 <= 1.5 in R^3: edges and a corner get active.
  ReferenceShaper shaper(LinearConstraintSet(3, {{Vector3d(1, 0, 0), -0.5, 0.0},
                                                 {Vector3d(0, 1, 0), -0.5, 0.0},
                                                 {Vector3d(1, 1, 1), -1.4, 0.1}}));
  const Vector amplitude = Vector3d(2.0, 2.0, 1.5), frequency = Vector3d(1.1, 0.8, 1.7),
               phase = Vector3d(0.3, 0.0, 2.0);
  const std::vector<int> counts = checkDerivativesAlong(shaper, amplitude, frequency, phase);
  EXPECT_GT(counts[1], 20);
  EXPECT_GT(counts[2], 20);  // two active constraints: P has rank 1
}

TEST(ReferenceShaperDerivatives, ReferenceIsContinuousWhenTheActiveSetChanges) {
  ReferenceShaper shaper(paperConstraints());
  const Vector amplitude = Vector3d(2.0, 1.5, 1.8), frequency = Vector3d(0.9, 1.3, 0.7),
               phase = Vector3d(0.0, 0.4, 1.1);
  Vector previous(3), qr(3), qr_dot(3), qr_ddot(3);
  bool first = true;
  const double dt = 1e-4;
  for (double t = 0.0; t < 10.0; t += dt) {
    const DesiredSample s = sineTrajectory(t, amplitude, frequency, phase);
    ASSERT_EQ(shaper.shape(s.q, s.q_dot, s.q_ddot, qr, qr_dot, qr_ddot), Status::kOk);
    // The projection is 1-Lipschitz: |q_r(t+dt) - q_r(t)| <= |q_d(t+dt) - q_d(t)| <= dt max|q_d'|.
    if (!first) {
      EXPECT_LE((qr - previous).norm(), dt * 4.0);
    }
    previous = qr;
    first = false;
  }
}

}  // namespace
}  // namespace safetwist::safety
