#include "safetwist/scenario/schema_reference.hpp"

#include <functional>
#include <type_traits>
#include <utility>

#include "safetwist/common/error.hpp"
#include "safetwist/common/parameters.hpp"
#include "safetwist/registry/builtin.hpp"
#include "safetwist/sim/json_writer.hpp"

namespace safetwist::scenario {
namespace {

/// What the reference shows of any entry, whatever its kind.
struct EntryView {
  std::string name;
  std::string summary;
  std::string documentation;
  const ParameterSchema* schema = nullptr;
  std::vector<std::pair<std::string, std::string>> presets;  ///< name, text
  std::string where = {};  ///< a safety stage: where it sits in the loop
};

/// One documented section: its key in a scenario file, the key that selects the entry
/// ("type", "method") and its entries.
struct Kind {
  std::string section;
  std::string selector;
  std::function<std::vector<EntryView>()> entries;
};

/// Any entry with a name, a summary, documentation and a schema (and presets, if its kind
/// has them).
template <class Entry>
EntryView view(const Entry& e) {
  EntryView v{e.name, e.summary, e.documentation, &e.schema, {}};
  if constexpr (requires { e.presets; }) {
    for (const auto& p : e.presets) v.presets.emplace_back(p.name, p.text);
  }
  if constexpr (std::is_same_v<Entry, safety::SafetyStageEntry>) {
    if (e.kind == safety::StageKind::kReference) {
      v.where = "A reference stage: between the trajectory and the controller (q_d -> q_r).";
    } else if (e.kind == safety::StageKind::kTorque) {
      v.where = "A torque stage: between the controller and the plant (tau_nom -> tau).";
    }
  }
  return v;
}

template <class Entry>
std::function<std::vector<EntryView>()> viewsOf(const Registry<Entry>& (*registry)()) {
  return [registry] {
    std::vector<EntryView> out;
    for (const Entry& e : registry().entries()) out.push_back(view(e));
    return out;
  };
}

/// The documented kinds; a new kind is one line here.
const std::vector<Kind>& kinds() {
  static const std::vector<Kind> all = {
      {"controller", "type", viewsOf(&registry::trackingLaws)},
      {"robot", "type", viewsOf(&registry::models)},
      {"trajectory", "type", viewsOf(&registry::trajectories)},
      {"safety", "method", viewsOf(&registry::safetyStages)},
  };
  return all;
}

const Kind& kindNamed(const std::string& name) {
  std::string known;
  for (const Kind& k : kinds()) {
    if (k.section == name) return k;
    known += (known.empty() ? "" : ", ") + k.section;
  }
  throw ConfigError("unknown schema kind '" + name + "' (known: " + known + ")");
}

/// "the summary." from "the summary" (not capitalised: a summary may start with a symbol).
std::string sentence(std::string text) {
  if (!text.empty() && text.back() != '.') text += '.';
  return text;
}

void writeDefault(sim::JsonWriter& j, const ParameterSpec& spec) {
  if (spec.presence != ParameterPresence::kDefault) {
    j.null();
  } else if (!spec.isNumeric()) {
    j.value(spec.default_word);
  } else if (spec.shape == ParameterShape::kFixedList) {
    j.value(spec.default_list);
  } else {
    j.value(spec.default_number);
  }
}

}  // namespace

std::vector<std::string> referenceKinds() {
  std::vector<std::string> out;
  for (const Kind& k : kinds()) out.push_back(k.section);
  return out;
}

std::string markdownReference(const std::string& kind) {
  const Kind& k = kindNamed(kind);
  std::string out;
  for (const EntryView& e : k.entries()) {
    if (!out.empty()) out += "\n";
    out += "### `" + k.selector + ": " + e.name + "`\n\n";
    out += sentence(e.summary) + (e.where.empty() ? "" : " " + e.where) + "\n\n";
    out += e.documentation + "\n\n";
    out += e.schema->markdownTable();
    if (!e.presets.empty()) {
      out += "\nIts presets in `safetwist compare`:\n\n";
      for (const auto& [name, text] : e.presets) out += "- `" + name + "`: " + text + "\n";
    }
  }
  return out;
}

std::string markdownPresets(const std::string& kind) {
  const Kind& k = kindNamed(kind);
  std::string out =
      "| " + k.section + " preset | `" + k.selector + "` | what it is |\n|---|---|---|\n";
  for (const EntryView& e : k.entries()) {
    for (const auto& [name, text] : e.presets) {
      out += "| `" + name + "` | " + e.name + " | " + markdownCell(text) + " |\n";
    }
  }
  return out;
}

std::string jsonReference() {
  sim::JsonWriter j;
  j.beginObject();
  for (const Kind& k : kinds()) {
    j.key(k.section).beginObject();
    j.key("selector").value(k.selector);
    j.key("entries").beginArray();
    for (const EntryView& e : k.entries()) {
      j.beginObject();
      j.key("name").value(e.name);
      j.key("summary").value(e.summary);
      j.key("documentation").value(e.documentation);
      if (!e.where.empty()) j.key("where").value(e.where);
      j.key("parameters").beginArray();
      for (const ParameterSpec& p : e.schema->specs()) {
        j.beginObject();
        j.key("key").value(p.key);
        j.key("shape").value(toString(p.shape));
        j.key("presence").value(toString(p.presence));
        j.key("default");
        writeDefault(j, p);
        j.key("bound").value(p.range.describe());
        // JSON has no infinity: an open end is null.
        j.key("min").value(p.range.min);
        j.key("max").value(p.range.max);
        j.key("min_open").value(p.range.min_open);
        j.key("max_open").value(p.range.max_open);
        if (p.shape == ParameterShape::kChoice) {
          j.key("choices").beginArray();
          for (const std::string& c : p.choices) j.value(c);
          j.endArray();
        }
        if (p.shape == ParameterShape::kFixedList || p.shape == ParameterShape::kList) {
          j.key("size").value(p.size);
        }
        j.key("unit").value(p.unit);
        j.key("text").value(p.text);
        j.endObject();
      }
      j.endArray();
      j.key("presets").beginArray();
      for (const auto& [name, text] : e.presets) {
        j.beginObject();
        j.key("name").value(name);
        j.key("text").value(text);
        j.endObject();
      }
      j.endArray();
      j.endObject();
    }
    j.endArray();
    j.endObject();
  }
  j.endObject();
  return j.str();
}

}  // namespace safetwist::scenario
