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
#include <string_view>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "safetwist/common/error.hpp"
#include "safetwist/common/parameters.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/registry/builtin.hpp"
#include "safetwist/scenario/scenario.hpp"

#include "text_checks.hpp"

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

/// A scalar written in quotes (or with the non-specific tag '!'): text, never a number or
/// a boolean. yaml-cpp gives such scalars the tag "!" and plain ones "?".
inline bool isQuoted(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "!"; }

inline std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return isQuoted(node) ? "the quoted text '" + node.Scalar() + "'" : "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(node.size());
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an undefined value";
  }
}

/// The deepest nesting of lists and maps a scenario may have (the shipped ones need 5): a
/// bound on the recursion of the YAML parser, of the emitter and of the readers.
constexpr int kMaxNesting = 64;
/// The most nodes a document may have, aliases counted each time they are used (an alias of
/// an alias of ... would otherwise expand exponentially in the emitter).
constexpr long kMaxNodes = 1000000;
/// The most values (list entries and lines) a text may hold when it reaches the YAML parser,
/// which spends ~600 bytes and ~5 us on each: 1e5 values parse in ~0.5 s within ~60 MB. A
/// scenario's lists have one entry per joint; the shipped files hold fewer than 300.
constexpr long kMaxValues = 100000;
/// The hint of a type that this build leaves out (registry::missingFromBuild).
constexpr const char* kMissingFromBuildHint =
    "rebuild with the default options (SAFETWIST_WITH_MUJOCO=ON, SAFETWIST_WITH_PINOCCHIO=ON): "
    "`make build` installs the pinned MuJoCo and Pinocchio wheels they need";

/// One --set assignment as the loader applied it.
struct Override {
  std::string assignment;  ///< KEY=VALUE, as given
  std::string key;         ///< the dotted KEY
  YAML::Node value;        ///< the parsed VALUE (its marks are in the --set text)
  /// The block of the scenario's `compare:` section this assignment is the text of (a
  /// compared method's controller or safety stage), and its dotted key there
  /// ("compare.controllers.NAME"); undefined for a user's --set.
  YAML::Node block = YAML::Node(YAML::NodeType::Undefined);
  std::string block_key = {};
};

/// Whether `node` is `root` or inside it (by identity; bounded by kMaxNodes).
inline bool isWithin(const YAML::Node& node, const YAML::Node& root) {
  if (!node.IsDefined() || !root.IsDefined()) return false;
  std::vector<YAML::Node> stack{root};
  long visited = 0;
  while (!stack.empty() && ++visited <= kMaxNodes) {
    const YAML::Node at = stack.back();
    stack.pop_back();
    if (at.is(node)) return true;
    if (at.IsSequence()) {
      for (const auto& child : at) stack.push_back(child);
    } else if (at.IsMap()) {
      for (const auto& entry : at) stack.push_back(entry.first), stack.push_back(entry.second);
    }
  }
  return false;
}

/// The node at `path` (".name" and "[i]" steps, i 1-based) below `node`, or `node` itself
/// where a step does not resolve.
inline YAML::Node nodeAtPath(const YAML::Node& node, std::string_view path) {
  YAML::Node at;
  at.reset(node);
  while (!path.empty()) {
    YAML::Node next;
    if (path.front() == '.') {
      const std::size_t end = std::min(path.find_first_of(".[", 1), path.size());
      const std::string name(path.substr(1, end - 1));
      if (!at.IsMap() || !at[name].IsDefined()) return at;
      next = at[name];
      path.remove_prefix(end);
    } else if (path.front() == '[') {
      const std::size_t end = path.find(']');
      if (end == std::string_view::npos || !at.IsSequence()) return at;
      std::size_t index = 0;
      try {
        index = std::stoul(std::string(path.substr(1, end - 1)));
      } catch (const std::exception&) {
        return at;
      }
      if (index < 1 || index > at.size()) return at;
      next = at[index - 1];
      path.remove_prefix(end + 1);
    } else {
      return at;
    }
    at.reset(next);
  }
  return at;
}

/// Where a key is read from: the file, and the dotted path of the key.
struct Context {
  std::string file;
  std::string directory;            ///< for relative paths inside the scenario
  std::vector<Override> overrides;  ///< the --set assignments, in order
  /// Every file the scenario reads besides itself (models, CSV tables), in reading order;
  /// shared by the copies of the context so that a section can record what it opened.
  std::shared_ptr<std::vector<std::string>> files_read =
      std::make_shared<std::vector<std::string>>();

  /// The --set that gave the value at `at` (or `key`): the last one whose key is `key` or
  /// a parent of it, else the one whose value holds `at`, else the last one setting a key
  /// inside `key` (an error of a whole section caused by one of its keys). Null: the file.
  const Override* overrideFor(const YAML::Node& at, const std::string& key) const {
    const auto inside = [](const std::string& child, const std::string& parent) {
      return child == parent || child.rfind(parent + ".", 0) == 0 ||
             child.rfind(parent + "[", 0) == 0;
    };
    for (auto o = overrides.rbegin(); o != overrides.rend(); ++o) {
      if (inside(key, o->key)) return &*o;
    }
    for (auto o = overrides.rbegin(); o != overrides.rend(); ++o) {
      if (isWithin(at, o->value)) return &*o;
    }
    for (auto o = overrides.rbegin(); o != overrides.rend(); ++o) {
      if (inside(o->key, key)) return &*o;
    }
    return nullptr;
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& message,
                         const std::string& hint = "") const {
    std::ostringstream out;
    out << file;
    std::string shown_key = key;
    const auto mark = [&](const YAML::Node& node) {
      if (node.IsDefined() && node.Mark().line >= 0) {
        out << ':' << node.Mark().line + 1 << ':' << node.Mark().column + 1;
      }
    };
    if (const Override* o = overrideFor(at, key)) {
      const bool in_block =
          key == o->key || key.rfind(o->key + ".", 0) == 0 || key.rfind(o->key + "[", 0) == 0;
      if (o->block.IsDefined() && in_block) {
        // A compared method's block: point at the key inside the block in the file.
        const std::string rest = key.substr(o->key.size());
        mark(nodeAtPath(o->block, rest));
        shown_key = o->block_key + rest;
      } else if (o->block.IsDefined()) {
        mark(o->block);
        out << ": " << o->block_key;
      } else {
        out << ": --set " << printable(o->assignment);
      }
    } else {
      mark(at);
    }
    out << ": " << shown_key << ": " << message;
    if (!hint.empty()) out << " (hint: " << hint << ")";
    throw ScenarioError(out.str());
  }
};

/// Refuses a text whose lists and maps nest deeper than kMaxNesting, or that holds more than
/// kMaxValues values, before the YAML parser (which recurses once per level and allocates per
/// value) reads it: "<where>:LINE:COLUMN: nesting too deep".
/// A conservative scan: flow brackets outside quotes and comments, compact "- " entries and
/// block indentation levels; block scalars are skipped. `where` names the text in the
/// message (a file, or "FILE: --set KEY=VALUE" without line numbers when `lines` is false).
inline void checkNesting(std::string_view text, const std::string& where, bool lines = true) {
  long values = 0;                   // ',' in flow collections and non-blank lines: the
                                     // values the parser would build, roughly
  std::vector<std::size_t> indents;  // the block levels open, by indentation
  int flow = 0;                      // [ and { open
  char quote = 0;                    // inside '...' or "..."
  long block_scalar = -1;            // inside a | or > scalar: lines more indented than this
  int line = 0;
  for (std::size_t pos = 0; pos <= text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view l = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    const std::size_t indent = std::min(l.find_first_not_of(' '), l.size());
    const bool blank = indent == l.size() || l[indent] == '#' || l[indent] == '\r';
    if (block_scalar >= 0) {
      if (blank || static_cast<long>(indent) > block_scalar) continue;
      block_scalar = -1;
    }
    if (blank && quote == 0) continue;
    int compact = 0;
    std::size_t i = 0;
    const auto fail = [&](std::size_t column) {
      throw ScenarioError(
          where +
          (lines ? ":" + std::to_string(line) + ":" + std::to_string(column + 1) : std::string()) +
          ": nesting too deep: more than " + std::to_string(kMaxNesting) +
          " levels of lists and maps (a scenario needs about 5)");
    };
    const auto check = [&](std::size_t column) {
      if (static_cast<long>(indents.size()) + compact + flow > kMaxNesting) fail(column);
      if (values > kMaxValues) {
        throw ScenarioError(where +
                            (lines ? ":" + std::to_string(line) + ":" + std::to_string(column + 1)
                                   : std::string()) +
                            ": more than " + std::to_string(kMaxValues) +
                            " values (a scenario's lists have one entry per joint)");
      }
    };
    ++values;
    if (quote == 0 && flow == 0) {
      while (!indents.empty() && indents.back() >= indent) indents.pop_back();
      indents.push_back(indent);
      i = indent;
    }
    bool node_start = true;  // a bracket or a quote here opens a collection or a string
    for (; i < l.size(); ++i) {
      const char c = l[i];
      if (quote != 0) {
        if (quote == '"' && c == '\\') {
          ++i;
        } else if (c == quote) {
          if (quote == '\'' && i + 1 < l.size() && l[i + 1] == '\'') {
            ++i;
          } else {
            quote = 0;
            node_start = false;
          }
        }
        continue;
      }
      if (c == '#' && (i == 0 || l[i - 1] == ' ' || l[i - 1] == '\t')) break;
      if (c == ' ' || c == '\t') continue;
      const bool separated = i + 1 == l.size() || l[i + 1] == ' ' || l[i + 1] == '\t';
      if (flow > 0) {
        if (c == '[' || c == '{') {
          ++flow;
          check(i);
        } else if (c == ']' || c == '}') {
          --flow;
        } else if (c == ',') {
          ++values;
          check(i);
        } else if ((c == '"' || c == '\'') && node_start) {
          quote = c;
          continue;
        }
        node_start = c == '[' || c == '{' || c == ',' || c == ':' || (c == '?' && separated);
        continue;
      }
      if (node_start && (c == '[' || c == '{')) {
        ++flow;
        check(i);
        continue;
      }
      if (node_start && (c == '"' || c == '\'')) {
        quote = c;
        continue;
      }
      if (node_start && (c == '|' || c == '>')) {
        block_scalar = static_cast<long>(indent);
        break;
      }
      if (node_start && (c == '&' || c == '!')) {  // an anchor or a tag before the node
        while (i + 1 < l.size() && l[i + 1] != ' ' && l[i + 1] != '\t') ++i;
        continue;
      }
      if ((c == '-' || c == '?' || c == ':') && separated) {
        if (c != ':' || node_start) ++compact;  // "- - x", "? x", ": x": one level each
        check(i);
        node_start = true;
        continue;
      }
      node_start = false;
    }
    check(l.size());
  }
}

/// Walks the whole document once, without recursion, before anything reads it: nesting
/// within kMaxNesting, at most kMaxNodes nodes (aliases expanded), no explicit YAML tag
/// (`!!str 1.0`, `!!python/object:...`: a scenario is plain data), every scalar valid
/// UTF-8 (names reach summary.json and file names).
inline void checkDocument(const Context& ctx, const YAML::Node& root) {
  struct Entry {
    YAML::Node node;
    std::string key;
    int depth;
  };
  std::vector<Entry> stack;
  stack.push_back({root, "scenario", 1});
  long count = 0;
  const auto check_scalar = [&](const YAML::Node& node, const std::string& key) {
    const std::string& tag = node.Tag();
    if (!tag.empty() && tag != "?" && tag != "!") {
      ctx.fail(node, key, "YAML tags are not accepted, got the tag '" + tag + "'",
               "remove the tag: numbers and true/false are written plain, text plain or in "
               "quotes");
    }
    if (node.IsScalar()) {
      if (const std::string problem = utf8Problem(node.Scalar()); !problem.empty()) {
        ctx.fail(node, key, "expected UTF-8 text: " + problem);
      }
    }
  };
  while (!stack.empty()) {
    const Entry entry = std::move(stack.back());
    stack.pop_back();
    if (++count > kMaxNodes) {
      ctx.fail(entry.node, entry.key,
               "the document has more than " + std::to_string(kMaxNodes) +
                   " values (aliases counted each time they are used)");
    }
    if (entry.depth > kMaxNesting) {
      ctx.fail(entry.node, entry.key,
               "nesting too deep: more than " + std::to_string(kMaxNesting) +
                   " levels of lists and maps (a scenario needs about 5)");
    }
    check_scalar(entry.node, entry.key);
    if (entry.node.IsSequence()) {
      for (std::size_t i = entry.node.size(); i-- > 0;) {
        stack.push_back(
            {entry.node[i], entry.key + "[" + std::to_string(i + 1) + "]", entry.depth + 1});
      }
    } else if (entry.node.IsMap()) {
      const std::string prefix = entry.key == "scenario" ? "" : entry.key + ".";
      for (const auto& child : entry.node) {
        const std::string name = child.first.IsScalar() ? printable(child.first.Scalar()) : "?";
        check_scalar(child.first, prefix + name);
        stack.push_back({child.second, prefix + name, entry.depth + 1});
      }
    }
  }
}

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
        context_.fail(
            entry.first, key(name),
            "duplicate key (first given on line " + std::to_string(first->second.line + 1) + ")",
            "keep one of the two");
      }
    }
  }
  MapReader(const MapReader&) = delete;

  std::string key(const std::string& name) const {
    return path_.empty() ? name : path_ + "." + name;
  }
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
    if (!(v > 0.0))
      context_.fail(node_[name], key(name), "expected a number > 0, got " + formatNumber(v));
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
  /// Only the plain words true and false: YAML 1.1's yes, on, y and quoted "true" are text.
  bool boolean(const std::string& name, bool fallback) {
    if (!has(name)) return fallback;
    const YAML::Node v = node_[name];
    if (v.IsScalar() && !isQuoted(v) && (v.Scalar() == "true" || v.Scalar() == "false")) {
      return v.Scalar() == "true";
    }
    context_.fail(v, key(name), "expected true or false, got " + describe(v),
                  isQuoted(v) ? "write true or false without quotes" : "");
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
      // A type that this build leaves out (mujoco without MuJoCo) is not called unknown.
      if (const std::string missing = registry::missingFromBuild(v); !missing.empty()) {
        context_.fail(node_[name], key(name), missing, kMissingFromBuildHint);
      }
      context_.fail(node_[name], key(name),
                    "expected one of " + join(allowed) + ", got '" + v + "'", closest(v, allowed));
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
        context_.fail(
            node_[name], key(name) + "[" + std::to_string(i + 1) + "]",
            std::string("expected ") + (strict ? "> 0" : ">= 0") + ", got " + formatNumber(v[i]),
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
  /// A list of 1 to `max_size` numbers (the length is checked before anything is built).
  Vector anyVector(const std::string& name, std::size_t max_size) {
    const YAML::Node v = required(name);
    if (!v.IsSequence() || v.size() == 0) {
      context_.fail(v, key(name), "expected a list of numbers, got " + describe(v));
    }
    if (v.size() > max_size) {
      context_.fail(v, key(name),
                    "expected at most " + std::to_string(max_size) + " values, got " +
                        std::to_string(v.size()));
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
    for (int i = 0; i < size; ++i)
      out[i] = toNumber(v[i], where + "[" + std::to_string(i + 1) + "]");
    return out;
  }

  /// A plain (unquoted, untagged) finite number: "1.0" in quotes is text.
  double toNumber(const YAML::Node& v, const std::string& where) const {
    if (!v.IsScalar()) context_.fail(v, where, "expected a number, got " + describe(v));
    if (isQuoted(v)) {
      context_.fail(v, where, "expected a number, got " + describe(v),
                    "write numbers without quotes");
    }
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
      if (YAML::convert<double>::decode(v, special) && !std::isfinite(special))
        used = s.size(), value = special;
      else
        context_.fail(v, where, "expected a number, got '" + s + "'");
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
                      closest(name, allowed).empty() ? "known keys here: " + join(allowed)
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

/// Reports a ParameterError of a schema or a factory at the key it names inside the map
/// `in` (the section whose keys the schema describes): the key's line and column, or the
/// entry's for an index, or its --set origin; a key outside the section at the section.
[[noreturn]] inline void failAtParameter(const MapReader& in, const ParameterError& e) {
  const std::string section = in.key("");  // "controller." or "" at the top level
  std::string name = e.key();
  if (!section.empty() && section != "." && name.rfind(section, 0) == 0) {
    name = name.substr(section.size());
  }
  YAML::Node at = in.node();
  bool entry = false;  // the index names an entry of a list the file gave (not a broadcast number)
  if (in.node().IsMap() && in.node()[name].IsDefined()) {
    at = in.node()[name];
    if (e.index() > 0 && at.IsSequence() && static_cast<std::size_t>(e.index()) <= at.size()) {
      at = at[static_cast<std::size_t>(e.index() - 1)];
      entry = true;
    }
  }
  const std::string key = entry || (e.index() > 0 && !at.IsScalar())
                              ? e.key() + "[" + std::to_string(e.index()) + "]"
                              : e.key();
  in.context().fail(at, key, e.message(), e.hint());
}

/// Reads the keys of `schema` from the map `in` (each in its shape: one number, n numbers or
/// one number for all, a fixed-length list, a word of the choices) and completes them:
/// defaults filled in, bounds checked. Errors are placed at the key (failAtParameter).
/// Keys outside the schema are left for in.finish().
inline ParameterValues readParameters(MapReader& in, const ParameterSchema& schema, int n) {
  ParameterValues given;
  for (const ParameterSpec& spec : schema.specs()) {
    const std::string& key = spec.key;
    if (spec.presence == ParameterPresence::kRequired) in.required(key);
    if (!in.has(key)) continue;
    ParameterValue v;
    v.present = true;
    switch (spec.shape) {
      case ParameterShape::kScalar:
      case ParameterShape::kWholeNumber:
        v.numbers = Vector::Constant(1, in.number(key));
        break;
      case ParameterShape::kPerJoint:
        v.numbers = in.vector(key, n, true, "one per joint");
        break;
      case ParameterShape::kJointList:
        v.numbers = in.vector(key, n, false, "one per joint");
        break;
      case ParameterShape::kFixedList:
        v.numbers = in.vector(key, spec.size, false, "");
        break;
      case ParameterShape::kList:
        v.numbers = in.anyVector(key, static_cast<std::size_t>(spec.size));
        break;
      case ParameterShape::kChoice:
        v.word = in.choice(key, spec.choices);
        break;
      case ParameterShape::kText:
        v.word = in.text(key);
        break;
    }
    given.set(key, std::move(v));
  }
  const std::string section = in.key("");
  try {
    return schema.complete(given, n, section.empty() ? "" : section.substr(0, section.size() - 1));
  } catch (const ParameterError& e) {
    failAtParameter(in, e);
  }
}

}  // namespace safetwist::scenario::detail
