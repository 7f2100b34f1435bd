#pragma once
/// \file
/// Configure-time checks of controller gains beyond each schema's own bounds (those are in
/// the gains structs' StructSchema, common/parameters.hpp). Each throws ParameterError naming
/// the scenario key, e.g. "controller.gamma0[2]: expected >= gamma_min = 0.5, got 0" (joints
/// are numbered from 1). Not real-time.

#include <string>

#include "safetwist/common/types.hpp"

namespace safetwist::control {

/// The most joints a gain set may be made for (by defaults()): more is a typo, not a robot,
/// and would allocate without bound.
inline constexpr int kMaxJoints = 1000;

/// 1 <= dof <= kMaxJoints, else ConfigError "<what>: expected 1 to 1000 joints, got <dof>".
void requireJointCount(const std::string& what, int dof);

/// Each of the entries of values (already checked finite) is >= min, where min is the gain
/// named min_key: ParameterError(key, i, "expected >= <min_key> = <min>, got <value>").
void requireJointGainsAtLeast(const std::string& key, const Vector& values, double min,
                              const std::string& min_key);

}  // namespace safetwist::control
