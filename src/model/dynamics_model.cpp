#include "safetwist/model/dynamics_model.hpp"

#include "safetwist/common/error.hpp"

namespace safetwist::model {

DynamicsModel::DynamicsModel(int dof)
    : dof_(dof), mass_workspace_(dof, dof), bias_workspace_(dof), mass_factor_(dof) {
  if (dof <= 0) throw ConfigError("model: expected at least one joint, got " + std::to_string(dof));
}

DynamicsModel::DynamicsModel(const DynamicsModel& other)
    : dof_(other.dof_),
      mass_workspace_(other.dof_, other.dof_),
      bias_workspace_(other.dof_),
      mass_factor_(other.dof_) {}

Status DynamicsModel::forwardDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau,
                                      VectorRef a) noexcept {
  massMatrix(q, mass_workspace_);
  bias(q, v, bias_workspace_);
  mass_factor_.compute(mass_workspace_);
  if (mass_factor_.info() != Eigen::Success) {
    a.setZero();
    return Status::kSingularMatrix;
  }
  a = tau - bias_workspace_;
  mass_factor_.solveInPlace(a);
  return Status::kOk;
}

}  // namespace safetwist::model
