#include "safetwist/scenario/margin.hpp"

#include <algorithm>
#include <cmath>

#include "safetwist/sim/csv_number.hpp"
#include "safetwist/sim/json_writer.hpp"

namespace safetwist::scenario {
namespace {

/// The sweep with every constraint's tolerance set to delta.
MarginStep testDelta(const Scenario& scenario, const MarginOptions& o, double delta) {
  SweepOptions sweep = o.sweep;
  sweep.tolerance = delta;
  MarginStep step;
  step.delta = delta;
  step.runs = runSweep(scenario, sweep);
  step.worst_constraint_value = -INFINITY;
  for (const SweepRun& r : step.runs) {
    step.held += r.metrics.max_constraint_value <= 0.0;
    step.worst_constraint_value =
        std::max(step.worst_constraint_value, r.metrics.max_constraint_value);
  }
  return step;
}

bool allHeld(const MarginStep& step) { return step.held == static_cast<long>(step.runs.size()); }

}  // namespace

MarginResult findMargin(const Scenario& scenario, const MarginOptions& o) {
  if (!(o.low >= 0.0) || !std::isfinite(o.low)) {
    throw ConfigError("--low: expected a number >= 0, got " + formatNumber(o.low));
  }
  if (!(o.high > o.low) || !std::isfinite(o.high)) {
    throw ConfigError("--high: expected a number > --low, got " + formatNumber(o.high));
  }
  if (o.steps < 0 || o.steps > 60) {
    throw ConfigError("--steps: expected a whole number in [0, 60], got " +
                      std::to_string(o.steps));
  }
  if (scenario.constraints.empty()) {
    throw ConfigError("margin: the scenario has no constraints");
  }
  MarginResult result;
  result.runs = o.sweep.runs;
  result.violation_probability_upper_95 =
      1.0 - std::pow(0.05, 1.0 / static_cast<double>(o.sweep.runs));
  result.steps.push_back(testDelta(scenario, o, o.high));
  if (!allHeld(result.steps.back())) {
    result.failed_below = o.high;
    return result;
  }
  double held = o.high;
  result.steps.push_back(testDelta(scenario, o, o.low));
  if (allHeld(result.steps.back())) {
    result.delta = o.low;
    return result;
  }
  double failed = o.low;
  for (int k = 0; k < o.steps; ++k) {
    const double mid = 0.5 * (failed + held);
    result.steps.push_back(testDelta(scenario, o, mid));
    (allHeld(result.steps.back()) ? held : failed) = mid;
  }
  result.delta = held;
  result.failed_below = failed;
  return result;
}

std::string marginCsv(const MarginResult& result) {
  std::string out = "delta,runs,held,held_share,worst_constraint_value\n";
  for (const MarginStep& s : result.steps) {
    const double n = static_cast<double>(s.runs.size());
    sim::appendShortestDouble(out, s.delta);
    out += ',' + std::to_string(s.runs.size()) + ',' + std::to_string(s.held) + ',';
    sim::appendShortestDouble(out, n > 0 ? static_cast<double>(s.held) / n : 0.0);
    out += ',';
    sim::appendShortestDouble(out, s.worst_constraint_value);
    out += '\n';
  }
  return out;
}

std::string marginSummaryJson(const Scenario& scenario, const MarginOptions& o,
                              const MarginResult& r) {
  sim::JsonWriter j;
  j.beginObject();
  j.key("scenario").value(scenario.name);
  j.key("safety").value(scenario.safety.method());
  j.key("controller").value(scenario.controller.type());
  j.key("runs").value(o.sweep.runs);
  j.key("seed").value(std::to_string(o.sweep.seed));
  j.key("low").value(o.low);
  j.key("high").value(o.high);
  j.key("steps").value(static_cast<long>(r.steps.size()));
  j.key("delta");
  if (r.delta) {
    j.value(*r.delta);
  } else {
    j.null();
  }
  j.key("failed_below");
  if (r.failed_below) {
    j.value(*r.failed_below);
  } else {
    j.null();
  }
  j.key("violation_probability_upper_95").value(r.violation_probability_upper_95);
  j.endObject();
  return j.str();
}

}  // namespace safetwist::scenario
