// signedDistance of every shape: hand-derived values, gradients and Hessians against central
// finite differences at random points inside and outside, the degenerate points; the motion
// of a point of a moving frame and of an attached frame against finite differences in time.

#include "safetwist/geometry/distance.hpp"

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "geometry/geometry_test_support.hpp"

namespace safetwist::geometry {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using namespace testing;

Shape makeShape(ShapeType type, double radius, double half_length,
                const Vector3d& half_sizes = Vector3d::Zero()) {
  Shape shape;
  shape.type = type;
  shape.radius = radius;
  shape.half_length = half_length;
  shape.half_sizes = half_sizes;
  return shape;
}

void expectDistance(const Shape& shape, const Vector3d& y, double value, const Vector3d& gradient,
                    const Matrix3d& hessian) {
  const SignedDistance d = signedDistance(shape, y);
  EXPECT_NEAR(d.value, value, 1e-15) << name(shape.type) << " at " << y.transpose();
  EXPECT_LE((d.gradient - gradient).cwiseAbs().maxCoeff(), 1e-15)
      << name(shape.type) << " at " << y.transpose() << ": " << d.gradient.transpose();
  EXPECT_LE((d.hessian - hessian).cwiseAbs().maxCoeff(), 1e-15)
      << name(shape.type) << " at " << y.transpose() << ":\n"
      << d.hessian;
}

Matrix3d outer(const Vector3d& v) { return v * v.transpose(); }

TEST(SignedDistance, HandValues) {
  const Matrix3d eye = Matrix3d::Identity();
  const Vector3d ex = Vector3d::UnitX(), ey = Vector3d::UnitY(), ez = Vector3d::UnitZ();

  expectDistance(makeShape(ShapeType::kHalfSpace, 0, 0), Vector3d(1, 2, -0.25), -0.25, ez,
                 Matrix3d::Zero());

  // Sphere r = 1 at (0, 3, 4): |y| = 5, d = 4, Hessian (I - n n^T) / 5.
  const Shape sphere = makeShape(ShapeType::kSphere, 1.0, 0);
  const Vector3d n(0, 0.6, 0.8);
  expectDistance(sphere, Vector3d(0, 3, 4), 4.0, n, (eye - outer(n)) / 5.0);

  // Capsule r = 0.5, l = 1: beyond the end (0, 0, 3): 3 - 1 - 0.5, the Hessian of the
  // distance to the end point; beside the segment (2, 0, 0.5): 2 - 0.5, the curvature 1/2 of
  // the distance to the axis along y only.
  const Shape capsule = makeShape(ShapeType::kCapsule, 0.5, 1.0);
  expectDistance(capsule, Vector3d(0, 0, 3), 1.5, ez, (eye - outer(ez)) / 2.0);
  expectDistance(capsule, Vector3d(2, 0, 0.5), 1.5, ex, outer(ey) / 2.0);

  // Box with half sizes (1, 2, 3): the corner region at (2, 3, 4) is sqrt(3) away from the
  // vertex (1, 2, 3); the edge region at (2, 3, 0) sqrt(2) from the edge along z; a face
  // region; inside, minus the distance to the nearest face (x = 1, 0.5 away).
  const Shape box = makeShape(ShapeType::kBox, 0, 0, Vector3d(1, 2, 3));
  const Vector3d corner = Vector3d(1, 1, 1) / std::sqrt(3.0);
  expectDistance(box, Vector3d(2, 3, 4), std::sqrt(3.0), corner,
                 (eye - outer(corner)) / std::sqrt(3.0));
  const Vector3d edge = Vector3d(-1, 1, 0) / std::sqrt(2.0);
  expectDistance(box, Vector3d(-2, 3, 0.5), std::sqrt(2.0), edge,
                 (eye - outer(ez) - outer(edge)) / std::sqrt(2.0));
  expectDistance(box, Vector3d(0.5, -4.5, 1), 2.5, -ey, Matrix3d::Zero());
  expectDistance(box, Vector3d(-0.5, 0.25, 1), -0.5, -ex, Matrix3d::Zero());

  // Cylinder r = 1, l = 2. Rim region at (4, 0, 6): (rho - r, z - l) = (3, 4), d = 5,
  // gradient (0.6, 0, 0.8); Hessian by hand: along y, rho = 4 + y^2 / 8, so
  // d = 5 + (3 / 5) y^2 / 8 and d_yy = 3 / 20; in the (x, z) plane d is the distance to the
  // point (1, 0, 2): (I - g g^T) / 5 there.
  const Shape cylinder = makeShape(ShapeType::kCylinder, 1.0, 2.0);
  Matrix3d rim = Matrix3d::Zero();
  rim(0, 0) = (1 - 0.36) / 5;
  rim(2, 2) = (1 - 0.64) / 5;
  rim(0, 2) = rim(2, 0) = -0.48 / 5;
  rim(1, 1) = 3.0 / 20.0;
  expectDistance(cylinder, Vector3d(4, 0, 6), 5.0, Vector3d(0.6, 0, 0.8), rim);
  // Side region at (0, -3, 1): 2 away, curvature 1/3 along x; cap region at (0.5, 0, -3);
  // inside at (0.5, 0, 0.3): the side is the nearest (-0.5 vs -1.7), curvature 1/0.5 along y.
  expectDistance(cylinder, Vector3d(0, -3, 1), 2.0, -ey, outer(ex) / 3.0);
  expectDistance(cylinder, Vector3d(0.5, 0, -3), 1.0, -ez, Matrix3d::Zero());
  expectDistance(cylinder, Vector3d(0.5, 0, 0.3), -0.5, ex, outer(ey) / 0.5);
  expectDistance(cylinder, Vector3d(0.1, 0, 1.9), -0.1, ez, Matrix3d::Zero());
}

TEST(SignedDistance, DegeneratePointsHaveExactValuesUnitGradientsFiniteHessians) {
  struct Case {
    Shape shape;
    Vector3d y;
    double value;
  };
  const Case cases[] = {
      {makeShape(ShapeType::kSphere, 0.3, 0), Vector3d::Zero(), -0.3},
      {makeShape(ShapeType::kCapsule, 0.3, 0.5), Vector3d(0, 0, 0.2), -0.3},
      {makeShape(ShapeType::kCapsule, 0.3, 0.5), Vector3d(0, 0, 0.5), -0.3},
      {makeShape(ShapeType::kCylinder, 0.3, 0.5), Vector3d(0, 0, 0.1), -0.3},
      {makeShape(ShapeType::kCylinder, 0.3, 0.5), Vector3d(0, 0, 0.4), -0.1},
      {makeShape(ShapeType::kBox, 0, 0, Vector3d(0.2, 0.2, 0.4)), Vector3d(0, 0, 0.1), -0.2},
      {makeShape(ShapeType::kBox, 0, 0, Vector3d(0.2, 0.3, 0.4)), Vector3d::Zero(), -0.2},
  };
  for (const Case& c : cases) {
    const SignedDistance d = signedDistance(c.shape, c.y);
    EXPECT_DOUBLE_EQ(d.value, c.value) << name(c.shape.type) << " at " << c.y.transpose();
    EXPECT_NEAR(d.gradient.norm(), 1.0, 1e-15) << name(c.shape.type);
    EXPECT_TRUE(d.hessian.allFinite()) << name(c.shape.type);
    // A subgradient of the convex d: d(y + v) >= d(y) + g^T v for all v.
    std::mt19937 rng(5);
    for (int k = 0; k < 100; ++k) {
      const Vector3d v = uniformVector(rng, -0.1, 0.1);
      EXPECT_GE(signedDistance(c.shape, c.y + v).value, d.value + d.gradient.dot(v) - 1e-15)
          << name(c.shape.type) << " at " << c.y.transpose() << " + " << v.transpose();
    }
  }
}

// The gradient against central differences of d, the Hessian against central differences of
// the gradient, at 2000 random points per shape type (sizes 0.05 to 0.5 m; half of the points
// in the bounding box, so that about a third to a half of them are inside). The step is
// 1e-4 of the distance to the nearest change of smooth piece (Region::margin; at most 1e-4 m),
// so that both stencil points stay in the piece and the truncation error, (h / rho)^2 of the
// curvature 1/rho, stays below 1e-8; the points less than 1e-4 m from a change of piece are
// skipped (counted, at most 1%). Errors: gradient max-norm (|g| = 1); Hessian max-norm
// relative to max(|H|_max, 1 / m).
TEST(SignedDistance, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(20261218);
  const int points = 2000;
  for (const ShapeType type : kShapeTypes) {
    int skipped = 0;
    int inside = 0;
    double gradient_error = 0.0;
    double hessian_error = 0.0;
    for (int k = 0; k < points; ++k) {
      const Shape shape = randomShape(rng, type);
      const Vector3d y = pointAround(rng, shape);
      const Region piece = region(shape, y);
      if (piece.margin < 1e-4) {
        ++skipped;
        continue;
      }
      const SignedDistance d = signedDistance(shape, y);
      if (d.value < 0.0) ++inside;
      ASSERT_NEAR(d.gradient.norm(), 1.0, 1e-14) << name(type) << " at " << y.transpose();
      const double h = 1e-4 * std::min(piece.margin, 1.0);
      Vector3d gradient_fd;
      Matrix3d hessian_fd;
      for (int i = 0; i < 3; ++i) {
        const Vector3d step = Vector3d::Unit(i) * h;
        const SignedDistance plus = signedDistance(shape, y + step);
        const SignedDistance minus = signedDistance(shape, y - step);
        gradient_fd(i) = (plus.value - minus.value) / (2 * h);
        hessian_fd.col(i) = (plus.gradient - minus.gradient) / (2 * h);
      }
      const double ge = (gradient_fd - d.gradient).cwiseAbs().maxCoeff();
      const double he = (hessian_fd - d.hessian).cwiseAbs().maxCoeff() /
                        std::max(d.hessian.cwiseAbs().maxCoeff(), 1.0);
      gradient_error = std::max(gradient_error, ge);
      hessian_error = std::max(hessian_error, he);
      EXPECT_LE(ge, 1e-6) << name(type) << " at " << y.transpose();
      EXPECT_LE(he, 1e-6) << name(type) << " at " << y.transpose() << ":\n"
                          << d.hessian << "\nfinite differences:\n"
                          << hessian_fd;
      // Symmetric (a Hessian) and positive semidefinite (d is convex).
      EXPECT_LE((d.hessian - d.hessian.transpose()).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_GE(Eigen::SelfAdjointEigenSolver<Matrix3d>(d.hessian).eigenvalues().minCoeff(),
                -1e-12);
    }
    std::printf(
        "%-10s points %d, skipped %d (< 1e-4 m from a change of piece), inside %d: "
        "max gradient error %.2e, max Hessian error %.2e\n",
        name(type), points, skipped, inside, gradient_error, hessian_error);
    EXPECT_LE(skipped, points / 100) << name(type);
    if (type != ShapeType::kHalfSpace) {
      EXPECT_GE(inside, points / 10) << name(type);
      EXPECT_LE(inside, points * 9 / 10) << name(type);
    }
  }
}

// The points of a moving frame: x(t) = o(t) + R(t) p against pointVelocity and
// pointAcceleration; the attached frame's pose against the composition and its motion
// against finite differences of that pose (R' = [w]x R for the rotation).
TEST(RigidMotion, PointMotionAndAttachedFramesMatchFiniteDifferences) {
  std::mt19937 rng(7);
  const double h = 1e-5;
  auto skew = [](const Vector3d& v) {
    Matrix3d s;
    s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return s;
  };
  for (int k = 0; k < 200; ++k) {
    const MotionCurve curve = randomCurve(rng, uniformVector(rng, -1, 1), randomRotation(rng), 1.0);
    RigidMotion local;
    local.position = uniformVector(rng, -0.5, 0.5);
    local.rotation = randomRotation(rng);
    local.velocity = Vector3d(3, 4, 5);  // ignored
    const Vector3d p = local.position;
    auto point = [&](double t) {
      const RigidMotion m = curve.at(t);
      return Vector3d(m.position + m.rotation * p);
    };
    const RigidMotion m = curve.at(0.0);
    const Vector3d x = point(0.0);
    const Vector3d v_fd = (point(h) - point(-h)) / (2 * h);
    const Vector3d a_fd = (point(h) - 2 * x + point(-h)) / (h * h);
    EXPECT_LE((m.pointVelocity(x) - v_fd).norm(), 1e-8);
    EXPECT_LE((m.pointAcceleration(x) - a_fd).norm(), 1e-4);

    // The curve's own fields: R' = [w]x R and alpha = w'.
    const Matrix3d r_fd = (curve.at(h).rotation - curve.at(-h).rotation) / (2 * h);
    EXPECT_LE((r_fd - skew(m.angular_velocity) * m.rotation).norm(), 1e-8);
    const Vector3d alpha_fd =
        (curve.at(h).angular_velocity - curve.at(-h).angular_velocity) / (2 * h);
    EXPECT_LE((alpha_fd - m.angular_acceleration).norm(), 1e-8);

    auto frame = [&](double t) { return attached(curve.at(t), local); };
    const RigidMotion f = frame(0.0);
    EXPECT_LE((f.position - x).norm(), 1e-15);
    EXPECT_LE((f.rotation - m.rotation * local.rotation).norm(), 1e-15);
    EXPECT_LE((f.velocity - (frame(h).position - frame(-h).position) / (2 * h)).norm(), 1e-8);
    EXPECT_LE((f.acceleration - (frame(h).velocity - frame(-h).velocity) / (2 * h)).norm(), 1e-8);
    const Matrix3d fr_fd = (frame(h).rotation - frame(-h).rotation) / (2 * h);
    EXPECT_LE((fr_fd - skew(f.angular_velocity) * f.rotation).norm(), 1e-8);
    EXPECT_LE((f.angular_acceleration -
               (frame(h).angular_velocity - frame(-h).angular_velocity) / (2 * h))
                  .norm(),
              1e-8);
  }
}

}  // namespace
}  // namespace safetwist::geometry
