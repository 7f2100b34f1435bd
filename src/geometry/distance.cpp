#include "safetwist/geometry/distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace safetwist::geometry {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kEps = std::numeric_limits<double>::epsilon();

// The Hessians of the distance to a point (1/rho) or a line (1/rho) blow up as rho -> 0, and
// at rho = 0 they are undefined. The radius of curvature used in them is at least this
// fraction of the shape's largest size (and at least kMinCurvatureRadius m), so that every
// Hessian stays finite and its products (f_ts^2 in D'') do not overflow; the value and the
// gradient are unaffected.
constexpr double kCurvatureRadiusFraction = 1e-9;
constexpr double kMinCurvatureRadius = 1e-12;

double curvatureRadius(double rho, double scale) {
  return std::max(rho, kCurvatureRadiusFraction * scale + kMinCurvatureRadius);
}

// The distance to a point, d = |v| (v = y - the point), with its gradient and Hessian
// (I - n n^T) / |v|. At v = 0 the gradient is `fallback` (any unit vector is a subgradient).
SignedDistance pointDistance(const Vector3d& v, double scale, const Vector3d& fallback) {
  SignedDistance out;
  const double rho = v.norm();
  out.value = rho;
  out.gradient = rho > 0.0 ? Vector3d(v / rho) : fallback;
  out.hessian = (Matrix3d::Identity() - out.gradient * out.gradient.transpose()) /
                curvatureRadius(rho, scale);
  return out;
}

// The distance to the line through the origin along the unit `axis`, for v perpendicular to
// it: d = |v|, Hessian (I - a a^T - n n^T) / |v|. At v = 0 the gradient is `fallback` (unit,
// perpendicular to the axis).
SignedDistance lineDistance(const Vector3d& v, const Vector3d& axis, double scale,
                            const Vector3d& fallback) {
  SignedDistance out = pointDistance(v, scale, fallback);
  out.hessian -= axis * axis.transpose() / curvatureRadius(out.value, scale);
  return out;
}

double signOf(double x) { return x < 0.0 ? -1.0 : 1.0; }

SignedDistance halfSpace(const Vector3d& y) {
  SignedDistance out;
  out.value = y.z();
  out.gradient = Vector3d::UnitZ();
  return out;
}

SignedDistance sphere(double r, const Vector3d& y) {
  SignedDistance out = pointDistance(y, r, Vector3d::UnitZ());
  out.value -= r;
  return out;
}

SignedDistance capsule(double r, double l, const Vector3d& y) {
  const double scale = std::max(r, l);
  const double zc = std::clamp(y.z(), -l, l);
  const Vector3d v(y.x(), y.y(), y.z() - zc);
  // On the segment's interior (|z| <= l) the closest point moves along the axis with y: the
  // distance to the line; beyond an end, the distance to the end point.
  SignedDistance out = std::abs(y.z()) <= l
                           ? lineDistance(v, Vector3d::UnitZ(), scale, Vector3d::UnitX())
                           : pointDistance(v, scale, Vector3d::UnitZ() * signOf(y.z()));
  out.value -= r;
  return out;
}

SignedDistance box(const Vector3d& h, const Vector3d& y) {
  const double scale = h.maxCoeff();
  const Vector3d q = y.cwiseAbs() - h;  // > 0: outside the slab of that axis
  int outside = 0;
  int inside_axis = 0;  // an axis with q <= 0 (the edge's direction when outside == 2)
  for (int i = 0; i < 3; ++i) {
    if (q(i) > 0.0) {
      ++outside;
    } else {
      inside_axis = i;
    }
  }
  SignedDistance out;
  if (outside == 0) {
    // Inside (or on the surface): minus the distance to the nearest face; Hessian 0.
    int i = 0;
    out.value = q.maxCoeff(&i);
    out.gradient = Vector3d::Unit(i) * signOf(y(i));
    return out;
  }
  Vector3d v = Vector3d::Zero();  // y minus its closest point on the box
  for (int i = 0; i < 3; ++i) {
    if (q(i) > 0.0) v(i) = signOf(y(i)) * q(i);
  }
  if (outside == 1) {  // face region: the distance to a plane
    out.value = v.norm();
    out.gradient = v / out.value;
    return out;
  }
  if (outside == 2) {  // edge region: the distance to the edge's line
    return lineDistance(v, Vector3d::Unit(inside_axis), scale, Vector3d::UnitZ());
  }
  return pointDistance(v, scale, Vector3d::UnitZ());  // vertex region
}

SignedDistance cylinder(double r, double l, const Vector3d& y) {
  const double scale = std::max(r, l);
  const double rho = std::hypot(y.x(), y.y());
  const Vector3d radial =
      rho > 0.0 ? Vector3d(y.x() / rho, y.y() / rho, 0.0) : Vector3d(Vector3d::UnitX());
  const double a = rho - r;             // > 0: outside the infinite cylinder
  const double b = std::abs(y.z()) - l;  // > 0: outside the slab between the caps
  const Vector3d grad_b = Vector3d::UnitZ() * signOf(y.z());
  // The Hessian of rho (the distance to the z axis): the tangential direction over rho.
  const Matrix3d hess_a =
      (Matrix3d::Identity() - radial * radial.transpose() -
       Vector3d::UnitZ() * Vector3d::UnitZ().transpose()) /
      curvatureRadius(rho, scale);
  SignedDistance out;
  if (a > 0.0 && b > 0.0) {
    // Rim region: d = sqrt(a^2 + b^2), the distance to the rim circle. With phi = a^2 + b^2,
    // Hess d = Hess phi / (2 d) - grad d grad d^T / d and Hess phi / 2 = grad a grad a^T +
    // a Hess a + grad b grad b^T (Hess b = 0).
    const double d = std::hypot(a, b);
    out.value = d;
    out.gradient = (a * radial + b * grad_b) / d;
    out.hessian = (radial * radial.transpose() + a * hess_a + grad_b * grad_b.transpose() -
                   out.gradient * out.gradient.transpose()) /
                  curvatureRadius(d, scale);
    return out;
  }
  if (a > 0.0 || (b <= 0.0 && a >= b)) {
    // Side region (outside), or inside with the side the nearest: the distance to the axis.
    out.value = a;
    out.gradient = radial;
    out.hessian = hess_a;
    return out;
  }
  // Cap region (outside), or inside with a cap the nearest: a plane.
  out.value = b;
  out.gradient = grad_b;
  return out;
}

// f(s) = d(y0 + s u) along the segment, with f_s = g^T u and f_ss = u^T H u.
struct LinePoint {
  SignedDistance d;
  double slope = 0.0;      // f_s
  double curvature = 0.0;  // f_ss
};

LinePoint evaluate(const Shape& shape, const Vector3d& y0, const Vector3d& u, double s) {
  LinePoint p;
  p.d = signedDistance(shape, y0 + s * u);
  p.slope = p.d.gradient.dot(u);
  p.curvature = u.dot(p.d.hessian * u);
  return p;
}

// The minimiser of the convex f on [0, 1] and the evaluation there. f_s is non-decreasing
// (f convex), so the sign of f_s brackets s*: a Newton step is taken when it stays inside the
// bracket and is at most half the step before it, else the bracket is bisected (a safeguarded
// Newton iteration); it ends when f_s = 0 or the step is down to rounding.
LinePoint minimiseOnSegment(const Shape& shape, const Vector3d& y0, const Vector3d& u,
                            double& s_out) {
  LinePoint at0 = evaluate(shape, y0, u, 0.0);
  if (at0.slope >= 0.0) {  // f does not decrease from s = 0: the end is a minimiser
    s_out = 0.0;
    return at0;
  }
  LinePoint at1 = evaluate(shape, y0, u, 1.0);
  if (at1.slope <= 0.0) {
    s_out = 1.0;
    return at1;
  }
  double lo = 0.0;  // f_s(lo) < 0
  double hi = 1.0;  // f_s(hi) > 0
  // Start from the end with the smaller |f_s|.
  const bool from_lo = -at0.slope <= at1.slope;
  double s = from_lo ? 0.0 : 1.0;
  LinePoint p = from_lo ? at0 : at1;
  double step = 1.0;
  double step_before = 2.0;
  for (int iteration = 0; iteration < 200; ++iteration) {
    double next = 0.5 * (lo + hi);
    if (p.curvature > 0.0) {
      const double newton = s - p.slope / p.curvature;
      if (newton > lo && newton < hi && 2.0 * std::abs(newton - s) <= std::abs(step_before)) {
        next = newton;
      }
    }
    step_before = step;
    step = next - s;
    if (next == s) break;  // the step is below rounding
    s = next;
    p = evaluate(shape, y0, u, s);
    if (p.slope == 0.0 || std::abs(step) <= 2.0 * kEps || hi - lo <= 2.0 * kEps) break;
    if (p.slope < 0.0) {
      lo = s;
    } else {
      hi = s;
    }
  }
  s_out = s;
  return p;
}

// f_ss below this fraction of |u|^2 trace(H) counts as 0 (the segment parallel to a flat
// direction of d: a box face, an edge's or the cylinder's axis): then s* is not locally
// unique, f_ts^2 / f_ss is rounding over rounding, and D'' = f_tt.
constexpr double kFlatCurvature = 1e-10;

Vector3d finiteOr(const Vector3d& v, const Vector3d& fallback) {
  return v.allFinite() ? v : fallback;
}

}  // namespace

SignedDistance signedDistance(const Shape& shape, const Eigen::Vector3d& y) noexcept {
  switch (shape.type) {
    case ShapeType::kHalfSpace:
      return halfSpace(y);
    case ShapeType::kSphere:
      return sphere(shape.radius, y);
    case ShapeType::kCapsule:
      return capsule(shape.radius, shape.half_length, y);
    case ShapeType::kBox:
      return box(shape.half_sizes, y);
    case ShapeType::kCylinder:
      return cylinder(shape.radius, shape.half_length, y);
  }
  return halfSpace(y);
}

Eigen::Vector3d RigidMotion::pointVelocity(const Eigen::Vector3d& x) const noexcept {
  return velocity + angular_velocity.cross(x - position);
}

Eigen::Vector3d RigidMotion::pointAcceleration(const Eigen::Vector3d& x) const noexcept {
  const Vector3d r = x - position;
  return acceleration + angular_acceleration.cross(r) +
         angular_velocity.cross(angular_velocity.cross(r));
}

RigidMotion attached(const RigidMotion& body, const RigidMotion& local) noexcept {
  RigidMotion out;
  out.position = body.position + body.rotation * local.position;
  out.rotation = body.rotation * local.rotation;
  out.velocity = body.pointVelocity(out.position);
  out.angular_velocity = body.angular_velocity;
  out.acceleration = body.pointAcceleration(out.position);
  out.angular_acceleration = body.angular_acceleration;
  return out;
}

Shape featureShape(const Feature& feature, RigidMotion& frame) noexcept {
  frame = RigidMotion();
  Shape shape;
  shape.radius = feature.radius;
  const Vector3d axis = feature.p1 - feature.p0;
  const double length = axis.norm();
  if (feature.isPoint() || !(length > 0.0)) {
    shape.type = ShapeType::kSphere;
    frame.position = feature.p0;
    return shape;
  }
  shape.type = ShapeType::kCapsule;
  shape.half_length = 0.5 * length;
  frame.position = 0.5 * (feature.p0 + feature.p1);
  // A right-handed frame with z along the axis: x is the unit axis crossed with the
  // coordinate axis least aligned with it.
  const Vector3d z = axis / length;
  int least = 0;
  z.cwiseAbs().minCoeff(&least);
  const Vector3d x = z.cross(Vector3d::Unit(least)).normalized();
  frame.rotation.col(0) = x;
  frame.rotation.col(1) = z.cross(x);
  frame.rotation.col(2) = z;
  return shape;
}

FeatureDistance featureDistance(const Feature& feature, const RigidMotion& a, const Shape& shape,
                                const RigidMotion& b) noexcept {
  const Matrix3d rb_t = b.rotation.transpose();
  const Vector3d x0 = a.position + a.rotation * feature.p0;
  const Vector3d e = a.rotation * (feature.p1 - feature.p0);
  const Vector3d y0 = rb_t * (x0 - b.position);
  const Vector3d u = rb_t * e;  // y_s

  FeatureDistance out;
  LinePoint p;
  double s = 0.0;
  if (feature.isPoint()) {
    p = evaluate(shape, y0, u, 0.0);
  } else {
    p = minimiseOnSegment(shape, y0, u, s);
  }
  const Vector3d x = x0 + s * e;
  const Vector3d& g = p.d.gradient;
  const Matrix3d& hess = p.d.hessian;
  const Vector3d& w = b.angular_velocity;

  const Vector3d z = x - b.position;
  const Vector3d z_rate = a.pointVelocity(x) - b.velocity;
  const Vector3d z_second = a.pointAcceleration(x) - b.acceleration;
  const Vector3d y_rate = rb_t * (z_rate - w.cross(z));
  const Vector3d y_second = rb_t * (z_second - b.angular_acceleration.cross(z) -
                                    2.0 * w.cross(z_rate) + w.cross(w.cross(z)));
  const double f_t = g.dot(y_rate);
  const double f_tt = g.dot(y_second) + y_rate.dot(hess * y_rate);

  double second = f_tt;
  const bool interior = s > 0.0 && s < 1.0;
  const double f_ss = p.curvature;
  const double flat = kFlatCurvature * u.squaredNorm() * hess.trace();
  if (interior && f_ss > flat && f_ss > 0.0) {
    const Vector3d u_rate = rb_t * (a.angular_velocity.cross(e) - w.cross(e));  // y_s'
    const double f_ts = u.dot(hess * y_rate) + g.dot(u_rate);
    const double correction = f_ts * f_ts / f_ss;
    if (std::isfinite(correction)) second = f_tt - correction;
  }

  out.value = p.d.value - feature.radius;
  out.rate = f_t;
  out.second = second;
  out.witness = x;
  out.normal = finiteOr(b.rotation * g, Vector3d::UnitZ());
  out.s = s;
  return out;
}

}  // namespace safetwist::geometry
