#include "safetwist/mujoco/task_space_barriers.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include "safetwist/common/error.hpp"

#include "engine_guard.hpp"
#include "loading.hpp"

namespace safetwist::mujoco {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector3d vec3(const double* p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

Eigen::Matrix3d mat3(const double* row_major) {
  Eigen::Matrix3d r;
  r << row_major[0], row_major[1], row_major[2], row_major[3], row_major[4], row_major[5],
      row_major[6], row_major[7], row_major[8];
  return r;
}

Eigen::Matrix3d quatToMatrix(const double* quat) {
  double m[9];
  mju_quat2Mat(m, quat);
  return mat3(m);
}

std::vector<std::string> names(const mjModel& m, const int* addresses, long count, long first) {
  std::vector<std::string> out;
  for (long i = first; i < count; ++i) out.emplace_back(m.names + addresses[i]);
  return out;
}

}  // namespace

// ---- RobotGeometryIndex ------------------------------------------------------------------

RobotGeometryIndex::RobotGeometryIndex(const std::string& file) : file_(file) {
  MjModelPtr loaded = detail::loadHingeSlideModel(file);
  model_ = std::shared_ptr<mjModel>(loaded.release(), MjModelDeleter{});
}

int RobotGeometryIndex::dof() const noexcept { return static_cast<int>(model_->nv); }

std::vector<std::string> RobotGeometryIndex::bodyNames() const {
  return names(*model_, model_->name_bodyadr, model_->nbody, 1);
}
std::vector<std::string> RobotGeometryIndex::siteNames() const {
  return names(*model_, model_->name_siteadr, model_->nsite, 0);
}
std::vector<std::string> RobotGeometryIndex::geomNames() const {
  return names(*model_, model_->name_geomadr, model_->ngeom, 0);
}

int RobotGeometryIndex::body(const std::string& name) const noexcept {
  if (name.empty()) return -1;
  const int id = mj_name2id(model_.get(), mjOBJ_BODY, name.c_str());
  return id >= 1 ? id : -1;
}
int RobotGeometryIndex::site(const std::string& name) const noexcept {
  return name.empty() ? -1 : mj_name2id(model_.get(), mjOBJ_SITE, name.c_str());
}
int RobotGeometryIndex::geom(const std::string& name) const noexcept {
  return name.empty() ? -1 : mj_name2id(model_.get(), mjOBJ_GEOM, name.c_str());
}

std::string RobotGeometryIndex::bodyName(int body) const {
  if (body < 0 || body >= model_->nbody) return "?";
  const std::string name = model_->names + model_->name_bodyadr[body];
  return name.empty() ? "body " + std::to_string(body) : name;
}

RobotPiece RobotGeometryIndex::sitePiece(int site, double radius) const {
  RobotPiece piece;
  piece.body = model_->site_bodyid[site];
  piece.feature.p0 = piece.feature.p1 = vec3(model_->site_pos + 3 * site);
  piece.feature.radius = radius;
  return piece;
}

RobotPiece RobotGeometryIndex::geomPiece(int geom, std::string& type_name) const {
  RobotPiece piece;
  const int type = model_->geom_type[geom];
  const double* size = model_->geom_size + 3 * geom;
  const Eigen::Vector3d pos = vec3(model_->geom_pos + 3 * geom);
  switch (type) {
    case mjGEOM_SPHERE:
      type_name = "sphere";
      piece.feature.p0 = piece.feature.p1 = pos;
      break;
    case mjGEOM_CAPSULE: {
      type_name = "capsule";
      const Eigen::Vector3d axis = quatToMatrix(model_->geom_quat + 4 * geom).col(2);
      piece.feature.p0 = pos - size[1] * axis;
      piece.feature.p1 = pos + size[1] * axis;
      break;
    }
    default: {
      const char* names[] = {"plane",    "hfield", "sphere", "capsule", "ellipsoid",
                             "cylinder", "box",    "mesh",   "sdf"};
      type_name = type >= 0 && type < 9 ? names[type] : "unknown";
      return piece;  // body -1: not a sphere or capsule
    }
  }
  piece.feature.radius = size[0];
  piece.body = model_->geom_bodyid[geom];
  return piece;
}

int RobotGeometryIndex::geomBody(int geom) const noexcept { return model_->geom_bodyid[geom]; }

std::vector<int> RobotGeometryIndex::bodyGeoms(int body) const {
  std::vector<int> out;
  for (long g = 0; g < model_->ngeom; ++g) {
    if (model_->geom_bodyid[g] == body) out.push_back(static_cast<int>(g));
  }
  return out;
}

bool RobotGeometryIndex::adjacent(int body_a, int body_b) const noexcept {
  if (body_a <= 0 || body_b <= 0) return false;
  return model_->body_parentid[body_a] == body_b || model_->body_parentid[body_b] == body_a;
}

bool RobotGeometryIndex::excluded(int body_a, int body_b) const noexcept {
  for (long i = 0; i < model_->nexclude; ++i) {
    const int signature = model_->exclude_signature[i];
    const int first = signature >> 16;
    const int second = signature & 0xFFFF;
    if ((first == body_a && second == body_b) || (first == body_b && second == body_a)) {
      return true;
    }
  }
  return false;
}

bool RobotGeometryIndex::collides(int geom) const noexcept {
  return model_->geom_contype[geom] != 0 || model_->geom_conaffinity[geom] != 0;
}

// ---- TaskSpaceBarriers --------------------------------------------------------------------

TaskSpaceBarriers::TaskSpaceBarriers(const RobotGeometryIndex& index,
                                     std::vector<RobotPiece> pieces,
                                     std::vector<ObstacleShape> obstacles,
                                     std::vector<BarrierPair> pairs)
    : n_(index.dof()),
      model_(index.sharedModel()),
      pieces_(std::move(pieces)),
      obstacles_(std::move(obstacles)),
      pairs_(std::move(pairs)) {
  const int body_count = static_cast<int>(model_->nbody);
  for (const RobotPiece& p : pieces_) {
    if (p.body < 1 || p.body >= body_count) {
      throw ConfigError("task-space barriers: piece '" + p.name + "': no body " +
                        std::to_string(p.body) + " in " + index.file());
    }
    int slot = -1;
    for (std::size_t s = 0; s < bodies_.size(); ++s) {
      if (bodies_[s] == p.body) slot = static_cast<int>(s);
    }
    if (slot < 0) {
      slot = static_cast<int>(bodies_.size());
      bodies_.push_back(p.body);
    }
    piece_slot_.push_back(slot);
  }
  for (const ObstacleShape& o : obstacles_) {
    if (o.path && o.path->dof() != 3) {
      throw ConfigError("task-space barriers: obstacle '" + o.name +
                        "': its path must have 3 channels (x, y, z), got " +
                        std::to_string(o.path->dof()));
    }
  }
  const int piece_count = static_cast<int>(pieces_.size());
  const int obstacle_count = static_cast<int>(obstacles_.size());
  for (const BarrierPair& pair : pairs_) {
    const bool to_obstacle = pair.obstacle >= 0;
    const bool to_piece = pair.other_piece >= 0;
    if (pair.piece < 0 || pair.piece >= piece_count || to_obstacle == to_piece ||
        pair.obstacle >= obstacle_count || pair.other_piece >= piece_count) {
      throw ConfigError("task-space barriers: pair '" + pair.name +
                        "' must name one piece and either one obstacle or another piece");
    }
    if (!std::isfinite(pair.margin) || pair.margin < 0.0) {
      throw ConfigError("task-space barriers: pair '" + pair.name +
                        "': margin must be finite and >= 0, got " + formatNumber(pair.margin));
    }
  }
  data_ = detail::makeData(*model_, index.file());
  const std::size_t slots = bodies_.size();
  body_motion_.resize(slots);
  jac_p_.assign(slots, RowMajor3::Zero(3, n_));
  jac_r_.assign(slots, RowMajor3::Zero(3, n_));
  jac_dot_p_ = jac_dot_r_ = RowMajor3::Zero(3, n_);
  obstacle_motion_.resize(obstacles_.size());
  other_shape_.resize(pairs_.size());
  other_frame_.resize(pairs_.size());
  for (std::size_t j = 0; j < pairs_.size(); ++j) {
    if (pairs_[j].other_piece >= 0) {
      other_shape_[j] =
          geometry::featureShape(pieces_[pairs_[j].other_piece].feature, other_frame_[j]);
    }
  }
  last_.resize(pairs_.size());
  path_q_ = path_v_ = path_a_ = Vector::Zero(3);
  gradient_ = Eigen::RowVectorXd::Zero(n_);
  obstacleMotions(0.0, false);
}

TaskSpaceBarriers::TaskSpaceBarriers(const TaskSpaceBarriers& other)
    : BarrierGroup(other),
      n_(other.n_),
      model_(other.model_),
      data_(detail::makeData(*other.model_, "task-space barriers")),
      pieces_(other.pieces_),
      obstacles_(other.obstacles_),
      pairs_(other.pairs_),
      bodies_(other.bodies_),
      piece_slot_(other.piece_slot_),
      body_motion_(other.body_motion_),
      jac_p_(other.jac_p_),
      jac_r_(other.jac_r_),
      jac_dot_p_(other.jac_dot_p_),
      jac_dot_r_(other.jac_dot_r_),
      obstacle_motion_(other.obstacle_motion_),
      other_shape_(other.other_shape_),
      other_frame_(other.other_frame_),
      last_(other.last_),
      path_q_(other.path_q_),
      path_v_(other.path_v_),
      path_a_(other.path_a_),
      gradient_(other.gradient_) {}

std::unique_ptr<safety::BarrierGroup> TaskSpaceBarriers::clone() const {
  return std::make_unique<TaskSpaceBarriers>(*this);
}

bool TaskSpaceBarriers::kinematics(ConstVectorRef q, ConstVectorRef q_dot, bool motion) noexcept {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  for (int i = 0; i < n_; ++i) {
    d->qpos[i] = q[i];
    d->qvel[i] = motion ? q_dot[i] : 0.0;
  }
  char message[detail::kEngineMessageSize];
  const bool ok = detail::guarded(message, [m, d, motion] {
    mj_kinematics(m, d);
    if (motion) {
      mj_comPos(m, d);
      mj_comVel(m, d);
    }
  });
  if (!ok) {
    d->pstack = 0;
    return false;
  }
  for (std::size_t s = 0; s < bodies_.size(); ++s) {
    const int b = bodies_[s];
    geometry::RigidMotion& bm = body_motion_[s];
    bm.position = vec3(d->xpos + 3 * b);
    bm.rotation = mat3(d->xmat + 9 * b);
    if (!motion) {  // values(): the bodies at rest
      bm.velocity.setZero();
      bm.angular_velocity.setZero();
      bm.acceleration.setZero();
      bm.angular_acceleration.setZero();
      continue;
    }
    // The body origin's Jacobians and their rates: the motion at q'' = 0 (the file comment).
    mj_jac(m, d, jac_p_[s].data(), jac_r_[s].data(), d->xpos + 3 * b, b);
    mj_jacDot(m, d, jac_dot_p_.data(), jac_dot_r_.data(), d->xpos + 3 * b, b);
    bm.velocity.noalias() = jac_p_[s] * q_dot;
    bm.angular_velocity.noalias() = jac_r_[s] * q_dot;
    bm.acceleration.noalias() = jac_dot_p_ * q_dot;
    bm.angular_acceleration.noalias() = jac_dot_r_ * q_dot;
  }
  return true;
}

void TaskSpaceBarriers::obstacleMotions(double t, bool motion) noexcept {
  for (std::size_t k = 0; k < obstacles_.size(); ++k) {
    const ObstacleShape& o = obstacles_[k];
    geometry::RigidMotion& om = obstacle_motion_[k];
    om.rotation = o.rotation;
    om.position = o.position;
    om.velocity.setZero();
    om.acceleration.setZero();
    if (!o.path) continue;
    o.path->sample(t, path_q_, path_v_, path_a_);
    om.position += path_q_.head<3>();
    if (motion) {
      om.velocity = path_v_.head<3>();
      om.acceleration = path_a_.head<3>();
    }
  }
}

void TaskSpaceBarriers::addGradient(int slot, const Eigen::Vector3d& x, const Eigen::Vector3d& n,
                                    double sign, Eigen::RowVectorXd& g) const noexcept {
  // n^T J_p(x) = n^T J_p + ((x - o) x n)^T J_r (the material point x of the body).
  // Two products, each straight into g: Eigen evaluates a product nested in a sum into a
  // heap temporary (n columns), which the real-time rule forbids.
  const Eigen::Vector3d moment = sign * (x - body_motion_[slot].position).cross(n);
  const Eigen::Vector3d normal = sign * n;
  g.noalias() += normal.transpose() * jac_p_[slot];
  g.noalias() += moment.transpose() * jac_r_[slot];
}

void TaskSpaceBarriers::evaluate(ConstVectorRef q, ConstVectorRef q_dot, double t,
                                 safety::BarrierTerms& out) noexcept {
  const int m = size();
  if (q.size() != n_ || q_dot.size() != n_ || !q.allFinite() || !q_dot.allFinite() ||
      !std::isfinite(t) || !kinematics(q, q_dot, true)) {
    out.value.head(m).setConstant(kNaN);
    out.gradient.topRows(m).setConstant(kNaN);
    out.time_rate.head(m).setConstant(kNaN);
    out.curvature.head(m).setConstant(kNaN);
    return;
  }
  obstacleMotions(t, true);
  for (int j = 0; j < m; ++j) {
    const BarrierPair& pair = pairs_[j];
    const geometry::FeatureDistance& fd = pairDistance(j);
    Eigen::RowVectorXd& g = gradient_;
    g.setZero();
    addGradient(piece_slot_[pair.piece], fd.witness, fd.normal, 1.0, g);
    if (pair.other_piece >= 0)
      addGradient(piece_slot_[pair.other_piece], fd.witness, fd.normal, -1.0, g);
    out.value(j) = fd.value - pair.margin;
    out.gradient.row(j) = g;
    // h' = g^T q' + h_t. Only a moving obstacle gives h_t != 0: for the others D' - g^T q'
    // is zero but for rounding, and a static barrier's h_t is exactly 0 (barrier_group.hpp).
    const bool moving = pair.obstacle >= 0 && obstacles_[pair.obstacle].path != nullptr;
    out.time_rate(j) = moving ? fd.rate - g.dot(q_dot.transpose()) : 0.0;
    out.curvature(j) = fd.second;  // h'' at q'' = 0
  }
}

void TaskSpaceBarriers::values(ConstVectorRef q, double t, VectorRef h) noexcept {
  const int m = size();
  if (q.size() != n_ || h.size() != m || !q.allFinite() || !std::isfinite(t) ||
      !kinematics(q, q, false)) {
    h.setConstant(kNaN);
    return;
  }
  obstacleMotions(t, false);
  for (int j = 0; j < m; ++j) h(j) = pairDistance(j).value - pairs_[j].margin;
}

const geometry::FeatureDistance& TaskSpaceBarriers::pairDistance(int j) noexcept {
  const BarrierPair& pair = pairs_[j];
  const geometry::RigidMotion& a = body_motion_[piece_slot_[pair.piece]];
  if (pair.obstacle >= 0) {
    last_[j] =
        geometry::featureDistance(pieces_[pair.piece].feature, a, obstacles_[pair.obstacle].shape,
                                  obstacle_motion_[pair.obstacle]);
  } else {
    const geometry::RigidMotion frame =
        geometry::attached(body_motion_[piece_slot_[pair.other_piece]], other_frame_[j]);
    last_[j] = geometry::featureDistance(pieces_[pair.piece].feature, a, other_shape_[j], frame);
  }
  return last_[j];
}

Eigen::Vector3d TaskSpaceBarriers::pieceWorld(int k, bool end) const noexcept {
  const geometry::RigidMotion& bm = body_motion_[piece_slot_[k]];
  const geometry::Feature& f = pieces_[k].feature;
  return bm.position + bm.rotation * (end ? f.p1 : f.p0);
}

}  // namespace safetwist::mujoco
