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
/// Real-time status: every method but clone() and the parameter interface
/// (parameterNames(), parameters(), withParameters()) is allocation-free and noexcept once
/// the model is constructed. A model owns a small workspace, so one instance must not be
/// used from two threads at once: clone() one per thread.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"

namespace safetwist::model {

class DynamicsModel {
 public:
  explicit DynamicsModel(int dof);
  virtual ~DynamicsModel() = default;
  DynamicsModel& operator=(const DynamicsModel&) = delete;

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
  /// positive definite; otherwise, if a is not finite, kNonFiniteInput when q, v or tau has
  /// a non-finite entry and kNonFiniteOutput when they are all finite (a overflowed), with a
  /// as computed (the simulator then sees the non-finite state after its step). Real-time
  /// safe (uses the model's preallocated workspace).
  virtual Status forwardDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau,
                                 VectorRef a) noexcept;

  /// A deep copy with its own workspace (for use on another thread). Allocates.
  virtual std::unique_ptr<DynamicsModel> clone() const = 0;

  // ---- Physical parameters (for model mismatch). Not real-time: these allocate and
  // withParameters() throws. ------------------------------------------------------------

  /// Names of the model's physical parameters, P of them, in the order of parameters().
  /// Unique, made of lowercase letters, digits, '_' and '.' only, with 1-based indices
  /// ("theta_4", "mass_2", "bias.theta_1"), so that they serve as CSV column names and
  /// scenario keys. Default: none (P = 0).
  virtual std::vector<std::string> parameterNames() const;

  /// The current values of those parameters, a P-vector in parameterNames() order.
  /// Default: empty.
  virtual Vector parameters() const;

  /// A new model of the same kind with parameters p (a P-vector, parameterNames() order)
  /// and everything else unchanged, so withParameters(parameters()) behaves bit-identically
  /// to this model. Throws ConfigError on a wrong size ("<name>: expected P parameters
  /// (names...), got M") or on a value that makes the model invalid, naming the parameter
  /// ("planar_arm.mass_2: expected a finite value > 0, got -0.1"). Default: clone() when p
  /// is empty, else ConfigError.
  virtual std::unique_ptr<DynamicsModel> withParameters(ConstVectorRef p) const;

  /// What a single parameter value must satisfy besides being finite (for implementations
  /// of withParameters()).
  enum class ParameterBound { kAny, kPositive, kNonNegative };

 protected:
  /// Throws ConfigError("<name()>: expected P parameters (a, b, ...), got M") unless
  /// p.size() == parameterNames().size().
  void checkParameterCount(ConstVectorRef p) const;

  /// Throws ConfigError("<name()>.<parameter>: expected a finite value > 0, got <value>")
  /// (or ">= 0", or just "a finite value") unless value is finite and within bound.
  void checkParameterValue(const std::string& parameter, double value, ParameterBound bound) const;

  DynamicsModel(const DynamicsModel& other);

  /// The status forwardDynamics() returns for a computed a (the rule above, without the
  /// singular case): kOk if a is finite, else kNonFiniteInput or kNonFiniteOutput.
  static Status accelerationStatus(ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau,
                                   ConstVectorRef a) noexcept;

 private:
  int dof_;
  // Workspace of the default forwardDynamics, sized once at construction.
  Matrix mass_workspace_;
  Vector bias_workspace_;
  Eigen::LLT<Matrix> mass_factor_;
};

}  // namespace safetwist::model
