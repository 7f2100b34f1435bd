// ReferenceGovernor (reference_governor.hpp): exact following of q_d away from the
// constraints, a C1 reference across activations (against ReferenceShaper's jumps),
// discrete-time invariance h(q_r(k)) >= 0 on random linear sets (corners, parallel pairs,
// initially active constraints) with and without velocity/acceleration limits, the
// half-plane barrier of a planar arm, hand-computed velocity limits, no allocation,
// non-finite inputs and configuration errors.

#include "safetwist/safety/reference_governor.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/safety/position_barrier.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"
#include "safetwist/safety/reference_shaper.hpp"

#include "safety/safety_test_support.hpp"
#include "safety/sine_trajectory.hpp"
#include "support/allocation_counter.hpp"
#include "support/random.hpp"

namespace safetwist::safety {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using testing::SineSum;
constexpr double kDt = 1e-3;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ReferenceGovernorSettings settingsWithPeriod(double dt) {
  return ReferenceGovernorSettings::defaults(dt);
}

// Smallest h over all position constraints of `set` at q (linear: h = -(w^T q + b + delta)).
double smallestBarrier(const ReferenceConstraintSet& set, const Vector& q) {
  double smallest = std::numeric_limits<double>::infinity();
  Vector s(set.linear().size());
  set.linear().tightenedValues(q, s);
  for (int i = 0; i < s.size(); ++i) smallest = std::min(smallest, -s(i));
  for (int j = 0; j < set.barrierCount(); ++j)
    smallest = std::min(smallest, set.barrier(j).value(q));
  return smallest;
}

// What a run records, tick by tick.
struct RunRecord {
  std::vector<Vector> qr, qr_dot, qr_ddot, qd;
  std::vector<Status> status;
  std::vector<int> active;
  double min_barrier = std::numeric_limits<double>::infinity();
  double max_velocity_jump = 0.0;  // max_k ||q_r'(k+1) - q_r'(k)||_inf
  double max_acceleration = 0.0;   // max_k ||a_r(k)||_inf
  int activations = 0;             // ticks where activeCount() goes from 0 to > 0
  int non_ok = 0;
};

RunRecord run(ReferenceStage& stage, const ReferenceConstraintSet& set, const SineSum& desired,
              double dt, int ticks) {
  const int n = set.dof();
  RunRecord record;
  Vector qd(n), vd(n), ad(n), qr(n), vr(n), ar(n);
  int previous_active = 0;
  for (int k = 0; k < ticks; ++k) {
    desired.evaluate(k * dt, qd, vd, ad);
    const Status status = stage.shape(qd, vd, ad, qr, vr, ar);
    record.status.push_back(status);
    record.non_ok += status != Status::kOk;
    if (!record.qr_dot.empty()) {
      record.max_velocity_jump =
          std::max(record.max_velocity_jump, (vr - record.qr_dot.back()).lpNorm<Eigen::Infinity>());
    }
    record.max_acceleration = std::max(record.max_acceleration, ar.lpNorm<Eigen::Infinity>());
    record.min_barrier = std::min(record.min_barrier, smallestBarrier(set, qr));
    record.activations += previous_active == 0 && stage.activeCount() > 0;
    previous_active = stage.activeCount();
    record.active.push_back(stage.activeCount());
    record.qr.push_back(qr);
    record.qr_dot.push_back(vr);
    record.qr_ddot.push_back(ar);
    record.qd.push_back(qd);
  }
  return record;
}

// The paper's set (q1 + q2 + q3 in [-2.9, 2.9]) with q_d = 1.5 sin(2t) (1, 1, 1) + small
// per-joint terms: sum amplitude 4.5, so q_d leaves the set twice per period.
SineSum paperExcursion() {
  return SineSum{
      Vector::Zero(3), {Vector3d(1.5, 1.5, 1.5), Vector3d(0.2, -0.3, 0.1)}, {2.0, 3.1}, {0.0, 0.4}};
}

TEST(ReferenceGovernor, EqualsDesiredBitForBitWhileNoConstraintIsNear) {
  ReferenceConstraintSet set(testing::paperConstraints());
  set.setVelocityLimits(Vector::Constant(3, 10.0));
  set.setAccelerationLimits(Vector::Constant(3, 100.0));
  // |q1 + q2 + q3| <= 0.5 << 2.9, velocities <= 1.5 rad/s, accelerations <= 3 rad/s^2.
  const SineSum desired{Vector3d(0.1, -0.2, 0.05),
                        {Vector3d(0.3, -0.2, 0.1), Vector3d(0.05, 0.1, -0.1)},
                        {1.3, 4.0},
                        {0.2, -1.0}};
  ReferenceGovernor governor(set, settingsWithPeriod(kDt));
  const RunRecord record = run(governor, set, desired, kDt, 10000);
  EXPECT_EQ(record.non_ok, 0);
  Vector qd(3), vd(3), ad(3);
  for (int k = 0; k < 10000; ++k) {
    desired.evaluate(k * kDt, qd, vd, ad);
    ASSERT_TRUE(record.qr[k] == qd) << "tick " << k;
    ASSERT_TRUE(record.qr_dot[k] == vd) << "tick " << k;
    ASSERT_TRUE(record.qr_ddot[k] == ad) << "tick " << k;
    ASSERT_EQ(record.active[k], 0);
  }
  EXPECT_TRUE(governor.synchronized());

  // Without the snap (tolerances 0) the double integrator alone drifts from q_d by rounding
  // and O(dt^3) per tick: close, but not equal. This is what the snap is for.
  ReferenceGovernorSettings no_snap = settingsWithPeriod(kDt);
  no_snap.sync_position_tolerance = 0.0;
  no_snap.sync_velocity_tolerance = 0.0;
  ReferenceGovernor integrating(set, no_snap);
  const RunRecord drift = run(integrating, set, desired, kDt, 10000);
  double max_error = 0.0;
  for (int k = 0; k < 10000; ++k) {
    max_error = std::max(max_error, (drift.qr[k] - drift.qd[k]).lpNorm<Eigen::Infinity>());
  }
  EXPECT_GT(max_error, 0.0);
  EXPECT_LT(max_error, 1e-4);
}

// Bound: |q_r'(k+1) - q_r'(k)| = dt |a_r(k)| <= a_max dt from (G1) and (G5), plus at most
// sync_velocity_tolerance at a snap (G6). ReferenceShaper on the same run jumps by O(1).
TEST(ReferenceGovernor, VelocityIsContinuousAcrossActivationsUnlikeTheShaper) {
  ReferenceConstraintSet set(testing::paperConstraints());
  const double a_max = 200.0;
  set.setAccelerationLimits(Vector::Constant(3, a_max));
  const ReferenceGovernorSettings settings = settingsWithPeriod(kDt);
  ReferenceGovernor governor(set, settings);
  const RunRecord record = run(governor, set, paperExcursion(), kDt, 8000);
  EXPECT_EQ(record.non_ok, 0);
  EXPECT_GE(record.activations, 4);  // q_d leaves the set about 5 times in 8 s
  EXPECT_LE(record.max_acceleration, a_max * (1 + 1e-12));
  EXPECT_LE(record.max_velocity_jump, a_max * kDt * (1 + 1e-12) + settings.sync_velocity_tolerance);
  EXPECT_GE(record.min_barrier, -1e-12);

  ReferenceShaper shaper(testing::paperConstraints());
  const RunRecord shaped = run(shaper, set, paperExcursion(), kDt, 8000);
  EXPECT_GE(shaped.activations, 4);
  EXPECT_GT(shaped.max_velocity_jump, 1.0);  // P q_d' drops the normal component at once
  EXPECT_GT(shaped.max_velocity_jump, 20 * record.max_velocity_jump);
}

// Without acceleration limits the jump is dt |a_r| with a_r bounded by the state (not by
// 1/dt): ten times smaller dt, about ten times smaller jumps.
TEST(ReferenceGovernor, VelocityJumpScalesWithThePeriod) {
  const ReferenceConstraintSet set(testing::paperConstraints());
  double jump[2];
  for (int c = 0; c < 2; ++c) {
    const double dt = c == 0 ? 1e-3 : 1e-4;
    ReferenceGovernorSettings settings = settingsWithPeriod(dt);
    settings.sync_velocity_tolerance = 0.0;  // only (G1) changes q_r'
    settings.sync_position_tolerance = 0.0;
    ReferenceGovernor governor(set, settings);
    const RunRecord record = run(governor, set, paperExcursion(), dt, static_cast<int>(8.0 / dt));
    EXPECT_EQ(record.non_ok, 0);
    EXPECT_GE(record.min_barrier, -1e-12);
    EXPECT_LE(record.max_velocity_jump, dt * record.max_acceleration * (1 + 1e-9));
    jump[c] = record.max_velocity_jump;
  }
  EXPECT_GT(jump[0] / jump[1], 5.0);
  EXPECT_LT(jump[0] / jump[1], 20.0);
}

// A random polyhedron with nonempty interior around x0: a corner (2-3 faces through c with
// x0 strictly inside), a parallel pair (a slab around x0) and a random extra face. Returns
// the set and the start point: the corner (initially active, h = 0 for 2-3 constraints),
// a point on the slab's face, or x0.
struct RandomCase {
  LinearConstraintSet set;
  Vector start;
};

RandomCase randomCase(std::mt19937& rng, int n, int variant) {
  const Vector x0 = testing::uniform(rng, n, -1.0, 1.0);
  Vector d = testing::standardNormal(rng, n);
  d *= testing::uniform(rng, 0.2, 0.8) / d.norm();
  const Vector corner = x0 + d;
  std::vector<LinearConstraint> constraints;
  const int faces = 2 + static_cast<int>(rng() % 2);
  while (static_cast<int>(constraints.size()) < faces) {
    Vector w = testing::standardNormal(rng, n);
    // x0 - corner = -d must be strictly inside: w^T (-d) <= -0.2 |w| |d|.
    if (w.dot(d) < 0) w = -w;
    if (w.dot(d) < 0.2 * w.norm() * d.norm()) continue;
    constraints.push_back({w, -w.dot(corner), 0.0});
  }
  Vector w = testing::standardNormal(rng, n);
  const double s1 = testing::uniform(rng, 0.05, 0.5), s2 = testing::uniform(rng, 0.05, 0.5);
  constraints.push_back({w, -(w.dot(x0) + s1), 0.0});  // w^T q <= w^T x0 + s1
  constraints.push_back({-w, w.dot(x0) - s2, 0.0});    // w^T q >= w^T x0 - s2
  Vector extra = testing::standardNormal(rng, n);
  constraints.push_back({extra, -(extra.dot(x0) + testing::uniform(rng, 0.1, 1.0)), 0.0});
  Vector start = x0;
  if (variant == 0) start = corner;
  if (variant == 1) start = x0 + (s1 / w.squaredNorm()) * w;  // on the slab's upper face
  // Every start must be in the set (the corner may lie outside the slab or extra face:
  // then fall back to x0).
  LinearConstraintSet set(n, constraints);
  Vector s(set.size());
  set.hardValues(start, s);
  if (s.maxCoeff() > 1e-12) start = x0;
  return {set, start};
}

void expectInvariantOnRandomSets(bool with_limits, unsigned seed) {
  std::mt19937 rng(seed);
  int corner_starts = 0;
  int iteration_limits = 0;
  int ticks = 0;
  double min_barrier = std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < 120; ++trial) {
    const int n = 2 + trial % 2;
    RandomCase c = randomCase(rng, n, trial % 3);
    ReferenceConstraintSet set(c.set);
    double a_max = std::numeric_limits<double>::infinity();
    if (with_limits) {
      set.setVelocityLimits(testing::uniform(rng, n, 1.0, 3.0));
      a_max = 80.0;
      set.setAccelerationLimits(Vector::Constant(n, a_max));
    }
    Vector s(c.set.size());
    c.set.hardValues(c.start, s);
    corner_starts += s.maxCoeff() > -1e-12;
    // Sums of sines with amplitudes up to 2 rad drive q_d far outside. They start at rest
    // (q_d'(0) = 0: the initial state is in the safe state set, psi = lambda h >= 0, also
    // at the corner where h = 0) and q_d'' pushes out of the active constraints.
    const SineSum desired = testing::randomSineSum(rng, c.start, 3, 2.0, true);
    ReferenceGovernor governor(set, settingsWithPeriod(kDt));
    const RunRecord record = run(governor, set, desired, kDt, 4000);
    // The QP solver may stop at its iteration limit where three faces meet almost in one
    // point of acceleration space (degenerate corners); the relaxed solution is used then.
    for (Status status : record.status) {
      ASSERT_TRUE(status == Status::kOk || status == Status::kIterationLimit)
          << "trial " << trial << ": " << toString(status);
      iteration_limits += status == Status::kIterationLimit;
    }
    ticks += static_cast<int>(record.status.size());
    // Rounding tolerance: the rows hold to PolyhedralProjector's 1e-12 relative, and h is
    // evaluated in floating point: 1e-10 absolute at these magnitudes (|q| < 10).
    EXPECT_GE(record.min_barrier, -1e-10) << "trial " << trial;
    min_barrier = std::min(min_barrier, record.min_barrier);
    if (with_limits) {
      EXPECT_LE(record.max_acceleration, a_max * (1 + 1e-12)) << "trial " << trial;
      for (const Vector& v : record.qr_dot) {
        ASSERT_LE((v.cwiseAbs() - set.velocityLimits()).maxCoeff(), 1e-12) << "trial " << trial;
      }
    }
  }
  EXPECT_GE(corner_starts, 30);  // initially active constraints were exercised
  EXPECT_LT(iteration_limits, ticks / 200) << iteration_limits << " of " << ticks;
  std::cout << "iteration limits: " << iteration_limits << " of " << ticks << " ticks, smallest h "
            << min_barrier << "\n";
}

TEST(ReferenceGovernor, KeepsRandomLinearConstraintsAtEveryTick) {
  expectInvariantOnRandomSets(false, 21);
}

TEST(ReferenceGovernor, KeepsRandomLinearConstraintsWithVelocityAndAccelerationLimits) {
  expectInvariantOnRandomSets(true, 22);
}

// One joint, no position constraint, v_max = 1, gamma_v = 1.
TEST(ReferenceGovernor, VelocityLimitHandComputed) {
  ReferenceConstraintSet set(1);
  set.setVelocityLimits(Vector::Constant(1, 1.0));
  // (a) q_d = 2 t: q_r'(0) = q_d'(0) = 2 > v_max. Tick 0: a_nom = 0, (G4) a <= (1 - 2)/dt =
  // -1000, so a_r(0) = -1000. Tick 1: q_r = 2 dt - dt^2/2 1000 = 1.5 dt, q_r' = 1; from then
  // a_nom = Kp (q_d - q_r) + Kd (2 - 1) > 0 is cut to a <= (1 - 1)/dt = 0: q_r' = 1 and
  // q_r(k) = 1.5 dt + (k - 1) dt.
  {
    ReferenceGovernor governor(set, settingsWithPeriod(kDt));
    const SineSum ramp{Vector::Zero(1), {}, {}, {}};
    Vector q(1), v(1), a(1), qr(1), vr(1), ar(1);
    for (int k = 0; k < 2000; ++k) {
      const double t = k * kDt;
      ramp.evaluate(t, q, v, a);
      q(0) = 2 * t;
      v(0) = 2;
      ASSERT_EQ(governor.shape(q, v, a, qr, vr, ar), Status::kOk);
      if (k == 0) {
        EXPECT_EQ(qr(0), 0.0);
        EXPECT_EQ(vr(0), 2.0);
        EXPECT_NEAR(ar(0), -1000.0, 1e-9);
      } else {
        ASSERT_NEAR(vr(0), 1.0, 1e-12) << "tick " << k;
        ASSERT_NEAR(qr(0), 1.5 * kDt + (k - 1) * kDt, 1e-12) << "tick " << k;
        ASSERT_NEAR(ar(0), 0.0, 1e-9) << "tick " << k;
      }
    }
  }
  // (b) q_d = t^2 from rest: q_r = q_d (snapped, a_r = 2) until q_r' reaches 1 at tick 500;
  // then q_d' > 1 and q_r' stays at 1: q_r(k) = 0.25 + (k - 500) dt.
  {
    ReferenceGovernor governor(set, settingsWithPeriod(kDt));
    Vector q(1), v(1), a(1), qr(1), vr(1), ar(1);
    for (int k = 0; k < 1500; ++k) {
      const double t = k * kDt;
      q(0) = t * t;
      v(0) = 2 * t;
      a(0) = 2;
      ASSERT_EQ(governor.shape(q, v, a, qr, vr, ar), Status::kOk);
      if (k < 500) {
        ASSERT_EQ(qr(0), q(0)) << "tick " << k;
      } else {
        ASSERT_NEAR(vr(0), 1.0, 1e-9) << "tick " << k;
        ASSERT_NEAR(qr(0), 0.25 + (k - 500) * kDt, 1e-9) << "tick " << k;
      }
      ASSERT_LE(vr(0), 1.0 + 1e-12);
    }
  }
}

// A 2-link arm (l = 1, 0.8) swinging its tip through x = 1.2: without the governor
// (q_r = q_d) the tip crosses the wall, with it h stays >= -(second-order error bound).
TEST(ReferenceGovernor, KeepsPlanarTipOnTheSafeSideOfAWall) {
  const PlanarTipHalfPlaneBarrier wall(Vector2d(1.0, 0.8), Vector2d(1, 0), 1.2, 0.0);
  ReferenceConstraintSet set(2);
  set.addBarrier(wall);
  const SineSum desired{
      Vector2d(1.2, 0.3), {Vector2d(-1.1, -0.6), Vector2d(0.2, 0.3)}, {1.5, 3.0}, {0.0, 0.5}};
  // Without the governor.
  double min_free = std::numeric_limits<double>::infinity();
  Vector q(2), v(2), a(2);
  for (int k = 0; k < 8000; ++k) {
    desired.evaluate(k * kDt, q, v, a);
    min_free = std::min(min_free, wall.value(q));
  }
  ASSERT_GT(wall.value(desired.q0), 0.0);
  EXPECT_LT(min_free, -0.2);
  // With it. Bound (file comment): max eps_k / (1 - rho), eps_k ~ dt^3 |v|^3 L / 6 with
  // |v| < 5 rad/s, L = 1.8 m: ~4e-8 / 0.01 = 4e-6.
  ReferenceGovernor governor(set, settingsWithPeriod(kDt));
  const RunRecord record = run(governor, set, desired, kDt, 8000);
  EXPECT_EQ(record.non_ok, 0);
  EXPECT_GE(record.min_barrier, -4e-6);
  EXPECT_LT(record.min_barrier, 1e-3);  // the wall was reached
  EXPECT_GE(record.activations, 2);
}

TEST(ReferenceGovernor, ShapeNeverAllocates) {
  ReferenceConstraintSet set(testing::paperConstraints());
  set.setVelocityLimits(Vector::Constant(3, 2.0));
  set.setAccelerationLimits(Vector::Constant(3, 50.0));
  set.addBarrier(PlanarTipHalfPlaneBarrier(Vector3d(1, 0.8, 0.5), Vector2d(1, 0.2), 1.5, 0.05));
  ReferenceGovernor governor(set, settingsWithPeriod(kDt));
  constexpr int kCalls = 3000;
  std::mt19937 rng(7);
  const SineSum desired = testing::randomSineSum(rng, Vector::Zero(3), 3, 1.5, true);
  std::vector<Vector> q(kCalls, Vector(3)), v(kCalls, Vector(3)), a(kCalls, Vector(3));
  for (int k = 0; k < kCalls; ++k) {
    desired.evaluate(k * kDt, q[k], v[k], a[k]);
    if (k % 97 == 50) v[k](1) = kNaN;
  }
  Vector qr(3), vr(3), ar(3);
  int active = 0;
  int non_finite = 0;
  {
    safetwist::testing::AllocationScope scope;
    for (int k = 0; k < kCalls; ++k) {
      const Status status = governor.shape(q[k], v[k], a[k], qr, vr, ar);
      non_finite += status == Status::kNonFiniteInput;
      active += governor.activeCount() > 0;
    }
    EXPECT_EQ(scope.count(), 0u);
  }
  EXPECT_GT(active, 0);
  EXPECT_GT(non_finite, 0);
}

TEST(ReferenceGovernor, NonFiniteInputsBrakeToAFiniteSafeHold) {
  ReferenceConstraintSet set(testing::paperConstraints());
  ReferenceGovernor governor(set, settingsWithPeriod(kDt));
  Vector qr(3), vr(3), ar(3);
  // Before any valid input: zeros, state not initialised.
  EXPECT_EQ(governor.shape(Vector3d(kNaN, 0, 0), Vector3d::Zero(), Vector3d::Zero(), qr, vr, ar),
            Status::kNonFiniteInput);
  EXPECT_TRUE(qr.isZero() && vr.isZero() && ar.isZero());
  // Start moving towards q1 + q2 + q3 = 2.9 at 3 rad/s (sum), then the input turns NaN.
  ASSERT_EQ(
      governor.shape(Vector3d(0.8, 0.8, 0.8), Vector3d(1, 1, 1), Vector3d::Zero(), qr, vr, ar),
      Status::kOk);
  for (int k = 0; k < 3000; ++k) {
    const Status status =
        governor.shape(Vector3d(kNaN, 0, 0), Vector3d(0, kNaN, 0),
                       Vector3d(0, 0, std::numeric_limits<double>::infinity()), qr, vr, ar);
    ASSERT_EQ(status, Status::kNonFiniteInput);
    ASSERT_TRUE(qr.allFinite() && vr.allFinite() && ar.allFinite());
    ASSERT_LE(qr.sum(), 2.9 + 1e-12);
  }
  EXPECT_LT(vr.norm(), 1e-6);  // braked to rest (a_nom = -Kd q_r')
  // Valid input again: the reference continues from its state (no jump).
  const Vector held = qr;
  ASSERT_EQ(governor.shape(Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero(), qr, vr, ar),
            Status::kOk);
  EXPECT_LT((qr - held).norm(), 1e-6);
  // Huge finite inputs overflow a_nom: hold at rest, kNonFiniteOutput, finite outputs.
  EXPECT_EQ(governor.shape(Vector3d(1e308, -1e308, 1e308), Vector3d(1e308, 1e308, 1e308),
                           Vector3d(1e308, 1e308, 1e308), qr, vr, ar),
            Status::kNonFiniteOutput);
  EXPECT_TRUE(qr.allFinite());
  EXPECT_TRUE(vr.isZero() && ar.isZero());
  // Wrong sizes.
  Vector wrong(2);
  EXPECT_EQ(governor.shape(wrong, wrong, wrong, qr, vr, ar), Status::kSizeMismatch);
}

TEST(ReferenceGovernor, InfeasibleRowsUseTheRelaxedFallback) {
  // One joint, q <= 1, at q = 0.9 moving at 5 rad/s with |a| <= 1: braking is impossible.
  ReferenceConstraintSet set(LinearConstraintSet(1, {{Vector::Constant(1, 1.0), -1.0, 0.0}}));
  set.setAccelerationLimits(Vector::Constant(1, 1.0));
  ReferenceGovernor governor(set, settingsWithPeriod(kDt));
  Vector qr(1), vr(1), ar(1);
  const Vector q = Vector::Constant(1, 0.9), v = Vector::Constant(1, 5.0), a = Vector::Zero(1);
  // h = 0.1, h' = -5: psi = -4 < 0, and (G3b) needs u >= -(2/dt)(~0.1 + -5) ~ 1e4 > 1.
  int infeasible = 0;
  for (int k = 0; k < 200; ++k) {
    const Status status = governor.shape(q, v, a, qr, vr, ar);
    infeasible += status == Status::kInfeasible;
    ASSERT_TRUE(qr.allFinite() && vr.allFinite() && ar.allFinite());
    ASSERT_LE(std::abs(ar(0)), 1.0 + 1e-12);  // clamped into the acceleration box
  }
  EXPECT_GT(infeasible, 0);
  EXPECT_TRUE(governor.relaxed() || governor.velocity()(0) <= 0.0);
}

// Outside the guarantee's precondition psi(0) >= 0: q_d(0) on the boundary q <= 1 with
// q_d'(0) = 2 pointing out. (G3b) still keeps h >= 0, by an acceleration of order |h'|/dt
// at the first tick (a velocity jump, reported here: the C1 property needs psi(0) >= 0).
TEST(ReferenceGovernor, InitialVelocityOutOfAnActiveConstraintIsStopped) {
  const ReferenceConstraintSet set(LinearConstraintSet(1, {{Vector::Constant(1, 1.0), -1.0, 0.0}}));
  ReferenceGovernor governor(set, settingsWithPeriod(kDt));
  Vector q(1), v(1), a = Vector::Zero(1), qr(1), vr(1), ar(1);
  double max_q = -1.0;
  for (int k = 0; k < 2000; ++k) {
    q(0) = 1.0 + 2.0 * k * kDt;
    v(0) = 2.0;
    ASSERT_EQ(governor.shape(q, v, a, qr, vr, ar), Status::kOk) << "tick " << k;
    if (k == 0) {
      EXPECT_LE(ar(0), -2.0 * 2.0 / kDt * (1 - 1e-9));  // u >= -(2/dt) h'
    }
    max_q = std::max(max_q, qr(0));
  }
  EXPECT_LE(max_q, 1.0 + 1e-12);
  EXPECT_GT(qr(0), 1.0 - 1e-6);  // resting at the boundary
}

TEST(ReferenceGovernor, ResetCloneAndName) {
  ReferenceGovernor governor(ReferenceConstraintSet(testing::paperConstraints()),
                             settingsWithPeriod(kDt));
  EXPECT_STREQ(governor.typeName(), "reference_governor");
  EXPECT_EQ(governor.dof(), 3);
  Vector qr(3), vr(3), ar(3);
  governor.shape(Vector3d(0.1, 0, 0), Vector3d(1, 0, 0), Vector3d::Zero(), qr, vr, ar);
  auto copy = governor.clone();
  governor.reset();
  // After reset the reference starts again at q_d; the clone continues its own state.
  governor.shape(Vector3d(0.5, 0.5, 0), Vector3d::Zero(), Vector3d::Zero(), qr, vr, ar);
  EXPECT_EQ(qr, Vector3d(0.5, 0.5, 0));
  copy->shape(Vector3d(0.5, 0.5, 0), Vector3d::Zero(), Vector3d::Zero(), qr, vr, ar);
  EXPECT_NEAR(qr(0), 0.1 + kDt, 1e-9);
}

TEST(ReferenceGovernor, RejectsInvalidSettings) {
  const ReferenceConstraintSet set(testing::paperConstraints());
  auto expectThrows = [&](auto change) {
    ReferenceGovernorSettings settings = settingsWithPeriod(kDt);
    change(settings);
    EXPECT_THROW(ReferenceGovernor(set, settings), ConfigError);
  };
  expectThrows([](ReferenceGovernorSettings& s) { s.control_period = 0.0; });
  expectThrows([](ReferenceGovernorSettings& s) { s.control_period = kNaN; });
  expectThrows([](ReferenceGovernorSettings& s) { s.stiffness = Vector::Constant(2, 1.0); });
  expectThrows([](ReferenceGovernorSettings& s) { s.damping = Vector::Constant(1, -1.0); });
  expectThrows([](ReferenceGovernorSettings& s) { s.position_rate = 2.1 / kDt; });
  expectThrows([](ReferenceGovernorSettings& s) { s.braking_rate = 0.0; });
  expectThrows([](ReferenceGovernorSettings& s) { s.braking_rate = 1.1 / kDt; });
  expectThrows([](ReferenceGovernorSettings& s) { s.velocity_recovery = 1.5; });
  expectThrows([](ReferenceGovernorSettings& s) { s.relaxation_weight = 0.0; });
  expectThrows([](ReferenceGovernorSettings& s) { s.sync_position_tolerance = -1.0; });
  expectThrows([](ReferenceGovernorSettings& s) { s.sync_velocity_tolerance = kNaN; });
  ReferenceGovernorSettings per_joint = settingsWithPeriod(kDt);
  per_joint.stiffness = Vector3d(100, 200, 300);
  EXPECT_NO_THROW(ReferenceGovernor(set, per_joint));
  // A check against the control period names its key (the loader places it in the file).
  try {
    ReferenceGovernorSettings fast = settingsWithPeriod(kDt);
    fast.braking_rate = 1.1 / kDt;
    ReferenceGovernor rejected(set, fast);
    ADD_FAILURE() << "expected a ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "safety.braking_rate");
    EXPECT_EQ(e.index(), 0);
  }
  // The settings' limits join the set's (the tighter per joint).
  ReferenceGovernorSettings limited = settingsWithPeriod(kDt);
  limited.velocity_limit = Vector::Constant(1, 0.5);
  limited.acceleration_limit = Vector3d(1, 2, 3);
  const ReferenceGovernor governor(set, limited);
  EXPECT_EQ(governor.constraints().velocityLimits(), Vector3d(0.5, 0.5, 0.5));
  EXPECT_EQ(governor.constraints().accelerationLimits(), Vector3d(1, 2, 3));
  EXPECT_EQ(governor.settings().stiffness, Vector3d(400, 400, 400));  // the schema's default
}

}  // namespace
}  // namespace safetwist::safety
