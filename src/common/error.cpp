#include "safetwist/common/error.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace safetwist {

void checkSize(const std::string& what, long got, long expected, const char* each) {
  if (got != expected) {
    throw ConfigError(what + ": expected " + std::to_string(expected) + " values" +
                      (each ? std::string(" (") + each + ")" : std::string()) + ", got " +
                      std::to_string(got));
  }
}

std::string formatNumber(double value) {
  // Shortest round-trip form: 1.0000000001 must not read "1" in "expected a whole number,
  // got 1". NaN and infinities as the stream writes them.
  if (!std::isfinite(value)) {
    std::ostringstream out;
    out << value;
    return out.str();
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

void requirePositiveFactor(const std::string& what, double k) {
  if (!std::isfinite(k) || k <= 0.0) {
    throw ConfigError(what + ": expected a finite factor > 0, got " + formatNumber(k));
  }
}

}  // namespace safetwist
