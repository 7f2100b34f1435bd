#include "safetwist/mujoco/mujoco_model.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"

#include "engine_guard.hpp"
#include "loading.hpp"

namespace safetwist::mujoco {
namespace {

const char* jointTypeName(int type) {
  switch (type) {
    case mjJNT_FREE:
      return "free";
    case mjJNT_BALL:
      return "ball";
    case mjJNT_SLIDE:
      return "slide";
    case mjJNT_HINGE:
      return "hinge";
    default:
      return "unknown";
  }
}

std::string jointName(const mjModel& m, int j) {
  const char* name = m.names + m.name_jntadr[j];
  if (name[0] != '\0') return std::string("'") + name + "'";
  return std::to_string(j + 1);  // 1-based, as in the rest of the project
}

}  // namespace

namespace detail {

MjModelPtr loadHingeSlideModel(const std::string& file) {
  installEngineHandlers();  // before MuJoCo can report anything
  checkModelFile(file);
  std::array<char, 1024> error{};
  // mj_loadXML is mj_parseXML and mj_compile; between the two, a URDF loses the meshes
  // MuJoCo cannot read (urdf_meshes.cpp).
  MjModelPtr model;
  if (mjSpec* spec =
          mj_parseXML(file.c_str(), nullptr, error.data(), static_cast<int>(error.size()))) {
    if (isUrdfFile(file)) dropUnreadableMeshes(spec, file);
    model.reset(mj_compile(spec, nullptr));
    if (!model) std::snprintf(error.data(), error.size(), "%s", mjs_getError(spec));
    mj_deleteSpec(spec);
  }
  if (!model) {
    // MuJoCo's message spans lines; keep it on one.
    std::string message(error.data());
    std::replace(message.begin(), message.end(), '\n', ' ');
    while (!message.empty() && message.back() == ' ') message.pop_back();
    if (message.empty()) message = "unknown MuJoCo error";
    throw ConfigError(file + ": cannot load: " + message);
  }
  const mjModel& m = *model;
  for (int j = 0; j < m.njnt; ++j) {
    const int type = m.jnt_type[j];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE) {
      throw ConfigError(file + ": joint " + jointName(m, j) + " is a " + jointTypeName(type) +
                        " joint; only hinge and slide joints are supported");
    }
  }
  if (m.njnt < 1) throw ConfigError(file + ": expected at least one joint, got 0");
  if (m.nq != m.njnt || m.nv != m.njnt) {
    throw ConfigError(file +
                      ": expected nq == nv == number of joints, got nq = " + std::to_string(m.nq) +
                      ", nv = " + std::to_string(m.nv) + ", joints = " + std::to_string(m.njnt));
  }
  return model;
}

MjDataPtr makeData(const mjModel& m, const std::string& file) {
  mjData* made = nullptr;
  char message[kEngineMessageSize];
  const mjModel* model = &m;
  if (!guarded(message, [model, &made] { made = mj_makeData(model); })) {
    throw ConfigError(file + ": cannot allocate MuJoCo data: MuJoCo: " + message);
  }
  MjDataPtr data(made);
  if (!data) throw ConfigError(file + ": cannot allocate MuJoCo data (mj_makeData failed)");
  return data;
}

}  // namespace detail

namespace {

// The model is the smooth, unconstrained dynamics: no contacts, limits, friction loss or
// equality constraints (this also skips collision detection in mj_fwdPosition).
MjModelPtr loadChecked(const std::string& file) {
  MjModelPtr model = detail::loadHingeSlideModel(file);
  model->opt.disableflags |= mjDSBL_CONSTRAINT;
  return model;
}

using detail::makeData;

}  // namespace

void MjModelDeleter::operator()(mjModel* model) const noexcept { mj_deleteModel(model); }
void MjDataDeleter::operator()(mjData* data) const noexcept { mj_deleteData(data); }

MujocoModel::MujocoModel(const std::string& file) : MujocoModel(file, loadChecked(file)) {}

MujocoModel::MujocoModel(std::string file, MjModelPtr checked_model)
    : DynamicsModel(static_cast<int>(checked_model->nv)),
      file_(std::move(file)),
      model_(std::move(checked_model)),
      data_(makeData(*model_, file_)),
      dense_mass_(Matrix::Zero(dof(), dof())) {}

MujocoModel::MujocoModel(const MujocoModel& other)
    : DynamicsModel(other), file_(other.file_), dense_mass_(Matrix::Zero(dof(), dof())) {
  mjModel* copied = nullptr;
  const mjModel* source = other.model_.get();
  char message[detail::kEngineMessageSize];
  if (!detail::guarded(message, [source, &copied] { copied = mj_copyModel(nullptr, source); })) {
    throw ConfigError(file_ + ": cannot copy the MuJoCo model: MuJoCo: " + message);
  }
  model_.reset(copied);
  if (!model_) throw ConfigError(file_ + ": cannot copy the MuJoCo model (mj_copyModel failed)");
  data_ = makeData(*model_, file_);
}

std::string MujocoModel::name() const {
  return "mujoco:" + std::filesystem::path(file_).stem().string();
}

void MujocoModel::setState(ConstVectorRef q, ConstVectorRef v) noexcept {
  mjData* d = data_.get();
  const int n = dof();
  for (int i = 0; i < n; ++i) {
    d->qpos[i] = q[i];
    d->qvel[i] = v[i];
  }
}

namespace {

// What mj_rne reads (poses, com-based inertias and velocities) and the passive forces,
// without the mass matrix: valid without tendons (tendon damping needs the tendon
// velocities of mj_fwdPosition / mj_fwdVelocity).
void prepareRecursiveNewtonEuler(const mjModel* m, mjData* d) noexcept {
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);
  mj_passive(m, d);
}

// The armature mj_crb puts on dof i's diagonal of M: the joint's own (dof_armature) and, in
// MuJoCo 4, that of the actuators driving the joint (an actuator's armature times its gear
// squared; jnt_actuatorid is -1 for none, the actuator for one, < -1 for several). It is a
// property of the drive (rotor inertia), not an actuator force: MuJoCo keeps it with
// mjDSBL_ACTUATION. mj_rne leaves all of it out.
double dofArmature(const mjModel* m, int i) noexcept {
  const int joint = m->dof_jntid[i];
  const int only = m->jnt_actuatorid[joint];
  double armature = m->dof_armature[i];
  if (only == -1) return armature;
  for (int a = 0; a < m->nactuator; ++a) {
    const bool drives = only >= 0 ? a == only
                                  : m->actuator_trnid[2 * a] == joint &&
                                        (m->actuator_trntype[a] == mjTRN_JOINT ||
                                         m->actuator_trntype[a] == mjTRN_JOINTINPARENT);
    if (!drives) continue;
    const double gear = m->actuator_gear[6 * m->actuator_outadr[a]];
    armature += m->actuator_armature[a] * gear * gear;
  }
  return armature;
}

// The MuJoCo part of each computation, run through detail::guarded(): plain pointers only
// (no object with a destructor may sit in a frame that MuJoCo's error handler leaves).
void inverseDynamicsInMujoco(const mjModel* m, mjData* d, double* tau) noexcept {
  const int n = static_cast<int>(m->nv);
  if (m->ntendon == 0) {
    // One recursive Newton-Euler pass, M a + C v + G (mj_rne with flg_acc = 1), without the
    // composite-rigid-body M, its factorisation and the rest of mj_fwdPosition. mj_rne
    // leaves out the armature, which mj_crb puts on the diagonal of M: added here.
    prepareRecursiveNewtonEuler(m, d);
    mj_rne(m, d, 1, tau);
    for (int i = 0; i < n; ++i) tau[i] += dofArmature(m, i) * d->qacc[i] - d->qfrc_passive[i];
    return;
  }
  mj_fwdPosition(m, d);  // qM (armature included), tendons, ...
  mj_fwdVelocity(m, d);  // qfrc_passive, qfrc_bias = mj_rne(flg_acc = 0)
  // M a from qM (mj_mulM), not mj_rne(flg_acc = 1), which leaves out the armature.
  mj_mulM(m, d, tau, d->qacc);
  for (int i = 0; i < n; ++i) tau[i] += d->qfrc_bias[i] - d->qfrc_passive[i];
}

void massMatrixInMujoco(const mjModel* m, mjData* d, double* dense) noexcept {
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_crb(m, d);  // d->M, with dof_armature on the diagonal
  // mj_fullM writes n x n contiguously (row-major; M is symmetric, so the same matrix).
  mj_fullM(m, d, dense);
}

void biasInMujoco(const mjModel* m, mjData* d) noexcept {
  if (m->ntendon == 0) {  // as in inverseDynamics: no M needed
    prepareRecursiveNewtonEuler(m, d);
    mj_rne(m, d, 0, d->qfrc_bias);
  } else {
    mj_fwdPosition(m, d);
    mj_fwdVelocity(m, d);
  }
}

}  // namespace

bool MujocoModel::engineCall(void (*call)(const mjModel*, mjData*, double*), double* out) noexcept {
  static_assert(sizeof(engine_error_) >= detail::kEngineMessageSize);
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  char message[detail::kEngineMessageSize];
  if (detail::guarded(message, [call, m, d, out] { call(m, d, out); })) return true;
  // MuJoCo left its stack mark where the error struck; every computation here starts from
  // an empty stack.
  d->pstack = 0;
  std::snprintf(engine_error_, sizeof engine_error_, "MuJoCo: %s", message);
  ++engine_errors_;
  return false;
}

void MujocoModel::inverseDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                                  VectorRef tau) noexcept {
  mjData* d = data_.get();
  const int n = dof();
  setState(q, v);
  for (int i = 0; i < n; ++i) d->qacc[i] = a[i];
  if (!engineCall(inverseDynamicsInMujoco, tau.data())) {
    tau.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
}

void MujocoModel::massMatrix(ConstVectorRef q, MatrixRef mass) noexcept {
  mjData* d = data_.get();
  const int n = dof();
  for (int i = 0; i < n; ++i) d->qpos[i] = q[i];
  // Through the workspace, in case mass is a strided block.
  if (!engineCall(massMatrixInMujoco, dense_mass_.data())) {
    mass.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  mass = dense_mass_;
}

void MujocoModel::bias(ConstVectorRef q, ConstVectorRef v, VectorRef bias) noexcept {
  mjData* d = data_.get();
  const int n = dof();
  setState(q, v);
  if (!engineCall([](const mjModel* m, mjData* data, double*) { biasInMujoco(m, data); },
                  nullptr)) {
    bias.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  for (int i = 0; i < n; ++i) bias[i] = d->qfrc_bias[i] - d->qfrc_passive[i];
}

std::unique_ptr<model::DynamicsModel> MujocoModel::clone() const {
  return std::unique_ptr<model::DynamicsModel>(new MujocoModel(*this));
}

}  // namespace safetwist::mujoco
