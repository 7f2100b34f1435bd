// CbfQpFilter: settings validation, tau == tau_nom when no condition binds, single- and
// two-joint cases derived by hand, the singular-model and non-finite fallbacks, and a
// closed loop on the paper's 3R arm (perfect model, local RK4) in which the filter keeps
// h(q) >= -(bound derived from the sampling) while the same loop without it violates.

#include "safetwist/safety/cbf_qp_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/safety/position_barrier.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"

#include "safety/safety_test_support.hpp"
#include "support/diagonal_model.hpp"

namespace safetwist::safety {
namespace {

using testing::paperConstraints;

using Eigen::Vector2d;
using Eigen::Vector3d;
using testing::DiagonalModel;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::unique_ptr<model::Planar3rLumped> paperModel() {
  return std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::paper());
}

// One joint, q <= 1 tightened by 0.1: h = 0.9 - q; M = 2, bias = 0.5 v.
LinearConstraintSet singleJointConstraint() {
  return LinearConstraintSet(1, {{Vector::Constant(1, 1.0), -1.0, 0.1}});
}
std::unique_ptr<DiagonalModel> singleJointModel() {
  return std::make_unique<DiagonalModel>(Vector::Constant(1, 2.0), Vector::Constant(1, 0.5));
}

std::string messageOf(const CbfQpSettings& settings) {
  try {
    CbfQpFilter filter(paperConstraints(), paperModel(), settings);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CbfQpFilterSettings, DefaultsAndValidation) {
  const CbfQpSettings defaults = CbfQpSettings::defaults();
  EXPECT_EQ(defaults.k0, 100.0);  // lambda^2, lambda = 10/s
  EXPECT_EQ(defaults.k1, 20.0);   // 2 lambda
  EXPECT_EQ(defaults.relaxation_weight, 1e6);
  const CbfQpSettings five = CbfQpSettings::withRate(5.0);
  EXPECT_EQ(five.k0, 25.0);
  EXPECT_EQ(five.k1, 10.0);

  CbfQpSettings s = defaults;
  s.k0 = 0.0;
  EXPECT_NE(messageOf(s).find("safety.k0"), std::string::npos) << messageOf(s);
  s = defaults;
  s.k1 = kNaN;
  EXPECT_NE(messageOf(s).find("safety.k1"), std::string::npos) << messageOf(s);
  s = defaults;
  s.k1 = 19.0;  // 361 < 400: complex roots
  EXPECT_NE(messageOf(s).find("safety.k1: expected k1^2 >= 4 k0"), std::string::npos)
      << messageOf(s);
  s = defaults;
  s.relaxation_weight = -1.0;
  EXPECT_NE(messageOf(s).find("safety.relaxation_weight"), std::string::npos) << messageOf(s);
  EXPECT_EQ(messageOf(defaults), "");

  EXPECT_THROW(CbfQpFilter(paperConstraints(), nullptr), ConfigError);
  EXPECT_THROW(CbfQpFilter(singleJointConstraint(), paperModel()), ConfigError);  // dof 3 vs 1
  EXPECT_THROW(CbfQpFilter(singleJointConstraint(),
                           std::make_unique<DiagonalModel>(Vector::Zero(1), Vector::Zero(1))),
               ConfigError);  // M(0) = 0 is not positive definite
}

// The settings' joint limits join those of the constraint set: the tighter per joint, one
// number for every joint; a bad one is a ParameterError naming the key and the joint.
TEST(CbfQpFilterSettings, JointLimitsJoinTheConstraintSet) {
  ReferenceConstraintSet set(paperConstraints());
  set.setVelocityLimits(Vector3d(2, 2, 2));
  CbfQpSettings settings = CbfQpSettings::defaults();
  settings.velocity_limit = Vector3d(1, 3, 5);
  settings.acceleration_limit = Vector::Constant(1, 7.0);
  const CbfQpFilter filter(set, paperModel(), settings);
  EXPECT_EQ(filter.allConstraints().velocityLimits(), Vector3d(1, 2, 2));
  EXPECT_EQ(filter.allConstraints().accelerationLimits(), Vector3d(7, 7, 7));
  EXPECT_EQ(filter.settings().acceleration_limit, Vector3d(7, 7, 7));  // broadcast
  EXPECT_EQ(filter.conditionMatrix().rows(), 2 + 2 * 3 + 2 * 3);
  settings.velocity_limit = Vector3d(1, -3, 5);
  try {
    CbfQpFilter rejected(set, paperModel(), settings);
    ADD_FAILURE() << "expected a ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "safety.velocity_limit");
    EXPECT_EQ(e.index(), 2);
    EXPECT_EQ(e.hint(), "omit the key for no limit");
  }
  // Without limits in the settings the set's own are kept.
  EXPECT_EQ(CbfQpFilter(set, paperModel()).allConstraints().velocityLimits(), Vector3d(2, 2, 2));
}

TEST(CbfQpFilter, InactiveConditionsLeaveTheTorqueUnchangedBitForBit) {
  CbfQpFilter filter(paperConstraints(), paperModel());
  EXPECT_STREQ(filter.typeName(), "cbf_qp");
  EXPECT_EQ(filter.dof(), 3);
  const Vector q = Vector3d(0.3, -0.2, 0.4), v = Vector3d(0.5, 0.1, -0.3);
  const Vector tau_nom = Vector3d(0.123456789, -1.0 / 3.0, 2.0e-3);
  Vector tau(3);
  ASSERT_EQ(filter.filter(q, v, tau_nom, tau), Status::kOk);
  EXPECT_EQ(tau, tau_nom);
  EXPECT_EQ(filter.activeCount(), 0);
  EXPECT_EQ(filter.multipliers(), Vector::Zero(2));
  EXPECT_DOUBLE_EQ(filter.barrierValues()(0), 2.9 - 0.5);  // -(q1+q2+q3 - 3 + 0.1)
  EXPECT_DOUBLE_EQ(filter.barrierValues()(1), 2.9 + 0.5);
  // The conditions hold with room: G tau_nom < g.
  EXPECT_LT((filter.conditionMatrix() * tau_nom - filter.conditionBound()).maxCoeff(), 0.0);
}

TEST(CbfQpFilter, SingleJointCaseDerivedByHand) {
  // q = 0.5, q' = 1: h = 0.4, h' = -1. G = 1/M = 0.5, bias = 0.5, so (3):
  //   g = 0.5 * 0.5 - 20 * 1 - 100 * (0.5 - 0.9) = 0.25 - 20 + 40 = 20.25,  tau <= 40.5.
  // tau_nom = 100 -> tau = 40.5, lambda = (100 - 40.5) / 0.5 = 119. Check of (2) with
  // q'' = (40.5 - 0.5) / 2 = 20: h'' + 20 h' + 100 h = -20 - 20 + 40 = 0 (on the boundary).
  CbfQpFilter filter(singleJointConstraint(), singleJointModel());
  const Vector q = Vector::Constant(1, 0.5), v = Vector::Constant(1, 1.0);
  Vector tau(1);
  ASSERT_EQ(filter.filter(q, v, Vector::Constant(1, 100.0), tau), Status::kOk);
  EXPECT_NEAR(tau(0), 40.5, 1e-13);
  EXPECT_NEAR(filter.conditionMatrix()(0, 0), 0.5, 1e-16);
  EXPECT_NEAR(filter.conditionBound()(0), 20.25, 1e-13);
  EXPECT_NEAR(filter.multipliers()(0), 119.0, 1e-11);
  EXPECT_NEAR(filter.barrierValues()(0), 0.4, 1e-16);
  EXPECT_EQ(filter.activeCount(), 1);
  // A torque that already satisfies (3) passes through, also the boundary value itself.
  ASSERT_EQ(filter.filter(q, v, Vector::Constant(1, -7.0), tau), Status::kOk);
  EXPECT_EQ(tau(0), -7.0);
  EXPECT_EQ(filter.activeCount(), 0);
}

TEST(CbfQpFilter, TwoJointDiagonalCaseDerivedByHand) {
  // M = diag(2, 4), bias = (0.5 q1', 1 q2'), constraint q1 + q2 <= 1 - 0.1.
  // q = (0.2, 0.3), q' = (1, -0.5): h = 0.4, w^T q' = 0.5, bias = (0.5, -0.5).
  //   G = (1/2, 1/4), G bias = 0.125, g = 0.125 - 20 * 0.5 + 100 * 0.4 = 30.125.
  // tau_nom = (100, 40): G tau_nom = 60 > g, so tau is its projection onto G tau = g:
  //   lambda = (60 - 30.125) / ||G||^2 = 29.875 / 0.3125 = 95.6,
  //   tau = tau_nom - lambda G = (100 - 47.8, 40 - 23.9) = (52.2, 16.1).
  CbfQpFilter filter(LinearConstraintSet(2, {{Vector2d(1, 1), -1.0, 0.1}}),
                     std::make_unique<DiagonalModel>(Vector2d(2, 4), Vector2d(0.5, 1.0)));
  Vector tau(2);
  ASSERT_EQ(filter.filter(Vector2d(0.2, 0.3), Vector2d(1, -0.5), Vector2d(100, 40), tau),
            Status::kOk);
  EXPECT_NEAR(tau(0), 52.2, 1e-12);
  EXPECT_NEAR(tau(1), 16.1, 1e-12);
  EXPECT_NEAR(filter.conditionBound()(0), 30.125, 1e-13);
  EXPECT_NEAR(filter.multipliers()(0), 95.6, 1e-11);
}

TEST(CbfQpFilter, AccelerationMetricCorrectsOnlyAlongTheNormalByHand) {
  // The state of the case above with the acceleration metric (4a):
  //   g_a = -20 * 0.5 + 100 * 0.4 = 30, a_nom = M^-1 (tau_nom - bias) = (49.75, 10.125),
  //   w^T a_nom = 59.875 > 30: lambda = 29.875 / ||w||^2 = 14.9375,
  //   a = a_nom - lambda w = (34.8125, -4.8125), tau = M a + bias = (70.125, -19.75).
  CbfQpSettings settings = CbfQpSettings::defaults();
  settings.metric = CbfQpMetric::kAcceleration;
  auto model = std::make_unique<DiagonalModel>(Vector2d(2, 4), Vector2d(0.5, 1.0));
  CbfQpFilter filter(LinearConstraintSet(2, {{Vector2d(1, 1), -1.0, 0.1}}), std::move(model),
                     settings);
  Vector tau(2);
  ASSERT_EQ(filter.filter(Vector2d(0.2, 0.3), Vector2d(1, -0.5), Vector2d(100, 40), tau),
            Status::kOk);
  EXPECT_NEAR(tau(0), 70.125, 1e-12);
  EXPECT_NEAR(tau(1), -19.75, 1e-12);
  EXPECT_NEAR(filter.conditionBound()(0), 30.0, 1e-13);
  EXPECT_NEAR(filter.multipliers()(0), 14.9375, 1e-12);
  // Both metrics meet the same condition (2) with equality, at different torques: the
  // acceleration change is along w = (1, 1) here, and not with the torque metric, whose
  // tau (52.2, 16.1) gives a - a_nom = (-23.9, -6.0) (hand values of the case above).
  const Vector2d a((tau(0) - 0.5) / 2, (tau(1) + 0.5) / 4);
  EXPECT_NEAR((a - Vector2d(49.75, 10.125)).normalized().dot(Vector2d(1, 1).normalized()), -1.0,
              1e-12);
  EXPECT_NEAR(a.sum(), 30.0, 1e-12);
}

TEST(CbfQpFilter, VelocityLimitAndBarrierRowsByHand) {
  // One joint, M = 2, bias = 0.5 v, no position constraint, |q'| <= 1, k1 = 20:
  // q' = 0.9: q'' <= 20 (1 - 0.9) = 2, i.e. (1/2) tau <= 2 + (1/2) 0.45: tau <= 4.45.
  ReferenceConstraintSet limits(1);
  limits.setVelocityLimits(Vector::Constant(1, 1.0));
  CbfQpFilter filter(limits, singleJointModel());
  Vector tau(1);
  ASSERT_EQ(filter.filter(Vector::Constant(1, 0.0), Vector::Constant(1, 0.9),
                          Vector::Constant(1, 10.0), tau),
            Status::kOk);
  EXPECT_NEAR(tau(0), 4.45, 1e-12);
  // The mirror row: q' = -0.9 needs q'' >= -20 (1 - 0.9) = -2: tau >= 2 (-2) + 0.5 (-0.9)
  // = -4.45.
  ASSERT_EQ(filter.filter(Vector::Constant(1, 0.0), Vector::Constant(1, -0.9),
                          Vector::Constant(1, -10.0), tau),
            Status::kOk);
  EXPECT_NEAR(tau(0), -4.45, 1e-12);
  // A barrier: the tip of a 1-link arm of length 1 below y = 0.5, h = 0.5 - sin q,
  // g = -cos q, c = q'^T Hess h q' = sin q q'^2 (hand-derived row).
  ReferenceConstraintSet wall(1);
  wall.addBarrier(PlanarTipHalfPlaneBarrier(Vector::Constant(1, 1.0), Vector2d(0, 1), 0.5));
  CbfQpFilter barrier_filter(wall, singleJointModel());
  const double q = 0.3, v = 0.7;
  ASSERT_EQ(barrier_filter.filter(Vector::Constant(1, q), Vector::Constant(1, v),
                                  Vector::Constant(1, 50.0), tau),
            Status::kOk);
  // cos q q'' <= sin q v^2 - 20 cos q v + 100 (0.5 - sin q); q'' = (tau - 0.5 v) / 2.
  const double a_max =
      (std::sin(q) * v * v - 20.0 * std::cos(q) * v + 100.0 * (0.5 - std::sin(q))) / std::cos(q);
  EXPECT_NEAR(tau(0), 2.0 * a_max + 0.5 * v, 1e-10);
  EXPECT_NEAR(barrier_filter.barrierValues()(0), 0.5 - std::sin(q), 1e-15);
}

TEST(CbfQpFilter, SingularModelUsesTheLastPositiveDefiniteFactor) {
  auto owned = singleJointModel();
  DiagonalModel* model = owned.get();  // the filter owns it; the test changes its mass
  CbfQpFilter filter(singleJointConstraint(), std::move(owned));
  Vector tau(1);
  ASSERT_EQ(filter.filter(Vector::Constant(1, 0.5), Vector::Constant(1, 1.0),
                          Vector::Constant(1, 100.0), tau),
            Status::kOk);
  // M = 0, then M = NaN: the factor of M = 2 is used with the current state. q = 0.6,
  // q' = 0.5: bias = 0.25, g = 0.5 * 0.25 - 20 * 0.5 + 100 * 0.3 = 20.125, tau <= 40.25.
  const Vector q = Vector::Constant(1, 0.6), v = Vector::Constant(1, 0.5);
  for (const double bad_mass : {0.0, -1.0, kNaN}) {
    model->masses(0) = bad_mass;
    ASSERT_EQ(filter.filter(q, v, Vector::Constant(1, 100.0), tau), Status::kSingularMatrix)
        << bad_mass;
    EXPECT_NEAR(tau(0), 40.25, 1e-13) << bad_mass;
  }
  EXPECT_EQ(filter.singularCount(), 3);
  // A good mass again (M = 4): G = 0.25, g = 0.0625 - 10 + 30 = 20.0625, tau <= 80.25.
  model->masses(0) = 4.0;
  ASSERT_EQ(filter.filter(q, v, Vector::Constant(1, 100.0), tau), Status::kOk);
  EXPECT_NEAR(tau(0), 80.25, 1e-12);
}

TEST(CbfQpFilter, NonFiniteAndWrongSizedInputsGiveFiniteDocumentedOutputs) {
  auto owned = singleJointModel();
  DiagonalModel* model = owned.get();
  CbfQpFilter filter(singleJointConstraint(), std::move(owned));
  const Vector one = Vector::Constant(1, 1.0), tau_nom = Vector::Constant(1, 100.0);
  Vector tau(1);
  EXPECT_EQ(filter.filter(Vector::Constant(1, kNaN), one, tau_nom, tau), Status::kNonFiniteInput);
  EXPECT_EQ(tau(0), 100.0);  // nothing can be checked without the state: tau_nom
  EXPECT_EQ(filter.filter(one, Vector::Constant(1, INFINITY), tau_nom, tau),
            Status::kNonFiniteInput);
  EXPECT_EQ(tau(0), 100.0);
  EXPECT_EQ(filter.filter(one, one, Vector::Constant(1, kNaN), tau), Status::kNonFiniteInput);
  EXPECT_EQ(tau(0), 0.0);
  // bias = damping * v overflows: kNonFiniteOutput, tau = tau_nom.
  model->damping(0) = 1e308;
  EXPECT_EQ(filter.filter(one, Vector::Constant(1, 10.0), tau_nom, tau), Status::kNonFiniteOutput);
  EXPECT_EQ(tau(0), 100.0);
  model->damping(0) = 0.5;
  // Huge but finite state: the bound g overflows.
  EXPECT_EQ(filter.filter(Vector::Constant(1, -1e307), one, tau_nom, tau),
            Status::kNonFiniteOutput);
  EXPECT_TRUE(tau.allFinite());
  Vector tau2(2);
  EXPECT_EQ(filter.filter(one, one, Vector::Constant(2, 1.0), tau), Status::kSizeMismatch);
  EXPECT_EQ(tau(0), 0.0);
  EXPECT_EQ(filter.filter(one, one, tau_nom, tau2), Status::kSizeMismatch);
  // After all that, a normal call works and tau may alias tau_nom.
  Vector in_out = tau_nom;
  ASSERT_EQ(filter.filter(Vector::Constant(1, 0.5), one, in_out, in_out), Status::kOk);
  EXPECT_NEAR(in_out(0), 40.5, 1e-13);
}

TEST(CbfQpFilter, CloneIsIndependentAndUsableThroughTheInterface) {
  auto owned = singleJointModel();
  DiagonalModel* model = owned.get();
  CbfQpFilter filter(singleJointConstraint(), std::move(owned));
  std::unique_ptr<TorqueStage> copy = filter.clone();
  model->masses(0) = 4.0;  // changes the original's model only
  Vector tau(1);
  ASSERT_EQ(copy->filter(Vector::Constant(1, 0.5), Vector::Constant(1, 1.0),
                         Vector::Constant(1, 100.0), tau),
            Status::kOk);
  EXPECT_NEAR(tau(0), 40.5, 1e-13);  // M = 2 in the copy
  EXPECT_STREQ(copy->typeName(), "cbf_qp");
  EXPECT_EQ(copy->activeCount(), 1);
}

// Closed loop on the paper's arm with a perfect model. The nominal controller is computed
// torque to q* = (2, 2, 2) (q1 + q2 + q3 = 6, beyond the bound 2.9 of S); the plant is
// integrated by RK4 with the torque held over each 1 ms tick (4 substeps of 0.25 ms).
//
// The bound. Let E_i(t) = h_i'' + k1 h_i' + k0 h_i along the sampled-data trajectory. The
// QP makes E_i(t_k) >= 0 at every tick (exactly, since the model is the plant); within tick
// k the torque is held while the state moves, so E_i(t) >= E_i(t_k) - L_ki dt with L_ki the
// largest |dE_i/dt| in the tick. With k1 = 2 lambda, k0 = lambda^2 the impulse response of
// 1 / (s + lambda)^2 is t e^{-lambda t} >= 0 with integral 1 / k0, so from h(0) > 0,
// h'(0) + lambda h(0) > 0 (q(0) = q'(0) = 0):
//     h_i(t) >= -D / k0,   D = max_k max_i max(0, L_ki dt - E_i(t_k)).
// L_ki is taken as the largest |E_i(t_{j+1}) - E_i(t_j)| / (dt/4) between the substeps.
struct LoopResult {
  double min_barrier = std::numeric_limits<double>::infinity();            // min_t min_i h_i(q(t))
  double min_sampled_condition = std::numeric_limits<double>::infinity();  // min_k E(t_k)
  double max_deficit = 0.0;    // max_t max(0, -E(t)) on the substep grid
  double deficit_bound = 0.0;  // D
  double final_barrier = 0.0;  // h_0(q(T))
  long infeasible = 0;
};

LoopResult runPaperLoop(bool filtered) {
  constexpr double kDt = 1e-3, kDuration = 3.0, kKp = 25.0, kKd = 10.0;
  constexpr int kSubsteps = 4;
  const LinearConstraintSet set = paperConstraints();
  const CbfQpSettings settings = CbfQpSettings::defaults();
  CbfQpFilter filter(set, paperModel(), settings);
  model::Planar3rLumped plant = model::Planar3rLumped::paper();
  model::Planar3rLumped controller_model = model::Planar3rLumped::paper();
  const Vector q_star = Vector3d(2, 2, 2);
  Vector q = Vector::Zero(3), v = Vector::Zero(3), tau_nom(3), tau(3), a(3), a_des(3);
  const Matrix& W = set.normals();
  const Vector& c = set.tightenedOffsets();
  // E_i = -w_i^T q'' - k1 w_i^T q' - k0 (w_i^T q + c_i), q'' from the plant.
  auto condition = [&](const Vector& qq, const Vector& vv, const Vector& torque) {
    plant.forwardDynamics(qq, vv, torque, a);
    return Vector(-W * a - settings.k1 * W * vv - settings.k0 * (W * qq + c));
  };
  auto derivative = [&](const Vector& qq, const Vector& vv, Vector& dq, Vector& dv) {
    dq = vv;
    plant.forwardDynamics(qq, vv, tau, dv);
  };
  LoopResult result;
  const int ticks = static_cast<int>(std::lround(kDuration / kDt));
  for (int k = 0; k < ticks; ++k) {
    a_des = kKp * (q_star - q) - kKd * v;
    controller_model.inverseDynamics(q, v, a_des, tau_nom);
    if (filtered) {
      const Status status = filter.filter(q, v, tau_nom, tau);
      EXPECT_TRUE(status == Status::kOk || status == Status::kInfeasible) << toString(status);
    } else {
      tau = tau_nom;
    }
    const Vector e_tick = condition(q, v, tau);
    result.min_sampled_condition = std::min(result.min_sampled_condition, e_tick.minCoeff());
    Vector e_prev = e_tick, rate = Vector::Zero(2);
    const double h = kDt / kSubsteps;
    for (int sub = 0; sub < kSubsteps; ++sub) {  // RK4, tau held
      Vector k1q(3), k1v(3), k2q(3), k2v(3), k3q(3), k3v(3), k4q(3), k4v(3);
      derivative(q, v, k1q, k1v);
      derivative(q + 0.5 * h * k1q, v + 0.5 * h * k1v, k2q, k2v);
      derivative(q + 0.5 * h * k2q, v + 0.5 * h * k2v, k3q, k3v);
      derivative(q + h * k3q, v + h * k3v, k4q, k4v);
      q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
      v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      const Vector e = condition(q, v, tau);
      rate = rate.cwiseMax((e - e_prev).cwiseAbs() / h);
      result.max_deficit = std::max(result.max_deficit, -e.minCoeff());
      e_prev = e;
      result.min_barrier = std::min(result.min_barrier, (-(W * q + c)).minCoeff());
    }
    result.deficit_bound =
        std::max(result.deficit_bound, (rate * kDt - e_tick).cwiseMax(0.0).maxCoeff());
  }
  result.final_barrier = -(W.row(0).dot(q) + c(0));
  result.infeasible = filter.infeasibleCount();
  return result;
}

TEST(CbfQpFilterClosedLoop, KeepsTheBarrierOnThePaperArmWithinTheSamplingBound) {
  const LoopResult filtered = runPaperLoop(true);
  const double k0 = CbfQpSettings::defaults().k0;
  const double bound = filtered.deficit_bound / k0;
  // The QP's own condition at every tick (model = plant): E(t_k) >= 0 to rounding.
  EXPECT_GE(filtered.min_sampled_condition, -1e-9);
  // Within a tick E falls at most to E(t_k) - L dt, and h stays above -D / k0.
  EXPECT_LE(filtered.max_deficit, filtered.deficit_bound);
  EXPECT_GE(filtered.min_barrier, -bound);
  // The bound is meaningful: the sampling loss is smaller than the margin delta = 0.1, so
  // the hard constraint phi_0 = q1 + q2 + q3 - 3 = -h_0 - 0.1 <= 0 is kept with room. (The bound
  // treats the worst in-tick deficit as lasting forever; the observed min h is far above.)
  EXPECT_LT(bound, 0.1);
  EXPECT_EQ(filtered.infeasible, 0);
  // Not conservative: the arm settles on the boundary of S (h -> 0), not far inside it.
  EXPECT_LT(filtered.final_barrier, 1e-2);
  std::printf(
      "[ info ] filtered: min h = %.3g, bound -D/k0 = %.3g, max deficit %.3g, "
      "final h = %.3g\n",
      filtered.min_barrier, -bound, filtered.max_deficit, filtered.final_barrier);

  const LoopResult unfiltered = runPaperLoop(false);
  EXPECT_LT(unfiltered.min_barrier, -1.0);  // q1+q2+q3 -> 6: h -> 2.9 - 6 = -3.1
}

}  // namespace
}  // namespace safetwist::safety
