#pragma once
/// \file
/// A registry of one kind of building block (tracking laws, safety stages, models,
/// trajectories), in the spirit of ros2_control's pluginlib without dynamic loading: each
/// entry brings its name, its parameter schema, its factory, its comparison presets and its
/// documentation (the entry types: control/law_entry.hpp, safety/stage_entry.hpp,
/// model/model_entry.hpp, trajectory/trajectory_entry.hpp). The built-in registries are
/// assembled in registry/builtin.hpp, one registration line per entry; the scenario loader,
/// `compare`, summary.json, the documentation tables, the fuzz dictionaries and the Python
/// bindings all read them from there. Not real-time: built once, read-only afterwards.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "safetwist/common/error.hpp"

namespace safetwist {

/// Entries of one kind, by name, in registration order. Entry must have a `name` member.
template <class Entry>
class Registry {
 public:
  /// `kind` names the entries in messages ("controller type", "safety method").
  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  /// Adds an entry; throws ConfigError if its name is empty or already taken.
  Registry& add(Entry entry) {
    if (entry.name.empty()) throw ConfigError(kind_ + " registry: an entry has no name");
    if (find(entry.name)) {
      throw ConfigError(kind_ + " registry: '" + entry.name + "' is registered twice");
    }
    entries_.push_back(std::move(entry));
    return *this;
  }
  /// The entry named `name`, or null.
  const Entry* find(std::string_view name) const {
    for (const Entry& e : entries_) {
      if (e.name == name) return &e;
    }
    return nullptr;
  }
  /// The entry named `name`; throws ConfigError "unknown KIND 'x' (known: a, b)".
  const Entry& at(std::string_view name) const {
    if (const Entry* e = find(name)) return *e;
    std::string known;
    for (const Entry& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
    throw ConfigError("unknown " + kind_ + " '" + std::string(name) + "' (known: " + known + ")");
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    out.reserve(entries_.size());
    for (const Entry& e : entries_) out.push_back(e.name);
    return out;
  }
  const std::vector<Entry>& entries() const noexcept { return entries_; }
  const std::string& kind() const noexcept { return kind_; }

 private:
  std::string kind_;
  std::vector<Entry> entries_;
};

}  // namespace safetwist
