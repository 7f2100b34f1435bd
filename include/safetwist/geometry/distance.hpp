#pragma once
/// \file
/// Signed distances between the robot's geometry and an obstacle (or another piece of the
/// robot), with their first and second time derivatives: the pure geometry behind the
/// task-space barriers (safety/barrier_group.hpp, mujoco/task_space_barriers.hpp).
///
/// Shapes (Shape) are convex solids in a local frame (x, y, z):
///   half-space   the solid {z <= 0}; the free side is z > 0 (a table top: local z up)
///   sphere       radius r about the origin
///   capsule      the points within r of the segment from (0, 0, -l) to (0, 0, l)
///   box          |x| <= a, |y| <= b, |z| <= c (half sizes)
///   cylinder     x^2 + y^2 <= r^2, |z| <= l (flat caps)
/// d(y) is the signed distance of a local point y to the solid's surface (> 0 outside,
/// < 0 inside); signedDistance() returns d, grad d and Hess d. Every d here is convex in y
/// (the signed distance of a convex set is), smooth inside each region of the surface's
/// closest feature (face, edge, vertex, rim), and its Hessian is that region's.
///
/// A robot feature (Feature) is a point, or a segment, with a radius, fixed in one body: a
/// site or a point (radius 0), a sphere (a point with a radius), a capsule (a segment with a
/// radius). Its distance to a shape fixed in another frame B is
///
///     D = min_{s in [0, 1]} d(y(s)) - radius,   y(s) = R_B^T (x(s) - o_B),
///     x(s) = o_A + R_A (p0 + s (p1 - p0))                         (world point of the feature)
///
/// (a point has p0 = p1 and no minimisation). Both frames move (RigidMotion: pose, twist and
/// its rate). By the envelope theorem the first derivative needs only the material
/// velocities at the witness x* = x(s*):  D' = grad d^T y', and for an s* strictly inside
/// (0, 1) the second is
///
///     D'' = f_tt - f_ts^2 / f_ss,   f(t, s) = d(y(t, s)),                       (D2)
///
/// (the implicit function theorem for s*(t); at s* = 0 or 1, or when f_ss = 0, D'' = f_tt;
/// f_ss counts as 0 below 1e-10 |y_s|^2 trace(H), a segment parallel to a flat direction of d,
/// where s* is not unique and f_ts^2 / f_ss would be rounding over rounding).
/// With z = x - o_B, z' = x' - o_B', z'' = x'' - o_B'' (x' and x'' the material velocity and
/// acceleration of A at x*) and w, alpha the angular velocity and acceleration of B:
///
///     y'  = R_B^T (z' - w x z)
///     y'' = R_B^T (z'' - alpha x z - 2 w x z' + w x (w x z))
///     f_t = g^T y',  f_tt = g^T y'' + y'^T H y',  f_s = g^T y_s,  f_ss = y_s^T H y_s,
///     f_ts = y_s^T H y' + g^T y_s',  y_s = R_B^T e,  y_s' = R_B^T (w_A x e - w x e)
///
/// with g = grad d, H = Hess d at y*, e = R_A (p1 - p0) and w_A the angular velocity of A.
///
/// Kinks: inside a box or a cylinder d is the largest of smooth pieces phi_k (the six faces
/// sigma y_k - h_k; the side rho - r and the caps +-z - l), and where the core crosses the
/// set on which two of them tie, f has a kink and s* sits on it (phi_i decreasing, phi_j
/// increasing in s). There (D2) does not hold; s*(t) follows the crossing phi_i = phi_j and,
/// with f_s^k = g_k^T y_s and lambda = f_s^j / (f_s^j - f_s^i) in (0, 1), lambda_j = 1 - lambda,
///
///     s*' = -(phi_i,t - phi_j,t) / (f_s^i - f_s^j),   D' = sum_k lambda_k phi_k,t,
///     D'' = sum_k lambda_k (phi_k,tt + 2 phi_k,ts s*' + phi_k,ss s*'^2),
///
/// each phi_k's derivatives as f's above with its own g_k, H_k; the normal is then the
/// combination n = R_B (lambda g_i + lambda_j g_j), so that grad h = J^T n still (|n| <= 1;
/// n = 0 where the core crosses the middle plane between two opposite faces: D = -h_k there,
/// whatever the small motion).
///
/// How the barriers use it: the motions carry the velocities J q' (+ the obstacle's own
/// motion) and the accelerations at q'' = 0 (the bias accelerations J' q', + the obstacle's),
/// so that D'' here is h'' minus its q''-part, the term c of h'' = grad h^T q'' + c; the
/// gradient grad h = J_rel(x*)^T n with n = R_B g (world normal) comes from the witness point
/// and the two bodies' Jacobians (the caller's).
///
/// Real-time status: every function is noexcept and allocation-free. Units: m, s, rad.

#include <Eigen/Core>

namespace safetwist::geometry {

enum class ShapeType { kHalfSpace, kSphere, kCapsule, kBox, kCylinder };
/// Every shape type, in the enum's order.
inline constexpr ShapeType kAllShapeTypes[] = {ShapeType::kHalfSpace, ShapeType::kSphere,
                                               ShapeType::kCapsule, ShapeType::kBox,
                                               ShapeType::kCylinder};
/// The word a scenario file writes for the type: "half_space", "sphere", "capsule", "box",
/// "cylinder" (summary.json uses it too).
const char* shapeTypeName(ShapeType type) noexcept;

/// A convex solid in its local frame (see the file comment). Sizes in m: radius for sphere,
/// capsule and cylinder; half_length (l) for capsule and cylinder; half_sizes for box. The
/// unused sizes are ignored. Valid when the used sizes are finite and > 0 (the caller checks).
struct Shape {
  ShapeType type = ShapeType::kSphere;
  double radius = 0.0;
  double half_length = 0.0;
  Eigen::Vector3d half_sizes = Eigen::Vector3d::Zero();
};

/// d, grad d and Hess d of a shape at a local point.
struct SignedDistance {
  double value = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::UnitZ();  ///< unit length where d is smooth
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
};

/// The signed distance of the local point y to `shape`. Where d is not differentiable (the
/// centre of a sphere, the axis of a capsule or cylinder inside it, the points inside a box or
/// a cylinder equidistant from two faces) any valid subgradient is returned with a finite
/// Hessian: the value is always exact. The curvatures 1/rho of the distances to a point or a
/// line (sphere, capsule, box edges and vertices, cylinder side and rim) use
/// max(rho, 1e-9 x the shape's largest size + 1e-12 m), so that the Hessian stays finite.
SignedDistance signedDistance(const Shape& shape, const Eigen::Vector3d& y) noexcept;

/// A frame's pose and motion, all in world coordinates: x_world = position + rotation x_local.
struct RigidMotion {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();              ///< o (m)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();          ///< R (local -> world)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();              ///< o' (m/s)
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      ///< w (rad/s)
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();          ///< o'' (m/s^2)
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  ///< alpha (rad/s^2)

  /// The material velocity and acceleration of the frame's point at world position x.
  Eigen::Vector3d pointVelocity(const Eigen::Vector3d& x) const noexcept;
  Eigen::Vector3d pointAcceleration(const Eigen::Vector3d& x) const noexcept;
};

/// A point (p0 == p1) or a segment from p0 to p1, in its body's local frame (m), inflated by
/// radius >= 0.
struct Feature {
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();
  double radius = 0.0;
  bool isPoint() const noexcept { return p0 == p1; }
};

/// D, D', D'' of the file comment and where they were taken.
struct FeatureDistance {
  double value = 0.0;   ///< D (m): signed, < 0 when the feature's sphere(s) overlap the shape
  double rate = 0.0;    ///< D' (m/s)
  double second = 0.0;  ///< D'' (m/s^2), with the accelerations given in the motions
  Eigen::Vector3d witness = Eigen::Vector3d::Zero();  ///< x* (world), on the feature's core
  /// n = R_B grad d(y*) (world, unit; on a kink, the combination of the file comment)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double s = 0.0;  ///< s* in [0, 1] (0 for a point)
};

/// The distance of `feature` (fixed in the frame moving as `a`) to `shape` (fixed in the frame
/// moving as `b`), with its first two time derivatives. s* is found by a safeguarded Newton
/// iteration on the convex f(s) = d(y(s)), to machine precision.
FeatureDistance featureDistance(const Feature& feature, const RigidMotion& a, const Shape& shape,
                                const RigidMotion& b) noexcept;

/// The shape of a robot feature, as an obstacle for another robot feature (self-collision):
/// a sphere of the feature's radius about p0, or a capsule about the segment p0-p1, together
/// with the local frame in the body that puts the capsule's axis on its z axis. `frame` is
/// written with that frame (position and rotation relative to the body; zero motion).
Shape featureShape(const Feature& feature, RigidMotion& frame) noexcept;

/// The motion of a frame rigidly attached to `body` with the fixed offset `local` (position
/// and rotation relative to the body; its motion fields are ignored).
RigidMotion attached(const RigidMotion& body, const RigidMotion& local) noexcept;

}  // namespace safetwist::geometry
