#pragma once
/// \file
/// Shortest round-trip formatting of doubles for CSV and JSON output.

#include <charconv>
#include <string>

namespace safetwist::sim {

/// Appends the shortest decimal text that reads back as exactly `value`
/// ("nan", "inf", "-inf" for non-finite values).
inline void appendShortestDouble(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

}  // namespace safetwist::sim
