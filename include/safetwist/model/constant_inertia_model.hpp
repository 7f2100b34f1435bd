#pragma once
/// \file
/// The controller's "crude" model: a constant inertia matrix with the bias borrowed from
/// another model,
///
///     M^(q) = M0 (constant, symmetric positive definite),
///     C^ v + G^ + F^ = inner.bias(q, v),
///
/// so inverseDynamics(q, v, a) = M0 a + inner.bias(q, v). n = inner.dof().
///
/// Real-time status: every method except the constructor, withScaledMassMatrix() and
/// clone() is allocation-free and noexcept (the inner model's methods are, too). One
/// instance per thread; clone() deep-copies the inner model.

#include <memory>
#include <string>

#include <Eigen/Cholesky>

#include "safetwist/model/dynamics_model.hpp"

namespace safetwist::model {

class ConstantInertiaModel final : public DynamicsModel {
 public:
  /// mass: n x n with n = bias_model->dof(), finite, symmetric (|M0 - M0^T| <= 1e-12 max|M0|
  /// entrywise; it is stored exactly symmetrised) and positive definite (Cholesky succeeds).
  /// bias_model: non-null. Throws ConfigError otherwise.
  ConstantInertiaModel(const Matrix& mass, std::unique_ptr<DynamicsModel> bias_model);

  ConstantInertiaModel(const ConstantInertiaModel& other);

  std::string name() const override { return "constant_inertia"; }

  /// tau = M0 a + inner.bias(q, v). Inputs n, output n.
  void inverseDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                       VectorRef tau) noexcept override;

  /// M0, n x n, whatever q.
  void massMatrix(ConstVectorRef q, MatrixRef mass) noexcept override;

  /// inner.bias(q, v), n.
  void bias(ConstVectorRef q, ConstVectorRef v, VectorRef bias) noexcept override;

  /// a = M0^-1 (tau - inner.bias(q, v)) with the Cholesky factor of M0 computed once at
  /// construction. Always kOk (M0 was checked positive definite).
  Status forwardDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau,
                         VectorRef a) noexcept override;

  std::unique_ptr<DynamicsModel> clone() const override;

  /// A copy with M0 -> k M0 and the same (cloned) bias model. Unlike the physical models'
  /// withScaledInertia, the bias is NOT scaled (the inner model is opaque). Throws
  /// ConfigError unless k is finite and positive. Allocates.
  ConstantInertiaModel withScaledMassMatrix(double k) const;

  /// M0, n x n.
  const Matrix& constantMassMatrix() const noexcept { return mass_; }
  /// The model the bias is taken from.
  const DynamicsModel& biasModel() const noexcept { return *bias_model_; }

 private:
  Matrix mass_;
  Eigen::LLT<Matrix> mass_factor_;
  std::unique_ptr<DynamicsModel> bias_model_;
};

}  // namespace safetwist::model
