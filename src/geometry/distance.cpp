#include "safetwist/geometry/distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Geometry>

namespace safetwist::geometry {

const char* shapeTypeName(ShapeType type) noexcept {
  switch (type) {
    case ShapeType::kHalfSpace:
      return "half_space";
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

// The side piece of a cylinder: rho - r, the distance to the z axis minus the radius (on the
// axis: the gradient x).
SignedDistance cylinderSide(double r, double scale, const Vector3d& y) {
  const double rho = std::hypot(y.x(), y.y());
  SignedDistance out;
  out.value = rho - r;
  out.gradient = rho > 0.0 ? Vector3d(y.x() / rho, y.y() / rho, 0.0) : Vector3d(Vector3d::UnitX());
  // The Hessian of rho: the tangential direction over rho.
  out.hessian = (Matrix3d::Identity() - out.gradient * out.gradient.transpose() -
                 Vector3d::UnitZ() * Vector3d::UnitZ().transpose()) /
                curvatureRadius(rho, scale);
  return out;
}

SignedDistance cylinder(double r, double l, const Vector3d& y) {
  const double scale = std::max(r, l);
  const SignedDistance side = cylinderSide(r, scale, y);
  const Vector3d& radial = side.gradient;
  const Matrix3d& hess_a = side.hessian;
  const double a = side.value;           // > 0: outside the infinite cylinder
  const double b = std::abs(y.z()) - l;  // > 0: outside the slab between the caps
  const Vector3d grad_b = Vector3d::UnitZ() * signOf(y.z());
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
    return side;
  }
  // Cap region (outside), or inside with a cap the nearest: a plane.
  out.value = b;
  out.gradient = grad_b;
  return out;
}

// Inside a box or a cylinder d is the largest of several smooth pieces (the faces; the side
// and the caps), and where two of them tie d has a kink. The two largest pieces at y (a
// piece: its value, gradient and Hessian as if it alone were d), for a point inside; false
// for a point outside or a shape without such pieces.
bool twoLargestPieces(const Shape& shape, const Vector3d& y, SignedDistance& first,
                      SignedDistance& second) {
  if (shape.type == ShapeType::kBox) {
    // The six faces: sigma y_k - h_k for sigma = +-1 (a thin box's two opposite faces tie on
    // its middle plane).
    if (((y.cwiseAbs() - shape.half_sizes).array() > 0.0).any()) return false;
    int best = -1;
    int next = -1;
    double values[6];
    for (int face = 0; face < 6; ++face) {
      const int k = face / 2;
      values[face] = (face % 2 == 0 ? y(k) : -y(k)) - shape.half_sizes(k);
      if (best < 0 || values[face] > values[best]) {
        next = best;
        best = face;
      } else if (next < 0 || values[face] > values[next]) {
        next = face;
      }
    }
    auto piece = [&](int face) {
      SignedDistance out;
      out.value = values[face];
      out.gradient = Vector3d::Unit(face / 2) * (face % 2 == 0 ? 1.0 : -1.0);
      return out;
    };
    first = piece(best);
    second = piece(next);
    return true;
  }
  if (shape.type == ShapeType::kCylinder) {
    // The side and the two caps +-z - l (which tie on the middle plane of a flat cylinder).
    const double l = shape.half_length;
    const SignedDistance side = cylinderSide(shape.radius, std::max(shape.radius, l), y);
    if (side.value > 0.0 || std::abs(y.z()) > l) return false;
    SignedDistance near_cap;  // the cap on y's side, and the other one
    near_cap.value = std::abs(y.z()) - l;
    near_cap.gradient = Vector3d::UnitZ() * signOf(y.z());
    SignedDistance far_cap;
    far_cap.value = -std::abs(y.z()) - l;
    far_cap.gradient = -near_cap.gradient;
    if (side.value >= near_cap.value) {
      first = side;
      second = near_cap;
    } else {
      first = near_cap;
      second = side.value >= far_cap.value ? side : far_cap;
    }
    return true;
  }
  return false;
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

  // A kink: the core crosses, inside a box or a cylinder, the set where two pieces of d tie,
  // and f (their maximum along the segment) is least there: piece i decreasing, piece j
  // increasing in s. Then s*(t) follows the crossing phi_i = phi_j, and differentiating
  // D = phi_i(t, s*(t)) along it gives, with lambda = f_s^j / (f_s^j - f_s^i) in (0, 1),
  //   s*' = -(phi_i,t - phi_j,t) / (f_s^i - f_s^j),
  //   D'  = lambda phi_i,t + (1 - lambda) phi_j,t,
  //   D'' = sum_k lambda_k (phi_k,tt + 2 phi_k,ts s*' + phi_k,ss s*'^2),
  // and grad D = J^T n with n = R_B (lambda g_i + (1 - lambda) g_j) (|n| <= 1).
  SignedDistance piece_i, piece_j;
  if (interior && p.d.value <= 0.0 && twoLargestPieces(shape, y0 + s * u, piece_i, piece_j)) {
    double slope_i = piece_i.gradient.dot(u);
    double slope_j = piece_j.gradient.dot(u);
    if (slope_i > slope_j) {
      std::swap(piece_i, piece_j);
      std::swap(slope_i, slope_j);
    }
    const double tie = 64.0 * kEps * (1.0 + y0.norm() + u.norm());
    if (slope_i < 0.0 && slope_j > 0.0 && std::abs(piece_i.value - piece_j.value) <= tie) {
      const Vector3d u_rate = rb_t * (a.angular_velocity.cross(e) - w.cross(e));
      const double lambda_i = slope_j / (slope_j - slope_i);
      const double lambda_j = 1.0 - lambda_i;
      const double rate_i = piece_i.gradient.dot(y_rate);
      const double rate_j = piece_j.gradient.dot(y_rate);
      const double s_rate = -(rate_i - rate_j) / (slope_i - slope_j);
      auto along = [&](const SignedDistance& k) {
        const double tt = k.gradient.dot(y_second) + y_rate.dot(k.hessian * y_rate);
        const double ts = u.dot(k.hessian * y_rate) + k.gradient.dot(u_rate);
        const double ss = u.dot(k.hessian * u);
        return tt + 2.0 * ts * s_rate + ss * s_rate * s_rate;
      };
      const double kink_second = lambda_i * along(piece_i) + lambda_j * along(piece_j);
      if (std::isfinite(s_rate) && std::isfinite(kink_second)) {
        out.rate = lambda_i * rate_i + lambda_j * rate_j;
        out.second = kink_second;
        out.normal = b.rotation * (lambda_i * piece_i.gradient + lambda_j * piece_j.gradient);
      }
    }
  }
  return out;
}

}  // namespace safetwist::geometry
