#include "safetwist/model/constant_inertia_model.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include "safetwist/common/error.hpp"

namespace safetwist::model {
namespace {

// Throws unless bias_model is non-null; returns its dof for the base constructor.
int checkedDof(const std::unique_ptr<DynamicsModel>& bias_model) {
  if (!bias_model) {
    throw ConfigError("constant_inertia.bias_model: expected a model, got null");
  }
  return bias_model->dof();
}

// Validates the constant mass matrix and returns it exactly symmetrised.
Matrix checkedMass(const Matrix& mass, int n) {
  if (mass.rows() != n || mass.cols() != n) {
    throw ConfigError("constant_inertia.mass: expected a " + std::to_string(n) + " x " +
                      std::to_string(n) + " matrix (one row and column per joint), got " +
                      std::to_string(mass.rows()) + " x " + std::to_string(mass.cols()));
  }
  if (!mass.allFinite()) {
    throw ConfigError("constant_inertia.mass: expected finite entries");
  }
  const double scale = mass.cwiseAbs().maxCoeff();
  const double asymmetry = (mass - mass.transpose()).cwiseAbs().maxCoeff();
  // Relative 1e-12 admits matrices symmetric up to rounding (e.g. M(q0) of another model).
  if (asymmetry > 1e-12 * scale) {
    throw ConfigError("constant_inertia.mass: expected a symmetric matrix, got max |M - M^T| = " +
                      formatNumber(asymmetry) + " (max |M| = " + formatNumber(scale) + ")");
  }
  Matrix symmetric = 0.5 * (mass + mass.transpose());
  Eigen::LLT<Matrix> factor(symmetric);
  if (factor.info() != Eigen::Success) {
    throw ConfigError(
        "constant_inertia.mass: expected a positive definite matrix "
        "(Cholesky factorisation failed)");
  }
  return symmetric;
}

}  // namespace

ConstantInertiaModel::ConstantInertiaModel(const Matrix& mass,
                                           std::unique_ptr<DynamicsModel> bias_model)
    : DynamicsModel(checkedDof(bias_model)),
      mass_(checkedMass(mass, dof())),
      diagonal_parameters_(mass_.isDiagonal(0.0)),
      mass_factor_(mass_),
      bias_model_(std::move(bias_model)) {}

ConstantInertiaModel::ConstantInertiaModel(const ConstantInertiaModel& other)
    : DynamicsModel(other),
      mass_(other.mass_),
      diagonal_parameters_(other.diagonal_parameters_),
      mass_factor_(other.mass_factor_),
      bias_model_(other.bias_model_->clone()) {}

void ConstantInertiaModel::inverseDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                                           VectorRef tau) noexcept {
  bias_model_->bias(q, v, tau);
  tau.noalias() += mass_ * a;
}

void ConstantInertiaModel::massMatrix(ConstVectorRef /*q*/, MatrixRef mass) noexcept {
  mass = mass_;
}

void ConstantInertiaModel::bias(ConstVectorRef q, ConstVectorRef v, VectorRef bias) noexcept {
  bias_model_->bias(q, v, bias);
}

Status ConstantInertiaModel::forwardDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau,
                                             VectorRef a) noexcept {
  bias_model_->bias(q, v, a);
  a = tau - a;
  mass_factor_.solveInPlace(a);
  return accelerationStatus(q, v, tau, a);
}

std::unique_ptr<DynamicsModel> ConstantInertiaModel::clone() const {
  return std::make_unique<ConstantInertiaModel>(*this);
}

ConstantInertiaModel ConstantInertiaModel::withScaledMassMatrix(double k) const {
  requirePositiveFactor("constant_inertia.withScaledMassMatrix", k);
  return ConstantInertiaModel(k * mass_, bias_model_->clone());
}

std::vector<std::pair<int, int>> ConstantInertiaModel::inertiaEntries() const {
  std::vector<std::pair<int, int>> entries;
  for (int i = 0; i < dof(); ++i) {
    if (diagonal_parameters_) {
      entries.emplace_back(i, i);
      continue;
    }
    for (int j = i; j < dof(); ++j) entries.emplace_back(i, j);
  }
  return entries;
}

std::vector<std::string> ConstantInertiaModel::parameterNames() const {
  std::vector<std::string> names;
  for (const auto& [i, j] : inertiaEntries()) {
    names.push_back(diagonal_parameters_
                        ? "inertia_" + std::to_string(i + 1)
                        : "inertia_" + std::to_string(i + 1) + "_" + std::to_string(j + 1));
  }
  for (const std::string& inner : bias_model_->parameterNames()) names.push_back("bias." + inner);
  return names;
}

Vector ConstantInertiaModel::parameters() const {
  const std::vector<std::pair<int, int>> entries = inertiaEntries();
  const Vector inner = bias_model_->parameters();
  Vector p(static_cast<Eigen::Index>(entries.size()) + inner.size());
  Eigen::Index k = 0;
  for (const auto& [i, j] : entries) p[k++] = mass_(i, j);
  p.tail(inner.size()) = inner;
  return p;
}

std::unique_ptr<DynamicsModel> ConstantInertiaModel::withParameters(ConstVectorRef p) const {
  checkParameterCount(p);
  const std::vector<std::string> names = parameterNames();
  const std::vector<std::pair<int, int>> entries = inertiaEntries();
  Matrix mass = Matrix::Zero(dof(), dof());
  Eigen::Index k = 0;
  for (const auto& [i, j] : entries) {
    // A diagonal entry of a positive definite matrix is > 0.
    checkParameterValue(names[static_cast<std::size_t>(k)], p[k],
                        i == j ? ParameterBound::kPositive : ParameterBound::kAny);
    mass(i, j) = p[k];
    mass(j, i) = p[k];
    ++k;
  }
  // A diagonal M0 with positive entries is positive definite; a full one needs the check.
  if (Eigen::LLT<Matrix>(mass).info() != Eigen::Success) {
    throw ConfigError("constant_inertia." + names.front() + ".." + names[entries.size() - 1] +
                      ": expected a positive definite matrix (Cholesky factorisation failed)");
  }
  std::unique_ptr<DynamicsModel> inner;
  try {
    inner = bias_model_->withParameters(p.tail(p.size() - k));
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("constant_inertia.bias: ") + e.what());
  }
  auto model = std::make_unique<ConstantInertiaModel>(mass, std::move(inner));
  model->diagonal_parameters_ = diagonal_parameters_;
  return model;
}

}  // namespace safetwist::model
