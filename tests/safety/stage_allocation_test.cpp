// No heap allocation in the real-time calls added for the comparison methods:
// CbfQpFilter::filter (active, inactive, singular-model and non-finite calls),
// ReferenceClamp::shape, PolyhedralProjector::setConstraints with solve(), and CbfQp::solve
// on conflicting rows (the relaxed path), and every stage of the registry as its factory
// builds it from its schema's defaults. Counted with the shared counter of tests/support
// (its sanity tests are in allocation_test.cpp).

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/registry/builtin.hpp"
#include "safetwist/safety/cbf_qp.hpp"
#include "safetwist/safety/cbf_qp_filter.hpp"
#include "safetwist/safety/polyhedral_projector.hpp"
#include "safetwist/safety/position_barrier.hpp"
#include "safetwist/safety/reference_clamp.hpp"
#include "safetwist/safety/stage_entry.hpp"

#include "safety/safety_test_support.hpp"
#include "support/allocation_counter.hpp"
#include "support/diagonal_model.hpp"
#include "support/random.hpp"

namespace safetwist::safety {
namespace {

using testing::paperConstraints;

using Eigen::Vector3d;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(SafetyStagesRealTime, CbfQpFilterNeverAllocates) {
  CbfQpFilter filter(paperConstraints(),
                     std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::paper()));
  auto owned = std::make_unique<testing::DiagonalModel>(Vector3d(1, 2, 3), Vector3d(1, 1, 1));
  testing::DiagonalModel* diagonal = owned.get();
  CbfQpFilter singular_filter(paperConstraints(), std::move(owned));
  CbfQpSettings in_acceleration = CbfQpSettings::defaults();
  in_acceleration.metric = CbfQpMetric::kAcceleration;
  CbfQpFilter acceleration_filter(
      paperConstraints(), std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::paper()),
      in_acceleration);
  constexpr int kCalls = 3000;
  std::mt19937 rng(5);
  std::vector<Vector> q, v, tau_nom;
  for (int k = 0; k < kCalls; ++k) {
    q.push_back(testing::uniform(rng, 3, -1.5, 1.5));
    v.push_back(testing::uniform(rng, 3, -5.0, 5.0));
    tau_nom.push_back(testing::uniform(rng, 3, -300.0, 300.0));
    if (k % 101 == 7) q.back()(1) = kNaN;
  }
  Vector tau(3);
  std::vector<long> statuses(8, 0);
  int active = 0;
  {
    safetwist::testing::AllocationScope scope;
    for (int k = 0; k < kCalls; ++k) {
      ++statuses[static_cast<int>(filter.filter(q[k], v[k], tau_nom[k], tau))];
      active += filter.activeCount() > 0;
      acceleration_filter.filter(q[k], v[k], tau_nom[k], tau);
      active += acceleration_filter.activeCount() > 0;
      diagonal->masses(0) = (k % 5 == 0) ? -1.0 : 1.0;  // every fifth M is not PD
      ++statuses[static_cast<int>(singular_filter.filter(q[k], v[k], tau_nom[k], tau))];
    }
    EXPECT_EQ(scope.count(), 0u) << "allocations in " << 3 * kCalls << " filter() calls";
  }
  EXPECT_GT(active, kCalls / 10);
  EXPECT_GT(statuses[static_cast<int>(Status::kSingularMatrix)], kCalls / 10);
  EXPECT_GT(statuses[static_cast<int>(Status::kNonFiniteInput)], 10);
}

TEST(SafetyStagesRealTime, ReferenceClampNeverAllocates) {
  ReferenceClamp clamp(paperConstraints());
  constexpr int kCalls = 3000;
  std::mt19937 rng(6);
  std::vector<Vector> qd;
  for (int k = 0; k < kCalls; ++k) {
    qd.push_back(testing::uniform(rng, 3, -3.0, 3.0));
    if (k % 97 == 3) qd.back()(0) = kNaN;
  }
  const Vector qd_dot = Vector3d(1, 2, 3), qd_ddot = Vector3d(-1, 0, 1);
  Vector qr(3), qr_dot(3), qr_ddot(3);
  int active = 0;
  {
    safetwist::testing::AllocationScope scope;
    for (int k = 0; k < kCalls; ++k) {
      clamp.shape(qd[k], qd_dot, qd_ddot, qr, qr_dot, qr_ddot);
      active += clamp.activeCount() > 0;
    }
    EXPECT_EQ(scope.count(), 0u);
  }
  EXPECT_GT(active, kCalls / 10);
}

TEST(SafetyStagesRealTime, SetConstraintsAndRelaxedQpNeverAllocate) {
  constexpr int n = 7, r = 14, kCalls = 1000;
  std::mt19937 rng(7);
  std::vector<Matrix> G;
  std::vector<Vector> g, target;
  for (int k = 0; k < kCalls; ++k) {
    Matrix rows(r, n);
    for (int i = 0; i < r; ++i) rows.row(i) = testing::uniform(rng, n, -1.0, 1.0).transpose();
    if (k % 2 == 0) rows.row(1) = -rows.row(0);  // with g below: rows 0 and 1 conflict
    if (k % 7 == 0) rows.row(2).setZero();       // a zero row (satisfied: g_2 >= 0)
    Vector bound = testing::uniform(rng, r, 0.0, 1.0);
    if (k % 2 == 0) bound(1) = -bound(0) - 0.5;
    G.push_back(rows);
    g.push_back(bound);
    target.push_back(testing::uniform(rng, n, -3.0, 3.0));
  }
  PolyhedralProjector projector(Matrix::Ones(r, n), Vector::Zero(r));  // replaced below
  CbfQp qp(n, r, 1e4);
  Vector offsets(r);
  std::vector<long> statuses(8, 0);
  {
    safetwist::testing::AllocationScope scope;
    for (int k = 0; k < kCalls; ++k) {
      offsets = -g[k];
      projector.setConstraints(G[k], offsets);
      projector.solve(target[k]);
      ++statuses[static_cast<int>(qp.solve(G[k], g[k], target[k]))];
    }
    EXPECT_EQ(scope.count(), 0u);
  }
  EXPECT_EQ(statuses[static_cast<int>(Status::kInfeasible)], kCalls / 2);
  EXPECT_EQ(statuses[static_cast<int>(Status::kOk)], kCalls / 2);
}

// Every registered stage, built by its entry from its schema's defaults on the paper's two
// constraints and a workspace barrier, is the kind it says, and runs allocation-free along
// a reference that crosses a constraint (the stage acts: activeCount() > 0 at some tick).
TEST(SafetyStagesRealTime, EveryRegisteredStageBuildsFromItsDefaultsAndNeverAllocates) {
  const LinearConstraintSet linear = paperConstraints();
  ReferenceConstraintSet general(linear);
  // The tip of a 3-link arm (links 1, 0.8, 0.5 m) below y = 2 m, 1 cm margin.
  general.addBarrier(
      PlanarTipHalfPlaneBarrier(Vector3d(1.0, 0.8, 0.5), Eigen::Vector2d(0, 1), 2.0, 0.01));
  const model::Planar3rLumped model = model::Planar3rLumped::paper();
  constexpr double kDt = 1e-3;
  constexpr int kTicks = 2000;
  // q_d = 2 sin(t) (1, 1, 1): q1 + q2 + q3 = 6 sin(t) leaves S (|.| <= 2.9) twice a period.
  std::vector<Vector> qd, qd_dot, qd_ddot;
  for (int k = 0; k < kTicks; ++k) {
    const double t = 4.0 * k * kDt;
    qd.push_back(Vector3d::Constant(2.0 * std::sin(t)));
    qd_dot.push_back(Vector3d::Constant(2.0 * std::cos(t)));
    qd_ddot.push_back(Vector3d::Constant(-2.0 * std::sin(t)));
  }
  const auto& stages = registry::safetyStages().entries();
  ASSERT_EQ(stages.size(), 5u);
  for (const SafetyStageEntry& entry : stages) {
    SCOPED_TRACE(entry.name);
    const ParameterValues defaults = entry.schema.defaults(3, "safety");
    BuiltStage built = entry.make(defaults, {linear, general, model, kDt});
    switch (entry.kind) {
      case StageKind::kNone:
        EXPECT_EQ(built.reference, nullptr);
        EXPECT_EQ(built.torque, nullptr);
        continue;
      case StageKind::kReference:
        ASSERT_NE(built.reference, nullptr);
        EXPECT_EQ(built.torque, nullptr);
        EXPECT_EQ(built.reference->typeName(), entry.name);
        EXPECT_EQ(built.reference->dof(), 3);
        break;
      case StageKind::kTorque:
        ASSERT_NE(built.torque, nullptr);
        EXPECT_EQ(built.reference, nullptr);
        EXPECT_EQ(built.torque->typeName(), entry.name);
        EXPECT_EQ(built.torque->dof(), 3);
        break;
    }
    Vector qr(3), qr_dot(3), qr_ddot(3), tau(3);
    const Vector tau_nominal = Vector3d(30, -20, 10);
    std::vector<long> statuses(8, 0);
    int active = 0;
    bool finite = true;
    {
      safetwist::testing::AllocationScope scope;
      for (int k = 0; k < kTicks; ++k) {
        if (built.reference) {
          ++statuses[static_cast<int>(
              built.reference->shape(qd[k], qd_dot[k], qd_ddot[k], qr, qr_dot, qr_ddot))];
          active += built.reference->activeCount() > 0;
          finite = finite && qr.allFinite() && qr_dot.allFinite() && qr_ddot.allFinite();
        } else {
          ++statuses[static_cast<int>(built.torque->filter(qd[k], qd_dot[k], tau_nominal, tau))];
          active += built.torque->activeCount() > 0;
          finite = finite && tau.allFinite();
        }
      }
      EXPECT_EQ(scope.count(), 0u) << "allocations in " << kTicks << " ticks";
    }
    EXPECT_TRUE(finite);
    EXPECT_EQ(statuses[static_cast<int>(Status::kOk)], kTicks);
    EXPECT_GT(active, kTicks / 10);
    EXPECT_LT(active, kTicks);
  }
}

}  // namespace
}  // namespace safetwist::safety
