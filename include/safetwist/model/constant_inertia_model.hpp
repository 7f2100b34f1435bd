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
/// Physical parameters (parameterNames()): the entries of M0, then the bias model's
/// parameters, each prefixed "bias." ("bias.theta_1", "bias.mass_2", ...). M0 contributes
///   - "inertia_1".."inertia_n" (its diagonal) when M0 was diagonal at construction (every
///     off-diagonal entry exactly 0); withParameters() keeps the off-diagonal zeros;
///   - otherwise "inertia_i_j" for 1 <= i <= j <= n, row by row ("inertia_1_1",
///     "inertia_1_2", ..., "inertia_n_n"), n (n + 1) / 2 values; M0(j, i) = M0(i, j).
/// The layout is kept by withParameters(), whatever the new values.
///
/// Real-time status: every method except the constructor, withScaledMassMatrix(), clone()
/// and the parameter interface is allocation-free and noexcept (the inner model's methods
/// are, too). One instance per thread; clone() deep-copies the inner model.

#include <memory>
#include <string>
#include <utility>
#include <vector>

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

  /// The M0 entry names (file comment), then "bias." + biasModel().parameterNames().
  /// Not real-time.
  std::vector<std::string> parameterNames() const override;
  /// The M0 entries, then biasModel().parameters(), in parameterNames() order.
  /// Not real-time.
  Vector parameters() const override;
  /// A ConstantInertiaModel with M0 from the leading entries (same layout) and the bias
  /// model biasModel().withParameters(rest). Throws ConfigError on a wrong size, a
  /// non-finite entry, a diagonal entry <= 0 (naming it), a full M0 that is not positive
  /// definite, or an invalid bias parameter (the bias model's message, after
  /// "constant_inertia.bias: "). Not real-time.
  std::unique_ptr<DynamicsModel> withParameters(ConstVectorRef p) const override;

  /// A copy with M0 -> k M0 and the same (cloned) bias model. Unlike the physical models'
  /// withScaledInertia, the bias is NOT scaled (the inner model is opaque). Throws
  /// ConfigError unless k is finite and positive. Allocates.
  ConstantInertiaModel withScaledMassMatrix(double k) const;

  /// M0, n x n.
  const Matrix& constantMassMatrix() const noexcept { return mass_; }
  /// The model the bias is taken from.
  const DynamicsModel& biasModel() const noexcept { return *bias_model_; }

 private:
  // The (row, column) of each M0 entry in parameters(), 0-based: (i, i) for the diagonal
  // layout, else (i, j) for i <= j row by row.
  std::vector<std::pair<int, int>> inertiaEntries() const;

  Matrix mass_;
  // Parameter layout of M0: diagonal entries only (M0 diagonal at construction) or the
  // upper triangle.
  bool diagonal_parameters_;
  Eigen::LLT<Matrix> mass_factor_;
  std::unique_ptr<DynamicsModel> bias_model_;
};

}  // namespace safetwist::model
