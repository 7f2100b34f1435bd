#pragma once
// The strict YAML reading shared by the scenario loader's sections (internal to
// src/scenario): Context (file, --set origins, error formatting) and MapReader (one map,
// every key read is remembered and finish() rejects the rest). Not installed.

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "safetwist/common/error.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/scenario/scenario.hpp"

namespace safetwist::scenario::detail {

// ---- error reporting -------------------------------------------------------------------

/// Levenshtein distance, for "did you mean" hints on unknown keys.
inline std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

inline std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list of " + std::to_string(node.size());
    case YAML::NodeType::Map: return "a map";
    default: return "an undefined value";
  }
}

/// Where a key is read from: the file, and the dotted path of the key.
struct Context {
  std::string file;
  std::string directory;  ///< for relative paths inside the scenario
  std::vector<std::string> overridden;  ///< dotted keys set by --set
  /// Every file the scenario reads besides itself (models, CSV tables), in reading order;
  /// shared by the copies of the context so that a section can record what it opened.
  std::shared_ptr<std::vector<std::string>> files_read =
      std::make_shared<std::vector<std::string>>();

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& message, const std::string& hint = "") const {
    std::ostringstream out;
    out << file;
    const auto from_override = std::find_if(overridden.begin(), overridden.end(), [&](auto& o) {
      return key == o || key.rfind(o + ".", 0) == 0 || key.rfind(o + "[", 0) == 0;
    });
    if (from_override != overridden.end()) {
      out << " (from --set " << *from_override << ")";
    } else if (at.IsDefined() && at.Mark().line >= 0) {
      out << ':' << at.Mark().line + 1 << ':' << at.Mark().column + 1;
    }
    out << ": " << key << ": " << message;
    if (!hint.empty()) out << " (hint: " << hint << ")";
    throw ScenarioError(out.str());
  }
};

/// Reads one YAML map. Every key that is read is remembered; finish() rejects the rest.
class MapReader {
 public:
  MapReader(const Context& context, const YAML::Node& node, std::string path)
      : context_(context), node_(node), path_(std::move(path)) {
    if (!node_.IsMap()) {
      context_.fail(node_, path_.empty() ? "scenario" : path_,
                    "expected a map of keys, got " + describe(node_));
    }
    // YAML forbids repeated keys, but yaml-cpp keeps the first silently: a second
    // `duration:` must not be ignored without a word.
    std::map<std::string, YAML::Mark> seen;
    for (const auto& entry : node_) {
      if (!entry.first.IsScalar()) {
        context_.fail(entry.first, path_.empty() ? "scenario" : path_,
                      "expected a key name, got " + describe(entry.first));
      }
      const std::string name = entry.first.Scalar();
      const auto [first, inserted] = seen.emplace(name, entry.first.Mark());
      if (!inserted) {
        context_.fail(entry.first, key(name),
                      "duplicate key (first given on line " +
                          std::to_string(first->second.line + 1) + ")",
                      "keep one of the two");
      }
    }
  }
  MapReader(const MapReader&) = delete;

  std::string key(const std::string& name) const { return path_.empty() ? name : path_ + "." + name; }
  const Context& context() const { return context_; }
  const YAML::Node& node() const { return node_; }

  bool has(const std::string& name) {
    known_.insert(name);
    return node_[name].IsDefined() && !node_[name].IsNull();
  }

  YAML::Node required(const std::string& name) {
    known_.insert(name);
    const YAML::Node value = node_[name];
    if (!value.IsDefined() || value.IsNull()) {
      // A misspelt key is the usual cause: name it.
      for (const auto& entry : node_) {
        const std::string written = entry.first.Scalar();
        const std::size_t d = editDistance(written, name);
        // A close spelling, not merely another short key (w for a missing b).
        if (written != name && d < 3 && 2 * d < name.size()) {
          context_.fail(entry.first, key(written), "unknown key, and '" + name + "' is missing",
                        "did you mean '" + name + "'?");
        }
      }
      context_.fail(node_, key(name), "required key is missing",
                    "add '" + name + ":' to " + (path_.empty() ? "the top level" : path_));
    }
    return value;
  }

  YAML::Node optional(const std::string& name) {
    known_.insert(name);
    return node_[name];
  }

  double number(const std::string& name) { return toNumber(required(name), key(name)); }
  double number(const std::string& name, double fallback) {
    return has(name) ? toNumber(node_[name], key(name)) : fallback;
  }
  double positive(const std::string& name) {
    const double v = number(name);
    if (!(v > 0.0)) context_.fail(node_[name], key(name), "expected a number > 0, got " + formatNumber(v));
    return v;
  }
  double nonNegative(const std::string& name, double fallback) {
    const double v = number(name, fallback);
    if (!(v >= 0.0)) {
      context_.fail(node_[name], key(name), "expected a number >= 0, got " + formatNumber(v));
    }
    return v;
  }
  long integer(const std::string& name, long fallback) {
    if (!has(name)) return fallback;
    const double v = toNumber(node_[name], key(name));
    if (v != std::floor(v) || std::abs(v) > 9007199254740992.0) {  // 2^53: exact, fits a long
      context_.fail(node_[name], key(name), "expected a whole number, got " + formatNumber(v));
    }
    return static_cast<long>(v);
  }
  bool boolean(const std::string& name, bool fallback) {
    if (!has(name)) return fallback;
    try {
      return node_[name].as<bool>();
    } catch (const YAML::Exception&) {
      context_.fail(node_[name], key(name), "expected true or false, got " + describe(node_[name]));
    }
  }
  std::string text(const std::string& name) {
    const YAML::Node v = required(name);
    if (!v.IsScalar()) context_.fail(v, key(name), "expected a word, got " + describe(v));
    return v.Scalar();
  }
  std::string text(const std::string& name, const std::string& fallback) {
    return has(name) ? text(name) : fallback;
  }
  std::string choice(const std::string& name, const std::vector<std::string>& allowed,
                     const std::string* fallback = nullptr) {
    if (fallback && !has(name)) return *fallback;
    std::string v = text(name);  // not const: returned by move
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      context_.fail(node_[name], key(name), "expected one of " + join(allowed) + ", got '" + v + "'",
                    closest(v, allowed));
    }
    return v;
  }

  /// A list of exactly `size` numbers; `allow_scalar`: one number stands for all entries.
  /// vector(name, size, true, unit_hint) with every entry >= 0 (`strict`: > 0); a bad entry
  /// is named as `key[i]`, with `hint` if given.
  Vector boundedVector(const std::string& name, int size, const char* unit_hint,
                       bool strict = false, const std::string& hint = "") {
    Vector v = vector(name, size, true, unit_hint);  // not const: returned by move
    for (int i = 0; i < size; ++i) {
      if (strict ? !(v[i] > 0.0) : !(v[i] >= 0.0)) {
        context_.fail(node_[name], key(name) + "[" + std::to_string(i + 1) + "]",
                      std::string("expected ") + (strict ? "> 0" : ">= 0") + ", got " +
                          formatNumber(v[i]),
                      hint);
      }
    }
    return v;
  }

  Vector vector(const std::string& name, int size, bool allow_scalar, const char* unit_hint) {
    return toVector(required(name), key(name), size, allow_scalar, unit_hint);
  }
  Vector vector(const std::string& name, int size, bool allow_scalar, const char* unit_hint,
                const Vector& fallback) {
    return has(name) ? toVector(node_[name], key(name), size, allow_scalar, unit_hint) : fallback;
  }
  /// A list of numbers of any length >= 1.
  Vector anyVector(const std::string& name) {
    const YAML::Node v = required(name);
    if (!v.IsSequence() || v.size() == 0) {
      context_.fail(v, key(name), "expected a list of numbers, got " + describe(v));
    }
    return toVector(v, key(name), static_cast<int>(v.size()), false, "");
  }

  Vector toVector(const YAML::Node& v, const std::string& where, int size, bool allow_scalar,
                  const char* unit_hint) const {
    Vector out(size);
    if (v.IsScalar() && allow_scalar) {
      out.setConstant(toNumber(v, where));
      return out;
    }
    if (!v.IsSequence()) {
      context_.fail(v, where,
                    "expected a list of " + std::to_string(size) + " numbers" +
                        (allow_scalar ? " or one number" : "") + ", got " + describe(v));
    }
    if (static_cast<int>(v.size()) != size) {
      context_.fail(v, where,
                    "expected " + std::to_string(size) + " values" +
                        (unit_hint && *unit_hint ? std::string(" (") + unit_hint + ")" : "") +
                        ", got " + std::to_string(v.size()));
    }
    for (int i = 0; i < size; ++i) out[i] = toNumber(v[i], where + "[" + std::to_string(i + 1) + "]");
    return out;
  }

  double toNumber(const YAML::Node& v, const std::string& where) const {
    if (!v.IsScalar()) context_.fail(v, where, "expected a number, got " + describe(v));
    const std::string& s = v.Scalar();
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || s.empty()) {
      double special = 0.0;  // YAML's .nan and .inf
      if (YAML::convert<double>::decode(v, special) && !std::isfinite(special)) used = s.size(), value = special;
      else context_.fail(v, where, "expected a number, got '" + s + "'");
    }
    if (!std::isfinite(value)) context_.fail(v, where, "expected a finite number, got '" + s + "'");
    return value;
  }

  /// Declares every key this map may have and rejects the others now, before any value is
  /// read (so that a misspelt top-level key is reported before what its absence causes).
  void declare(const std::vector<std::string>& names) {
    known_.insert(names.begin(), names.end());
    finish();
  }

  /// Rejects every key of the map that was not read.
  void finish() const {
    std::vector<std::string> allowed(known_.begin(), known_.end());
    for (const auto& entry : node_) {
      const std::string name = entry.first.Scalar();
      if (!known_.contains(name)) {
        context_.fail(entry.first, key(name), "unknown key",
                      closest(name, allowed).empty()
                          ? "known keys here: " + join(allowed)
                          : closest(name, allowed));
      }
    }
  }

  static std::string join(const std::vector<std::string>& words) {
    std::string out;
    for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
    return out;
  }
  static std::string closest(const std::string& word, const std::vector<std::string>& words) {
    std::string best;
    std::size_t best_distance = 3;  // suggest only close matches
    for (const auto& w : words) {
      const std::size_t d = editDistance(word, w);
      if (d < best_distance) best_distance = d, best = w;
    }
    return best.empty() ? "" : "did you mean '" + best + "'?";
  }

 private:
  const Context& context_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> known_;
};

}  // namespace safetwist::scenario::detail
