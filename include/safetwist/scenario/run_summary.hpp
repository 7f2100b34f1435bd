#pragma once
/// \file
/// What a finished run reports: summary.json (the scenario, its settings and the metrics of
/// method.md section 7, metrics at the top level) and a short human-readable text.
/// Not real-time.

#include <string>

#include "safetwist/common/status.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/sim/metrics.hpp"

namespace safetwist::scenario {

/// summary.json. `status` is the simulator's final status; `stopped_at` the time [s] of
/// the last logged tick.
std::string summaryJson(const Scenario& scenario, const sim::Metrics& metrics, Status status,
                        double stopped_at);

/// A few lines for stdout.
std::string summaryText(const Scenario& scenario, const sim::Metrics& metrics, Status status);

}  // namespace safetwist::scenario
