#include "safetwist/mujoco/mujoco_plant.hpp"

#include <cmath>
#include <cstdio>

#include "engine_guard.hpp"
#include "loading.hpp"

namespace safetwist::mujoco {
namespace {

// MuJoCo's warnings that mean a bad number in the state or its acceleration: mj_step then
// resets mjData to the model's initial state (unless mjDSBL_AUTORESET, which safetwist leaves
// off: the warning is what tells), which must not pass for a step.
bool badNumber(int type) noexcept {
  return type == mjWARN_BADQPOS || type == mjWARN_BADQVEL || type == mjWARN_BADQACC ||
         type == mjWARN_BADCTRL;
}

}  // namespace

MujocoPlant::MujocoPlant(const std::string& file, const model::PlantOptions& options)
    : model_(detail::loadHingeSlideModel(file)) {
  // Before mj_makeData, so that no step ever sees the actuators.
  if (options.file_actuators == model::FileActuators::kDisable) {
    model_->opt.disableflags |= mjDSBL_ACTUATION;
  }
  data_ = detail::makeData(*model_, file);
  for (int w = 0; w < mjNWARNING; ++w) warnings_seen_[w] = data_->warning[w].number;
}

std::vector<std::string> MujocoPlant::fileActuators() const {
  std::vector<std::string> names;
  const mjModel& m = *model_;
  for (long a = 0; a < m.nactuator; ++a) {
    const char* name = m.names + m.name_actuatoradr[a];
    names.push_back(name[0] != '\0' ? std::string(name) : "actuator " + std::to_string(a + 1));
  }
  return names;
}

Status MujocoPlant::step(double h, ConstVectorRef tau, VectorRef q, VectorRef q_dot) noexcept {
  const int n = dof();
  if (tau.size() != n || q.size() != n || q_dot.size() != n) return Status::kSizeMismatch;
  if (failed_) return Status::kEngineError;
  mjData* d = data_.get();
  for (int i = 0; i < n; ++i) {
    d->qpos[i] = q[i];
    d->qvel[i] = q_dot[i];
    d->qfrc_applied[i] = tau[i];
  }
  for (int a = 0; a < model_->nu; ++a) d->ctrl[a] = 0.0;
  model_->opt.timestep = h;
  const mjModel* m = model_.get();
  char message[detail::kEngineMessageSize];
  if (!detail::guarded(message, [m, d] { mj_step(m, d); })) {
    // mjData was left mid-step: no later step may use it.
    failed_ = true;
    d->pstack = 0;
    std::snprintf(error_, sizeof error_, "MuJoCo: %s", message);
    return Status::kEngineError;
  }
  // MuJoCo counts each warning per type (mjData::warning[type].number); mj_resetData, which
  // mj_step calls after a bad number, sets the counts back to 0.
  bool bad_number = false;
  for (int w = 0; w < mjNWARNING; ++w) {
    const int now = d->warning[w].number;
    const int added = now >= warnings_seen_[w] ? now - warnings_seen_[w] : now;
    warnings_ += added;
    warnings_seen_[w] = now;
    bad_number = bad_number || (added > 0 && badNumber(w));
  }
  bool finite = !bad_number;
  for (int i = 0; i < n; ++i) {
    q[i] = d->qpos[i];
    q_dot[i] = d->qvel[i];
    finite = finite && std::isfinite(q[i]) && std::isfinite(q_dot[i]);
  }
  return finite ? Status::kOk : Status::kNonFiniteOutput;
}

}  // namespace safetwist::mujoco
