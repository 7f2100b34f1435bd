// The disturbances of issue 4 (steps, band-limited random torque, the norm bound of eq. (1),
// sums): values by hand, the random torque's rms and band checked against bounds derived
// from its drawn frequencies, determinism per seed, clones, no allocation.

#include "safetwist/sim/disturbance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"

#include "support/allocation_counter.hpp"

namespace safetwist::sim {
namespace {

constexpr double kPi = std::numbers::pi;

/// |(1/K) sum_k exp(i delta k h)| <= min(1, 1 / (K |sin(delta h / 2)|)) (Dirichlet kernel).
double kernelBound(double delta, double h, long samples) {
  const double s = std::abs(std::sin(0.5 * delta * h));
  return std::min(1.0, 1.0 / (static_cast<double>(samples) * s));
}

std::unique_ptr<Disturbance> sine(double a1, double a2) {
  return std::make_unique<SineDisturbance>(
      2, std::vector<SineTerm>{
             {Eigen::Vector2d(a1, a2), Eigen::Vector2d(2.0, 3.0), Eigen::Vector2d(0.0, 0.5)}});
}

TEST(StepDisturbance, AddsEachStepFromItsTimeOn) {
  const StepDisturbance d(2,
                          {{1.0, Eigen::Vector2d(0.5, -1.0)}, {2.0, Eigen::Vector2d(0.25, 3.0)}});
  Vector tau(2);
  d.evaluate(0.999, tau);
  EXPECT_EQ(tau, Eigen::Vector2d(0.0, 0.0));
  d.evaluate(1.0, tau);  // right-continuous: the step is on at its own time
  EXPECT_EQ(tau, Eigen::Vector2d(0.5, -1.0));
  d.evaluate(1.5, tau);
  EXPECT_EQ(tau, Eigen::Vector2d(0.5, -1.0));
  d.evaluate(2.5, tau);
  EXPECT_EQ(tau, Eigen::Vector2d(0.75, 2.0));
  EXPECT_THROW(StepDisturbance(2, {{1.0, Vector::Zero(3)}}), ConfigError);
  EXPECT_THROW(StepDisturbance(2, {{std::numeric_limits<double>::quiet_NaN(), Vector::Zero(2)}}),
               ConfigError);
  EXPECT_THROW(
      StepDisturbance(2, {{0.0, Eigen::Vector2d(std::numeric_limits<double>::infinity(), 0.0)}}),
      ConfigError);
}

TEST(RandomTorqueDisturbance, IsTheStatedSumOfSinusoidsInsideTheBand) {
  const Vector rms = Eigen::Vector2d(0.3, 1.5);
  const RandomTorqueDisturbance d(2, rms, 5.0, 11);
  ASSERT_EQ(d.components(), 32);
  ASSERT_EQ(d.frequencies().rows(), 2);
  ASSERT_EQ(d.frequencies().cols(), 32);
  EXPECT_GT(d.frequencies().minCoeff(), 0.0);
  EXPECT_LE(d.frequencies().maxCoeff(), 5.0);
  EXPECT_GE(d.phases().minCoeff(), 0.0);
  EXPECT_LT(d.phases().maxCoeff(), 2.0 * kPi);
  EXPECT_EQ(d.amplitudes(), std::sqrt(2.0 / 32.0) * rms);
  // The frequencies are spread over the band, not bunched (uniform draws: 64 of them).
  EXPECT_LT(d.frequencies().minCoeff(), 1.0);
  EXPECT_GT(d.frequencies().maxCoeff(), 4.0);
  Vector tau(2);
  for (double t : {0.0, 0.37, 12.5, 1000.0}) {
    d.evaluate(t, tau);
    for (int i = 0; i < 2; ++i) {
      double sum = 0.0;
      for (int c = 0; c < 32; ++c) {
        sum += std::sin(2.0 * kPi * d.frequencies()(i, c) * t + d.phases()(i, c));
      }
      EXPECT_NEAR(tau[i], d.amplitudes()[i] * sum, 1e-12 * (1.0 + std::abs(t)));
    }
  }
}

TEST(RandomTorqueDisturbance, RmsOverALongWindowMatchesWithinTheDerivedBound) {
  // Sampled at t_k = k h, k < K: x = a sum_c sin(theta_c), so
  //   mean x^2 - rms^2 = (a^2 / 2) [sum_{c != d} mean cos(theta_c - theta_d)
  //                                 - sum_{c, d} mean cos(theta_c + theta_d)],
  // and each mean is bounded by the Dirichlet kernel of its frequency difference or sum.
  const Vector rms = Eigen::Vector2d(0.3, 1.5);
  const RandomTorqueDisturbance d(2, rms, 5.0, 11);
  const double h = 0.01;
  const long samples = 400000;  // 4000 s
  Vector tau(2), sum_sq = Vector::Zero(2);
  for (long k = 0; k < samples; ++k) {
    d.evaluate(h * static_cast<double>(k), tau);
    sum_sq += tau.cwiseAbs2();
  }
  for (int i = 0; i < 2; ++i) {
    const double a = d.amplitudes()[i];
    double bound = 0.0;
    for (int c = 0; c < 32; ++c) {
      for (int e = 0; e < 32; ++e) {
        const double wc = 2.0 * kPi * d.frequencies()(i, c), we = 2.0 * kPi * d.frequencies()(i, e);
        if (c != e) bound += kernelBound(wc - we, h, samples);
        bound += kernelBound(wc + we, h, samples);
      }
    }
    bound *= 0.5 * a * a;
    const double mean_square = sum_sq[i] / static_cast<double>(samples);
    EXPECT_LT(bound, 0.05 * rms[i] * rms[i]) << "the bound should say something";
    EXPECT_LE(std::abs(mean_square - rms[i] * rms[i]), bound + 1e-12) << "joint " << i;
  }
}

TEST(RandomTorqueDisturbance, HasNoPowerAboveTheBand) {
  // The projection P(Omega) = (1/K) sum_k x(t_k) exp(-i Omega t_k) of x = a sum_c
  // sin(omega_c t + phi_c) is bounded by (a / 2) sum_c [D(omega_c - Omega) + D(omega_c +
  // Omega)] (Dirichlet bounds); at Omega = 2 pi * 1.5 * bandwidth that is tiny, while at a
  // drawn frequency it is about a / 2.
  const RandomTorqueDisturbance d(1, Vector::Constant(1, 1.0), 5.0, 4);
  const double h = 0.01, a = d.amplitudes()[0];
  const long samples = 100000;
  auto projection = [&](double omega) {
    double re = 0.0, im = 0.0;
    Vector tau(1);
    for (long k = 0; k < samples; ++k) {
      const double t = h * static_cast<double>(k);
      d.evaluate(t, tau);
      re += tau[0] * std::cos(omega * t);
      im -= tau[0] * std::sin(omega * t);
    }
    return std::hypot(re, im) / static_cast<double>(samples);
  };
  auto leakage = [&](double omega, int skip) {
    double bound = 0.0;
    for (int c = 0; c < d.components(); ++c) {
      const double wc = 2.0 * kPi * d.frequencies()(0, c);
      if (c != skip) bound += kernelBound(wc - omega, h, samples);
      bound += kernelBound(wc + omega, h, samples);
    }
    return 0.5 * a * bound;
  };
  const double above = 2.0 * kPi * 7.5;
  EXPECT_LE(projection(above), leakage(above, -1) + 1e-12);
  EXPECT_LT(leakage(above, -1), 0.01 * a);
  const double inside = 2.0 * kPi * d.frequencies()(0, 0);
  EXPECT_GE(projection(inside), 0.5 * a - leakage(inside, 0) - 1e-12);
  EXPECT_GT(0.5 * a - leakage(inside, 0), 0.4 * a);
}

TEST(RandomTorqueDisturbance, IsDeterministicPerSeedAndValidated) {
  const RandomTorqueDisturbance a(2, Eigen::Vector2d(1.0, 1.0), 10.0, 5, 8);
  const RandomTorqueDisturbance b(2, Eigen::Vector2d(1.0, 1.0), 10.0, 5, 8);
  const RandomTorqueDisturbance c(2, Eigen::Vector2d(1.0, 1.0), 10.0, 6, 8);
  EXPECT_EQ(a.frequencies(), b.frequencies());
  EXPECT_EQ(a.phases(), b.phases());
  EXPECT_NE(a.frequencies(), c.frequencies());
  // The joints draw different frequencies.
  EXPECT_NE(a.frequencies().row(0), a.frequencies().row(1));
  const auto copy = a.clone();
  Vector ta(2), tb(2), tc(2), tcopy(2);
  for (double t = 0.0; t < 3.0; t += 0.1) {
    a.evaluate(t, ta);
    b.evaluate(t, tb);
    c.evaluate(t, tc);
    copy->evaluate(t, tcopy);
    EXPECT_EQ(ta, tb);
    EXPECT_EQ(ta, tcopy);
    EXPECT_NE(ta, tc);
  }
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(RandomTorqueDisturbance(2, Vector::Ones(3), 10.0, 1), ConfigError);
  EXPECT_THROW(RandomTorqueDisturbance(2, Eigen::Vector2d(1.0, -0.1), 10.0, 1), ConfigError);
  EXPECT_THROW(RandomTorqueDisturbance(2, Eigen::Vector2d(1.0, 1.0), 0.0, 1), ConfigError);
  EXPECT_THROW(RandomTorqueDisturbance(2, Eigen::Vector2d(1.0, 1.0), inf, 1), ConfigError);
  EXPECT_THROW(RandomTorqueDisturbance(2, Eigen::Vector2d(1.0, 1.0), 10.0, 1, 0), ConfigError);
}

TEST(NormBoundedDisturbance, ScalesRadiallyToTheBoundAndIsTheInnerInside) {
  // ||inner|| ranges over [0, sqrt(2)]: both sides of the bound 0.8 occur.
  const NormBoundedDisturbance d(sine(1.0, 1.0), 0.8);
  const auto inner = sine(1.0, 1.0);
  Vector tau(2), raw(2);
  int inside = 0, outside = 0;
  for (double t = 0.0; t < 10.0; t += 0.01) {
    d.evaluate(t, tau);
    inner->evaluate(t, raw);
    EXPECT_LE(tau.norm(), 0.8 * (1.0 + 1e-15));
    if (raw.norm() <= 0.8) {
      EXPECT_EQ(tau, raw);
      ++inside;
    } else {
      EXPECT_NEAR(tau.norm(), 0.8, 1e-15);
      EXPECT_NEAR((tau - raw * (0.8 / raw.norm())).norm(), 0.0, 1e-15);  // same direction
      ++outside;
    }
  }
  EXPECT_GT(inside, 50);
  EXPECT_GT(outside, 50);
  EXPECT_EQ(d.dof(), 2);
  EXPECT_EQ(d.bound(), 0.8);
  const auto copy = d.clone();
  Vector tcopy(2);
  for (double t : {0.3, 1.1, 7.0}) {
    d.evaluate(t, tau);
    copy->evaluate(t, tcopy);
    EXPECT_EQ(tau, tcopy);
  }
  EXPECT_THROW(NormBoundedDisturbance(nullptr, 1.0), ConfigError);
  EXPECT_THROW(NormBoundedDisturbance(sine(1.0, 1.0), 0.0), ConfigError);
  EXPECT_THROW(NormBoundedDisturbance(sine(1.0, 1.0), std::numeric_limits<double>::infinity()),
               ConfigError);
}

TEST(SumDisturbance, AddsItsTermsAndClonesThemDeeply) {
  std::vector<std::unique_ptr<Disturbance>> terms;
  terms.push_back(sine(0.3, 0.2));
  terms.push_back(std::make_unique<StepDisturbance>(
      2, std::vector<StepTerm>{{1.0, Eigen::Vector2d(0.5, -1.0)}}));
  const SumDisturbance d(2, std::move(terms));
  ASSERT_EQ(d.size(), 2);
  Vector tau(2);
  d.evaluate(1.5, tau);
  EXPECT_EQ(tau[0], 0.3 * std::sin(3.0) + 0.5);
  EXPECT_EQ(tau[1], 0.2 * std::sin(4.5 + 0.5) - 1.0);
  d.evaluate(0.5, tau);
  EXPECT_EQ(tau[0], 0.3 * std::sin(1.0));
  const auto copy = d.clone();
  const auto& sum_copy = dynamic_cast<const SumDisturbance&>(*copy);
  EXPECT_NE(&sum_copy.term(0), &d.term(0));  // deep: its own terms
  Vector tcopy(2);
  for (double t : {0.0, 0.9, 1.0, 4.2}) {
    d.evaluate(t, tau);
    copy->evaluate(t, tcopy);
    EXPECT_EQ(tau, tcopy);
  }
  const SumDisturbance empty(2, {});
  empty.evaluate(1.0, tau);
  EXPECT_TRUE(tau.isZero(0.0));
  std::vector<std::unique_ptr<Disturbance>> bad;
  bad.push_back(nullptr);
  EXPECT_THROW(SumDisturbance(2, std::move(bad)), ConfigError);
  std::vector<std::unique_ptr<Disturbance>> wrong;
  wrong.push_back(std::make_unique<StepDisturbance>(3, std::vector<StepTerm>{}));
  EXPECT_THROW(SumDisturbance(2, std::move(wrong)), ConfigError);
}

TEST(Disturbances, EvaluateAllocatesNothing) {
  std::vector<std::unique_ptr<Disturbance>> terms;
  terms.push_back(sine(0.3, 0.2));
  terms.push_back(std::make_unique<StepDisturbance>(
      2, std::vector<StepTerm>{{1.0, Eigen::Vector2d(0.5, -1.0)}}));
  terms.push_back(std::make_unique<RandomTorqueDisturbance>(2, Eigen::Vector2d(1.0, 1.0), 5.0, 1));
  const NormBoundedDisturbance d(std::make_unique<SumDisturbance>(2, std::move(terms)), 0.7);
  Vector tau(2);
  d.evaluate(0.0, tau);
  testing::AllocationScope scope;
  for (double t = 0.0; t < 2.0; t += 0.001) d.evaluate(t, tau);
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace safetwist::sim
