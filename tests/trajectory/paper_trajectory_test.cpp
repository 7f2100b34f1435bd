#include "safetwist/trajectory/paper_trajectory.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"

#include "support/trajectory_sample.hpp"

namespace safetwist::trajectory {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kOmega = kPi / 8.0;  // paper: omega = pi/8, half period 8 s

Vector paperAmplitude() { return (Vector(3) << 1.5, 0.6, 0.9).finished(); }

using safetwist::testing::Sample;
using safetwist::testing::sampleAt;

void expectVectorNear(const Vector& actual, const Vector& expected, double tolerance,
                      const char* what, double t) {
  ASSERT_EQ(actual.size(), expected.size());
  for (Eigen::Index i = 0; i < actual.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], tolerance) << what << " joint " << i + 1 << " at t=" << t;
  }
}

// q = f q0, q' = df q0, q'' = ddf q0 with the scalar profile values given by hand.
void expectProfile(const PaperTrajectory& trajectory, double t, double f, double df, double ddf) {
  const Vector q0 = paperAmplitude();
  const Sample s = sampleAt(trajectory, t);
  expectVectorNear(s.q, f * q0, 1e-12, "q", t);
  expectVectorNear(s.v, df * q0, 1e-12, "q'", t);
  expectVectorNear(s.a, ddf * q0, 1e-12, "q''", t);
}

TEST(PaperTrajectory, DefaultsAreThePapersScenario) {
  const PaperTrajectory trajectory(paperAmplitude());
  EXPECT_EQ(trajectory.dof(), 3);
  EXPECT_DOUBLE_EQ(trajectory.startTime(), 3.0);
  EXPECT_DOUBLE_EQ(trajectory.omega(), kOmega);
  EXPECT_EQ(trajectory.halfCycles(), 6);
  // Half period pi / (pi/8) = 8 s: ramp-up 3..11, oscillation 11..59, ramp-down 59..67.
  EXPECT_DOUBLE_EQ(trajectory.rampUpEndTime(), 11.0);
  EXPECT_DOUBLE_EQ(trajectory.rampDownStartTime(), 59.0);
  EXPECT_DOUBLE_EQ(trajectory.endTime(), 67.0);
}

// Hand-computed values, tau = t - 3, phase = omega tau (method.md section 6).
TEST(PaperTrajectory, HandComputedValues) {
  const PaperTrajectory trajectory(paperAmplitude());
  const double w = kOmega;
  const double w2 = w * w;
  // t = 0: rest.
  expectProfile(trajectory, 0.0, 0.0, 0.0, 0.0);
  // t = 3: still rest (q_d = 0 for t <= 3, interval closed on the right).
  expectProfile(trajectory, 3.0, 0.0, 0.0, 0.0);
  // t = 7: ramp-up, phase pi/2: f = 1 - cos = 1, f' = w sin = w, f'' = w^2 cos = 0.
  expectProfile(trajectory, 7.0, 1.0, w, 0.0);
  // t = 11: end of the ramp-up (closed on the right), phase pi: f = 2, f' = 0, f'' = -w^2.
  expectProfile(trajectory, 11.0, 2.0, 0.0, -w2);
  // t = 20: oscillation, phase 17 pi / 8: cos = cos(pi/8), sin = sin(pi/8):
  // f = -2 cos(pi/8), f' = 2 w sin(pi/8), f'' = 2 w^2 cos(pi/8).
  const double c = std::cos(kPi / 8.0);
  const double s = std::sin(kPi / 8.0);
  expectProfile(trajectory, 20.0, -2.0 * c, 2.0 * w * s, 2.0 * w2 * c);
  // t = 59: end of the oscillation, phase 7 pi: f = -2 cos(7 pi) = 2, f' = 0, f'' = -2 w^2.
  expectProfile(trajectory, 59.0, 2.0, 0.0, -2.0 * w2);
  // t = 63: ramp-down, phase 15 pi / 2: cos = 0, sin = -1: f = 1, f' = -w, f'' = 0.
  expectProfile(trajectory, 63.0, 1.0, -w, 0.0);
  // t = 67: end of the ramp-down, phase 8 pi: f = 0, f' = 0, f'' = w^2.
  expectProfile(trajectory, 67.0, 0.0, 0.0, w2);
  // t = 70: rest again.
  expectProfile(trajectory, 70.0, 0.0, 0.0, 0.0);
  // Far outside.
  expectProfile(trajectory, -1e6, 0.0, 0.0, 0.0);
  expectProfile(trajectory, 1e6, 0.0, 0.0, 0.0);
}

// One-sided limits at the junctions 3, 11, 59, 67: q and q' continuous, q'' jumps by the
// hand-derived amounts of the header: +w^2 q0, -w^2 q0, +w^2 q0, -w^2 q0.
TEST(PaperTrajectory, ContinuityAndAccelerationJumpsAtJunctions) {
  const PaperTrajectory trajectory(paperAmplitude());
  const Vector q0 = paperAmplitude();
  const double w2 = kOmega * kOmega;
  const double epsilon = 1e-10;
  struct Junction {
    double time;
    double jump;  // (q''(t+) - q''(t-)) / q0
  };
  for (const Junction junction :
       {Junction{3.0, w2}, Junction{11.0, -w2}, Junction{59.0, w2}, Junction{67.0, -w2}}) {
    const Sample left = sampleAt(trajectory, junction.time - epsilon);
    const Sample right = sampleAt(trajectory, junction.time + epsilon);
    // |q(t+e) - q(t-e)| <= 2 e max|q'| and |q'(t+e) - q'(t-e)| <= 2 e max|q''| ~ 1e-10.
    expectVectorNear(right.q, left.q, 1e-9, "q continuity", junction.time);
    expectVectorNear(right.v, left.v, 1e-9, "q' continuity", junction.time);
    expectVectorNear(right.a - left.a, junction.jump * q0, 1e-9, "q'' jump", junction.time);
  }
  // The jump of the sampled q'' for the paper, against the figures the header prints,
  // w^2 q0 = (pi^2/64) q0 = [0.2313, 0.0925, 0.1388] rad/s^2, at their precision (this
  // does not go through kOmega: a wrong default omega in PaperTrajectory fails here).
  const Eigen::Vector3d printed(0.2313, 0.0925, 0.1388);
  for (const double time : {3.0, 59.0}) {
    const Vector jump =
        sampleAt(trajectory, time + epsilon).a - sampleAt(trajectory, time - epsilon).a;
    for (int j = 0; j < 3; ++j) {
      EXPECT_GE(jump[j], printed[j] - 5e-5) << "t = " << time << ", joint " << j + 1;
      EXPECT_LE(jump[j], printed[j] + 5e-5) << "t = " << time << ", joint " << j + 1;
    }
  }
}

TEST(PaperTrajectory, DerivativesMatchCentralFiniteDifferences) {
  const PaperTrajectory trajectory(paperAmplitude());
  std::mt19937 generator(20240601);
  std::uniform_real_distribution<double> time_distribution(-2.0, 72.0);
  const double junctions[] = {3.0, 11.0, 59.0, 67.0};
  const double h = 1e-4;
  int checked = 0;
  while (checked < 200) {
    const double t = time_distribution(generator);
    bool near_junction = false;
    for (double junction : junctions) near_junction |= std::abs(t - junction) < 0.01;
    if (near_junction) continue;
    const Sample minus = sampleAt(trajectory, t - h);
    const Sample center = sampleAt(trajectory, t);
    const Sample plus = sampleAt(trajectory, t + h);
    // Truncation error h^2/6 |q'''| ~ 1e-9 rad/s; rounding eps |q| / h ~ 1e-11.
    expectVectorNear(center.v, (plus.q - minus.q) / (2 * h), 1e-8, "q' vs FD(q)", t);
    // Second difference with a wider step h2: rounding (eps |q| + eps t |q'|) / h2^2 ~ 1e-8,
    // truncation h2^2/12 |q''''| ~ 1e-8.
    const double h2 = 1e-3;
    const Vector second_difference =
        (sampleAt(trajectory, t + h2).q - 2 * center.q + sampleAt(trajectory, t - h2).q) /
        (h2 * h2);
    expectVectorNear(center.a, second_difference, 1e-6, "q'' vs FD2(q)", t);
    expectVectorNear(center.a, (plus.v - minus.v) / (2 * h), 1e-8, "q'' vs FD(q')", t);
    ++checked;
  }
}

// s(q_d) = q1 + q2 + q3 swings to +-2 (1.5 + 0.6 + 0.9) = +-6, beyond the band |s| <= 3.
TEST(PaperTrajectory, ConstraintSumReachesSix) {
  const PaperTrajectory trajectory(paperAmplitude());
  Vector q(3), v(3), a(3);
  double maximum = -1e9;
  double minimum = 1e9;
  double time_of_maximum = -1.0;
  for (int k = 0; k <= 70000; ++k) {  // 1 kHz, as the paper's controller
    const double t = k / 1000.0;
    trajectory.sample(t, q, v, a);
    const double sum = q.sum();
    if (sum > maximum + 1e-12) {
      maximum = sum;
      time_of_maximum = t;
    }
    minimum = std::min(minimum, sum);
  }
  EXPECT_NEAR(maximum, 6.0, 1e-12);
  EXPECT_NEAR(minimum, -6.0, 1e-12);
  EXPECT_NEAR(time_of_maximum, 11.0, 1e-9);  // first maximum: end of the ramp-up
  for (double t : {11.0, 27.0, 43.0, 59.0}) {
    trajectory.sample(t, q, v, a);
    EXPECT_NEAR(q.sum(), 6.0, 1e-12) << "t=" << t;
  }
  for (double t : {19.0, 35.0, 51.0}) {
    trajectory.sample(t, q, v, a);
    EXPECT_NEAR(q.sum(), -6.0, 1e-12) << "t=" << t;
  }
}

TEST(PaperTrajectory, GeneralParametersStayC1) {
  // t0 = 0.5, omega = 2, H = 2 and H = 0 (the two ramps meet, q'' continuous there too).
  for (int half_cycles : {0, 2, 4}) {
    const Vector q0 = (Vector(2) << -0.3, 2.0).finished();
    const PaperTrajectory trajectory(q0, 0.5, 2.0, half_cycles);
    const double half_period = kPi / 2.0;
    EXPECT_DOUBLE_EQ(trajectory.endTime(), 0.5 + (half_cycles + 2) * half_period);
    const double epsilon = 1e-10;
    for (int k = 0; k <= half_cycles + 2; ++k) {
      const double junction = 0.5 + k * half_period;
      const Sample left = sampleAt(trajectory, junction - epsilon);
      const Sample right = sampleAt(trajectory, junction + epsilon);
      expectVectorNear(right.q, left.q, 1e-8, "q continuity", junction);
      expectVectorNear(right.v, left.v, 1e-8, "q' continuity", junction);
    }
    // The oscillation turns at +-2 q0.
    const Sample end_of_ramp = sampleAt(trajectory, 0.5 + half_period);
    expectVectorNear(end_of_ramp.q, 2.0 * q0, 1e-12, "q at end of ramp-up", 0.5 + half_period);
    if (half_cycles == 0) {
      const Sample left = sampleAt(trajectory, 0.5 + half_period - epsilon);
      const Sample right = sampleAt(trajectory, 0.5 + half_period + epsilon);
      expectVectorNear(right.a, left.a, 1e-8, "q'' continuity for H = 0", 0.5 + half_period);
    }
  }
}

TEST(PaperTrajectory, CloneSamplesTheSame) {
  const PaperTrajectory trajectory(paperAmplitude(), 1.0, 0.7, 4);
  const std::unique_ptr<Trajectory> copy = trajectory.clone();
  ASSERT_EQ(copy->dof(), 3);
  for (double t : {0.0, 1.5, 7.3, 20.0, 40.0}) {
    const Sample original = sampleAt(trajectory, t);
    const Sample cloned = sampleAt(*copy, t);
    EXPECT_EQ(original.q, cloned.q);
    EXPECT_EQ(original.v, cloned.v);
    EXPECT_EQ(original.a, cloned.a);
  }
}

TEST(PaperTrajectory, NaNTimeOrWrongSizeGivesNaN) {
  const PaperTrajectory trajectory(paperAmplitude());
  Vector q = Vector::Zero(3), v = Vector::Zero(3), a = Vector::Zero(3);
  trajectory.sample(std::nan(""), q, v, a);
  EXPECT_TRUE(q.array().isNaN().all() && v.array().isNaN().all() && a.array().isNaN().all());
  Vector short_q = Vector::Zero(2);
  v.setZero();
  a.setZero();
  trajectory.sample(20.0, short_q, v, a);
  EXPECT_TRUE(short_q.array().isNaN().all() && v.array().isNaN().all() && a.array().isNaN().all());
}

TEST(PaperTrajectory, RejectsBadParameters) {
  const auto expectError = [](auto make, const std::string& needle) {
    try {
      make();
      ADD_FAILURE() << "expected ConfigError mentioning '" << needle << "'";
    } catch (const ConfigError& error) {
      EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
    }
  };
  expectError([] { (void)PaperTrajectory(Vector()); }, "amplitude");
  expectError([] { (void)PaperTrajectory((Vector(2) << 1.0, std::nan("")).finished()); },
              "entry 2");
  expectError([] { (void)PaperTrajectory(paperAmplitude(), 3.0, 0.0); }, "omega");
  expectError([] { (void)PaperTrajectory(paperAmplitude(), 3.0, -1.0); }, "omega");
  // The number as given (formatNumber), not rounded to 6 decimals ("-0.000000").
  expectError([] { (void)PaperTrajectory(paperAmplitude(), 3.0, -1e-9); },
              "omega: expected a finite value > 0 (rad/s), got -1e-09");
  expectError([] { (void)PaperTrajectory(paperAmplitude(), std::nan("")); }, "start time");
  expectError([] { (void)PaperTrajectory(paperAmplitude(), 3.0, kOmega, 5); }, "even");
  expectError([] { (void)PaperTrajectory(paperAmplitude(), 3.0, kOmega, -2); }, "even");
}

}  // namespace
}  // namespace safetwist::trajectory
