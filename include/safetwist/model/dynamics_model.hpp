#pragma once
/// \file
/// The one small interface every Euler-Lagrange model implements (method.md section 1):
///
///     M(q) q'' + C(q,q') q' + G(q) + F(q') = tau
///
/// n = dof(). q, v = q', a = q'' and tau are n-vectors; M is n x n.
/// The same interface serves as the plant the simulator integrates and as the model
/// (M^, C^, G^, F^) the controller uses; the two may be different objects.
///
/// Real-time status: every method but clone() is allocation-free and noexcept once the
/// model is constructed. A model owns a small workspace, so one instance must not be used
/// from two threads at once: clone() one per thread.

#include <memory>
#include <string>

#include <Eigen/Cholesky>

#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"

namespace safetwist::model {

class DynamicsModel {
 public:
  explicit DynamicsModel(int dof);
  virtual ~DynamicsModel() = default;

  /// Number of joints n.
  int dof() const noexcept { return dof_; }

  /// A short name of the model kind ("planar3r_lumped", "planar_arm", ...).
  virtual std::string name() const = 0;

  /// tau = M(q) a + C(q,v) v + G(q) + F(v). Inputs n, output n. Real-time safe.
  virtual void inverseDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                               VectorRef tau) noexcept = 0;

  /// M(q), n x n, symmetric positive definite. Real-time safe.
  virtual void massMatrix(ConstVectorRef q, MatrixRef mass) noexcept = 0;

  /// bias = C(q,v) v + G(q) + F(v) = inverseDynamics(q, v, 0). Real-time safe.
  virtual void bias(ConstVectorRef q, ConstVectorRef v, VectorRef bias) noexcept = 0;

  /// a = M(q)^-1 (tau - bias(q, v)). Returns kSingularMatrix (and a = 0) when M is not
  /// positive definite. Real-time safe (uses the model's preallocated workspace).
  virtual Status forwardDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau,
                                 VectorRef a) noexcept;

  /// A deep copy with its own workspace (for use on another thread). Allocates.
  virtual std::unique_ptr<DynamicsModel> clone() const = 0;

 protected:
  DynamicsModel(const DynamicsModel& other);
  DynamicsModel& operator=(const DynamicsModel&) = delete;

 private:
  int dof_;
  // Workspace of the default forwardDynamics, sized once at construction.
  Matrix mass_workspace_;
  Vector bias_workspace_;
  Eigen::LLT<Matrix> mass_factor_;
};

}  // namespace safetwist::model
