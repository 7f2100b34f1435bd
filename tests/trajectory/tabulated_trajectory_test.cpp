#include "safetwist/trajectory/tabulated_trajectory.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"

#include "support/trajectory_sample.hpp"

namespace safetwist::trajectory {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
using Interpolation = TabulatedTrajectory::Interpolation;

using safetwist::testing::Sample;
using safetwist::testing::sampleAt;

// K strictly increasing, non-uniform times in [begin, end] (fixed seed).
Vector randomTimes(int count, double begin, double end, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> spacing(0.5, 1.5);
  Vector steps(count - 1);
  for (int k = 0; k + 1 < count; ++k) steps[k] = spacing(generator);
  Vector times(count);
  times[0] = begin;
  double total = steps.sum();
  for (int k = 1; k < count; ++k) times[k] = times[k - 1] + steps[k - 1] * (end - begin) / total;
  times[count - 1] = end;
  return times;
}

// A polynomial per joint: coefficient matrix (degree + 1) x n, value and derivatives.
struct Polynomial {
  Matrix coefficients;  // row p: coefficient of t^p

  double value(int joint, double t, int derivative) const {
    double result = 0.0;
    for (int p = derivative; p < coefficients.rows(); ++p) {
      double factor = 1.0;
      for (int d = 0; d < derivative; ++d) factor *= p - d;
      result += factor * coefficients(p, joint) * std::pow(t, p - derivative);
    }
    return result;
  }
  Matrix table(const Vector& times, int derivative) const {
    Matrix result(times.size(), coefficients.cols());
    for (int k = 0; k < times.size(); ++k) {
      for (int j = 0; j < coefficients.cols(); ++j) result(k, j) = value(j, times[k], derivative);
    }
    return result;
  }
};

Polynomial randomPolynomial(int degree, int joints, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> distribution(-2.0, 2.0);
  Polynomial polynomial{Matrix(degree + 1, joints)};
  for (int p = 0; p <= degree; ++p) {
    for (int j = 0; j < joints; ++j) polynomial.coefficients(p, j) = distribution(generator);
  }
  return polynomial;
}

// q, q', q'' of the trajectory equal the polynomial's at many times inside the table.
void expectReproduces(const TabulatedTrajectory& trajectory, const Polynomial& polynomial,
                      double tolerance) {
  const double begin = trajectory.startTime();
  const double end = trajectory.endTime();
  for (int i = 0; i <= 997; ++i) {
    const double t = begin + (end - begin) * i / 997.0;
    const Sample s = sampleAt(trajectory, t);
    for (int j = 0; j < trajectory.dof(); ++j) {
      EXPECT_NEAR(s.q[j], polynomial.value(j, t, 0), tolerance) << "q, joint " << j << " t=" << t;
      EXPECT_NEAR(s.v[j], polynomial.value(j, t, 1), tolerance) << "q', joint " << j << " t=" << t;
      EXPECT_NEAR(s.a[j], polynomial.value(j, t, 2), tolerance) << "q'', joint " << j << " t=" << t;
    }
  }
}

// ---- natural cubic spline ------------------------------------------------------------------

// Hand-derived: knots (0,0), (1,1), (2,0). Interior equation 1 m0 + 4 m1 + 1 m2 = 6 (-1 - 1)
// with m0 = m2 = 0 gives m1 = -3. On [0,1]: q = b t + (m1 - m0) t^3 / 6 = 1.5 t - 0.5 t^3
// (b = 1 - (2 m0 + m1)/6 = 1.5), so q(0.5) = 0.6875, q'(0.5) = 1.125, q''(0.5) = -1.5;
// by symmetry q(1.5) = 0.6875, q'(1.5) = -1.125, q''(1.5) = -1.5; q''(1) = -3.
TEST(TabulatedTrajectory, NaturalSplineHandComputedThreeKnots) {
  const TabulatedTrajectory trajectory((Vector(3) << 0.0, 1.0, 2.0).finished(),
                                       (Matrix(3, 1) << 0.0, 1.0, 0.0).finished());
  EXPECT_EQ(trajectory.interpolation(), Interpolation::kNaturalCubicSpline);
  Sample s = sampleAt(trajectory, 0.5);
  EXPECT_NEAR(s.q[0], 0.6875, 1e-14);
  EXPECT_NEAR(s.v[0], 1.125, 1e-14);
  EXPECT_NEAR(s.a[0], -1.5, 1e-14);
  s = sampleAt(trajectory, 1.5);
  EXPECT_NEAR(s.q[0], 0.6875, 1e-14);
  EXPECT_NEAR(s.v[0], -1.125, 1e-14);
  EXPECT_NEAR(s.a[0], -1.5, 1e-14);
  s = sampleAt(trajectory, 1.0);
  EXPECT_NEAR(s.q[0], 1.0, 1e-14);
  EXPECT_NEAR(s.v[0], 0.0, 1e-14);
  EXPECT_NEAR(s.a[0], -3.0, 1e-14);
  // Natural end conditions.
  EXPECT_NEAR(sampleAt(trajectory, 0.0).a[0], 0.0, 1e-14);
  EXPECT_NEAR(sampleAt(trajectory, 2.0).a[0], 0.0, 1e-14);
}

TEST(TabulatedTrajectory, NaturalSplineReproducesLinearMotionExactly) {
  const Vector times = randomTimes(9, -1.0, 4.0, 7);
  const Polynomial line = randomPolynomial(1, 3, 11);
  const TabulatedTrajectory trajectory(times, line.table(times, 0));
  expectReproduces(trajectory, line, 1e-12);
}

TEST(TabulatedTrajectory, NaturalSplineIsC2AndInterpolatesTheKnots) {
  const Vector times = randomTimes(12, 0.0, 5.0, 3);
  Matrix positions(12, 2);
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> distribution(-1.0, 1.0);
  for (int k = 0; k < 12; ++k) {
    positions(k, 0) = distribution(generator);
    positions(k, 1) = distribution(generator);
  }
  const TabulatedTrajectory trajectory(times, positions);
  const double epsilon = 1e-9;
  for (int k = 0; k < 12; ++k) {
    const Sample at = sampleAt(trajectory, times[k]);
    EXPECT_NEAR(at.q[0], positions(k, 0), 1e-13);
    EXPECT_NEAR(at.q[1], positions(k, 1), 1e-13);
    if (k == 0 || k == 11) continue;
    const Sample left = sampleAt(trajectory, times[k] - epsilon);
    const Sample right = sampleAt(trajectory, times[k] + epsilon);
    // Random data gives |q'''| up to ~100: q'' changes by ~2e-7 over 2 epsilon.
    EXPECT_LT((right.q - left.q).cwiseAbs().maxCoeff(), 1e-7) << "knot " << k;
    EXPECT_LT((right.v - left.v).cwiseAbs().maxCoeff(), 1e-7) << "knot " << k;
    EXPECT_LT((right.a - left.a).cwiseAbs().maxCoeff(), 1e-6) << "knot " << k;
  }
}

// Maximum error of the natural spline of f on [0, 2 pi] with count knots, in q, q', q''.
Eigen::Vector3d splineError(const std::function<double(double, int)>& f, int count) {
  Vector times(count);
  Matrix positions(count, 1);
  for (int k = 0; k < count; ++k) {
    times[k] = 2.0 * kPi * k / (count - 1);
    positions(k, 0) = f(times[k], 0);
  }
  const TabulatedTrajectory trajectory(times, positions);
  Eigen::Vector3d error = Eigen::Vector3d::Zero();
  for (int i = 0; i <= 4000; ++i) {
    const double t = 2.0 * kPi * i / 4000.0;
    const Sample s = sampleAt(trajectory, t);
    error[0] = std::max(error[0], std::abs(s.q[0] - f(t, 0)));
    error[1] = std::max(error[1], std::abs(s.v[0] - f(t, 1)));
    error[2] = std::max(error[2], std::abs(s.a[0] - f(t, 2)));
  }
  return error;
}

// sin has sin'' = 0 at 0 and 2 pi, so the natural end condition is exact and the spline
// converges at the textbook rates: halving h divides the error by 2^4 = 16 in q, 2^3 = 8 in
// q' and 2^2 = 4 in q''.
TEST(TabulatedTrajectory, NaturalSplineConvergesFourthOrderOnSine) {
  const auto sine = [](double t, int derivative) {
    const double values[] = {std::sin(t), std::cos(t), -std::sin(t)};
    return values[derivative];
  };
  const Eigen::Vector3d coarse = splineError(sine, 17);  // h = pi / 8
  const Eigen::Vector3d fine = splineError(sine, 33);    // h = pi / 16
  std::printf("sine, error ratio h = pi/8 : pi/16: q %.2f, q' %.2f, q'' %.2f\n",
              coarse[0] / fine[0], coarse[1] / fine[1], coarse[2] / fine[2]);
  EXPECT_LT(coarse[0], 1e-3);
  EXPECT_NEAR(coarse[0] / fine[0], 16.0, 2.0) << coarse[0] << " / " << fine[0];
  EXPECT_NEAR(coarse[1] / fine[1], 8.0, 1.5) << coarse[1] << " / " << fine[1];
  EXPECT_NEAR(coarse[2] / fine[2], 4.0, 0.7) << coarse[2] << " / " << fine[2];
}

// The documented limitation: cos'' = -1 at the ends, the natural condition forces 0 there and
// the error near the ends drops only with h^2 (ratio ~4 instead of 16).
TEST(TabulatedTrajectory, NaturalSplineIsSecondOrderWhenEndAccelerationIsNotZero) {
  const auto cosine = [](double t, int derivative) {
    const double values[] = {std::cos(t), -std::sin(t), -std::cos(t)};
    return values[derivative];
  };
  const Eigen::Vector3d coarse = splineError(cosine, 17);
  const Eigen::Vector3d fine = splineError(cosine, 33);
  std::printf("cosine, error ratio h = pi/8 : pi/16: q %.2f\n", coarse[0] / fine[0]);
  EXPECT_NEAR(coarse[0] / fine[0], 4.0, 1.0) << coarse[0] << " / " << fine[0];
}

// ---- Hermite -----------------------------------------------------------------------------

TEST(TabulatedTrajectory, CubicHermiteReproducesAnyCubic) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Vector times = randomTimes(7, -1.0, 2.5, seed);
    const Polynomial cubic = randomPolynomial(3, 3, 100 + seed);
    const TabulatedTrajectory trajectory(times, cubic.table(times, 0), cubic.table(times, 1));
    EXPECT_EQ(trajectory.interpolation(), Interpolation::kCubicHermite);
    expectReproduces(trajectory, cubic, 1e-10);
  }
}

TEST(TabulatedTrajectory, QuinticHermiteReproducesAnyQuintic) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Vector times = randomTimes(6, -1.0, 2.0, seed);
    const Polynomial quintic = randomPolynomial(5, 2, 200 + seed);
    const TabulatedTrajectory trajectory(times, quintic.table(times, 0), quintic.table(times, 1),
                                         quintic.table(times, 2));
    EXPECT_EQ(trajectory.interpolation(), Interpolation::kQuinticHermite);
    expectReproduces(trajectory, quintic, 1e-9);
  }
}

// A cubic Hermite cannot reproduce a quartic: guards against the test above passing for any
// interpolant (the quintic test would then also be meaningless).
TEST(TabulatedTrajectory, CubicHermiteDoesNotReproduceAQuartic) {
  const Vector times = randomTimes(5, 0.0, 2.0, 9);
  const Polynomial quartic = randomPolynomial(4, 1, 77);
  const TabulatedTrajectory trajectory(times, quartic.table(times, 0), quartic.table(times, 1));
  double error = 0.0;
  for (int k = 0; k + 1 < times.size(); ++k) {
    const double middle = 0.5 * (times[k] + times[k + 1]);
    error =
        std::max(error, std::abs(sampleAt(trajectory, middle).q[0] - quartic.value(0, middle, 0)));
  }
  EXPECT_GT(error, 1e-4);
}

TEST(TabulatedTrajectory, HermiteIsExactAtTheKnots) {
  const Vector times = randomTimes(8, 0.0, 3.0, 21);
  std::mt19937 generator(22);
  std::uniform_real_distribution<double> distribution(-1.0, 1.0);
  Matrix positions(8, 2), velocities(8, 2), accelerations(8, 2);
  for (int k = 0; k < 8; ++k) {
    for (int j = 0; j < 2; ++j) {
      positions(k, j) = distribution(generator);
      velocities(k, j) = distribution(generator);
      accelerations(k, j) = distribution(generator);
    }
  }
  const TabulatedTrajectory cubic(times, positions, velocities);
  const TabulatedTrajectory quintic(times, positions, velocities, accelerations);
  for (int k = 0; k < 8; ++k) {
    const Sample c = sampleAt(cubic, times[k]);
    const Sample p = sampleAt(quintic, times[k]);
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(c.q[j], positions(k, j), 1e-13);
      EXPECT_NEAR(c.v[j], velocities(k, j), 1e-12);
      EXPECT_NEAR(p.q[j], positions(k, j), 1e-13);
      EXPECT_NEAR(p.v[j], velocities(k, j), 1e-12);
      EXPECT_NEAR(p.a[j], accelerations(k, j), 1e-10);
    }
  }
}

// ---- derivatives against finite differences, all three kinds ---------------------------------

TEST(TabulatedTrajectory, DerivativesMatchFiniteDifferences) {
  const Vector times = randomTimes(10, 0.0, 4.0, 31);
  const auto f = [](double t, int joint, int derivative) {
    const double w = 1.3 + joint;
    const double values[] = {std::sin(w * t) + 0.2 * t * t, w * std::cos(w * t) + 0.4 * t,
                             -w * w * std::sin(w * t) + 0.4};
    return values[derivative];
  };
  Matrix positions(10, 2), velocities(10, 2), accelerations(10, 2);
  for (int k = 0; k < 10; ++k) {
    for (int j = 0; j < 2; ++j) {
      positions(k, j) = f(times[k], j, 0);
      velocities(k, j) = f(times[k], j, 1);
      accelerations(k, j) = f(times[k], j, 2);
    }
  }
  const TabulatedTrajectory spline(times, positions);
  const TabulatedTrajectory cubic(times, positions, velocities);
  const TabulatedTrajectory quintic(times, positions, velocities, accelerations);
  std::mt19937 generator(32);
  std::uniform_real_distribution<double> time_distribution(0.0, 4.0);
  const double h = 1e-6;
  for (const TabulatedTrajectory* trajectory : {&spline, &cubic, &quintic}) {
    int checked = 0;
    while (checked < 100) {
      const double t = time_distribution(generator);
      if (((times.array() - t).abs() < 10 * h).any()) continue;  // q'' of cubic Hermite jumps
      const Sample minus = sampleAt(*trajectory, t - h);
      const Sample center = sampleAt(*trajectory, t);
      const Sample plus = sampleAt(*trajectory, t + h);
      // Truncation h^2/6 |q'''| ~ 1e-11; rounding eps |q| / h ~ 1e-9.
      for (int j = 0; j < 2; ++j) {
        EXPECT_NEAR(center.v[j], (plus.q[j] - minus.q[j]) / (2 * h), 1e-7)
            << toString(trajectory->interpolation()) << " t=" << t;
        EXPECT_NEAR(center.a[j], (plus.v[j] - minus.v[j]) / (2 * h), 1e-6)
            << toString(trajectory->interpolation()) << " t=" << t;
      }
      ++checked;
    }
  }
  // Using more of the table pays: on this coarse table (h up to ~0.6 s) the error in q drops
  // from the spline (O(h^2) at the ends here: f'' != 0 there) to the cubic Hermite (O(h^4))
  // to the quintic Hermite (O(h^6)).
  double error[3] = {0.0, 0.0, 0.0};
  const TabulatedTrajectory* kinds[3] = {&spline, &cubic, &quintic};
  for (int i = 0; i <= 4000; ++i) {
    const double t = 4.0 * i / 4000.0;
    for (int kind = 0; kind < 3; ++kind) {
      const Sample s = sampleAt(*kinds[kind], t);
      for (int j = 0; j < 2; ++j)
        error[kind] = std::max(error[kind], std::abs(s.q[j] - f(t, j, 0)));
    }
  }
  std::printf("max |q - f|: spline %.3g, cubic Hermite %.3g, quintic Hermite %.3g\n", error[0],
              error[1], error[2]);
  EXPECT_LT(error[2], 5e-4);
  EXPECT_LT(error[2], error[1] / 5.0);
  EXPECT_LT(error[1], error[0]);
}

// ---- outside the table -----------------------------------------------------------------------

TEST(TabulatedTrajectory, HoldsFirstAndLastSampleWithZeroVelocityAndAcceleration) {
  const Vector times = (Vector(3) << 1.0, 2.0, 4.0).finished();
  const Matrix positions = (Matrix(3, 2) << 0.5, -1.0, 0.7, 0.0, 0.2, 3.0).finished();
  const Matrix velocities = (Matrix(3, 2) << 1.0, 2.0, 0.0, 0.0, -1.0, 0.5).finished();
  const Matrix accelerations = (Matrix(3, 2) << 0.3, 0.1, 0.0, 0.0, 0.4, -0.2).finished();
  const TabulatedTrajectory spline(times, positions);
  const TabulatedTrajectory cubic(times, positions, velocities);
  const TabulatedTrajectory quintic(times, positions, velocities, accelerations);
  for (const TabulatedTrajectory* trajectory : {&spline, &cubic, &quintic}) {
    EXPECT_DOUBLE_EQ(trajectory->startTime(), 1.0);
    EXPECT_DOUBLE_EQ(trajectory->endTime(), 4.0);
    EXPECT_EQ(trajectory->sampleCount(), 3);
    for (double t : {0.999999, 0.0, -1e9, -kInfinity}) {
      const Sample s = sampleAt(*trajectory, t);
      EXPECT_EQ(s.q, positions.row(0).transpose()) << "t=" << t;
      EXPECT_TRUE(s.v.isZero(0.0) && s.a.isZero(0.0)) << "t=" << t;
    }
    for (double t : {4.000001, 10.0, 1e9, kInfinity}) {
      const Sample s = sampleAt(*trajectory, t);
      EXPECT_EQ(s.q, positions.row(2).transpose()) << "t=" << t;
      EXPECT_TRUE(s.v.isZero(0.0) && s.a.isZero(0.0)) << "t=" << t;
    }
  }
  // At the end points themselves the interpolant is used: tabulated velocities are returned.
  EXPECT_NEAR(sampleAt(cubic, 1.0).v[1], 2.0, 1e-12);
  EXPECT_NEAR(sampleAt(quintic, 4.0).v[1], 0.5, 1e-12);
  EXPECT_NEAR(sampleAt(quintic, 4.0).a[0], 0.4, 1e-12);
}

TEST(TabulatedTrajectory, TwoKnotSplineIsLinear) {
  const TabulatedTrajectory trajectory((Vector(2) << 0.0, 2.0).finished(),
                                       (Matrix(2, 1) << 1.0, 2.0).finished());
  const Sample s = sampleAt(trajectory, 0.5);
  EXPECT_NEAR(s.q[0], 1.25, 1e-15);
  EXPECT_NEAR(s.v[0], 0.5, 1e-15);
  EXPECT_NEAR(s.a[0], 0.0, 1e-15);
}

TEST(TabulatedTrajectory, CloneSamplesTheSameAndNaNTimeGivesNaN) {
  const Vector times = randomTimes(5, 0.0, 1.0, 41);
  const Polynomial cubic = randomPolynomial(3, 2, 42);
  const TabulatedTrajectory trajectory(times, cubic.table(times, 0));
  const std::unique_ptr<Trajectory> copy = trajectory.clone();
  for (double t : {-1.0, 0.1, 0.5, 0.77, 2.0}) {
    EXPECT_EQ(sampleAt(trajectory, t).q, sampleAt(*copy, t).q);
    EXPECT_EQ(sampleAt(trajectory, t).a, sampleAt(*copy, t).a);
  }
  const Sample s = sampleAt(trajectory, std::nan(""));
  EXPECT_TRUE(s.q.array().isNaN().all() && s.v.array().isNaN().all() && s.a.array().isNaN().all());
  Vector wrong(3), v(2), a(2);
  trajectory.sample(0.5, wrong, v, a);
  EXPECT_TRUE(wrong.array().isNaN().all() && v.array().isNaN().all());
}

// ---- constructor checks, one per precondition --------------------------------------------

void expectConfigError(const std::function<void()>& make, const std::string& needle) {
  try {
    make();
    ADD_FAILURE() << "expected ConfigError mentioning '" << needle << "'";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
  }
}

TEST(TabulatedTrajectory, RejectsBadTables) {
  const Vector times = (Vector(3) << 0.0, 1.0, 2.0).finished();
  const Matrix positions = Matrix::Zero(3, 2);
  expectConfigError([&] { (void)TabulatedTrajectory(Vector::Zero(1), Matrix::Zero(1, 2)); },
                    "at least 2 samples");
  expectConfigError(
      [&] { (void)TabulatedTrajectory((Vector(3) << 0.0, 1.0, 1.0).finished(), positions); },
      "sample 3 (t = 1) is not greater than sample 2 (t = 1)");
  expectConfigError(
      [&] { (void)TabulatedTrajectory((Vector(3) << 0.0, 2.0, 1.0).finished(), positions); },
      "strictly increasing values, sample 3 (t = 1) is not greater than sample 2 (t = 2)");
  expectConfigError(
      [&] { (void)TabulatedTrajectory((Vector(3) << 0.0, NAN, 2.0).finished(), positions); },
      "sample 2 is nan");
  expectConfigError([&] { (void)TabulatedTrajectory(times, Matrix::Zero(4, 2)); },
                    "expected 3 rows");
  expectConfigError([&] { (void)TabulatedTrajectory(times, Matrix::Zero(3, 0)); },
                    "at least 1 column");
  Matrix bad_positions = positions;
  bad_positions(1, 1) = INFINITY;
  expectConfigError([&] { (void)TabulatedTrajectory(times, bad_positions); },
                    "positions: expected finite values, sample 2 joint 2 is inf");
  expectConfigError([&] { (void)TabulatedTrajectory(times, positions, Matrix::Zero(3, 3)); },
                    "velocities: expected 3 x 2");
  expectConfigError(
      [&] { (void)TabulatedTrajectory(times, positions, std::nullopt, Matrix::Zero(3, 2)); },
      "accelerations were given without velocities");
  expectConfigError(
      [&] { (void)TabulatedTrajectory(times, positions, Matrix::Zero(3, 2), Matrix::Zero(2, 2)); },
      "accelerations: expected 3 x 2");
}

}  // namespace
}  // namespace safetwist::trajectory
