#pragma once
/// \file
/// Side-by-side comparison of methods on one scenario (issue 3). A method is a tracking
/// controller and a safety stage, named "CONTROLLER+SAFETY" (e.g. "pd+cbf_qp"); each is
/// the scenario with its `controller` and/or `safety` block replaced, so that every method
/// runs on the same plant, controller model, trajectory, disturbance and constraints.
///
/// Names are looked up first in the scenario's `compare:` block (compare.controllers.NAME,
/// compare.safety.NAME: full blocks), then in the built-in presets below; "scenario" stands
/// for the file's own block. The presets take the sliding-surface slope c (and alpha) from
/// the scenario's controller so that all laws share one surface. docs/scenario.md lists
/// them with their gains. Not real-time.

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "safetwist/common/status.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/scenario/sweep.hpp"
#include "safetwist/sim/metrics.hpp"
#include "safetwist/sim/simulator.hpp"

namespace safetwist::scenario {

/// One method: its name and the --set assignments that turn the base scenario into it.
struct ComparisonMethod {
  std::string name;                    ///< "CONTROLLER+SAFETY"
  std::string controller;              ///< the CONTROLLER part
  std::string safety;                  ///< the SAFETY part
  std::vector<std::string> overrides;  ///< applied after the user's --set
};

/// The built-in controller presets, in the order of the default comparison.
const std::vector<std::string>& controllerPresets();
/// The built-in safety presets.
const std::vector<std::string>& safetyPresets();

/// The methods run when none are named: the scenario's compare.methods if given; otherwise
/// every controller preset with reference_shaping, then the paper's law and PD with
/// cbf_qp, PD with cbf_qp_acceleration, then the paper's law with clamp and with none (only
/// "+none" variants when the scenario has no constraints).
std::vector<std::string> defaultMethods(const Scenario& base);

/// "" when `name` ("CONTROLLER+SAFETY" or "CONTROLLER") is a method of a scenario whose
/// compare block is `settings`: each part a preset, a block of the compare section or
/// "scenario", the name usable as a directory name. Else what is wrong, e.g. "unknown
/// controller 'x' (known: ...)". The loader checks compare.methods with it; resolveMethods
/// checks the names given to `compare --methods`.
std::string methodProblem(const ComparisonSettings& settings, const std::string& name);

/// Resolves names ("CONTROLLER+SAFETY", or "CONTROLLER" alone for the scenario's safety)
/// against `base`. Throws ScenarioError naming an unknown or duplicate method.
std::vector<ComparisonMethod> resolveMethods(const Scenario& base,
                                             const std::vector<std::string>& names);

/// One finished run of the comparison.
struct ComparisonRow {
  std::string method;
  std::string controller_type;  ///< e.g. "pd"
  std::string safety_method;    ///< e.g. "cbf_qp"
  Status status = Status::kOk;
  double stopped_at = 0.0;   ///< [s]
  long safety_warnings = 0;  ///< ticks with kIterationLimit / kInfeasible from a stage
  sim::Metrics metrics;
};

/// Loads the base scenario with the given --set overrides (from a file or from text).
using ScenarioLoader = std::function<Scenario(const std::vector<std::string>& overrides)>;

/// The methods `names` (empty: defaultMethods of the base), each resolved against `base`
/// (the scenario `load(overrides)` gives) and loaded as its own scenario with `overrides`
/// then the method's overrides; every simulator is built once to validate it. Throws
/// ConfigError, "method 'NAME': <what the loader said>" for a method whose scenario is
/// invalid. What `safetwist compare` and the Python compare() run; allocates.
std::vector<std::pair<ComparisonMethod, Scenario>> prepareComparison(
    const Scenario& base, const ScenarioLoader& load, const std::vector<std::string>& overrides,
    const std::vector<std::string>& names);

/// Validates the scenario's compare block as `safetwist compare` would use it, without
/// running anything: every method of compare.methods and every named block is turned into
/// its scenario (loaded by `load` with `overrides` first) and its simulator. Throws
/// ConfigError naming the method and, for a named block, the block's line and column in
/// the file. `safetwist check` calls it.
void validateComparison(const Scenario& base, const ScenarioLoader& load,
                        const std::vector<std::string>& overrides);

/// Runs one prepared method to its end: the row, and the finished simulator in `simulator`
/// (for its log).
ComparisonRow runComparisonMethod(const ComparisonMethod& method, const Scenario& scenario,
                                  std::unique_ptr<sim::Simulator>& simulator);

/// comparison.csv: a header and one row per method (every metric of summary.json that is a
/// number).
std::string comparisonCsv(const std::vector<ComparisonRow>& rows);
/// comparison.md: a Markdown table (method, max_constraint_value, violation_time,
/// rms_tracking_error, max_tracking_error, rms_safe_tracking_error, rms_torque,
/// torque_variation, torque_high_frequency_share, status) with a line naming the scenario.
std::string comparisonMarkdown(const std::vector<ComparisonRow>& rows, const Scenario& base);

/// One method compared over the runs of a sweep (`compare --runs N`): every method gets
/// the same N run seeds, so run i of each method has the same draws and noise.
struct ComparisonSweepRow {
  std::string method;
  std::string controller_type;
  std::string safety_method;
  std::vector<SweepRun> runs;
};

/// comparison.csv of `compare --runs N`: per method `runs`, `constraint_held_share`, and
/// p50, p95, max of each metric of comparisonSweepMetrics() as `<metric>_p50` etc.
std::string comparisonSweepCsv(const std::vector<ComparisonSweepRow>& rows);
/// comparison.md of `compare --runs N`.
std::string comparisonSweepMarkdown(const std::vector<ComparisonSweepRow>& rows,
                                    const Scenario& base, std::uint64_t seed);

}  // namespace safetwist::scenario
