#include "safetwist/common/parameters.hpp"

#include <algorithm>
#include <cmath>

namespace safetwist {
namespace {

std::string withIndex(const std::string& key, int index) {
  return index > 0 ? key + "[" + std::to_string(index) + "]" : key;
}

std::string joinWords(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

}  // namespace

std::string markdownCell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

namespace {

std::string listText(const Vector& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + formatNumber(v[i]);
  return out + "]";
}

/// The count a list value must have for n joints, or -1 when any count up to spec.size is fine.
long expectedCount(const ParameterSpec& spec, int n) {
  switch (spec.shape) {
    case ParameterShape::kPerJoint:
    case ParameterShape::kJointList:
      return n;
    case ParameterShape::kFixedList:
      return spec.size;
    case ParameterShape::kList:
      return -1;
    default:
      return 1;
  }
}

}  // namespace

ParameterError::ParameterError(std::string key, int index, std::string message, std::string hint)
    : ConfigError(withIndex(key, index) + ": " + message +
                  (hint.empty() ? std::string() : " (hint: " + hint + ")")),
      key_(std::move(key)),
      index_(index),
      message_(std::move(message)),
      hint_(std::move(hint)) {}

const char* toString(ParameterShape shape) noexcept {
  switch (shape) {
    case ParameterShape::kScalar:
      return "scalar";
    case ParameterShape::kPerJoint:
      return "per_joint";
    case ParameterShape::kJointList:
      return "joint_list";
    case ParameterShape::kFixedList:
      return "fixed_list";
    case ParameterShape::kList:
      return "list";
    case ParameterShape::kWholeNumber:
      return "whole_number";
    case ParameterShape::kChoice:
      return "choice";
    case ParameterShape::kText:
      return "text";
  }
  return "";
}

const char* toString(ParameterPresence presence) noexcept {
  switch (presence) {
    case ParameterPresence::kRequired:
      return "required";
    case ParameterPresence::kDefault:
      return "default";
    case ParameterPresence::kOptional:
      return "optional";
  }
  return "";
}

/// A bound as a message prints it: a whole number in full (1000000, not 1e+06).
static std::string boundText(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  return formatNumber(v);
}

bool ParameterRange::contains(double v) const noexcept {
  if (std::isnan(v)) return false;
  const bool above = min_open ? v > min : v >= min;
  const bool below = max_open ? v < max : v <= max;
  return above && below;
}

std::string ParameterRange::describe() const {
  const bool low = std::isfinite(min), high = std::isfinite(max);
  if (low && !high) return (min_open ? "> " : ">= ") + boundText(min);
  if (!low && high) return (max_open ? "< " : "<= ") + boundText(max);
  if (low && high) {
    return std::string("in ") + (min_open ? "(" : "[") + boundText(min) + ", " + boundText(max) +
           (max_open ? ")" : "]");
  }
  return "";
}

std::string ParameterSpec::describeShape() const {
  switch (shape) {
    case ParameterShape::kScalar:
      return "a number";
    case ParameterShape::kPerJoint:
      return "n values or one number";
    case ParameterShape::kJointList:
      return "n values";
    case ParameterShape::kFixedList:
      return std::to_string(size) + " values";
    case ParameterShape::kList:
      return "1 to " + std::to_string(size) + " values";
    case ParameterShape::kWholeNumber:
      return "a whole number";
    case ParameterShape::kChoice:
      return "one of " + joinWords(choices);
    case ParameterShape::kText:
      return "a word";
  }
  return "";
}

std::string ParameterSpec::describeDefault() const {
  if (presence != ParameterPresence::kDefault) return "";
  if (!isNumeric()) return default_word;
  if (shape == ParameterShape::kFixedList) return listText(default_list);
  return formatNumber(default_number);
}

std::string ParameterSpec::describeValue() const {
  std::string value = describeShape();
  if (const std::string bound = range.describe(); !bound.empty() && isNumeric()) {
    value += ", " + bound;
  }
  if (!unit.empty()) value += " [" + unit + "]";
  return value;
}

void ParameterValues::set(const std::string& key, ParameterValue value) {
  for (auto& [k, v] : entries_) {
    if (k == key) {
      v = std::move(value);
      return;
    }
  }
  entries_.emplace_back(key, std::move(value));
}

bool ParameterValues::contains(const std::string& key) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const auto& e) { return e.first == key; });
}

bool ParameterValues::has(const std::string& key) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const auto& e) { return e.first == key && e.second.present; });
}

const ParameterValue& ParameterValues::at(const std::string& key) const {
  for (const auto& [k, v] : entries_) {
    if (k == key) return v;
  }
  throw ConfigError(key + ": no such parameter was set");
}

double ParameterValues::number(const std::string& key) const {
  const ParameterValue& v = at(key);
  if (!v.present || v.numbers.size() < 1) throw ConfigError(key + ": has no number");
  return v.numbers[0];
}

const Vector& ParameterValues::vector(const std::string& key) const { return at(key).numbers; }

const std::string& ParameterValues::word(const std::string& key) const { return at(key).word; }

ParameterSchema::ParameterSchema(std::vector<ParameterSpec> specs) : specs_(std::move(specs)) {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (specs_[i].key == specs_[j].key) {
        throw ConfigError("parameter schema: key '" + specs_[i].key + "' is declared twice");
      }
    }
  }
}

const ParameterSpec* ParameterSchema::find(const std::string& key) const {
  for (const ParameterSpec& s : specs_) {
    if (s.key == key) return &s;
  }
  return nullptr;
}

std::vector<std::string> ParameterSchema::keys() const {
  std::vector<std::string> out;
  out.reserve(specs_.size());
  for (const ParameterSpec& s : specs_) out.push_back(s.key);
  return out;
}

std::string dottedKey(const std::string& section, const std::string& key) {
  return section.empty() ? key : section + "." + key;
}

ParameterValues ParameterSchema::complete(const ParameterValues& given, int n,
                                          const std::string& section) const {
  for (const auto& [key, _] : given.entries()) {
    if (!find(key)) {
      throw ParameterError(dottedKey(section, key), 0, "unknown key",
                           keys().empty() ? "this entry takes no parameters"
                                          : "known keys here: " + joinWords(keys()));
    }
  }
  ParameterValues out;
  for (const ParameterSpec& spec : specs_) {
    const std::string key = dottedKey(section, spec.key);
    if (given.contains(spec.key) && given.at(spec.key).present) {
      ParameterValue v = given.at(spec.key);
      if (spec.shape == ParameterShape::kPerJoint && v.numbers.size() == 1 && n != 1) {
        v.numbers = Vector::Constant(n, v.numbers[0]);
      }
      out.set(spec.key, std::move(v));
      continue;
    }
    switch (spec.presence) {
      case ParameterPresence::kRequired:
        throw ParameterError(key, 0, "required key is missing");
      case ParameterPresence::kOptional:
        out.setAbsent(spec.key);
        break;
      case ParameterPresence::kDefault:
        if (!spec.isNumeric()) {
          out.setWord(spec.key, spec.default_word);
        } else if (spec.shape == ParameterShape::kFixedList) {
          out.setVector(spec.key, spec.default_list);
        } else {
          const long count = expectedCount(spec, n);
          out.setVector(spec.key, Vector::Constant(count < 1 ? 1 : count, spec.default_number));
        }
        break;
    }
  }
  validate(out, n, section);
  return out;
}

void ParameterSchema::validate(const ParameterValues& values, int n,
                               const std::string& section) const {
  for (const ParameterSpec& spec : specs_) {
    const std::string key = dottedKey(section, spec.key);
    if (!values.contains(spec.key)) throw ParameterError(key, 0, "required key is missing");
    const ParameterValue& v = values.at(spec.key);
    if (!v.present) {
      if (spec.presence == ParameterPresence::kOptional) continue;
      throw ParameterError(key, 0, "required key is missing");
    }
    if (spec.shape == ParameterShape::kChoice) {
      if (std::find(spec.choices.begin(), spec.choices.end(), v.word) == spec.choices.end()) {
        throw ParameterError(
            key, 0, "expected one of " + joinWords(spec.choices) + ", got '" + v.word + "'");
      }
      continue;
    }
    if (spec.shape == ParameterShape::kText) {
      if (v.word.empty()) throw ParameterError(key, 0, "expected a word, got nothing");
      continue;
    }
    const long count = expectedCount(spec, n);
    const long got = static_cast<long>(v.numbers.size());
    if (count >= 0 && got != count) {
      const std::string what =
          spec.shape == ParameterShape::kPerJoint || spec.shape == ParameterShape::kJointList
              ? " (one per joint)"
              : "";
      throw ParameterError(
          key, 0,
          "expected " + std::to_string(count) + " values" + what + ", got " + std::to_string(got));
    }
    if (count < 0 && (got < 1 || got > spec.size)) {
      throw ParameterError(
          key, 0,
          "expected 1 to " + std::to_string(spec.size) + " values, got " + std::to_string(got));
    }
    const bool list = spec.isList();
    for (long i = 0; i < got; ++i) {
      const double x = v.numbers[i];
      const int index = list ? static_cast<int>(i + 1) : 0;
      if (!std::isfinite(x)) {
        throw ParameterError(key, index, "expected a finite number, got " + formatNumber(x));
      }
      if (spec.shape == ParameterShape::kWholeNumber && x != std::floor(x)) {
        throw ParameterError(key, index, "expected a whole number, got " + formatNumber(x));
      }
      if (!spec.range.contains(x)) {
        throw ParameterError(key, index,
                             "expected " + spec.range.describe() + ", got " + formatNumber(x),
                             spec.hint);
      }
    }
  }
}

ParameterValues ParameterSchema::example(int n, const std::string& section) const {
  ParameterValues given;
  for (const ParameterSpec& spec : specs_) {
    if (spec.presence != ParameterPresence::kRequired) continue;
    if (spec.shape == ParameterShape::kChoice) {
      given.setWord(spec.key, spec.choices.empty() ? std::string() : spec.choices.front());
    } else if (spec.shape == ParameterShape::kText) {
      given.setWord(spec.key, "example");
    } else {
      double x = 1.0;
      if (!spec.range.contains(x)) {
        x = std::isfinite(spec.range.min) ? spec.range.min + 1.0 : spec.range.max - 1.0;
      }
      const long count = expectedCount(spec, n);
      given.setVector(spec.key, Vector::Constant(count < 1 ? 1 : count, x));
    }
  }
  return complete(given, n, section);
}

std::string ParameterSchema::markdownTable() const {
  if (specs_.empty()) return "This entry takes no parameters.\n";
  std::string out = "| key | value | default | meaning |\n|---|---|---|---|\n";
  for (const ParameterSpec& s : specs_) {
    const std::string value = s.describeValue();
    std::string fallback;
    switch (s.presence) {
      case ParameterPresence::kRequired:
        fallback = "required";
        break;
      case ParameterPresence::kOptional:
        fallback = "absent";
        break;
      case ParameterPresence::kDefault:
        fallback = s.describeDefault();
        break;
    }
    out += "| `" + s.key + "` | " + markdownCell(value) + " | " + markdownCell(fallback) + " | " +
           markdownCell(s.text) + " |\n";
  }
  return out;
}

}  // namespace safetwist
