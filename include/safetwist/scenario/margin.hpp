#pragma once
/// \file
/// The smallest tolerance delta that keeps the hard constraints in every run of a sweep
/// (issue 5, `safetwist margin`). Every constraint of the scenario gets the same tolerance
/// delta; for each tested delta the same N runs (same seeds, so the same draws and noise)
/// are run; bisection on [low, high] then narrows delta down to the smallest value for which
/// all N runs kept max_constraint_value <= 0.
///
/// Reading the result: N runs without a violation do not prove that the constraint always
/// holds; they bound the probability p of a violation per run statistically. With 0
/// violations in N independent runs the one-sided 95 % upper bound is
/// 1 - 0.05^(1/N) (about 3/N, the "rule of three"). Bisection also assumes that a larger
/// delta never breaks a run that a smaller one kept, which holds for the stages here only
/// approximately (a larger delta moves the reference, so it is a different run).
/// Not real-time.

#include <optional>
#include <vector>

#include "safetwist/scenario/scenario.hpp"
#include "safetwist/scenario/sweep.hpp"

namespace safetwist::scenario {

struct MarginOptions {
  SweepOptions sweep;  ///< runs, seed, jobs (shards are not used)
  double low = 0.0;    ///< the bracket [low, high] of delta, 0 <= low < high
  double high = 0.2;
  int steps = 8;  ///< bisection steps after testing both ends, >= 0
};

/// One tested delta.
struct MarginStep {
  double delta = 0.0;
  long held = 0;                      ///< runs with max_constraint_value <= 0
  double worst_constraint_value = 0;  ///< max over the runs
  std::vector<SweepRun> runs;
};

struct MarginResult {
  std::vector<MarginStep> steps;  ///< in the order tested
  /// The smallest tested delta for which every run held; empty if even `high` failed.
  std::optional<double> delta;
  /// The largest tested delta for which some run failed (the other end of the final
  /// bracket); empty if `low` held.
  std::optional<double> failed_below;
  long runs = 0;
  /// 1 - 0.05^(1/N): the 95 % upper bound on the per-run violation probability at `delta`.
  double violation_probability_upper_95 = 0.0;
};

/// Runs the bisection on a copy of the scenario's constraints. Throws ConfigError for bad
/// options (naming --low, --high, --steps) or a delta that empties the tightened set.
MarginResult findMargin(const Scenario& scenario, const MarginOptions& options);

/// margin.csv: one row per tested delta (delta, runs, held, held_share,
/// worst_constraint_value), in the order tested.
std::string marginCsv(const MarginResult& result);
/// summary.json of a margin search.
std::string marginSummaryJson(const Scenario& scenario, const MarginOptions& options,
                              const MarginResult& result);

}  // namespace safetwist::scenario
