#pragma once
// Shared by the geometry tests: random shapes, features and poses, the tests' own region
// classification of a shape's signed distance (written independently of src/geometry), and
// frames moving along explicit smooth curves of time with their exact motion fields.

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>

#include "safetwist/geometry/distance.hpp"

namespace safetwist::geometry::testing {

using Eigen::Matrix3d;
using Eigen::Vector3d;

inline double uniform(std::mt19937& rng, double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(rng);
}

inline Vector3d uniformVector(std::mt19937& rng, double low, double high) {
  return Vector3d(uniform(rng, low, high), uniform(rng, low, high), uniform(rng, low, high));
}

inline Vector3d normalVector(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> normal(0.0, sigma);
  return Vector3d(normal(rng), normal(rng), normal(rng));
}

/// A rotation drawn uniformly (a normalised Gaussian quaternion).
inline Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  return q.toRotationMatrix();
}

/// exp([v]x): the rotation by |v| about v.
inline Matrix3d expSkew(const Vector3d& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

inline const char* name(ShapeType type) {
  switch (type) {
    case ShapeType::kHalfSpace:
      return "half-space";
    case ShapeType::kSphere:
      return "sphere";
    case ShapeType::kCapsule:
      return "capsule";
    case ShapeType::kBox:
      return "box";
    case ShapeType::kCylinder:
      return "cylinder";
  }
  return "?";
}

constexpr ShapeType kShapeTypes[] = {ShapeType::kHalfSpace, ShapeType::kSphere, ShapeType::kCapsule,
                                     ShapeType::kBox, ShapeType::kCylinder};

/// A shape of the given type with random sizes between 0.05 and 0.5 m.
inline Shape randomShape(std::mt19937& rng, ShapeType type) {
  Shape shape;
  shape.type = type;
  shape.radius = uniform(rng, 0.05, 0.4);
  shape.half_length = uniform(rng, 0.05, 0.5);
  shape.half_sizes = uniformVector(rng, 0.05, 0.5);
  return shape;
}

/// Half the sizes of the shape's bounding box (the half-space: a slab of 0.5 m about z = 0,
/// 1 m wide).
inline Vector3d extent(const Shape& shape) {
  switch (shape.type) {
    case ShapeType::kHalfSpace:
      return Vector3d(1.0, 1.0, 0.5);
    case ShapeType::kSphere:
      return Vector3d::Constant(shape.radius);
    case ShapeType::kCapsule:
      return Vector3d(shape.radius, shape.radius, shape.radius + shape.half_length);
    case ShapeType::kBox:
      return shape.half_sizes;
    case ShapeType::kCylinder:
      return Vector3d(shape.radius, shape.radius, shape.half_length);
  }
  return Vector3d::Ones();
}

/// A local point around the shape: half of them inside its bounding box, half within 0.5 m
/// of it.
inline Vector3d pointAround(std::mt19937& rng, const Shape& shape) {
  const Vector3d half = extent(shape);
  const Vector3d reach =
      uniform(rng, 0.0, 1.0) < 0.5 ? half : Vector3d(half + Vector3d::Constant(0.5));
  return Vector3d(uniform(rng, -reach.x(), reach.x()), uniform(rng, -reach.y(), reach.y()),
                  uniform(rng, -reach.z(), reach.z()));
}

/// The smooth piece of d that a local point lies in (an id; equal ids: one smooth formula),
/// and how far the point is from the nearest change of piece or singular point (m): the
/// tests' own account of the file comment of distance.hpp.
struct Region {
  int id = 0;
  double margin = std::numeric_limits<double>::infinity();
  bool kink = false;  // on a kink of d inside a box or a cylinder (kinkOrRegion)
};

inline int sign(double x) { return x < 0.0 ? 0 : 1; }

inline Region region(const Shape& shape, const Vector3d& y) {
  Region out;
  switch (shape.type) {
    case ShapeType::kHalfSpace:
      return out;
    case ShapeType::kSphere:
      out.margin = y.norm();  // the centre
      return out;
    case ShapeType::kCapsule: {
      const double l = shape.half_length;
      const double rho = std::hypot(y.x(), y.y());
      out.id = y.z() > l ? 1 : (y.z() < -l ? 2 : 0);
      out.margin = std::abs(std::abs(y.z()) - l);
      if (out.id == 0) out.margin = std::min(out.margin, rho);  // the axis
      if (out.id != 0)
        out.margin = std::min(out.margin, (y - Vector3d(0, 0, y.z() > 0 ? l : -l)).norm());
      return out;
    }
    case ShapeType::kBox: {
      const Vector3d q = y.cwiseAbs() - shape.half_sizes;
      out.margin = q.cwiseAbs().minCoeff();
      if ((q.array() <= 0.0).all()) {
        // Inside: the nearest face, and the gap to the second nearest.
        int i = 0;
        const double best = q.maxCoeff(&i);
        double second = -std::numeric_limits<double>::infinity();
        for (int j = 0; j < 3; ++j) {
          if (j != i) second = std::max(second, q(j));
        }
        out.id = 100 + 2 * i + sign(y(i));
        out.margin = std::min({out.margin, best - second, std::abs(y(i))});
        return out;
      }
      for (int i = 0; i < 3; ++i) {
        out.id = out.id * 3 + (q(i) <= 0.0 ? 0 : 1 + sign(y(i)));
      }
      return out;
    }
    case ShapeType::kCylinder: {
      const double rho = std::hypot(y.x(), y.y());
      const double a = rho - shape.radius;
      const double b = std::abs(y.z()) - shape.half_length;
      out.margin = std::min({std::abs(a), std::abs(b), rho});
      if (a <= 0.0 && b <= 0.0) {
        const bool side = a >= b;
        out.id = side ? 10 : 11 + sign(y.z());
        out.margin = std::min(out.margin, std::abs(a - b));
        if (!side) out.margin = std::min(out.margin, std::abs(y.z()));
        return out;
      }
      out.id = (a > 0.0 ? 1 : 0) + (b > 0.0 ? 2 + 2 * sign(y.z()) : 0);
      return out;
    }
  }
  return out;
}

/// For a point inside a box or a cylinder on a kink of d (two pieces tie within 1e-9 m: two
/// faces, or the side and a cap), the kink as a region of its own (where a segment's
/// minimiser stays while it crosses the kink), with the margin to the other changes of piece;
/// otherwise region().
inline Region kinkOrRegion(const Shape& shape, const Vector3d& y) {
  const Region plain = region(shape, y);
  constexpr double kTie = 1e-9;
  Region out;
  out.kink = true;
  if (shape.type == ShapeType::kBox) {
    // The six faces' pieces sigma y_k - h_k (two opposite faces tie on the middle plane).
    if (((y.cwiseAbs() - shape.half_sizes).array() > 0.0).any()) return plain;
    double value[6];
    int order[6];
    for (int face = 0; face < 6; ++face) {
      value[face] = (face % 2 == 0 ? y(face / 2) : -y(face / 2)) - shape.half_sizes(face / 2);
      order[face] = face;
    }
    std::sort(order, order + 6, [&](int i, int j) { return value[i] > value[j]; });
    if (value[order[0]] - value[order[1]] > kTie) return plain;
    out.id = 300 + 10 * std::min(order[0], order[1]) + std::max(order[0], order[1]);
    out.margin = value[order[1]] - value[order[2]];
    return out;
  }
  if (shape.type == ShapeType::kCylinder) {
    // The side rho - r and the caps +-z - l (which tie on the middle plane).
    const double rho = std::hypot(y.x(), y.y());
    const double value[3] = {rho - shape.radius, y.z() - shape.half_length,
                             -y.z() - shape.half_length};
    if (value[0] > 0.0 || value[1] > 0.0 || value[2] > 0.0) return plain;
    int order[3] = {0, 1, 2};
    std::sort(order, order + 3, [&](int i, int j) { return value[i] > value[j]; });
    if (value[order[0]] - value[order[1]] > kTie) return plain;
    out.id = 30 + 3 * std::min(order[0], order[1]) + std::max(order[0], order[1]);
    out.margin = value[order[1]] - value[order[2]];
    if (order[0] == 0 || order[1] == 0) out.margin = std::min(out.margin, rho);
    return out;
  }
  return plain;
}

/// A random feature: a point (radius 0), a sphere or a capsule.
enum class FeatureKind { kPoint, kSphere, kCapsule };

inline const char* name(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::kPoint:
      return "point";
    case FeatureKind::kSphere:
      return "sphere";
    case FeatureKind::kCapsule:
      return "capsule";
  }
  return "?";
}

constexpr FeatureKind kFeatureKinds[] = {FeatureKind::kPoint, FeatureKind::kSphere,
                                         FeatureKind::kCapsule};

inline Feature randomFeature(std::mt19937& rng, FeatureKind kind) {
  Feature feature;
  feature.p0 = uniformVector(rng, -0.3, 0.3);
  feature.p1 = feature.p0;
  if (kind != FeatureKind::kPoint) feature.radius = uniform(rng, 0.02, 0.15);
  if (kind == FeatureKind::kCapsule) {
    Vector3d axis = normalVector(rng, 1.0);
    axis *= uniform(rng, 0.1, 0.6) / axis.norm();
    feature.p1 = feature.p0 + axis;
  }
  return feature;
}

/// A frame moving along o(t) = o0 + v0 t + a0 t^2 / 2, R(t) = E1(t) E2(t) E3(t) R0 with
/// E1 = exp(t [a]x), E2 = exp(t [b]x), E3 = exp(t^2 / 2 [c]x). From R' = [w]x R:
///   w(t) = a + E1 b + E1 E2 c t,
///   alpha(t) = w' = a x (E1 b) + a x (E1 E2 c t) + E1 (b x (E2 c t)) + E1 E2 c
/// (at t = 0: w = a + b, alpha = a x b + c, independent random vectors).
struct MotionCurve {
  Vector3d o0 = Vector3d::Zero(), v0 = Vector3d::Zero(), a0 = Vector3d::Zero();
  Vector3d a = Vector3d::Zero(), b = Vector3d::Zero(), c = Vector3d::Zero();
  Matrix3d r0 = Matrix3d::Identity();

  RigidMotion at(double t) const {
    const Matrix3d e1 = expSkew(a * t);
    const Matrix3d e2 = expSkew(b * t);
    const Matrix3d e3 = expSkew(c * (0.5 * t * t));
    RigidMotion m;
    m.position = o0 + v0 * t + 0.5 * a0 * t * t;
    m.velocity = v0 + a0 * t;
    m.acceleration = a0;
    m.rotation = e1 * e2 * e3 * r0;
    const Vector3d ct = c * t;
    m.angular_velocity = a + e1 * b + e1 * e2 * ct;
    m.angular_acceleration =
        a.cross(e1 * b) + a.cross(e1 * e2 * ct) + e1 * b.cross(e2 * ct) + e1 * e2 * c;
    return m;
  }
};

/// A random curve through pose (o0, R0) with velocities and accelerations of order `speed`
/// (m/s, rad/s; their squares for the accelerations).
inline MotionCurve randomCurve(std::mt19937& rng, const Vector3d& o0, const Matrix3d& r0,
                               double speed) {
  MotionCurve curve;
  curve.o0 = o0;
  curve.r0 = r0;
  curve.v0 = normalVector(rng, speed);
  curve.a0 = normalVector(rng, speed * speed);
  curve.a = normalVector(rng, speed);
  curve.b = normalVector(rng, speed);
  curve.c = normalVector(rng, speed * speed);
  return curve;
}

}  // namespace safetwist::geometry::testing
