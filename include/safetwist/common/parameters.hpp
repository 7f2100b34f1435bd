#pragma once
/// \file
/// Parameter schemas: every setting of a registered tracking law, safety stage, model or
/// trajectory is declared once, as a ParameterSpec (key, shape, default, bound, unit, one line
/// of text). The schema drives validation, the defaults, the scenario loader's messages,
/// summary.json and the documentation tables (registry.hpp).
///
/// A StructSchema<T> binds each spec to a member of a settings struct (the gains of a law, the
/// settings of a stage), so that the struct, the scenario keys and the checks cannot drift:
/// build() fills a struct from ParameterValues, values() reads one back, check() validates a
/// struct as the constructor of its class receives it.
///
/// Errors are ParameterError: the key, the 1-based index of the entry (0: the whole value)
/// and the message, so that a loader can place them at the key's line and column.
/// Not real-time: everything here allocates and may throw.

#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "safetwist/common/error.hpp"
#include "safetwist/common/types.hpp"

namespace safetwist {

/// A ConfigError that knows which setting it is about. what() reads
/// "<key>[<index>]: <message> (hint: <hint>)" (no index when index() is 0, no hint when empty).
class ParameterError : public ConfigError {
 public:
  ParameterError(std::string key, int index, std::string message, std::string hint = "");
  /// The dotted key as the thrower names it, e.g. "controller.alpha" or "alpha".
  const std::string& key() const noexcept { return key_; }
  /// 1-based entry of a list value; 0 for the value as a whole.
  int index() const noexcept { return index_; }
  const std::string& message() const noexcept { return message_; }
  const std::string& hint() const noexcept { return hint_; }

 private:
  std::string key_;
  int index_;
  std::string message_;
  std::string hint_;
};

/// How a parameter's value is written.
enum class ParameterShape {
  kScalar,       ///< one number
  kPerJoint,     ///< n numbers, or one number standing for all n joints
  kJointList,    ///< exactly n numbers (no broadcast)
  kFixedList,    ///< exactly ParameterSpec::size numbers
  kList,         ///< 1 to ParameterSpec::size numbers (its length may define n)
  kWholeNumber,  ///< one whole number
  kChoice,       ///< one word of ParameterSpec::choices
  kText,         ///< one word (e.g. a file name)
};

/// Whether a parameter may be omitted.
enum class ParameterPresence {
  kRequired,  ///< must be given
  kDefault,   ///< omitted: the default
  kOptional,  ///< omitted: absent (e.g. no limit); summary.json shows null
};

/// "scalar", "per_joint", "joint_list", "fixed_list", "list", "whole_number", "choice",
/// "text": the shape's name in `safetwist schema --format json` and in Python.
const char* toString(ParameterShape shape) noexcept;
/// "required", "default", "optional".
const char* toString(ParameterPresence presence) noexcept;

/// The closed or open interval a number (every entry of a list) must lie in.
struct ParameterRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  ///< true: > min; false: >= min
  bool max_open = false;

  static ParameterRange any() { return {}; }
  static ParameterRange positive() {
    return {0.0, std::numeric_limits<double>::infinity(), true, false};
  }
  static ParameterRange nonNegative() {
    return {0.0, std::numeric_limits<double>::infinity(), false, false};
  }
  static ParameterRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  static ParameterRange leftOpen(double lo, double hi) { return {lo, hi, true, false}; }
  bool contains(double v) const noexcept;
  /// "> 0", ">= 0", "in [0, 1000000]", "in (0, 1]", "" for any.
  std::string describe() const;
};

/// One setting: declared once, in the spec list of its entry (written with designated
/// initializers: `{.key = "c", .shape = ParameterShape::kPerJoint, ...}`).
struct ParameterSpec {
  std::string key;
  ParameterShape shape = ParameterShape::kScalar;
  ParameterPresence presence = ParameterPresence::kRequired;
  double default_number = 0.0;            ///< kDefault numbers (a per-joint default is broadcast)
  Vector default_list = {};               ///< kDefault kFixedList
  std::string default_word = {};          ///< kDefault kChoice / kText
  ParameterRange range = {};              ///< every number's bound
  std::vector<std::string> choices = {};  ///< kChoice
  int size = 0;                           ///< kFixedList: the count; kList: the most
  std::string unit = {};                  ///< e.g. "1/s", "rad/s^2"; "" for none
  std::string text = {};                  ///< one line for the documentation (Markdown)
  std::string hint = {};  ///< shown with a bound violation, e.g. "omit the key for no limit"

  bool isNumeric() const noexcept {
    return shape != ParameterShape::kChoice && shape != ParameterShape::kText;
  }
  bool isList() const noexcept {
    return shape == ParameterShape::kPerJoint || shape == ParameterShape::kJointList ||
           shape == ParameterShape::kFixedList || shape == ParameterShape::kList;
  }
  /// "n values or one number", "6 values", "a whole number", "one of torque, acceleration", ...
  std::string describeShape() const;
  /// The default as the documentation prints it ("50", "[0, 0]", "torque"), "" if none.
  std::string describeDefault() const;
  /// The shape, the bound and the unit, as the documentation table's value column prints
  /// them: "n values or one number, > 0 [1/s]".
  std::string describeValue() const;
};

/// One parameter's value: its numbers (one entry for a scalar, n for a per-joint value) or
/// its word; present false when an optional parameter is absent.
struct ParameterValue {
  Vector numbers = {};
  std::string word = {};
  bool present = false;
};

/// The values of one entry's parameters, by key, in the schema's order.
class ParameterValues {
 public:
  ParameterValues() = default;
  /// Sets (or replaces) a value; keeps the first insertion's position.
  void set(const std::string& key, ParameterValue value);
  void setNumber(const std::string& key, double v) { set(key, {Vector::Constant(1, v), {}, true}); }
  void setVector(const std::string& key, Vector v) { set(key, {std::move(v), {}, true}); }
  void setWord(const std::string& key, std::string w) { set(key, {{}, std::move(w), true}); }
  void setAbsent(const std::string& key) { set(key, {}); }
  /// Whether the key has a value (present, not absent).
  bool has(const std::string& key) const;
  /// Whether the key was set at all (present or absent).
  bool contains(const std::string& key) const;
  /// The value of `key`; throws ConfigError if it was never set (a programming error).
  const ParameterValue& at(const std::string& key) const;
  double number(const std::string& key) const;
  const Vector& vector(const std::string& key) const;
  const std::string& word(const std::string& key) const;
  const std::vector<std::pair<std::string, ParameterValue>>& entries() const noexcept {
    return entries_;
  }

 private:
  std::vector<std::pair<std::string, ParameterValue>> entries_;
};

/// The parameters of one registered entry, in documentation order.
class ParameterSchema {
 public:
  ParameterSchema() = default;
  explicit ParameterSchema(std::vector<ParameterSpec> specs);

  const std::vector<ParameterSpec>& specs() const noexcept { return specs_; }
  /// The spec of `key`, or null.
  const ParameterSpec* find(const std::string& key) const;
  std::vector<std::string> keys() const;

  /// `given` completed for n joints: every default filled in (per-joint defaults broadcast
  /// to n), every optional parameter absent unless given, a per-joint value of one entry
  /// broadcast; then validated (validate()). Throws ParameterError naming `section.key`
  /// (section may be empty) for a missing required key, an unknown key, a wrong size or type,
  /// or a number out of bounds.
  ParameterValues complete(const ParameterValues& given, int n, const std::string& section) const;
  /// Checks complete values: sizes, words and bounds. Throws ParameterError.
  void validate(const ParameterValues& values, int n, const std::string& section) const;
  /// complete() of nothing: the defaults; throws ParameterError if a key is required.
  ParameterValues defaults(int n, const std::string& section = "") const {
    return complete({}, n, section);
  }

  /// defaults(), with every required number at a representative value within its bound (1
  /// where allowed, else the bound + 1), a required choice at its first word and a required
  /// word "example": valid values for tests and documentation examples.
  ParameterValues example(int n, const std::string& section = "") const;

  /// The documentation table: | key | default | meaning |, one row per parameter.
  std::string markdownTable() const;

 private:
  std::vector<ParameterSpec> specs_;
};

/// Text for a cell of a Markdown table: every '|' escaped.
std::string markdownCell(const std::string& text);

/// "section.key", or "key" when section is empty.
std::string dottedKey(const std::string& section, const std::string& key);

/// A schema bound to the members of a settings struct T. Each spec is declared with the
/// member it fills; build() and values() convert, check() validates a struct.
template <class T>
class StructSchema {
 public:
  StructSchema& number(double T::*member, ParameterSpec spec) {
    bind(
        std::move(spec), [member](T& t, const ParameterValue& v) { t.*member = v.numbers[0]; },
        [member](const T& t, int) {
          return ParameterValue{Vector::Constant(1, t.*member), {}, true};
        });
    return *this;
  }
  StructSchema& wholeNumber(int T::*member, ParameterSpec spec) {
    bind(
        std::move(spec),
        [member](T& t, const ParameterValue& v) { t.*member = static_cast<int>(v.numbers[0]); },
        [member](const T& t, int) {
          return ParameterValue{Vector::Constant(1, static_cast<double>(t.*member)), {}, true};
        });
    return *this;
  }
  StructSchema& optionalNumber(std::optional<double> T::*member, ParameterSpec spec) {
    bind(
        std::move(spec),
        [member](T& t, const ParameterValue& v) {
          t.*member = v.present ? std::optional<double>(v.numbers[0]) : std::nullopt;
        },
        [member](const T& t, int) {
          return (t.*member) ? ParameterValue{Vector::Constant(1, *(t.*member)), {}, true}
                             : ParameterValue{};
        });
    return *this;
  }
  /// A list member; an optional list is absent when empty.
  StructSchema& list(Vector T::*member, ParameterSpec spec) {
    const bool optional = spec.presence == ParameterPresence::kOptional;
    bind(
        std::move(spec),
        [member](T& t, const ParameterValue& v) { t.*member = v.present ? v.numbers : Vector(); },
        [member, optional](const T& t, int) {
          if (optional && (t.*member).size() == 0) return ParameterValue{};
          return ParameterValue{t.*member, {}, true};
        });
    return *this;
  }
  /// A word member mapped to an enum by the spec's choices (same order as `values`).
  template <class E>
  StructSchema& choice(E T::*member, ParameterSpec spec, std::vector<E> values) {
    std::vector<std::string> words = spec.choices;
    bind(
        std::move(spec),
        [member, words, values](T& t, const ParameterValue& v) {
          for (std::size_t i = 0; i < words.size(); ++i) {
            if (words[i] == v.word) t.*member = values[i];
          }
        },
        [member, words, values](const T& t, int) {
          for (std::size_t i = 0; i < words.size(); ++i) {
            if (values[i] == t.*member) return ParameterValue{{}, words[i], true};
          }
          return ParameterValue{};
        });
    return *this;
  }
  StructSchema& text(std::string T::*member, ParameterSpec spec) {
    bind(
        std::move(spec), [member](T& t, const ParameterValue& v) { t.*member = v.word; },
        [member](const T& t, int) {
          return ParameterValue{{}, t.*member, true};
        });
    return *this;
  }

  const ParameterSchema& schema() const {
    if (!schema_) schema_.emplace(specs_);
    return *schema_;
  }
  /// The struct from complete, valid values (ParameterSchema::complete()); members without a
  /// spec keep their value in `base`.
  T build(const ParameterValues& values, T base = T{}) const {
    for (std::size_t i = 0; i < specs_.size(); ++i) setters_[i](base, values.at(specs_[i].key));
    return base;
  }
  /// The struct's values, for n joints (a per-joint member of one entry is broadcast).
  ParameterValues values(const T& t, int n) const {
    ParameterValues out;
    for (std::size_t i = 0; i < specs_.size(); ++i) {
      ParameterValue v = getters_[i](t, n);
      const ParameterSpec& spec = specs_[i];
      // An empty list member with a default means the default (e.g. no boundary layer).
      if (v.present && spec.isList() && v.numbers.size() == 0 &&
          spec.presence == ParameterPresence::kDefault) {
        v.numbers = spec.shape == ParameterShape::kFixedList
                        ? spec.default_list
                        : Vector::Constant(1, spec.default_number);
      }
      if (v.present && spec.shape == ParameterShape::kPerJoint && v.numbers.size() == 1 && n != 1) {
        v.numbers = Vector::Constant(n, v.numbers[0]);
      }
      out.set(specs_[i].key, std::move(v));
    }
    return out;
  }
  /// Validates a struct for n joints as the schema would its values (sizes, bounds).
  void check(const T& t, int n, const std::string& section) const {
    schema().validate(values(t, n), n, section);
  }
  /// check(), then the struct with every one-entry per-joint member broadcast to n.
  T normalized(const T& t, int n, const std::string& section) const {
    const ParameterValues v = values(t, n);
    schema().validate(v, n, section);
    return build(v, t);
  }

 private:
  void bind(ParameterSpec spec, std::function<void(T&, const ParameterValue&)> set,
            std::function<ParameterValue(const T&, int)> get) {
    specs_.push_back(std::move(spec));
    setters_.push_back(std::move(set));
    getters_.push_back(std::move(get));
    schema_.reset();
  }

  std::vector<ParameterSpec> specs_;
  std::vector<std::function<void(T&, const ParameterValue&)>> setters_;
  std::vector<std::function<ParameterValue(const T&, int)>> getters_;
  mutable std::optional<ParameterSchema> schema_;
};

}  // namespace safetwist
