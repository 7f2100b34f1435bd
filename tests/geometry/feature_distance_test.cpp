// featureDistance: D' and D'' against finite differences in time for every feature kind and
// shape type on frames moving along explicit curves; the gradient n^T J against finite
// differences in the joint angles of a 2-link chain; self-collision pairs against an
// independent segment-segment distance; a common rigid motion changes nothing; the Newton
// minimisation against a dense search; extreme inputs give finite results.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "safetwist/geometry/distance.hpp"

#include "geometry/geometry_test_support.hpp"

namespace safetwist::geometry {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using namespace testing;

// A random placement of a feature about a shape: the shape's frame B anywhere within 1 m of
// the origin, the feature's frame A placed so that the feature's middle is at a random point
// of the shape's (enlarged) bounding box; both moving at speeds of order 1 (m/s, rad/s).
struct Placement {
  Feature feature;
  Shape shape;
  MotionCurve a;
  MotionCurve b;
};

Placement randomPlacement(std::mt19937& rng, FeatureKind kind, ShapeType type) {
  Placement p;
  p.feature = randomFeature(rng, kind);
  p.shape = randomShape(rng, type);
  const Vector3d ob = uniformVector(rng, -1, 1);
  const Matrix3d rb = randomRotation(rng);
  const Matrix3d ra = randomRotation(rng);
  const Vector3d middle = ob + rb * pointAround(rng, p.shape);
  const Vector3d oa = middle - ra * (0.5 * (p.feature.p0 + p.feature.p1));
  p.a = randomCurve(rng, oa, ra, 1.0);
  p.b = randomCurve(rng, ob, rb, 1.0);
  return p;
}

FeatureDistance at(const Placement& p, double t) {
  return featureDistance(p.feature, p.a.at(t), p.shape, p.b.at(t));
}

// The piece of d the witness is in, and whether s* is at an end: D is twice differentiable
// in t where neither changes.
struct Phase {
  int region = 0;
  int end = 0;  // 0: s* inside (0, 1), 1: s* = 0, 2: s* = 1
  double margin = 0.0;
  bool kink = false;
};

Phase phase(const Placement& p, double t, const FeatureDistance& d) {
  const RigidMotion b = p.b.at(t);
  const Vector3d y = b.rotation.transpose() * (d.witness - b.position);
  const Region r = kinkOrRegion(p.shape, y);
  Phase out;
  out.region = r.id;
  out.margin = r.margin;
  out.kink = r.kink;
  if (!p.feature.isPoint()) out.end = d.s == 0.0 ? 1 : (d.s == 1.0 ? 2 : 0);
  return out;
}

// D' against the central difference of D, and D'' against that of D', at 1000 placements
// for each feature kind and shape type. Errors relative to max(|D'|, 1 m/s) and
// max(|D''|, 1 m/s^2) (the scale: speeds of order 1). The step h = 1e-6 s; a placement is
// skipped when the witness changes piece of d or s* enters or leaves an end within +-h (D''
// jumps there), or when the witness is within 1e-3 m of a change of piece or a singular
// point (the finite differences' truncation error grows as (h v / rho)^2 near an edge or an
// axis); the skipped are counted (at most 5%).
TEST(FeatureDistance, TimeDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(1812);
  const int placements = 1000;
  const double h = 1e-6;
  double worst_rate = 0.0;
  double worst_second = 0.0;
  for (const FeatureKind kind : kFeatureKinds) {
    for (const ShapeType type : kShapeTypes) {
      int skipped = 0;
      int interior = 0;
      int penetrating = 0;
      int kinks = 0;
      double rate_error = 0.0;
      double second_error = 0.0;
      for (int k = 0; k < placements; ++k) {
        const Placement p = randomPlacement(rng, kind, type);
        const FeatureDistance d0 = at(p, 0.0);
        const FeatureDistance dp = at(p, h);
        const FeatureDistance dm = at(p, -h);
        ASSERT_TRUE(std::isfinite(d0.value) && std::isfinite(d0.rate) && std::isfinite(d0.second));
        const Phase f0 = phase(p, 0.0, d0);
        const Phase fp = phase(p, h, dp);
        const Phase fm = phase(p, -h, dm);
        if (f0.region != fp.region || f0.region != fm.region || f0.end != fp.end ||
            f0.end != fm.end || f0.margin < 1e-3) {
          ++skipped;
          continue;
        }
        if (f0.end == 0 && !p.feature.isPoint()) ++interior;
        if (d0.value < 0.0) ++penetrating;
        const double rate_fd = (dp.value - dm.value) / (2 * h);
        const double second_fd = (dp.rate - dm.rate) / (2 * h);
        const double re = std::abs(rate_fd - d0.rate) / std::max(std::abs(d0.rate), 1.0);
        const double se = std::abs(second_fd - d0.second) / std::max(std::abs(d0.second), 1.0);
        rate_error = std::max(rate_error, re);
        second_error = std::max(second_error, se);
        EXPECT_LE(re, 1e-6) << name(kind) << " vs " << name(type) << " #" << k << ": D' " << d0.rate
                            << ", finite differences " << rate_fd;
        EXPECT_LE(se, 1e-6) << name(kind) << " vs " << name(type) << " #" << k << ": D'' "
                            << d0.second << ", finite differences " << second_fd << " (s = " << d0.s
                            << ", D = " << d0.value << ")";
        // Unit, except on a kink: the convex combination of the two pieces' normals.
        if (f0.kink) {
          ++kinks;
          EXPECT_LE(d0.normal.norm(), 1.0 + 1e-12);
        } else {
          EXPECT_NEAR(d0.normal.norm(), 1.0, 1e-12);
        }
      }
      std::printf(
          "%-7s vs %-10s placements %d, skipped %d, s* inside (0, 1) %d, D < 0 %d, "
          "on a kink %d, max D' error %.2e, max D'' error %.2e\n",
          name(kind), name(type), placements, skipped, interior, penetrating, kinks, rate_error,
          second_error);
      EXPECT_LE(skipped, placements / 20) << name(kind) << " vs " << name(type);
      if (kind == FeatureKind::kCapsule && type != ShapeType::kHalfSpace) {
        EXPECT_GE(interior, placements / 10) << name(type);  // the D2 term is exercised
      }
      worst_rate = std::max(worst_rate, rate_error);
      worst_second = std::max(worst_second, second_error);
    }
  }
  std::printf("all pairs: max D' error %.2e, max D'' error %.2e\n", worst_rate, worst_second);
}

// The gradient use: the feature on the second link of a random 2-link chain (revolute joints
// about random axes), the shape fixed. grad_q D = n^T J(x*), J the Jacobian of the material
// point of link 2 at the witness, against central differences of D in q (step 1e-6 rad);
// error relative to max(|grad D|, 1 m/rad).
TEST(FeatureDistance, GradientFromTheWitnessJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(99);
  const double h = 1e-6;
  double worst = 0.0;
  for (const FeatureKind kind : kFeatureKinds) {
    for (const ShapeType type : kShapeTypes) {
      int skipped = 0;
      for (int k = 0; k < 1000; ++k) {
        const Feature feature = randomFeature(rng, kind);
        const Shape shape = randomShape(rng, type);
        RigidMotion b;
        b.rotation = randomRotation(rng);
        const Vector3d base = b.rotation * pointAround(rng, shape) - Vector3d(0, 0, 0.3);
        Vector3d k1 = normalVector(rng, 1.0).normalized();
        Vector3d k2 = normalVector(rng, 1.0).normalized();
        const Vector3d offset = uniformVector(rng, -0.3, 0.3);
        const Eigen::Vector2d q0(uniform(rng, -3, 3), uniform(rng, -3, 3));
        struct Link {
          RigidMotion frame;
          Vector3d joint1, joint2, axis1, axis2;
        };
        auto chain = [&](const Eigen::Vector2d& q) {
          Link link;
          const Matrix3d r1 = expSkew(k1 * q(0));
          link.joint1 = base;
          link.axis1 = k1;
          link.joint2 = base + r1 * offset;
          link.axis2 = r1 * k2;
          link.frame.position = link.joint2;
          link.frame.rotation = r1 * expSkew(k2 * q(1));
          return link;
        };
        const Link link = chain(q0);
        const FeatureDistance d = featureDistance(feature, link.frame, shape, b);
        const Vector3d y = b.rotation.transpose() * d.witness;
        if (kinkOrRegion(shape, y).margin < 1e-4) {
          ++skipped;
          continue;
        }
        const Eigen::Vector2d gradient(d.normal.dot(link.axis1.cross(d.witness - link.joint1)),
                                       d.normal.dot(link.axis2.cross(d.witness - link.joint2)));
        Eigen::Vector2d fd;
        for (int j = 0; j < 2; ++j) {
          const Eigen::Vector2d step = Eigen::Vector2d::Unit(j) * h;
          fd(j) = (featureDistance(feature, chain(q0 + step).frame, shape, b).value -
                   featureDistance(feature, chain(q0 - step).frame, shape, b).value) /
                  (2 * h);
        }
        const double error =
            (gradient - fd).cwiseAbs().maxCoeff() / std::max(gradient.cwiseAbs().maxCoeff(), 1.0);
        worst = std::max(worst, error);
        EXPECT_LE(error, 1e-6) << name(kind) << " vs " << name(type) << " #" << k;
      }
      EXPECT_LE(skipped, 10) << name(kind) << " vs " << name(type);
    }
  }
  std::printf("gradient n^T J: max error %.2e\n", worst);
}

// The distance between the point P and the segment Q0-Q1, by projection.
double pointSegment(const Vector3d& p, const Vector3d& q0, const Vector3d& q1) {
  const Vector3d e = q1 - q0;
  const double ee = e.squaredNorm();
  const double t = ee > 0.0 ? std::clamp((p - q0).dot(e) / ee, 0.0, 1.0) : 0.0;
  return (p - q0 - t * e).norm();
}

// The distance between two segments (or points), independently of featureDistance: the
// distance from P(s) to the segment Q is convex in s; a scan of 1001 values of s, then a
// golden-section search on the two cells about the best.
double segmentSegment(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0,
                      const Vector3d& q1) {
  auto f = [&](double s) { return pointSegment(p0 + s * (p1 - p0), q0, q1); };
  int best = 0;
  double best_value = f(0.0);
  for (int i = 1; i <= 1000; ++i) {
    const double v = f(i / 1000.0);
    if (v < best_value) {
      best_value = v;
      best = i;
    }
  }
  double lo = std::max(0, best - 1) / 1000.0;
  double hi = std::min(1000, best + 1) / 1000.0;
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double s1 = hi - ratio * (hi - lo);
    const double s2 = lo + ratio * (hi - lo);
    if (f(s1) <= f(s2)) {
      hi = s2;
    } else {
      lo = s1;
    }
  }
  return std::min(best_value, f(0.5 * (lo + hi)));
}

// Self-collision: featureDistance(A, motion A, featureShape(B, frame), attached(motion B,
// frame)) is the distance between the two cores minus both radii, for points and segments
// on two randomly placed bodies.
TEST(FeatureDistance, SelfCollisionPairsMatchTheSegmentDistance) {
  std::mt19937 rng(314);
  double worst = 0.0;
  for (const FeatureKind kind_a : kFeatureKinds) {
    for (const FeatureKind kind_b : kFeatureKinds) {
      for (int k = 0; k < 300; ++k) {
        const Feature fa = randomFeature(rng, kind_a);
        const Feature fb = randomFeature(rng, kind_b);
        const MotionCurve ca =
            randomCurve(rng, uniformVector(rng, -0.4, 0.4), randomRotation(rng), 1.0);
        const MotionCurve cb =
            randomCurve(rng, uniformVector(rng, -0.4, 0.4), randomRotation(rng), 1.0);
        const RigidMotion a = ca.at(0.0);
        const RigidMotion b = cb.at(0.0);
        RigidMotion frame;
        const Shape shape = featureShape(fb, frame);
        EXPECT_EQ(shape.type,
                  kind_b == FeatureKind::kCapsule ? ShapeType::kCapsule : ShapeType::kSphere);
        EXPECT_LE((frame.rotation.transpose() * frame.rotation - Matrix3d::Identity()).norm(),
                  1e-15);
        EXPECT_NEAR(frame.rotation.determinant(), 1.0, 1e-15);
        const FeatureDistance d = featureDistance(fa, a, shape, attached(b, frame));
        const double expected =
            segmentSegment(a.position + a.rotation * fa.p0, a.position + a.rotation * fa.p1,
                           b.position + b.rotation * fb.p0, b.position + b.rotation * fb.p1) -
            fa.radius - fb.radius;
        worst = std::max(worst, std::abs(d.value - expected));
        EXPECT_NEAR(d.value, expected, 1e-9) << name(kind_a) << " vs " << name(kind_b);
        // The witness lies on A's core.
        EXPECT_NEAR(pointSegment(d.witness, a.position + a.rotation * fa.p0,
                                 a.position + a.rotation * fa.p1),
                    0.0, 1e-12);
      }
    }
  }
  std::printf("self-collision pairs: max |D - closed form| %.2e m\n", worst);
}

// A common rigid motion of both frames: D is invariant under a common rotation and
// translation of the poses, and when both frames are fixed in one moving body (or translate
// together) D' = D'' = 0.
TEST(FeatureDistance, CommonRigidMotionChangesNothing) {
  std::mt19937 rng(2718);
  for (const FeatureKind kind : kFeatureKinds) {
    for (const ShapeType type : kShapeTypes) {
      for (int k = 0; k < 200; ++k) {
        const Placement p = randomPlacement(rng, kind, type);
        const RigidMotion a = p.a.at(0.0);
        const RigidMotion b = p.b.at(0.0);
        const FeatureDistance d = featureDistance(p.feature, a, p.shape, b);

        // The same poses expressed relative to a random moving body M, then carried by M.
        const RigidMotion body =
            randomCurve(rng, uniformVector(rng, -2, 2), randomRotation(rng), 2.0).at(0.0);
        RigidMotion local_a, local_b;
        local_a.position = a.position;
        local_a.rotation = a.rotation;
        local_b.position = b.position;
        local_b.rotation = b.rotation;
        const FeatureDistance moved =
            featureDistance(p.feature, attached(body, local_a), p.shape, attached(body, local_b));
        EXPECT_NEAR(moved.value, d.value, 1e-12) << name(kind) << " vs " << name(type);
        EXPECT_NEAR(moved.rate, 0.0, 1e-11) << name(kind) << " vs " << name(type);
        EXPECT_NEAR(moved.second, 0.0, 1e-9) << name(kind) << " vs " << name(type);
        EXPECT_NEAR(moved.s, d.s, 1e-9);
        EXPECT_LE((moved.normal - body.rotation * d.normal).norm(), 1e-9)
            << name(kind) << " vs " << name(type) << ": s = " << d.s << ", D = " << d.value;

        // Both translating together.
        RigidMotion ta = local_a, tb = local_b;
        ta.velocity = tb.velocity = normalVector(rng, 1.0);
        ta.acceleration = tb.acceleration = normalVector(rng, 1.0);
        const FeatureDistance translated = featureDistance(p.feature, ta, p.shape, tb);
        EXPECT_NEAR(translated.value, d.value, 1e-15);
        EXPECT_NEAR(translated.rate, 0.0, 1e-14);
        EXPECT_NEAR(translated.second, 0.0, 1e-12);
      }
    }
  }
}

// The safeguarded Newton minimiser finds the minimum of f(s) = d(y(s)) over [0, 1]: its D
// against an independent golden-section search on the convex f (to a bracket of 1e-13),
// to 1e-12 m, and the witness is x(s*).
TEST(FeatureDistance, MinimiserIsTheMinimumOverTheSegment) {
  std::mt19937 rng(42);
  double worst = 0.0;
  for (const ShapeType type : kShapeTypes) {
    for (int k = 0; k < 1000; ++k) {
      const Placement p = randomPlacement(rng, FeatureKind::kCapsule, type);
      const RigidMotion a = p.a.at(0.0);
      const RigidMotion b = p.b.at(0.0);
      const FeatureDistance d = featureDistance(p.feature, a, p.shape, b);
      auto f = [&](double s) {
        const Vector3d x =
            a.position + a.rotation * (p.feature.p0 + s * (p.feature.p1 - p.feature.p0));
        return signedDistance(p.shape, b.rotation.transpose() * (x - b.position)).value;
      };
      double lo = 0.0;
      double hi = 1.0;
      const double ratio = (std::sqrt(5.0) - 1) / 2;
      while (hi - lo > 1e-13) {
        const double s1 = hi - ratio * (hi - lo);
        const double s2 = lo + ratio * (hi - lo);
        if (f(s1) <= f(s2)) {
          hi = s2;
        } else {
          lo = s1;
        }
      }
      const double best = std::min({f(0.0), f(1.0), f(0.5 * (lo + hi))});
      worst = std::max(worst, std::abs(d.value + p.feature.radius - best));
      EXPECT_NEAR(d.value + p.feature.radius, best, 1e-12) << name(type) << " #" << k;
      const Vector3d x =
          a.position + a.rotation * (p.feature.p0 + d.s * (p.feature.p1 - p.feature.p0));
      EXPECT_LE((x - d.witness).norm(), 1e-15);
    }
  }
  std::printf("minimum over the segment: max |D - golden section| %.2e m\n", worst);
}

// A segment parallel to a flat direction of d (a box's edge, a cylinder's or a capsule's axis,
// beside it): f is constant in s, f_ss is 0 up to rounding, and D'' is f_tt, the D'' of the
// point of the feature at s* (a point feature's D'' is f_tt by definition). Frames rotated at
// random so that f_ss is rounding rather than an exact 0; the feature rotating (f_ts != 0).
TEST(FeatureDistance, ParallelSegmentsUseTheSecondDerivativeAtTheWitness) {
  std::mt19937 rng(8);
  Shape box;
  box.type = ShapeType::kBox;
  box.half_sizes = Vector3d(0.2, 0.3, 0.4);
  Shape cylinder;
  cylinder.type = ShapeType::kCylinder;
  cylinder.radius = 0.3;
  cylinder.half_length = 0.4;
  Shape capsule = cylinder;
  capsule.type = ShapeType::kCapsule;
  // Local cores along z: beside the box's edge x = 0.2, y = 0.3, beside the side.
  const Vector3d beside_edge(0.3, 0.45, 0.0);
  const Vector3d beside_side(0.5, 0.1, 0.0);
  struct Case {
    Shape shape;
    Vector3d at;
  };
  const Case cases[] = {{box, beside_edge}, {cylinder, beside_side}, {capsule, beside_side}};
  for (const Case& c : cases) {
    for (int k = 0; k < 200; ++k) {
      RigidMotion b;
      b.position = uniformVector(rng, -1, 1);
      b.rotation = randomRotation(rng);
      RigidMotion a;
      a.rotation = randomRotation(rng);
      Feature feature;
      feature.radius = 0.05;
      // p0, p1 in A such that x(s) = o_B + R_B (at + (2 s - 1) 0.2 e_z).
      const Vector3d axis = a.rotation.transpose() * b.rotation * Vector3d(0, 0, 0.2);
      a.position = b.position + b.rotation * c.at;
      feature.p0 = -axis;
      feature.p1 = axis;
      a.velocity = normalVector(rng, 1.0);
      a.angular_velocity = normalVector(rng, 1.0);
      a.acceleration = normalVector(rng, 1.0);
      a.angular_acceleration = normalVector(rng, 1.0);
      const FeatureDistance d = featureDistance(feature, a, c.shape, b);
      Feature point = feature;
      point.p0 = point.p1 = feature.p0 + d.s * (feature.p1 - feature.p0);
      const FeatureDistance at_witness = featureDistance(point, a, c.shape, b);
      EXPECT_NEAR(d.value, at_witness.value, 1e-12) << name(c.shape.type);
      EXPECT_NEAR(d.rate, at_witness.rate, 1e-9) << name(c.shape.type);
      EXPECT_NEAR(d.second, at_witness.second, 1e-9 * std::max(1.0, std::abs(d.second)))
          << name(c.shape.type) << " #" << k << ", s = " << d.s;
    }
  }
}

// Degenerate and extreme inputs: a segment parallel to a half-space or a box face (f_ss = 0),
// points and segments through a sphere's centre or a cylinder's axis, far away shapes: all
// results finite, the normals unit.
TEST(FeatureDistance, DegenerateInputsGiveFiniteResults) {
  std::mt19937 rng(11);
  Shape box;
  box.type = ShapeType::kBox;
  box.half_sizes = Vector3d(0.2, 0.3, 0.4);
  Shape half_space;
  half_space.type = ShapeType::kHalfSpace;
  Shape sphere;
  sphere.type = ShapeType::kSphere;
  sphere.radius = 0.3;
  Shape cylinder;
  cylinder.type = ShapeType::kCylinder;
  cylinder.radius = 0.3;
  cylinder.half_length = 0.4;
  Shape capsule = cylinder;
  capsule.type = ShapeType::kCapsule;

  Feature parallel;  // along x, 0.1 m above z = 0 or the box's top face
  parallel.p0 = Vector3d(-0.1, 0, 0);
  parallel.p1 = Vector3d(0.1, 0, 0);
  parallel.radius = 0.05;
  Feature axial;  // along z through the origin
  axial.p0 = Vector3d(0, 0, -0.2);
  axial.p1 = Vector3d(0, 0, 0.2);
  Feature centre;  // a point at the origin
  struct Case {
    Feature feature;
    Vector3d position;
    Shape shape;
    double value;
  };
  const Case cases[] = {
      {parallel, Vector3d(0, 0, 0.1), half_space, 0.05},
      {parallel, Vector3d(0, 0, 0.5), box, 0.05},
      {axial, Vector3d::Zero(), sphere, -0.3},
      {axial, Vector3d::Zero(), cylinder, -0.3},
      {axial, Vector3d::Zero(), capsule, -0.3},
      {centre, Vector3d::Zero(), sphere, -0.3},
      {centre, Vector3d::Zero(), cylinder, -0.3},
      {centre, Vector3d(1e6, -1e6, 1e6), box, Vector3d(1e6 - 0.2, 1e6 - 0.3, 1e6 - 0.4).norm()},
      {parallel, Vector3d(0, 0, 1e6), half_space, 1e6 - 0.05},
  };
  for (const Case& c : cases) {
    RigidMotion a;
    a.position = c.position;
    a.velocity = normalVector(rng, 1.0);
    a.angular_velocity = normalVector(rng, 1.0);
    a.acceleration = normalVector(rng, 1.0);
    a.angular_acceleration = normalVector(rng, 1.0);
    RigidMotion b;
    b.angular_velocity = normalVector(rng, 1.0);
    const FeatureDistance d = featureDistance(c.feature, a, c.shape, b);
    EXPECT_NEAR(d.value, c.value, 1e-9 * std::max(1.0, std::abs(c.value))) << name(c.shape.type);
    EXPECT_TRUE(std::isfinite(d.rate) && std::isfinite(d.second)) << name(c.shape.type);
    EXPECT_TRUE(d.witness.allFinite());
    EXPECT_NEAR(d.normal.norm(), 1.0, 1e-12);
    EXPECT_GE(d.s, 0.0);
    EXPECT_LE(d.s, 1.0);
  }
}

// Never NaN for finite inputs: shapes of 1e-6 to 1e3 m, features of length 0, 1e-12 or 1 m,
// coordinates snapped to 0 half of the time (points on axes, centres, middle planes,
// segments along axes and faces), speeds up to 1e3: every output finite, s in [0, 1].
TEST(FeatureDistance, ExtremeFiniteInputsGiveFiniteResults) {
  std::mt19937 rng(77);
  const double sizes[] = {1e-6, 1.0, 1e3};
  auto pick = [&](const double* values, int n) {
    return values[std::uniform_int_distribution<int>(0, n - 1)(rng)];
  };
  auto snapped = [&](double scale) {
    Vector3d v = uniformVector(rng, -scale, scale);
    for (int i = 0; i < 3; ++i) {
      if (uniform(rng, 0, 1) < 0.5) v(i) = 0.0;
    }
    return v;
  };
  for (int k = 0; k < 20000; ++k) {
    Shape shape;
    shape.type = kShapeTypes[k % 5];
    shape.radius = pick(sizes, 3);
    shape.half_length = pick(sizes, 3);
    shape.half_sizes = Vector3d(pick(sizes, 3), pick(sizes, 3), pick(sizes, 3));
    const double scale = pick(sizes, 3);
    Feature feature;
    feature.radius = uniform(rng, 0, 1) < 0.5 ? 0.0 : pick(sizes, 3);
    feature.p0 = snapped(scale);
    const double lengths[] = {0.0, 1e-12, 1.0};
    Vector3d axis = snapped(1.0);
    if (axis.norm() > 0.0) axis.normalize();
    feature.p1 = feature.p0 + pick(lengths, 3) * axis;
    RigidMotion a, b;
    a.position = snapped(scale);
    b.position = snapped(scale);
    if (uniform(rng, 0, 1) < 0.5) a.rotation = randomRotation(rng);
    if (uniform(rng, 0, 1) < 0.5) b.rotation = randomRotation(rng);
    const double speed = pick(sizes, 3);
    a.velocity = normalVector(rng, speed);
    a.angular_velocity = normalVector(rng, speed);
    a.acceleration = normalVector(rng, speed);
    a.angular_acceleration = normalVector(rng, speed);
    b.velocity = normalVector(rng, speed);
    b.angular_velocity = normalVector(rng, speed);
    const FeatureDistance d = featureDistance(feature, a, shape, b);
    ASSERT_TRUE(std::isfinite(d.value) && std::isfinite(d.rate) && std::isfinite(d.second) &&
                d.witness.allFinite() && d.normal.allFinite())
        << name(shape.type) << " #" << k << ": " << d.value << " " << d.rate << " " << d.second;
    ASSERT_GE(d.s, 0.0);
    ASSERT_LE(d.s, 1.0);
    ASSERT_LE(d.normal.norm(), 1.0 + 1e-12);
  }
}

}  // namespace
}  // namespace safetwist::geometry
