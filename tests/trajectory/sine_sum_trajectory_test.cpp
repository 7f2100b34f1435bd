// SineSumTrajectory: the path of a moving obstacle (a sum of sines with exact rates).
#include "safetwist/trajectory/sine_sum_trajectory.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"

namespace safetwist::trajectory {
namespace {

SineSumTrajectory twoTerms() {
  return SineSumTrajectory(3, {{(Vector(3) << 0.1, -0.2, 0.05).finished(), 0.5, 0.3},
                               {(Vector(3) << 0.0, 0.04, -0.3).finished(), 1.7, -1.0}});
}

TEST(SineSumTrajectory, HandValuesAtAQuarterPeriod) {
  // One term, f = 0.25 Hz: at t = 1 s the angle is pi/2: p = a, p' = 0, p'' = -(pi/2)^2 a.
  const SineSumTrajectory path(2, {{(Vector(2) << 2.0, -1.0).finished(), 0.25, 0.0}});
  Vector q(2), v(2), a(2);
  path.sample(1.0, q, v, a);
  const double w = std::numbers::pi / 2.0;
  EXPECT_NEAR(q[0], 2.0, 1e-15);
  EXPECT_NEAR(q[1], -1.0, 1e-15);
  EXPECT_NEAR(v[0], 0.0, 1e-15);
  EXPECT_NEAR(a[0], -w * w * 2.0, 1e-14);
  EXPECT_NEAR(a[1], w * w, 1e-14);
}

TEST(SineSumTrajectory, RatesAreTheDerivativesOfThePath) {
  const SineSumTrajectory path = twoTerms();
  const double h = 1e-5;
  Vector q(3), v(3), a(3), qp(3), vp(3), ap(3), qm(3), vm(3), am(3);
  for (double t : {0.0, 0.37, 1.9, 7.25}) {
    path.sample(t, q, v, a);
    path.sample(t + h, qp, vp, ap);
    path.sample(t - h, qm, vm, am);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(v[i], (qp[i] - qm[i]) / (2 * h), 1e-8) << "t " << t << " axis " << i;
      EXPECT_NEAR(a[i], (vp[i] - vm[i]) / (2 * h), 1e-7) << "t " << t << " axis " << i;
    }
  }
}

TEST(SineSumTrajectory, NoTermIsRestAndBadTermsAreNamed) {
  const SineSumTrajectory still(3, {});
  Vector q(3), v(3), a(3);
  still.sample(2.0, q, v, a);
  EXPECT_TRUE(q.isZero(0.0) && v.isZero(0.0) && a.isZero(0.0));
  EXPECT_THROW(SineSumTrajectory(3, {{Vector::Ones(2), 1.0, 0.0}}), ConfigError);
  try {
    SineSumTrajectory(3, {{Vector::Ones(3), 1.0, 0.0}, {Vector::Ones(3), -1.0, 0.0}});
    FAIL() << "a negative frequency was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sines[2].frequency"), std::string::npos) << e.what();
  }
}

TEST(SineSumTrajectory, NaNTimeGivesNaN) {
  const SineSumTrajectory path = twoTerms();
  Vector q(3), v(3), a(3);
  path.sample(std::nan(""), q, v, a);
  EXPECT_TRUE(q.array().isNaN().all() && v.array().isNaN().all() && a.array().isNaN().all());
}

}  // namespace
}  // namespace safetwist::trajectory
