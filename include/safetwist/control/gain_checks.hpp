#pragma once
/// \file
/// Configure-time validation of controller gains, shared by every tracking law. Each check
/// throws ConfigError naming the scenario key, in the style
/// "controller.k[2]: expected > 0, got -1" (joints are numbered from 1). Not real-time.

#include <string>

#include "safetwist/common/types.hpp"

namespace safetwist::control {

/// What a gain must satisfy besides being finite.
enum class GainBound {
  kAny,          ///< any finite number
  kPositive,     ///< > 0
  kNonNegative,  ///< >= 0
};

/// value finite and within bound; key is the full key, e.g. "controller.kappa".
void requireGain(const std::string& key, double value, GainBound bound);

/// The most joints a gain set may be made for (by paper(), suggested()): more is a typo,
/// not a robot, and would allocate without bound.
inline constexpr int kMaxJoints = 1000;

/// 1 <= dof <= kMaxJoints, else ConfigError "<what>: expected 1 to 1000 joints, got <dof>".
void requireJointCount(const std::string& what, int dof);

/// values has n entries ("<key> (one per joint): expected n values, got m"), each finite and
/// within bound ("<key>[i]: ...").
void requireJointGains(const std::string& key, const Vector& values, int n, GainBound bound);

/// Each of the n entries of values (already checked finite) is >= min, where min is the
/// gain named min_key: "<key>[i]: expected >= <min_key> = <min>, got <value>".
void requireJointGainsAtLeast(const std::string& key, const Vector& values, double min,
                              const std::string& min_key);

}  // namespace safetwist::control
