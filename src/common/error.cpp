#include "safetwist/common/error.hpp"

#include <cmath>
#include <sstream>

namespace safetwist {

void checkSize(const std::string& what, long got, long expected) {
  if (got != expected) {
    throw ConfigError(what + ": expected " + std::to_string(expected) + " values, got " +
                      std::to_string(got));
  }
}

std::string formatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void requirePositiveFactor(const std::string& what, double k) {
  if (!std::isfinite(k) || k <= 0.0) {
    throw ConfigError(what + ": expected a finite factor > 0, got " + formatNumber(k));
  }
}

}  // namespace safetwist
