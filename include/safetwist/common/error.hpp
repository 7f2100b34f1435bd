#pragma once
/// \file
/// Configure-time errors. Constructors and loaders validate everything and throw
/// `ConfigError` with what was expected, what was found and, where useful, a hint, in the
/// style "alpha: expected 3 values (one per joint), got 2". Real-time code never throws.

#include <stdexcept>
#include <string>

namespace safetwist {

class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The one size check of the library, the bindings and the CLI: throws
/// ConfigError("<what>: expected <expected> values, got <got>"), or with `each`
/// "<what>: expected <expected> values (<each>), got <got>" (e.g. "one per joint"), unless
/// got == expected.
void checkSize(const std::string& what, long got, long expected, const char* each = nullptr);

/// A number as it reads in messages: the shortest text that reads back as the same double
/// ("0.25", "1e-09", "1.0000000001"); "nan", "inf", "-inf".
std::string formatNumber(double value);

/// Throws ConfigError("<what>: expected a finite factor > 0, got <k>") unless k is finite
/// and positive.
void requirePositiveFactor(const std::string& what, double k);

}  // namespace safetwist
