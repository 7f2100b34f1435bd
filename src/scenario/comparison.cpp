#include "safetwist/scenario/comparison.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <set>

#include "safetwist/common/error.hpp"
#include "safetwist/control/tracking_controller.hpp"
#include "safetwist/registry/builtin.hpp"
#include "safetwist/sim/csv_number.hpp"

#include "yaml_reader.hpp"

namespace safetwist::scenario {
namespace {

const std::string kScenarioPart = "scenario";

/// What the presets take from the base scenario: its law's surface slope c and alpha.
control::PresetContext presetContext(const Scenario& base) {
  const int n = base.robot->dof();
  control::PresetContext p{n, Vector::Constant(n, 50.0), Vector::Constant(n, 2.0),
                           base.controller.type()};
  const std::unique_ptr<control::TrackingController> law =
      base.controller.build(base.controller_model->clone());
  if (const auto* ct = dynamic_cast<const control::ComputedTorqueController*>(law.get())) {
    p.surface_slope = ct->surfaceSlope();
  }
  if (base.controller.parameters.has("alpha")) p.alpha = base.controller.parameters.vector("alpha");
  return p;
}

/// Where `name` is found among the controller (or safety) names: a block of the compare
/// section, a preset, "scenario"; "" when known, else the message.
std::string unknownPart(const std::string& kind, const std::string& name,
                        const std::vector<std::string>& presets,
                        const std::map<std::string, std::string>& custom) {
  if (name == kScenarioPart || custom.contains(name)) return "";
  if (std::find(presets.begin(), presets.end(), name) != presets.end()) return "";
  std::string known;
  for (const auto& n : presets) known += (known.empty() ? "" : ", ") + n;
  for (const auto& [n, _] : custom) known += ", " + n;
  return "unknown " + kind + " '" + name + "' (known: " + known + ", scenario)";
}

std::vector<std::string> controllerOverrides(const Scenario& base, const control::PresetContext& p,
                                             const std::string& name) {
  if (name == kScenarioPart) return {};
  const auto& custom = base.comparison.controllers;
  if (auto it = custom.find(name); it != custom.end()) return {"controller=" + it->second};
  for (const control::LawPreset* preset : registry::lawPresets()) {
    if (preset->name == name) return preset->overrides(p);
  }
  return {};  // not reached: methodProblem() checked the name
}

std::vector<std::string> safetyOverrides(const Scenario& base, const std::string& name) {
  if (name == kScenarioPart) return {};
  const auto& custom = base.comparison.safety;
  if (auto it = custom.find(name); it != custom.end()) return {"safety=" + it->second};
  for (const safety::StagePreset* preset : registry::stagePresets()) {
    if (preset->name == name) return {"safety=" + preset->block};
  }
  return {};  // not reached: methodProblem() checked the name
}

}  // namespace

const std::vector<std::string>& controllerPresets() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const control::LawPreset* preset : registry::lawPresets()) out.push_back(preset->name);
    return out;
  }();
  return names;
}

const std::vector<std::string>& safetyPresets() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const safety::StagePreset* preset : registry::stagePresets()) out.push_back(preset->name);
    return out;
  }();
  return names;
}

std::string methodProblem(const ComparisonSettings& settings, const std::string& name) {
  // The name is a directory of compare's output (methods/NAME/) and a cell of its tables.
  if (std::string problem = detail::nameProblem(name); !problem.empty()) return problem;
  if (name.find(',') != std::string::npos) return "',' separates methods in --methods";
  const auto plus = name.find('+');
  const std::string controller = name.substr(0, plus);
  const std::string safety = plus == std::string::npos ? kScenarioPart : name.substr(plus + 1);
  if (std::string problem =
          unknownPart("controller", controller, controllerPresets(), settings.controllers);
      !problem.empty()) {
    return problem;
  }
  return unknownPart("safety stage", safety, safetyPresets(), settings.safety);
}

void validateComparison(const Scenario& base, const ScenarioLoader& load,
                        const std::vector<std::string>& overrides) {
  std::vector<std::string> names = base.comparison.methods;
  const auto add = [&](const std::string& name) {
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  };
  for (const auto& [name, _] : base.comparison.controllers) add(name + "+" + kScenarioPart);
  for (const auto& [name, _] : base.comparison.safety) add(kScenarioPart + "+" + name);
  if (!names.empty()) prepareComparison(base, load, overrides, names);
}

std::vector<std::string> defaultMethods(const Scenario& base) {
  if (!base.comparison.methods.empty()) return base.comparison.methods;
  std::vector<std::string> out;
  if (base.constraints.empty()) {
    for (const auto& c : controllerPresets()) out.push_back(c + "+none");
    return out;
  }
  for (const auto& c : controllerPresets()) out.push_back(c + "+reference_shaping");
  out.push_back("adaptive_super_twisting+cbf_qp");
  out.push_back("pd+cbf_qp");
  out.push_back("pd+cbf_qp_acceleration");
  out.push_back("adaptive_super_twisting+clamp");
  out.push_back("adaptive_super_twisting+none");
  return out;
}

std::vector<ComparisonMethod> resolveMethods(const Scenario& base,
                                             const std::vector<std::string>& names) {
  const control::PresetContext p = presetContext(base);
  std::vector<ComparisonMethod> out;
  std::set<std::string> seen;
  for (const std::string& name : names) {
    if (name.empty()) {
      throw ScenarioError(base.source_path + ": compare: empty method name in the list");
    }
    if (!seen.insert(name).second) {
      throw ScenarioError(base.source_path + ": compare: method '" + name + "' is listed twice");
    }
    if (const std::string problem = methodProblem(base.comparison, name); !problem.empty()) {
      throw ScenarioError(base.source_path + ": compare: method '" + detail::printable(name) +
                          "': " + problem);
    }
    ComparisonMethod m;
    m.name = name;
    const auto plus = name.find('+');
    m.controller = name.substr(0, plus);
    m.safety = plus == std::string::npos ? kScenarioPart : name.substr(plus + 1);
    m.overrides = controllerOverrides(base, p, m.controller);
    for (auto& o : safetyOverrides(base, m.safety)) m.overrides.push_back(std::move(o));
    out.push_back(std::move(m));
  }
  return out;
}

namespace {

std::string shortNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.4g", v);
  return buffer;
}

}  // namespace

std::string comparisonCsv(const std::vector<ComparisonRow>& rows) {
  std::string out = "method,controller,safety,status";
  for (const OutcomeColumn& c : outcomeColumns()) out += std::string(",") + c.name;
  out += '\n';
  for (const auto& r : rows) {
    out += r.method + ',' + r.controller_type + ',' + r.safety_method + ',' +
           std::string(toString(r.status));
    for (const OutcomeColumn& c : outcomeColumns()) {
      out += ',';
      sim::appendShortestDouble(out, c.get(r.stopped_at, r.safety_warnings, r.metrics));
    }
    out += '\n';
  }
  return out;
}

std::string comparisonMarkdown(const std::vector<ComparisonRow>& rows, const Scenario& base) {
  std::string out =
      "Comparison on `" + base.source_path + "` (" + base.name + "): " + base.robot_description +
      "; controller model: " + base.controller_model_description +
      "; disturbance: " + base.disturbance_description + ". Errors in rad over t >= " +
      shortNumber(rows.empty() ? 1.0 : rows.front().metrics.settle_time) +
      " s, torques in N m; definitions in docs/scenario.md.\n\n";
  out +=
      "| method | max_constraint_value | violation_time [s] | rms_tracking_error | "
      "max_tracking_error | rms_safe_tracking_error | rms_torque | torque_variation [N m/s] | "
      "torque_high_frequency_share | status |\n";
  out += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const auto& r : rows) {
    const sim::Metrics& m = r.metrics;
    out += "| " + r.method + " | " + shortNumber(m.max_constraint_value) + " | " +
           shortNumber(m.violation_time) + " | " + shortNumber(m.rms_tracking_error) + " | " +
           shortNumber(m.max_tracking_error) + " | " + shortNumber(m.rms_safe_tracking_error) +
           " | " + shortNumber(m.rms_torque) + " | " + shortNumber(m.torque_variation) + " | " +
           shortNumber(m.torque_high_frequency_share) + " | " + std::string(toString(r.status)) +
           (r.safety_warnings > 0 ? " (" + std::to_string(r.safety_warnings) + " warnings)" : "") +
           " |\n";
  }
  return out;
}

namespace {

/// The metrics aggregated over the runs of `compare --runs N`.
const std::vector<OutcomeColumn>& sweepColumns() {
  static const std::vector<OutcomeColumn> columns = [] {
    std::vector<OutcomeColumn> out;
    for (const OutcomeColumn& c : outcomeColumns()) {
      const std::string name = c.name;
      if (name == "max_constraint_value" || name == "violation_time" ||
          name == "rms_tracking_error" || name == "rms_safe_tracking_error" ||
          name == "max_safe_tracking_error" || name == "rms_torque" || name == "torque_variation" ||
          name == "torque_high_frequency_share") {
        out.push_back(c);
      }
    }
    return out;
  }();
  return columns;
}

std::vector<double> column(const ComparisonSweepRow& row, const OutcomeColumn& c) {
  std::vector<double> out;
  for (const SweepRun& r : row.runs)
    out.push_back(c.get(r.stopped_at, r.safety_warnings, r.metrics));
  return out;
}

double heldShare(const ComparisonSweepRow& row) {
  long held = 0;
  for (const SweepRun& r : row.runs) held += r.metrics.max_constraint_value <= 0.0;
  return row.runs.empty() ? 0.0 : static_cast<double>(held) / static_cast<double>(row.runs.size());
}

}  // namespace

std::string comparisonSweepCsv(const std::vector<ComparisonSweepRow>& rows) {
  std::string out = "method,controller,safety,runs,constraint_held_share";
  for (const OutcomeColumn& c : sweepColumns()) {
    for (const char* q : {"_p50", "_p95", "_max"}) out += std::string(",") + c.name + q;
  }
  out += '\n';
  for (const ComparisonSweepRow& r : rows) {
    out += r.method + ',' + r.controller_type + ',' + r.safety_method + ',' +
           std::to_string(r.runs.size()) + ',';
    sim::appendShortestDouble(out, heldShare(r));
    for (const OutcomeColumn& c : sweepColumns()) {
      const std::vector<double> v = column(r, c);
      for (double q : {0.5, 0.95, 1.0}) {
        out += ',';
        sim::appendShortestDouble(out, v.empty() ? 0.0 : percentile(v, q));
      }
    }
    out += '\n';
  }
  return out;
}

std::string comparisonSweepMarkdown(const std::vector<ComparisonSweepRow>& rows,
                                    const Scenario& base, std::uint64_t seed) {
  const std::size_t runs = rows.empty() ? 0 : rows.front().runs.size();
  std::string out = "Comparison on `" + base.source_path + "` (" + base.name + ") over " +
                    std::to_string(runs) + " runs of a sweep with seed " + std::to_string(seed) +
                    " (the same draws and noise for every method). Errors in rad, torques in "
                    "N m; definitions in docs/scenario.md.\n\n";
  out +=
      "| method | held | max_constraint_value p50 / p95 / max | rms_safe_tracking_error p50 / "
      "p95 / max | torque_variation p50 / p95 | torque_high_frequency_share p95 |\n";
  out += "|---|---:|---:|---:|---:|---:|\n";
  auto stats = [&](const ComparisonSweepRow& r, const char* name,
                   std::initializer_list<double> qs) {
    for (const OutcomeColumn& c : sweepColumns()) {
      if (std::string(c.name) != name) continue;
      const std::vector<double> v = column(r, c);
      std::string text;
      for (double q : qs) text += (text.empty() ? "" : " / ") + shortNumber(percentile(v, q));
      return text;
    }
    return std::string("?");
  };
  for (const ComparisonSweepRow& r : rows) {
    if (r.runs.empty()) continue;
    out += "| " + r.method + " | " + shortNumber(100.0 * heldShare(r)) + " % | " +
           stats(r, "max_constraint_value", {0.5, 0.95, 1.0}) + " | " +
           stats(r, "rms_safe_tracking_error", {0.5, 0.95, 1.0}) + " | " +
           stats(r, "torque_variation", {0.5, 0.95}) + " | " +
           stats(r, "torque_high_frequency_share", {0.95}) + " |\n";
  }
  return out;
}

std::vector<std::pair<ComparisonMethod, Scenario>> prepareComparison(
    const Scenario& base, const ScenarioLoader& load, const std::vector<std::string>& overrides,
    const std::vector<std::string>& names) {
  std::vector<std::pair<ComparisonMethod, Scenario>> prepared;
  for (ComparisonMethod& m : resolveMethods(base, names.empty() ? defaultMethods(base) : names)) {
    std::vector<std::string> all = overrides;
    all.insert(all.end(), m.overrides.begin(), m.overrides.end());
    try {
      Scenario s = load(all);
      s.makeSimulator();  // validates the simulator's sizes too
      prepared.emplace_back(std::move(m), std::move(s));
    } catch (const ConfigError& e) {
      throw ConfigError("method '" + m.name + "': " + e.what());
    }
  }
  return prepared;
}

ComparisonRow runComparisonMethod(const ComparisonMethod& method, const Scenario& scenario,
                                  std::unique_ptr<sim::Simulator>& simulator) {
  simulator = scenario.makeSimulator();
  const Status status = simulator->run();
  ComparisonRow row;
  row.method = method.name;
  row.controller_type = scenario.controller.type();
  row.safety_method = scenario.safety.method();
  row.status = status;
  row.stopped_at = simulator->stoppedAt();
  row.safety_warnings = simulator->safetyWarnings();
  row.metrics =
      sim::computeMetrics(simulator->log(), simulator->constraints(), simulator->controlPeriod());
  return row;
}

}  // namespace safetwist::scenario
