#pragma once
/// \file
/// Vector and matrix aliases shared by every part of safetwist.
///
/// Inputs are passed as `ConstVectorRef` (binds to any Eigen vector expression with a
/// contiguous layout without copying) and outputs as `VectorRef`, so that the real-time
/// paths never allocate: the caller owns every buffer and sizes it once.

#include <Eigen/Core>

namespace safetwist {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using ConstVectorRef = const Eigen::Ref<const Eigen::VectorXd>&;
using VectorRef = Eigen::Ref<Eigen::VectorXd>;
using ConstMatrixRef = const Eigen::Ref<const Eigen::MatrixXd>&;
using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;

/// sgn with sgn(0) = 0 (method.md section 4).
inline double sgn(double x) noexcept { return (x > 0.0) - (x < 0.0); }

}  // namespace safetwist
