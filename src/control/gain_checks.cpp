#include "safetwist/control/gain_checks.hpp"

#include "safetwist/common/error.hpp"
#include "safetwist/common/parameters.hpp"

namespace safetwist::control {

void requireJointCount(const std::string& what, int dof) {
  if (dof < 1 || dof > kMaxJoints) {
    throw ConfigError(what + ": expected 1 to " + std::to_string(kMaxJoints) + " joints, got " +
                      std::to_string(dof));
  }
}

void requireJointGainsAtLeast(const std::string& key, const Vector& values, double min,
                              const std::string& min_key) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!(values[i] >= min)) {
      throw ParameterError(key, static_cast<int>(i + 1),
                           "expected >= " + min_key + " = " + formatNumber(min) + ", got " +
                               formatNumber(values[i]));
    }
  }
}

}  // namespace safetwist::control
