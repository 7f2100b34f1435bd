#pragma once
/// \file
/// Status codes returned by every real-time step (controller, safety layer, simulator).
/// Real-time code never throws; it returns one of these and leaves its outputs defined.

#include <string_view>

namespace safetwist {

enum class Status {
  kOk = 0,
  kNonFiniteInput,   ///< an input (state, reference, torque) held NaN or Inf
  kNonFiniteOutput,  ///< a computed value was not finite; a safe output was substituted
  kSingularMatrix,   ///< a mass matrix was not positive definite
  kInfeasible,       ///< a constraint set has no feasible point
  kIterationLimit,   ///< an iterative solver stopped before converging
  kSizeMismatch,     ///< a vector had the wrong number of entries
  kInvalidPeriod,    ///< the step's period dt was not finite, <= 0 or above the maximum
  kNonFiniteState,   ///< the state update would not be finite; the old state was kept
  kEngineError,      ///< the physics engine (MuJoCo) reported an internal error
};

/// A short lowercase name for logs and messages ("ok", "non_finite_input", ...).
constexpr std::string_view toString(Status s) noexcept {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kNonFiniteInput:
      return "non_finite_input";
    case Status::kNonFiniteOutput:
      return "non_finite_output";
    case Status::kSingularMatrix:
      return "singular_matrix";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kIterationLimit:
      return "iteration_limit";
    case Status::kSizeMismatch:
      return "size_mismatch";
    case Status::kInvalidPeriod:
      return "invalid_period";
    case Status::kNonFiniteState:
      return "non_finite_state";
    case Status::kEngineError:
      return "engine_error";
  }
  return "unknown";
}

}  // namespace safetwist
