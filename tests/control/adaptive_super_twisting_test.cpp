#include "safetwist/control/adaptive_super_twisting.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/control/gain_checks.hpp"
#include "safetwist/model/planar3r_lumped.hpp"

#include "support/allocation_counter.hpp"
#include "support/diagonal_model.hpp"

namespace safetwist::control {
namespace {

using testing::DiagonalModel;  // tau_i = m_i a_i + d_i v_i

AdaptiveSuperTwistingGains scalarGains(double c, double alpha, double rho, double kappa,
                                       double sigma0, double gamma0) {
  AdaptiveSuperTwistingGains g;
  g.c = Vector::Constant(1, c);
  g.alpha = Vector::Constant(1, alpha);
  g.rho = Vector::Constant(1, rho);
  g.kappa = kappa;
  g.sigma0 = sigma0;
  g.gamma0 = Vector::Constant(1, gamma0);
  return g;
}

AdaptiveSuperTwisting oneJoint(const AdaptiveSuperTwistingGains& g, double mass = 2.0,
                               double damping = 0.1) {
  return AdaptiveSuperTwisting(
      std::make_unique<DiagonalModel>(Vector::Constant(1, mass), Vector::Constant(1, damping)), g);
}

struct OneJointState {
  Vector q = Vector::Constant(1, 0.1), v = Vector::Constant(1, 0.2);
  Vector qr = Vector::Zero(1), vr = Vector::Zero(1), ar = Vector::Constant(1, 0.5);
  TrackingInput input() const { return {q, v, qr, vr, ar}; }
};

TEST(AdaptiveSuperTwisting, FirstTicksMatchHandComputedValues) {
  // Hand derivation (c = 50, alpha = 2, rho = 50, sigma0 = 0, gamma0 = 0, dt = 1e-3),
  // q = 0.1, q' = 0.2, q_r = q_r' = 0, q_r'' = 0.5, model tau = 2 a + 0.1 v:
  //   e = 0.1, e' = 0.2, sigma = 0.2 + 50 * 0.1 = 5.2
  //   tick 0: xi = 0, gamma = 0: u = -2 sqrt(5.2) = -4.560701700396552
  //           a = 0.5 - 50 * 0.2 + u = -14.060701700396552
  //           tau = 2 a + 0.1 * 0.2 = -28.101403400793104
  //           then xi = 0.001, gamma' = rho sgn(sigma) xi(0) = 0 -> gamma = 0
  //   tick 1: u as before (gamma = 0); then gamma' = 50 * 0.001 = 0.05 -> gamma = 5e-5,
  //           xi = 0.002
  //   tick 2: u = -4.560701700396552 - 5e-5 * 0.002 = -4.560701800396552
  //           gamma' = 50 * 0.002 = 0.1 -> gamma = 5e-5 + 1e-4 = 1.5e-4
  const auto gains = scalarGains(50, 2, 50, 0.01, 0.0, 0.0);
  auto controller = oneJoint(gains);
  OneJointState s;
  Vector tau(1);
  const double dt = 1e-3;

  ASSERT_EQ(controller.step(s.input(), dt, tau), Status::kOk);
  EXPECT_NEAR(controller.slidingVariable()[0], 5.2, 1e-15);
  EXPECT_NEAR(controller.slidingModeTerm()[0], -4.560701700396552, 1e-14);
  EXPECT_NEAR(tau[0], -28.101403400793104, 1e-13);
  EXPECT_NEAR(controller.signIntegral()[0], 0.001, 1e-18);
  EXPECT_EQ(controller.gamma()[0], 0.0);

  ASSERT_EQ(controller.step(s.input(), dt, tau), Status::kOk);
  EXPECT_NEAR(controller.gamma()[0], 5e-5, 1e-18);
  EXPECT_NEAR(controller.signIntegral()[0], 0.002, 1e-18);

  ASSERT_EQ(controller.step(s.input(), dt, tau), Status::kOk);
  EXPECT_NEAR(controller.slidingModeTerm()[0], -4.560701800396552, 1e-14);
  EXPECT_NEAR(controller.gammaUsed()[0], 5e-5, 1e-18);
  EXPECT_NEAR(controller.gamma()[0], 1.5e-4, 1e-17);
}

TEST(AdaptiveSuperTwisting, SignOfZeroIsZero) {
  // sigma = 0 exactly: u = 0, xi does not move, tau is the pure feed-forward 2 * 0.5.
  auto controller = oneJoint(scalarGains(50, 2, 50, 0.01, 0.0, 0.0));
  OneJointState s;
  s.q.setZero();
  s.v.setZero();
  Vector tau(1);
  ASSERT_EQ(controller.step(s.input(), 1e-3, tau), Status::kOk);
  EXPECT_EQ(controller.slidingModeTerm()[0], 0.0);
  EXPECT_EQ(controller.signIntegral()[0], 0.0);
  EXPECT_DOUBLE_EQ(tau[0], 1.0);
}

TEST(AdaptiveSuperTwisting, BoundaryLayerSwitchesBetweenGrowthAndDecay) {
  // sigma0 = 0.2. With |sigma| = 5.2 > sigma0, gamma follows rho sgn(sigma) xi; with
  // |sigma| = 0.1 < sigma0 it decays: gamma(k+1) = (1 - kappa dt) gamma(k).
  const double dt = 1e-3, kappa = 0.5;
  auto controller = oneJoint(scalarGains(50, 2, 50, kappa, 0.2, 1.0));
  OneJointState s;
  Vector tau(1);
  controller.step(s.input(), dt, tau);  // outside: gamma' = 50 * 1 * 0 = 0
  EXPECT_DOUBLE_EQ(controller.gamma()[0], 1.0);
  controller.step(s.input(), dt, tau);  // outside: gamma' = 50 * 0.001
  EXPECT_DOUBLE_EQ(controller.gamma()[0], 1.0 + dt * 50 * 0.001);
  const double before = controller.gamma()[0];
  s.q.setConstant(0.002);  // sigma = 0 + 50 * 0.002 = 0.1 < 0.2 (q' - q_r' = 0)
  s.v.setZero();
  controller.step(s.input(), dt, tau);
  EXPECT_DOUBLE_EQ(controller.gamma()[0], before * (1.0 - kappa * dt));
  // Exactly on the layer (||sigma|| = sigma0) counts as outside (eq. 22: >=).
  auto on_layer = oneJoint(scalarGains(1, 2, 50, kappa, 0.2, 1.0));
  s.q.setConstant(0.2);  // sigma = 1 * 0.2
  on_layer.step(s.input(), dt, tau);
  on_layer.step(s.input(), dt, tau);
  EXPECT_DOUBLE_EQ(on_layer.gamma()[0], 1.0 + dt * 50 * 0.001);
}

TEST(AdaptiveSuperTwisting, LawAsPrintedLetsGammaGoNegativeAndTheGuardStopsIt) {
  // xi builds up positive while sigma > 0; when sigma turns negative, gamma' = -rho xi < 0
  // until xi changes sign. By hand (rho = 50, dt = 1e-3): 10 ticks with sigma > 0 give
  // gamma = rho dt^2 (0 + 1 + ... + 9) = 2.25e-3 and xi = 0.01; 10 ticks with sigma < 0 use
  // xi = 0.010, 0.009, ..., 0.001, so gamma = 2.25e-3 - rho dt * 0.055 = -5e-4.
  const double dt = 1e-3;
  auto printed = oneJoint(scalarGains(50, 2, 50, 0.01, 0.0, 0.0));
  auto guard_gains = scalarGains(50, 2, 50, 0.01, 0.0, 0.0);
  guard_gains.gamma_min = 0.0;
  auto guarded = oneJoint(guard_gains);
  OneJointState s;
  Vector tau(1);
  for (int k = 0; k < 10; ++k) {
    printed.step(s.input(), dt, tau);
    guarded.step(s.input(), dt, tau);
  }
  s.q = -s.q;
  s.v = -s.v;
  for (int k = 0; k < 10; ++k) {
    printed.step(s.input(), dt, tau);
    guarded.step(s.input(), dt, tau);
  }
  EXPECT_NEAR(printed.gamma()[0], -5e-4, 1e-15);
  EXPECT_EQ(guarded.gamma()[0], 0.0);
}

TEST(AdaptiveSuperTwisting, FixedGainModeKeepsGamma) {
  auto gains = scalarGains(50, 2, 50, 0.01, 0.0, 3.0);
  gains.adapt = false;
  auto controller = oneJoint(gains);
  OneJointState s;
  Vector tau(1);
  for (int k = 0; k < 100; ++k) controller.step(s.input(), 1e-3, tau);
  EXPECT_EQ(controller.gamma()[0], 3.0);
  // u = -alpha sqrt|sigma| sgn(sigma) - gamma xi with xi = 99 dt at the last tick.
  EXPECT_NEAR(controller.slidingModeTerm()[0], -2 * std::sqrt(5.2) - 3.0 * 0.099, 1e-12);
}

TEST(AdaptiveSuperTwisting, ResetRestoresInitialState) {
  auto controller = oneJoint(scalarGains(50, 2, 50, 0.01, 0.0, 0.5));
  OneJointState s;
  Vector tau(1);
  for (int k = 0; k < 10; ++k) controller.step(s.input(), 1e-3, tau);
  controller.reset();
  EXPECT_EQ(controller.signIntegral()[0], 0.0);
  EXPECT_EQ(controller.gamma()[0], 0.5);
}

TEST(AdaptiveSuperTwisting, NonFiniteInputGivesZeroTorqueAndStatus) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int field = 0; field < 5; ++field) {
    for (double bad : {nan, inf, -inf}) {
      auto controller = oneJoint(scalarGains(50, 2, 50, 0.01, 0.0, 0.0));
      OneJointState s;
      Vector tau(1);
      controller.step(s.input(), 1e-3, tau);
      const double gamma_before = controller.gamma()[0];
      Vector* fields[] = {&s.q, &s.v, &s.qr, &s.vr, &s.ar};
      (*fields[field])[0] = bad;
      EXPECT_EQ(controller.step(s.input(), 1e-3, tau), Status::kNonFiniteInput);
      EXPECT_EQ(tau[0], 0.0);
      EXPECT_EQ(controller.gamma()[0], gamma_before);
      EXPECT_EQ(controller.nonFiniteEvents(), 1);
    }
  }
  auto controller = oneJoint(scalarGains(50, 2, 50, 0.01, 0.0, 0.0));
  OneJointState s;
  Vector tau(1);
  EXPECT_EQ(controller.step(s.input(), nan, tau), Status::kInvalidPeriod);
  EXPECT_EQ(controller.step(s.input(), -1e-3, tau), Status::kInvalidPeriod);
}

TEST(AdaptiveSuperTwisting, AHugePeriodNoLongerPoisonsTheGain) {
  // dt = 1e308 used to return ok, leave xi = 1e308 and then gamma near 5e306, after which
  // every clean tick gave tau = 0 with non_finite_output until reset().
  auto controller = oneJoint(scalarGains(50, 2, 50, 0.01, 0.0, 0.0));
  auto twin = oneJoint(scalarGains(50, 2, 50, 0.01, 0.0, 0.0));
  OneJointState s;
  Vector tau(1), tau_twin(1);
  ASSERT_EQ(controller.step(s.input(), 1e-3, tau), Status::kOk);
  ASSERT_EQ(twin.step(s.input(), 1e-3, tau_twin), Status::kOk);
  const Vector xi = controller.signIntegral(), gamma = controller.gamma();
  EXPECT_EQ(controller.step(s.input(), 1e308, tau), Status::kInvalidPeriod);
  EXPECT_EQ(controller.step(s.input(), 1e308, tau), Status::kInvalidPeriod);
  EXPECT_EQ(controller.signIntegral(), xi);
  EXPECT_EQ(controller.gamma(), gamma);
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(controller.step(s.input(), 1e-3, tau), Status::kOk);
    ASSERT_EQ(twin.step(s.input(), 1e-3, tau_twin), Status::kOk);
    EXPECT_EQ(tau, tau_twin);
    EXPECT_NE(tau[0], 0.0);
  }
}

TEST(AdaptiveSuperTwisting, AStateUpdateThatWouldOverflowKeepsTheState) {
  // rho = 1e308 is a finite gain, but the second update gives gamma = 1e308 with xi = 2:
  // the next output's integral term gamma xi would be inf. The tick reports
  // non_finite_state with tau = 0 and keeps xi and gamma, so a tick that shrinks xi again
  // (sigma < 0) can go on.
  auto controller = oneJoint(scalarGains(50, 2, 1e308, 0.01, 0.0, 0.0));
  OneJointState s;  // sigma = 0.2 + 50 * 0.1 > 0
  Vector tau(1);
  ASSERT_EQ(controller.step(s.input(), 1.0, tau), Status::kOk);  // xi = 1, gamma = 0
  EXPECT_EQ(controller.signIntegral()[0], 1.0);
  EXPECT_EQ(controller.gamma()[0], 0.0);
  tau.setConstant(7.0);
  EXPECT_EQ(controller.step(s.input(), 1.0, tau), Status::kNonFiniteState);
  EXPECT_EQ(tau[0], 0.0);
  EXPECT_EQ(controller.signIntegral()[0], 1.0);
  EXPECT_EQ(controller.gamma()[0], 0.0);
  EXPECT_EQ(controller.nonFiniteEvents(), 1);
  EXPECT_EQ(toString(Status::kNonFiniteState), "non_finite_state");
  OneJointState below = s;
  below.q[0] = -0.1;
  below.v[0] = -0.2;  // sigma < 0: xi = 0, gamma = -1e308, gamma xi = 0
  EXPECT_EQ(controller.step(below.input(), 1.0, tau), Status::kOk);
  EXPECT_TRUE(std::isfinite(tau[0]));
  EXPECT_EQ(controller.signIntegral()[0], 0.0);
  EXPECT_EQ(controller.gamma()[0], -1e308);
}

TEST(AdaptiveSuperTwistingGains, PaperRejectsAJointCountOutsideOneToMaxJoints) {
  for (int dof : {-1, 0, kMaxJoints + 1}) {
    try {
      AdaptiveSuperTwistingGains::defaults(dof);
      ADD_FAILURE() << dof;
    } catch (const ConfigError& error) {
      EXPECT_EQ(std::string(error.what()), "AdaptiveSuperTwistingGains::defaults: expected 1 to " +
                                               std::to_string(kMaxJoints) + " joints, got " +
                                               std::to_string(dof));
    }
  }
  EXPECT_EQ(AdaptiveSuperTwistingGains::defaults(1).alpha.size(), 1);
  EXPECT_EQ(AdaptiveSuperTwistingGains::defaults(kMaxJoints).rho.size(), kMaxJoints);
}

TEST(AdaptiveSuperTwisting, NonFiniteModelOutputIsReplacedByZeroTorque) {
  // A model whose mass is infinite makes tau non-finite for any nonzero acceleration.
  AdaptiveSuperTwisting controller(
      std::make_unique<DiagonalModel>(Vector::Constant(1, std::numeric_limits<double>::infinity()),
                                      Vector::Zero(1)),
      scalarGains(50, 2, 50, 0.01, 0.0, 0.0));
  OneJointState s;
  Vector tau(1);
  EXPECT_EQ(controller.step(s.input(), 1e-3, tau), Status::kNonFiniteOutput);
  EXPECT_EQ(tau[0], 0.0);
}

TEST(AdaptiveSuperTwisting, ComputedTorqueUsesTheModelsInverseDynamics) {
  // On the paper's robot with e = 0 the sliding term vanishes and tau = RNEA(q, q', q_r'').
  auto robot = std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::kPaperTheta,
                                                       Eigen::Vector3d::Constant(2.6e-4));
  model::Planar3rLumped reference(model::Planar3rLumped::kPaperTheta,
                                  Eigen::Vector3d::Constant(2.6e-4));
  AdaptiveSuperTwisting controller(std::move(robot), AdaptiveSuperTwistingGains::defaults(3));
  const Vector q = (Vector(3) << 0.3, -0.7, 1.1).finished();
  const Vector v = (Vector(3) << 0.5, 0.2, -0.4).finished();
  const Vector a = (Vector(3) << -1.0, 2.0, 0.5).finished();
  Vector tau(3), expected(3);
  ASSERT_EQ(controller.step({q, v, q, v, a}, 1e-3, tau), Status::kOk);
  reference.inverseDynamics(q, v, a, expected);
  EXPECT_LT((tau - expected).norm(), 1e-12 * expected.norm());
}

TEST(AdaptiveSuperTwisting, StepAllocatesNothing) {
  auto robot = std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::kPaperTheta,
                                                       Eigen::Vector3d::Constant(2.6e-4));
  auto gains = AdaptiveSuperTwistingGains::defaults(3);
  gains.gamma_min = 0.0;
  AdaptiveSuperTwisting controller(std::move(robot), gains);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector> inputs;
  inputs.reserve(std::size_t{5} * 200);
  for (int k = 0; k < 5 * 200; ++k)
    inputs.push_back(Vector::NullaryExpr(3, [&] { return u(rng); }));
  Vector tau(3);
  std::size_t allocations = 0;
  {
    testing::AllocationScope scope;
    for (std::size_t k = 0; k < 200; ++k) {
      controller.step({inputs[5 * k], inputs[5 * k + 1], inputs[5 * k + 2], inputs[5 * k + 3],
                       inputs[5 * k + 4]},
                      1e-3, tau);
    }
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
}

TEST(AllocationCounter, CatchesEigenAndOperatorNewAllocations) {
  // The counter must see what it is meant to catch, or StepAllocatesNothing proves nothing.
  std::size_t eigen = 0, plain = 0;
  {
    testing::AllocationScope scope;
    Vector v = Vector::Zero(64);
    eigen = scope.count();
    EXPECT_EQ(v.size(), 64);
  }
  {
    testing::AllocationScope scope;
    auto p = std::make_unique<double[]>(16);
    plain = scope.count();
    p[0] = 1.0;
  }
  EXPECT_GE(eigen, 1u);
  EXPECT_GE(plain, 1u);
}

TEST(AdaptiveSuperTwisting, ConstructorRejectsBadGains) {
  auto make = [](const AdaptiveSuperTwistingGains& g) { return oneJoint(g); };
  auto base = scalarGains(50, 2, 50, 0.01, 0.2, 0.0);
  auto expectThrow = [&](const AdaptiveSuperTwistingGains& g, const char* needle) {
    try {
      make(g);
      FAIL() << "expected ConfigError mentioning " << needle;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  auto g = base;
  g.c = Vector::Constant(1, 0.0);
  expectThrow(g, "controller.c");
  g = base;
  g.alpha = Vector::Constant(2, 1.0);
  expectThrow(g, "alpha");
  g = base;
  g.alpha[0] = -1.0;
  expectThrow(g, "alpha");
  g = base;
  g.rho[0] = -1.0;
  expectThrow(g, "rho");
  g = base;
  g.kappa = -0.1;
  expectThrow(g, "kappa");
  g = base;
  g.sigma0 = std::numeric_limits<double>::quiet_NaN();
  expectThrow(g, "sigma0");
  g = base;
  g.gamma0 = Vector::Constant(2, 0.0);
  expectThrow(g, "gamma0");
  g = base;
  g.gamma_min = 1.0;
  expectThrow(g, "gamma_min");
}

}  // namespace
}  // namespace safetwist::control
