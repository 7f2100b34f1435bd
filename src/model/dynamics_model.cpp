#include "safetwist/model/dynamics_model.hpp"

#include <cmath>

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
  return accelerationStatus(q, v, tau, a);
}

Status DynamicsModel::accelerationStatus(ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau,
                                         ConstVectorRef a) noexcept {
  if (a.allFinite()) return Status::kOk;
  return q.allFinite() && v.allFinite() && tau.allFinite() ? Status::kNonFiniteOutput
                                                           : Status::kNonFiniteInput;
}

std::vector<std::string> DynamicsModel::parameterNames() const { return {}; }

Vector DynamicsModel::parameters() const { return Vector(0); }

std::unique_ptr<DynamicsModel> DynamicsModel::withParameters(ConstVectorRef p) const {
  checkParameterCount(p);
  return clone();
}

void DynamicsModel::checkParameterCount(ConstVectorRef p) const {
  const std::vector<std::string> names = parameterNames();
  if (p.size() == static_cast<Eigen::Index>(names.size())) return;
  std::string list;
  for (const std::string& parameter : names) list += (list.empty() ? "" : ", ") + parameter;
  throw ConfigError(name() + ": expected " + std::to_string(names.size()) + " parameters (" + list +
                    "), got " + std::to_string(p.size()));
}

void DynamicsModel::checkParameterValue(const std::string& parameter, double value,
                                        ParameterBound bound) const {
  const bool ok = std::isfinite(value) && (bound == ParameterBound::kAny ||
                                           (bound == ParameterBound::kPositive && value > 0.0) ||
                                           (bound == ParameterBound::kNonNegative && value >= 0.0));
  if (ok) return;
  const char* expected = bound == ParameterBound::kPositive      ? "a finite value > 0"
                         : bound == ParameterBound::kNonNegative ? "a finite value >= 0"
                                                                 : "a finite value";
  throw ConfigError(name() + "." + parameter + ": expected " + expected + ", got " +
                    formatNumber(value));
}

}  // namespace safetwist::model
