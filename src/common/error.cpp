#include "safetwist/common/error.hpp"

namespace safetwist {

void checkSize(const std::string& what, long got, long expected) {
  if (got != expected) {
    throw ConfigError(what + ": expected " + std::to_string(expected) + " values, got " +
                      std::to_string(got));
  }
}

}  // namespace safetwist
