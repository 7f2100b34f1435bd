// Hand-computed values of the baseline tracking laws of issue 3 (Shtessel-Taleb-Plestan
// adaptive super-twisting, first-order sliding mode, computed-torque PD) on a pendulum whose
// inverse dynamics is known in closed form. The contract shared by every law (reset, clone,
// non-finite input, sizes, allocations) is in tracking_controller_test.cpp.

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/control/computed_torque_pd.hpp"
#include "safetwist/control/shtessel_adaptive_super_twisting.hpp"
#include "safetwist/control/sliding_mode_controller.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/model/planar_arm.hpp"

#include "support/random.hpp"

namespace safetwist::control {
namespace {

// One link, m = 2, l = 1, lc = 0.5, I = 0.25, gravity (0, -9.81), viscous friction 0.1:
//   M = I + m lc^2 = 0.75,  G(q) = m g lc cos q = 9.81 cos q,  F(v) = 0.1 v,  no Coriolis.
std::unique_ptr<model::DynamicsModel> pendulum() {
  model::PlanarArmParameters p;
  p.masses = Vector::Constant(1, 2.0);
  p.lengths = Vector::Constant(1, 1.0);
  p.com_distances = Vector::Constant(1, 0.5);
  p.inertias = Vector::Constant(1, 0.25);
  p.gravity = Eigen::Vector2d(0.0, -9.81);
  p.viscous_friction = Vector::Constant(1, 0.1);
  return std::make_unique<model::PlanarArm>(p);
}

double pendulumTorque(double q, double v, double a) {
  return 0.75 * a + 9.81 * std::cos(q) + 0.1 * v;
}

Vector one(double x) { return Vector::Constant(1, x); }

// q = 0.2, q' = 0.5, q_r = 0.1, q_r' = 0.1, q_r'' = 1: e = 0.1, e' = 0.4, and with c = 10,
// sigma = 0.4 + 10 * 0.1 = 1.4.
struct Tick {
  Vector q = one(0.2), v = one(0.5), qr = one(0.1), vr = one(0.1), ar = one(1.0);
  TrackingInput input() const { return {q, v, qr, vr, ar}; }
  double torque(double a) const { return pendulumTorque(q[0], v[0], a); }
};

TEST(Pendulum, IsTheHandModel) {
  auto model = pendulum();
  Vector tau(1);
  for (double q : {-1.0, 0.2, 2.5}) {
    model->inverseDynamics(one(q), one(0.5), one(-3.0), tau);
    EXPECT_NEAR(tau[0], pendulumTorque(q, 0.5, -3.0), 1e-13);
  }
}

// ---- Shtessel, Taleb, Plestan ------------------------------------------------------------

// c = 10, alpha0 = 3, omega1 = 4, gamma1 = 8 (alpha rate omega1 sqrt(gamma1/2) = 8),
// epsilon = 0.5 (beta = alpha), mu = 0.5, alpha_m = 1, eta = 2.
ShtesselAdaptiveSuperTwistingGains shtesselGains(double alpha0 = 3.0) {
  ShtesselAdaptiveSuperTwistingGains g;
  g.c = one(10.0);
  g.alpha0 = one(alpha0);
  g.omega1 = 4.0;
  g.gamma1 = 8.0;
  g.mu = 0.5;
  g.epsilon = 0.5;
  g.alpha_m = 1.0;
  g.eta = 2.0;
  return g;
}

TEST(ShtesselAdaptiveSuperTwisting, FirstTwoTicksMatchHandComputedValues) {
  // dt = 0.01, sqrt(1.4) = 1.1832159566199232.
  // tick 0: alpha = 3, v = 0: u = -3 sqrt(1.4) = -3.5496478698597693,
  //         a = 1 - 10 * 0.4 + u = -6.549647869859769
  //         then beta = 2 * 0.5 * 3 = 3, v = 0 - 0.01 * 3 = -0.03,
  //         |sigma| > mu: alpha = 3 + 0.01 * 8 = 3.08
  // tick 1: u = -3.08 sqrt(1.4) - 0.03 = -3.6743051463893632, a = -6.674305146389363
  //         then beta = 3.08, v = -0.03 - 0.0308 = -0.0608, alpha = 3.16
  ShtesselAdaptiveSuperTwisting law(pendulum(), shtesselGains());
  const Tick k;
  Vector tau(1);
  EXPECT_DOUBLE_EQ(law.gainUsed()[0], 3.0);  // 2 epsilon alpha0 before the first step
  ASSERT_EQ(law.step(k.input(), 0.01, tau), Status::kOk);
  EXPECT_NEAR(law.slidingVariable()[0], 1.4, 1e-15);
  EXPECT_NEAR(law.slidingModeTerm()[0], -3.5496478698597693, 1e-14);
  EXPECT_NEAR(law.commandedAcceleration()[0], -6.549647869859769, 1e-14);
  EXPECT_NEAR(tau[0], k.torque(-6.549647869859769), 1e-13);
  EXPECT_NEAR(tau[0], 4.752217226227753, 1e-13);
  EXPECT_DOUBLE_EQ(law.gainUsed()[0], 3.0);
  EXPECT_NEAR(law.integralTerm()[0], -0.03, 1e-16);
  EXPECT_NEAR(law.adaptiveGain()[0], 3.08, 1e-15);

  ASSERT_EQ(law.step(k.input(), 0.01, tau), Status::kOk);
  EXPECT_NEAR(law.slidingModeTerm()[0], -3.6743051463893632, 1e-14);
  EXPECT_NEAR(tau[0], 4.658724268830558, 1e-13);
  EXPECT_NEAR(law.gainUsed()[0], 3.08, 1e-15);
  EXPECT_NEAR(law.integralTerm()[0], -0.0608, 1e-16);
  EXPECT_NEAR(law.adaptiveGain()[0], 3.16, 1e-15);
}

TEST(ShtesselAdaptiveSuperTwisting, AStateUpdateThatWouldOverflowKeepsTheState) {
  // epsilon = 1e308 is a finite gain, but beta = 2 epsilon alpha = 6e308 overflows: the first
  // update would make v infinite. The tick reports non_finite_state with tau = 0 and keeps
  // v, alpha and the logged beta.
  auto g = shtesselGains();
  g.epsilon = 1e308;
  ShtesselAdaptiveSuperTwisting law(pendulum(), g);
  const Tick k;
  Vector tau = Vector::Constant(1, 7.0);
  const Vector beta = law.gainUsed();
  EXPECT_EQ(law.step(k.input(), 0.01, tau), Status::kNonFiniteState);
  EXPECT_EQ(tau[0], 0.0);
  EXPECT_EQ(law.integralTerm()[0], 0.0);
  EXPECT_EQ(law.adaptiveGain()[0], 3.0);
  EXPECT_EQ(law.gainUsed(), beta);
  EXPECT_EQ(law.nonFiniteEvents(), 1);
}

TEST(ShtesselAdaptiveSuperTwistingGains, SuggestedRejectsAJointCountOutsideOneToMaxJoints) {
  EXPECT_THROW(ShtesselAdaptiveSuperTwistingGains::defaults(-1), ConfigError);
  EXPECT_THROW(ShtesselAdaptiveSuperTwistingGains::defaults(0), ConfigError);
  EXPECT_EQ(ShtesselAdaptiveSuperTwistingGains::defaults(2).c.size(), 2);
}

TEST(ShtesselAdaptiveSuperTwisting, IntegralTermFollowsTheSignOfSigma) {
  // sigma < 0 (mirror of the tick above): v' = -beta sgn(sigma) = +beta.
  ShtesselAdaptiveSuperTwisting law(pendulum(), shtesselGains());
  Tick k;
  k.q = one(0.0);  // e = -0.1, e' = 0.4: sigma = 0.4 - 1 = -0.6
  Vector tau(1);
  ASSERT_EQ(law.step(k.input(), 0.01, tau), Status::kOk);
  EXPECT_NEAR(law.slidingVariable()[0], -0.6, 1e-15);
  EXPECT_NEAR(law.slidingModeTerm()[0], 3.0 * std::sqrt(0.6), 1e-14);
  EXPECT_NEAR(law.integralTerm()[0], 0.03, 1e-16);
  EXPECT_NEAR(law.adaptiveGain()[0], 3.08, 1e-15);  // |sigma| = 0.6 > mu = 0.5: grows
}

TEST(ShtesselAdaptiveSuperTwisting, GainShrinksInsideMuAndUsesEtaAtAlphaM) {
  Tick small;  // e = 0.01, e' = 0: sigma = 0.1 < mu = 0.5
  small.q = one(0.11);
  small.v = one(0.1);
  Vector tau(1);
  ShtesselAdaptiveSuperTwisting shrinking(pendulum(), shtesselGains(3.0));
  shrinking.step(small.input(), 0.01, tau);
  EXPECT_NEAR(shrinking.slidingVariable()[0], 0.1, 1e-12);
  EXPECT_NEAR(shrinking.adaptiveGain()[0], 3.0 - 0.08, 1e-15);

  // alpha0 = alpha_m = 1: alpha <= alpha_m, so alpha' = eta = 2 whatever sigma is; then
  // alpha = 1.02 > alpha_m shrinks by 0.08 to 0.94 (one Euler step below alpha_m, not
  // clamped), and eta takes over again: 0.96.
  ShtesselAdaptiveSuperTwisting at_floor(pendulum(), shtesselGains(1.0));
  at_floor.step(small.input(), 0.01, tau);
  EXPECT_NEAR(at_floor.adaptiveGain()[0], 1.02, 1e-15);
  at_floor.step(small.input(), 0.01, tau);
  EXPECT_NEAR(at_floor.adaptiveGain()[0], 0.94, 1e-15);
  at_floor.step(small.input(), 0.01, tau);
  EXPECT_NEAR(at_floor.adaptiveGain()[0], 0.96, 1e-15);
  // At the floor eta applies even when sliding is lost (|sigma| = 1.4 > mu).
  ShtesselAdaptiveSuperTwisting lost(pendulum(), shtesselGains(1.0));
  lost.step(Tick().input(), 0.01, tau);
  EXPECT_NEAR(lost.adaptiveGain()[0], 1.02, 1e-15);
}

TEST(ShtesselAdaptiveSuperTwisting, SigmaExactlyAtMuKeepsTheGain) {
  // e = 0, e' = 0.5 exactly: |sigma| - mu = 0 and sgn(0) = 0.
  Tick k;
  k.q = one(0.0);
  k.qr = one(0.0);
  k.v = one(0.5);
  k.vr = one(0.0);
  ShtesselAdaptiveSuperTwisting law(pendulum(), shtesselGains());
  Vector tau(1);
  law.step(k.input(), 0.01, tau);
  EXPECT_EQ(law.slidingVariable()[0], 0.5);
  EXPECT_EQ(law.adaptiveGain()[0], 3.0);
}

TEST(ShtesselAdaptiveSuperTwisting, PerJointStateIsIndependent) {
  // 3 joints, one in each branch: |sigma| > mu grows, < mu shrinks, = 0 keeps v.
  auto g = shtesselGains();
  g.c = Vector::Constant(3, 10.0);
  g.alpha0 = Vector::Constant(3, 3.0);
  auto robot = std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::paper());
  ShtesselAdaptiveSuperTwisting law(std::move(robot), g);
  const Vector q = (Vector(3) << 0.2, 0.01, 0.0).finished();
  const Vector zero = Vector::Zero(3);
  Vector tau(3);
  ASSERT_EQ(law.step({q, zero, zero, zero, zero}, 0.01, tau), Status::kOk);
  // sigma = 10 q = (2, 0.1, 0)
  EXPECT_NEAR(law.adaptiveGain()[0], 3.08, 1e-15);
  EXPECT_NEAR(law.adaptiveGain()[1], 2.92, 1e-15);
  EXPECT_NEAR(law.adaptiveGain()[2], 2.92, 1e-15);  // |0| < mu: shrinks too
  EXPECT_NEAR(law.integralTerm()[0], -0.03, 1e-16);
  EXPECT_NEAR(law.integralTerm()[1], -0.03, 1e-16);
  EXPECT_EQ(law.integralTerm()[2], 0.0);
}

// ---- first-order sliding mode ------------------------------------------------------------

SlidingModeGains slidingGains(double phi) {
  SlidingModeGains g;
  g.c = one(10.0);
  g.k = one(4.0);
  if (phi >= 0.0) g.phi = one(phi);
  return g;
}

TEST(SlidingModeController, SignLawMatchesHandComputedValues) {
  // sigma = 1.4 > 0: a = 1 - 10 * 0.4 - 4 = -7, tau = 0.75 (-7) + 9.81 cos 0.2 + 0.05.
  const Tick k;
  Vector tau(1);
  for (double phi : {-1.0, 0.0}) {  // phi absent, phi = 0: both the pure sgn law
    SlidingModeController law(pendulum(), slidingGains(phi));
    for (int tick = 0; tick < 2; ++tick) {  // no state: the second tick is the same
      ASSERT_EQ(law.step(k.input(), 1e-3, tau), Status::kOk);
      EXPECT_NEAR(law.commandedAcceleration()[0], -7.0, 1e-14);
      EXPECT_NEAR(tau[0], 4.41445312862258, 1e-13);
    }
    EXPECT_EQ(law.gainUsed()[0], 4.0);
    EXPECT_EQ(law.gains().phi.size(), 1);
  }
  // sigma = -0.6 < 0: a = 1 - 4 + 4 = 1.
  SlidingModeController law(pendulum(), slidingGains(0.0));
  Tick negative = k;
  negative.q = one(0.0);
  law.step(negative.input(), 1e-3, tau);
  EXPECT_NEAR(law.commandedAcceleration()[0], 1.0, 1e-14);
}

TEST(SlidingModeController, SignOfZeroIsZero) {
  // e = 0.25, e' = -2.5: sigma = -2.5 + 10 * 0.25 = 0 exactly: a = 1 - 10 (-2.5) = 26.
  Tick k;
  k.q = one(0.25);
  k.qr = one(0.0);
  k.v = one(-2.5);
  k.vr = one(0.0);
  SlidingModeController law(pendulum(), slidingGains(0.0));
  Vector tau(1);
  law.step(k.input(), 1e-3, tau);
  EXPECT_EQ(law.slidingVariable()[0], 0.0);
  EXPECT_EQ(law.commandedAcceleration()[0], 26.0);
}

TEST(SlidingModeController, BoundaryLayerSaturatesOutsideAndIsLinearInside) {
  const Tick k;  // sigma = 1.4
  Vector tau(1);
  // phi = 2: sat(0.7) = 0.7, a = -3 - 4 * 0.7 = -5.8.
  SlidingModeController wide(pendulum(), slidingGains(2.0));
  wide.step(k.input(), 1e-3, tau);
  EXPECT_NEAR(wide.commandedAcceleration()[0], -5.8, 1e-14);
  EXPECT_NEAR(tau[0], 5.3144531286225805, 1e-13);
  // phi = 1: sat(1.4) = 1, the sgn law's -7.
  SlidingModeController narrow(pendulum(), slidingGains(1.0));
  narrow.step(k.input(), 1e-3, tau);
  EXPECT_NEAR(narrow.commandedAcceleration()[0], -7.0, 1e-14);
  // sigma = -0.6 with phi = 2: sat(-0.3) = -0.3, a = 1 - 4 + 1.2 = -1.8.
  Tick negative = k;
  negative.q = one(0.0);
  wide.step(negative.input(), 1e-3, tau);
  EXPECT_NEAR(wide.commandedAcceleration()[0], -1.8, 1e-14);
}

// ---- computed-torque PD -------------------------------------------------------------------

ComputedTorquePdGains pdGains(int n, double kp, double kd) {
  return {Vector::Constant(n, kp), Vector::Constant(n, kd)};
}

TEST(ComputedTorquePd, MatchesHandComputedValues) {
  // kp = 25, kd = 10: a = 1 - 10 * 0.4 - 25 * 0.1 = -5.5; sigma = 0.4 + (25/10) 0.1 = 0.65.
  ComputedTorquePd law(pendulum(), pdGains(1, 25.0, 10.0));
  const Tick k;
  Vector tau(1);
  EXPECT_EQ(law.surfaceSlope()[0], 2.5);
  for (int tick = 0; tick < 2; ++tick) {
    ASSERT_EQ(law.step(k.input(), 1e-3, tau), Status::kOk);
    EXPECT_NEAR(law.commandedAcceleration()[0], -5.5, 1e-14);
    EXPECT_NEAR(tau[0], 5.53945312862258, 1e-13);
    EXPECT_NEAR(law.slidingVariable()[0], 0.65, 1e-15);
  }
  EXPECT_EQ(law.gainUsed()[0], 0.0);
}

TEST(ComputedTorquePd, CancelsAPerfectModelExactly) {
  // Plant = model: the plant's acceleration under tau is a, so e'' + kd e' + kp e = 0.
  model::Planar3rLumped plant = model::Planar3rLumped::paper();
  const Vector kp = (Vector(3) << 400.0, 900.0, 2500.0).finished();
  const Vector kd = (Vector(3) << 40.0, 60.0, 100.0).finished();
  ComputedTorquePd law(plant.clone(), {kp, kd});
  std::mt19937 rng(3);
  Vector tau(3), q_ddot(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector q = testing::uniform(rng, 3, -2.0, 2.0), v = testing::uniform(rng, 3, -1.0, 1.0);
    const Vector qr = testing::uniform(rng, 3, -2.0, 2.0), vr = testing::uniform(rng, 3, -1.0, 1.0);
    const Vector ar = testing::uniform(rng, 3, -5.0, 5.0);
    ASSERT_EQ(law.step({q, v, qr, vr, ar}, 1e-3, tau), Status::kOk);
    ASSERT_EQ(plant.forwardDynamics(q, v, tau, q_ddot), Status::kOk);
    const Vector e = q - qr, e_dot = v - vr, e_ddot = q_ddot - ar;
    const Vector residual = e_ddot + kd.cwiseProduct(e_dot) + kp.cwiseProduct(e);
    EXPECT_LT(residual.norm(), 1e-9 * (1.0 + kp.cwiseProduct(e).norm())) << trial;
  }
}

TEST(ComputedTorquePd, ClosedLoopFollowsTheLinearErrorDynamics) {
  // Pendulum plant = model, q_r = 0, e(0) = 0.1, e'(0) = 0, kp = 100, kd = 20 (double pole
  // at -10): e(t) = 0.1 (1 + 10 t) exp(-10 t). The plant integrates the closed loop
  // q'' = a exactly between ticks up to the zero-order hold, so with a 0.1 ms tick the
  // error at t = 0.3 s is within 1e-4 of the analytic solution.
  auto plant = pendulum();
  ComputedTorquePd law(pendulum(), pdGains(1, 100.0, 20.0));
  const double dt = 1e-4;
  Vector q = one(0.1), v = one(0.0), zero = one(0.0), tau(1), acc(1);
  for (int k = 0; k < 3000; ++k) {
    ASSERT_EQ(law.step({q, v, zero, zero, zero}, dt, tau), Status::kOk);
    plant->forwardDynamics(q, v, tau, acc);  // semi-implicit Euler
    v += dt * acc;
    q += dt * v;
  }
  const double t = 0.3, expected = 0.1 * (1.0 + 10.0 * t) * std::exp(-10.0 * t);
  EXPECT_NEAR(q[0], expected, 1e-4);
  EXPECT_GT(q[0], 0.5 * expected);
}

// ---- gain validation ---------------------------------------------------------------------

/// Each case changes one gain of base; the constructor must throw a ConfigError whose
/// message contains the case's text (the scenario key, and the bound where given).
template <class Law, class Gains>
void expectRejected(const Gains& base,
                    const std::vector<std::pair<std::function<void(Gains&)>, std::string>>& cases) {
  EXPECT_NO_THROW(
      Law(std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::paper()), base));
  for (const auto& [change, needle] : cases) {
    Gains gains = base;
    change(gains);
    try {
      Law law(std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::paper()), gains);
      ADD_FAILURE() << "expected ConfigError mentioning " << needle;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
}

TEST(ShtesselAdaptiveSuperTwisting, ConstructorRejectsBadGainsNamingTheKey) {
  using G = ShtesselAdaptiveSuperTwistingGains;
  expectRejected<ShtesselAdaptiveSuperTwisting>(
      G::defaults(3),
      {
          {[](G& g) { g.c[1] = -1.0; }, "controller.c[2]: expected > 0, got -1"},
          {[](G& g) { g.alpha0 = Vector::Constant(2, 2.0); },
           "controller.alpha0: expected 3 values (one per joint), got 2"},
          {[](G& g) { g.alpha0[2] = 0.5; },
           "controller.alpha0[3]: expected >= alpha_m = 1, got 0.5"},
          {[](G& g) { g.omega1 = 0.0; }, "controller.omega1: expected > 0, got 0"},
          {[](G& g) { g.gamma1 = -2.0; }, "controller.gamma1: expected > 0, got -2"},
          {[](G& g) { g.mu = 0.0; }, "controller.mu: expected > 0"},
          {[](G& g) { g.epsilon = std::nan(""); }, "controller.epsilon: expected a finite number"},
          {[](G& g) { g.alpha_m = 0.0; }, "controller.alpha_m: expected > 0"},
          {[](G& g) { g.eta = -1.0; }, "controller.eta: expected > 0"},
      });
}

TEST(SlidingModeController, ConstructorRejectsBadGainsNamingTheKey) {
  using G = SlidingModeGains;
  expectRejected<SlidingModeController>(
      G{Vector::Constant(3, 50.0), Vector::Constant(3, 5.0), {}},
      {
          {[](G& g) { g.c = Vector::Constant(2, 50.0); },
           "controller.c: expected 3 values (one per joint), got 2"},
          {[](G& g) { g.k[2] = -1.0; }, "controller.k[3]: expected > 0, got -1"},
          {[](G& g) { g.k[0] = 0.0; }, "controller.k[1]: expected > 0, got 0"},
          {[](G& g) {
             g.phi = Vector::Constant(3, 0.1);
             g.phi[1] = -0.1;
           },
           "controller.phi[2]: expected >= 0, got -0.1"},
          {[](G& g) { g.phi = Vector::Constant(2, 0.1); },
           "controller.phi: expected 3 values (one per joint), got 2"},
      });
}

TEST(ComputedTorquePd, ConstructorRejectsBadGainsNamingTheKey) {
  using G = ComputedTorquePdGains;
  expectRejected<ComputedTorquePd>(
      pdGains(3, 2500.0, 100.0),
      {
          {[](G& g) { g.kp[0] = 0.0; }, "controller.kp[1]: expected > 0, got 0"},
          {[](G& g) { g.kd = Vector::Constant(4, 1.0); },
           "controller.kd: expected 3 values (one per joint), got 4"},
          {[](G& g) { g.kd[2] = std::numeric_limits<double>::infinity(); },
           "controller.kd[3]: expected a finite number, got inf"},
      });
}

TEST(TrackingLaws, NullModelIsRejected) {
  EXPECT_THROW(ComputedTorquePd(nullptr, pdGains(3, 1.0, 1.0)), ConfigError);
  EXPECT_THROW(SlidingModeController(nullptr, {}), ConfigError);
  EXPECT_THROW(ShtesselAdaptiveSuperTwisting(nullptr, {}), ConfigError);
}

}  // namespace
}  // namespace safetwist::control
