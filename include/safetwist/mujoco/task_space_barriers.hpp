#pragma once
/// \file
/// Task-space and self-collision barriers on a robot file: the distance between a piece of
/// the robot (a point, sphere or capsule fixed in a body) and an obstacle of the world (a
/// half-space, sphere, capsule, box or cylinder, fixed or moving), or between two pieces of
/// the robot, kept at least a margin apart:
///
///     h_j(q, t) = D_j(q, t) - margin_j >= 0
///
/// with D the signed distance of geometry/distance.hpp. MuJoCo computes the kinematics of
/// the file (MJCF or URDF, the same joints as the dynamics of either backend): per
/// evaluation one mj_kinematics, mj_comPos and mj_comVel, then for every body that carries a
/// piece its origin's Jacobians J_p, J_r (mj_jac) and their rates (mj_jacDot). A body's motion
/// is then (v, w) = (J_p q', J_r q') and, at q'' = 0, (a, alpha) = (J_p' q', J_r' q'), so that
/// geometry::featureDistance gives h, h' and c = h'' - g^T q'' (barrier_group.hpp) exactly,
/// and the gradient is the witness point's Jacobian along the normal n:
///
///     g = J_p,A(x*)^T n - J_p,B(x*)^T n,   J_p,X(x) = J_p,X - [x - o_X]_x J_r,X,
///     i.e. g = J_p,A^T n + J_r,A^T ((x* - o_A) x n) - (the same for B if B is a robot body)
///
/// and h_t = h' - g^T q' (nonzero only when an obstacle moves). An obstacle keeps its
/// orientation; its position may follow a path p(t) = p_0 + offset(t) (ObstacleShape::path,
/// a 3-channel trajectory: offset, its velocity and acceleration, in m).
///
/// Real-time status: construction and clone() allocate (the mjModel is shared between
/// clones, read-only; each clone has its own mjData and Jacobian buffers); evaluate() and
/// values() are noexcept and allocation-free (MuJoCo's kinematics use mjData's preallocated
/// arena). A MuJoCo error inside them writes NaN (the stages then hold or brake).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "safetwist/geometry/distance.hpp"
#include "safetwist/mujoco/mujoco_model.hpp"
#include "safetwist/safety/barrier_group.hpp"
#include "safetwist/trajectory/trajectory.hpp"

namespace safetwist::mujoco {

/// A piece of the robot: a feature (point, sphere, capsule) fixed in one body of the file.
struct RobotPiece {
  std::string name;
  int body = -1;  ///< MuJoCo body id, >= 1 (not the world)
  geometry::Feature feature;
};

/// An obstacle of the world: a shape at a pose, optionally moving.
struct ObstacleShape {
  std::string name;
  geometry::Shape shape;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< p_0 (m, world)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< local -> world
  /// null: fixed. Else dof() == 3: the offset added to p_0 at time t (m), with its rates.
  std::shared_ptr<const trajectory::Trajectory> path;
};

/// One barrier: piece `piece` against obstacle `obstacle`, or against piece `other_piece`
/// (self-collision; obstacle = -1).
struct BarrierPair {
  std::string name;
  int piece = -1;
  int obstacle = -1;
  int other_piece = -1;
  double margin = 0.0;  ///< m, h = D - margin
};

/// What a robot file offers for building pieces (configuration time): names, the bodies'
/// tree, the file's contact exclusions, its sphere and capsule geoms.
class RobotGeometryIndex {
 public:
  /// Loads the file as MujocoModel does (throws ConfigError naming the file).
  explicit RobotGeometryIndex(const std::string& file);
  const std::string& file() const noexcept { return file_; }
  int dof() const noexcept;
  /// Names in id order (unnamed entries as ""): bodies from id 1 (the world is left out).
  std::vector<std::string> bodyNames() const;
  std::vector<std::string> siteNames() const;
  std::vector<std::string> geomNames() const;
  /// Id by name, -1 if none (body ids from 1).
  int body(const std::string& name) const noexcept;
  int site(const std::string& name) const noexcept;
  int geom(const std::string& name) const noexcept;
  std::string bodyName(int body) const;
  /// The site's body and position in it (a point feature of the given radius).
  RobotPiece sitePiece(int site, double radius) const;
  /// A sphere or capsule geom as a piece; std::nullopt-like: body -1 for another type, with
  /// the type's name in `type_name`.
  RobotPiece geomPiece(int geom, std::string& type_name) const;
  /// The body of geom `geom`.
  int geomBody(int geom) const noexcept;
  /// Geoms of a body (ids).
  std::vector<int> bodyGeoms(int body) const;
  /// Parent and child (either way; the world is nobody's neighbour).
  bool adjacent(int body_a, int body_b) const noexcept;
  /// The file's <contact><exclude body1 body2> (either order).
  bool excluded(int body_a, int body_b) const noexcept;
  /// Whether the geom takes part in contacts (contype or conaffinity nonzero).
  bool collides(int geom) const noexcept;
  const mjModel& model() const noexcept { return *model_; }
  std::shared_ptr<const mjModel> sharedModel() const noexcept { return model_; }

 private:
  std::string file_;
  std::shared_ptr<mjModel> model_;
};

class TaskSpaceBarriers final : public safety::BarrierGroup {
 public:
  /// The barriers `pairs` on the pieces and obstacles given, with the kinematics of
  /// `index`'s file. Throws ConfigError on an index out of range, a pair naming both or
  /// neither an obstacle and another piece, a margin < 0 or not finite, a path without 3
  /// channels. Allocates.
  TaskSpaceBarriers(const RobotGeometryIndex& index, std::vector<RobotPiece> pieces,
                    std::vector<ObstacleShape> obstacles, std::vector<BarrierPair> pairs);
  TaskSpaceBarriers(const TaskSpaceBarriers& other);

  int dof() const noexcept override { return n_; }
  int size() const noexcept override { return static_cast<int>(pairs_.size()); }
  const std::string& name(int j) const noexcept override { return pairs_[j].name; }
  void evaluate(ConstVectorRef q, ConstVectorRef q_dot, double t,
                safety::BarrierTerms& out) noexcept override;
  void values(ConstVectorRef q, double t, VectorRef h) noexcept override;
  std::unique_ptr<safety::BarrierGroup> clone() const override;

  const std::vector<RobotPiece>& pieces() const noexcept { return pieces_; }
  const std::vector<ObstacleShape>& obstacles() const noexcept { return obstacles_; }
  const std::vector<BarrierPair>& pairs() const noexcept { return pairs_; }
  /// After evaluate() or values(): piece k's core end points in the world (p0, p1; equal for
  /// a point), obstacle k's position, barrier j's witness point and normal. Real-time safe.
  Eigen::Vector3d pieceWorld(int k, bool end) const noexcept;
  const Eigen::Vector3d& obstaclePosition(int k) const noexcept {
    return obstacle_motion_[k].position;
  }
  const geometry::FeatureDistance& lastDistance(int j) const noexcept { return last_[j]; }

 private:
  // Kinematics at (q, q'): the bodies' poses, and with `motion` their velocities, rates and
  // Jacobians (without it the bodies are at rest); false on a MuJoCo error.
  bool kinematics(ConstVectorRef q, ConstVectorRef q_dot, bool motion) noexcept;
  // Pair j's distance at the current body and obstacle motions, into last_[j].
  const geometry::FeatureDistance& pairDistance(int j) noexcept;
  void obstacleMotions(double t, bool motion) noexcept;
  // The witness's Jacobian along n of body slot `slot` at world point x, added with `sign`.
  void addGradient(int slot, const Eigen::Vector3d& x, const Eigen::Vector3d& n, double sign,
                   Eigen::RowVectorXd& g) const noexcept;

  using RowMajor3 = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;
  int n_ = 0;
  std::shared_ptr<const mjModel> model_;
  MjDataPtr data_;
  std::vector<RobotPiece> pieces_;
  std::vector<ObstacleShape> obstacles_;
  std::vector<BarrierPair> pairs_;
  std::vector<int> bodies_;      // the bodies carrying pieces (slot -> body id)
  std::vector<int> piece_slot_;  // piece -> slot
  // Per slot: the motion, and J_p, J_r at the origin (3 x n).
  std::vector<geometry::RigidMotion> body_motion_;
  std::vector<RowMajor3> jac_p_, jac_r_;
  RowMajor3 jac_dot_p_, jac_dot_r_;  // workspace
  std::vector<geometry::RigidMotion> obstacle_motion_;
  // Self-collision: the other piece's shape and its frame in the body.
  std::vector<geometry::Shape> other_shape_;
  std::vector<geometry::RigidMotion> other_frame_;
  std::vector<geometry::FeatureDistance> last_;
  Vector path_q_, path_v_, path_a_;  // 3
  Eigen::RowVectorXd gradient_;      // n, one barrier's g^T
};

}  // namespace safetwist::mujoco
