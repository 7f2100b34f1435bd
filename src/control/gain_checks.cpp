#include "safetwist/control/gain_checks.hpp"

#include <cmath>

#include "safetwist/common/error.hpp"

namespace safetwist::control {

void requireGain(const std::string& key, double value, GainBound bound) {
  if (!std::isfinite(value)) {
    throw ConfigError(key + ": expected a finite number, got " + formatNumber(value));
  }
  if (bound == GainBound::kPositive && !(value > 0.0)) {
    throw ConfigError(key + ": expected > 0, got " + formatNumber(value));
  }
  if (bound == GainBound::kNonNegative && !(value >= 0.0)) {
    throw ConfigError(key + ": expected >= 0, got " + formatNumber(value));
  }
}

void requireJointCount(const std::string& what, int dof) {
  if (dof < 1 || dof > kMaxJoints) {
    throw ConfigError(what + ": expected 1 to " + std::to_string(kMaxJoints) + " joints, got " +
                      std::to_string(dof));
  }
}

void requireJointGains(const std::string& key, const Vector& values, int n, GainBound bound) {
  checkSize(key + " (one per joint)", values.size(), n);
  for (int i = 0; i < n; ++i)
    requireGain(key + "[" + std::to_string(i + 1) + "]", values[i], bound);
}

void requireJointGainsAtLeast(const std::string& key, const Vector& values, double min,
                              const std::string& min_key) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!(values[i] >= min)) {
      throw ConfigError(key + "[" + std::to_string(i + 1) + "]: expected >= " + min_key + " = " +
                        formatNumber(min) + ", got " + formatNumber(values[i]));
    }
  }
}

}  // namespace safetwist::control
